#pragma once
// What can_backend.cc (the tick) and can_backend_startup.cc (Configure) share: the message kinds
// of the per-bus id table. Internal to hal_can_backend.

#include <cstddef>
#include <cstdint>

namespace hal::can_backend_internal {

// Message kinds of BusRuntime::kind_of_id (0..3: TPDO1..4 by position in Node::tpdos).
inline constexpr std::int8_t kKindEmcy = 10;
inline constexpr std::int8_t kKindHeartbeat = 11;
inline constexpr std::int8_t kKindSdo = 12;
inline constexpr std::size_t kIds = 2048;  // standard identifiers

}  // namespace hal::can_backend_internal
