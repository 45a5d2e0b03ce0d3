// The closed loop in Bullet: wbc::Controller (config/wbcd.yaml) drives SimBackend in lockstep,
// ideal sensors, 1 kHz. Standing still for 2 s, then a 3 s straight drive with a CoM reference
// ramped to 0.5 m/s. Prints the real-time factor of physics + controller.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "daemon/config/config.h"
#include "daemon/config/controller_setup.h"
#include "scenario/closed_loop.h"
#include "test/sim_backend/sim_test_util.h"

namespace {

constexpr double kDt = 0.001;

struct LoopResult {
  int failures = 0;          // ticks whose status was not kOk
  int contact_lost = 0;      // ticks with a wheel off the ground
  double com_err_max = 0.0;  // max |p_WG - p_WG*| [m]
  double com_x_err_max = 0.0;
  double com_z_err_max = 0.0;
  double tilt_max = 0.0;    // [rad]
  double tilt_max_t = 0.0;  // when [s]
  double wall_s = 0.0;      // host time of the loop [s]
  double sim_s = 0.0;
  std::int64_t clamps = 0;
  Eigen::Vector3d final_com = Eigen::Vector3d::Zero();
};

// The drive of wbcd::sim::ClosedLoop (the code wbcd-sim runs), from the nominal standing state.
LoopResult RunClosedLoop(double seconds, const wbcd::planner::DriveProfile& drive) {
  const wbcd::LoadedRobot robot = wbcd::LoadConfigAndModel(wbcd::test::kSimConfig);
  wbcd::sim::ClosedLoopSetup setup;
  setup.controller = wbcd::ControllerSetupFrom(robot.config);
  setup.nominal_posture = robot.config.robot.nominal_posture;
  setup.backend.initial_q = wbcd::test::NominalStandingQ(robot);
  setup.backend.world.wheel_radius_m = robot.config.robot.wheel_radius_m;
  setup.drive = drive;
  wbcd::sim::ClosedLoop loop(robot.model, setup);

  LoopResult res;
  wbcd::sim::TickRecord rec;
  const int steps = static_cast<int>(std::lround(seconds / kDt));
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) {
    if (!loop.Step(&rec)) {
      ADD_FAILURE() << "backend refused a read or write, or the state is not finite, at t = "
                    << rec.t_s;
      break;
    }
    if (rec.status != wbc::ControllerStatus::kOk) ++res.failures;
    if (rec.wheels_in_contact < 4) ++res.contact_lost;
    const Eigen::Vector3d err = rec.p_WG - rec.p_WG_ref;
    res.com_err_max = std::max(res.com_err_max, err.norm());
    res.com_x_err_max = std::max(res.com_x_err_max, std::abs(err.x()));
    res.com_z_err_max = std::max(res.com_z_err_max, std::abs(err.z()));
    if (rec.tilt_rad > res.tilt_max) {
      res.tilt_max = rec.tilt_rad;
      res.tilt_max_t = rec.t_s;
    }
    res.final_com = rec.p_WG;
  }
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  res.sim_s = loop.backend().world().time_s();
  res.clamps = loop.backend().torque_limit_clamps();
  std::printf(
      "closed loop %.1f s (v_max %.2f m/s): failures %d, contact lost %d ticks, CoM err max %.5f m "
      "(x %.5f, z %.5f), "
      "tilt max %.4f rad at t = %.3f s, torque clamps %lld, wall %.3f s, real-time factor %.2f\n",
      res.sim_s, drive.speed_m_s, res.failures, res.contact_lost, res.com_err_max,
      res.com_x_err_max, res.com_z_err_max, res.tilt_max, res.tilt_max_t,
      static_cast<long long>(res.clamps), res.wall_s, res.sim_s / res.wall_s);
  return res;
}

TEST(SimClosedLoopTest, StandsStillFor2Seconds) {
  const LoopResult res = RunClosedLoop(2.0, wbcd::planner::DriveProfile{0.0, 0.5});
  EXPECT_DOUBLE_EQ(res.sim_s, 2.0);
  EXPECT_EQ(res.failures, 0);
  EXPECT_EQ(res.contact_lost, 0);
  // Brief: CoM height error < 1 cm, base tilt < 0.05 rad (the paper's base pitch stays within
  // 0.09 rad while crossing bumps; standing on flat ground must do far better).
  EXPECT_LT(res.com_z_err_max, 0.01);
  EXPECT_LT(res.com_err_max, 0.01);
  EXPECT_LT(res.tilt_max, 0.05);
  EXPECT_EQ(res.clamps, 0);
}

TEST(SimClosedLoopTest, DrivesStraightAtHalfAMetrePerSecond) {
  // 0 to 0.5 m/s at 0.5 m/s^2 (1 s), then cruising.
  const LoopResult res = RunClosedLoop(3.0, wbcd::planner::DriveProfile{0.5, 0.5});
  EXPECT_EQ(res.failures, 0);
  EXPECT_EQ(res.contact_lost, 0);
  // The door target is a CoM x RMS of 1 cm at 1 m/s (docs/simulation.md, "wbcd-sim"); at half the
  // speed the maximum error over the ramp (0.5 m/s^2) and the cruise must stay within 2 cm.
  EXPECT_LT(res.com_x_err_max, 0.02);
  EXPECT_LT(res.com_z_err_max, 0.01);
  EXPECT_LT(res.tilt_max, 0.05);
  // It went where it was sent: x(3 s) = 0.25 + 1.0 = 1.25 m.
  EXPECT_GT(res.final_com.x(), 1.2);
}

}  // namespace
