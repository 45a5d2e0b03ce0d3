// ReferenceGovernor: a reference inside every limit passes bit for bit; each limit holds; and
// the property the governor exists for: no reference stream that passes the validator makes the
// simulated robot fall, fault or hit a joint limit (seeded random and adversarial streams through
// ReferenceValidator and the RT loop on the sim backend, in lockstep, without a host clock).

#include "daemon/reference_governor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "daemon/backend_factory.h"
#include "daemon/reference_convert.h"
#include "daemon/reference_validator.h"
#include "daemon/rt_loop.h"
#include "scenario/standing_robot.h"

namespace wbcd {
namespace {

constexpr double kPeriodS = 1e-3;
constexpr double kPi = 3.141592653589793;

GovernorMeasurement Standing() {
  GovernorMeasurement m;
  m.p_WG = Eigen::Vector3d(0.0, 0.0, 0.4735);
  m.p_WE = Eigen::Vector3d(0.4, 0.0, 0.8);
  m.p_WA = Eigen::Vector3d(0.2, 0.0, 0.65);
  m.ground_z = 0.0;
  return m;
}

wbc::ControllerReference Matching(const GovernorMeasurement& m) {
  wbc::ControllerReference r;
  r.p_WG = m.p_WG;
  r.p_WE = m.p_WE;
  r.R_WE = m.R_WE;
  r.posture = Eigen::VectorXd::Zero(22);
  return r;
}

ReferenceGovernor MakeGovernor() {
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(22, -2.0);
  const Eigen::VectorXd upper = Eigen::VectorXd::Constant(22, 2.0);
  return ReferenceGovernor(GovernorLimits{}, GovernorGains{}, lower, upper, 0.1, 16, kPeriodS);
}

TEST(ReferenceGovernor, AReferenceInsideEveryLimitPassesBitForBit) {
  ReferenceGovernor g = MakeGovernor();
  const GovernorMeasurement m = Standing();
  wbc::ControllerReference r = Matching(m);
  r.p_WG += Eigen::Vector3d(0.01, -0.005, 0.01);
  r.v_WG = Eigen::Vector3d(0.0005, 0.0, 0.0);  // within one tick's slew of the measured 0
  r.a_WG = Eigen::Vector3d(0.5, 0.0, 0.0);
  r.R_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()));
  r.p_WE += Eigen::Vector3d(0.05, 0.02, 0.0);
  r.posture.setConstant(0.3);
  r.suspension_x_B.setZero();
  g.Reset(m, r);
  const wbc::ControllerReference before = r;
  EXPECT_FALSE(g.Apply(m, &r));
  EXPECT_EQ(r.p_WG, before.p_WG);
  EXPECT_EQ(r.v_WG, before.v_WG);
  EXPECT_EQ(r.a_WG, before.a_WG);
  EXPECT_EQ(r.p_WE, before.p_WE);
  EXPECT_EQ(r.posture, before.posture);
  EXPECT_EQ(r.R_WB.coeffs(), before.R_WB.coeffs());
}

TEST(ReferenceGovernor, EachLimitHolds) {
  ReferenceGovernor g = MakeGovernor();
  const GovernorLimits l;
  const GovernorMeasurement m = Standing();
  wbc::ControllerReference r = Matching(m);
  g.Reset(m, r);
  r.p_WG = m.p_WG + Eigen::Vector3d(1.34, 0.0, -0.3);  // the catch-up of a stalled planner
  r.v_WG = Eigen::Vector3d(3.0, 0.0, 0.0);
  r.a_WG = Eigen::Vector3d(0.0, 30.0, 0.0);
  r.R_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()));
  r.qd_wheel.setConstant(40.0);
  r.q_wheel.setConstant(100.0);
  r.p_WE = m.p_WE + Eigen::Vector3d(0.0, 0.0, 1.0);
  r.R_WE = Eigen::Quaterniond(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()));
  r.posture.setConstant(6.0);
  r.suspension_x_B.setConstant(1.0);
  EXPECT_TRUE(g.Apply(m, &r));
  EXPECT_NEAR((r.p_WG - m.p_WG).head<2>().norm(), l.com_max_error_xy_m, 1e-12);
  EXPECT_NEAR(r.p_WG.z(), m.p_WG.z() - l.com_max_error_z_m, 1e-12);
  EXPECT_NEAR(r.v_WG.norm(), l.max_accel_m_s2 * kPeriodS, 1e-12);  // slewed from rest
  EXPECT_NEAR(r.a_WG.norm(), l.max_accel_m_s2, 1e-12);
  const Eigen::Vector3d z = r.R_WB * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(std::acos(z.z()), l.max_tilt_rad, 1e-9);
  EXPECT_NEAR(r.qd_wheel(0), l.max_accel_m_s2 / 0.1 * kPeriodS, 1e-12);
  EXPECT_NEAR(r.q_wheel(0), l.max_wheel_angle_error_rad, 1e-12);
  EXPECT_NEAR((r.p_WE - m.p_WE).norm(), l.ee_max_error_m, 1e-12);
  // Turned towards the far orientation at the rotation rate (the error limit: below).
  EXPECT_NEAR(Eigen::AngleAxisd(m.R_WE.conjugate() * r.R_WE).angle(),
              l.ee_max_rotation_rate_rad_s * kPeriodS, 1e-9);
  EXPECT_NEAR(r.posture(16), 2.0 - l.posture_limit_margin_rad, 1e-12);
  EXPECT_EQ(r.posture(0), 6.0);  // the legs' posture is the configuration's, not limited here
  EXPECT_NEAR(r.suspension_x_B(0), l.max_suspension_rate_m_s * kPeriodS, 1e-12);
}

