// The hydraulic joint node protocol: status word decoding, the emulated node's FSM from every
// state, the master with the node (enable, hold, fault and reset), and the actuator model
// (first-order torque response, bumpless entry to ACTIVE, chamber pressures).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <type_traits>
#include <vector>

#include "hal/devices/emergency.h"
#include "hal/devices/hydraulic_joint.h"
#include "sim_backend/rig/hydraulic_joint_device.h"

namespace {

using hal::devices::DecodeHydraulicStatus;
using hal::devices::HydraulicGoal;
using hal::devices::HydraulicJointMaster;
using hal::devices::HydraulicState;
using rig::HydraulicJointDevice;
namespace hydraulic = hal::devices::hydraulic;

using H = HydraulicState;

static_assert(noexcept(std::declval<HydraulicJointMaster&>().Update(0)));
static_assert(noexcept(std::declval<HydraulicJointDevice&>().Step()));
static_assert(std::is_trivially_copyable_v<HydraulicJointMaster>);
static_assert(std::is_trivially_copyable_v<HydraulicJointDevice>);

TEST(HydraulicStatus, DecodesEveryStateAndRejectsCorruptWords) {
  EXPECT_EQ(DecodeHydraulicStatus(0x0000), H::kInit);
  EXPECT_EQ(DecodeHydraulicStatus(0x0209), H::kDisabled);  // + ready, remote
  EXPECT_EQ(DecodeHydraulicStatus(0x020A), H::kHold);
  EXPECT_EQ(DecodeHydraulicStatus(0x120C), H::kActive);  // + setpoint followed
  EXPECT_EQ(DecodeHydraulicStatus(0x0210), H::kFault);
  EXPECT_EQ(DecodeHydraulicStatus(0x0003), H::kUnknown);  // two state bits
  EXPECT_EQ(DecodeHydraulicStatus(0x0014), H::kUnknown);
  for (H s : {H::kDisabled, H::kHold, H::kActive, H::kFault}) {
    EXPECT_EQ(DecodeHydraulicStatus(hal::devices::HydraulicStateBit(s) | 0xFE08), s)
        << hal::devices::ToString(s);
  }
}

HydraulicJointDevice::Config TestConfig() {
  HydraulicJointDevice::Config c;
  c.cycle_s = 1e-3;
  c.torque_bandwidth_hz = 20.0;
  c.nm_per_lsb = 0.01;
  c.max_torque_nm = 250.0;
  c.piston_area_m2 = 3.0e-4;
  c.lever_arm_m = 0.045;
  c.supply_pressure_mpa = 20.0;
  return c;
}

void Apply(HydraulicJointDevice* d, std::uint16_t cw) {
  d->OnControlWord(cw);
  d->Step();
}

void BringTo(HydraulicJointDevice* d, H target) {
  if (target == H::kInit) return;
  Apply(d, hydraulic::kCmdDisable);
  if (target == H::kDisabled) return;
  if (target == H::kFault) {
    d->InjectFault(hal::devices::kErrorSupplyPressure);
    Apply(d, hydraulic::kCmdDisable);
    return;
  }
  Apply(d, hydraulic::kCmdHold);
  if (target == H::kHold) return;
  Apply(d, hydraulic::kCmdActive);
}

TEST(HydraulicDevice, EveryCommandFromEveryState) {
  const std::array<std::uint16_t, 5> cmds = {
      hydraulic::kCmdDisable, hydraulic::kCmdHold, hydraulic::kCmdActive,
      hydraulic::kCwActiveEnable,  // bit 2 without bit 1: not ACTIVE, and not even HOLD
      hydraulic::kCmdFaultReset};
  const std::array<H, 5> states = {H::kInit, H::kDisabled, H::kHold, H::kActive, H::kFault};
  const std::array<std::array<H, 5>, 5> expected = {{
      {H::kDisabled, H::kDisabled, H::kDisabled, H::kDisabled, H::kDisabled},  // INIT
      {H::kDisabled, H::kHold, H::kHold, H::kDisabled, H::kDisabled},          // DISABLED
      {H::kDisabled, H::kHold, H::kActive, H::kDisabled, H::kDisabled},        // HOLD
      {H::kDisabled, H::kHold, H::kActive, H::kDisabled, H::kDisabled},        // ACTIVE
      {H::kFault, H::kFault, H::kFault, H::kFault, H::kDisabled},              // FAULT
  }};
  for (std::size_t i = 0; i < states.size(); ++i) {
    for (std::size_t j = 0; j < cmds.size(); ++j) {
      HydraulicJointDevice d(TestConfig());
      BringTo(&d, states[i]);
      ASSERT_EQ(d.state(), states[i]);
      ASSERT_EQ(DecodeHydraulicStatus(d.status_word()), states[i]);
      Apply(&d, cmds[j]);
      EXPECT_EQ(d.state(), expected[i][j])
          << "from " << hal::devices::ToString(states[i]) << " with 0x" << std::hex << cmds[j];
      EXPECT_EQ(d.joint_mode(), d.state() == H::kActive ? HydraulicJointDevice::JointMode::kTorque
                                                        : HydraulicJointDevice::JointMode::kHeld);
    }
  }
}

TEST(HydraulicDevice, StatusBits) {
  HydraulicJointDevice d(TestConfig());
  EXPECT_EQ(d.status_word(), 0);  // INIT: nothing
  BringTo(&d, H::kHold);
  EXPECT_NE(d.status_word() & hydraulic::kSwReady, 0);
  EXPECT_NE(d.status_word() & hydraulic::kSwRemote, 0);
  EXPECT_EQ(d.status_word() & hydraulic::kSwSetpointFollowed, 0);
  Apply(&d, hydraulic::kCmdActive);
  EXPECT_NE(d.status_word() & hydraulic::kSwSetpointFollowed, 0);
  d.OnTorqueSetpoint(30000);  // 300 N m > 250 N m
  Apply(&d, hydraulic::kCmdActive);
  EXPECT_NE(d.status_word() & hydraulic::kSwLimitActive, 0);
  d.InjectFault(hal::devices::kErrorSupplyPressure);
  EXPECT_EQ(d.status_word() & hydraulic::kSwReady, 0);
  EXPECT_EQ(d.status_word() & hydraulic::kSwStateMask, hydraulic::kSwFault);
}

TEST(HydraulicDevice, FirstOrderTorqueResponseAtTheConfiguredBandwidth) {
  HydraulicJointDevice d(TestConfig());
  BringTo(&d, H::kActive);
  d.OnTorqueSetpoint(10000);  // 100 N m
  // After one time constant 1 / (2 pi f) the response has covered 1 - 1/e of the step.
  const int n = static_cast<int>(std::lround(1.0 / (2.0 * std::numbers::pi * 20.0) / 1e-3));
  for (int i = 0; i < n; ++i) Apply(&d, hydraulic::kCmdActive);
  const double expected = 100.0 * (1.0 - std::exp(-n * 2.0 * std::numbers::pi * 20.0 * 1e-3));
  EXPECT_NEAR(d.actuator_torque_nm(), expected, 1e-9);
  EXPECT_NEAR(d.actuator_torque_nm(), 100.0 * (1.0 - std::exp(-1.0)), 1.5);
  for (int i = 0; i < 1000; ++i) Apply(&d, hydraulic::kCmdActive);
  EXPECT_NEAR(d.actuator_torque_nm(), 100.0, 1e-6);
  EXPECT_EQ(d.torque_actual(), 10000);
  // A setpoint beyond 0x2112 saturates at the max torque.
  d.OnTorqueSetpoint(-32768);
  for (int i = 0; i < 1000; ++i) Apply(&d, hydraulic::kCmdActive);
  EXPECT_NEAR(d.actuator_torque_nm(), -250.0, 1e-6);
}

TEST(HydraulicDevice, EntersActiveBumplessAndHoldTakesOverTheLoad) {
  HydraulicJointDevice d(TestConfig());
  BringTo(&d, H::kHold);
  d.SetHeldTorque(-120.0);  // the hold carries the leg's weight
  Apply(&d, hydraulic::kCmdHold);
  EXPECT_DOUBLE_EQ(d.actuator_torque_nm(), -120.0);
  EXPECT_EQ(d.torque_actual(), -12000);  // the load cell sees what the hold carries
  d.OnTorqueSetpoint(-12000);
  Apply(&d, hydraulic::kCmdActive);
  ASSERT_EQ(d.state(), H::kActive);
  EXPECT_DOUBLE_EQ(d.actuator_torque_nm(), -120.0);  // no step to zero
  d.OnTorqueSetpoint(-5000);
  for (int i = 0; i < 5; ++i) Apply(&d, hydraulic::kCmdActive);
  const double tau = d.actuator_torque_nm();
  EXPECT_GT(tau, -120.0);
  Apply(&d, hydraulic::kCmdHold);
  EXPECT_EQ(d.state(), H::kHold);
  EXPECT_DOUBLE_EQ(d.actuator_torque_nm(), tau);
}

TEST(HydraulicDevice, ChamberPressuresCarryTheTorque) {
  const HydraulicJointDevice::Config c = TestConfig();
  HydraulicJointDevice d(c);
  BringTo(&d, H::kHold);
  EXPECT_DOUBLE_EQ(d.pressure_a_mpa(), 10.0);  // no load: both at the mean
  EXPECT_DOUBLE_EQ(d.pressure_b_mpa(), 10.0);
  d.SetHeldTorque(135.0);
  Apply(&d, hydraulic::kCmdHold);
  // 135 N m / (3e-4 m^2 * 0.045 m) = 10 MPa.
  EXPECT_NEAR(d.pressure_a_mpa() - d.pressure_b_mpa(), 10.0, 1e-9);
  EXPECT_NEAR(d.pressure_a_mpa() + d.pressure_b_mpa(), 20.0, 1e-9);
  EXPECT_EQ(d.pressure_a(), 1500);  // 15 MPa in 0.01 MPa
  EXPECT_EQ(d.pressure_b(), 500);
  EXPECT_EQ(d.supply_pressure(), 2000);
  d.SetHeldTorque(-1000.0);  // beyond what the supply can hold: clamped to [0, supply]
  Apply(&d, hydraulic::kCmdHold);
  EXPECT_DOUBLE_EQ(d.pressure_a_mpa(), 0.0);
  EXPECT_DOUBLE_EQ(d.pressure_b_mpa(), 20.0);
  EXPECT_EQ(d.torque_actual(), -32768);  // -100000 LSB saturates, never wraps
}

TEST(HydraulicPressure, CodecSaturates) {
  EXPECT_EQ(hydraulic::EncodePressure(12.346), 1235);
  EXPECT_DOUBLE_EQ(hydraulic::DecodePressure(1235), 12.35);
  EXPECT_EQ(hydraulic::EncodePressure(-1.0), 0);
  EXPECT_EQ(hydraulic::EncodePressure(1000.0), 65535);
}

TEST(HydraulicMaster, CommandForEveryStateAndGoal) {
  struct Row {
    std::uint16_t status;
    std::uint16_t active, hold, disabled;
  };
  const std::array<Row, 7> rows = {{
      {0x0000, 0x0, 0x0, 0x0},  // INIT
      {0x0001, 0x0, 0x0, 0x0},  // DISABLED, not ready: stay
      {0x0009, 0x2, 0x2, 0x0},  // DISABLED, ready
      {0x000A, 0x6, 0x2, 0x0},  // HOLD
      {0x000C, 0x6, 0x2, 0x0},  // ACTIVE
      {0x0010, 0x0, 0x0, 0x0},  // FAULT (no reset asked)
      {0x0006, 0x0, 0x0, 0x0},  // corrupt
  }};
  for (const Row& r : rows) {
    HydraulicJointMaster m;
    m.set_goal(HydraulicGoal::kActive);
    EXPECT_EQ(m.Update(r.status), r.active) << std::hex << r.status;
    m.set_goal(HydraulicGoal::kHold);
    EXPECT_EQ(m.Update(r.status), r.hold) << std::hex << r.status;
    m.set_goal(HydraulicGoal::kDisabled);
    EXPECT_EQ(m.Update(r.status), r.disabled) << std::hex << r.status;
  }
}

struct Loop {
  void Cycle(std::int16_t desired) {
    const std::uint16_t cw = master.Update(node.status_word());
    sent.push_back(cw);
    sent_setpoint.push_back(master.Setpoint(desired));
    node.OnControlWord(cw);
    node.OnTorqueSetpoint(sent_setpoint.back());
    node.Step();
    states.push_back(node.state());
  }
  int RunUntil(H s, std::int16_t desired, int max = 100) {
    for (int i = 1; i <= max; ++i) {
      Cycle(desired);
      if (node.state() == s) return i;
    }
    return -1;
  }
  HydraulicJointMaster master;
  HydraulicJointDevice node{TestConfig()};
  std::vector<std::uint16_t> sent;
  std::vector<std::int16_t> sent_setpoint;
  std::vector<H> states;
};

TEST(HydraulicLoop, EnableSequenceAndSetpointGate) {
  Loop loop;
  loop.master.set_goal(HydraulicGoal::kActive);
  EXPECT_EQ(loop.RunUntil(H::kActive, 5000), 3);
  const std::vector<H> path = {H::kDisabled, H::kHold, H::kActive};
  EXPECT_EQ(loop.states, path);
  const std::vector<std::uint16_t> cws = {0x0, 0x2, 0x6};
  EXPECT_EQ(loop.sent, cws);
  // Zero before HOLD, the controller's setpoint from HOLD on (bumpless entry to ACTIVE).
  const std::vector<std::int16_t> sps = {0, 0, 5000};
  EXPECT_EQ(loop.sent_setpoint, sps);
  loop.Cycle(5000);
  EXPECT_TRUE(loop.master.torque_applied());
  EXPECT_TRUE(loop.master.goal_reached());
  // Goal hold: back to HOLD, the setpoint drops to zero.
  loop.master.set_goal(HydraulicGoal::kHold);
  loop.Cycle(5000);
  EXPECT_EQ(loop.node.state(), H::kHold);
  EXPECT_EQ(loop.sent_setpoint.back(), 0);
  loop.master.set_goal(HydraulicGoal::kDisabled);
  loop.Cycle(5000);
  EXPECT_EQ(loop.node.state(), H::kDisabled);
}

TEST(HydraulicLoop, FaultIsLeftOnlyOnRequest) {
  Loop loop;
  loop.master.set_goal(HydraulicGoal::kActive);
  ASSERT_GT(loop.RunUntil(H::kActive, 1000), 0);
  loop.node.OnMasterHeartbeatLost();
  EXPECT_EQ(loop.node.state(), H::kFault);
  EXPECT_EQ(loop.node.joint_mode(), HydraulicJointDevice::JointMode::kHeld);
  EXPECT_EQ(loop.node.error_code(), 0x8130);
  hal::devices::Emcy e;
  ASSERT_TRUE(loop.node.TakeEmcy(&e));
  EXPECT_EQ(e.error_code, 0x8130);
  const std::size_t before = loop.sent.size();
  for (int i = 0; i < 200; ++i) loop.Cycle(1000);
  for (std::size_t i = before; i < loop.sent.size(); ++i) {
    ASSERT_EQ(loop.sent[i], 0x0000);
    ASSERT_EQ(loop.sent_setpoint[i], 0);
  }
  EXPECT_TRUE(loop.master.in_fault());

  loop.master.RequestFaultReset();
  const std::size_t at_request = loop.sent.size();
  EXPECT_EQ(loop.RunUntil(H::kActive, 1000), 4);
  // 0x0000, the 0x0008 edge (-> DISABLED), hold, active.
  const std::vector<std::uint16_t> cws(loop.sent.begin() + at_request, loop.sent.end());
  const std::vector<std::uint16_t> expected = {0x0, 0x8, 0x2, 0x6};
  EXPECT_EQ(cws, expected);
  ASSERT_TRUE(loop.node.TakeEmcy(&e));
  EXPECT_EQ(e.error_code, 0x0000);
}

TEST(HydraulicLoop, LatchedFaultResetFails) {
  Loop loop;
  loop.master.set_goal(HydraulicGoal::kActive);
  ASSERT_GT(loop.RunUntil(H::kActive, 0), 0);
  loop.node.InjectFault(hal::devices::kErrorSupplyPressure, rig::FaultPersistence::kLatched);
  loop.master.RequestFaultReset();
  for (int i = 0; i < HydraulicJointMaster::kFaultResetTimeoutCycles + 10; ++i) loop.Cycle(0);
  EXPECT_EQ(loop.node.state(), H::kFault);
  EXPECT_TRUE(loop.master.reset_failed());
  loop.node.ClearInjectedFaults();
  loop.master.RequestFaultReset();
  EXPECT_GT(loop.RunUntil(H::kActive, 0), 0);
}

TEST(HydraulicDevice, StuckSensor) {
  HydraulicJointDevice d(TestConfig());
  d.SetPositionActual(-5);
  d.StickPositionSensor(true);
  d.SetPositionActual(99);
  d.SetVelocityActual(3);
  EXPECT_EQ(d.position_actual(), -5);
  EXPECT_EQ(d.velocity_actual(), 0);
  d.StickPositionSensor(false);
  d.SetPositionActual(99);
  EXPECT_EQ(d.position_actual(), 99);
}

TEST(HydraulicProfile, PdoObjectsFitTwoClassicalTpdos) {
  int bits = 0;
  for (const auto& o : hydraulic::kTpdoObjects) bits += o.bit_length;
  EXPECT_EQ(bits, 128);
  for (const auto& o : hydraulic::kTpdoObjects) {
    EXPECT_GE(o.index, 0x2100);  // never a CiA 402 object
    EXPECT_LT(o.index, 0x2200);
  }
}

}  // namespace
