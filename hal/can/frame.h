#pragma once
// hal::can::Frame: one CAN or CAN FD frame as the transport hands it over (docs/can.md). Plain
// data, the same for the SocketCAN bus and the in-memory bus, so that everything above the
// transport (CANopen, device drivers, the rig) is tested without a kernel.

#include <array>
#include <cstdint>

namespace hal::can {

inline constexpr std::uint8_t kMaxClassicLength = 8;  ///< classical CAN payload [bytes]
inline constexpr std::uint8_t kMaxFdLength = 64;      ///< CAN FD payload [bytes]
inline constexpr std::uint32_t kStandardIdMask = 0x7FF;
inline constexpr std::uint32_t kExtendedIdMask = 0x1FFFFFFF;

struct Frame {
  std::uint32_t id = 0;   ///< identifier without flag bits: 11 bits, or 29 if `extended`
  bool extended = false;  ///< 29-bit identifier
  bool rtr = false;       ///< remote request (classical CAN only)
  bool fd = false;        ///< CAN FD frame
  bool brs = false;       ///< CAN FD bit-rate switch (data phase at the data bit rate)
  bool error = false;     ///< an error frame of the controller (decode with DecodeErrorFrame)
  std::uint8_t len = 0;   ///< payload length [bytes]: 0..8, or an FD length up to 64
  std::array<std::uint8_t, kMaxFdLength> data{};
  std::int64_t stamp_us = 0;  ///< receive time, CLOCK_MONOTONIC [us] (0 on frames to send)
};

/// Whether `len` is a length a frame of this kind can have: 0..8, and for FD also 12, 16, 20,
/// 24, 32, 48, 64.
constexpr bool IsValidLength(std::uint8_t len, bool fd) noexcept {
  if (len <= kMaxClassicLength) return true;
  if (!fd) return false;
  return len == 12 || len == 16 || len == 20 || len == 24 || len == 32 || len == 48 || len == 64;
}

/// The smallest valid FD length that holds `bytes` (bytes <= 64).
constexpr std::uint8_t FdLengthFor(std::uint8_t bytes) noexcept {
  constexpr std::uint8_t kLengths[] = {8, 12, 16, 20, 24, 32, 48, 64};
  if (bytes <= 8) return bytes;
  for (std::uint8_t l : kLengths) {
    if (bytes <= l) return l;
  }
  return kMaxFdLength;
}

}  // namespace hal::can