TEST(ReferenceGovernor, TheHandTurnsAtItsRateAndStaysNearTheMeasuredOrientation) {
  ReferenceGovernor g = MakeGovernor();
  const GovernorLimits l;
  const GovernorMeasurement m = Standing();  // the hand does not follow
  wbc::ControllerReference r = Matching(m);
  g.Reset(m, r);
  const Eigen::Quaterniond far(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()));
  double previous = 0.0;
  for (int k = 0; k < 1000; ++k) {
    r.R_WE = far;
    g.Apply(m, &r);
    const double angle = Eigen::AngleAxisd(m.R_WE.conjugate() * r.R_WE).angle();
    EXPECT_LE(angle - previous, l.ee_max_rotation_rate_rad_s * kPeriodS + 1e-9);
    EXPECT_LE(angle, l.ee_max_rotation_error_rad + 1e-9);
    previous = angle;
  }
  EXPECT_NEAR(previous, l.ee_max_rotation_error_rad, 1e-9);
}

TEST(ReferenceGovernor, TheWheelsRollWithTheCom) {
  ReferenceGovernor g = MakeGovernor();
  const GovernorLimits l;
  GovernorMeasurement m = Standing();
  m.v_WG = Eigen::Vector3d(1.0, 0.0, 0.0);  // driving at 1 m/s, the wheels rolling (r 0.1 m)
  m.qd_wheel.setConstant(10.0);
  m.qd_wheel_rolling.setConstant(10.0);
  wbc::ControllerReference r = Matching(m);
  r.v_WG = m.v_WG;
  r.qd_wheel = m.qd_wheel;
  g.Reset(m, r);
  // The planner's own reference (wheels at v / r) passes bit for bit.
  wbc::ControllerReference same = r;
  EXPECT_FALSE(g.Apply(m, &same));
  EXPECT_EQ(same.qd_wheel, r.qd_wheel);
  // Wheels asked to roll slower than the CoM: their mean is brought to the CoM's rate; a turn
  // (right faster than left) within its band stays.
  // (The wheels already turn at those rates: the slew does not limit them.)
  r.qd_wheel = Eigen::Vector4d(9.9, 10.1, 9.9, 10.1).array() - 0.3;
  m.qd_wheel = r.qd_wheel;
  g.Reset(m, r);
  EXPECT_TRUE(g.Apply(m, &r));
  const double c = 10.0;
  EXPECT_NEAR(r.qd_wheel.mean(), c - l.max_wheel_drift_m_s / 0.1, 1e-9);
  EXPECT_NEAR(r.qd_wheel(1) - r.qd_wheel(0), 0.2, 1e-9);
  EXPECT_NEAR(r.qd_wheel(0), r.qd_wheel(2), 1e-9);
  // A turn beyond the band (the sides 1 rad/s apart, 0.05 m/s each way) is cut to it: the robot
  // does not steer, and its rolling contacts do not slip.
  r.qd_wheel = Eigen::Vector4d(9.5, 10.5, 9.5, 10.5);
  m.qd_wheel = r.qd_wheel;
  g.Reset(m, r);
  EXPECT_TRUE(g.Apply(m, &r));
  EXPECT_NEAR(r.qd_wheel(1) - r.qd_wheel(0), 2.0 * l.max_wheel_drift_m_s / 0.1, 1e-9);
  EXPECT_NEAR(r.qd_wheel.mean(), c, 1e-9);
}

