#pragma once
// Error codes and EMCY contents shared by every device profile here (CiA 301 EMCY: error code
// UINT16, error register 0x1001, 5 manufacturer bytes; CiA 402 0x603F carries the same code).
// The rig's devices produce these, the daemon reads them (from the EMCY or from 0x603F/0x2102).

#include <array>
#include <cstdint>

namespace hal::devices {

// Error codes used by the emulated nodes (CiA 301 / CiA 402 error code classes).
inline constexpr std::uint16_t kErrorNone = 0x0000;  ///< "error reset / no error"
inline constexpr std::uint16_t kErrorGeneric = 0x1000;
inline constexpr std::uint16_t kErrorOvercurrent = 0x2310;  ///< continuous over-current
inline constexpr std::uint16_t kErrorDcLinkOvervoltage = 0x3210;
inline constexpr std::uint16_t kErrorOvertemperature = 0x4310;  ///< drive temperature
inline constexpr std::uint16_t kErrorHeartbeat = 0x8130;        ///< life guard / heartbeat error
inline constexpr std::uint16_t kErrorPositionSensor = 0x7305;   ///< incremental sensor 1 fault
/// Hydraulic nodes: supply pressure lost (manufacturer-specific class 0xFFxx).
inline constexpr std::uint16_t kErrorSupplyPressure = 0xFF01;

// Error register bits (0x1001).
inline constexpr std::uint8_t kErrRegGeneric = 1u << 0;
inline constexpr std::uint8_t kErrRegCurrent = 1u << 1;
inline constexpr std::uint8_t kErrRegVoltage = 1u << 2;
inline constexpr std::uint8_t kErrRegTemperature = 1u << 3;
inline constexpr std::uint8_t kErrRegCommunication = 1u << 4;
inline constexpr std::uint8_t kErrRegProfile = 1u << 5;
inline constexpr std::uint8_t kErrRegManufacturer = 1u << 7;

/// The error register (0x1001) that goes with `error_code`: 0 for kErrorNone, else the generic
/// bit plus the bit of the code's class (CiA 301: 2xxx current, 3xxx voltage, 4xxx temperature,
/// 8xxx communication, 7xxx additional modules -> profile bit, FFxx manufacturer).
constexpr std::uint8_t ErrorRegisterFor(std::uint16_t error_code) noexcept {
  if (error_code == kErrorNone) return 0;
  std::uint8_t reg = kErrRegGeneric;
  switch (error_code >> 12) {
    case 0x2:
      reg |= kErrRegCurrent;
      break;
    case 0x3:
      reg |= kErrRegVoltage;
      break;
    case 0x4:
      reg |= kErrRegTemperature;
      break;
    case 0x7:
      reg |= kErrRegProfile;
      break;
    case 0x8:
      reg |= kErrRegCommunication;
      break;
    case 0xF:
      reg |= kErrRegManufacturer;
      break;
    default:
      break;
  }
  return reg;
}

/// One EMCY a node wants sent.
struct Emcy {
  std::uint16_t error_code = kErrorNone;
  std::uint8_t error_register = 0;
};

/// The EMCYs a node has produced and not yet handed to the CANopen layer: a fixed ring of 4; when
/// full, the oldest is dropped (the newest state matters most). noexcept, no allocation.
class EmcyQueue {
 public:
  static constexpr int kCapacity = 4;

  void Push(std::uint16_t error_code) noexcept {
    if (size_ == kCapacity) {
      head_ = (head_ + 1) % kCapacity;
      --size_;
    }
    items_[(head_ + size_) % kCapacity] = Emcy{error_code, ErrorRegisterFor(error_code)};
    ++size_;
  }
  /// Pops the oldest pending EMCY into *out; false when none is pending.
  bool Take(Emcy* out) noexcept {
    if (size_ == 0) return false;
    *out = items_[head_];
    head_ = (head_ + 1) % kCapacity;
    --size_;
    return true;
  }
  int size() const noexcept { return size_; }

 private:
  std::array<Emcy, kCapacity> items_{};
  int head_ = 0;
  int size_ = 0;
};

}  // namespace hal::devices
