#include "hal/canopen/pdo.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "hal/canopen/little_endian.h"

namespace hal::canopen {

using hal::can::Frame;

namespace {

std::string Hex(std::uint32_t v, int width) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "0x%0*X", width, static_cast<unsigned>(v));
  return buf;
}

}  // namespace

PdoMapping PdoMapping::Make(std::uint32_t cob_id, std::initializer_list<PdoEntry> entries,
                            std::uint8_t transmission_type) {
  PdoMapping m;
  m.cob_id = cob_id;
  m.transmission_type = transmission_type;
  for (const PdoEntry& e : entries) m.Add(e);
  return m;
}

void PdoMapping::Add(const PdoEntry& entry) {
  if (entry.bits != 8 && entry.bits != 16 && entry.bits != 32) {
    throw std::invalid_argument("PdoMapping cob-id " + Hex(cob_id, 3) + ": entry of object " +
                                Hex(entry.index, 4) + " has " + std::to_string(entry.bits) +
                                " bits; 8, 16 or 32 supported");
  }
  if (num_entries == kMaxEntries || bytes() + entry.bits / 8 > kMaxBytes) {
    throw std::length_error("PdoMapping cob-id " + Hex(cob_id, 3) + ": adding object " +
                            Hex(entry.index, 4) + " exceeds 64 entries or 64 bytes");
  }
  entries[num_entries++] = entry;
}

std::size_t PdoMapping::bytes() const noexcept {
  std::size_t n = 0;
  for (std::size_t i = 0; i < num_entries; ++i) n += entries[i].bits / 8;
  return n;
}

std::uint8_t PdoMapping::frame_length() const noexcept {
  return hal::can::FdLengthFor(static_cast<std::uint8_t>(bytes()));
}

ProcessImage::Slot ProcessImage::Add(std::uint16_t index, std::uint8_t sub) {
  if (auto s = Find(index, sub)) return *s;
  if (size_ == kCapacity) {
    throw std::length_error("ProcessImage: more than " + std::to_string(kCapacity) +
                            " objects (adding object " + Hex(index, 4) + ":" + Hex(sub, 2) + ")");
  }
  keys_[size_] = (std::uint32_t{index} << 8) | sub;
  values_[size_] = 0;
  return static_cast<Slot>(size_++);
}

std::optional<ProcessImage::Slot> ProcessImage::Find(std::uint16_t index,
                                                     std::uint8_t sub) const noexcept {
  const std::uint32_t key = (std::uint32_t{index} << 8) | sub;
  for (std::size_t i = 0; i < size_; ++i) {
    if (keys_[i] == key) return static_cast<Slot>(i);
  }
  return std::nullopt;
}

std::int64_t PdoFieldMin(int bits, bool is_signed) noexcept {
  return is_signed ? -(std::int64_t{1} << (bits - 1)) : 0;
}

std::int64_t PdoFieldMax(int bits, bool is_signed) noexcept {
  return is_signed ? (std::int64_t{1} << (bits - 1)) - 1 : (std::int64_t{1} << bits) - 1;
}

PdoBinding::PdoBinding(const PdoMapping& mapping, ProcessImage* image) : mapping_(mapping) {
  if (image == nullptr) throw std::invalid_argument("PdoBinding: null process image");
  for (std::size_t i = 0; i < mapping.num_entries; ++i) {
    slots_[i] = image->Add(mapping.entries[i].index, mapping.entries[i].sub);
  }
}

void PdoBinding::Pack(const ProcessImage& image, Frame* frame) noexcept {
  *frame = Frame{};
  frame->id = mapping_.cob_id;
  frame->fd = mapping_.fd();
  frame->len = mapping_.frame_length();
  std::size_t offset = 0;
  for (std::size_t i = 0; i < mapping_.num_entries; ++i) {
    const PdoEntry& e = mapping_.entries[i];
    const std::int64_t lo = PdoFieldMin(e.bits, e.is_signed);
    const std::int64_t hi = PdoFieldMax(e.bits, e.is_signed);
    std::int64_t v = image.value(slots_[i]);
    if (v < lo || v > hi) {
      v = std::clamp(v, lo, hi);
      ++saturated_;
    }
    StoreLittleEndian(static_cast<std::uint64_t>(v), &frame->data[offset], e.bits / 8);
    offset += e.bits / 8;
  }
}

bool PdoBinding::Unpack(const Frame& frame, ProcessImage* image) noexcept {
  if (frame.id != mapping_.cob_id || frame.extended || frame.rtr || frame.error ||
      frame.len != mapping_.frame_length()) {
    ++rejected_;
    return false;
  }
  std::size_t offset = 0;
  for (std::size_t i = 0; i < mapping_.num_entries; ++i) {
    const PdoEntry& e = mapping_.entries[i];
    const std::uint64_t raw = LoadLittleEndian(&frame.data[offset], e.bits / 8);
    image->set_value(slots_[i],
                     e.is_signed ? SignExtend(raw, e.bits) : static_cast<std::int64_t>(raw));
    offset += e.bits / 8;
  }
  return true;
}

std::uint16_t PdoCommunicationIndex(int pdo, PdoDirection direction) noexcept {
  return static_cast<std::uint16_t>((direction == PdoDirection::kRpdo ? 0x1400 : 0x1800) +
                                    (pdo - 1));
}

std::uint16_t PdoMappingIndex(int pdo, PdoDirection direction) noexcept {
  return static_cast<std::uint16_t>((direction == PdoDirection::kRpdo ? 0x1600 : 0x1A00) +
                                    (pdo - 1));
}

std::vector<SdoWriteRequest> PdoConfigurationWrites(const PdoMapping& mapping, int pdo,
                                                    PdoDirection direction) {
  const char* kind = direction == PdoDirection::kRpdo ? "RPDO" : "TPDO";
  if (pdo < 1 || pdo > 4) {
    throw std::invalid_argument(std::string("PdoConfigurationWrites: ") + kind + " number " +
                                std::to_string(pdo) + " is not 1..4");
  }
  if (mapping.num_entries == 0) {
    throw std::invalid_argument(std::string("PdoConfigurationWrites: ") + kind +
                                std::to_string(pdo) + " has no entries");
  }
  const std::uint16_t comm = PdoCommunicationIndex(pdo, direction);
  const std::uint16_t map = PdoMappingIndex(pdo, direction);
  const std::uint32_t cob = mapping.cob_id & hal::can::kStandardIdMask;
  std::vector<SdoWriteRequest> w;
  w.push_back({comm, 1, cob | kPdoCobIdInvalid, 4});
  w.push_back({map, 0, 0, 1});
  for (std::size_t i = 0; i < mapping.num_entries; ++i) {
    w.push_back({map, static_cast<std::uint8_t>(i + 1), mapping.entries[i].MappingValue(), 4});
  }
  w.push_back({map, 0, static_cast<std::uint32_t>(mapping.num_entries), 1});
  w.push_back({comm, 2, mapping.transmission_type, 1});
  w.push_back({comm, 1, cob, 4});
  return w;
}

}  // namespace hal::canopen
