#include "hal/canopen/nmt.h"

namespace hal::canopen {

using hal::can::Frame;

const char* ToString(NmtCommand command) noexcept {
  switch (command) {
    case NmtCommand::kStart:
      return "start";
    case NmtCommand::kStop:
      return "stop";
    case NmtCommand::kEnterPreOperational:
      return "enter pre-operational";
    case NmtCommand::kResetNode:
      return "reset node";
    case NmtCommand::kResetCommunication:
      return "reset communication";
  }
  return "?";
}

const char* ToString(NmtState state) noexcept {
  switch (state) {
    case NmtState::kBootUp:
      return "boot-up";
    case NmtState::kStopped:
      return "stopped";
    case NmtState::kOperational:
      return "operational";
    case NmtState::kPreOperational:
      return "pre-operational";
    case NmtState::kUnknown:
      return "unknown";
  }
  return "?";
}

bool IsNmtCommand(std::uint8_t cs) noexcept {
  return cs == 0x01 || cs == 0x02 || cs == 0x80 || cs == 0x81 || cs == 0x82;
}

Frame MakeNmtCommand(NmtCommand command, NodeId node) noexcept {
  Frame f;
  f.id = kNmtCobId;
  f.len = 2;
  f.data[0] = static_cast<std::uint8_t>(command);
  f.data[1] = node;
  return f;
}

bool DecodeNmtCommand(const Frame& frame, NmtCommandMessage* out) noexcept {
  if (frame.id != kNmtCobId || frame.extended || frame.rtr || frame.error || frame.len != 2) {
    return false;
  }
  if (!IsNmtCommand(frame.data[0]) || frame.data[1] > kMaxNodeId) return false;
  out->command = static_cast<NmtCommand>(frame.data[0]);
  out->node = frame.data[1];
  return true;
}

Frame MakeHeartbeat(NodeId node, NmtState state) noexcept {
  Frame f;
  f.id = HeartbeatCobId(node);
  f.len = 1;
  f.data[0] = static_cast<std::uint8_t>(state);
  return f;
}

bool DecodeHeartbeat(const Frame& frame, HeartbeatMessage* out) noexcept {
  const CobIdInfo info = ClassifyCobId(frame.id);
  if (frame.extended || frame.rtr || frame.error || info.function != CobFunction::kHeartbeat ||
      frame.len != 1) {
    return false;
  }
  // Bit 7 is the node-guarding toggle bit; heartbeat producers send it as 0 but mask anyway.
  const std::uint8_t s = frame.data[0] & 0x7F;
  if (s != 0x00 && s != 0x04 && s != 0x05 && s != 0x7F) return false;
  out->node = info.node;
  out->state = static_cast<NmtState>(s);
  return true;
}

Frame MakeSync() noexcept {
  Frame f;
  f.id = kSyncCobId;
  f.len = 0;
  return f;
}

Frame MakeSync(std::uint8_t counter) noexcept {
  Frame f = MakeSync();
  f.len = 1;
  f.data[0] = counter;
  return f;
}

bool IsSync(const Frame& frame) noexcept {
  return frame.id == kSyncCobId && !frame.extended && !frame.rtr && !frame.error && frame.len <= 1;
}

}  // namespace hal::canopen