TEST(ReferenceGovernor, TheComStaysOverItsWheels) {
  ReferenceGovernor g = MakeGovernor();
  const GovernorLimits l;
  GovernorMeasurement m = Standing();
  m.p_W_hubs = Eigen::Vector2d(0.02, 0.0);  // the CoM 2 cm behind the hubs' centre at ENABLE
  wbc::ControllerReference r = Matching(m);
  g.Reset(m, r);
  // Beside the measured CoM by 4 cm (inside com_max_error_xy_m), beyond the support band.
  r.p_WG = m.p_WG + Eigen::Vector3d(0.0, 0.04, 0.0);
  EXPECT_TRUE(g.Apply(m, &r));
  EXPECT_NEAR(r.p_WG.y(), l.com_max_support_offset_y_m, 1e-12);
  // The wheels rolled 1 m on with the CoM: the band moves with them, in the heading frame (a
  // robot turned by 90 degrees: "along" is world y).
  m.R_WB = Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()));
  m.p_W_hubs = Eigen::Vector2d(0.0, 1.0);
  m.p_WG = Eigen::Vector3d(0.0, 0.98, m.p_WG.z());
  r = Matching(m);
  g.Reset(m, r);                                       // the CoM 2 cm behind the hubs
  m.p_W_hubs.y() -= 0.01;                              // the hubs fell 1 cm further behind
  r.p_WG = m.p_WG + Eigen::Vector3d(0.0, 0.049, 0.0);  // ahead, inside the error limit
  EXPECT_TRUE(g.Apply(m, &r));
  EXPECT_NEAR(r.p_WG.y(), m.p_W_hubs.y() - 0.02 + l.com_max_support_offset_x_m, 1e-12);
  // A reference inside the band passes.
  r = Matching(m);
  r.p_WG += Eigen::Vector3d(0.02, 0.01, 0.0);
  const Eigen::Vector3d inside = r.p_WG;
  g.Apply(m, &r);
  EXPECT_EQ(r.p_WG, inside);
}

TEST(ReferenceGovernor, TheQuadrupedDoesNotTurnFasterThanItsWheelsCan) {
  ReferenceGovernor g = MakeGovernor();
  const GovernorLimits l;
  const GovernorMeasurement m = Standing();
  wbc::ControllerReference r = Matching(m);
  g.Reset(m, r);
  r.w_G = Eigen::Vector3d(0.0, 0.0, -0.9);
  EXPECT_TRUE(g.Apply(m, &r));
  EXPECT_NEAR(r.w_G.z(), -l.max_yaw_rate_rad_s, 1e-12);
}

// The hand's force row (docs/daemon.md, "Reference governor").
double MinJerk(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  return tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
}

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

TEST(ReferenceGovernor, ARegulatedPushGrowsAtItsRateAndFallsAtOnce) {
  ReferenceGovernor g = MakeGovernor();
  const GovernorLimits l;
  const GovernorMeasurement m = Standing();
  wbc::ControllerReference r = Matching(m);
  g.Reset(m, r);
  const double step = l.hand_force_max_rate_n_s * kPeriodS;
  // 0 -> 50 N in one message: a ramp at the rate, 0.5 s to the full push.
  double previous = 0.0;
  int ticks_to_full = -1;
  for (int k = 1; k <= 700; ++k) {
    wbc::ControllerReference a = Matching(m);
    a.hand_force_mode = wbc::HandForceMode::kRegulate;
    a.hand_force_axis_W = Eigen::Vector3d::UnitY();
    a.hand_force_n = 50.0;
    g.Apply(m, &a);
    ASSERT_LE(a.hand_force_n, previous + step + 1e-12) << k;
    ASSERT_GE(a.hand_force_n, 0.0);
    if (ticks_to_full < 0 && a.hand_force_n == 50.0) ticks_to_full = k;
    previous = a.hand_force_n;
  }
  EXPECT_NEAR(ticks_to_full, 50.0 / step, 1.0);
  // Releasing is never limited.
  wbc::ControllerReference a = Matching(m);
  a.hand_force_mode = wbc::HandForceMode::kRegulate;
  a.hand_force_axis_W = Eigen::Vector3d::UnitY();
  a.hand_force_n = 1.0;
  EXPECT_FALSE(g.Apply(m, &a));
  EXPECT_EQ(a.hand_force_n, 1.0);
  // The row off for one tick, or bounding (kLimit), and the push starts from 0 again: toggling
  // the mode buys no step.
  for (const wbc::HandForceMode between : {wbc::HandForceMode::kNone, wbc::HandForceMode::kLimit}) {
    for (int k = 0; k < 50; ++k) {
      wbc::ControllerReference off = Matching(m);
      off.hand_force_mode = between;
      off.hand_force_axis_W = Eigen::Vector3d::UnitY();
      off.hand_force_n = 50.0;
      g.Apply(m, &off);
      EXPECT_EQ(off.hand_force_n, 50.0);  // a bound passes: it only takes push away
      wbc::ControllerReference on = off;
      on.hand_force_mode = wbc::HandForceMode::kRegulate;
      g.Apply(m, &on);
      ASSERT_LE(on.hand_force_n, step + 1e-12) << k;
    }
  }
}

