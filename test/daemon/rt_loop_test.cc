// RtLoop on the sim backend, ticked by the test with a synthetic clock (1 ms per tick, no
// sleeping; the lockstep world advances one period per write): start-up, enable, the hold
// reference, staleness, faults (read failure, QP-independent overrun streak), shutdown, and no
// heap allocation over thousands of ticks.

#include "daemon/rt_loop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "daemon/backend_factory.h"
#include "daemon/sd_notify.h"
#include "scenario/standing_robot.h"
#include "sim_backend/sim_backend.h"
#include "test/support/no_alloc_guard.h"
#include "wbc/dynamics/centroidal.h"
#include "wbc/dynamics/jacobians.h"
#include "wbc/dynamics/kinematics.h"
#include "wbc/dynamics/standing_posture.h"

namespace wbcd {
namespace {

constexpr std::int64_t kPeriodUs = 1000;

// Under the sanitizers and at -O0 (the debug preset: no __OPTIMIZE__) a tick is many times slower:
// the QP's wall-time budget (0.4 ms) would cut solves short and fail them. The loop logic under
// test does not depend on the budget.
#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__) || !defined(__OPTIMIZE__)
const std::vector<std::string> kOverrides = {"realtime.enabled=false",
                                             "controller.qp_time_budget_s=0.05"};
#else
const std::vector<std::string> kOverrides = {"realtime.enabled=false"};
#endif

// Delegates to a real backend; fails reads or writes on demand (a bus gone, a diverged world).
class FlakyBackend final : public hal::Backend {
 public:
  explicit FlakyBackend(std::unique_ptr<hal::Backend> inner) : inner_(std::move(inner)) {}
  int num_joints() const override { return inner_->num_joints(); }
  bool fail_reads = false;
  bool fail_writes = false;

 protected:
  void OnConfigure() override { inner_->Configure(); }
  void OnActivate() override { inner_->Activate(); }
  void OnDeactivate() override { inner_->Deactivate(); }
  hal::IoStatus OnRead(hal::TimeUs t, hal::State* s) noexcept override {
    return fail_reads ? hal::IoStatus::kError : inner_->Read(t, s);
  }
  hal::IoStatus OnWrite(hal::TimeUs t, const hal::Command& c) noexcept override {
    return fail_writes ? hal::IoStatus::kError : inner_->Write(t, c);
  }

 private:
  std::unique_ptr<hal::Backend> inner_;
};

class RtLoopTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // No dwell: these tests step through the modes faster than an operator would (the dwell
    // has its own tests: safety_state_machine_test, and the storm below).
    // kOverrides: the slow builds' QP budget (above); the fixture did not apply them before, so
    // at -O0 the controller ran with the 0.4 ms budget.
    std::vector<std::string> overrides = kOverrides;
    overrides.push_back("safety.command_dwell_s=0");
    robot_ = std::make_unique<LoadedRobot>(
        LoadConfigAndModel(WBCD_SOURCE_DIR "/config/wbcd.yaml", nullptr, overrides));
    backend_ = std::make_unique<FlakyBackend>(MakeBackend(robot_->config, robot_->model));
    backend_->Configure();
    backend_->Activate();
    AcceptedReference prototype;
    prototype.ref.posture = robot_->config.robot.nominal_posture;
    channels_ = std::make_unique<DaemonChannels>(prototype);
    loop_ =
        std::make_unique<RtLoop>(robot_->model, robot_->config, backend_.get(), channels_.get());
    accepted_.ref.posture = robot_->config.robot.nominal_posture;
    // The end effector where the initial (standing, nominal) configuration puts it, relative to
    // the base: the references below keep it there while the base moves.
    Eigen::VectorXd q0 = wbc::StandingConfiguration(
        robot_->model, robot_->config.robot.nominal_posture, robot_->config.robot.wheel_radius_m);
    wbc::Workspace ws(robot_->model);
    wbc::ForwardKinematics(robot_->model, q0, &ws);
    const wbc::RigidTransform X_WE = wbc::FramePose(
        robot_->model, ws, robot_->model.FindFrame(robot_->config.robot.end_effector_frame));
    p_BE0_ = X_WE.translation() - q0.head<3>();
    p_BG0_ = wbc::ComputeCenterOfMass(robot_->model, q0, wbc::BodySubset::kQuadruped, &ws) -
             q0.head<3>();
    hold_R_WE_ = Eigen::Quaterniond(X_WE.rotation());
  }

