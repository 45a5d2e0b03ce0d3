// wbc::Controller on the TowrISIR model: the torque of each formulation, applied to the true
// constrained dynamics (solved here independently as one KKT system), reproduces compatible
// task references and the predicted contact forces; bad input gives the safe torque; limits
// and the friction pyramid hold on random states; the tick allocates nothing.

#include "wbc/controller/controller.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <random>
#include <tuple>

#include "daemon/config/config.h"
#include "test/support/no_alloc_guard.h"
#include "wbc/dynamics/centroidal.h"
#include "wbc/dynamics/crba.h"
#include "wbc/dynamics/jacobians.h"
#include "wbc/dynamics/kinematics.h"
#include "wbc/dynamics/rnea.h"
#include "wbc/dynamics/standing_posture.h"
#include "wbc/dynamics/wheel_contact.h"
#include "wbc/qp/ipopt_solver.h"
#include "wbc/qp/qp_file.h"

namespace {

const std::string kConfig = std::string(WBCD_SOURCE_DIR) + "/config/wbcd.yaml";

struct Robot {
  wbcd::LoadedRobot loaded = wbcd::LoadConfigAndModel(kConfig);
  const wbc::Model& model = loaded.model;

  wbc::ControllerSetup Setup(wbc::Formulation formulation, bool feedforward_only) const {
    wbc::ControllerSetup setup;
    setup.config = loaded.config.controller;
    setup.config.formulation = formulation;
    setup.wheel_radius_m = loaded.config.robot.wheel_radius_m;
    setup.end_effector_frame = loaded.config.robot.end_effector_frame;
    if (feedforward_only) {
      // Three tasks of the paper (K = 3), no gains: xdd* is exactly the feed-forward.
      setup.config.regularization = 1e-11;
      std::vector<wbc::TaskConfig> tasks;
      for (const wbc::TaskConfig& t : setup.config.tasks) {
        if (t.type == "posture") continue;
        wbc::TaskConfig c = t;
        c.kp.setZero();
        c.kd.setZero();
        // Equal weights: compatible references are reached whatever the weights, and equal ones
        // keep the 1e-6 checks below free of the conditioning a 100:1 ratio adds.
        c.weight.setOnes();
        tasks.push_back(c);
      }
      setup.config.tasks = tasks;
      // No load estimate: it would turn the pose error into a wrench on the hand (hand_load.h)
      // that the forward dynamics these tests compare against do not have.
      setup.config.hand_load = wbc::HandLoadParams{};
    }
    return setup;
  }

  Eigen::VectorXd NominalQ() const {
    Eigen::VectorXd q = wbc::StandingConfiguration(model, loaded.config.robot.nominal_posture,
                                                   loaded.config.robot.wheel_radius_m);
    return q;
  }
};

// The constrained dynamics (2) with (6), as one linear system:
//   [M  -Jc'] [qdd]   [S' tau - h ]
//   [Jc   0 ] [Fc ] = [-Jcd qd    ]
struct TrueDynamics {
  Eigen::VectorXd qdd;
  Eigen::VectorXd Fc;
};

TrueDynamics SolveConstrained(const wbc::Model& model, const Eigen::VectorXd& q,
                              const Eigen::VectorXd& v, const Eigen::VectorXd& tau) {
  wbc::Workspace ws(model);
  const int n = model.nv();
  wbc::ForwardKinematics(model, q, v, &ws);
  const Eigen::MatrixXd M = wbc::CrbaAtPlacements(model, &ws);
  const Eigen::VectorXd h = wbc::NonlinearEffectsAtKinematics(model, &ws);
  Eigen::MatrixXd Jc(12, n);
  Eigen::VectorXd Jcd_qd(12);
  const char* wheels[4] = {"lf_wheel", "rf_wheel", "lh_wheel", "rh_wheel"};
  for (int k = 0; k < 4; ++k) {
    const int body = model.FindJoint(wheels[k]);
    Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, n);
    wbc::WheelContactJacobian(model, ws, body, 0.1, J);
    Jc.middleRows(3 * k, 3) = J;
    Jcd_qd.segment<3>(3 * k) = wbc::WheelContactJdotV(model, ws, body, 0.1);
  }
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + 12, n + 12);
  K.topLeftCorner(n, n) = M;
  K.topRightCorner(n, 12) = -Jc.transpose();
  K.bottomLeftCorner(12, n) = Jc;
  Eigen::VectorXd rhs(n + 12);
  rhs.head(n) = -h;
  rhs.segment(6, n - 6) += tau;
  rhs.tail(12) = -Jcd_qd;
  const Eigen::VectorXd x = K.fullPivLu().solve(rhs);
  return {x.head(n), x.tail(12)};
}

}  // namespace

