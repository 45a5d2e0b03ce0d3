// SimBackend and SimWorld: the lifecycle of hal::Backend, the state map round trip, a passive
// drop onto the wheels, a joint-PD stand, torque limits, the actuator response and an
// allocation-free tick.

#include "sim_backend/sim_backend.h"
#include "scenario/closed_loop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "estimation/state_from_sensors.h"
#include "test/sim_backend/sim_test_util.h"
#include "test/support/no_alloc_guard.h"
#include "wbc/dynamics/centroidal.h"
#include "wbc/dynamics/crba.h"
#include "wbc/dynamics/kinematics.h"

namespace {

using wbcd::sim::SimBackend;
using wbcd::sim::SimBackendParams;

struct Fixture {
  wbcd::LoadedRobot robot = wbcd::LoadConfigAndModel(wbcd::test::kSimConfig);
  const wbc::Model& model = robot.model;

  SimBackendParams Params(double lift_m) const {
    SimBackendParams p;
    p.initial_q = wbcd::test::NominalStandingQ(robot, lift_m);
    return p;
  }
};

TEST(SimBackendTest, LifecycleIsEnforced) {
  const Fixture f;
  SimBackend backend(f.model, f.Params(0.0));
  hal::State state = backend.MakeState();
  hal::Command cmd = backend.MakeCommand();
  EXPECT_EQ(backend.lifecycle_state(), hal::LifecycleState::kUnconfigured);
  EXPECT_EQ(backend.Read(0, &state), hal::IoStatus::kNotAllowed);
  EXPECT_EQ(backend.Write(0, cmd), hal::IoStatus::kNotAllowed);
  EXPECT_THROW(backend.Activate(), std::logic_error);
  backend.Configure();
  EXPECT_THROW(backend.Configure(), std::logic_error);
  EXPECT_EQ(backend.Read(0, &state), hal::IoStatus::kOk);
  // INACTIVE is braked: writes are refused and simulated time does not advance.
  EXPECT_EQ(backend.Write(0, cmd), hal::IoStatus::kNotAllowed);
  EXPECT_EQ(backend.world().time_s(), 0.0);
  backend.Activate();
  EXPECT_EQ(backend.Write(0, cmd), hal::IoStatus::kOk);
  EXPECT_EQ(backend.Read(1000, &state), hal::IoStatus::kOk);
  EXPECT_EQ(state.stamp_us, 1000);
  hal::Command bad = cmd;
  bad.joint_torque(3) = std::nan("");
  EXPECT_EQ(backend.Write(0, bad), hal::IoStatus::kInvalidValue);
  bad.joint_torque.resize(3);
  EXPECT_EQ(backend.Write(0, bad), hal::IoStatus::kSizeMismatch);
  backend.Deactivate();
  EXPECT_EQ(backend.Write(0, cmd), hal::IoStatus::kNotAllowed);
  EXPECT_TRUE(backend.applied_torque().isZero());
}

// Without an initial configuration the robot starts in the neutral posture on its wheels.
TEST(SimBackendTest, TheDefaultStartStandsOnItsWheels) {
  const Fixture f;
  const SimBackendParams defaults;
  SimBackend backend(f.model, defaults);
  backend.Configure();
  hal::State state = backend.MakeState();
  ASSERT_EQ(backend.Read(0, &state), hal::IoStatus::kOk);
  const Eigen::VectorXd neutral = f.model.NeutralConfiguration().tail(f.model.num_joints());
  EXPECT_NEAR(state.base_position_W.z(),
              wbc::StandingStartHeightM(f.model, neutral, defaults.world.wheel_radius_m), 1e-12);
}

TEST(SimBackendTest, SensorsReturnTheStateThatWasSet) {
  const Fixture f;
  SimBackendParams p = f.Params(0.3);  // in the air: no contact at the first read
  p.initial_q.segment<4>(3) =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized())).coeffs();
  p.initial_v = Eigen::VectorXd::LinSpaced(f.model.nv(), -0.5, 0.7);
  SimBackend backend(f.model, p);
  backend.Configure();
  hal::State s = backend.MakeState();
  ASSERT_EQ(backend.Read(0, &s), hal::IoStatus::kOk);
  Eigen::VectorXd q(f.model.nq()), v(f.model.nv());
  wbcd::estimation::StateFromSensors(s, &q, &v);
  if (q(6) * p.initial_q(6) < 0) q.segment<4>(3) = -q.segment<4>(3);
  EXPECT_LT((q - p.initial_q).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((v - p.initial_v).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_TRUE(s.wheel_contact_known);
}

double TotalMass(const wbc::Model& model) {
  double mass = 0.0;
  for (const wbc::Body& b : model.bodies()) mass += b.inertia.mass();
  return mass;
}

// Runs `seconds` of simulation with torque = pd(state); returns the last state.
template <typename Pd>
hal::State RunWithTorque(SimBackend* backend, double seconds, Pd pd) {
  hal::State s = backend->MakeState();
  hal::Command cmd = backend->MakeCommand();
  const int steps = static_cast<int>(std::lround(seconds / 0.001));
  for (int k = 0; k < steps; ++k) {
    EXPECT_EQ(backend->Read(0, &s), hal::IoStatus::kOk);
    pd(s, &cmd.joint_torque);
    EXPECT_EQ(backend->Write(0, cmd), hal::IoStatus::kOk);
  }
  EXPECT_EQ(backend->Read(0, &s), hal::IoStatus::kOk);
  return s;
}

TEST(SimBackendTest, PassiveDropLandsOnTheWheels) {
  const Fixture f;
  SimBackend backend(f.model, f.Params(0.02));
  backend.Configure();
  backend.Activate();
  // 0.2 s: the 2 cm fall takes 64 ms; afterwards the unpowered legs fold (no joint limits).
  const hal::State s =
      RunWithTorque(&backend, 0.2, [](const hal::State&, Eigen::VectorXd* tau) { tau->setZero(); });
  ASSERT_TRUE(s.joint_position.allFinite() && s.joint_velocity.allFinite());
  for (int k = 0; k < 4; ++k) {
    EXPECT_TRUE(s.wheel_contact[static_cast<std::size_t>(k)]) << "wheel " << k;
    // Bullet's soft contacts: millimetre penetration, never centimetres.
    EXPECT_GT(backend.world().wheel_contacts()[static_cast<std::size_t>(k)].min_distance_m, -5e-3);
  }
  // No explosion: the kinetic energy is at most the potential energy given up by the whole
  // robot's CoM (contacts and joints only dissipate; 2 % + 1 J for the soft contact's slop).
  Eigen::VectorXd q(f.model.nq()), v(f.model.nv());
  wbcd::estimation::StateFromSensors(s, &q, &v);
  wbc::Workspace ws(f.model);
  const double mass = TotalMass(f.model);
  const double drop =
      wbc::ComputeCenterOfMass(f.model, f.Params(0.02).initial_q, wbc::BodySubset::kWholeRobot, &ws)
          .z() -
      wbc::ComputeCenterOfMass(f.model, q, wbc::BodySubset::kWholeRobot, &ws).z();
  wbc::ForwardKinematics(f.model, q, v, &ws);
  const double kinetic = 0.5 * v.dot(wbc::CrbaAtPlacements(f.model, &ws) * v);
  EXPECT_GT(drop, 0.0);
  EXPECT_LT(kinetic, 1.02 * mass * 9.81 * drop + 1.0) << "CoM drop " << drop << " m";
}

TEST(SimBackendTest, JointPdStandsOnTheWheels) {
  const Fixture f;
  SimBackend backend(f.model, f.Params(0.02));
  backend.Configure();
  backend.Activate();
  const Eigen::VectorXd q_nom = f.robot.config.robot.nominal_posture;
  const hal::State s =
      RunWithTorque(&backend, 2.0, [&](const hal::State& st, Eigen::VectorXd* tau) {
        *tau = 2000.0 * (q_nom - st.joint_position) - 60.0 * st.joint_velocity;
        tau->segment<4>(12) = -5.0 * st.joint_velocity.segment<4>(12);  // wheels: damping only
      });
  ASSERT_TRUE(s.joint_position.allFinite());
  double total_normal = 0.0;
  for (int k = 0; k < 4; ++k) {
    EXPECT_TRUE(s.wheel_contact[static_cast<std::size_t>(k)]) << "wheel " << k;
    total_normal += backend.world().wheel_contacts()[static_cast<std::size_t>(k)].normal_force_n;
  }
  // Stays up: PD with 2000 N m/rad sags the legs by a few mm under about 90 kg.
  EXPECT_NEAR(s.base_position_W.z(), wbcd::test::NominalStandingQ(f.robot)(2), 0.02);
  EXPECT_LT(wbcd::test::BaseTilt(s.imu_orientation_WB), 0.02);
  EXPECT_LT(s.base_velocity_W.norm(), 0.01);
  // The ground carries the weight (statics: sum of normal forces = m g, 5 % for the solver).
  const double mass = TotalMass(f.model);
  EXPECT_NEAR(total_normal, mass * 9.81, 0.05 * mass * 9.81);
}

TEST(SimBackendTest, TorqueLimitsClampAndCount) {
  const Fixture f;
  SimBackend backend(f.model, f.Params(0.3));
  backend.Configure();
  backend.Activate();
  hal::Command cmd = backend.MakeCommand();
  cmd.joint_torque.setConstant(1e6);
  ASSERT_EQ(backend.Write(0, cmd), hal::IoStatus::kOk);
  EXPECT_EQ(backend.torque_limit_clamps(), 1);
  for (int i = 1; i < f.model.num_bodies(); ++i) {
    const wbc::Body& b = f.model.bodies()[static_cast<std::size_t>(i)];
    if (std::isfinite(b.limits.effort)) {
      EXPECT_EQ(backend.applied_torque()(b.v_index - 6), b.limits.effort) << b.joint_name;
    }
  }
}

TEST(SimBackendTest, FirstOrderActuatorReachesTheStepWithItsTimeConstant) {
  const Fixture f;
  SimBackendParams p = f.Params(0.3);
  p.actuator_bandwidth_hz = 10.0;  // tau = 1 / (2 pi 10) = 15.9 ms
  SimBackend backend(f.model, p);
  backend.Configure();
  backend.Activate();
  hal::Command cmd = backend.MakeCommand();
  cmd.joint_torque(0) = 10.0;
  for (int k = 0; k < 16; ++k) ASSERT_EQ(backend.Write(0, cmd), hal::IoStatus::kOk);
  // After 16 ms of a 15.9 ms time constant: 1 - exp(-16/15.92) = 63.4 %.
  EXPECT_NEAR(backend.applied_torque()(0), 10.0 * (1.0 - std::exp(-0.016 * 2 * M_PI * 10)), 1e-9);
}

// Read is ours and never allocates. Write steps Bullet, whose solver arrays grow to the largest
// contact count seen; measured here: a few dozen allocations in the first few hundred ticks of
// standing, none after. The check counts from tick 500 on, and reports the warm-up count.
TEST(SimBackendTest, ReadAndWriteDoNotAllocateAfterWarmUp) {
  if (!wbcd::test::NoAllocGuard::Available()) GTEST_SKIP() << "allocations cannot be counted";
  const Fixture f;
  SimBackend backend(f.model, f.Params(0.0));
  backend.Configure();
  backend.Activate();
  hal::State s = backend.MakeState();
  hal::Command cmd = backend.MakeCommand();
  const Eigen::VectorXd q_nom = f.robot.config.robot.nominal_posture;
  std::int64_t read_allocs = 0, warm_up_allocs = 0, steady_allocs = 0;
  for (int k = 0; k < 2500; ++k) {
    {
      wbcd::test::NoAllocGuard guard;
      ASSERT_EQ(backend.Read(0, &s), hal::IoStatus::kOk);
      read_allocs += guard.count();
    }
    cmd.joint_torque.noalias() = 2000.0 * (q_nom - s.joint_position);
    cmd.joint_torque.noalias() -= 60.0 * s.joint_velocity;
    wbcd::test::NoAllocGuard guard;
    ASSERT_EQ(backend.Write(0, cmd), hal::IoStatus::kOk);
    (k < 500 ? warm_up_allocs : steady_allocs) += guard.count();
  }
  std::printf("allocations: Read %lld in 2500 ticks; Write %lld in ticks 0-499, %lld in 500-2499\n",
              static_cast<long long>(read_allocs), static_cast<long long>(warm_up_allocs),
              static_cast<long long>(steady_allocs));
  EXPECT_EQ(read_allocs, 0);
  EXPECT_EQ(steady_allocs, 0);
}

}  // namespace
