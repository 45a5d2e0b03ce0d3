#pragma once
// DecodeLcm: the one way wbcd decodes a received or logged LCM message body, for every type
// lcm-gen made (wbcd::robot_state_t, reference_t, command_t, wbc_status_t, hal_status_t).
//
// LCM's generated decode() returns a negative length for a wrong fingerprint, a truncated
// message and (with lcmtypes/harden_decoders.cmake) a bad string or array length field. It is
// not noexcept: it allocates (strings, variable arrays), so std::bad_alloc can still leave it,
// and a generator without those length checks throws std::length_error. DecodeLcm turns every
// such case into `false`, so that one hostile packet or log event is counted and dropped by
// the caller, never an exception in an LCM callback or a log reader.
//
// Header-only; include it as "lcmtypes/decode.h" (the source root is on the include path of
// every wbcd target).

#include <climits>
#include <cstdint>

namespace wbcd {

/// Decodes `size` bytes at `data` (one message body, fingerprint first) into `*out`. Returns
/// true if the whole of a valid message was decoded, false if decode() returned < 0 or threw.
/// Trailing bytes after the message are allowed, as in LCM's own handlers. On false, `*out` may
/// be partly overwritten: decode into a scratch message when the previous value must survive.
template <class T>
bool DecodeLcm(const void* data, std::uint32_t size, T* out) noexcept {
  if (out == nullptr || (data == nullptr && size > 0) ||
      size > static_cast<std::uint32_t>(INT_MAX)) {
    return false;
  }
  try {
    return out->decode(data, 0, static_cast<int>(size)) >= 0;
  } catch (...) {  // std::bad_alloc, std::length_error, anything else a decoder may throw
    return false;
  }
}

}  // namespace wbcd