namespace wbcd::test {
// Jcd qd of the four wheels, stacked LF RF LH RH, from the dynamics library.
Eigen::VectorXd ContactJdotV(const wbc::Model& model, const Eigen::VectorXd& q,
                             const Eigen::VectorXd& v) {
  wbc::Workspace ws(model);
  wbc::ForwardKinematics(model, q, v, &ws);
  Eigen::VectorXd out(12);
  const char* wheels[4] = {"lf_wheel", "rf_wheel", "lh_wheel", "rh_wheel"};
  for (int k = 0; k < 4; ++k) {
    out.segment<3>(3 * k) = wbc::WheelContactJdotV(model, ws, model.FindJoint(wheels[k]), 0.1);
  }
  return out;
}
// v projected onto the flat-ground rolling constraint of the four wheels (Jc v = 0).
Eigen::VectorXd OnFlatContacts(const wbc::Model& model, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& v) {
  wbc::Workspace ws(model);
  wbc::ForwardKinematics(model, q, &ws);
  Eigen::MatrixXd Jc(12, model.nv());
  Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, model.nv());
  const char* wheels[4] = {"lf_wheel", "rf_wheel", "lh_wheel", "rh_wheel"};
  for (int k = 0; k < 4; ++k) {
    wbc::WheelContactJacobian(model, ws, model.FindJoint(wheels[k]), 0.1, J);
    Jc.middleRows<3>(3 * k) = J;
  }
  const Eigen::VectorXd out = v - Jc.transpose() * (Jc * Jc.transpose()).ldlt().solve(Jc * v);
  return out;
}
}  // namespace wbcd::test