  void Tick() {
    timing_.wake_us += kPeriodUs;
    timing_.period_us = static_cast<double>(kPeriodUs);
    loop_->Tick(timing_);
    TickSnapshot s;
    while (channels_->snapshots.TryPop(&s)) {
    }
  }
  void Ticks(int n) {
    for (int i = 0; i < n; ++i) Tick();
  }
  void Command(Request r) {
    ++counts_.count[static_cast<std::size_t>(r)];
    channels_->commands.Write(counts_);
  }
  // A reference that holds the robot where it started (the nominal CoM), driving the wheels at
  // `wheel_rate` [rad/s], accepted now with a 50 ms horizon.
  void SendReference(double wheel_rate = 0.0) {
    const TickSnapshot& s = loop_->last_snapshot();
    const Eigen::Vector3d p_WB0(s.state.p_WB[0], s.state.p_WB[1], StandingZ());
    accepted_.ref.p_WG = p_WB0 + p_BG0_;
    accepted_.ref.R_WB.setIdentity();
    accepted_.ref.qd_wheel.setConstant(wheel_rate);
    // Rolling without slip: the CoM moves with the wheels.
    accepted_.ref.v_WG = Eigen::Vector3d(wheel_rate * robot_->config.robot.wheel_radius_m, 0, 0);
    accepted_.ref.p_WE = p_WB0 + p_BE0_;
    accepted_.ref.R_WE = hold_R_WE_;
    accepted_.wheel_modes = {1, 1, 1, 1};
    accepted_.seq = ++seq_;
    accepted_.accepted_us = timing_.wake_us + kPeriodUs;  // accepted just before the next tick
    accepted_.valid_us = 50'000;
    channels_->references.Write(accepted_);
  }
  double BaseZ() const { return loop_->last_snapshot().state.p_WB[2]; }
  /// Where the standing start puts the base [m].
  double StandingZ() const {
    return wbc::StandingStartHeightM(robot_->model, robot_->config.robot.nominal_posture,
                                     robot_->config.robot.wheel_radius_m);
  }
  Mode mode() const { return loop_->safety().mode(); }

  std::unique_ptr<LoadedRobot> robot_;
  std::unique_ptr<FlakyBackend> backend_;
  std::unique_ptr<DaemonChannels> channels_;
  std::unique_ptr<RtLoop> loop_;
  TickTiming timing_{1'000'000, 0.0, 0.0, 0, 0};
  CommandCounters counts_;
  AcceptedReference accepted_;
  std::int64_t seq_ = 0;
  Eigen::Vector3d p_BE0_ = Eigen::Vector3d::Zero();  // end effector from the base, standing [m]
  Eigen::Vector3d p_BG0_ = Eigen::Vector3d::Zero();  // quadruped CoM from the base, standing [m]
  Eigen::Quaterniond hold_R_WE_ = Eigen::Quaterniond::Identity();
};

TEST_F(RtLoopTest, StartsInStandbyWithTorqueOffAndTheWorldHeld) {
  Ticks(100);
  EXPECT_EQ(mode(), Mode::kStandby);
  const TickSnapshot& s = loop_->last_snapshot();
  EXPECT_EQ(s.state.tick, 99);
  EXPECT_EQ(s.state.mode, static_cast<std::int8_t>(Mode::kStandby));
  for (double tau : s.state.tau_commanded) EXPECT_EQ(tau, 0.0);
  EXPECT_EQ(s.state.utime, 0);  // no write: the lockstep world did not advance
  EXPECT_EQ(channels_->heartbeat.load(), 100u);
}

TEST_F(RtLoopTest, EnableWithoutReferenceHoldsTheRobotStanding) {
  Tick();
  Command(Request::kEnable);
  Tick();
  EXPECT_EQ(mode(), Mode::kActive);
  const TickSnapshot& s = loop_->last_snapshot();
  EXPECT_TRUE(s.holding);
  EXPECT_EQ(s.last_transition().reason, Reason::kStaleReference);
  EXPECT_EQ(s.transitions, 3);  // startup, enable, stale report
  Ticks(2000);
  EXPECT_EQ(mode(), Mode::kActive);
  EXPECT_NEAR(BaseZ(), StandingZ(), 0.03);
  EXPECT_NEAR(loop_->last_snapshot().state.p_WB[0], 0.0, 0.02);
  for (int w = 0; w < 4; ++w) EXPECT_LT(std::abs(loop_->last_snapshot().state.qd[12 + w]), 0.05);
}

