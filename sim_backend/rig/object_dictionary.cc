#include "sim_backend/rig/object_dictionary.h"

#include <cstdio>
#include <stdexcept>

#include "hal/canopen/little_endian.h"
#include "hal/canopen/sdo.h"

namespace rig {

namespace hc = hal::canopen;

namespace {

std::string Name(std::uint16_t index, std::uint8_t sub) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "0x%04X:%02X", static_cast<unsigned>(index),
                static_cast<unsigned>(sub));
  return buf;
}

bool IsSigned(ObjectType type) {
  return type == ObjectType::kI8 || type == ObjectType::kI16 || type == ObjectType::kI32;
}

}  // namespace

int SizeOf(ObjectType type) {
  switch (type) {
    case ObjectType::kU8:
    case ObjectType::kI8:
      return 1;
    case ObjectType::kU16:
    case ObjectType::kI16:
      return 2;
    case ObjectType::kU32:
    case ObjectType::kI32:
      return 4;
    case ObjectType::kBytes:
      return 0;
  }
  return 0;
}

void ObjectDictionary::Add(std::uint16_t index, std::uint8_t sub, ObjectType type,
                           std::int64_t value, Access access, bool pdo_mappable) {
  if (type == ObjectType::kBytes) {
    throw std::invalid_argument("ObjectDictionary::Add " + Name(index, sub) +
                                ": use AddString for byte strings");
  }
  Entry e;
  e.type = type;
  e.access = access;
  e.pdo_mappable = pdo_mappable;
  e.value.resize(static_cast<std::size_t>(SizeOf(type)));
  hc::StoreLittleEndian(static_cast<std::uint64_t>(value), e.value.data(), e.value.size());
  e.power_on = e.value;
  entries_[Key(index, sub)] = std::move(e);
}

void ObjectDictionary::AddString(std::uint16_t index, std::uint8_t sub, const std::string& value,
                                 Access access) {
  Entry e;
  e.type = ObjectType::kBytes;
  e.access = access;
  e.value.assign(value.begin(), value.end());
  e.power_on = e.value;
  entries_[Key(index, sub)] = std::move(e);
}

void ObjectDictionary::SetWriteHook(std::uint16_t index, std::uint8_t sub, WriteHook hook) {
  At(index, sub).write_hook = std::move(hook);
}

void ObjectDictionary::SetWrittenHook(std::uint16_t index, std::uint8_t sub, WrittenHook hook) {
  At(index, sub).written_hook = std::move(hook);
}

bool ObjectDictionary::Contains(std::uint16_t index, std::uint8_t sub) const {
  return entries_.count(Key(index, sub)) != 0;
}

bool ObjectDictionary::HasIndex(std::uint16_t index) const {
  auto it = entries_.lower_bound(Key(index, 0));
  return it != entries_.end() && (it->first >> 8) == index;
}

bool ObjectDictionary::IsMappable(std::uint16_t index, std::uint8_t sub, int bits) const {
  auto it = entries_.find(Key(index, sub));
  return it != entries_.end() && it->second.pdo_mappable && SizeOf(it->second.type) * 8 == bits;
}

int ObjectDictionary::size_bytes(std::uint16_t index, std::uint8_t sub) const {
  return SizeOf(At(index, sub).type);
}

bool ObjectDictionary::is_signed(std::uint16_t index, std::uint8_t sub) const {
  return IsSigned(At(index, sub).type);
}

std::uint32_t ObjectDictionary::Lookup(std::uint16_t index, std::uint8_t sub,
                                       const Entry** entry) const {
  auto it = entries_.find(Key(index, sub));
  if (it == entries_.end()) {
    return HasIndex(index) ? hc::kSdoAbortNoSubIndex : hc::kSdoAbortNoObject;
  }
  *entry = &it->second;
  return 0;
}

std::uint32_t ObjectDictionary::SdoRead(std::uint16_t index, std::uint8_t sub,
                                        std::vector<std::uint8_t>* out) const {
  const Entry* e = nullptr;
  if (std::uint32_t code = Lookup(index, sub, &e)) return code;
  if (e->access == Access::kWriteOnly) return hc::kSdoAbortWriteOnly;
  *out = e->value;
  return 0;
}