namespace {

// Each formulation with either choice of the com task's angular rows (tasks.h: ComAngular).
class FormulationTest
    : public ::testing::TestWithParam<std::tuple<wbc::Formulation, wbc::ComAngular>> {};

TEST_P(FormulationTest, TorqueReproducesCompatibleTaskAccelerations) {
  const Robot robot;
  const wbc::Model& model = robot.model;
  const auto [formulation, com_angular] = GetParam();
  wbc::ControllerSetup setup = robot.Setup(formulation, /*feedforward_only=*/true);
  ASSERT_EQ(setup.config.tasks.front().type, "com");
  setup.config.tasks.front().com_angular = com_angular;
  wbc::Controller controller(model, setup);
  wbc::ControllerState state = controller.MakeState();
  state.q = robot.NominalQ();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (int i = 0; i < model.nv(); ++i) state.v(i) = u(rng);
  // Velocities that keep the wheels rolling on the ground (Jc v = 0): the flat ground of the
  // true dynamics below is then also the controller's estimate (wheel_terrain.h).
  state.v = wbcd::test::OnFlatContacts(model, state.q, state.v);
  wbc::ControllerReference ref = controller.MakeReference();
  ref.a_WG = Eigen::Vector3d(0.3, -0.1, 0.2);
  ref.qdd_wheel = Eigen::Vector4d(2.0, 2.5, 1.5, 3.0);
  ref.a_WE = Eigen::Vector3d(0.2, 0.1, -0.1);
  ref.dw_WE = Eigen::Vector3d(0.1, -0.2, 0.1);
  wbc::ControllerOutput out = controller.MakeOutput();
  ASSERT_EQ(controller.Update(state, ref, &out), wbc::ControllerStatus::kOk)
      << wbc::qp::ToString(out.qp_status) << " " << wbc::ToString(out.status) << " "
      << wbc::qp::ToString(out.qp_input_error);

  const TrueDynamics truth = SolveConstrained(model, state.q, state.v, out.tau);
  // Task accelerations from the dynamics library, independent of the controller's task code.
  wbc::Workspace ws(model);
  wbc::ForwardKinematics(model, state.q, state.v, &ws);
  wbc::CrbaAtPlacements(model, &ws);
  wbc::Centroidal G(model);
  wbc::ComputeCentroidal(model, ws, wbc::BodySubset::kQuadruped, &G);
  // The angular rows' reference is 0: the base's angular acceleration (base axes, v's first
  // three) or the rate of the quadruped's average angular velocity.
  const Eigen::Vector3d w_dot = com_angular == wbc::ComAngular::kBaseOrientation
                                    ? Eigen::Vector3d(truth.qdd.head<3>())
                                    : G.J_G.topRows<3>() * truth.qdd + G.JGdot_v.head<3>();
  const Eigen::Vector3d a_G = G.J_com_W * truth.qdd + G.a_WG_bias;
  EXPECT_LT(w_dot.norm(), 1e-6) << w_dot.transpose();
  EXPECT_LT((a_G - ref.a_WG).norm(), 1e-6) << a_G.transpose();
  const char* wheels[4] = {"lf_wheel", "rf_wheel", "lh_wheel", "rh_wheel"};
  for (int k = 0; k < 4; ++k) {
    const int v = model.body(model.FindJoint(wheels[k])).v_index;
    EXPECT_NEAR(truth.qdd(v), ref.qdd_wheel(k), 1e-6) << wheels[k];
  }
  const wbc::Frame& ee = model.frames()[static_cast<std::size_t>(model.FindFrame("arm_ee"))];
  wbc::Matrix6Xd J(6, model.nv());
  wbc::FrameJacobian(model, ws, ee.body, ee.X_BF, wbc::JacobianFrame::kMixed, J);
  const Eigen::Matrix<double, 6, 1> a_E =
      J * truth.qdd + wbc::FrameJdotV(model, ws, ee.body, ee.X_BF, wbc::JacobianFrame::kMixed);
  EXPECT_LT((a_E.head<3>() - ref.dw_WE).norm(), 1e-6) << a_E.transpose();
  EXPECT_LT((a_E.tail<3>() - ref.a_WE).norm(), 1e-6) << a_E.transpose();
  // The controller's own prediction of qdd (11) is the true one, so its contact accelerations
  // Jc qdd + Jcd qd are zero like the KKT solution's; the predicted contact forces are the true
  // ones, eq. (9).
  const Eigen::VectorXd qdd_predicted =
      controller.contacts().Aq_T() * out.tau_qp + Eigen::VectorXd(controller.contacts().Bq());
  EXPECT_LT((qdd_predicted - truth.qdd).norm(), 1e-8 * (1.0 + truth.qdd.norm()));
  const Eigen::VectorXd contact_acceleration =
      controller.contacts().Jc() * truth.qdd + wbcd::test::ContactJdotV(model, state.q, state.v);
  EXPECT_LT(contact_acceleration.norm(), 1e-9);
  EXPECT_LT((out.contact_force - truth.Fc).norm(), 1e-8 * truth.Fc.norm())
      << out.contact_force.transpose() << "\n"
      << truth.Fc.transpose();
}

INSTANTIATE_TEST_SUITE_P(
    AllFormulations, FormulationTest,
    ::testing::Combine(
        ::testing::Values(wbc::Formulation::kNullspaceOpspace,
                          wbc::Formulation::kNullspaceJointspace, wbc::Formulation::kWeighted,
                          wbc::Formulation::kHierarchical),
        ::testing::Values(wbc::ComAngular::kBaseOrientation, wbc::ComAngular::kMomentum)),
    [](const auto& info) {
      return std::string(wbc::ToString(std::get<0>(info.param))) +
             (std::get<1>(info.param) == wbc::ComAngular::kMomentum ? "_momentum" : "");
    });

TEST(Controller, WheelImpedanceIsTheWheelTaskInsideTheQp) {
  // Eq. (27) lives in the wheels task (docs/controller.md, "Eq. (27): the wheel impedance"): the
  // true wheel accelerations of the written torque are qdd^d + kp (q^d - q) + kd (qd^d - qd),
  // the CoM's are its reference's, with the contact forces those the QP kept in the pyramid.
  const Robot robot;
  const wbc::Model& model = robot.model;
  wbc::ControllerSetup setup = robot.Setup(wbc::Formulation::kNullspaceOpspace, true);
  ASSERT_EQ(setup.config.tasks[1].type, "wheels");
  setup.config.tasks[1].kp.setConstant(20.0);
  setup.config.tasks[1].kd.setConstant(2.0);
  wbc::Controller controller(model, setup);
  wbc::ControllerState state = controller.MakeState();
  state.q = robot.NominalQ();
  const char* wheels[4] = {"lf_wheel", "rf_wheel", "lh_wheel", "rh_wheel"};
  Eigen::Vector4d q_wheel, qd_wheel;
  for (int k = 0; k < 4; ++k) {
    const wbc::Body& wheel = model.body(model.FindJoint(wheels[k]));
    state.v(wheel.v_index) = 0.1 * (k + 1);  // the wheels turn; the base is still
    q_wheel(k) = state.q(wheel.q_index);
    qd_wheel(k) = state.v(wheel.v_index);
  }
  wbc::ControllerReference ref = controller.MakeReference();
  ref.q_wheel = q_wheel + Eigen::Vector4d(0.2, -0.1, 0.3, 0.05);  // the wheels lag
  ref.qd_wheel = Eigen::Vector4d(0.5, 0.5, 0.5, 0.5);
  ref.qdd_wheel = Eigen::Vector4d(1.0, 1.0, 1.0, 1.0);
  ref.a_WG = Eigen::Vector3d(0.1, 0.0, 0.0);
  wbc::ControllerOutput out = controller.MakeOutput();
  ASSERT_EQ(controller.Update(state, ref, &out), wbc::ControllerStatus::kOk);
  EXPECT_LT((out.tau - out.tau_qp).norm(), 1e-9);  // nothing is added after the QP
  const TrueDynamics truth = SolveConstrained(model, state.q, state.v, out.tau);
  for (int k = 0; k < 4; ++k) {
    const int v = model.body(model.FindJoint(wheels[k])).v_index;
    // The P term's error is clamped (tasks.h): 0.2 and 0.3 rad act as 0.1.
    const double e = std::clamp(ref.q_wheel(k) - q_wheel(k), -wbc::kWheelMaxAngleErrorRad,
                                wbc::kWheelMaxAngleErrorRad);
    const double want = ref.qdd_wheel(k) + 20.0 * e + 2.0 * (ref.qd_wheel(k) - qd_wheel(k));
    EXPECT_NEAR(truth.qdd(v), want, 1e-6) << wheels[k];
  }
  EXPECT_LT((out.contact_force - truth.Fc).norm(), 1e-8 * truth.Fc.norm());
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d f = truth.Fc.segment<3>(3 * k);
    const double mu = setup.config.friction_mu / std::sqrt(2.0);
    EXPECT_LE(std::abs(f.x()), mu * f.z() + 1e-6) << wheels[k];
    EXPECT_LE(std::abs(f.y()), mu * f.z() + 1e-6) << wheels[k];
  }
}

