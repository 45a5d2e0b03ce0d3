// The hand's force row (wbc/controller/hand_force.h; docs/controller.md, "Force-regulated hand
// contact"): which rows it replaces, the force loop's response, the bound's fade, the fed-forward
// force's generalized force (by its power against a finite difference), and the controller's
// refusal of bad force references and measurements.

#include "wbc/controller/hand_force.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "daemon/config/config.h"
#include "wbc/controller/controller.h"
#include "wbc/dynamics/configuration.h"
#include "wbc/dynamics/jacobians.h"
#include "wbc/dynamics/kinematics.h"
#include "wbc/dynamics/standing_posture.h"

namespace {

const std::string kConfig = std::string(WBCD_SOURCE_DIR) + "/config/wbcd.yaml";
constexpr double kDt = 0.001;

struct Fixture {
  wbcd::LoadedRobot loaded = wbcd::LoadConfigAndModel(kConfig);
  const wbc::Model& model = loaded.model;
  wbc::Workspace ws{loaded.model};
  int frame = model.FindFrame(loaded.config.robot.end_effector_frame);
  wbc::HandForceParams params = loaded.config.controller.hand_force;

  Eigen::VectorXd StandingQ() const {
    return wbc::StandingConfiguration(model, loaded.config.robot.nominal_posture,
                                      loaded.config.robot.wheel_radius_m);
  }
  wbc::ControllerState State(const Eigen::VectorXd& v) const {
    wbc::ControllerState s;
    s.q = StandingQ();
    s.v = v;
    return s;
  }
  // A push of f_d [N] along +y (a wall on the left), kRegulate unless told.
  static wbc::ControllerReference Push(double f_d,
                                       wbc::HandForceMode mode = wbc::HandForceMode::kRegulate) {
    wbc::ControllerReference r;
    r.hand_force_mode = mode;
    r.hand_force_axis_W = Eigen::Vector3d::UnitY();
    r.hand_force_n = f_d;
    return r;
  }
  void Kinematics(const wbc::ControllerState& s) { wbc::ForwardKinematics(model, s.q, s.v, &ws); }
};

TEST(HandForce, ReplacesTheAxisRowOnly) {
  Fixture fx;
  wbc::HandForce hand(fx.model, fx.frame, fx.params, wbc::HandLoadParams{}, kDt);
  wbc::ControllerState state = fx.State(Eigen::VectorXd::Zero(fx.model.nv()));
  state.hand_force_measured = true;
  state.hand_force_W = Eigen::Vector3d(0.3, -2.0, 0.5);  // the wall pushes back along -y
  fx.Kinematics(state);
  wbc::ControllerReference ref = Fixture::Push(5.0);
  ref.hand_force_axis_W = Eigen::Vector3d(0.0, 1.0, 0.0);
  hand.Update(fx.model, fx.ws, state, ref);
  ASSERT_TRUE(hand.active());
  // The first tick: kf e + ki e dt, e = 5 - 2 [N]; at rest no damping.
  const double e = 3.0;
  const double a_n = fx.params.force_gain * e + fx.params.force_integral_gain * e * kDt;
  EXPECT_NEAR(hand.normal_accel(), a_n, 1e-12);
  EXPECT_NEAR(hand.measured_push_n(), 2.0, 1e-12);
  const Eigen::Vector3d a_pd(1.5, -4.0, 2.5);
  const Eigen::Vector3d shaped = hand.ShapeLinearDemand(a_pd);
  EXPECT_DOUBLE_EQ(shaped.x(), 1.5);
  EXPECT_DOUBLE_EQ(shaped.z(), 2.5);
  EXPECT_NEAR(shaped.y(), a_n, 1e-12);
  // Off: the demand passes untouched and nothing is fed forward.
  hand.Update(fx.model, fx.ws, state, wbc::ControllerReference{});
  EXPECT_FALSE(hand.active());
  EXPECT_EQ(hand.ShapeLinearDemand(a_pd), a_pd);
  EXPECT_EQ(hand.generalized_force().norm(), 0.0);
}

TEST(HandForce, TheLoopIntegratesTheForceErrorWithinItsBound) {
  Fixture fx;
  wbc::HandForce hand(fx.model, fx.frame, fx.params, wbc::HandLoadParams{}, kDt);
  wbc::ControllerState state = fx.State(Eigen::VectorXd::Zero(fx.model.nv()));
  state.hand_force_measured = true;
  state.hand_force_W = Eigen::Vector3d(0.0, -4.0, 0.0);
  fx.Kinematics(state);
  const wbc::ControllerReference ref = Fixture::Push(5.0);
  const double e = 1.0, kf = fx.params.force_gain, ki = fx.params.force_integral_gain;
  for (int k = 1; k <= 100; ++k) {
    hand.Update(fx.model, fx.ws, state, ref);
    ASSERT_NEAR(hand.normal_accel(), kf * e + ki * e * k * kDt, 1e-9) << k;
  }
  // A large error for long (in contact: 1 N of 50): the integral stops at half the a_n
  // bound, a_n at the bound.
  state.hand_force_W = Eigen::Vector3d(0.0, -1.0, 0.0);
  for (int k = 0; k < 20000; ++k) hand.Update(fx.model, fx.ws, state, Fixture::Push(50.0));
  EXPECT_NEAR(hand.normal_accel(), fx.params.max_normal_accel_m_s2, 1e-12);
  // On target: what is left is the integral, at its bound.
  state.hand_force_W = Eigen::Vector3d(0.0, -50.0, 0.0);
  for (int k = 0; k < 2000; ++k) hand.Update(fx.model, fx.ws, state, Fixture::Push(50.0));
  EXPECT_NEAR(hand.normal_accel(), 0.5 * fx.params.max_normal_accel_m_s2, 1e-6);
  // Out of contact (no push measured) the integral is held: no wind-up on the way to a wall.
  state.hand_force_W.setZero();
  for (int k = 0; k < 2000; ++k) hand.Update(fx.model, fx.ws, state, Fixture::Push(50.0));
  EXPECT_NEAR(
      hand.normal_accel(),
      std::min(kf * 50.0 + 0.5 * fx.params.max_normal_accel_m_s2, fx.params.max_normal_accel_m_s2),
      1e-6);
  state.hand_force_W.setZero();
  for (int k = 0; k < 2000; ++k) hand.Update(fx.model, fx.ws, state, Fixture::Push(1.0));
  EXPECT_NEAR(hand.normal_accel(), kf * 1.0 + 0.5 * fx.params.max_normal_accel_m_s2, 1e-6);
  // A push far above the command (a base shoved toward the wall) winds the integral back to its
  // bound; once the contact is lost its pull back is dropped, or it would carry the hand away
  // from the wall at -(bound - kf f_d) / kv (docs/results.md, "Robustness": a 300 N push on the
  // base lost the wall for the rest of the wash).
  state.hand_force_W = Eigen::Vector3d(0.0, -40.0, 0.0);
  for (int k = 0; k < 2000; ++k) hand.Update(fx.model, fx.ws, state, Fixture::Push(5.0));
  EXPECT_LT(hand.normal_accel(), 0.0);
  state.hand_force_W.setZero();  // 100 ticks: the measurement's 5 ms filter below 0.5 N
  for (int k = 0; k < 100; ++k) hand.Update(fx.model, fx.ws, state, Fixture::Push(5.0));
  EXPECT_NEAR(hand.normal_accel(), kf * 5.0, 1e-6);
  // The row off resets the integral.
  hand.Update(fx.model, fx.ws, state, wbc::ControllerReference{});
  hand.Reset();
  state.hand_force_W = Eigen::Vector3d(0.0, -4.0, 0.0);
  hand.Update(fx.model, fx.ws, state, ref);
  EXPECT_NEAR(hand.normal_accel(), kf * e + ki * e * kDt, 1e-9);
}

TEST(HandForce, TheLimitFadesThePushNearTheBound) {
  Fixture fx;
  fx.params.filter_time_s = 0.0;  // the measurement as it is
  wbc::HandForce hand(fx.model, fx.frame, fx.params, wbc::HandLoadParams{}, kDt);
  wbc::ControllerState state = fx.State(Eigen::VectorXd::Zero(fx.model.nv()));
  state.hand_force_measured = true;
  fx.Kinematics(state);
  const double f_max = 20.0;
  const Eigen::Vector3d a_pd(0.0, 3.0, 1.0);  // the impedance pushes along +y
  const auto shaped_at = [&](double push) {
    state.hand_force_W = Eigen::Vector3d(0.0, -push, 0.0);
    hand.Update(fx.model, fx.ws, state, Fixture::Push(f_max, wbc::HandForceMode::kLimit));
    return hand.ShapeLinearDemand(a_pd);
  };
  EXPECT_NEAR(shaped_at(10.0).y(), 3.0, 1e-12);  // below the margin: the impedance
  EXPECT_NEAR(shaped_at(18.0).y(), 1.5, 1e-12);  // half-way into the 4 N margin
  EXPECT_NEAR(shaped_at(20.0).y(), 0.0, 1e-12);
  EXPECT_NEAR(shaped_at(25.0).y(), -fx.params.force_gain * 5.0, 1e-12);  // pulled back
  EXPECT_NEAR(shaped_at(25.0).z(), 1.0, 1e-12);
  // Away from the contact always passes.
  state.hand_force_W = Eigen::Vector3d(0.0, -25.0, 0.0);
  hand.Update(fx.model, fx.ws, state, Fixture::Push(f_max, wbc::HandForceMode::kLimit));
  EXPECT_NEAR(hand.ShapeLinearDemand(Eigen::Vector3d(0.0, -3.0, 0.0)).y(), -3.0, 1e-12);
}

// tau_ext . v must be the power of F_ff at the contact point, a point of the hand ρ along n from
// E: F_ff . d/dt p_C, by central differences of the pose along q (+) v t.
TEST(HandForce, TheFedForwardForceActsAtTheContactPoint) {
  Fixture fx;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    wbc::HandForce hand(fx.model, fx.frame, fx.params, wbc::HandLoadParams{}, kDt);
    Eigen::VectorXd v(fx.model.nv());
    for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = u(rng);
    wbc::ControllerState state = fx.State(v);
    const Eigen::Vector3d n = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    wbc::ControllerReference ref = Fixture::Push(8.0);
    ref.hand_force_axis_W = n;
    for (const bool measured : {true, false}) {
      state.hand_force_measured = measured;
      state.hand_force_W = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 10.0;
      hand.Reset();
      fx.Kinematics(state);
      hand.Update(fx.model, fx.ws, state, ref);
      const Eigen::Vector3d F = measured ? state.hand_force_W : Eigen::Vector3d(-8.0 * n);
      // The body-fixed point of the hand at E + ρ n now.
      const wbc::RigidTransform X_WE = wbc::FramePose(fx.model, fx.ws, fx.frame);
      const Eigen::Vector3d r_E = X_WE.rotation().transpose() * (fx.params.contact_offset_m * n);
      const auto point_at = [&](double t) {
        Eigen::VectorXd q(state.q.size());
        wbc::Integrate(fx.model, state.q, v, t, q);
        wbc::Workspace w(fx.model);
        wbc::ForwardKinematics(fx.model, q, &w);
        const wbc::RigidTransform X = wbc::FramePose(fx.model, w, fx.frame);
        return Eigen::Vector3d(X.translation() + X.rotation() * r_E);
      };
      const double h = 1e-6;
      const Eigen::Vector3d v_C = (point_at(h) - point_at(-h)) / (2.0 * h);
      EXPECT_NEAR(hand.generalized_force().dot(v), F.dot(v_C), 1e-6 * (1.0 + F.norm()))
          << "trial " << trial << (measured ? " measured" : " commanded");
    }
  }
}

