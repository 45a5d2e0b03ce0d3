// The closed loop in Bullet: wbc::Controller (config/wbcd.yaml) drives SimBackend in lockstep,
// ideal sensors, 1 kHz. Standing still for 2 s, then a 3 s straight drive with a CoM reference
// ramped to 0.5 m/s. Prints the real-time factor of physics + controller.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "daemon/config/config.h"
#include "daemon/config/controller_setup.h"
#include "scenario/closed_loop.h"
#include "test/sim_backend/sim_test_util.h"
#include "wbc/errors.h"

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

// The loop of `seconds` of a 0.5 m/s drive with `edit` applied to its setup.
template <typename Edit>
std::unique_ptr<wbcd::sim::ClosedLoop> MakeLoop(const wbcd::LoadedRobot& robot, Edit edit) {
  wbcd::sim::ClosedLoopSetup setup;
  setup.controller = wbcd::ControllerSetupFrom(robot.config);
  setup.nominal_posture = robot.config.robot.nominal_posture;
  setup.backend.initial_q = wbcd::test::NominalStandingQ(robot);
  setup.backend.world.wheel_radius_m = robot.config.robot.wheel_radius_m;
  setup.drive = wbcd::planner::DriveProfile{0.5, 0.5};
  edit(&setup);
  return std::make_unique<wbcd::sim::ClosedLoop>(robot.model, setup);
}

// A planner slower than the tick (docs/simulation.md, "Planner period"): its samples carried
// forward by their age are the every-tick references (the drive's are exact polynomials in t
// between the ramp's ends); held, they lag by up to nine ticks of motion. The references do not
// depend on the state (the drive's plan is a function of t), so three loops side by side compare.
TEST(SimClosedLoopTest, APlannerSlowerThanTheTickIsExtrapolatedByAge) {
  const wbcd::LoadedRobot robot = wbcd::LoadConfigAndModel(wbcd::test::kSimConfig);
  auto every_tick = MakeLoop(robot, [](wbcd::sim::ClosedLoopSetup*) {});
  auto extrapolated =
      MakeLoop(robot, [](wbcd::sim::ClosedLoopSetup* s) { s->planner_period_s = 0.01; });
  auto held = MakeLoop(robot, [](wbcd::sim::ClosedLoopSetup* s) {
    s->planner_period_s = 0.01;
    s->extrapolate_reference = false;
  });
  wbcd::sim::TickRecord a, b, c;
  double extrapolated_err = 0.0, held_err = 0.0, held_wheel_err = 0.0;
  Eigen::Vector3d held_previous = Eigen::Vector3d::Zero();
  int held_changes = 0;
  for (int k = 0; k < 1500; ++k) {
    ASSERT_TRUE(every_tick->Step(&a));
    ASSERT_TRUE(extrapolated->Step(&b));
    ASSERT_TRUE(held->Step(&c));
    if (k % 10 == 0) {
      // A sample: all three have the planner's reference of this tick.
      EXPECT_EQ(b.p_WG_ref, a.p_WG_ref) << k;
      EXPECT_EQ(c.p_WG_ref, a.p_WG_ref) << k;
    }
    const auto& ra = every_tick->last_reference();
    extrapolated_err = std::max(extrapolated_err, (b.p_WG_ref - a.p_WG_ref).norm());
    extrapolated_err =
        std::max(extrapolated_err,
                 (extrapolated->last_reference().q_wheel - ra.q_wheel).cwiseAbs().maxCoeff());
    held_err = std::max(held_err, (c.p_WG_ref - a.p_WG_ref).norm());
    held_wheel_err = std::max(held_wheel_err,
                              (held->last_reference().q_wheel - ra.q_wheel).cwiseAbs().maxCoeff());
    if (c.p_WG_ref != held_previous) ++held_changes;
    held_previous = c.p_WG_ref;
  }
  std::printf("planner at 100 Hz: extrapolated %.3g, held %.3g m (wheels %.3g rad)\n",
              extrapolated_err, held_err, held_wheel_err);
  // The ramp's ends (1 s) are the only kinks inside a period: 0.5 m/s^2 over < 10 ms.
  EXPECT_LT(extrapolated_err, 0.5 * 0.5 * 0.01 * 0.01 + 1e-9);
  EXPECT_GT(held_err, 0.5 * 0.008);  // cruising at 0.5 m/s, nine ticks behind
  EXPECT_GT(held_wheel_err, 5.0 * 0.008);
  EXPECT_EQ(held_changes, 150);  // once per planner period
}

TEST(SimClosedLoopTest, APlannerPeriodThatIsNoWholeNumberOfTicksIsRefused) {
  const wbcd::LoadedRobot robot = wbcd::LoadConfigAndModel(wbcd::test::kSimConfig);
  try {
    MakeLoop(robot, [](wbcd::sim::ClosedLoopSetup* s) { s->planner_period_s = 0.0015; });
    ADD_FAILURE() << "accepted";
  } catch (const wbc::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("planner_period_s"), std::string::npos) << e.what();
  }
}

// A known sensor latency (every group, 5 periods) compensated by measurement_latency_s
// (estimation/state_prediction.h): the base position the controller gets is where the base is
// now, not where it was 5 ms ago (2.5 mm behind at 0.5 m/s).
TEST(SimClosedLoopTest, AKnownSensorLatencyIsPredictedAway) {
  const wbcd::LoadedRobot robot = wbcd::LoadConfigAndModel(wbcd::test::kSimConfig);
  const auto delayed = [](double compensation_s) {
    return [compensation_s](wbcd::sim::ClosedLoopSetup* s) {
      for (wbcd::sim::SensorErrorParams* g :
           {&s->backend.sensors.joint_position, &s->backend.sensors.joint_velocity,
            &s->backend.sensors.imu_orientation, &s->backend.sensors.imu_angular_velocity,
            &s->backend.sensors.gps_position, &s->backend.sensors.gps_velocity}) {
        g->latency_periods = 5;
      }
      s->controller.config.measurement_latency_s = compensation_s;
    };
  };
  double err[2] = {0.0, 0.0};
  for (int i = 0; i < 2; ++i) {
    auto loop = MakeLoop(robot, delayed(i == 0 ? 0.0 : 0.005));
    wbcd::sim::TickRecord rec;
    for (int k = 0; k < 2000; ++k) {
      ASSERT_TRUE(loop->Step(&rec));
      if (k < 1500) continue;  // cruising at 0.5 m/s
      // The truth after the step is that of the next read; the state is of this read.
      const double truth_x = loop->backend().world().multibody().getBasePos().x();
      const double seen_x = loop->last_state().q(0) + 0.5 * 0.001;
      err[i] = std::max(err[i], std::abs(seen_x - truth_x));
    }
  }
  std::printf("5 periods of latency: base x error %.3g m uncompensated, %.3g m predicted\n", err[0],
              err[1]);
  EXPECT_GT(err[0], 0.002);
  EXPECT_LT(err[1], 0.2 * err[0]);
}

}  // namespace
