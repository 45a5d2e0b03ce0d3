#include "sim_backend/rig/canopen_slave.h"

#include <algorithm>
#include <stdexcept>

#include "hal/canopen/emcy.h"
#include "hal/canopen/little_endian.h"
#include "hal/canopen/sdo.h"

namespace rig {

namespace hc = hal::canopen;
using hal::can::Frame;
using hc::NmtState;

namespace {

constexpr std::uint8_t kErrorRegisterGeneric = 0x01;        // 0x1001 bit 0
constexpr std::uint8_t kErrorRegisterCommunication = 0x10;  // 0x1001 bit 4

}  // namespace

CanopenSlave::CanopenSlave(hal::can::Bus* bus, hc::NodeId node, CanopenSlaveOptions options)
    : bus_(bus), node_(node), options_(std::move(options)), sdo_(node, &od_) {
  if (bus == nullptr) throw std::invalid_argument("CanopenSlave: null bus");
  if (!hc::IsValidNodeId(node)) {
    throw std::invalid_argument("CanopenSlave: node id " + std::to_string(node) +
                                " is not in 1..127");
  }
  if (options_.mapping_entries < 1 || options_.mapping_entries > 64) {
    throw std::invalid_argument("CanopenSlave node " + std::to_string(node) +
                                ": mapping_entries must be 1..64");
  }
  AddCommunicationObjects();
}

void CanopenSlave::AddCommunicationObjects() {
  od_.Add(0x1000, 0, ObjectType::kU32, options_.device_type, Access::kReadOnly);
  od_.Add(0x1001, 0, ObjectType::kU8, 0, Access::kReadOnly, /*pdo_mappable=*/true);
  od_.AddString(0x1008, 0, options_.device_name, Access::kReadOnly);
  od_.Add(0x1014, 0, ObjectType::kU32, hc::EmcyCobId(node_));
  // 0x1016: one consumer entry (master node id << 16 | time [ms]); 0 = not monitored.
  od_.Add(0x1016, 0, ObjectType::kU8, 1, Access::kReadOnly);
  od_.Add(0x1016, 1, ObjectType::kU32, 0);
  od_.Add(0x1017, 0, ObjectType::kU16, options_.heartbeat_ms);
  od_.Add(0x1018, 0, ObjectType::kU8, 4, Access::kReadOnly);
  od_.Add(0x1018, 1, ObjectType::kU32, options_.vendor_id, Access::kReadOnly);
  od_.Add(0x1018, 2, ObjectType::kU32, options_.product_code, Access::kReadOnly);
  od_.Add(0x1018, 3, ObjectType::kU32, 0, Access::kReadOnly);
  od_.Add(0x1018, 4, ObjectType::kU32, node_, Access::kReadOnly);
  // PDOs start disabled (COB-ID bit 31): the master maps what it needs.
  for (int i = 0; i < 4; ++i) {
    AddPdoObjects(static_cast<std::uint16_t>(0x1400 + i), static_cast<std::uint16_t>(0x1600 + i),
                  hc::RpdoCobId(i + 1, node_) | hc::kPdoCobIdInvalid, 255);
    AddPdoObjects(static_cast<std::uint16_t>(0x1800 + i), static_cast<std::uint16_t>(0x1A00 + i),
                  hc::TpdoCobId(i + 1, node_) | hc::kPdoCobIdInvalid, 1);
  }
}

void CanopenSlave::AddPdoObjects(std::uint16_t comm, std::uint16_t map, std::uint32_t cob_id,
                                 std::uint8_t type) {
  od_.Add(comm, 0, ObjectType::kU8, 2, Access::kReadOnly);
  od_.Add(comm, 1, ObjectType::kU32, cob_id);
  od_.Add(comm, 2, ObjectType::kU8, type);
  od_.Add(map, 0, ObjectType::kU8, 0);
  // CiA 301 7.4.8.x: the entry count may change only while the PDO is disabled; writing it
  // validates the entries (exist, mappable, right width, fit the frame).
  od_.SetWriteHook(map, 0, [this, comm, map](std::span<const std::uint8_t> v) {
    return CheckMappingCount(comm, map, v[0]);
  });
  for (int k = 1; k <= options_.mapping_entries; ++k) {
    const auto sub = static_cast<std::uint8_t>(k);
    od_.Add(map, sub, ObjectType::kU32, 0);
    // Entries change only while sub 0 is 0 (step 2 of the remapping sequence).
    od_.SetWriteHook(map, sub, [this, map](std::span<const std::uint8_t>) -> std::uint32_t {
      return od_.Get(map, 0) == 0 ? 0 : hc::kSdoAbortDeviceState;
    });
  }
}

std::uint32_t CanopenSlave::CheckMappingCount(std::uint16_t comm, std::uint16_t map,
                                              std::uint8_t n) const {
  if ((od_.Get(comm, 1) & hc::kPdoCobIdInvalid) == 0) return hc::kSdoAbortDeviceState;
  if (n > options_.mapping_entries) return hc::kSdoAbortValueRange;
  const int max_bits = options_.fd ? 64 * 8 : 8 * 8;
  int bits = 0;
  for (int k = 1; k <= n; ++k) {
    const auto e = static_cast<std::uint32_t>(od_.Get(map, static_cast<std::uint8_t>(k)));
    const auto index = static_cast<std::uint16_t>(e >> 16);
    const auto sub = static_cast<std::uint8_t>(e >> 8);
    const int width = static_cast<int>(e & 0xFF);
    if (!od_.IsMappable(index, sub, width)) return hc::kSdoAbortCannotMap;
    bits += width;
  }
  if (bits > max_bits) return hc::kSdoAbortPdoLength;
  return 0;
}

void CanopenSlave::PowerOn(std::int64_t now_us) {
  if (!defaults_saved_) {
    od_.SaveDefaults();
    defaults_saved_ = true;
  } else {
    od_.RestoreDefaults();
  }
  powered_ = true;
  Boot(now_us);
}

void CanopenSlave::PowerOff() {
  powered_ = false;
  state_ = NmtState::kUnknown;
  sdo_.Reset();
}

void CanopenSlave::Boot(std::int64_t now_us) {
  sdo_.Reset();
  for (Pdo& p : rpdos_) p = Pdo{};
  for (Pdo& p : tpdos_) p = Pdo{};
  master_active_ = false;
  master_lost_ = false;
  state_ = NmtState::kBootUp;
  Send(hc::MakeHeartbeat(node_, NmtState::kBootUp));
  last_heartbeat_us_ = now_us;
  SetState(NmtState::kPreOperational);
}

void CanopenSlave::SetState(NmtState state) {
  if (state == state_) return;
  state_ = state;
  if (on_state_) on_state_(state);
}

void CanopenSlave::Send(const Frame& frame) {
  if (bus_->Send(frame) != hal::can::SendStatus::kOk) ++counters_.send_failures;
}

bool CanopenSlave::Process(const Frame& frame, std::int64_t now_us) {
  if (!powered_) return false;
  if (frame.error || frame.extended) {
    ++counters_.ignored;
    return false;
  }
  const bool sdo_ok = state_ == NmtState::kPreOperational || state_ == NmtState::kOperational;
  const bool operational = state_ == NmtState::kOperational;

  // RPDOs first: their COB-IDs may be anything the master configured.
  for (Pdo& p : rpdos_) {
    if (p.valid && frame.id == p.cob_id) {
      if (!operational) {
        ++counters_.ignored;
        return true;
      }
      HandleRpdo(p, frame);
      return true;
    }
  }

  const hc::CobIdInfo info = hc::ClassifyCobId(frame.id);
  switch (info.function) {
    case hc::CobFunction::kNmt: {
      hc::NmtCommandMessage msg;
      if (!hc::DecodeNmtCommand(frame, &msg)) {
        ++counters_.malformed;
        return false;
      }
      if (msg.node != 0 && msg.node != node_) {
        ++counters_.ignored;
        return false;
      }
      HandleNmt(frame, now_us);
      return true;
    }
    case hc::CobFunction::kSync:
      if (!hc::IsSync(frame)) {
        ++counters_.malformed;
        return false;
      }
      if (!operational) {
        ++counters_.ignored;
        return false;
      }
      HandleSync(now_us);
      return true;
    case hc::CobFunction::kSdoRequest:
      if (info.node != node_) break;
      if (frame.rtr || frame.len != hc::kSdoLength) {
        ++counters_.malformed;
        return true;
      }
      if (!sdo_ok) {
        ++counters_.ignored;
        return true;
      }
      if (auto response = sdo_.Handle(frame)) Send(*response);
      return true;
    case hc::CobFunction::kHeartbeat: {
      const auto consumer = static_cast<std::uint32_t>(od_.Get(0x1016, 1));
      const auto master = static_cast<hc::NodeId>((consumer >> 16) & 0xFF);
      if (master == 0 || info.node != master) break;
      hc::HeartbeatMessage hb;
      if (!hc::DecodeHeartbeat(frame, &hb)) {
        ++counters_.malformed;
        return true;
      }
      master_active_ = true;
      master_lost_ = false;
      master_last_us_ = now_us;
      return true;
    }
    default:
      break;
  }
  ++counters_.ignored;
  return false;
}

void CanopenSlave::HandleNmt(const Frame& frame, std::int64_t now_us) {
  ++counters_.nmt_commands;
  switch (static_cast<hc::NmtCommand>(frame.data[0])) {
    case hc::NmtCommand::kStart:
      BuildPdos();
      SetState(NmtState::kOperational);
      break;
    case hc::NmtCommand::kStop:
      SetState(NmtState::kStopped);
      break;
    case hc::NmtCommand::kEnterPreOperational:
      SetState(NmtState::kPreOperational);
      break;
    case hc::NmtCommand::kResetNode:
      od_.RestoreDefaults();
      if (on_reset_) on_reset_(true);
      Boot(now_us);
      break;
    case hc::NmtCommand::kResetCommunication:
      od_.RestoreDefaults(0x1000, 0x1FFF);  // the communication profile area
      if (on_reset_) on_reset_(false);
      Boot(now_us);
      break;
  }
}

void CanopenSlave::BuildPdos() {
  for (int i = 0; i < 4; ++i) {
    rpdos_[i] =
        BuildPdo(static_cast<std::uint16_t>(0x1400 + i), static_cast<std::uint16_t>(0x1600 + i));
    tpdos_[i] =
        BuildPdo(static_cast<std::uint16_t>(0x1800 + i), static_cast<std::uint16_t>(0x1A00 + i));
  }
}

CanopenSlave::Pdo CanopenSlave::BuildPdo(std::uint16_t comm, std::uint16_t map) {
  Pdo p;
  const auto cob = static_cast<std::uint32_t>(od_.Get(comm, 1));
  const auto n = static_cast<int>(od_.Get(map, 0));
  if ((cob & hc::kPdoCobIdInvalid) != 0 || n == 0) return p;
  p.cob_id = cob & hal::can::kStandardIdMask;
  p.type = static_cast<std::uint8_t>(od_.Get(comm, 2));
  for (int k = 1; k <= n; ++k) {
    const auto e = static_cast<std::uint32_t>(od_.Get(map, static_cast<std::uint8_t>(k)));
    Field f;
    f.index = static_cast<std::uint16_t>(e >> 16);
    f.sub = static_cast<std::uint8_t>(e >> 8);
    const int bits = static_cast<int>(e & 0xFF);
    if (!od_.IsMappable(f.index, f.sub, bits)) {
      ++counters_.pdo_config_errors;  // the device's objects changed since the mapping
      return Pdo{};
    }
    f.bytes = static_cast<std::uint8_t>(bits / 8);
    p.bytes += f.bytes;
    p.fields.push_back(f);
  }
  if (p.bytes > (options_.fd ? hal::can::kMaxFdLength : hal::can::kMaxClassicLength)) {
    ++counters_.pdo_config_errors;
    return Pdo{};
  }
  p.valid = true;
  return p;
}

void CanopenSlave::HandleRpdo(Pdo& pdo, const Frame& frame) {
  const std::uint8_t expected = hal::can::FdLengthFor(static_cast<std::uint8_t>(pdo.bytes));
  if (frame.rtr || frame.len != expected) {
    // CiA 301: a PDO of the wrong length is not processed; EMCY 0x8210 tells the master.
    ++counters_.rpdo_rejected;
    SendEmcy(hc::kEmcyPdoLengthError, kErrorRegisterGeneric | kErrorRegisterCommunication);
    return;
  }
  std::size_t offset = 0;
  for (const Field& f : pdo.fields) {
    od_.SetBytes(f.index, f.sub, std::span<const std::uint8_t>(&frame.data[offset], f.bytes));
    offset += f.bytes;
  }
  ++counters_.rpdos;
}

void CanopenSlave::HandleSync(std::int64_t now_us) {
  ++counters_.syncs;
  // The device first (it consumes the RPDO values and samples its TPDO objects), then the
  // synchronous TPDOs go out with what it wrote.
  if (on_sync_) on_sync_(now_us);
  for (Pdo& p : tpdos_) {
    if (!p.valid || p.type > 240) continue;
    // Type 0 (acyclic synchronous) is sent on every SYNC here: the rig has no "event".
    if (p.type == 0 || ++p.sync_count >= p.type) {
      p.sync_count = 0;
      SendTpdo(p);
    }
  }
}

void CanopenSlave::SendTpdo(const Pdo& pdo) {
  Frame f;
  f.id = pdo.cob_id;
  f.fd = pdo.bytes > hal::can::kMaxClassicLength;
  f.len = hal::can::FdLengthFor(static_cast<std::uint8_t>(pdo.bytes));
  std::size_t offset = 0;
  for (const Field& field : pdo.fields) {
    const std::vector<std::uint8_t>& b = od_.bytes(field.index, field.sub);
    std::copy(b.begin(), b.end(), f.data.begin() + offset);
    offset += field.bytes;
  }
  Send(f);
  ++counters_.tpdos;
}

bool CanopenSlave::TriggerTpdo(int pdo) {
  if (!powered_ || state_ != NmtState::kOperational || pdo < 1 || pdo > 4) return false;
  const Pdo& p = tpdos_[pdo - 1];
  if (!p.valid) return false;
  SendTpdo(p);
  return true;
}

void CanopenSlave::SendEmcy(std::uint16_t code, std::uint8_t error_register,
                            std::array<std::uint8_t, 5> manufacturer) {
  od_.Set(0x1001, 0, error_register);
  if (!powered_ || state_ == NmtState::kStopped) return;  // no EMCY in STOPPED (CiA 301)
  const auto cob = static_cast<std::uint32_t>(od_.Get(0x1014, 0));
  if ((cob & hc::kPdoCobIdInvalid) != 0) return;  // bit 31: EMCY disabled
  hc::EmcyMessage msg;
  msg.error_code = code;
  msg.error_register = error_register;
  msg.manufacturer = manufacturer;
  Frame f = hc::MakeEmcy(node_, msg);
  f.id = cob & hal::can::kStandardIdMask;
  Send(f);
  ++counters_.emcys;
}

void CanopenSlave::Tick(std::int64_t now_us) {
  if (!powered_) return;
  const std::int64_t period_us = od_.Get(0x1017, 0) * 1000;
  if (period_us > 0 && now_us - last_heartbeat_us_ >= period_us) {
    Send(hc::MakeHeartbeat(node_, state_));
    last_heartbeat_us_ = now_us;
  }
  const auto consumer = static_cast<std::uint32_t>(od_.Get(0x1016, 1));
  const std::int64_t timeout_us = static_cast<std::int64_t>(consumer & 0xFFFF) * 1000;
  const auto master = static_cast<hc::NodeId>((consumer >> 16) & 0xFF);
  if (master != 0 && timeout_us > 0 && master_active_ && !master_lost_ &&
      now_us - master_last_us_ > timeout_us) {
    master_lost_ = true;
    ++counters_.master_heartbeat_losses;
    SendEmcy(hc::kEmcyHeartbeatError, kErrorRegisterGeneric | kErrorRegisterCommunication);
    // 0x1029 sub 1 = 0 (the default): a communication error in OPERATIONAL -> PRE-OPERATIONAL.
    if (state_ == NmtState::kOperational) SetState(NmtState::kPreOperational);
    if (on_hb_lost_) on_hb_lost_();
  }
}

int CanopenSlaveSet::ProcessPending(hal::can::Bus& bus, std::int64_t now_us) {
  int n = 0;
  Frame f;
  while (bus.Receive(&f) == hal::can::ReceiveStatus::kFrame) {
    ++n;
    bool claimed = false;
    for (CanopenSlave* s : slaves_) claimed = s->Process(f, now_us) || claimed;
    if (!claimed) ++unclaimed_;
  }
  return n;
}

void CanopenSlaveSet::Tick(std::int64_t now_us) {
  for (CanopenSlave* s : slaves_) s->Tick(now_us);
}

}  // namespace rig
