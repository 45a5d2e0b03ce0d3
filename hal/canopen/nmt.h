#pragma once
// NMT (CiA 301 section 7.2.8): module control commands, the NMT states a node reports in its
// heartbeat, the heartbeat / boot-up frame, and the SYNC frame. Frame makers and decoders are
// noexcept and allocation-free: the control tick uses them.

#include <cstdint>

#include "hal/can/frame.h"
#include "hal/canopen/cob_id.h"

namespace hal::canopen {

/// NMT command specifiers (byte 0 of a frame on COB-ID 0x000).
enum class NmtCommand : std::uint8_t {
  kStart = 0x01,                ///< -> OPERATIONAL
  kStop = 0x02,                 ///< -> STOPPED
  kEnterPreOperational = 0x80,  ///< -> PRE-OPERATIONAL
  kResetNode = 0x81,            ///< application + communication reset, then boot-up
  kResetCommunication = 0x82,   ///< communication reset, then boot-up
};

/// NMT states as coded in the heartbeat state byte (bit 7, the toggle bit of node guarding, is
/// masked off before decoding).
enum class NmtState : std::uint8_t {
  kBootUp = 0x00,  ///< the one-off boot-up message (then the node is pre-operational)
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
  kUnknown = 0xFF,  ///< never heard (not a wire value)
};

const char* ToString(NmtCommand command) noexcept;
const char* ToString(NmtState state) noexcept;

/// Whether `cs` is one of the five NMT command specifiers.
bool IsNmtCommand(std::uint8_t cs) noexcept;

/// The NMT command frame [cs, node] on 0x000; node 0 addresses every node.
hal::can::Frame MakeNmtCommand(NmtCommand command, NodeId node) noexcept;

struct NmtCommandMessage {
  NmtCommand command = NmtCommand::kStart;
  NodeId node = 0;  ///< 0: all nodes
};

/// Decodes an NMT command: id 0x000, 2 bytes, not RTR, a known command, node 0..127.
bool DecodeNmtCommand(const hal::can::Frame& frame, NmtCommandMessage* out) noexcept;

/// The heartbeat (or, with kBootUp, the boot-up) frame of `node`: 0x700 + node, 1 byte.
hal::can::Frame MakeHeartbeat(NodeId node, NmtState state) noexcept;

struct HeartbeatMessage {
  NodeId node = 0;
  NmtState state = NmtState::kUnknown;
};

/// Decodes a heartbeat: id 0x701..0x77F, 1 byte, not RTR, a known state after masking bit 7.
bool DecodeHeartbeat(const hal::can::Frame& frame, HeartbeatMessage* out) noexcept;

/// SYNC without a counter (0 bytes), on 0x080.
hal::can::Frame MakeSync() noexcept;
/// SYNC with the 1-byte counter (1..240, object 0x1019 synchronous counter overflow value).
hal::can::Frame MakeSync(std::uint8_t counter) noexcept;
/// Whether `frame` is a SYNC (id 0x080, 0 or 1 byte, not RTR).
bool IsSync(const hal::can::Frame& frame) noexcept;

}  // namespace hal::canopen
