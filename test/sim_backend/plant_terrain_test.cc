// The plant where it differs from the model, and the terrain pieces, in SimWorld alone
// (docs/simulation.md, "The plant", "Terrain"): the new parameters refused by name, the Bullet
// shapes where the parameters put them, the multibody's masses with a payload and base errors, a
// push's momentum, the joint limits holding an unpowered robot, and a friction patch letting the
// wheels slip.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <string>

#include "estimation/state_from_sensors.h"
#include "sim_backend/sim_backend.h"
#include "sim_backend/sim_world.h"
#include "test/sim_backend/sim_test_util.h"
#include "test/support/no_alloc_guard.h"
#include "wbc/dynamics/centroidal.h"
#include "wbc/dynamics/jacobians.h"
#include "wbc/dynamics/kinematics.h"
#include "wbc/dynamics/rnea.h"
#include "wbc/dynamics/workspace.h"
#include "wbc/errors.h"

namespace {

using wbcd::sim::BumpParams;
using wbcd::sim::FrictionPatchParams;
using wbcd::sim::SimWorld;
using wbcd::sim::SimWorldParams;
using wbcd::sim::SlopeParams;
using wbcd::sim::StepParams;
using wbcd::sim::WrenchPulse;

const wbcd::LoadedRobot& Robot() {
  static const wbcd::LoadedRobot robot = wbcd::LoadConfigAndModel(wbcd::test::kSimConfig);
  return robot;
}

void ExpectConfigError(const std::function<void(SimWorldParams*)>& edit, const std::string& name) {
  SimWorldParams p;
  edit(&p);
  try {
    SimWorld world(Robot().model, p);
    ADD_FAILURE() << "no error for " << name;
  } catch (const wbc::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

double MultibodyMass(const btMultiBody& mb) {
  double m = mb.getBaseMass();
  for (int i = 0; i < mb.getNumLinks(); ++i) m += mb.getLinkMass(i);
  return m;
}

TEST(PlantTerrainTest, EveryNewParameterIsRefusedByName) {
  ExpectConfigError(
      [](auto* p) {
        p->slopes.resize(1);
        p->slopes[0].angle_rad = 0.8;
      },
      "slopes[0].angle_rad");
  ExpectConfigError(
      [](auto* p) {
        p->slopes.resize(1);
        p->slopes[0].length_m = 0.0;
      },
      "slopes[0].length_m");
  ExpectConfigError(
      [](auto* p) {
        p->slopes.resize(1);
        p->slopes[0].lateral.half_width_m = 0.0;
      },
      "slopes[0].half_width_m");
  ExpectConfigError(
      [](auto* p) {
        p->steps.resize(2);
        p->steps[1].height_m = -0.01;
      },
      "steps[1].height_m");
  ExpectConfigError(
      [](auto* p) {
        p->friction_patches.resize(1);
        p->friction_patches[0].x_end_m = p->friction_patches[0].x_start_m;
      },
      "friction_patches[0].x_end_m");
  ExpectConfigError(
      [](auto* p) {
        p->friction_patches.resize(1);
        p->friction_patches[0].friction = -1.0;
      },
      "friction_patches[0].friction");
  ExpectConfigError([](auto* p) { p->bumps = {BumpParams{.y_center_m = NAN}}; },
                    "bumps[0].y_center_m");
  ExpectConfigError([](auto* p) { p->base_pulses = {WrenchPulse{.duration_s = 0.0}}; },
                    "base_pulses[0].duration_s");
  ExpectConfigError(
      [](auto* p) { p->base_pulses = {WrenchPulse{.force_W_n = Eigen::Vector3d(0, NAN, 0)}}; },
      "base_pulses[0].force_W_n");
  ExpectConfigError([](auto* p) { p->plant.base_mass_scale = 0.0; }, "plant.base_mass_scale");
  ExpectConfigError([](auto* p) { p->plant.payload_mass_kg = -1.0; }, "plant.payload_mass_kg");
  ExpectConfigError(
      [](auto* p) {
        p->plant.payload_mass_kg = 1.0;
        p->ee_frame = "no_such_frame";
      },
      "plant.payload_mass_kg: no end-effector frame 'no_such_frame'");
}

TEST(PlantTerrainTest, TheTerrainIsWhereTheParametersSay) {
  SimWorldParams p;
  SlopeParams slope;
  slope.x_start_m = 2.0;
  slope.angle_rad = 0.1;
  slope.length_m = 1.0;
  slope.plateau_length_m = 1.0;
  p.slopes = {slope};
  StepParams step;
  step.x_m = 6.0;
  step.height_m = 0.03;
  step.length_m = 0.5;
  p.steps = {step};
  // A one-sided bump under the left wheels (y = +0.25 m) only.
  p.bumps = {BumpParams{.x_center_m = 8.0,
                        .height_m = 0.04,
                        .length_m = 0.4,
                        .half_width_m = 0.1,
                        .y_center_m = 0.25}};
  const SimWorld world(Robot().model, p);
  const double top = std::tan(0.1);
  EXPECT_NEAR(world.TerrainHeight(1.9, 0.0), 0.0, 1e-9);
  EXPECT_NEAR(world.TerrainHeight(2.5, 0.2), 0.5 * top, 1e-9);  // half way up the ramp
  EXPECT_NEAR(world.TerrainHeight(3.5, -0.2), top, 1e-9);       // the plateau
  EXPECT_NEAR(world.TerrainHeight(4.1, 0.0), 0.0, 1e-9);        // past the plateau
  EXPECT_NEAR(world.TerrainHeight(5.99, 0.25), 0.0, 1e-9);
  EXPECT_NEAR(world.TerrainHeight(6.01, 0.25), 0.03, 1e-9);
  EXPECT_NEAR(world.TerrainHeight(6.49, -0.25), 0.03, 1e-9);
  EXPECT_NEAR(world.TerrainHeight(8.0, 0.25), 0.04, 1e-4);  // the crest under the left track
  EXPECT_NEAR(world.TerrainHeight(8.0, 0.16), 0.04, 1e-4);
  EXPECT_NEAR(world.TerrainHeight(8.0, -0.25), 0.0, 1e-9);  // nothing under the right track
  EXPECT_NEAR(world.TerrainHeight(8.0, 0.0), 0.0, 1e-9);
}

TEST(PlantTerrainTest, ThePayloadAndTheBaseErrorsAreInTheMultibodyOnly) {
  const wbc::Model& model = Robot().model;
  SimWorldParams p;
  const SimWorld nominal(model, p);
  EXPECT_NEAR(MultibodyMass(nominal.multibody()), model.total_mass(), 1e-9);
  p.plant.payload_mass_kg = 3.0;
  p.plant.payload_offset_E_m = Eigen::Vector3d(0.0, 0.0, 0.05);
  p.plant.base_mass_scale = 1.25;
  p.plant.base_com_offset_B_m = Eigen::Vector3d(0.03, -0.02, 0.01);
  const SimWorld plant(model, p);
  const double base_mass = model.body(0).inertia.mass();
  EXPECT_NEAR(MultibodyMass(plant.multibody()), model.total_mass() + 3.0 + 0.25 * base_mass, 1e-9);
  EXPECT_NEAR(plant.multibody().getBaseMass(), 1.25 * base_mass, 1e-12);
  // The Bullet base frame sits at the plant's CoM: the URDF's moved by the offset (base frame).
  // The state map follows it, so the base origin the controller reads is unchanged.
  const wbcd::sim::MultiBodyBuilder plant_builder(
      model, wbcd::sim::PlantInertias(model, p.plant, p.ee_frame));
  EXPECT_TRUE(plant_builder.link_frame(0).X_BL.translation().isApprox(
      model.body(0).inertia.com() + p.plant.base_com_offset_B_m, 1e-12));
  Eigen::VectorXd q, v;
  plant.GetState(&q, &v);
  EXPECT_TRUE(q.isApprox(model.NeutralConfiguration(), 1e-12));
  // The payload is lumped into the end effector's body: 3 kg more on it.
  const int ee_body = model.frames()[static_cast<std::size_t>(model.FindFrame("arm_ee"))].body;
  EXPECT_NEAR(
      plant.multibody().getLinkMass(ee_body - 1) - nominal.multibody().getLinkMass(ee_body - 1),
      3.0, 1e-12);
  // The controller's model is untouched.
  EXPECT_NEAR(model.body(0).inertia.mass(), base_mass, 0.0);
}

// Joint PDs on the legs (2000 N m/rad, 60 N m s/rad); on the arm the nominal model's gravity
// torque `g` (nv) plus a PD. The wrist's links are light: kd dt / I must stay well below 2 on its
// rolls (I about 1e-3 kg m^2), so arm_4..6 (joints 19-21) get a soft one. The wheels' entries
// are the caller's.
void ArmAndLegTorques(const wbc::Model& model, const Eigen::VectorXd& q_nom, const hal::State& s,
                      const Eigen::VectorXd& g, Eigen::VectorXd* tau) {
  *tau = 2000.0 * (q_nom - s.joint_position) - 60.0 * s.joint_velocity;
  for (int b : model.arm_bodies()) {
    const int i = model.body(b).v_index - 6;
    const bool wrist = i >= 19;
    (*tau)(i) = g(i + 6) + (wrist ? 20.0 : 500.0) * (q_nom(i) - s.joint_position(i)) -
                (wrist ? 0.3 : 5.0) * s.joint_velocity(i);
  }
}

// The robot stands on ArmAndLegTorques for 6 s (the soft wrist PD settles slowly: after 2 s the
// shoulder was still 27 % off). At rest the arm's torques beyond the model's gravity are what the
// payload weighs on them:
//   tau_arm - G_arm(q) = J_P(q)' (0, 0, m g),  J_P the payload point's Jacobian (arm columns).
// Returns the largest difference between the two sides and the largest of the right-hand side.
struct PayloadStatics {
  double mismatch_nm = 0.0;
  double expected_max_nm = 0.0;
  double measured_max_nm = 0.0;
};

// The nominal standing robot with `edit` applied to its world, run for `ticks` ticks with the
// legs and the arm held at the initial posture (ArmAndLegTorques) and the wheels' torques [N m]
// from `wheels` (joints 12-15). Returns the backend for what the caller reads afterwards.
std::unique_ptr<wbcd::sim::SimBackend> HoldStanding(
    const std::function<void(SimWorldParams*)>& edit, int ticks,
    const std::function<Eigen::Vector4d(const hal::State&)>& wheels) {
  const wbc::Model& model = Robot().model;
  wbcd::sim::SimBackendParams p;
  p.initial_q = wbcd::test::NominalStandingQ(Robot());
  p.world.wheel_radius_m = Robot().config.robot.wheel_radius_m;
  edit(&p.world);
  auto backend = std::make_unique<wbcd::sim::SimBackend>(model, p);
  backend->Configure();
  backend->Activate();
  const Eigen::VectorXd q_nom = p.initial_q.tail(model.num_joints());
  hal::State s = backend->MakeState();
  hal::Command cmd = backend->MakeCommand();
  wbc::Workspace ws(model);
  Eigen::VectorXd q(model.nq()), v(model.nv());
  for (int k = 0; k < ticks; ++k) {
    EXPECT_EQ(backend->Read(0, &s), hal::IoStatus::kOk);
    wbcd::estimation::StateFromSensors(s, &q, &v);
    ArmAndLegTorques(model, q_nom, s, wbc::Gravity(model, q, &ws), &cmd.joint_torque);
    cmd.joint_torque.segment<4>(12) = wheels(s);
    EXPECT_EQ(backend->Write(0, cmd), hal::IoStatus::kOk);
  }
  return backend;
}

PayloadStatics StandWithPayload(double mass_kg, const Eigen::Vector3d& offset_E_m) {
  const wbc::Model& model = Robot().model;
  const auto backend = HoldStanding(
      [&](SimWorldParams* w) {
        w->plant.payload_mass_kg = mass_kg;
        w->plant.payload_offset_E_m = offset_E_m;
      },
      6000,
      [](const hal::State& s) -> Eigen::Vector4d {
        return -5.0 * s.joint_velocity.segment<4>(12);
      });
  wbc::Workspace ws(model);
  Eigen::VectorXd q(model.nq()), v(model.nv());
  backend->world().GetState(&q, &v);
  const Eigen::VectorXd g = wbc::Gravity(model, q, &ws);  // a copy: the workspace is reused
  wbc::ForwardKinematics(model, q, &ws);
  const int frame = model.FindFrame("arm_ee");
  const wbc::Frame& f = model.frames()[static_cast<std::size_t>(frame)];
  const Eigen::Vector3d p_BP = f.X_BF.translation() + f.X_BF.rotation() * offset_E_m;
  Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, model.nv());
  wbc::PointJacobian(model, ws, f.body, p_BP, J);
  PayloadStatics out;
  for (int b : model.arm_bodies()) {
    const int vi = model.body(b).v_index;
    const double measured = backend->applied_torque()(vi - 6) - g(vi);
    const double expected = J.col(vi).dot(Eigen::Vector3d(0.0, 0.0, mass_kg * 9.81));
    out.mismatch_nm = std::max(out.mismatch_nm, std::abs(measured - expected));
    out.expected_max_nm = std::max(out.expected_max_nm, std::abs(expected));
    out.measured_max_nm = std::max(out.measured_max_nm, std::abs(measured));
  }
  return out;
}

TEST(PlantTerrainTest, TheArmCarriesThePayloadItsStaticsSay) {
  const PayloadStatics none = StandWithPayload(0.0, Eigen::Vector3d::Zero());
  const PayloadStatics two = StandWithPayload(2.0, Eigen::Vector3d(0.0, 0.0, 0.05));
  std::printf(
      "arm torque beyond the model's gravity: %.3f N m without payload; with 2 kg %.3f N m "
      "(statics %.3f N m, mismatch %.3f N m)\n",
      none.measured_max_nm, two.measured_max_nm, two.expected_max_nm, two.mismatch_nm);
  EXPECT_LT(none.measured_max_nm, 0.05);
  EXPECT_GT(two.expected_max_nm, 5.0);  // the shoulder holds 2 kg at over 0.25 m
  EXPECT_LT(two.mismatch_nm, 0.02 * two.expected_max_nm + 0.05);
}

TEST(PlantTerrainTest, APushGivesTheRobotItsMomentum) {
  // No gravity and no ground contact (the robot floats 1 m up): a 100 N push along +y for 0.1 s
  // gives the whole robot 10 N s, whatever its joints do, and nothing after the pulse.
  const wbc::Model& model = Robot().model;
  SimWorldParams p;
  p.gravity_W.setZero();
  p.base_pulses = {WrenchPulse{.time_s = 0.05,
                               .duration_s = 0.1,
                               .force_W_n = Eigen::Vector3d(0.0, 100.0, 0.0),
                               .point_B_m = Eigen::Vector3d(0.3, 0.0, 0.1)}};
  SimWorld world(model, p);
  Eigen::VectorXd q = model.NeutralConfiguration();
  q(2) = 1.0;
  world.SetState(q, Eigen::VectorXd::Zero(model.nv()));
  wbc::Workspace ws(model);
  Eigen::VectorXd qs, vs;
  const auto com = [&] {
    world.GetState(&qs, &vs);
    return wbc::ComputeCenterOfMass(model, qs, wbc::BodySubset::kWholeRobot, &ws);
  };
  const Eigen::Vector3d c0 = com();
  for (int k = 0; k < 200; ++k) world.Step();  // 0.2 s: the pulse is over
  const Eigen::Vector3d c1 = com();
  for (int k = 0; k < 100; ++k) world.Step();
  const Eigen::Vector3d c2 = com();
  const double expected_v = 10.0 / model.total_mass();  // [m/s]
  EXPECT_NEAR((c2 - c1).y() / 0.1, expected_v, 1e-3 * expected_v);
  EXPECT_NEAR((c2 - c1).x(), 0.0, 1e-5);  // 1e-4 of the y motion: Bullet's integration
  // During the pulse the CoM moved by the ramp's integral: v (0.2 - 0.15 + 0.05) = 0.1 v.
  EXPECT_NEAR((c1 - c0).y(), 0.1 * expected_v, 0.02 * 0.1 * expected_v);  // 2 %: Euler steps
  // The force acts 0.3 m ahead of the base's centre: the yaw rate is positive (right-handed).
  EXPECT_GT(vs(2), 0.01);
}

TEST(PlantTerrainTest, TheJointLimitsHoldAnUnpoweredRobot) {
  // Zero torque from the nominal stand: without limits the knees and the arm fold past their
  // stops; with them every joint stays within its URDF range (plus the stops' softness).
  const wbc::Model& model = Robot().model;
  const Eigen::VectorXd lower = model.JointLowerLimits(), upper = model.JointUpperLimits();
  const auto worst_violation = [&](bool limits) {
    SimWorldParams p;
    p.wheel_radius_m = Robot().config.robot.wheel_radius_m;
    p.joint_limits = limits;
    SimWorld world(model, p);
    world.SetState(wbcd::test::NominalStandingQ(Robot()), Eigen::VectorXd::Zero(model.nv()));
    double worst = 0.0;
    Eigen::VectorXd q, v;
    for (int k = 0; k < 1500; ++k) {
      world.Step();
      world.GetState(&q, &v);
      const Eigen::VectorXd joints = q.tail(model.num_joints());
      worst = std::max({worst, (lower - joints).maxCoeff(), (joints - upper).maxCoeff()});
    }
    return worst;
  };
  const double free = worst_violation(false);
  const double stopped = worst_violation(true);
  std::printf("worst joint-limit violation in 1.5 s unpowered: %.4f rad free, %.4f rad stopped\n",
              free, stopped);
  EXPECT_GT(free, 0.1);
  EXPECT_LT(stopped, 0.02);
}

// The robot stands on ArmAndLegTorques and every wheel is driven with 5 N m for 0.3 s: 50 N of
// traction each at the 0.1 m radius, 0.23 g for 90 kg, well inside the world's 0.8; over a patch
// of 0.02 (4.4 N at most per wheel under its 220 N) the wheels spin and the base barely moves.
struct Traction {
  double rim_speed_m_s = 0.0;   // mean of the four wheels' r w at the end
  double base_speed_m_s = 0.0;  // base x velocity at the end
};

Traction DriveTheWheels(const std::vector<FrictionPatchParams>& patches) {
  const wbc::Model& model = Robot().model;
  const auto backend = HoldStanding(
      [&](SimWorldParams* w) { w->friction_patches = patches; }, 300,
      [](const hal::State&) -> Eigen::Vector4d { return Eigen::Vector4d::Constant(5.0); });
  Eigen::VectorXd q(model.nq()), v(model.nv());
  backend->world().GetState(&q, &v);
  Traction t;
  t.rim_speed_m_s = Robot().config.robot.wheel_radius_m * v.segment<4>(6 + 12).mean();
  t.base_speed_m_s = v(3);  // v_B x: the base barely turns in 0.3 s
  return t;
}

TEST(PlantTerrainTest, AFrictionPatchLetsTheWheelsSpin) {
  FrictionPatchParams ice;
  ice.x_start_m = -1.0;
  ice.x_end_m = 1.0;
  ice.friction = 0.02;
  FrictionPatchParams elsewhere = ice;
  elsewhere.x_start_m = 2.0;
  elsewhere.x_end_m = 3.0;
  const Traction grip = DriveTheWheels({elsewhere});
  const Traction slip = DriveTheWheels({ice});
  std::printf(
      "wheels at 5 N m for 0.3 s: rim %.3f m/s, base %.3f m/s on 0.8; rim %.3f m/s, "
      "base %.3f m/s on a 0.02 patch\n",
      grip.rim_speed_m_s, grip.base_speed_m_s, slip.rim_speed_m_s, slip.base_speed_m_s);
  EXPECT_GT(grip.base_speed_m_s, 0.1);
  EXPECT_NEAR(grip.rim_speed_m_s, grip.base_speed_m_s, 0.05 * grip.base_speed_m_s + 0.01);
  EXPECT_GT(slip.rim_speed_m_s, 5.0 * slip.base_speed_m_s);
}

// With the plant keys on (joint limits, a payload, a friction patch under the robot and pushes
// through the run) Write allocates nothing after Bullet's warm-up, as on the ideal robot
// (sim_backend_test): the limit rows are there from the first step, and the pushes and the
// patch only set numbers.
TEST(PlantTerrainTest, WriteDoesNotAllocateWithThePlantKeysOn) {
  if (!wbcd::test::NoAllocGuard::Available()) GTEST_SKIP() << "allocations cannot be counted";
  const wbc::Model& model = Robot().model;
  wbcd::sim::SimBackendParams p;
  p.initial_q = wbcd::test::NominalStandingQ(Robot());
  p.world.wheel_radius_m = Robot().config.robot.wheel_radius_m;
  p.world.joint_limits = true;
  p.world.plant.payload_mass_kg = 1.0;
  p.world.friction_patches.resize(1);
  p.world.friction_patches[0].x_start_m = -1.0;
  p.world.friction_patches[0].x_end_m = 1.0;
  for (double t : {0.2, 0.7, 1.2}) {
    p.world.base_pulses.push_back(
        WrenchPulse{.time_s = t, .duration_s = 0.1, .force_W_n = Eigen::Vector3d(0.0, 50.0, 0.0)});
  }
  wbcd::sim::SimBackend backend(model, p);
  backend.Configure();
  backend.Activate();
  const Eigen::VectorXd q_nom = p.initial_q.tail(model.num_joints());
  hal::State s = backend.MakeState();
  hal::Command cmd = backend.MakeCommand();
  std::int64_t warm_up_allocs = 0, steady_allocs = 0;
  for (int k = 0; k < 1500; ++k) {
    ASSERT_EQ(backend.Read(0, &s), hal::IoStatus::kOk);
    cmd.joint_torque.noalias() = 2000.0 * (q_nom - s.joint_position);
    cmd.joint_torque.noalias() -= 60.0 * s.joint_velocity;
    wbcd::test::NoAllocGuard guard;
    ASSERT_EQ(backend.Write(0, cmd), hal::IoStatus::kOk);
    (k < 500 ? warm_up_allocs : steady_allocs) += guard.count();
  }
  std::printf("allocations with the plant keys on: Write %lld in ticks 0-499, %lld in 500-1499\n",
              static_cast<long long>(warm_up_allocs), static_cast<long long>(steady_allocs));
  EXPECT_EQ(steady_allocs, 0);
}

}  // namespace