TEST(Controller, AnyTickCanDumpItsQpAsAnInstanceFile) {
  const Robot robot;
  wbc::Controller controller(robot.model, robot.Setup(wbc::Formulation::kNullspaceOpspace, false));
  wbc::ControllerState state = controller.MakeState();
  state.q = robot.NominalQ();
  wbc::ControllerReference ref = controller.MakeReference();
  ref.posture = robot.loaded.config.robot.nominal_posture;
  ref.p_WG = Eigen::Vector3d(0.05, 0.0, 0.47);
  wbc::ControllerOutput out = controller.MakeOutput();
  ASSERT_EQ(controller.Update(state, ref, &out), wbc::ControllerStatus::kOk);
  const std::string path = ::testing::TempDir() + "/tick.qp";
  controller.WriteLastQp(path);
  const wbc::qp::QpProblem problem = wbc::qp::ReadQpFile(path);
  wbc::qp::ActiveSetSolver solver(problem.dims());
  wbc::qp::QpResult result(problem.dims());
  ASSERT_EQ(solver.Solve(problem, &result), wbc::qp::QpStatus::kOptimal);
  const Eigen::VectorXd tau = result.x.cwiseProduct(controller.last_scale());
  EXPECT_LT((tau - out.tau_qp).norm(), 1e-9 * (1.0 + out.tau_qp.norm()));
  // The reference solver on the problem in torques agrees with the tick's torque.
  const wbc::qp::QpProblem in_torques = controller.LastProblemInTorques();
  wbc::qp::IpoptSolver ipopt(in_torques.dims());
  wbc::qp::QpResult reference(in_torques.dims());
  ASSERT_EQ(ipopt.Solve(in_torques, &reference), wbc::qp::QpStatus::kOptimal);
  EXPECT_LT((reference.x - out.tau_qp).norm(), 1e-4 * (1.0 + out.tau_qp.norm()))
      << reference.x.transpose() << "\n"
      << out.tau_qp.transpose();
}

