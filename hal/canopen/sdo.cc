#include "hal/canopen/sdo.h"

#include "hal/canopen/little_endian.h"

namespace hal::canopen {

const char* SdoAbortText(std::uint32_t code) noexcept {
  switch (code) {
    case kSdoAbortToggleBit:
      return "toggle bit not alternated";
    case kSdoAbortTimeout:
      return "SDO protocol timed out";
    case kSdoAbortCommandSpecifier:
      return "client/server command specifier not valid or unknown";
    case kSdoAbortOutOfMemory:
      return "out of memory";
    case kSdoAbortUnsupportedAccess:
      return "unsupported access to an object";
    case kSdoAbortWriteOnly:
      return "attempt to read a write only object";
    case kSdoAbortReadOnly:
      return "attempt to write a read only object";
    case kSdoAbortNoObject:
      return "object does not exist in the object dictionary";
    case kSdoAbortCannotMap:
      return "object cannot be mapped to the PDO";
    case kSdoAbortPdoLength:
      return "number and length of mapped objects would exceed the PDO length";
    case kSdoAbortLengthMismatch:
      return "data type does not match, length of service parameter does not match";
    case kSdoAbortNoSubIndex:
      return "sub-index does not exist";
    case kSdoAbortValueRange:
      return "invalid value for parameter";
    case kSdoAbortGeneral:
      return "general error";
    case kSdoAbortDeviceState:
      return "data cannot be transferred or stored because of the present device state";
    default:
      return "unknown abort code";
  }
}

hal::can::Frame MakeSdoAbort(std::uint32_t cob_id, std::uint16_t index, std::uint8_t sub,
                             std::uint32_t code) noexcept {
  hal::can::Frame f;
  f.id = cob_id;
  f.len = kSdoLength;
  f.data[0] = kSdoCsAbort << 5;
  StoreLittleEndian(index, &f.data[1], 2);
  f.data[3] = sub;
  StoreLittleEndian(code, &f.data[4], 4);
  return f;
}

}  // namespace hal::canopen
