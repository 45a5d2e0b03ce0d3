// The hand's unknown load (wbc/controller/hand_load.h; docs/controller.md, "The hand's unknown
// load"): the estimate's integration, bounds and holding, and the wrench it tells the dynamics.

#include "wbc/controller/hand_load.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "daemon/config/config.h"
#include "wbc/controller/hand_force.h"
#include "wbc/controller/tasks.h"
#include "wbc/dynamics/configuration.h"
#include "wbc/dynamics/jacobians.h"
#include "wbc/dynamics/kinematics.h"
#include "wbc/dynamics/standing_posture.h"
#include "wbc/dynamics/workspace.h"

namespace {

constexpr double kDt = 0.001;

wbc::HandLoadParams Params() {
  wbc::HandLoadParams p;
  p.force_gain = 200.0;
  p.moment_gain = 0.5;
  p.max_force_n = 40.0;
  p.max_moment_nm = 4.0;
  p.learn_max_error_m = 0.05;
  p.learn_max_rotation_rad = 0.5;
  return p;
}

TEST(HandLoadEstimate, IntegratesTheErrorIntoTheLoadThatMakesIt) {
  wbc::HandLoadEstimate load(Params(), kDt);
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  // The hand 1 cm below its reference and turned by -0.02 rad about x from it: a load that
  // pulls it down (a force along -z) and turns it about -x (a moment along -x).
  const Eigen::Vector3d e_pos(0.0, 0.0, 0.01), e_rot(0.02, 0.0, 0.0);
  for (int k = 0; k < 100; ++k) load.Update(I, e_rot, e_pos, Eigen::Vector3d::Zero(), true);
  // The error beyond the dead bands (wbc::kLoadDeadBandM, kLoadDeadBandRad).
  EXPECT_NEAR(load.force().z(), -200.0 * (0.01 - wbc::kLoadDeadBandM) * 100 * kDt, 1e-12);
  EXPECT_NEAR(load.force().head<2>().norm(), 0.0, 1e-15);
  EXPECT_NEAR(load.moment().x(), -0.5 * (0.02 - wbc::kLoadDeadBandRad) * 100 * kDt, 1e-12);
  // Within them: a tracking lag, nothing learned.
  wbc::HandLoadEstimate lag(Params(), kDt);
  for (int k = 0; k < 1000; ++k) {
    lag.Update(I, Eigen::Vector3d(0.0, 0.009, 0.0), Eigen::Vector3d(0.0015, 0.0, 0.0),
               Eigen::Vector3d::Zero(), true);
  }
  EXPECT_EQ(lag.force().norm() + lag.moment().norm(), 0.0);
}

TEST(HandLoadEstimate, IsBoundedHeldAndFrozenAlongTheForceAxis) {
  wbc::HandLoadEstimate load(Params(), kDt);
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  // Along the force row's axis the error is the contact's: nothing is learned.
  for (int k = 0; k < 1000; ++k) load.Update(I, Eigen::Vector3d::Zero(), 0.05 * y, y, true);
  EXPECT_EQ(load.force().norm(), 0.0);
  // Beyond the learning bands (0.05 m, 0.5 rad) the error is a reference not reached yet.
  for (int k = 0; k < 1000; ++k) {
    load.Update(I, Eigen::Vector3d(0.4, 0.4, 0.0), Eigen::Vector3d(0.04, 0.0, 0.04),
                Eigen::Vector3d::Zero(), true);
  }
  EXPECT_EQ(load.force().norm() + load.moment().norm(), 0.0);
  // An error within them for long: the estimate stops at its bounds.
  for (int k = 0; k < 100000; ++k) {
    load.Update(I, Eigen::Vector3d(0.3, 0.3, 0.0), Eigen::Vector3d(0.03, 0.0, 0.03),
                Eigen::Vector3d::Zero(), true);
  }
  EXPECT_NEAR(load.force().norm(), 40.0, 1e-9);
  EXPECT_NEAR(load.moment().norm(), 4.0, 1e-9);
  // Held (in contact): the force stays, the moment turns with the hand (it is the hand's).
  const Eigen::Vector3d F = load.force(), M = load.moment();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitZ()).matrix();
  load.Update(R, Eigen::Vector3d(1.0, 0.0, 0.0), Eigen::Vector3d(1.0, 0.0, 0.0),
              Eigen::Vector3d::Zero(), false);
  EXPECT_TRUE(load.force().isApprox(F, 1e-15));
  EXPECT_TRUE(load.moment().isApprox(R * M, 1e-12));
  load.Reset();
  EXPECT_EQ(load.force().norm() + load.moment().norm(), 0.0);
}