TEST(Controller, InfeasibleQpReportsAndFallsBackTowardsDamping) {
  // Every wheel must push at least 5 kN: 20 kN on a 90 kg robot, an upward acceleration of about
  // 210 m/s^2 that the joint torque limits (250 N m at the knees) cannot give. The QP is
  // infeasible; the torque is the last good one moving towards the damping torque, never the
  // solver's iterate.
  const Robot robot;
  wbc::ControllerSetup setup = robot.Setup(wbc::Formulation::kNullspaceOpspace, false);
  wbc::Controller good(robot.model, setup);
  setup.config.normal_force_min_n = 5000.0;
  setup.config.normal_force_max_n = 6000.0;
  wbc::Controller controller(robot.model, setup);
  wbc::ControllerState state = controller.MakeState();
  state.q = robot.NominalQ();
  state.v.tail(robot.model.num_joints()).setConstant(0.5);
  wbc::ControllerReference ref = controller.MakeReference();
  ref.posture = robot.loaded.config.robot.nominal_posture;
  wbc::ControllerOutput out = controller.MakeOutput();
  Eigen::VectorXd damping(robot.model.num_joints());
  controller.DampingTorque(state, damping);
  double previous_distance = std::numeric_limits<double>::infinity();
  for (int tick = 1; tick <= 200; ++tick) {
    ASSERT_EQ(controller.Update(state, ref, &out), wbc::ControllerStatus::kQpFailed) << tick;
    EXPECT_EQ(out.qp_status, wbc::qp::QpStatus::kInfeasible);
    EXPECT_EQ(out.consecutive_failures, tick);
    ASSERT_TRUE(out.tau.allFinite());
    const double distance = (out.tau - damping).norm();
    EXPECT_LE(distance, previous_distance + 1e-12);
    previous_distance = distance;
  }
  // 0.95^200 = 3.5e-5 of the way left.
  EXPECT_LT(previous_distance, 1e-3 * (1.0 + damping.norm()));
  // The same state is fine with the configured band.
  EXPECT_EQ(good.Update(state, ref, &out), wbc::ControllerStatus::kOk);
}

