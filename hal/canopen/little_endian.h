#pragma once
// Little-endian field access: every multi-byte CANopen value (SDO data, PDO fields, EMCY code) is
// little-endian on the wire (CiA 301 section 7.1.2). noexcept and allocation-free.

#include <cstddef>
#include <cstdint>

namespace hal::canopen {

/// Reads `size` bytes (1..8) at `p` as an unsigned little-endian value.
constexpr std::uint64_t LoadLittleEndian(const std::uint8_t* p, std::size_t size) noexcept {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < size; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

/// Writes the low `size` bytes (1..8) of `value` at `p`, little-endian.
constexpr void StoreLittleEndian(std::uint64_t value, std::uint8_t* p, std::size_t size) noexcept {
  for (std::size_t i = 0; i < size; ++i) p[i] = static_cast<std::uint8_t>(value >> (8 * i));
}

/// Sign-extends the low `bits` (1..64) of `raw`.
constexpr std::int64_t SignExtend(std::uint64_t raw, int bits) noexcept {
  if (bits >= 64) return static_cast<std::int64_t>(raw);
  const std::uint64_t sign = std::uint64_t{1} << (bits - 1);
  const std::uint64_t mask = (std::uint64_t{1} << bits) - 1;
  raw &= mask;
  return static_cast<std::int64_t>((raw ^ sign) - sign);
}

}  // namespace hal::canopen