TEST_F(RtLoopTest, FollowsAFreshReferenceAndHoldsAndBrakesWhenItGoesStale) {
  Tick();
  Command(Request::kEnable);
  Ticks(200);
  // The end-effector target: where the hold put it (the arm stays where it is).
  {
    const TickSnapshot& s = loop_->last_snapshot();
    ASSERT_TRUE(s.holding);
  }
  // Drive forward at 3 rad/s (0.3 m/s) for 1 s with a reference every 10 ms.
  const Eigen::VectorXd q0 =
      Eigen::Map<const Eigen::VectorXd>(loop_->last_snapshot().state.q, robot_state_t::NUM_JOINTS);
  static_cast<void>(q0);
  int stale_reports_before = loop_->last_snapshot().transitions;
  for (int k = 0; k < 100; ++k) {
    SendReference(3.0);
    Ticks(10);
    EXPECT_FALSE(loop_->last_snapshot().holding) << k;
  }
  const double rate = loop_->last_snapshot().state.qd[12];
  EXPECT_GT(rate, 1.0);  // the wheels follow the reference
  EXPECT_EQ(loop_->last_snapshot().transitions, stale_reports_before);
  // The planner goes silent: 50 ms horizon, then hold and brake.
  Ticks(40);  // 49 ms since the last one was accepted
  EXPECT_FALSE(loop_->last_snapshot().holding);
  Ticks(2);
  EXPECT_TRUE(loop_->last_snapshot().holding);
  EXPECT_EQ(loop_->last_snapshot().last_transition().reason, Reason::kStaleReference);
  Ticks(1500);
  for (int w = 0; w < 4; ++w) EXPECT_LT(std::abs(loop_->last_snapshot().state.qd[12 + w]), 0.3);
  EXPECT_EQ(mode(), Mode::kActive);
  EXPECT_NEAR(BaseZ(), StandingZ(), 0.05);
}

TEST_F(RtLoopTest, ReadFailureDampsThenFaultsAndClearsOnlyWhenReadsWork) {
  Tick();
  Command(Request::kEnable);
  Ticks(100);
  backend_->fail_reads = true;
  Tick();
  EXPECT_EQ(mode(), Mode::kDamping);
  EXPECT_EQ(loop_->last_snapshot().last_transition().reason, Reason::kBackendReadFailed);
  Ticks(1000);  // damping_duration_s = 1 s
  EXPECT_EQ(mode(), Mode::kFault);
  EXPECT_EQ(loop_->last_snapshot().last_transition().cause, Reason::kBackendReadFailed);
  EXPECT_GT(loop_->last_snapshot().read_failures, 1000);
  Command(Request::kClearFault);
  Tick();
  EXPECT_EQ(mode(), Mode::kFault);  // the cause is not gone
  backend_->fail_reads = false;
  Command(Request::kClearFault);
  Tick();
  EXPECT_EQ(mode(), Mode::kStandby);
}

TEST_F(RtLoopTest, WriteFailureAndOverrunStreakAreFaults) {
  Tick();
  Command(Request::kEnable);
  Ticks(10);
  backend_->fail_writes = true;
  Tick();
  EXPECT_EQ(mode(), Mode::kDamping);
  EXPECT_EQ(loop_->last_snapshot().last_transition().reason, Reason::kBackendWriteFailed);

  RtLoopTest::TearDown();
  SetUp();
  Tick();
  Command(Request::kEnable);
  Ticks(10);
  timing_.overrun_streak = robot_->config.safety.overrun_streak;
  Tick();
  EXPECT_EQ(mode(), Mode::kDamping);
  EXPECT_EQ(loop_->last_snapshot().last_transition().reason, Reason::kOverrunStreak);
}