TEST(Controller, BadInputGivesTheSafeTorque) {
  const Robot robot;
  wbc::Controller controller(robot.model, robot.Setup(wbc::Formulation::kNullspaceOpspace, false));
  wbc::ControllerState state = controller.MakeState();
  state.q = robot.NominalQ();
  state.v.setConstant(0.1);
  wbc::ControllerReference ref = controller.MakeReference();
  ref.posture = robot.loaded.config.robot.nominal_posture;
  wbc::ControllerOutput out = controller.MakeOutput();
  Eigen::VectorXd damping(robot.model.num_joints());
  controller.DampingTorque(state, damping);

  wbc::ControllerState nan_state = state;
  nan_state.q(10) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(controller.Update(nan_state, ref, &out), wbc::ControllerStatus::kInvalidInput);
  EXPECT_TRUE(out.tau.isApprox(damping));

  wbc::ControllerState bad_quaternion = state;
  bad_quaternion.q.segment<4>(3) << 0.0, 0.0, 0.0, 2.0;
  EXPECT_EQ(controller.Update(bad_quaternion, ref, &out), wbc::ControllerStatus::kInvalidInput);

  wbc::ControllerState beyond_limit = state;
  beyond_limit.q(7 + 2) = 3.5;  // lf_kfe far above its upper limit of 0 rad
  EXPECT_EQ(controller.Update(beyond_limit, ref, &out), wbc::ControllerStatus::kInvalidInput);

  wbc::ControllerReference nan_ref = ref;
  nan_ref.p_WE.x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(controller.Update(state, nan_ref, &out), wbc::ControllerStatus::kInvalidInput);
  EXPECT_TRUE(out.tau.isApprox(damping));
  EXPECT_EQ(out.consecutive_failures, 4);

  EXPECT_EQ(controller.Update(state, ref, &out), wbc::ControllerStatus::kOk);
  EXPECT_EQ(out.consecutive_failures, 0);
}

TEST(Controller, TorqueLimitsAndFrictionPyramidHoldOnRandomStates) {
  const Robot robot;
  const wbc::Model& model = robot.model;
  wbc::Controller controller(model, robot.Setup(wbc::Formulation::kNullspaceOpspace, false));
  wbc::ControllerState state = controller.MakeState();
  wbc::ControllerReference ref = controller.MakeReference();
  wbc::ControllerOutput out = controller.MakeOutput();
  const Eigen::VectorXd tau_max = model.JointEffortLimits();
  int slipping_ticks = 0;
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int ok = 0;
  int failed = 0;
  int tilted = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    state.q = robot.NominalQ();
    for (int j = 0; j < model.num_joints(); ++j) {
      const wbc::Body& b = model.body(j + 1);
      double q = state.q(7 + j) + 0.15 * u(rng);
      if (std::isfinite(b.limits.lower)) q = std::clamp(q, b.limits.lower, b.limits.upper);
      state.q(7 + j) = q;
    }
    for (int i = 0; i < model.nv(); ++i) state.v(i) = 0.3 * u(rng);
    ref.posture = robot.loaded.config.robot.nominal_posture;
    ref.p_WG = Eigen::Vector3d(0.05 * u(rng), 0.05 * u(rng), 0.4735 + 0.03 * u(rng));
    ref.v_WG = Eigen::Vector3d(1.0, 0.0, 0.0);
    ref.qd_wheel.setConstant(10.0);
    ref.p_WE = Eigen::Vector3d(0.8 + 0.1 * u(rng), 0.2 * u(rng), 0.7 + 0.1 * u(rng));
    const wbc::ControllerStatus status = controller.Update(state, ref, &out);
    if (status != wbc::ControllerStatus::kOk && failed < 3) {
      std::printf("trial %d: %s %s %s\n", trial, wbc::ToString(status),
                  wbc::qp::ToString(out.qp_status), wbc::qp::ToString(out.qp_input_error));
    }
    ASSERT_NE(status, wbc::ControllerStatus::kInvalidInput) << trial;
    ASSERT_TRUE(out.tau.allFinite()) << trial;
    for (int j = 0; j < model.num_joints(); ++j) {
      ASSERT_LE(std::abs(out.tau(j)), tau_max(j) + 1e-9) << trial << " joint " << j;
    }
    if (status != wbc::ControllerStatus::kOk) {
      ++failed;
      continue;
    }
    ++ok;
    for (int k = 0; k < 4; ++k) {
      // In the wheel's contact frame (t, b, u): the random base velocities tilt the estimated
      // normals (wheel_terrain.h), and the pyramid and band follow them.
      const Eigen::Matrix3d& R_WC = controller.contact_frame(k);
      ASSERT_LT((R_WC.transpose() * R_WC - Eigen::Matrix3d::Identity()).norm(), 1e-9);
      ASSERT_LE(std::acos(R_WC(2, 2)), wbc::WheelTerrain::kMaxTilt + 1e-9);
      const Eigen::Vector3d F = R_WC.transpose() * out.contact_force.segment<3>(3 * k);
      const double fz = F.z();
      ASSERT_GE(fz, robot.loaded.config.controller.normal_force_min_n - 1e-6) << trial;
      ASSERT_LE(fz, robot.loaded.config.controller.normal_force_max_n + 1e-6) << trial;
      // The pyramid the QP was built with: the margin and the slip scale (docs/controller.md,
      // "Margins"), never above the configured coefficient.
      const double mu = controller.constraints().EffectiveFriction(k) / std::sqrt(2.0);
      const wbc::ControllerConfig& c = robot.loaded.config.controller;
      ASSERT_LE(mu, c.friction_mu * (1.0 - c.friction_margin) / std::sqrt(2.0) + 1e-15);
      if (controller.slip().slipping(k)) {
        ++slipping_ticks;
        ASSERT_NEAR(
            mu, c.friction_mu * (1.0 - c.friction_margin) * c.slip.friction_scale / std::sqrt(2.0),
            1e-15);
      }
      ASSERT_LE(F.head<2>().lpNorm<1>(), 2.0 * mu * fz + 1e-6) << trial << " wheel " << k;
      if (std::acos(R_WC(2, 2)) > 0.05) ++tilted;
    }
  }
  std::printf("random states: %d solved, %d fell back, %d tilted contact frames\n", ok, failed,
              tilted);
  EXPECT_GT(ok, 900);
  EXPECT_GT(tilted, 100);          // the test reaches the estimated normals
  EXPECT_GT(slipping_ticks, 100);  // and the slip reaction's tighter pyramids
}

