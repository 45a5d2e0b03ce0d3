#pragma once
// EMCY (CiA 301 section 7.2.7; COB-ID object 0x1014, error register 0x1001, history 0x1003):
// 8 bytes, error code (UINT16 LE), error register (UINT8), 5 manufacturer-specific bytes.
// Encode, decode and the code classes are noexcept and allocation-free (tick path).

#include <array>
#include <cstdint>

#include "hal/can/frame.h"
#include "hal/canopen/cob_id.h"

namespace hal::canopen {

inline constexpr std::uint8_t kEmcyLength = 8;  ///< EMCY payload [bytes]

/// Error codes the stack itself produces or checks (CiA 301 table 21).
inline constexpr std::uint16_t kEmcyNoError = 0x0000;         ///< error reset / no error
inline constexpr std::uint16_t kEmcyHeartbeatError = 0x8130;  ///< life guard / heartbeat error
inline constexpr std::uint16_t kEmcyPdoLengthError = 0x8210;  ///< PDO not processed (length)

struct EmcyMessage {
  std::uint16_t error_code = 0;
  std::uint8_t error_register = 0;  ///< a copy of object 0x1001
  std::array<std::uint8_t, 5> manufacturer{};
};

/// The EMCY frame of `node` on 0x080 + node.
hal::can::Frame MakeEmcy(NodeId node, const EmcyMessage& msg) noexcept;

/// Decodes an EMCY: id 0x081..0x0FF, standard, not RTR, exactly 8 bytes. False (and *node /
/// *out untouched) for anything else: a malformed EMCY is the caller's to count.
bool DecodeEmcy(const hal::can::Frame& frame, NodeId* node, EmcyMessage* out) noexcept;

/// A static text for the class of an error code (CiA 301 table 21), e.g. "current" for 0x2310.
const char* EmcyCodeClass(std::uint16_t code) noexcept;

}  // namespace hal::canopen