TEST_F(RtLoopTest, EstopDampsThenTorqueOff) {
  Tick();
  Command(Request::kEnable);
  Ticks(10);
  Command(Request::kEnable);  // a later ENABLE in the same tick does not undo the E-STOP
  Command(Request::kEstop);
  Tick();
  EXPECT_EQ(mode(), Mode::kEstop);
  EXPECT_TRUE(loop_->safety().damping());
  Ticks(1000);
  EXPECT_FALSE(loop_->safety().torque_on());
  for (double tau : loop_->last_snapshot().state.tau_commanded) EXPECT_EQ(tau, 0.0);
}

TEST_F(RtLoopTest, ShutdownDampsForTheDampingDurationThenCompletes) {
  Tick();
  Command(Request::kEnable);
  Ticks(10);
  channels_->shutdown.store(true);
  Tick();
  EXPECT_EQ(mode(), Mode::kDamping);
  int ticks = 1;
  while (!loop_->safety().shutdown_complete() && ticks < 5000) {
    Tick();
    ++ticks;
  }
  EXPECT_NEAR(ticks, 1000, 2);  // damping_duration_s = 1 s at 1 ms
  EXPECT_EQ(mode(), Mode::kStandby);
}

TEST_F(RtLoopTest, TickAllocatesNothingAfterTheWarmUp) {
  if (!test::NoAllocGuard::Available()) GTEST_SKIP() << "allocations cannot be counted here";
  Tick();
  Command(Request::kEnable);
  // Bullet grows its solver arrays during the first contacts: warm up first.
  for (int k = 0; k < 50; ++k) {
    SendReference(0.0);
    Ticks(10);
  }
  std::int64_t allocations = 0;
  int ticks = 0;
  // 3000 ticks: references every 10 ticks, then a stale phase (hold), a damp and a re-enable.
  // The hand's force row goes through its governed paths: regulating with the push ramping and
  // the axis reversed on every reference, bounding, off.
  for (int k = 0; k < 300; ++k) {
    if (k < 200) {
      const int phase = k / 20 % 3;
      accepted_.ref.hand_force_mode = phase == 0   ? wbc::HandForceMode::kRegulate
                                      : phase == 1 ? wbc::HandForceMode::kLimit
                                                   : wbc::HandForceMode::kNone;
      accepted_.ref.hand_force_axis_W = (k % 2 == 0 ? 1.0 : -1.0) * Eigen::Vector3d::UnitX();
      accepted_.ref.hand_force_n = 20.0;
      SendReference(0.0);
    }
    if (k == 250) Command(Request::kDamp);
    if (k == 253) Command(Request::kEnable);  // after 30 ms of damping
    for (int i = 0; i < 10; ++i) {
      timing_.wake_us += kPeriodUs;
      test::NoAllocGuard guard;
      loop_->Tick(timing_);
      allocations += guard.count();
      ++ticks;
    }
    TickSnapshot s;
    while (channels_->snapshots.TryPop(&s)) {
    }
  }
  std::printf("RtLoop::Tick: %lld allocations in %d ticks (after 500 warm-up ticks)\n",
              static_cast<long long>(allocations), ticks);
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(loop_->last_snapshot().hand_force_ticks, 1000);  // the row's paths ran
  EXPECT_EQ(mode(), Mode::kActive)
      << ToString(loop_->last_snapshot().last_transition().reason) << " "
      << ToString(loop_->last_snapshot().last_transition().cause);
}

}  // namespace
}  // namespace wbcd

namespace wbcd {
namespace {

TEST(WatchdogPingerTest, PingsOnlyWhileTheHeartbeatMoves) {
  WatchdogPinger pinger(50'000);              // every 50 ms at most
  EXPECT_FALSE(pinger.Update(0, 1'000'000));  // no tick yet
  EXPECT_TRUE(pinger.Update(1, 1'000'000));
  EXPECT_FALSE(pinger.Update(40, 1'020'000));  // too soon
  EXPECT_TRUE(pinger.Update(60, 1'060'000));
  // The RT loop is stuck: the heartbeat stays, no more pings however long we wait.
  for (std::int64_t t = 1'100'000; t < 3'000'000; t += 10'000) EXPECT_FALSE(pinger.Update(60, t));
  EXPECT_TRUE(pinger.Update(61, 3'000'000));
  EXPECT_EQ(pinger.pings(), 3);
  WatchdogPinger disabled(0);  // no WATCHDOG_USEC
  EXPECT_FALSE(disabled.Update(5, 10'000'000));
}

}  // namespace
}  // namespace wbcd
