// SafetyStateMachine: every transition of docs/daemon.md, E-STOP from every mode, clearing a
// fault, refused requests, shutdown from every mode and the damping timer.

#include "daemon/safety_state_machine.h"

#include <gtest/gtest.h>

namespace wbcd {
namespace {

constexpr std::int64_t kDampUs = 1000;  // damping phase [us]

// A machine with a clock, brought into any mode along a legal path.
struct Harness {
  // Brings a fresh machine into `mode` along the shortest legal path; returns the time used.
  std::int64_t Reach(Mode mode) {
    if (mode == Mode::kInit) return t_;
    sm_.StartupDone(tick_++, t_++);
    if (mode == Mode::kStandby) return t_;
    if (mode == Mode::kFault) {
      sm_.Fault(Reason::kSensorTimeout, tick_++, t_++);
      return t_;
    }
    if (mode == Mode::kEstop) {
      sm_.Apply(Request::kEstop, true, tick_++, t_++);
      return t_;
    }
    sm_.Apply(Request::kEnable, true, tick_++, t_++);
    if (mode == Mode::kActive) return t_;
    sm_.Apply(Request::kDamp, true, tick_++, t_++);  // DAMPING
    return t_;
  }
  void ExpectLast(Mode from, Mode to, Reason reason) {
    EXPECT_EQ(sm_.last().from, from);
    EXPECT_EQ(sm_.last().to, to);
    EXPECT_EQ(sm_.last().reason, reason);
    EXPECT_EQ(sm_.mode(), to);
  }

