// The daemon's RT loop over the CAN backend against the rig, in one process over in-memory buses
// (test/hal/can_backend/rig_fixture.h): what the VM test runs over vcan, here at 1 kHz and at the
// VM's 50 Hz. Enable, stand on the hold reference, and keep standing.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "daemon/rt_loop.h"
#include "daemon/tick_io.h"
#include "hal/canopen/nmt.h"
#include "planner/mission.h"
#include "scenario/scenario.h"
#include "test/hal/can_backend/rig_fixture.h"
#include "wbc/dynamics/centroidal.h"
#include "wbc/dynamics/jacobians.h"
#include "wbc/dynamics/kinematics.h"
#include "wbc/dynamics/standing_posture.h"
#include "wbc/dynamics/workspace.h"

namespace wbcd {
namespace {

class CanRtLoopTest : public ::testing::TestWithParam<double> {
 protected:
  void SetUp() override {
    const std::string period = std::to_string(GetParam());
    std::vector<std::string> overrides = {"control_period_s=" + period, "realtime.enabled=false",
                                          "backend=can"};
    // The VM's settings at 50 Hz (test/vcan_vm/can_e2e.sh): the damping phase's explicit damper
    // is stable there only with 2 N m s/rad, and the QP's wall-clock budget is the period's
    // (at -O0 a solve exceeds the host's 0.4 ms and the fallback torque lets the robot fall).
    if (GetParam() > 0.005) {
      overrides.push_back("safety.joint_damping_nms=2.0");
      overrides.push_back("controller.qp_time_budget_s=0.015");
    }
    f_ = std::make_unique<test::CanRigFixture>(overrides);
    f_->backend_->Configure();
    f_->backend_->Activate();
    AcceptedReference prototype;
    prototype.ref.posture = f_->robot_->config.robot.nominal_posture;
    channels_ = std::make_unique<DaemonChannels>(prototype);
    loop_ = std::make_unique<RtLoop>(f_->robot_->model, f_->robot_->config, f_->backend_.get(),
                                     channels_.get());
    period_us_ = static_cast<std::int64_t>(std::llround(GetParam() * 1e6));
  }
  // One tick on the fixture's clock (the loop's wake-up time is the backend's and the rig's).
  void Tick() {
    f_->AdvancePeriod();
    timing_.wake_us = f_->NowUs();
    timing_.period_us = static_cast<double>(period_us_);
    loop_->Tick(timing_);
    f_->rig_->Poll(f_->NowUs());
    TickSnapshot s;
    while (channels_->snapshots.TryPop(&s)) {
    }
  }
  void Ticks(double seconds) {
    for (int i = 0; i < static_cast<int>(seconds / GetParam()); ++i) Tick();
  }
  void Command(Request r) {
    ++counts_.count[static_cast<std::size_t>(r)];
    channels_->commands.Write(counts_);
  }
  Mode mode() const { return loop_->safety().mode(); }
  // The last transition, its cause and the device or bus behind it (for a failure message).
  std::string LastTransition() const {
    const Transition& t = loop_->last_snapshot().last_transition();
    const auto name = [](const std::vector<std::string>& names, int i) {
      return i >= 0 && i < static_cast<int>(names.size()) ? names[static_cast<std::size_t>(i)]
                                                          : std::string("-");
    };
    return std::string(ToString(t.reason)) + " (cause " + ToString(t.cause) + ", device " +
           name(f_->backend_->device_names(), t.detail.device) + ", bus " +
           name(f_->backend_->bus_names(), t.detail.bus) + ", code " +
           std::to_string(t.detail.code) + ") at tick " + std::to_string(t.tick);
  }
  // A drive reference at time t of a ramp to `speed` [m/s] (0.5 m/s^2) along x from where the
  // robot stands: CoM and end effector move with the base, wheels driven.
  void SendDrive(double t, double speed) {
    const wbc::Model& model = f_->robot_->model;
    if (!have_start_) {
      Eigen::VectorXd q0 = wbc::StandingConfiguration(
          model, f_->robot_->config.robot.nominal_posture, f_->robot_->config.robot.wheel_radius_m);
      wbc::Workspace ws(model);
      wbc::ForwardKinematics(model, q0, &ws);
      const wbc::RigidTransform X_WE =
          wbc::FramePose(model, ws, model.FindFrame(f_->robot_->config.robot.end_effector_frame));
      p_E0_ = X_WE.translation();
      R_E0_ = Eigen::Quaterniond(X_WE.rotation());
      p_G0_ = wbc::ComputeCenterOfMass(model, q0, wbc::BodySubset::kQuadruped, &ws);
      have_start_ = true;
    }
    const double a = 0.5;
    const double t_ramp = speed / a;
    const double v = t < t_ramp ? a * t : speed;
    const double x =
        t < t_ramp ? 0.5 * a * t * t : 0.5 * a * t_ramp * t_ramp + speed * (t - t_ramp);
    AcceptedReference r;
    r.ref.posture = f_->robot_->config.robot.nominal_posture;
    r.ref.p_WG = p_G0_ + Eigen::Vector3d(x, 0, 0);
    r.ref.v_WG = Eigen::Vector3d(v, 0, 0);
    r.ref.a_WG = Eigen::Vector3d(t < t_ramp ? a : 0.0, 0, 0);
    r.ref.qd_wheel.setConstant(v / f_->robot_->config.robot.wheel_radius_m);
    r.ref.p_WE = p_E0_ + Eigen::Vector3d(x, 0, 0);
    r.ref.v_WE = Eigen::Vector3d(v, 0, 0);
    r.ref.R_WE = R_E0_;
    r.wheel_modes = {1, 1, 1, 1};
    r.seq = ++seq_;
    r.accepted_us = timing_.wake_us + period_us_;
    r.valid_us = 100'000;
    channels_->references.Write(r);
  }
  /// Where the standing start puts the base [m].
  double StandingZ() const {
    const Config& c = f_->robot_->config;
    return wbc::StandingStartHeightM(f_->robot_->model, c.robot.nominal_posture,
                                     c.robot.wheel_radius_m);
  }
  bool have_start_ = false;
  Eigen::Vector3d p_E0_, p_G0_;
  Eigen::Quaterniond R_E0_;
  std::int64_t seq_ = 0;

