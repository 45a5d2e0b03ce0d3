#pragma once
// The cache-line size the lock-free primitives pad to.
//
// 64 bytes on every x86-64 and the ARMv8 cores a robot PC may have. Not
// std::hardware_destructive_interference_size: GCC 12 warns (-Winterference-size) when it is
// used in a header, because its value depends on -mtune and could differ between translation
// units, which would break the ODR of the classes padded with it.

#include <cstddef>

namespace wbcd::rt {

inline constexpr std::size_t kCacheLineBytes = 64;

}  // namespace wbcd::rt
