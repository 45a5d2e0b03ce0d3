#pragma once
// hal::devices::ObjectRef: one object-dictionary entry as a PDO carries it (index, sub-index,
// length in bits). Each device profile lists, as constexpr arrays of these, the objects it needs
// mapped in its RPDOs (master -> node) and TPDOs (node -> master), so that the integrator can
// check a configured PDO layout against the profile before the drives are enabled
// (docs/can-devices.md). The CANopen layer owns the actual mapping; this is only the contract.

#include <cstdint>
#include <span>

namespace hal::devices {

struct ObjectRef {
  std::uint16_t index = 0;      ///< object index (CiA 301 object dictionary)
  std::uint8_t sub = 0;         ///< sub-index
  std::uint8_t bit_length = 0;  ///< 8, 16 or 32

  friend constexpr bool operator==(const ObjectRef&, const ObjectRef&) = default;
};

/// The PDO mapping entry of `object` as written to 0x1600+n / 0x1A00+n (CiA 301): 0xIIIISSLL.
constexpr std::uint32_t MappingEntry(ObjectRef object) noexcept {
  return (static_cast<std::uint32_t>(object.index) << 16) |
         (static_cast<std::uint32_t>(object.sub) << 8) | object.bit_length;
}

/// The inverse of MappingEntry.
constexpr ObjectRef ObjectFromMappingEntry(std::uint32_t entry) noexcept {
  return ObjectRef{static_cast<std::uint16_t>(entry >> 16),
                   static_cast<std::uint8_t>((entry >> 8) & 0xFF),
                   static_cast<std::uint8_t>(entry & 0xFF)};
}

/// Whether every object of `required` appears in `mapped` (with the same bit length).
/// For the integrator's configure-time check of a PDO layout.
constexpr bool ContainsAll(std::span<const ObjectRef> mapped,
                           std::span<const ObjectRef> required) noexcept {
  for (const ObjectRef& r : required) {
    bool found = false;
    for (const ObjectRef& m : mapped) {
      if (m == r) {
        found = true;
        break;
      }
    }
    if (!found) return false;
  }
  return true;
}

}  // namespace hal::devices