  std::unique_ptr<test::CanRigFixture> f_;
  std::unique_ptr<DaemonChannels> channels_;
  std::unique_ptr<RtLoop> loop_;
  std::int64_t period_us_ = 1000;
  TickTiming timing_{1'000'000, 0.0, 0.0, 0, 0};
  CommandCounters counts_;
};

TEST_P(CanRtLoopTest, EnablesAndStandsOverCan) {
  Ticks(0.1);
  EXPECT_EQ(mode(), Mode::kStandby);
  Command(Request::kEnable);
  Ticks(2.0);
  EXPECT_EQ(mode(), Mode::kActive) << LastTransition();
  const hal::State& truth = f_->rig_->state();
  EXPECT_NEAR(truth.base_position_W.z(), StandingZ(), 0.03);
  EXPECT_LT(truth.base_velocity_W.norm(), 0.05);
  EXPECT_EQ(loop_->last_snapshot().read_failures, 0);
}

TEST_P(CanRtLoopTest, EnabledFromTheFirstTick) {
  // wbcd --autostart: ENABLE before the drives are enabled (they follow within a few cycles).
  Command(Request::kEnable);
  Ticks(2.0);
  EXPECT_EQ(mode(), Mode::kActive) << LastTransition();
  EXPECT_NEAR(f_->rig_->state().base_position_W.z(), StandingZ(), 0.03);
}

TEST_P(CanRtLoopTest, DrivesAShortDistance) {
  Command(Request::kEnable);
  Ticks(0.5);
  const double x0 = f_->rig_->state().base_position_W.x();
  const int n = static_cast<int>(4.0 / GetParam());
  for (int i = 0; i < n; ++i) {
    SendDrive(i * GetParam(), 0.3);
    Tick();
  }
  EXPECT_EQ(mode(), Mode::kActive) << LastTransition();
  // 0.09 m of ramp and 3.4 s at 0.3 m/s: about 1.1 m.
  EXPECT_NEAR(f_->rig_->state().base_position_W.x() - x0, 1.11, 0.15);
  EXPECT_NEAR(f_->rig_->state().base_position_W.z(), StandingZ(), 0.03);
}

TEST_P(CanRtLoopTest, DriveFaultDampsThenClearFaultAndEnableRecover) {
  Command(Request::kEnable);
  Ticks(0.5);
  f_->rig_->Apply({0.0, rig::FaultAction::kDriveFault, "lf_wheel", 0x2310, 0.0, "test"},
                  f_->NowUs());
  Ticks(0.1);
  EXPECT_EQ(mode(), Mode::kDamping);
  EXPECT_EQ(loop_->last_snapshot().last_transition().reason, Reason::kDriveFault);
  EXPECT_EQ(loop_->last_snapshot().last_transition().detail.device, f_->DeviceIndex("lf_wheel"));
  Ticks(1.5);  // damping_duration_s = 1 s, then FAULT (torque off: the rig holds the joints)
  EXPECT_EQ(mode(), Mode::kFault);
  Ticks(10.0);  // as long as the VM test leaves it there
  // The damping phase let the robot sink (damping torques only, by design: docs/daemon.md);
  // the rig puts it back on its wheels before the next test, as a person would.
  f_->rig_->Apply({0.0, rig::FaultAction::kResetWorld, "", 0, 0.0, "test"}, f_->NowUs());
  Ticks(0.5);
  Command(Request::kClearFault);
  Ticks(1.5);
  EXPECT_EQ(mode(), Mode::kStandby);
  Command(Request::kEnable);
  Ticks(1.0);
  EXPECT_EQ(mode(), Mode::kActive);
  EXPECT_NEAR(f_->rig_->state().base_position_W.z(), StandingZ(), 0.05);
}

// A node that resets while ACTIVE (here by another master's NMT reset communication) lost its
// PDO mapping: FAULT, and CLEAR_FAULT cannot leave it (docs/can.md, "Faults").
TEST_P(CanRtLoopTest, ANodeResetFaultsAndClearFaultCannotLeaveIt) {
  Command(Request::kEnable);
  Ticks(0.5);
  const int d = f_->DeviceIndex("lf_wheel");
  const hal::CanDeviceConfig& dev = f_->map_.devices[static_cast<std::size_t>(d)];
  f_->Inject(dev.bus, hal::canopen::MakeNmtCommand(hal::canopen::NmtCommand::kResetCommunication,
                                                   dev.node_id));
  Ticks(2.0);
  EXPECT_EQ(mode(), Mode::kFault) << LastTransition();
  const Transition& t = loop_->last_snapshot().last_transition();
  EXPECT_EQ(t.cause, Reason::kDriveFault) << LastTransition();
  EXPECT_EQ(t.detail.device, d) << LastTransition();
  Command(Request::kClearFault);
  Ticks(2.0);
  EXPECT_EQ(mode(), Mode::kFault) << LastTransition();
}

// The planner's drive mission (as wbcd-planner builds it from the robot's state), the clock in
// ticks as in the VM test.
TEST_P(CanRtLoopTest, DrivesThePlannersDriveMission) {
  Command(Request::kEnable);
  Ticks(0.5);
  const wbc::Model& model = f_->robot_->model;
  const Config& config = f_->robot_->config;
  const sim::Scenario scenario = sim::LoadScenario(
      std::string(WBCD_SOURCE_DIR) + "/config/scenarios/drive.yaml", {"drive.speed_m_s=0.3"});
  const robot_state_t& st = loop_->last_snapshot().state;
  Eigen::VectorXd q = model.NeutralConfiguration();
  for (int k = 0; k < 3; ++k) q(k) = st.p_WB[k];
  for (int k = 0; k < 4; ++k) q(3 + k) = st.quat_WB_xyzw[k];
  for (int i = 0; i < model.num_joints(); ++i) q(7 + i) = st.q[i];
  std::array<int, 4> wheels{};
  for (int w = 0; w < 4; ++w)
    wheels[static_cast<std::size_t>(w)] = 7 + robot_state_t::WHEEL_OFFSET + w;
  const std::unique_ptr<planner::Mission> mission =
      sim::MakeMissionAt(scenario, model, q, wheels, config.robot.nominal_posture,
                         config.robot.wheel_radius_m, config.robot.end_effector_frame);
  const double x0 = f_->rig_->state().base_position_W.x();
  AcceptedReference r;
  r.ref.posture = config.robot.nominal_posture;
  r.wheel_modes = {1, 1, 1, 1};
  const int n = static_cast<int>(4.0 / GetParam());
  for (int i = 0; i < n; ++i) {
    mission->Reference(i * GetParam(), &r.ref);
    r.seq = i + 1;
    r.accepted_us = timing_.wake_us + period_us_;
    r.valid_us = 100'000;
    channels_->references.Write(r);
    Tick();
  }
  EXPECT_EQ(mode(), Mode::kActive) << LastTransition();
  EXPECT_GT(f_->rig_->state().base_position_W.x() - x0, 0.7);
}

// 1 kHz (the robot) and 50 Hz (the VM). At 25 Hz the controller is unstable (tried: the robot
// leaves the ground within 30 ticks), so the VM cannot go lower.
INSTANTIATE_TEST_SUITE_P(Rates, CanRtLoopTest, ::testing::Values(0.001, 0.02));

}  // namespace
}  // namespace wbcd