TEST(Controller, UpdateAllocatesNothing) {
  if (!wbcd::test::NoAllocGuard::Available()) GTEST_SKIP() << "sanitizer build";
  const Robot robot;
  for (const wbc::Formulation f :
       {wbc::Formulation::kNullspaceOpspace, wbc::Formulation::kNullspaceJointspace,
        wbc::Formulation::kWeighted, wbc::Formulation::kHierarchical}) {
    wbc::Controller controller(robot.model, robot.Setup(f, false));
    wbc::ControllerState state = controller.MakeState();
    state.q = robot.NominalQ();
    wbc::ControllerReference ref = controller.MakeReference();
    ref.posture = robot.loaded.config.robot.nominal_posture;
    ref.p_WG.z() = 0.48;
    wbc::ControllerOutput out = controller.MakeOutput();
    controller.Update(state, ref, &out);
    wbcd::test::NoAllocGuard guard;
    wbcd::test::SetEigenMallocAllowed(false);
    for (int i = 0; i < 50; ++i) {
      state.v(6 + i % 22) = 0.01 * i;
      // Driving over a bump: the wheels' terrain estimate runs (wheel_terrain.h).
      state.v.segment<3>(3) = Eigen::Vector3d(1.0, 0.0, 0.2 * std::sin(0.3 * i));
      // Every other tick a wheel is up: other contact sets, and tasks below the three of the
      // paper keep a rank (Algorithm 1's paths for a posture task with freedom left).
      state.wheel_in_contact = {i % 2 == 0, true, i % 4 != 1, true};
      // The hand's force row (hand_force.h): off, regulating, bounding; measured or not.
      ref.hand_force_mode = static_cast<wbc::HandForceMode>(i % 3);
      ref.hand_force_axis_W = Eigen::Vector3d::UnitY();
      ref.hand_force_n = 5.0;
      state.hand_force_measured = i % 5 != 0;
      state.hand_force_W = Eigen::Vector3d(0.1 * i, -4.0, 0.5);
      controller.Update(state, ref, &out);
    }
    state.q(0) = std::numeric_limits<double>::quiet_NaN();
    controller.Update(state, ref, &out);
    wbcd::test::SetEigenMallocAllowed(true);
    EXPECT_EQ(guard.count(), 0) << wbc::ToString(f);
  }
}

}  // namespace