TEST(ReferenceGovernor, TheForceAxisTurnsAtItsRate) {
  ReferenceGovernor g = MakeGovernor();
  const GovernorLimits l;
  const GovernorMeasurement m = Standing();
  wbc::ControllerReference r = Matching(m);
  g.Reset(m, r);
  const double step = l.hand_force_axis_max_rate_rad_s * kPeriodS;
  Eigen::Vector3d previous = Eigen::Vector3d::UnitY();
  // +y, then reversed (no plane of its own), then flipping every tick: the governed axis is a
  // unit vector that never turns faster than the rate.
  for (int k = 0; k < 2000; ++k) {
    const double sign = k == 0 ? 1.0 : k < 1000 ? -1.0 : (k % 2 == 0 ? 1.0 : -1.0);
    wbc::ControllerReference a = Matching(m);
    a.hand_force_mode = k % 3 == 0 ? wbc::HandForceMode::kLimit : wbc::HandForceMode::kRegulate;
    a.hand_force_axis_W = sign * Eigen::Vector3d::UnitY();
    a.hand_force_n = 5.0;
    g.Apply(m, &a);
    ASSERT_NEAR(a.hand_force_axis_W.norm(), 1.0, 1e-12) << k;
    ASSERT_LE(AngleBetween(previous, a.hand_force_axis_W), step + 1e-12) << k;
    if (k == 999) {
      // pi at the rate: reversed after pi / step ticks.
      EXPECT_LT(AngleBetween(a.hand_force_axis_W, -Eigen::Vector3d::UnitY()), 1e-9);
    }
    previous = a.hand_force_axis_W;
  }
  // Off, and the next row starts where it asks.
  wbc::ControllerReference off = Matching(m);
  g.Apply(m, &off);
  wbc::ControllerReference on = Matching(m);
  on.hand_force_mode = wbc::HandForceMode::kLimit;
  on.hand_force_axis_W = Eigen::Vector3d::UnitX();
  on.hand_force_n = 5.0;
  EXPECT_FALSE(g.Apply(m, &on));
  EXPECT_EQ(on.hand_force_axis_W, Eigen::Vector3d::UnitX());
}

// The missions' rows are inside both rates: the wall's 5 N ramped in over 0.3 s (min-jerk, 31 N/s
// at most), the door's bound turning with the panel (0.75 rad over 0.6 s, min-jerk, 2.3 rad/s at
// most). They pass bit for bit.
TEST(ReferenceGovernor, TheMissionsForceRowsPassBitForBit) {
  for (const bool door : {false, true}) {
    ReferenceGovernor g = MakeGovernor();
    const GovernorMeasurement m = Standing();
    wbc::ControllerReference r = Matching(m);
    g.Reset(m, r);
    for (int k = 0; k <= 700; ++k) {
      const double t = k * kPeriodS;
      wbc::ControllerReference a = Matching(m);
      if (door) {
        const double yaw = 0.75 * MinJerk(t / 0.6);
        a.hand_force_mode = wbc::HandForceMode::kLimit;
        a.hand_force_axis_W = Eigen::Vector3d(-std::sin(yaw), std::cos(yaw), 0.0);
        a.hand_force_n = 50.0;
      } else {
        a.hand_force_mode = wbc::HandForceMode::kRegulate;
        a.hand_force_axis_W = Eigen::Vector3d::UnitY();
        a.hand_force_n = 5.0 * MinJerk(t / 0.3);
      }
      const wbc::ControllerReference before = a;
      ASSERT_FALSE(g.Apply(m, &a)) << (door ? "door " : "wall ") << k;
      ASSERT_EQ(a.hand_force_n, before.hand_force_n);
      ASSERT_EQ(a.hand_force_axis_W, before.hand_force_axis_W);
    }
  }
}

TEST(ReferenceGovernor, TheHandStaysInsideTheReach) {
  ReferenceGovernor g = MakeGovernor();
  GovernorMeasurement m = Standing();
  m.p_WE = m.p_WA + Eigen::Vector3d(0.78, 0.0, 0.0);  // almost stretched
  wbc::ControllerReference r = Matching(m);
  g.Reset(m, r);
  r.p_WE = m.p_WE + Eigen::Vector3d(0.09, 0.0, 0.0);  // near the hand, beyond the reach
  EXPECT_TRUE(g.Apply(m, &r));
  EXPECT_NEAR((r.p_WE - m.p_WA).norm(), GovernorLimits{}.ee_max_reach_m, 1e-12);
}

// --- The property: the closed loop --------------------------------------------------------

