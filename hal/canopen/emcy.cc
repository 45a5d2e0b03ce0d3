#include "hal/canopen/emcy.h"

#include "hal/canopen/little_endian.h"

namespace hal::canopen {

using hal::can::Frame;

Frame MakeEmcy(NodeId node, const EmcyMessage& msg) noexcept {
  Frame f;
  f.id = EmcyCobId(node);
  f.len = kEmcyLength;
  StoreLittleEndian(msg.error_code, &f.data[0], 2);
  f.data[2] = msg.error_register;
  for (int i = 0; i < 5; ++i) f.data[3 + i] = msg.manufacturer[i];
  return f;
}

bool DecodeEmcy(const Frame& frame, NodeId* node, EmcyMessage* out) noexcept {
  const CobIdInfo info = ClassifyCobId(frame.id);
  if (frame.extended || frame.rtr || frame.error || info.function != CobFunction::kEmcy ||
      frame.len != kEmcyLength) {
    return false;
  }
  *node = info.node;
  out->error_code = static_cast<std::uint16_t>(LoadLittleEndian(&frame.data[0], 2));
  out->error_register = frame.data[2];
  for (int i = 0; i < 5; ++i) out->manufacturer[i] = frame.data[3 + i];
  return true;
}

const char* EmcyCodeClass(std::uint16_t code) noexcept {
  // Exact codes first, then the classes by the high nibble / high byte.
  switch (code) {
    case 0x0000:
      return "error reset / no error";
    case 0x8110:
      return "CAN overrun (objects lost)";
    case 0x8120:
      return "CAN in error passive mode";
    case 0x8130:
      return "life guard / heartbeat error";
    case 0x8140:
      return "recovered from bus-off";
    case 0x8210:
      return "PDO not processed due to length error";
    default:
      break;
  }
  if ((code & 0xFF00) == 0xFF00) return "device specific";
  if ((code & 0xFF00) == 0x1000) return "generic error";
  switch (code >> 12) {
    case 0x2:
      return "current";
    case 0x3:
      return "voltage";
    case 0x4:
      return "temperature";
    case 0x5:
      return "device hardware";
    case 0x6:
      return "device software";
    case 0x7:
      return "additional modules";
    case 0x8:
      return "monitoring";
    case 0x9:
      return "external error";
    case 0xF:
      return "additional functions";
    default:
      return "unknown error code class";
  }
}

}  // namespace hal::canopen
