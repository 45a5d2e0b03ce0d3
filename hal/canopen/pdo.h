#pragma once
// PDOs (CiA 301 section 7.2.2): the mapping of object values into one frame, the master's
// process image, and the SDO writes that install a mapping on a node.
//
// Start-up (may allocate, throws std::invalid_argument / std::length_error with a message):
// PdoMapping::Add, ProcessImage::Add, PdoBinding's constructor, PdoConfigurationWrites.
// Tick (noexcept, no allocation): ProcessImage values, PdoBinding::Pack / Unpack.

#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <vector>

#include "hal/can/frame.h"
#include "hal/canopen/sdo_client.h"

namespace hal::canopen {

/// One mapped object: a mapping entry 0xIIIISSLL of 0x1600+ / 0x1A00+.
struct PdoEntry {
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint8_t bits = 0;  ///< 8, 16 or 32
  bool is_signed = false;

  /// The mapping entry value: index << 16 | sub << 8 | bits.
  constexpr std::uint32_t MappingValue() const noexcept {
    return (std::uint32_t{index} << 16) | (std::uint32_t{sub} << 8) | bits;
  }
};

enum class PdoDirection : std::uint8_t {
  kRpdo,  ///< master -> node (0x1400+ communication, 0x1600+ mapping)
  kTpdo,  ///< node -> master (0x1800+ communication, 0x1A00+ mapping)
};

/// Transmission types (sub 2 of the communication object).
inline constexpr std::uint8_t kPdoSyncAcyclic = 0;    ///< synchronous, acyclic
inline constexpr std::uint8_t kPdoSyncEvery = 1;      ///< every SYNC (1..240: every N-th)
inline constexpr std::uint8_t kPdoEventDriven = 255;  ///< event-driven, device profile

struct PdoMapping {
  static constexpr std::size_t kMaxBytes = hal::can::kMaxFdLength;  ///< CAN FD PDO [bytes]
  static constexpr std::size_t kMaxEntries = 64;                    ///< 0x1600 sub 1..0x40

  std::uint32_t cob_id = 0;  ///< 11-bit identifier (flag bits stripped)
  std::uint8_t transmission_type = kPdoSyncEvery;
  std::array<PdoEntry, kMaxEntries> entries{};
  std::size_t num_entries = 0;

  /// A mapping with `entries` (start-up; throws like Add).
  static PdoMapping Make(std::uint32_t cob_id, std::initializer_list<PdoEntry> entries,
                         std::uint8_t transmission_type = kPdoSyncEvery);

  /// Appends an entry. Throws std::invalid_argument for bits other than 8/16/32 and
  /// std::length_error past kMaxEntries or kMaxBytes.
  void Add(const PdoEntry& entry);

  /// Payload size [bytes].
  std::size_t bytes() const noexcept;
  /// Whether the PDO needs a CAN FD frame (more than 8 bytes).
  bool fd() const noexcept { return bytes() > hal::can::kMaxClassicLength; }
  /// The frame length that carries it: bytes(), rounded up to a valid FD length above 8.
  std::uint8_t frame_length() const noexcept;
};

/// The master's table of mapped object values (int64 storage) of one node. A slot per
/// (index, sub), resolved once at configure time; values are read and written by slot.
class ProcessImage {
 public:
  static constexpr std::size_t kCapacity = 128;  ///< objects [-]
  using Slot = std::uint16_t;

  /// The slot of index:sub, added if new (start-up). Throws std::length_error when full.
  Slot Add(std::uint16_t index, std::uint8_t sub);
  /// The slot of index:sub, if present.
  std::optional<Slot> Find(std::uint16_t index, std::uint8_t sub) const noexcept;

  std::int64_t value(Slot slot) const noexcept { return values_[slot]; }
  void set_value(Slot slot, std::int64_t value) noexcept { values_[slot] = value; }
  std::size_t size() const noexcept { return size_; }

 private:
  std::array<std::uint32_t, kCapacity> keys_{};  ///< index << 8 | sub
  std::array<std::int64_t, kCapacity> values_{};
  std::size_t size_ = 0;
};

/// A mapping bound to the slots of a process image: packs and unpacks its frames.
class PdoBinding {
 public:
  /// Resolves (adds) every entry's slot in `image` (start-up). Throws like ProcessImage::Add.
  PdoBinding(const PdoMapping& mapping, ProcessImage* image);

  /// Writes the image's values into `frame` (id, length, FD flag set). A value outside its
  /// field's range saturates to the range and is counted in saturated().
  void Pack(const ProcessImage& image, hal::can::Frame* frame) noexcept;

  /// Reads `frame` into the image. False, counted in rejected() and nothing applied, when the
  /// frame is not this PDO (id, RTR, error) or its length differs from frame_length().
  bool Unpack(const hal::can::Frame& frame, ProcessImage* image) noexcept;

  const PdoMapping& mapping() const noexcept { return mapping_; }
  ProcessImage::Slot slot(std::size_t entry) const noexcept { return slots_[entry]; }
  std::int64_t saturated() const noexcept { return saturated_; }  ///< values clamped [-]
  std::int64_t rejected() const noexcept { return rejected_; }    ///< frames refused [-]

 private:
  PdoMapping mapping_;
  std::array<ProcessImage::Slot, PdoMapping::kMaxEntries> slots_{};
  std::int64_t saturated_ = 0;
  std::int64_t rejected_ = 0;
};

/// The range of a field [min, max] for `bits` and signedness.
std::int64_t PdoFieldMin(int bits, bool is_signed) noexcept;
std::int64_t PdoFieldMax(int bits, bool is_signed) noexcept;

/// Communication / mapping object index of PDO `pdo` (1..4 here; CiA allows up to 512).
std::uint16_t PdoCommunicationIndex(int pdo, PdoDirection direction) noexcept;
std::uint16_t PdoMappingIndex(int pdo, PdoDirection direction) noexcept;

/// The SDO writes of the standard remapping sequence (in PRE-OPERATIONAL):
///   1. comm sub 1 = COB-ID | bit 31 (disable)   2. mapping sub 0 = 0
///   3. mapping sub 1..n = 0xIIIISSLL            4. mapping sub 0 = n
///   5. comm sub 2 = transmission type           6. comm sub 1 = COB-ID (enable)
/// Throws std::invalid_argument for a pdo number outside 1..4 or an empty mapping.
std::vector<SdoWriteRequest> PdoConfigurationWrites(const PdoMapping& mapping, int pdo,
                                                    PdoDirection direction);

}  // namespace hal::canopen