// Random and adversarial reference streams that pass the validator, published at 100 Hz like
// the planner, each reference moving towards a random target as fast as the validator's rate
// limits allow. Every field takes values at the edges of safety.reference_limits.
// Which fields a stream varies (the others hold: zero rates, level base, driven wheels at rest,
// the hand moving with the CoM, the configured posture).
enum Family : unsigned {
  kComPosition = 1u << 0,
  kComVelocity = 1u << 1,
  kBaseOrientation = 1u << 2,
  kWheelModes = 1u << 3,
  kHandPosition = 1u << 4,
  kHandMotion = 1u << 5,  // hand velocity, acceleration, orientation, angular rates
  kArmPosture = 1u << 6,
  kComAcceleration = 1u << 8,
  kComAngularRate = 1u << 9,
  kWheelRates = 1u << 10,
  kWheelAccelerations = 1u << 11,
  kEverything = 0xFFFu,
  // The hand's force row: a random mode, unit axis and force up to the bound, the axis
  // reversed on every message (not in kEverything, whose runs are measured in docs/daemon.md).
  kHandForce = 1u << 12,
};

class StreamGenerator {
 public:
  StreamGenerator(unsigned seed, const ReferenceLimits& limits, unsigned families)
      : rng_(seed), l_(limits), families_(families) {}

  // The next reference, from the last one (or from the measured robot for the first).
  reference_t Next(const TickSnapshot& s, std::int64_t seq, std::int64_t now_us) {
    if (!started_) {
      for (int k = 0; k < 3; ++k) {
        p_WG_[k] = s.measured_p_WG[static_cast<std::size_t>(k)];
        p_WE_[k] = s.measured_p_WE[static_cast<std::size_t>(k)];
      }
      started_ = true;
    }
    if (now_us >= next_target_us_) NewTargets(now_us);
    // Towards the targets at 90 % of the validator's rate limit (a 10 ms period).
    const double step_G = 0.9 * l_.max_com_rate_m_s * 0.01;
    const double step_E = 0.9 * l_.max_ee_rate_m_s * 0.01;
    Towards(target_G_, step_G, p_WG_);
    Towards(target_E_, step_E, p_WE_);
    // Keep the hand within the validator's distance from the CoM and both heights in range.
    p_WG_[2] = std::clamp(p_WG_[2], l_.com_z_min_m, l_.com_z_max_m);
    reference_t r = shape_;
    r.utime = now_us;
    r.seq = seq;
    r.validity_us = 50'000;
    for (int k = 0; k < 3; ++k) {
      r.p_WG[k] = p_WG_[k];
      r.p_WE[k] = p_WE_[k];
    }
    if (families_ & kHandForce) {
      flip_ = -flip_;
      for (double& n : r.hand_force_axis_W) n *= flip_;
    }
    return r;
  }

