#include "hal/can/error_frame.h"

#include <linux/can.h>
#include <linux/can/error.h>

namespace hal::can {

const char* ToString(BusState state) noexcept {
  switch (state) {
    case BusState::kErrorActive:
      return "error-active";
    case BusState::kErrorWarning:
      return "error-warning";
    case BusState::kErrorPassive:
      return "error-passive";
    case BusState::kBusOff:
      return "bus-off";
    case BusState::kStopped:
      return "stopped";
  }
  return "?";
}

bool DecodeErrorFrame(const Frame& frame, ErrorFrameInfo* info) noexcept {
  if (!frame.error || frame.len != CAN_ERR_DLC) return false;
  ErrorFrameInfo out;
  out.classes = frame.id & CAN_ERR_MASK;
  out.bus_off = (out.classes & CAN_ERR_BUSOFF) != 0;
  out.restarted = (out.classes & CAN_ERR_RESTARTED) != 0;
  out.tx_timeout = (out.classes & CAN_ERR_TX_TIMEOUT) != 0;
  out.no_ack = (out.classes & CAN_ERR_ACK) != 0;
  out.protocol = (out.classes & CAN_ERR_PROT) != 0;
  if ((out.classes & CAN_ERR_CRTL) != 0) {
    const std::uint8_t c = frame.data[1];
    out.error_passive = (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0;
    out.warning = (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0;
    out.back_to_active = (c & CAN_ERR_CRTL_ACTIVE) != 0;
    out.rx_overflow = (c & CAN_ERR_CRTL_RX_OVERFLOW) != 0;
    out.tx_overflow = (c & CAN_ERR_CRTL_TX_OVERFLOW) != 0;
  }
  if ((out.classes & CAN_ERR_CNT) != 0) {
    out.counters_valid = true;
    out.tx_errors = frame.data[6];
    out.rx_errors = frame.data[7];
  }
  *info = out;
  return true;
}

BusState NextBusState(BusState state, const ErrorFrameInfo& info) noexcept {
  if (info.bus_off) return BusState::kBusOff;
  if (info.restarted || info.back_to_active) return BusState::kErrorActive;
  if (state == BusState::kBusOff) return state;  // only a restart ends bus-off
  if (info.error_passive) return BusState::kErrorPassive;
  if (info.warning) return BusState::kErrorWarning;
  return state;
}

namespace {
Frame ErrorFrame(std::uint32_t classes) noexcept {
  Frame f;
  f.error = true;
  f.id = classes;
  f.len = CAN_ERR_DLC;
  return f;
}
}  // namespace

Frame MakeBusOffErrorFrame() noexcept { return ErrorFrame(CAN_ERR_BUSOFF); }

Frame MakeRestartedErrorFrame() noexcept { return ErrorFrame(CAN_ERR_RESTARTED); }

Frame MakeControllerErrorFrame(bool passive) noexcept {
  Frame f = ErrorFrame(CAN_ERR_CRTL);
  f.data[1] = passive ? (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE) : CAN_ERR_CRTL_ACTIVE;
  return f;
}

}  // namespace hal::can