std::uint32_t ObjectDictionary::CheckWritable(std::uint16_t index, std::uint8_t sub) const {
  const Entry* e = nullptr;
  if (std::uint32_t code = Lookup(index, sub, &e)) return code;
  if (e->access == Access::kReadOnly) return hc::kSdoAbortReadOnly;
  return 0;
}

std::uint32_t ObjectDictionary::SdoWrite(std::uint16_t index, std::uint8_t sub,
                                         std::span<const std::uint8_t> value) {
  if (std::uint32_t code = CheckWritable(index, sub)) return code;
  Entry& e = At(index, sub);
  const int size = SizeOf(e.type);
  if (size != 0 && static_cast<std::size_t>(size) != value.size()) {
    return hc::kSdoAbortLengthMismatch;
  }
  if (e.write_hook) {
    if (std::uint32_t code = e.write_hook(value)) return code;
  }
  e.value.assign(value.begin(), value.end());
  if (e.written_hook) e.written_hook();
  return 0;
}

std::int64_t ObjectDictionary::Get(std::uint16_t index, std::uint8_t sub) const {
  const Entry& e = At(index, sub);
  if (e.type == ObjectType::kBytes) {
    throw std::invalid_argument("ObjectDictionary::Get " + Name(index, sub) +
                                ": a byte string, use GetString");
  }
  const std::uint64_t raw = hc::LoadLittleEndian(e.value.data(), e.value.size());
  return IsSigned(e.type) ? hc::SignExtend(raw, static_cast<int>(e.value.size() * 8))
                          : static_cast<std::int64_t>(raw);
}

void ObjectDictionary::Set(std::uint16_t index, std::uint8_t sub, std::int64_t value) {
  Entry& e = At(index, sub);
  if (e.type == ObjectType::kBytes) {
    throw std::invalid_argument("ObjectDictionary::Set " + Name(index, sub) +
                                ": a byte string, use SetBytes");
  }
  hc::StoreLittleEndian(static_cast<std::uint64_t>(value), e.value.data(), e.value.size());
}

std::string ObjectDictionary::GetString(std::uint16_t index, std::uint8_t sub) const {
  const Entry& e = At(index, sub);
  return {e.value.begin(), e.value.end()};
}

const std::vector<std::uint8_t>& ObjectDictionary::bytes(std::uint16_t index,
                                                         std::uint8_t sub) const {
  return At(index, sub).value;
}

void ObjectDictionary::SetBytes(std::uint16_t index, std::uint8_t sub,
                                std::span<const std::uint8_t> value) {
  Entry& e = At(index, sub);
  const int size = SizeOf(e.type);
  if (size != 0 && static_cast<std::size_t>(size) != value.size()) {
    throw std::invalid_argument("ObjectDictionary::SetBytes " + Name(index, sub) + ": " +
                                std::to_string(value.size()) + " bytes for a " +
                                std::to_string(size) + "-byte object");
  }
  e.value.assign(value.begin(), value.end());
}

void ObjectDictionary::SaveDefaults() {
  for (auto& [key, e] : entries_) e.power_on = e.value;
}

void ObjectDictionary::RestoreDefaults(std::uint16_t first, std::uint16_t last) {
  for (auto& [key, e] : entries_) {
    const std::uint32_t index = key >> 8;
    if (index >= first && index <= last) e.value = e.power_on;
  }
}

const ObjectDictionary::Entry& ObjectDictionary::At(std::uint16_t index, std::uint8_t sub) const {
  auto it = entries_.find(Key(index, sub));
  if (it == entries_.end()) {
    throw std::out_of_range("ObjectDictionary: no object " + Name(index, sub));
  }
  return it->second;
}

ObjectDictionary::Entry& ObjectDictionary::At(std::uint16_t index, std::uint8_t sub) {
  return const_cast<Entry&>(static_cast<const ObjectDictionary*>(this)->At(index, sub));
}

}  // namespace rig