 private:
  double Uniform(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(rng_); }
  void RandomVector(double (&v)[3], double max_norm) {
    for (double& x : v) x = Uniform(-1.0, 1.0);
    const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    const double scale = (Uniform(0.0, 1.0) < 0.5 ? 1.0 : Uniform(0.0, 1.0)) * max_norm / n;
    for (double& x : v) x *= 0.999 * scale;
  }
  void RandomQuaternion(double (&q)[4]) {
    // From the seeded generator (Eigen's UnitRandom draws from std::rand: not repeatable).
    std::normal_distribution<> gauss;
    Eigen::Quaterniond e(gauss(rng_), gauss(rng_), gauss(rng_), gauss(rng_));
    e.normalize();
    // Half the time a small tilt only (a plausible but aggressive orientation).
    if (Uniform(0.0, 1.0) < 0.5) {
      e = Eigen::Quaterniond(Eigen::AngleAxisd(Uniform(-0.5, 0.5), Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(Uniform(-0.5, 0.5), Eigen::Vector3d::UnitY()));
    }
    q[0] = e.x();
    q[1] = e.y();
    q[2] = e.z();
    q[3] = e.w();
  }
  static void Towards(const double (&target)[3], double step, double (&p)[3]) {
    double d[3], n = 0.0;
    for (int k = 0; k < 3; ++k) {
      d[k] = target[k] - p[k];
      n += d[k] * d[k];
    }
    n = std::sqrt(n);
    const double f = n > step ? step / n : 1.0;
    for (int k = 0; k < 3; ++k) p[k] += f * d[k];
  }
  void NewTargets(std::int64_t now_us) {
    next_target_us_ = now_us + static_cast<std::int64_t>(Uniform(0.05, 0.5) * 1e6);
    RandomVector(target_G_, 1.5);
    for (int k = 0; k < 3; ++k) target_G_[k] += p_WG_[k];
    target_G_[2] = Uniform(l_.com_z_min_m, l_.com_z_max_m);
    RandomVector(target_E_, 0.9 * l_.max_ee_distance_m);
    for (int k = 0; k < 3; ++k) target_E_[k] += target_G_[k];
    reference_t& r = shape_;
    RandomVector(r.v_WG, l_.max_speed_m_s);
    RandomVector(r.a_WG, l_.max_accel_m_s2);
    RandomVector(r.w_G, l_.max_angular_rate_rad_s);
    RandomQuaternion(r.quat_WB_xyzw);
    RandomVector(r.w_WB_W, l_.max_angular_rate_rad_s);
    RandomVector(r.v_WE, l_.max_speed_m_s);
    RandomVector(r.a_WE, l_.max_accel_m_s2);
    RandomQuaternion(r.quat_WE_xyzw);
    RandomVector(r.w_WE, l_.max_angular_rate_rad_s);
    RandomVector(r.dw_WE, l_.max_angular_accel_rad_s2);
    for (int i = 0; i < 4; ++i) {
      r.wheel_mode[i] =
          Uniform(0.0, 1.0) < 0.5 ? reference_t::WHEEL_HOLD : reference_t::WHEEL_DRIVE;
      r.q_wheel[i] = Uniform(-100.0, 100.0);
      r.qd_wheel[i] = Uniform(-0.999, 0.999) * l_.max_wheel_rate_rad_s;
      r.qdd_wheel[i] = Uniform(-0.999, 0.999) * l_.max_wheel_accel_rad_s2;
      r.suspension_x_B[i] = Uniform(-0.999, 0.999) * l_.max_suspension_x_m;
    }
    r.use_arm_posture = Uniform(0.0, 1.0) < 0.5;
    for (double& q : r.q_arm_posture) q = Uniform(-6.0, 6.0);
    const unsigned f = families_;
    if (!(f & kComPosition)) std::copy(p_WG_, p_WG_ + 3, target_G_);
    if (!(f & kComVelocity)) std::fill(r.v_WG, r.v_WG + 3, 0.0);
    if (!(f & kComAcceleration)) std::fill(r.a_WG, r.a_WG + 3, 0.0);
    if (!(f & kComAngularRate)) std::fill(r.w_G, r.w_G + 3, 0.0);
    if (!(f & kBaseOrientation)) {
      std::fill(r.quat_WB_xyzw, r.quat_WB_xyzw + 4, 0.0);
      r.quat_WB_xyzw[3] = 1.0;
      std::fill(r.w_WB_W, r.w_WB_W + 3, 0.0);
    }
    if (!(f & kWheelModes)) std::fill(r.wheel_mode, r.wheel_mode + 4, reference_t::WHEEL_DRIVE);
    if (!(f & kWheelRates)) std::fill(r.qd_wheel, r.qd_wheel + 4, 0.0);
    if (!(f & kWheelAccelerations)) std::fill(r.qdd_wheel, r.qdd_wheel + 4, 0.0);
    if (!(f & kHandPosition)) {
      for (int k = 0; k < 3; ++k) target_E_[k] = p_WE_[k] + target_G_[k] - p_WG_[k];
    }
    if (!(f & kHandMotion)) {
      for (int k = 0; k < 3; ++k) r.v_WE[k] = r.a_WE[k] = r.w_WE[k] = r.dw_WE[k] = 0.0;
      std::fill(r.quat_WE_xyzw, r.quat_WE_xyzw + 4, 0.0);
      r.quat_WE_xyzw[3] = 1.0;  // the governor turns it to within its limit of the hand's
    }
    if (!(f & kArmPosture)) r.use_arm_posture = false;
    if (f & kHandForce) {
      const double u = Uniform(0.0, 3.0);
      r.hand_force_mode = u < 1.0   ? reference_t::HAND_FORCE_NONE
                          : u < 2.0 ? reference_t::HAND_FORCE_REGULATE
                                    : reference_t::HAND_FORCE_LIMIT;
      std::normal_distribution<> gauss;
      Eigen::Vector3d n(gauss(rng_), gauss(rng_), gauss(rng_));
      n.normalize();
      for (int k = 0; k < 3; ++k) r.hand_force_axis_W[k] = n(k);
      r.hand_force_n = Uniform(0.0, l_.max_hand_force_n);
    }
  }

  std::mt19937 rng_;
  ReferenceLimits l_;
  unsigned families_;
  bool started_ = false;
  std::int64_t next_target_us_ = 0;
  double p_WG_[3] = {0, 0, 0}, p_WE_[3] = {0, 0, 0};
  double target_G_[3] = {0, 0, 0}, target_E_[3] = {0, 0, 0};
  double flip_ = 1.0;
  reference_t shape_{};
};

struct RunResult {
  std::int64_t accepted = 0;
  std::int64_t rejected = 0;
  std::int64_t governed = 0;
  std::int64_t hand_force_ticks = 0;  // ticks the controller ran with the force row on
  double max_tilt_rad = 0.0;
  double min_base_z_m = 1e9;
  Mode final_mode = Mode::kInit;
  Reason fault = Reason::kNone;
};

double Tilt(const robot_state_t& s) {
  const Eigen::Quaterniond q(s.quat_WB_xyzw[3], s.quat_WB_xyzw[0], s.quat_WB_xyzw[1],
                             s.quat_WB_xyzw[2]);
  return std::acos(std::clamp((q.normalized() * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
}

// Runs `seconds` of the RT loop in lockstep on the sim backend, ENABLEd, with the stream of
// `seed` through the validator; `gap` (s, from, to): no references in that window.
RunResult RunStream(unsigned seed, unsigned families, double seconds, double gap_from_s = -1.0,
                    double gap_to_s = -1.0) {
  LoadedRobot robot =
      LoadConfigAndModel(WBCD_SOURCE_DIR "/config/wbcd.yaml", nullptr, {"realtime.enabled=false"});
  std::unique_ptr<hal::Backend> backend = MakeBackend(robot.config, robot.model);
  backend->Configure();
  backend->Activate();
  AcceptedReference prototype;
  prototype.ref.posture = robot.config.robot.nominal_posture;
  DaemonChannels channels(prototype);
  RtLoopOptions options;
  options.host_clock = false;  // deterministic: the QP is bounded by its iterations
  RtLoop loop(robot.model, robot.config, backend.get(), &channels, options);
  const SafetyConfig& safety = robot.config.safety;
  ReferenceValidator validator(safety.reference_limits,
                               std::llround(safety.reference_timeout_s * 1e6));
  StreamGenerator stream(seed, safety.reference_limits, families);
  AcceptedReference accepted = prototype;
  CommandCounters commands;
  TickTiming timing{1'000'000, 1000.0, 0.0, 0, 0};
  RunResult result;
  std::int64_t seq = 0;
  const int ticks = static_cast<int>(seconds / kPeriodS);
  for (int k = 0; k < ticks; ++k) {
    const double t = k * kPeriodS;
    if (k == 10) {
      ++commands.count[static_cast<std::size_t>(Request::kEnable)];
      channels.commands.Write(commands);
    }
    const bool in_gap = t >= gap_from_s && t < gap_to_s;
    // Streams start 0.2 s after ENABLE (the hold first), at 100 Hz.
    if (k >= 200 && k % 10 == 0 && !in_gap) {
      const reference_t r = stream.Next(loop.last_snapshot(), ++seq, timing.wake_us);
      if (validator.Check(r, timing.wake_us) == ReferenceVerdict::kAccepted) {
        FromLcm(r, robot.config.robot.nominal_posture, &accepted.ref, &accepted.wheel_modes);
        accepted.seq = r.seq;
        accepted.accepted_us = timing.wake_us;
        accepted.valid_us = std::min<std::int64_t>(r.validity_us, 100'000);
        channels.references.Write(accepted);
        ++result.accepted;
      } else {
        ++result.rejected;
      }
    }
    timing.wake_us += 1000;
    loop.Tick(timing);
    TickSnapshot s;
    while (channels.snapshots.TryPop(&s)) {
      if (s.measured_valid) {
        double g[3], e[3];
        for (int i = 0; i < 3; ++i) {
          g[i] = s.measured_p_WG[static_cast<std::size_t>(i)];
          e[i] = s.measured_p_WE[static_cast<std::size_t>(i)];
        }
        validator.SetMeasured(g, e, s.monotonic_us);
      }
    }
    const TickSnapshot& last = loop.last_snapshot();
    if (k > 10) {
      result.max_tilt_rad = std::max(result.max_tilt_rad, Tilt(last.state));
      result.min_base_z_m = std::min(result.min_base_z_m, last.state.p_WB[2]);
    }
    const Mode mode = loop.safety().mode();
    if (k > 10 && mode != Mode::kActive) {
      result.fault = last.last_transition().cause;
      break;
    }
  }
  result.final_mode = loop.safety().mode();
  result.governed = loop.last_snapshot().governor_limited_ticks;
  result.hand_force_ticks = loop.last_snapshot().hand_force_ticks;
  return result;
}

// Bounds of "did not fall": the base origin stands at about 0.58 m (wbc::StandingStartHeightM);
// a base below 0.35 m or tilted by more than 0.3 rad (17 deg) is a robot that no longer stands.
constexpr double kMinBaseZM = 0.35;
constexpr double kMaxTiltRad = 0.3;

void ExpectStands(const RunResult& r, const std::string& what) {
  std::printf(
      "%s: %lld references accepted, %lld rejected, %lld ticks governed; tilt max %.3f "
      "rad, base z min %.3f m; mode %s\n",
      what.c_str(), static_cast<long long>(r.accepted), static_cast<long long>(r.rejected),
      static_cast<long long>(r.governed), r.max_tilt_rad, r.min_base_z_m, ToString(r.final_mode));
  EXPECT_EQ(r.final_mode, Mode::kActive) << what << ": fault " << ToString(r.fault);
  EXPECT_LT(r.max_tilt_rad, kMaxTiltRad) << what;
  EXPECT_GT(r.min_base_z_m, kMinBaseZM) << what;
}

// Each family of fields at its extremes on its own, six seeds each.
struct FamilyCase {
  const char* name;
  unsigned families;
};

class GovernedStreams : public ::testing::TestWithParam<std::tuple<FamilyCase, unsigned>> {};

TEST_P(GovernedStreams, NoValidStreamTipsTheRobot) {
  const auto& [family, seed] = GetParam();
  const RunResult r = RunStream(seed, family.families, 3.0);
  EXPECT_GT(r.accepted, 50);  // the validator let the stream through: the governor was tested
  // The force row reached the controller (and only in its families).
  if (family.families & kHandForce) {
    EXPECT_GT(r.hand_force_ticks, 0);
  } else {
    EXPECT_EQ(r.hand_force_ticks, 0);
  }
  ExpectStands(r, std::string(family.name) + " seed " + std::to_string(seed));
}

const FamilyCase kFamilies[] = {
    {"com_position", kComPosition},
    {"com_acceleration", kComAcceleration},
    {"base_orientation", kBaseOrientation},
    {"wheel_modes", kWheelModes},
    {"wheel_accelerations", kWheelAccelerations},
    {"hand_position", kHandPosition},
    {"arm_posture", kArmPosture},
    {"com_velocity", kComVelocity},
    {"wheel_rates", kWheelRates},
    {"poses", kComPosition | kBaseOrientation | kHandPosition | kArmPosture},
    {"hand_motion", kHandMotion},
    {"com_angular_rate", kComAngularRate},
    {"com_and_wheels", kComPosition | kComVelocity | kComAcceleration | kWheelRates |
                           kWheelAccelerations | kWheelModes},
    // Every family at once: it tilted the trunk 0.31-0.47 rad in 4 seeds of 6 while the com
    // task's angular rows damped the quadruped's average angular velocity, which the legs can
    // hold at zero while the trunk pitches; the base-orientation rows keep it within 0.21 rad
    // (docs/controller.md, "The CoM task's angular rows").
    {"everything", kEverything},
    // Without a wrist sensor the daemon feeds a regulated push forward: up to 50 N along an axis
    // that reverses on every message, with the hand in free space.
    {"hand_force", kHandForce},
    {"hand_force_and_motion", kHandForce | kHandPosition | kHandMotion},
};

std::string CaseName(const ::testing::TestParamInfo<std::tuple<FamilyCase, unsigned>>& info) {
  return std::string(std::get<0>(info.param).name) + "_seed" +
         std::to_string(std::get<1>(info.param));
}

INSTANTIATE_TEST_SUITE_P(Families, GovernedStreams,
                         ::testing::Combine(::testing::ValuesIn(kFamilies),
                                            ::testing::Values(1u, 2u, 3u, 4u, 5u, 6u)),
                         CaseName);

// A planner stopped for 2 s: the daemon holds; when the stream resumes it is judged against the
// robot (kResume if far), and whatever is accepted is governed.
TEST(GovernedStreamsAfterAGap, AStalledStreamThatResumesFarAwayTipsNothing) {
  const RunResult r =
      RunStream(7u, kComPosition | kBaseOrientation | kHandPosition | kArmPosture, 4.0, 1.0, 3.0);
  EXPECT_GT(r.rejected, 0);  // the resumed stream started far from the robot
  ExpectStands(r, "stalled 1-3 s");
}

// The same run twice gives the same numbers: nothing in the lockstep loop reads the host clock.
TEST(GovernedStreamsAreDeterministic, TheSameSeedGivesTheSameRun) {
  const RunResult a = RunStream(3u, kEverything, 1.0);
  const RunResult b = RunStream(3u, kEverything, 1.0);
  EXPECT_EQ(a.accepted, b.accepted);
  EXPECT_EQ(a.governed, b.governed);
  EXPECT_EQ(a.max_tilt_rad, b.max_tilt_rad);
  EXPECT_EQ(a.min_base_z_m, b.min_base_z_m);
}

}  // namespace
}  // namespace wbcd
