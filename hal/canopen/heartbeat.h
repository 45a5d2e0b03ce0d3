#pragma once
// Heartbeat producer and consumer (CiA 301 section 7.2.8.3.2; objects 0x1017 producer time and
// 0x1016 consumer times). The master produces its own heartbeat (the drives consume it and fault
// when the daemon dies) and consumes every drive's. Observe, Check and Due are tick-path calls:
// noexcept, allocation-free. The monitored-node table is fixed at start-up (Add may throw).

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "hal/can/frame.h"
#include "hal/canopen/cob_id.h"
#include "hal/canopen/nmt.h"

namespace hal::canopen {

class HeartbeatProducer {
 public:
  /// `period_us` 0 disables the producer (0x1017 = 0). Throws std::invalid_argument on a bad
  /// node id or a negative period.
  HeartbeatProducer(NodeId node, std::int64_t period_us);

  void set_state(NmtState state) noexcept { state_ = state; }
  NmtState state() const noexcept { return state_; }
  std::int64_t period_us() const noexcept { return period_us_; }

  /// The heartbeat to send now, if one is due at `now_us` [us]: the first call sends at once,
  /// then one every period. After a gap the next is one period after the late one (no burst).
  std::optional<hal::can::Frame> Due(std::int64_t now_us) noexcept;

 private:
  NodeId node_;
  std::int64_t period_us_;
  NmtState state_ = NmtState::kOperational;
  std::int64_t next_us_ = 0;
  bool started_ = false;
};

/// What the consumer knows about one monitored node.
struct NodeHeartbeat {
  NodeId node = 0;
  std::int64_t timeout_us = 0;          ///< consumer time [us]
  NmtState state = NmtState::kUnknown;  ///< last reported state (kUnknown: never heard)
  bool heard = false;                   ///< any heartbeat received since Start
  std::int64_t last_heard_us = 0;       ///< stamp of the last heartbeat [us]
  bool timed_out = false;               ///< silent for longer than timeout_us (until heard)
  std::int64_t timeout_count = 0;       ///< times it went silent [-]
  bool seen_operational = false;        ///< reported OPERATIONAL at least once
  std::int64_t reset_count = 0;         ///< boot-ups after OPERATIONAL (node reset) [-]
  bool reset_pending = false;           ///< a reset not yet acknowledged (ClearReset)
};

class HeartbeatConsumer {
 public:
  static constexpr std::size_t kCapacity = 64;  ///< monitored nodes [-]

  /// Adds a node to monitor (start-up only). Throws std::invalid_argument on a bad node id, a
  /// non-positive timeout or a node added twice, std::length_error when the table is full.
  void Add(NodeId node, std::int64_t timeout_us);

  /// Starts (or restarts) monitoring at `now_us` [us]: a node not heard by now_us + timeout is
  /// timed out. Clears what was heard, keeps the counters.
  void Start(std::int64_t now_us) noexcept;

  /// Takes a received frame; the time is frame.stamp_us. Returns whether it was a heartbeat of a
  /// monitored node. A malformed frame on a heartbeat id (length, RTR, state byte) is counted.
  bool Observe(const hal::can::Frame& frame) noexcept;

  /// Marks nodes silent for longer than their timeout at `now_us` [us]. Returns the number of
  /// nodes that timed out in this call.
  int Check(std::int64_t now_us) noexcept;

  /// Acknowledges a detected node reset (reset_pending back to false).
  void ClearReset(NodeId node) noexcept;

  /// The entry of `node`, or nullptr if it is not monitored.
  const NodeHeartbeat* Find(NodeId node) const noexcept;
  std::size_t size() const noexcept { return size_; }
  const NodeHeartbeat& node(std::size_t i) const noexcept { return nodes_[i]; }
  /// Whether any monitored node is timed out now.
  bool any_timed_out() const noexcept;
  /// Malformed frames on heartbeat ids 0x701..0x77F [-].
  std::int64_t malformed() const noexcept { return malformed_; }

 private:
  NodeHeartbeat* FindMutable(NodeId node) noexcept;

  std::array<NodeHeartbeat, kCapacity> nodes_{};
  std::size_t size_ = 0;
  std::int64_t start_us_ = 0;
  std::int64_t malformed_ = 0;
};

}  // namespace hal::canopen
