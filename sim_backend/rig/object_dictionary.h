#pragma once
// rig::ObjectDictionary: the object dictionary of one emulated CANopen node (CiA 301 section
// 7.4): (index, sub) -> a value of 1, 2 or 4 bytes or a byte string (VISIBLE_STRING / DOMAIN,
// moved by segmented SDO), with an access type, a PDO-mappable flag and an optional write hook.
//
// Two ways in: the SdoRead / SdoWrite pair is what the bus sees (access checks, length checks,
// hooks; they return an SDO abort code, 0 on success); Get / Set / bytes are the device's own
// view (no checks, used by the device emulation and by PDOs). The rig is not real-time: this
// class allocates.

#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace rig {

enum class Access : std::uint8_t { kReadOnly, kReadWrite, kWriteOnly };

enum class ObjectType : std::uint8_t {
  kU8,
  kU16,
  kU32,
  kI8,
  kI16,
  kI32,
  kBytes,  ///< variable length (strings, domains)
};

/// Checks a value the bus is about to write: 0 accepts it, else the SDO abort code to send.
/// Runs before the value is stored.
using WriteHook = std::function<std::uint32_t(std::span<const std::uint8_t> value)>;
/// Runs after an accepted bus write (e.g. a device reacting to a new setpoint).
using WrittenHook = std::function<void()>;

class ObjectDictionary {
 public:
  /// Adds (or replaces) an integer object. Throws std::invalid_argument for kBytes.
  void Add(std::uint16_t index, std::uint8_t sub, ObjectType type, std::int64_t value,
           Access access = Access::kReadWrite, bool pdo_mappable = false);
  /// Adds (or replaces) a byte-string object.
  void AddString(std::uint16_t index, std::uint8_t sub, const std::string& value,
                 Access access = Access::kReadOnly);
  /// Installs hooks on an existing object. Throws std::out_of_range naming it if absent.
  void SetWriteHook(std::uint16_t index, std::uint8_t sub, WriteHook hook);
  void SetWrittenHook(std::uint16_t index, std::uint8_t sub, WrittenHook hook);

  bool Contains(std::uint16_t index, std::uint8_t sub) const;
  bool HasIndex(std::uint16_t index) const;
  /// Whether index:sub exists, is PDO-mappable and is `bits` wide.
  bool IsMappable(std::uint16_t index, std::uint8_t sub, int bits) const;
  /// Size of an integer object [bytes] (0 for kBytes). Throws std::out_of_range if absent.
  int size_bytes(std::uint16_t index, std::uint8_t sub) const;
  bool is_signed(std::uint16_t index, std::uint8_t sub) const;

  /// The bus's read: 0 and *out = the value, or an abort code (no object, no sub-index,
  /// write-only).
  std::uint32_t SdoRead(std::uint16_t index, std::uint8_t sub,
                        std::vector<std::uint8_t>* out) const;
  /// The bus's write: 0, or an abort code (no object, no sub-index, read-only, length
  /// mismatch, or the hook's code).
  std::uint32_t SdoWrite(std::uint16_t index, std::uint8_t sub,
                         std::span<const std::uint8_t> value);
  /// The access check of a write, without the value (an SDO server checks it at initiate).
  std::uint32_t CheckWritable(std::uint16_t index, std::uint8_t sub) const;

  /// The device's view. Throw std::out_of_range naming index:sub if absent.
  std::int64_t Get(std::uint16_t index, std::uint8_t sub) const;        ///< sign-extended by type
  void Set(std::uint16_t index, std::uint8_t sub, std::int64_t value);  ///< low bytes kept
  std::string GetString(std::uint16_t index, std::uint8_t sub) const;
  const std::vector<std::uint8_t>& bytes(std::uint16_t index, std::uint8_t sub) const;
  /// Stores raw bytes (for RPDOs): `value` must have the object's size. No hooks.
  void SetBytes(std::uint16_t index, std::uint8_t sub, std::span<const std::uint8_t> value);

  /// Remembers every value as its power-on value (the rig calls it at the first power-on).
  void SaveDefaults();
  /// Restores the power-on values of the objects in [first, last] (NMT resets: communication
  /// area 0x1000..0x1FFF, or everything).
  void RestoreDefaults(std::uint16_t first = 0x0000, std::uint16_t last = 0xFFFF);

 private:
  struct Entry {
    ObjectType type = ObjectType::kU8;
    Access access = Access::kReadWrite;
    bool pdo_mappable = false;
    std::vector<std::uint8_t> value;
    std::vector<std::uint8_t> power_on;
    WriteHook write_hook;
    WrittenHook written_hook;
  };
  static std::uint32_t Key(std::uint16_t index, std::uint8_t sub) {
    return (std::uint32_t{index} << 8) | sub;
  }
  const Entry& At(std::uint16_t index, std::uint8_t sub) const;
  Entry& At(std::uint16_t index, std::uint8_t sub);
  std::uint32_t Lookup(std::uint16_t index, std::uint8_t sub, const Entry** entry) const;

  std::map<std::uint32_t, Entry> entries_;
};

/// The size of an integer type [bytes] (0 for kBytes).
int SizeOf(ObjectType type);

}  // namespace rig
