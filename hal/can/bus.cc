#include "hal/can/bus.h"

namespace hal::can {

const char* ToString(SendStatus status) noexcept {
  switch (status) {
    case SendStatus::kOk:
      return "ok";
    case SendStatus::kDropped:
      return "dropped (transmit queue full)";
    case SendStatus::kDown:
      return "interface down";
    case SendStatus::kInvalid:
      return "invalid frame";
    case SendStatus::kError:
      return "socket error";
  }
  return "?";
}

const char* ToString(ReceiveStatus status) noexcept {
  switch (status) {
    case ReceiveStatus::kFrame:
      return "frame";
    case ReceiveStatus::kEmpty:
      return "empty";
    case ReceiveStatus::kError:
      return "socket error";
  }
  return "?";
}

}  // namespace hal::can
