// CiA 402: statusword decoding, the emulated drive's state machine from every state, and the
// master closing the loop with it (enable, quick stop, fault and fault reset).
#include <gtest/gtest.h>

#include <array>
#include <type_traits>
#include <vector>

#include "hal/devices/cia402.h"
#include "hal/devices/emergency.h"
#include "sim_backend/rig/cia402_device.h"

namespace {

using hal::devices::Cia402Goal;
using hal::devices::Cia402Master;
using hal::devices::Cia402State;
using hal::devices::DecodeStatusword;
using rig::Cia402Device;
namespace cia402 = hal::devices::cia402;

using S = Cia402State;

// The per-cycle calls may not throw, and the objects hold no heap memory (plain values only).
static_assert(noexcept(std::declval<Cia402Master&>().Update(0)));
static_assert(noexcept(std::declval<Cia402Device&>().Step()));
static_assert(std::is_trivially_copyable_v<Cia402Master>);
static_assert(std::is_trivially_copyable_v<Cia402Device>);

constexpr std::array<S, 8> kStates = {
    S::kNotReadyToSwitchOn, S::kSwitchOnDisabled, S::kReadyToSwitchOn,     S::kSwitchedOn,
    S::kOperationEnabled,   S::kQuickStopActive,  S::kFaultReactionActive, S::kFault};

TEST(Cia402Statusword, DecodesTypicalDriveValues) {
  // Values as drives send them: with voltage enabled (bit 4), remote (bit 9), and in OPERATION
  // ENABLED the CST "target followed" bit 12.
  EXPECT_EQ(DecodeStatusword(0x0000), S::kNotReadyToSwitchOn);
  EXPECT_EQ(DecodeStatusword(0x0250), S::kSwitchOnDisabled);
  EXPECT_EQ(DecodeStatusword(0x0231), S::kReadyToSwitchOn);
  EXPECT_EQ(DecodeStatusword(0x0233), S::kSwitchedOn);
  EXPECT_EQ(DecodeStatusword(0x1237), S::kOperationEnabled);
  EXPECT_EQ(DecodeStatusword(0x0217), S::kQuickStopActive);
  EXPECT_EQ(DecodeStatusword(0x021F), S::kFaultReactionActive);
  EXPECT_EQ(DecodeStatusword(0x0218), S::kFault);
  // Bit 5 is "don't care" under the 0x4F masks.
  EXPECT_EQ(DecodeStatusword(0x0028), S::kFault);
  EXPECT_EQ(DecodeStatusword(0x0060), S::kSwitchOnDisabled);
  // ... but not under 0x6F: 0x0007 is QUICK STOP ACTIVE, 0x0027 OPERATION ENABLED.
  EXPECT_EQ(DecodeStatusword(0x0007), S::kQuickStopActive);
  EXPECT_EQ(DecodeStatusword(0x0027), S::kOperationEnabled);
  // Patterns of no state.
  EXPECT_EQ(DecodeStatusword(0x004F), S::kUnknown);
  EXPECT_EQ(DecodeStatusword(0x0001), S::kUnknown);
  EXPECT_EQ(DecodeStatusword(0x0003), S::kUnknown);
}

TEST(Cia402Statusword, EveryStateRoundTripsWithAnyDontCareBits) {
  // Bits 4 and 7..15 never take part in the decoding.
  const std::array<std::uint16_t, 4> extras = {0x0000, 0x0010, 0x0290, 0xFF90};
  for (S s : kStates) {
    for (std::uint16_t extra : extras) {
      const std::uint16_t sw = hal::devices::StatuswordBits(s) | extra;
      EXPECT_EQ(DecodeStatusword(sw), s) << hal::devices::ToString(s) << " sw=0x" << std::hex << sw;
    }
  }
  EXPECT_EQ(DecodeStatusword(hal::devices::StatuswordBits(S::kUnknown)), S::kUnknown);
}

// --- The emulated drive, state by state -------------------------------------------------------

Cia402Device::Config TestConfig() {
  Cia402Device::Config c;
  c.quick_stop_option_code = 2;
  c.quick_stop_ramp_cycles = 10;
  c.fault_reaction_cycles = 3;
  c.max_torque_permille = 3000;
  return c;
}

void Apply(Cia402Device* d, std::uint16_t cw) {
  d->OnControlword(cw);
  d->Step();
}

// Brings a fresh drive to `target` by commands (and an injected fault for the fault states).
void BringTo(Cia402Device* d, S target) {
  d->OnModesOfOperation(cia402::kModeCst);
  if (target == S::kNotReadyToSwitchOn) return;
  Apply(d, 0x0000);  // -> SWITCH ON DISABLED
  if (target == S::kSwitchOnDisabled) return;
  if (target == S::kFaultReactionActive || target == S::kFault) {
    d->InjectFault(hal::devices::kErrorOvercurrent);
    if (target == S::kFault) {
      for (int i = 0; i < 3; ++i) Apply(d, 0x0000);
    }
    return;
  }
  Apply(d, cia402::kCmdShutdown);
  if (target == S::kReadyToSwitchOn) return;
  Apply(d, cia402::kCmdSwitchOn);
  if (target == S::kSwitchedOn) return;
  Apply(d, cia402::kCmdEnableOperation);
  if (target == S::kOperationEnabled) return;
  Apply(d, cia402::kCmdQuickStop);  // -> QUICK STOP ACTIVE, ramp of 10 cycles
}

TEST(Cia402Device, EveryCommandFromEveryState) {
  struct Cmd {
    const char* name;
    std::uint16_t cw;
  };
  const std::array<Cmd, 6> cmds = {{{"shutdown", cia402::kCmdShutdown},
                                    {"switch on", cia402::kCmdSwitchOn},
                                    {"enable operation", cia402::kCmdEnableOperation},
                                    {"disable voltage", cia402::kCmdDisableVoltage},
                                    {"quick stop", cia402::kCmdQuickStop},
                                    {"fault reset", cia402::kCmdFaultReset}}};
  // CiA 402 transitions (numbers in cia402_device.cc); quick-stop option 2 (no transition 16).
  const std::array<std::array<S, 6>, 8> expected = {{
      // NOT READY: initialises by itself (1), whatever the command.
      {S::kSwitchOnDisabled, S::kSwitchOnDisabled, S::kSwitchOnDisabled, S::kSwitchOnDisabled,
       S::kSwitchOnDisabled, S::kSwitchOnDisabled},
      // SWITCH ON DISABLED: only shutdown (2).
      {S::kReadyToSwitchOn, S::kSwitchOnDisabled, S::kSwitchOnDisabled, S::kSwitchOnDisabled,
       S::kSwitchOnDisabled, S::kSwitchOnDisabled},
      // READY: switch on (3), and enable operation passes through SWITCHED ON; 7.
      {S::kReadyToSwitchOn, S::kSwitchedOn, S::kSwitchedOn, S::kSwitchOnDisabled,
       S::kSwitchOnDisabled, S::kReadyToSwitchOn},
      // SWITCHED ON: 6, 4, 10.
      {S::kReadyToSwitchOn, S::kSwitchedOn, S::kOperationEnabled, S::kSwitchOnDisabled,
       S::kSwitchOnDisabled, S::kSwitchedOn},
      // OPERATION ENABLED: 8, 5, 9, 11.
      {S::kReadyToSwitchOn, S::kSwitchedOn, S::kOperationEnabled, S::kSwitchOnDisabled,
       S::kQuickStopActive, S::kOperationEnabled},
      // QUICK STOP ACTIVE: only disable voltage (12) before the ramp ends.
      {S::kQuickStopActive, S::kQuickStopActive, S::kQuickStopActive, S::kSwitchOnDisabled,
       S::kQuickStopActive, S::kQuickStopActive},
      // FAULT REACTION ACTIVE: commands ignored.
      {S::kFaultReactionActive, S::kFaultReactionActive, S::kFaultReactionActive,
       S::kFaultReactionActive, S::kFaultReactionActive, S::kFaultReactionActive},
      // FAULT: only the fault reset edge (15).
      {S::kFault, S::kFault, S::kFault, S::kFault, S::kFault, S::kSwitchOnDisabled},
  }};
  for (std::size_t i = 0; i < kStates.size(); ++i) {
    for (std::size_t j = 0; j < cmds.size(); ++j) {
      Cia402Device d(TestConfig());
      BringTo(&d, kStates[i]);
      ASSERT_EQ(d.state(), kStates[i]);
      ASSERT_EQ(DecodeStatusword(d.statusword()), kStates[i]);
      Apply(&d, cmds[j].cw);
      EXPECT_EQ(d.state(), expected[i][j])
          << "from " << hal::devices::ToString(kStates[i]) << " with " << cmds[j].name;
      EXPECT_EQ(DecodeStatusword(d.statusword()), d.state());
    }
  }
}

TEST(Cia402Device, QuickStopOptionDecidesTheEndOfTheStop) {
  {
    // Option 2: the torque ramps to zero, then SWITCH ON DISABLED by itself.
    Cia402Device d(TestConfig());
    BringTo(&d, S::kOperationEnabled);
    d.OnTargetTorque(1000);
    Apply(&d, cia402::kCmdEnableOperation);
    ASSERT_DOUBLE_EQ(d.applied_torque_fraction(), 1.0);
    Apply(&d, cia402::kCmdQuickStop);
    ASSERT_EQ(d.state(), S::kQuickStopActive);
    EXPECT_TRUE(d.torque_enabled());
    EXPECT_NEAR(d.applied_torque_fraction(), 0.9, 1e-12);  // 1 of 10 ramp cycles
    EXPECT_EQ(d.statusword() & cia402::kSwQuickStop, 0);   // bit 5 low: quick stop active
    for (int i = 0; i < 9; ++i) Apply(&d, cia402::kCmdQuickStop);
    EXPECT_EQ(d.applied_torque_fraction(), 0.0);
    EXPECT_EQ(d.state(), S::kQuickStopActive);
    Apply(&d, cia402::kCmdQuickStop);
    EXPECT_EQ(d.state(), S::kSwitchOnDisabled);
  }
  {
    // Option 6: stays in QUICK STOP ACTIVE; enable operation goes back (transition 16).
    Cia402Device::Config c = TestConfig();
    c.quick_stop_option_code = 6;
    Cia402Device d(c);
    BringTo(&d, S::kQuickStopActive);
    for (int i = 0; i < 30; ++i) Apply(&d, cia402::kCmdQuickStop);
    EXPECT_EQ(d.state(), S::kQuickStopActive);
    Apply(&d, cia402::kCmdEnableOperation);
    EXPECT_EQ(d.state(), S::kOperationEnabled);
  }
}

TEST(Cia402Device, TorqueOnlyInOperationEnabledAndCst) {
  Cia402Device d(TestConfig());
  d.OnTargetTorque(500);
  BringTo(&d, S::kSwitchedOn);
  EXPECT_FALSE(d.torque_enabled());
  EXPECT_EQ(d.applied_torque_fraction(), 0.0);
  Apply(&d, cia402::kCmdEnableOperation);
  ASSERT_EQ(d.state(), S::kOperationEnabled);
  EXPECT_TRUE(d.torque_enabled());
  EXPECT_DOUBLE_EQ(d.applied_torque_fraction(), 0.5);
  EXPECT_EQ(d.torque_actual(), 500);
  EXPECT_NE(d.statusword() & cia402::kSwTargetFollowed, 0);
  EXPECT_NE(d.statusword() & cia402::kSwRemote, 0);
  EXPECT_NE(d.statusword() & cia402::kSwVoltageEnabled, 0);

  // Another mode (CSP): enabled, but the target torque is not followed.
  d.OnModesOfOperation(8);
  Apply(&d, cia402::kCmdEnableOperation);
  EXPECT_EQ(d.modes_of_operation_display(), 8);
  EXPECT_FALSE(d.torque_enabled());
  EXPECT_EQ(d.applied_torque_fraction(), 0.0);
  EXPECT_EQ(d.statusword() & cia402::kSwTargetFollowed, 0);

  // Back to CST; a target beyond 0x6072 saturates and raises the internal limit bit 11.
  d.OnModesOfOperation(cia402::kModeCst);
  d.OnTargetTorque(-5000);
  Apply(&d, cia402::kCmdEnableOperation);
  EXPECT_EQ(d.torque_actual(), -3000);
  EXPECT_NE(d.statusword() & cia402::kSwInternalLimitActive, 0);
}

TEST(Cia402Device, FaultsQueueEmcyAndHeartbeatLossFaults) {
  Cia402Device d(TestConfig());
  BringTo(&d, S::kOperationEnabled);
  d.OnTargetTorque(700);
  Apply(&d, cia402::kCmdEnableOperation);
  d.OnMasterHeartbeatLost();
  EXPECT_EQ(d.state(), S::kFaultReactionActive);
  Apply(&d, cia402::kCmdEnableOperation);
  EXPECT_EQ(d.applied_torque_fraction(), 0.0);  // the reaction disables the drive at once
  EXPECT_EQ(d.error_code(), hal::devices::kErrorHeartbeat);
  hal::devices::Emcy e;
  ASSERT_TRUE(d.TakeEmcy(&e));
  EXPECT_EQ(e.error_code, 0x8130);
  EXPECT_EQ(e.error_register, hal::devices::kErrRegGeneric | hal::devices::kErrRegCommunication);
  EXPECT_FALSE(d.TakeEmcy(&e));
  Apply(&d, 0x0000);
  Apply(&d, 0x0000);
  EXPECT_EQ(d.state(), S::kFault);
  Apply(&d, 0x0080);
  EXPECT_EQ(d.state(), S::kSwitchOnDisabled);
  EXPECT_EQ(d.error_code(), 0);
  ASSERT_TRUE(d.TakeEmcy(&e));
  EXPECT_EQ(e.error_code, 0x0000);  // "error reset"
  EXPECT_EQ(e.error_register, 0);
}

TEST(Cia402Device, HeldFaultResetBitIsNoEdge) {
  Cia402Device d(TestConfig());
  BringTo(&d, S::kSwitchOnDisabled);
  Apply(&d, 0x0080);  // bit 7 rises while not in FAULT: no effect, and the edge is spent
  d.InjectFault(hal::devices::kErrorOvertemperature);
  for (int i = 0; i < 10; ++i) Apply(&d, 0x0080);
  EXPECT_EQ(d.state(), S::kFault);
}

TEST(Cia402Device, StuckSensorStopsUpdating) {
  Cia402Device d(TestConfig());
  d.SetPositionActual(100);
  d.SetVelocityActual(7);
  d.StickPositionSensor(true);
  d.SetPositionActual(200);
  d.SetVelocityActual(8);
  EXPECT_EQ(d.position_actual(), 100);
  EXPECT_EQ(d.velocity_actual(), 7);
  d.ClearInjectedFaults();
  d.SetPositionActual(300);
  EXPECT_EQ(d.position_actual(), 300);
}

// --- The master, alone and with the drive ------------------------------------------------------

TEST(Cia402Master, CommandForEveryStateAndGoal) {
  struct Row {
    S state;
    std::uint16_t enabled, disabled, quick_stop;
  };
  const std::array<Row, 9> rows = {{
      {S::kNotReadyToSwitchOn, 0x00, 0x00, 0x02},
      {S::kSwitchOnDisabled, 0x06, 0x00, 0x02},
      {S::kReadyToSwitchOn, 0x07, 0x00, 0x02},
      {S::kSwitchedOn, 0x0F, 0x00, 0x02},
      {S::kOperationEnabled, 0x0F, 0x00, 0x02},
      {S::kQuickStopActive, 0x00, 0x00, 0x02},
      {S::kFaultReactionActive, 0x00, 0x00, 0x00},
      {S::kFault, 0x00, 0x00, 0x00},
      {S::kUnknown, 0x00, 0x00, 0x02},
  }};
  for (const Row& r : rows) {
    const std::uint16_t sw = hal::devices::StatuswordBits(r.state);
    Cia402Master m;
    m.set_goal(Cia402Goal::kEnabled);
    EXPECT_EQ(m.Update(sw), r.enabled) << hal::devices::ToString(r.state);
    EXPECT_EQ(m.state(), r.state);
    EXPECT_EQ(m.torque_applied(), r.state == S::kOperationEnabled);
    m.set_goal(Cia402Goal::kDisabled);
    EXPECT_EQ(m.Update(sw), r.disabled) << hal::devices::ToString(r.state);
    EXPECT_FALSE(m.torque_applied());
    m.set_goal(Cia402Goal::kQuickStop);
    EXPECT_EQ(m.Update(sw), r.quick_stop) << hal::devices::ToString(r.state);
    EXPECT_EQ(m.in_fault(), r.state == S::kFault || r.state == S::kFaultReactionActive);
  }
}

// One drive and its master on a perfect bus: the statusword of the last Step reaches the master
// (delay 0), or the one of `delay` Steps before.
struct Loop {
  explicit Loop(int delay_cycles = 0) : delay(delay_cycles) {
    drive.OnModesOfOperation(cia402::kModeCst);
  }