// HandForce puts the estimate into its generalized force with no force row: tau . v must be the
// load's power, F . v_E + M . w_E, by central differences of E's pose along q (+) v t.
TEST(HandLoadEstimate, TheDynamicsAreToldTheWrenchAtTheHand) {
  const wbcd::LoadedRobot loaded =
      wbcd::LoadConfigAndModel(std::string(WBCD_SOURCE_DIR) + "/config/wbcd.yaml");
  const wbc::Model& model = loaded.model;
  const int frame = model.FindFrame(loaded.config.robot.end_effector_frame);
  wbc::HandForce hand(model, frame, loaded.config.controller.hand_force, Params(), kDt);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  wbc::ControllerState state;
  state.q = wbc::StandingConfiguration(model, loaded.config.robot.nominal_posture,
                                       loaded.config.robot.wheel_radius_m);
  state.v = Eigen::VectorXd(model.nv());
  for (Eigen::Index i = 0; i < state.v.size(); ++i) state.v(i) = u(rng);
  wbc::Workspace ws(model);
  wbc::ForwardKinematics(model, state.q, state.v, &ws);
  const wbc::RigidTransform X_WE = wbc::FramePose(model, ws, frame);
  wbc::ControllerReference ref;  // kNone: no force row
  ref.p_WE = X_WE.translation() + Eigen::Vector3d(0.01, -0.02, 0.03);
  ref.R_WE = Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d(1, 2, 3).normalized()) *
                                X_WE.rotation());
  // Learned with the hand at rest (it learns from a steady error only), told with it moving.
  wbc::ControllerState resting = state;
  resting.v.setZero();
  for (int k = 0; k < 500; ++k) hand.Update(model, ws, resting, ref);
  hand.Update(model, ws, state, ref);
  const Eigen::Vector3d F = hand.load().force(), M = hand.load().moment();
  ASSERT_GT(F.norm(), 1.0);
  ASSERT_GT(M.norm(), 0.01);
  const auto pose_at = [&](double t) {
    Eigen::VectorXd q(state.q.size());
    wbc::Integrate(model, state.q, state.v, t, q);
    wbc::Workspace w(model);
    wbc::ForwardKinematics(model, q, &w);
    return wbc::FramePose(model, w, frame);
  };
  const double h = 1e-6;
  const wbc::RigidTransform Xp = pose_at(h), Xm = pose_at(-h);
  const Eigen::Vector3d v_E = (Xp.translation() - Xm.translation()) / (2.0 * h);
  const Eigen::Vector3d w_E = wbc::RotationError(Xp.rotation(), Xm.rotation()) / (2.0 * h);
  EXPECT_NEAR(hand.generalized_force().dot(state.v), F.dot(v_E) + M.dot(w_E),
              1e-6 * (1.0 + F.norm()));
}

// HandForce lets the estimate learn only what a load makes: not while the reference accelerates,
// not while the hand moves off its reference's velocity, not near a joint limit of the hand's
// chain, not while the force row pushes on a contact.
TEST(HandLoadEstimate, HandForceLearnsOnlyAStaticErrorOfAFreeHand) {
  const wbcd::LoadedRobot loaded =
      wbcd::LoadConfigAndModel(std::string(WBCD_SOURCE_DIR) + "/config/wbcd.yaml");
  const wbc::Model& model = loaded.model;
  const int frame = model.FindFrame(loaded.config.robot.end_effector_frame);
  wbc::HandLoadParams params = Params();
  params.learn_min_limit_distance_rad = 0.1;
  wbc::ControllerState state;
  state.q = wbc::StandingConfiguration(model, loaded.config.robot.nominal_posture,
                                       loaded.config.robot.wheel_radius_m);
  state.v = Eigen::VectorXd::Zero(model.nv());
  const wbc::ControllerReference ref;
  // 100 ticks with the hand 2 cm below its reference (placed from the state's own hand pose).
  const auto learned = [&](const wbc::ControllerState& s, wbc::ControllerReference r) {
    wbc::HandForce hand(model, frame, loaded.config.controller.hand_force, params, kDt);
    wbc::Workspace w(model);
    wbc::ForwardKinematics(model, s.q, s.v, &w);
    const wbc::RigidTransform X = wbc::FramePose(model, w, frame);
    r.p_WE = X.translation() + Eigen::Vector3d(0.0, 0.0, 0.02);
    r.R_WE = Eigen::Quaterniond(X.rotation());
    for (int k = 0; k < 100; ++k) hand.Update(model, w, s, r);
    return hand.load().force().norm();
  };
  EXPECT_GT(learned(state, ref), 0.3);  // 200 N/(m s) x 1.8 cm x 0.1 s
  wbc::ControllerReference accelerating = ref;
  accelerating.a_WE = Eigen::Vector3d(0.0, 2.0 * wbc::kLoadLearnMaxAccel, 0.0);
  EXPECT_EQ(learned(state, accelerating), 0.0);
  wbc::ControllerReference turning = ref;
  turning.dw_WE = Eigen::Vector3d(0.0, 0.0, 2.0 * wbc::kLoadLearnMaxAngularAccel);
  EXPECT_EQ(learned(state, turning), 0.0);
  // The hand moving off its reference's velocity (a transient): 0.5 m/s of the first arm joint.
  const wbc::Body& arm_1 = model.bodies()[static_cast<std::size_t>(model.FindJoint("arm_1"))];
  wbc::ControllerState swinging = state;
  swinging.v(arm_1.v_index) = 2.0;
  EXPECT_EQ(learned(swinging, ref), 0.0);
  // An arm joint 0.05 rad inside its upper limit (arm_1, the chain's root).
  wbc::ControllerState at_limit = state;
  at_limit.q(arm_1.q_index) = arm_1.limits.upper - 0.05;
  EXPECT_EQ(learned(at_limit, ref), 0.0);
  // The force row pushing on a contact (the measured push above kContactPushN).
  wbc::ControllerReference pushing = ref;
  pushing.hand_force_mode = wbc::HandForceMode::kRegulate;
  pushing.hand_force_axis_W = Eigen::Vector3d::UnitY();
  pushing.hand_force_n = 5.0;
  wbc::ControllerState touching = state;
  touching.hand_force_measured = true;
  touching.hand_force_W = Eigen::Vector3d(0.0, -5.0, 0.0);
  EXPECT_EQ(learned(touching, pushing), 0.0);
  touching.hand_force_W.setZero();  // the row on, no contact yet: it learns off the axis
  EXPECT_GT(learned(touching, pushing), 0.3);
}

}  // namespace
