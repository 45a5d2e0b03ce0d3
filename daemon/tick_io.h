#pragma once
// What crosses between the daemon's threads (docs/daemon.md, "Threads"): the items of the two
// lock-free primitives of daemon/rt/ and the few atomics beside them.
//
//   LCM thread --LatestMailbox<AcceptedReference>--> RT thread   (newest valid reference)
//   LCM thread --LatestMailbox<CommandCounters>----> RT thread   (cumulative command counts)
//   RT thread  --SpscRing<TickSnapshot, N>---------> LCM thread  (one snapshot per tick)
//   main       --atomic shutdown flag--------------> RT thread
//   RT thread  --atomic heartbeat (ticks done)-----> main (sd_notify WATCHDOG)

#include <array>
#include <atomic>
#include <cstdint>

#include <wbcd/robot_state_t.hpp>

#include "daemon/reference_convert.h"
#include "daemon/rt/latest_mailbox.h"
#include "daemon/rt/spsc_ring.h"
#include "daemon/safety_state_machine.h"
#include "hal/health.h"
#include "wbc/controller/controller_io.h"

namespace wbcd {

/// A reference that passed ReferenceValidator, converted for the controller.
struct AcceptedReference {
  wbc::ControllerReference ref;  ///< posture sized na (the mailbox's prototype)
  WheelModes wheel_modes = {0, 0, 0, 0};
  std::int64_t seq = 0;
  std::int64_t accepted_us = 0;  ///< CLOCK_MONOTONIC when the LCM thread accepted it [us]
  std::int64_t valid_us = 0;     ///< min(validity_us, safety.reference_timeout_s) [us]
};

/// Commands as cumulative counts per request. A mailbox keeps only the latest value, and a
/// latest-value of "the last request" could lose an E-STOP overwritten by a later ENABLE before
/// the RT thread looked; counts cannot lose one: the RT thread applies every request whose count
/// grew, E-STOP first.
struct CommandCounters {
  std::array<std::uint64_t, kNumRequests> count{};  ///< indexed by Request
};

/// Most tasks a snapshot carries errors for (the stack has 4).
inline constexpr int kMaxSnapshotTasks = 8;

/// The RT thread's account of one tick, for robot_state_t, wbc_status_t and hal_status_t.
struct TickSnapshot {
  robot_state_t state;            ///< complete robot_state_t of the tick (utime, tick, mode, ...)
  std::int64_t monotonic_us = 0;  ///< CLOCK_MONOTONIC at the tick's wake-up [us]
  /// The latest transitions: recent[n % kRecent] is transition n, for the kRecent numbers up to
  /// transitions - 1 (SafetyStateMachine::recent).
  std::array<Transition, SafetyStateMachine::kRecent> recent{};
  std::int32_t transitions = 0;
  const Transition& last_transition() const noexcept {
    return recent[static_cast<std::size_t>((transitions > 0 ? transitions - 1 : 0) %
                                           SafetyStateMachine::kRecent)];
  }
  bool holding = false;  ///< ACTIVE on the hold reference (none valid within its horizon)
  // Controller.
  std::int8_t controller_status = 0;
  std::int8_t qp_status = 0;
  std::int32_t qp_iterations = 0;
  std::int32_t qp_active_constraints = 0;
  std::int32_t qp_consecutive_failures = 0;
  double qp_time_us = 0.0;
  std::int32_t num_tasks = 0;
  std::array<double, kMaxSnapshotTasks> task_error{};
  // Timing [us]: wake-up to write, wake-up to wake-up, wake-up minus its scheduled time.
  double tick_time_us = 0.0;
  double period_us = 0.0;
  double wakeup_latency_us = 0.0;
  std::int64_t overruns = 0;
  std::int32_t overrun_streak = 0;
  // References and the backend.
  std::int64_t reference_seq = -1;     ///< seq of the reference in use, -1 for none
  std::int64_t reference_age_us = -1;  ///< since its acceptance, -1 for none
  std::int64_t read_failures = 0;
  std::int64_t write_failures = 0;
  // Safety: ticks the governor limited the reference, requests the state machine refused (and
  // of those, debounced) [-].
  std::int64_t governor_limited_ticks = 0;
  /// Ticks the controller ran with the hand's force row on (after the governor).
  std::int64_t hand_force_ticks = 0;
  /// Ticks each wheel (LF RF LH RH) was flagged slipping since start (wbc/controller/wheel_slip.h).
  std::array<std::int64_t, 4> wheel_slip_ticks{};
  std::int64_t requests_refused = 0;
  std::int64_t requests_debounced = 0;
  /// The measured quadruped CoM and hand position, W [m], when measured_valid (the validator
  /// checks a stream that resumes after a gap against them).
  std::array<double, 3> measured_p_WG{};
  std::array<double, 3> measured_p_WE{};
  bool measured_valid = false;
  hal::FaultReport hal_fault{};  ///< the backend's fault of this tick
  hal::HealthReport health{};    ///< the backend's devices and buses (hal_status_t)
};

/// Snapshot ring capacity: 512 ticks (0.5 s at 1 kHz) of slack for the LCM thread.
inline constexpr std::size_t kSnapshotRingSize = 512;

using ReferenceMailbox = rt::LatestMailbox<AcceptedReference>;
using CommandMailbox = rt::LatestMailbox<CommandCounters>;
using SnapshotRing = rt::SpscRing<TickSnapshot, kSnapshotRingSize>;

/// Everything the threads share, built once before they start.
struct DaemonChannels {
  explicit DaemonChannels(const AcceptedReference& prototype)
      : references(prototype), snapshots(TickSnapshot{}) {}
  ReferenceMailbox references;
  CommandMailbox commands;
  SnapshotRing snapshots;
  std::atomic<bool> shutdown{false};        ///< main -> RT: SIGTERM/SIGINT/--duration
  std::atomic<std::uint64_t> heartbeat{0};  ///< RT -> main: ticks completed
  std::atomic<bool> loop_done{false};       ///< RT -> main, LCM: the loop has ended
};

}  // namespace wbcd
