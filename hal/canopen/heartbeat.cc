#include "hal/canopen/heartbeat.h"

#include <stdexcept>
#include <string>

namespace hal::canopen {

HeartbeatProducer::HeartbeatProducer(NodeId node, std::int64_t period_us)
    : node_(node), period_us_(period_us) {
  if (!IsValidNodeId(node)) {
    throw std::invalid_argument("HeartbeatProducer: node id " + std::to_string(node) +
                                " is not in 1..127");
  }
  if (period_us < 0) {
    throw std::invalid_argument("HeartbeatProducer: negative period " + std::to_string(period_us) +
                                " us");
  }
}

std::optional<hal::can::Frame> HeartbeatProducer::Due(std::int64_t now_us) noexcept {
  if (period_us_ == 0) return std::nullopt;
  if (started_ && now_us < next_us_) return std::nullopt;
  // Late by more than a period (a stalled loop): restart the schedule rather than burst.
  next_us_ =
      (started_ && now_us - next_us_ < period_us_) ? next_us_ + period_us_ : now_us + period_us_;
  started_ = true;
  return MakeHeartbeat(node_, state_);
}

void HeartbeatConsumer::Add(NodeId node, std::int64_t timeout_us) {
  if (!IsValidNodeId(node)) {
    throw std::invalid_argument("HeartbeatConsumer: node id " + std::to_string(node) +
                                " is not in 1..127");
  }
  if (timeout_us <= 0) {
    throw std::invalid_argument("HeartbeatConsumer: node " + std::to_string(node) +
                                ": timeout must be > 0 us, got " + std::to_string(timeout_us));
  }
  if (FindMutable(node) != nullptr) {
    throw std::invalid_argument("HeartbeatConsumer: node " + std::to_string(node) +
                                " is monitored twice");
  }
  if (size_ == kCapacity) {
    throw std::length_error("HeartbeatConsumer: more than " + std::to_string(kCapacity) +
                            " monitored nodes (node " + std::to_string(node) + ")");
  }
  NodeHeartbeat& n = nodes_[size_++];
  n = NodeHeartbeat{};
  n.node = node;
  n.timeout_us = timeout_us;
}

void HeartbeatConsumer::Start(std::int64_t now_us) noexcept {
  start_us_ = now_us;
  for (std::size_t i = 0; i < size_; ++i) {
    NodeHeartbeat& n = nodes_[i];
    n.heard = false;
    n.state = NmtState::kUnknown;
    n.timed_out = false;
    n.last_heard_us = 0;
  }
}

bool HeartbeatConsumer::Observe(const hal::can::Frame& frame) noexcept {
  if (frame.extended || frame.error) return false;
  const CobIdInfo info = ClassifyCobId(frame.id);
  if (info.function != CobFunction::kHeartbeat) return false;
  HeartbeatMessage msg;
  if (!DecodeHeartbeat(frame, &msg)) {
    ++malformed_;
    return false;
  }
  NodeHeartbeat* n = FindMutable(msg.node);
  if (n == nullptr) return false;
  if (msg.state == NmtState::kBootUp && n->seen_operational) {
    // A boot-up after OPERATIONAL: the node reset (power loss, watchdog, NMT reset by someone
    // else). Its PDO mapping and drive state are gone: the owner must reconfigure it.
    ++n->reset_count;
    n->reset_pending = true;
    n->seen_operational = false;
  }
  if (msg.state == NmtState::kOperational) n->seen_operational = true;
  n->state = msg.state;
  n->heard = true;
  n->last_heard_us = frame.stamp_us;
  n->timed_out = false;
  return true;
}

int HeartbeatConsumer::Check(std::int64_t now_us) noexcept {
  int newly = 0;
  for (std::size_t i = 0; i < size_; ++i) {
    NodeHeartbeat& n = nodes_[i];
    if (n.timed_out) continue;
    const std::int64_t since = n.heard ? n.last_heard_us : start_us_;
    if (now_us - since > n.timeout_us) {
      n.timed_out = true;
      ++n.timeout_count;
      ++newly;
    }
  }
  return newly;
}

void HeartbeatConsumer::ClearReset(NodeId node) noexcept {
  if (NodeHeartbeat* n = FindMutable(node)) n->reset_pending = false;
}

const NodeHeartbeat* HeartbeatConsumer::Find(NodeId node) const noexcept {
  for (std::size_t i = 0; i < size_; ++i) {
    if (nodes_[i].node == node) return &nodes_[i];
  }
  return nullptr;
}

NodeHeartbeat* HeartbeatConsumer::FindMutable(NodeId node) noexcept {
  return const_cast<NodeHeartbeat*>(static_cast<const HeartbeatConsumer*>(this)->Find(node));
}

bool HeartbeatConsumer::any_timed_out() const noexcept {
  for (std::size_t i = 0; i < size_; ++i) {
    if (nodes_[i].timed_out) return true;
  }
  return false;
}

}  // namespace hal::canopen