  void Cycle(std::int16_t desired_permille) {
    history.insert(history.begin(), drive.statusword());
    const std::uint16_t sw = history[std::min<std::size_t>(delay, history.size() - 1)];
    const std::uint16_t cw = master.Update(sw);
    sent.push_back(cw);
    sent_torque.push_back(master.Setpoint(desired_permille));
    drive.OnControlword(cw);
    drive.OnTargetTorque(sent_torque.back());
    drive.Step();
    states.push_back(drive.state());
  }
  // Cycles until the drive is in `s` (at most `max`); -1 if it never gets there.
  int RunUntil(S s, std::int16_t torque, int max = 100) {
    for (int i = 1; i <= max; ++i) {
      Cycle(torque);
      if (drive.state() == s) return i;
    }
    return -1;
  }

  std::size_t delay;
  Cia402Master master;
  Cia402Device drive{TestConfig()};
  std::vector<std::uint16_t> history, sent;
  std::vector<std::int16_t> sent_torque;
  std::vector<S> states;
};

TEST(Cia402Loop, EnableSequenceOneTransitionPerCycleTorqueZeroUntilEnabled) {
  Loop loop;
  loop.master.set_goal(Cia402Goal::kEnabled);
  EXPECT_EQ(loop.RunUntil(S::kOperationEnabled, 400), 4);
  const std::vector<S> path = {S::kSwitchOnDisabled, S::kReadyToSwitchOn, S::kSwitchedOn,
                               S::kOperationEnabled};
  EXPECT_EQ(loop.states, path);
  const std::vector<std::uint16_t> cws = {0x00, 0x06, 0x07, 0x0F};
  EXPECT_EQ(loop.sent, cws);
  for (std::int16_t t : loop.sent_torque) EXPECT_EQ(t, 0);  // enable sent with a zero target
  EXPECT_EQ(loop.drive.applied_torque_fraction(), 0.0);
  loop.Cycle(400);
  EXPECT_TRUE(loop.master.torque_applied());
  EXPECT_TRUE(loop.master.goal_reached());
  EXPECT_EQ(loop.sent_torque.back(), 400);
  EXPECT_DOUBLE_EQ(loop.drive.applied_torque_fraction(), 0.4);
}

TEST(Cia402Loop, LaggingStatuswordStillEnablesWithoutSkippingStates) {
  Loop loop(2);
  loop.master.set_goal(Cia402Goal::kEnabled);
  ASSERT_GT(loop.RunUntil(S::kOperationEnabled, 0), 0);
  // The drive went through every state in order (repeated commands do not skip any).
  std::vector<S> distinct;
  for (S s : loop.states) {
    if (distinct.empty() || distinct.back() != s) distinct.push_back(s);
  }
  const std::vector<S> path = {S::kSwitchOnDisabled, S::kReadyToSwitchOn, S::kSwitchedOn,
                               S::kOperationEnabled};
  EXPECT_EQ(distinct, path);
  for (int i = 0; i < 10; ++i) loop.Cycle(0);
  EXPECT_EQ(loop.drive.state(), S::kOperationEnabled);
}

TEST(Cia402Loop, QuickStopThenDisableThenEnableAgain) {
  Loop loop;
  loop.master.set_goal(Cia402Goal::kEnabled);
  ASSERT_GT(loop.RunUntil(S::kOperationEnabled, 800), 0);
  loop.Cycle(800);
  loop.master.set_goal(Cia402Goal::kQuickStop);
  loop.Cycle(800);
  EXPECT_EQ(loop.drive.state(), S::kQuickStopActive);
  EXPECT_EQ(loop.sent_torque.back(), 0);
  EXPECT_FALSE(loop.master.torque_applied());
  // Option 2: the drive ends the stop in SWITCH ON DISABLED, which the quick-stop goal accepts.
  EXPECT_GT(loop.RunUntil(S::kSwitchOnDisabled, 800), 0);
  loop.Cycle(800);
  EXPECT_TRUE(loop.master.goal_reached());
  loop.master.set_goal(Cia402Goal::kEnabled);
  EXPECT_EQ(loop.RunUntil(S::kOperationEnabled, 800), 3);
  loop.master.set_goal(Cia402Goal::kDisabled);
  loop.Cycle(800);
  EXPECT_EQ(loop.drive.state(), S::kSwitchOnDisabled);
  EXPECT_EQ(loop.drive.applied_torque_fraction(), 0.0);
}

TEST(Cia402Loop, FaultIsLeftOnlyOnRequestThenEnableAgain) {
  Loop loop;
  loop.master.set_goal(Cia402Goal::kEnabled);
  ASSERT_GT(loop.RunUntil(S::kOperationEnabled, 300), 0);
  loop.drive.InjectFault(hal::devices::kErrorOvercurrent);
  ASSERT_GT(loop.RunUntil(S::kFault, 300), 0);
  // Without a request the master never commands anything but disable voltage, the drive stays.
  const std::size_t before = loop.sent.size();
  for (int i = 0; i < 200; ++i) loop.Cycle(300);
  for (std::size_t i = before; i < loop.sent.size(); ++i) {
    ASSERT_EQ(loop.sent[i], 0x0000) << "cycle " << i;
    ASSERT_EQ(loop.sent_torque[i], 0);
  }
  EXPECT_EQ(loop.drive.state(), S::kFault);
  EXPECT_TRUE(loop.master.in_fault());

  loop.master.RequestFaultReset();
  const std::size_t at_request = loop.sent.size();
  EXPECT_GT(loop.RunUntil(S::kOperationEnabled, 300), 0);
  // 0x0000 then the 0x0080 edge, then the enable sequence.
  const std::vector<std::uint16_t> cws(loop.sent.begin() + at_request, loop.sent.end());
  const std::vector<std::uint16_t> expected = {0x00, 0x80, 0x06, 0x07, 0x0F};
  EXPECT_EQ(cws, expected);
  EXPECT_FALSE(loop.master.fault_reset_pending());
}

TEST(Cia402Loop, StaleResetRequestDoesNotResetALaterFault) {
  Loop loop;
  loop.master.set_goal(Cia402Goal::kEnabled);
  ASSERT_GT(loop.RunUntil(S::kOperationEnabled, 0), 0);
  loop.master.RequestFaultReset();  // nothing to reset: dropped at the next cycle
  loop.Cycle(0);
  EXPECT_FALSE(loop.master.fault_reset_pending());
  loop.drive.InjectFault(hal::devices::kErrorOvercurrent);
  for (int i = 0; i < 100; ++i) loop.Cycle(0);
  EXPECT_EQ(loop.drive.state(), S::kFault);
}

TEST(Cia402Loop, LatchedFaultResetTimesOutThenSucceedsOnceCleared) {
  Loop loop;
  loop.master.set_goal(Cia402Goal::kEnabled);
  ASSERT_GT(loop.RunUntil(S::kOperationEnabled, 0), 0);
  loop.drive.InjectFault(hal::devices::kErrorOvertemperature, rig::FaultPersistence::kLatched);
  loop.master.RequestFaultReset();  // asked during the fault reaction: carried out in FAULT
  for (int i = 0; i < Cia402Master::kFaultResetTimeoutCycles + 10; ++i) loop.Cycle(0);
  EXPECT_EQ(loop.drive.state(), S::kFault);
  EXPECT_TRUE(loop.master.reset_failed());
  EXPECT_FALSE(loop.master.fault_reset_pending());
  EXPECT_EQ(loop.sent.back(), 0x0000);
  EXPECT_EQ(loop.drive.error_code(), hal::devices::kErrorOvertemperature);

  loop.drive.ClearInjectedFaults();
  loop.master.RequestFaultReset();
  EXPECT_GT(loop.RunUntil(S::kOperationEnabled, 0), 0);
  EXPECT_FALSE(loop.master.reset_failed());
}

TEST(Cia402Profile, PdoObjectsAndMappingEntries) {
  EXPECT_EQ(hal::devices::MappingEntry(cia402::kRpdoObjects[1]), 0x60710010u);
  EXPECT_EQ(hal::devices::MappingEntry(cia402::kTpdoObjects[1]), 0x60640020u);
  EXPECT_EQ(hal::devices::ObjectFromMappingEntry(0x606C0020u), cia402::kTpdoObjects[2]);
  // The typical CST layout of the notes: TPDO1 = 0x6041 + 0x6064 + 0x6077, TPDO2 = 0x606C.
  const std::array<hal::devices::ObjectRef, 5> tpdos = {
      {{0x6041, 0, 16}, {0x6064, 0, 32}, {0x6077, 0, 16}, {0x606C, 0, 32}, {0x6061, 0, 8}}};
  EXPECT_TRUE(hal::devices::ContainsAll(tpdos, cia402::kTpdoObjects));
  const std::array<hal::devices::ObjectRef, 2> velocity_as_16_bits = {
      {{0x6041, 0, 16}, {0x606C, 0, 16}}};
  EXPECT_FALSE(hal::devices::ContainsAll(velocity_as_16_bits, cia402::kTpdoObjects));
}

}  // namespace