TEST(HandForce, TheControllerRefusesBadForceReferencesAndMeasurements) {
  Fixture fx;
  wbc::ControllerSetup setup;
  setup.config = fx.loaded.config.controller;
  setup.wheel_radius_m = fx.loaded.config.robot.wheel_radius_m;
  setup.end_effector_frame = fx.loaded.config.robot.end_effector_frame;
  wbc::Controller controller(fx.model, setup);
  wbc::ControllerState state = controller.MakeState();
  state.q = fx.StandingQ();
  wbc::ControllerReference good = controller.MakeReference();
  good.posture = fx.loaded.config.robot.nominal_posture;
  good.p_WG.z() = 0.47;
  good.hand_force_mode = wbc::HandForceMode::kRegulate;
  good.hand_force_axis_W = Eigen::Vector3d::UnitY();
  good.hand_force_n = 5.0;
  wbc::ControllerOutput out = controller.MakeOutput();
  EXPECT_EQ(controller.Update(state, good, &out), wbc::ControllerStatus::kOk);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double max_force = setup.config.hand_force.max_force_n;
  for (int c = 0; c < 6; ++c) {
    wbc::ControllerReference r = good;
    wbc::ControllerState s = state;
    if (c == 0) r.hand_force_n = nan;
    if (c == 1) r.hand_force_n = max_force * 1.01;
    if (c == 2) r.hand_force_n = -1.0;
    if (c == 3) r.hand_force_axis_W = Eigen::Vector3d(0.0, 0.5, 0.0);
    if (c == 4) r.hand_force_mode = static_cast<wbc::HandForceMode>(7);
    if (c == 5) {
      s.hand_force_measured = true;
      s.hand_force_W = Eigen::Vector3d(0.0, nan, 0.0);
    }
    EXPECT_EQ(controller.Update(s, r, &out), wbc::ControllerStatus::kInvalidInput) << c;
  }
  // The same force, within the bound, and a measurement that is not read when absent.
  state.hand_force_W = Eigen::Vector3d(0.0, nan, 0.0);
  good.hand_force_n = max_force;
  EXPECT_EQ(controller.Update(state, good, &out), wbc::ControllerStatus::kOk);
}

}  // namespace
