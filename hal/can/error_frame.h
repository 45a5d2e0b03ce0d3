#pragma once
// Decoding SocketCAN error frames (linux/can/error.h; docs/can.md, "Transport details") into
// what the CAN backend acts on: the controller's state (error-active, warning, passive,
// bus-off), restarts, and overflows. The error class bits travel in Frame::id of an error frame
// (CAN_ERR_MASK), the details in data[1] (controller), data[2..3] (protocol), data[6..7] (error
// counters).

#include <cstdint>

#include "hal/can/frame.h"

namespace hal::can {

/// A bus's state, in the order of hal_status_t.BUS_* and the kernel's CAN_STATE_*.
enum class BusState : std::uint8_t {
  kErrorActive = 0,
  kErrorWarning = 1,
  kErrorPassive = 2,
  kBusOff = 3,
  kStopped = 4,
};

const char* ToString(BusState state) noexcept;

/// What one error frame says.
struct ErrorFrameInfo {
  std::uint32_t classes = 0;    ///< CAN_ERR_* class bits
  bool bus_off = false;         ///< CAN_ERR_BUSOFF
  bool restarted = false;       ///< CAN_ERR_RESTARTED: the controller came back after bus-off
  bool error_passive = false;   ///< RX or TX error-passive (CAN_ERR_CRTL_{RX,TX}_PASSIVE)
  bool warning = false;         ///< RX or TX error-warning level
  bool back_to_active = false;  ///< CAN_ERR_CRTL_ACTIVE: recovered to error-active
  bool rx_overflow = false;     ///< controller RX buffer overflow (frames were lost)
  bool tx_overflow = false;
  bool tx_timeout = false;      ///< CAN_ERR_TX_TIMEOUT
  bool no_ack = false;          ///< CAN_ERR_ACK: nobody acknowledged (no node on the bus)
  bool protocol = false;        ///< CAN_ERR_PROT: bit, form or stuff error
  bool counters_valid = false;  ///< CAN_ERR_CNT: the counters below are set
  std::uint8_t tx_errors = 0;   ///< transmit error counter [-]
  std::uint8_t rx_errors = 0;   ///< receive error counter [-]
};

/// Decodes an error frame. False (and *info untouched) if `frame` is not an error frame or has
/// not the 8 data bytes the kernel always sends (CAN_ERR_DLC).
bool DecodeErrorFrame(const Frame& frame, ErrorFrameInfo* info) noexcept;

/// The state a bus is in after `info`, from `state`: bus-off sticks until a restart; passive and
/// warning follow the controller bits; CAN_ERR_CRTL_ACTIVE and a restart return to error-active.
BusState NextBusState(BusState state, const ErrorFrameInfo& info) noexcept;

/// The error frame a controller raises for bus-off / a restart (for the rig and the tests, which
/// emulate the controller on vcan and on the memory bus).
Frame MakeBusOffErrorFrame() noexcept;
Frame MakeRestartedErrorFrame() noexcept;
/// An error-passive (RX and TX) or back-to-active controller error frame.
Frame MakeControllerErrorFrame(bool passive) noexcept;

}  // namespace hal::can