  SafetyStateMachine sm_{kDampUs};
  std::int64_t tick_ = 0;
  std::int64_t t_ = 0;
};

class SafetyStateMachineTest : public ::testing::Test, public Harness {};

TEST_F(SafetyStateMachineTest, StartsInInitWithTorqueOff) {
  EXPECT_EQ(sm_.mode(), Mode::kInit);
  EXPECT_FALSE(sm_.torque_on());
  EXPECT_EQ(sm_.transitions(), 0);
}

TEST_F(SafetyStateMachineTest, NominalPathInitStandbyActiveDampingStandby) {
  EXPECT_TRUE(sm_.StartupDone(0, 0));
  ExpectLast(Mode::kInit, Mode::kStandby, Reason::kStartupDone);
  EXPECT_FALSE(sm_.StartupDone(1, 1));  // once only
  EXPECT_TRUE(sm_.Apply(Request::kEnable, true, 1, 10));
  ExpectLast(Mode::kStandby, Mode::kActive, Reason::kCommandEnable);
  EXPECT_TRUE(sm_.controller_active());
  EXPECT_TRUE(sm_.Apply(Request::kDamp, true, 2, 20));
  ExpectLast(Mode::kActive, Mode::kDamping, Reason::kCommandDamp);
  EXPECT_TRUE(sm_.damping());
  sm_.Advance(3, 20 + kDampUs - 1);
  EXPECT_EQ(sm_.mode(), Mode::kDamping);
  sm_.Advance(4, 20 + kDampUs);
  ExpectLast(Mode::kDamping, Mode::kStandby, Reason::kDampingDone);
  EXPECT_FALSE(sm_.torque_on());
  EXPECT_EQ(sm_.transitions(), 4);
}

TEST_F(SafetyStateMachineTest, EnableDuringCommandedDampingReturnsToActive) {
  Reach(Mode::kDamping);
  EXPECT_TRUE(sm_.Apply(Request::kEnable, true, tick_, t_));
  ExpectLast(Mode::kDamping, Mode::kActive, Reason::kCommandEnable);
}

TEST_F(SafetyStateMachineTest, FaultInActiveDampsThenFaults) {
  Reach(Mode::kActive);
  EXPECT_TRUE(sm_.Fault(Reason::kBackendReadFailed, tick_, 100));
  ExpectLast(Mode::kActive, Mode::kDamping, Reason::kBackendReadFailed);
  EXPECT_TRUE(sm_.damping());
  // ENABLE cannot cut a fault's damping phase short.
  EXPECT_FALSE(sm_.Apply(Request::kEnable, true, tick_, 101));
  EXPECT_EQ(sm_.refused(), 1);
  sm_.Advance(tick_, 100 + kDampUs);
  ExpectLast(Mode::kDamping, Mode::kFault, Reason::kDampingDone);
  EXPECT_EQ(sm_.last().cause, Reason::kBackendReadFailed);
  EXPECT_FALSE(sm_.torque_on());
}

TEST_F(SafetyStateMachineTest, EveryFaultReasonFromActive) {
  for (const Reason r : {Reason::kSensorTimeout, Reason::kDriveTimeout, Reason::kDriveFault,
                         Reason::kCanBusOff, Reason::kCanErrorPassive, Reason::kBackendReadFailed,
                         Reason::kBackendWriteFailed, Reason::kInvalidState, Reason::kQpFailure,
                         Reason::kJointLimit, Reason::kTorqueLimit, Reason::kOverrunStreak}) {
    SafetyStateMachine sm(kDampUs);
    sm.StartupDone(0, 0);
    sm.Apply(Request::kEnable, true, 1, 1);
    EXPECT_TRUE(sm.Fault(r, 2, 2)) << ToString(r);
    EXPECT_EQ(sm.mode(), Mode::kDamping) << ToString(r);
    sm.Advance(3, 2 + kDampUs);
    EXPECT_EQ(sm.mode(), Mode::kFault) << ToString(r);
    EXPECT_EQ(sm.last().cause, r);
  }
}

TEST_F(SafetyStateMachineTest, FaultDuringCommandedDampingEndsInFault) {
  Reach(Mode::kDamping);
  EXPECT_FALSE(sm_.Fault(Reason::kQpFailure, tick_, t_));  // no mode change yet
  EXPECT_FALSE(sm_.Apply(Request::kEnable, true, tick_, t_));
  sm_.Advance(tick_, t_ + kDampUs);
  ExpectLast(Mode::kDamping, Mode::kFault, Reason::kDampingDone);
  EXPECT_EQ(sm_.last().cause, Reason::kQpFailure);
}

TEST_F(SafetyStateMachineTest, FaultWithoutTorqueGoesStraightToFault) {
  EXPECT_TRUE(sm_.Fault(Reason::kBackendReadFailed, 0, 0));  // in INIT
  ExpectLast(Mode::kInit, Mode::kFault, Reason::kBackendReadFailed);
  SafetyStateMachine standby(kDampUs);
  standby.StartupDone(0, 0);
  EXPECT_TRUE(standby.Fault(Reason::kInvalidState, 1, 1));
  EXPECT_EQ(standby.mode(), Mode::kFault);
  EXPECT_FALSE(standby.Fault(Reason::kSensorTimeout, 2, 2));  // the first cause stays
  EXPECT_EQ(standby.last().reason, Reason::kInvalidState);
}

TEST_F(SafetyStateMachineTest, ClearFaultNeedsHealthAndGoesToStandby) {
  Reach(Mode::kFault);
  EXPECT_FALSE(sm_.Apply(Request::kClearFault, false, tick_, t_));  // cause not gone
  EXPECT_EQ(sm_.mode(), Mode::kFault);
  EXPECT_FALSE(sm_.Apply(Request::kEnable, true, tick_, t_));  // no enable out of FAULT
  EXPECT_TRUE(sm_.Apply(Request::kClearFault, true, tick_, t_));
  ExpectLast(Mode::kFault, Mode::kStandby, Reason::kCommandClearFault);
  EXPECT_TRUE(sm_.Apply(Request::kEnable, true, tick_, t_));
  EXPECT_EQ(sm_.mode(), Mode::kActive);
}

TEST_F(SafetyStateMachineTest, EstopFromEveryMode) {
  for (const Mode from :
       {Mode::kInit, Mode::kStandby, Mode::kActive, Mode::kDamping, Mode::kFault}) {
    Harness fresh;
    fresh.Reach(from);
    ASSERT_EQ(fresh.sm_.mode(), from);
    const bool had_torque = fresh.sm_.torque_on();
    EXPECT_TRUE(fresh.sm_.Apply(Request::kEstop, true, 50, 500)) << ToString(from);
    fresh.ExpectLast(from, Mode::kEstop, Reason::kCommandEstop);
    // A damping phase only where torque was on, then torque off; latched.
    EXPECT_EQ(fresh.sm_.damping(), had_torque) << ToString(from);
    fresh.sm_.Advance(51, 500 + kDampUs);
    EXPECT_FALSE(fresh.sm_.torque_on()) << ToString(from);
    EXPECT_EQ(fresh.sm_.mode(), Mode::kEstop);
    EXPECT_FALSE(fresh.sm_.Apply(Request::kEnable, true, 52, 501 + kDampUs));
    EXPECT_FALSE(fresh.sm_.Apply(Request::kEstop, true, 52, 501 + kDampUs));  // already
  }
}

TEST_F(SafetyStateMachineTest, EstopIsReleasedOnlyByItsOwnRequestAfterItsDampingPhase) {
  Reach(Mode::kActive);
  sm_.Apply(Request::kEstop, true, tick_, 100);
  EXPECT_FALSE(sm_.Apply(Request::kReleaseEstop, true, tick_, 101));  // still damping
  EXPECT_EQ(sm_.mode(), Mode::kEstop);
  sm_.Advance(tick_, 100 + kDampUs);
  // A CLEAR_FAULT (a fault-clearing loop, a storm) never leaves ESTOP.
  EXPECT_FALSE(sm_.Apply(Request::kClearFault, true, tick_, 102 + kDampUs));
  EXPECT_EQ(sm_.mode(), Mode::kEstop);
  // Nor does a release while something is unhealthy.
  EXPECT_FALSE(sm_.Apply(Request::kReleaseEstop, false, tick_, 103 + kDampUs));
  EXPECT_TRUE(sm_.Apply(Request::kReleaseEstop, true, tick_, 104 + kDampUs));
  ExpectLast(Mode::kEstop, Mode::kStandby, Reason::kCommandReleaseEstop);
}

TEST_F(SafetyStateMachineTest, ReleaseEstopDoesNothingOutsideEstop) {
  for (const Mode from : {Mode::kStandby, Mode::kActive, Mode::kDamping, Mode::kFault}) {
    Harness fresh;
    fresh.Reach(from);
    EXPECT_FALSE(fresh.sm_.Apply(Request::kReleaseEstop, true, 50, 500)) << ToString(from);
    EXPECT_EQ(fresh.sm_.mode(), from);
  }
}

// A storm of ENABLE and DAMP (2 kHz): with a dwell time, at most one torque-raising transition
// per dwell; DAMP and ESTOP are never delayed.
TEST(SafetyStateMachineDwellTest, AStormOfRequestsMakesAtMostOneEnablePerDwell) {
  constexpr std::int64_t kDwellUs = 500'000;
  SafetyStateMachine sm(1'000'000, kDwellUs);
  sm.StartupDone(0, 0);
  // Right after start-up ENABLE is not delayed (start-up is no operator transition).
  EXPECT_TRUE(sm.Apply(Request::kEnable, true, 1, 10));
  int enables = 0;
  int damps = 0;
  for (std::int64_t t = 20; t < 2'000'020; t += 500) {  // 2 s at 2 kHz, alternating
    const Request r = (t / 500) % 2 == 0 ? Request::kEnable : Request::kDamp;
    if (sm.Apply(r, true, t, t)) (r == Request::kEnable ? enables : damps) += 1;
    sm.Advance(t, t);
  }
  EXPECT_LE(enables, 4);  // 2 s / 0.5 s
  EXPECT_GE(enables, 2);
  EXPECT_LE(damps, enables + 1);
  EXPECT_GT(sm.debounced(), 1000);
  // The E-stop is never delayed, whatever came just before.
  EXPECT_TRUE(sm.Apply(Request::kEstop, true, 2'000'100, 2'000'100));
  EXPECT_EQ(sm.mode(), Mode::kEstop);
}

TEST(SafetyStateMachineDwellTest, ClearFaultAndReleaseEstopWaitForTheDwell) {
  constexpr std::int64_t kDwellUs = 500'000;
  SafetyStateMachine sm(0, kDwellUs);
  sm.StartupDone(0, 0);
  sm.Fault(Reason::kSensorTimeout, 1, 1000);
  EXPECT_FALSE(sm.Apply(Request::kClearFault, true, 2, 1000 + kDwellUs - 1));
  EXPECT_EQ(sm.debounced(), 1);
  EXPECT_TRUE(sm.Apply(Request::kClearFault, true, 3, 1000 + kDwellUs));
  sm.Apply(Request::kEstop, true, 4, 2'000'000);
  sm.Advance(4, 2'000'000);  // no damping phase (duration 0)
  EXPECT_FALSE(sm.Apply(Request::kReleaseEstop, true, 5, 2'000'000 + kDwellUs - 1));
  EXPECT_TRUE(sm.Apply(Request::kReleaseEstop, true, 6, 2'000'000 + kDwellUs));
  EXPECT_EQ(sm.mode(), Mode::kStandby);
}

TEST_F(SafetyStateMachineTest, FaultsAreIgnoredInEstop) {
  Reach(Mode::kEstop);
  EXPECT_FALSE(sm_.Fault(Reason::kBackendReadFailed, tick_, t_));
  EXPECT_EQ(sm_.mode(), Mode::kEstop);
}

TEST_F(SafetyStateMachineTest, RefusedRequestsAreCounted) {
  EXPECT_FALSE(sm_.Apply(Request::kEnable, true, 0, 0));      // INIT
  EXPECT_FALSE(sm_.Apply(Request::kDamp, true, 0, 0));        // INIT
  EXPECT_FALSE(sm_.Apply(Request::kClearFault, true, 0, 0));  // nothing to clear
  EXPECT_FALSE(sm_.Apply(Request::kNone, true, 0, 0));        // a heartbeat is no request
  EXPECT_EQ(sm_.refused(), 3);
  EXPECT_EQ(sm_.transitions(), 0);
}

TEST_F(SafetyStateMachineTest, ShutdownFromActiveDampsThenCompletes) {
  Reach(Mode::kActive);
  sm_.Shutdown(tick_, 100);
  ExpectLast(Mode::kActive, Mode::kDamping, Reason::kShutdown);
  EXPECT_FALSE(sm_.shutdown_complete());
  EXPECT_FALSE(sm_.Apply(Request::kEnable, true, tick_, 101));  // no way back
  sm_.Advance(tick_, 100 + kDampUs);
  ExpectLast(Mode::kDamping, Mode::kStandby, Reason::kShutdown);
  EXPECT_TRUE(sm_.shutdown_complete());
}

TEST_F(SafetyStateMachineTest, ShutdownWithoutTorqueCompletesAtOnce) {
  for (const Mode from : {Mode::kInit, Mode::kStandby, Mode::kFault}) {
    Harness fresh;
    fresh.Reach(from);
    fresh.sm_.Shutdown(10, 10);
    EXPECT_TRUE(fresh.sm_.shutdown_complete()) << ToString(from);
    EXPECT_EQ(fresh.sm_.mode(), from);
  }
}

TEST_F(SafetyStateMachineTest, ShutdownDuringEstopDampingWaitsForIt) {
  Reach(Mode::kActive);
  sm_.Apply(Request::kEstop, true, tick_, 100);
  sm_.Shutdown(tick_, 101);
  EXPECT_FALSE(sm_.shutdown_complete());
  sm_.Advance(tick_, 100 + kDampUs);
  EXPECT_TRUE(sm_.shutdown_complete());
}

TEST_F(SafetyStateMachineTest, ReportsKeepTheModeAndAreRecent) {
  Reach(Mode::kActive);
  const std::int32_t before = sm_.transitions();
  sm_.Report(Reason::kStaleReference, tick_, t_);
  ExpectLast(Mode::kActive, Mode::kActive, Reason::kStaleReference);
  EXPECT_EQ(sm_.transitions(), before + 1);
  // recent(n) keeps the last kRecent transitions in order.
  EXPECT_EQ(sm_.recent(0).reason, Reason::kStartupDone);
  EXPECT_EQ(sm_.recent(1).reason, Reason::kCommandEnable);
  for (int i = 0; i < 2 * SafetyStateMachine::kRecent; ++i) {
    sm_.Report(Reason::kStaleReference, tick_ + i, t_ + i);
  }
  const std::int32_t n = sm_.transitions() - 1;
  EXPECT_EQ(sm_.recent(n).tick, sm_.last().tick);
  EXPECT_EQ(sm_.recent(n - 1).tick + 1, sm_.last().tick);
}

}  // namespace
}  // namespace wbcd
