#pragma once
// LcmBridge: the daemon's LCM thread (not real-time). It
//   - receives reference_t on lcm.channels.reference, validates it (ReferenceValidator) and
//     writes the accepted ones, converted, into the reference mailbox;
//   - receives command_t on lcm.channels.command, filters it (CommandGate: undecodable, unknown
//     request, stale, replayed; the E-stop always passes) and counts the accepted requests into
//     the command mailbox (tick_io.h says why counts);
//   - hands the measured CoM and hand of each snapshot to the validator (a stream that resumes
//     after a gap must start there);
//   - drains the snapshot ring: one robot_state_t per tick on lcm.channels.state, wbc_status_t
//     at lcm.status_rate_hz and at once whenever the transition counter moved, hal_status_t at
//     lcm.status_rate_hz; every transition is also printed on stderr (the journal), and so are
//     what the backend counted that is wrong: bad frames, node resets (HalWarnings).
// A malformed message is counted (wbc_status_t, per channel and reason), named in the journal at
// most once a second per channel (RejectionLog) and dropped; no callback lets an exception out
// (LCM's C dispatcher would end the process). Nothing on this thread can reach the RT thread
// except through the mailboxes.

#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <wbcd/hal_status_t.hpp>
#include <wbcd/wbc_status_t.hpp>

#include "daemon/command_gate.h"
#include "daemon/config/config.h"
#include "daemon/hal_warnings.h"
#include "daemon/lcm_udp_receiver.h"
#include "daemon/reference_validator.h"
#include "daemon/rejection_log.h"
#include "daemon/tick_io.h"

namespace wbcd {

class LcmBridge {
 public:
  /// Opens LCM at config.lcm.url (receiving) and config.lcm.state_url (publishing) and
  /// subscribes. Throws std::runtime_error if LCM is not good (for udpm: no multicast route;
  /// see scripts/lcm-netns).
  LcmBridge(const Config& config, DaemonChannels* channels);
  ~LcmBridge();
  LcmBridge(const LcmBridge&) = delete;
  LcmBridge& operator=(const LcmBridge&) = delete;

  /// Runs until channels.loop_done is set and the ring is drained (then publishes a last
  /// status), or until Stop().
  void Run();
  /// Any thread: ends Run() at its next iteration.
  void Stop() { stop_.store(true, std::memory_order_relaxed); }

  /// The backend's devices and buses (hal::Backend::device_names, bus_names): hal_status_t then
  /// reports each of them, and fault transitions name theirs. Call before Run().
  void SetBackendNames(std::vector<std::string> devices, std::vector<std::string> buses);

  /// For tests and the final log line.
  const ReferenceCounters& reference_counters() const { return validator_.counters(); }
  const CommandCounts& command_counts() const { return gate_.counts(); }
  std::int64_t commands_accepted() const { return gate_.counts().accepted; }
  std::int64_t commands_rejected() const { return gate_.counts().rejected(); }
  std::int64_t states_published() const { return states_published_; }

 private:
  // LCM's C callbacks (lcm_subscribe on the underlying lcm_t): LCM 1.3.1's C++ subscription
  // templates cast user data to polymorphic types, which UBSan reports inside LCM's header.
  static void OnReferenceC(const lcm_recv_buf_t* rbuf, const char* channel, void* self);
  static void OnCommandC(const lcm_recv_buf_t* rbuf, const char* channel, void* self);
  void OnReference(const void* data, std::uint32_t size) noexcept;
  void OnCommand(const void* data, std::uint32_t size) noexcept;
  void HandleCommand(const void* data, std::uint32_t size);
  void Drain(std::int64_t now_us);
  /// wbc_status_t for snapshot `s`, reporting its latest transition.
  void PublishStatus(const TickSnapshot& s);
  /// ... reporting transition `t`, the `transitions`-th.
  void PublishStatus(const TickSnapshot& s, const Transition& t, std::int32_t transitions);
  void PublishHalStatus(const TickSnapshot& s);
  void LogTransition(const Transition& t);
  std::string TransitionText(const Transition& t) const;
  /// The LCM at lcm.state_url the state, status and hal status go to: `lcm_` when the two URLs
  /// are the same, else `state_lcm_`.
  lcm::LCM& Out() { return state_lcm_ != nullptr ? *state_lcm_ : lcm_; }

  const Config& config_;
  DaemonChannels* ch_;
  lcm::LCM lcm_;  // lcm.url: receiving for URLs other than udpm; publishing if state_url == url
  std::unique_ptr<lcm::LCM> state_lcm_;  // lcm.state_url when it differs from lcm.url
  std::unique_ptr<LcmUdpReceiver> udp_;  // receiving on udpm (lcm_udp_receiver.h says why)
  ReferenceValidator validator_;
  std::atomic<bool> stop_{false};
  std::int64_t status_period_us_;
  std::int64_t next_status_us_ = 0;

  reference_t reference_msg_;
  AcceptedReference accepted_;
  CommandGate gate_;
  command_t command_msg_;
  CommandCounters command_counts_;
  RejectionLog reference_rejections_;
  RejectionLog command_rejections_;
  std::int64_t callback_exceptions_ = 0;  // caught in a callback: a bug, counted and journaled

  TickSnapshot snapshot_;
  bool have_snapshot_ = false;
  std::int32_t published_transitions_ = 0;
  std::int64_t states_published_ = 0;
  wbc_status_t status_;
  hal_status_t hal_status_;
  std::vector<std::string> device_names_;
  std::vector<std::string> bus_names_;
  HalWarnings hal_warnings_;
  // Window (since the last wbc_status_t) figures [us].
  double tick_time_max_us_ = 0.0;
  double period_min_us_ = 0.0;
  double period_max_us_ = 0.0;
  double wakeup_latency_max_us_ = 0.0;
  double qp_time_max_us_ = 0.0;
  bool window_empty_ = true;
};

}  // namespace wbcd
