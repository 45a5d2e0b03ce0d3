#include "hal/can_backend/can_backend.h"

#include <time.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "hal/can/socketcan_bus.h"
#include "hal/canopen/cob_id.h"
#include "hal/canopen/emcy.h"
#include "hal/canopen/nmt.h"
#include "hal/canopen/sdo_client.h"
#include "hal/devices/base_position_node.h"
#include "hal/devices/imu_node.h"

namespace hal {

namespace {

using canopen::ProcessImage;

// Message kinds of BusRuntime::kind_of_id (0..3: TPDO1..4 by position in Node::tpdos).
constexpr std::int8_t kKindEmcy = 10;
constexpr std::int8_t kKindHeartbeat = 11;
constexpr std::int8_t kKindSdo = 12;
constexpr std::size_t kIds = 2048;  // standard identifiers

std::int64_t MonotonicUs() noexcept {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1000000LL + t.tv_nsec / 1000;
}

void SleepUs(std::int64_t us) {
  const timespec t{0, static_cast<long>(us * 1000)};
  nanosleep(&t, nullptr);
}

std::string NodeName(const CanDeviceConfig& d, const CanMap& map) {
  return "node " + std::to_string(d.node_id) + " (" + d.name + ") on bus " +
         map.buses[static_cast<std::size_t>(d.bus)].name;
}

// The objects a profile's driver reads (TPDO) and writes (RPDO), in the order of Node::in / out.
std::span<const devices::ObjectRef> InObjects(CanProfile p) {
  switch (p) {
    case CanProfile::kCia402Drive:
      return devices::cia402::kTpdoObjects;
    case CanProfile::kHydraulicJoint:
      return devices::hydraulic::kTpdoObjects;
    case CanProfile::kImu:
      return devices::imu::kTpdoObjects;
    case CanProfile::kBasePosition:
      return devices::base_position::kTpdoObjects;
  }
  return {};
}

std::span<const devices::ObjectRef> OutObjects(CanProfile p) {
  switch (p) {
    case CanProfile::kCia402Drive:
      return devices::cia402::kRpdoObjects;
    case CanProfile::kHydraulicJoint:
      return devices::hydraulic::kRpdoObjects;
    case CanProfile::kImu:
      return devices::imu::kRpdoObjects;
    case CanProfile::kBasePosition:
      return devices::base_position::kRpdoObjects;
  }
  return {};
}

canopen::PdoMapping MappingOf(const PdoConfig& pdo, std::uint32_t cob_id) {
  canopen::PdoMapping m;
  m.cob_id = cob_id;
  for (const PdoEntryConfig& e : pdo.entries) m.Add({e.index, e.sub, e.bits, e.is_signed});
  return m;
}

bool IsJoint(CanProfile p) {
  return p == CanProfile::kCia402Drive || p == CanProfile::kHydraulicJoint;
}

}  // namespace

CanBackend::CanBackend(CanBackendOptions options) : options_(std::move(options)) {
  if (options_.map.devices.size() > static_cast<std::size_t>(kMaxHealthDevices) ||
      options_.map.buses.size() > static_cast<std::size_t>(kMaxHealthBuses)) {
    throw std::runtime_error(options_.map.source + ": the CAN map has more than " +
                             std::to_string(kMaxHealthDevices) + " nodes or " +
                             std::to_string(kMaxHealthBuses) + " buses");
  }
  if (!options_.open_bus) {
    options_.open_bus = [](const CanBusConfig& c, const std::vector<std::uint32_t>& ids) {
      can::SocketCanOptions o;
      o.interface = c.interface;
      o.accept_ids = ids;
      o.fd = c.fd;
      return std::unique_ptr<can::Bus>(new can::SocketCanBus(o));
    };
  }
}

CanBackend::~CanBackend() = default;

std::vector<std::string> CanBackend::device_names() const {
  std::vector<std::string> names;
  for (const CanDeviceConfig& d : options_.map.devices) names.push_back(d.name);
  return names;
}

std::vector<std::string> CanBackend::bus_names() const {
  std::vector<std::string> names;
  for (const CanBusConfig& b : options_.map.buses) names.push_back(b.name + ":" + b.interface);
  return names;
}

// ---------------------------------------------------------------- start-up (Configure) ----

void CanBackend::OnConfigure() {
  const CanMap& map = options_.map;
  nodes_.clear();
  nodes_.resize(map.devices.size());
  for (std::size_t i = 0; i < map.devices.size(); ++i) {
    const CanDeviceConfig& d = map.devices[i];
    if (d.node_id == kMasterNodeId) {
      throw std::runtime_error(map.source + ": " + NodeName(d, map) + ": node id " +
                               std::to_string(kMasterNodeId) + " is the master's");
    }
    Node& n = nodes_[i];
    n.config = &d;
    n.bus = d.bus;
    for (const PdoConfig& p : d.tpdos) {
      n.tpdos.push_back(
          {canopen::PdoBinding(MappingOf(p, canopen::TpdoCobId(p.number, d.node_id)), &n.image),
           p.number});
    }
    for (const PdoConfig& p : d.rpdos) {
      n.rpdos.push_back(
          {canopen::PdoBinding(MappingOf(p, canopen::RpdoCobId(p.number, d.node_id)), &n.image),
           p.number});
    }
    // The driver's objects must be mapped (in the direction it needs them).
    const auto resolve = [&](std::span<const devices::ObjectRef> objects, auto* slots,
                             const char* dir) {
      for (std::size_t k = 0; k < objects.size(); ++k) {
        const auto slot = n.image.Find(objects[k].index, objects[k].sub);
        if (!slot) {
          char obj[16];
          std::snprintf(obj, sizeof(obj), "0x%04X:%u", objects[k].index, objects[k].sub);
          throw std::runtime_error(map.source + ": " + NodeName(d, map) + ": profile " +
                                   ToString(d.profile) + " needs object " + obj + " in a " + dir +
                                   ", which the map's layout lacks");
        }
        (*slots)[k] = *slot;
      }
    };
    resolve(InObjects(d.profile), &n.in, "TPDO");
    resolve(OutObjects(d.profile), &n.out, "RPDO");
    if (IsJoint(d.profile)) {
      n.scaling.counts_per_rad = d.scaling.counts_per_rad;
      n.scaling.direction = d.scaling.direction < 0 ? -1 : 1;
      n.scaling.offset_rad = d.scaling.offset_rad;
      n.scaling.rated_torque_nm = d.scaling.rated_torque_nm;
      n.scaling.nm_per_lsb = d.scaling.torque_lsb_nm;
      const auto j = static_cast<std::size_t>(d.joint);
      n.scaling.max_torque_nm = j < options_.max_torque_nm.size() ? options_.max_torque_nm[j] : 1e9;
      if (!devices::IsValid(n.scaling)) {
        throw std::runtime_error(map.source + ": " + NodeName(d, map) + ": invalid scaling");
      }
    }
  }
  OpenBuses();
  StartNodes();
  FirstCycle();
}

void CanBackend::OpenBuses() {
  const CanMap& map = options_.map;
  buses_.clear();
  buses_.resize(map.buses.size());
  num_poll_fds_ = 0;
  for (std::size_t b = 0; b < map.buses.size(); ++b) {
    BusRuntime& bus = buses_[b];
    bus.node_of_id.assign(kIds, -1);
    bus.kind_of_id.assign(kIds, -1);
    std::vector<std::uint32_t> ids;
    const auto claim = [&](std::uint32_t id, std::size_t node, std::int8_t kind) {
      bus.node_of_id[id] = static_cast<std::int16_t>(node);
      bus.kind_of_id[id] = kind;
      ids.push_back(id);
    };
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      const Node& n = nodes_[i];
      if (n.bus != static_cast<int>(b)) continue;
      const std::uint8_t id = n.config->node_id;
      for (std::size_t k = 0; k < n.tpdos.size(); ++k) {
        claim(n.tpdos[k].binding.mapping().cob_id, i, static_cast<std::int8_t>(k));
      }
      claim(canopen::EmcyCobId(id), i, kKindEmcy);
      claim(canopen::HeartbeatCobId(id), i, kKindHeartbeat);
      claim(canopen::SdoResponseCobId(id), i, kKindSdo);
      bus.heartbeats.Add(id, map.heartbeat_timeout_ms * 1000LL);
    }
    bus.bus = options_.open_bus(map.buses[b], ids);
    if (bus.bus->poll_fd() >= 0) {
      poll_fds_[static_cast<std::size_t>(num_poll_fds_++)] = {bus.bus->poll_fd(), POLLIN, 0};
    }
    bus.load = b < options_.bus_loads.size() ? options_.bus_loads[b] : 0.0;
    bus.heartbeat = std::make_unique<canopen::HeartbeatProducer>(kMasterNodeId,
                                                                 map.master_heartbeat_ms * 1000LL);
  }
}

void CanBackend::StartNodes() {
  const CanMap& map = options_.map;
  // NMT reset communication on every bus: every node answers with its boot-up.
  std::vector<bool> booted(nodes_.size(), false);
  for (BusRuntime& bus : buses_) {
    if (bus.bus->Send(canopen::MakeNmtCommand(canopen::NmtCommand::kResetCommunication,
                                              canopen::kBroadcastNodeId)) != can::SendStatus::kOk) {
      throw std::runtime_error(map.source + ": sending NMT reset communication failed");
    }
  }
  const std::int64_t deadline = MonotonicUs() + map.enable_timeout_ms * 1000LL;
  std::size_t pending = nodes_.size();
  while (pending > 0) {
    for (BusRuntime& bus : buses_) {
      can::Frame f;
      while (bus.bus->Receive(&f) == can::ReceiveStatus::kFrame) {
        canopen::HeartbeatMessage hb;
        if (f.error || !canopen::DecodeHeartbeat(f, &hb) ||
            hb.state != canopen::NmtState::kBootUp) {
          continue;
        }
        const std::int16_t i = bus.node_of_id[f.id];
        if (i >= 0 && !booted[static_cast<std::size_t>(i)]) {
          booted[static_cast<std::size_t>(i)] = true;
          --pending;
        }
      }
    }
    if (pending == 0) break;
    if (MonotonicUs() > deadline) {
      std::string missing;
      for (std::size_t i = 0; i < nodes_.size(); ++i) {
        if (!booted[i]) missing += (missing.empty() ? "" : ", ") + NodeName(*nodes_[i].config, map);
      }
      throw std::runtime_error(map.source + ": no boot-up within " +
                               std::to_string(map.enable_timeout_ms) +
                               " ms after NMT reset communication from: " + missing);
    }
    if (options_.startup_idle) options_.startup_idle();
    SleepUs(200);
  }
  for (Node& n : nodes_) ConfigureNode(n);
  for (BusRuntime& bus : buses_) {
    if (bus.bus->Send(canopen::MakeNmtCommand(canopen::NmtCommand::kStart,
                                              canopen::kBroadcastNodeId)) != can::SendStatus::kOk) {
      throw std::runtime_error(map.source + ": sending NMT start failed");
    }
  }
}

void CanBackend::ConfigureNode(Node& n) {
  const CanMap& map = options_.map;
  const CanDeviceConfig& d = *n.config;
  can::Bus& bus = *buses_[static_cast<std::size_t>(n.bus)].bus;
  canopen::SdoOptions sdo;
  sdo.timeout_ms = map.sdo_timeout_ms;
  sdo.idle = options_.startup_idle;
  const std::string who = map.source + ": " + NodeName(d, map) + ": ";
  try {
    canopen::SdoWriteU16(bus, d.node_id, 0x1017, 0,
                         static_cast<std::uint16_t>(map.node_heartbeat_ms), sdo);
    // 0x1016:1 consumer heartbeat time: the master's node id in bits 16-23, the time in ms.
    canopen::SdoWriteU32(
        bus, d.node_id, 0x1016, 1,
        (std::uint32_t{kMasterNodeId} << 16) | static_cast<std::uint32_t>(map.heartbeat_timeout_ms),
        sdo);
    for (const Pdo& p : n.rpdos) {
      const auto writes = canopen::PdoConfigurationWrites(p.binding.mapping(), p.number,
                                                          canopen::PdoDirection::kRpdo);
      canopen::SdoWriteAll(bus, d.node_id, writes, sdo);
    }
    for (const Pdo& p : n.tpdos) {
      const auto writes = canopen::PdoConfigurationWrites(p.binding.mapping(), p.number,
                                                          canopen::PdoDirection::kTpdo);
      canopen::SdoWriteAll(bus, d.node_id, writes, sdo);
    }
    if (d.profile == CanProfile::kCia402Drive) {
      canopen::SdoWriteI8(bus, d.node_id, devices::cia402::kModesOfOperation, 0,
                          devices::cia402::kModeCst, sdo);
      const std::int8_t mode =
          canopen::SdoReadI8(bus, d.node_id, devices::cia402::kModesOfOperationDisplay, 0, sdo);
      if (mode != devices::cia402::kModeCst) {
        throw std::runtime_error(who + "mode of operation display 0x6061 is " +
                                 std::to_string(mode) + " after writing 10 (CST) to 0x6060");
      }
      const double rated_nm =
          canopen::SdoReadU32(bus, d.node_id, devices::cia402::kRatedTorque, 0, sdo) * 1e-3;
      if (std::abs(rated_nm - d.scaling.rated_torque_nm) > 1e-3 * d.scaling.rated_torque_nm) {
        throw std::runtime_error(who + "the drive's rated torque 0x6076 is " +
                                 std::to_string(rated_nm) + " N m, the map says " +
                                 std::to_string(d.scaling.rated_torque_nm));
      }
    } else if (d.profile == CanProfile::kHydraulicJoint) {
      const double lsb_nm =
          canopen::SdoReadU16(bus, d.node_id, devices::hydraulic::kTorqueLsb, 0, sdo) * 1e-3;
      if (std::abs(lsb_nm - d.scaling.torque_lsb_nm) > 1e-6) {
        throw std::runtime_error(who + "the node's torque LSB 0x2111 is " + std::to_string(lsb_nm) +
                                 " N m, the map says " + std::to_string(d.scaling.torque_lsb_nm));
      }
    }
  } catch (const canopen::SdoError& e) {
    throw std::runtime_error(who + "start-up configuration failed: " + e.what());
  }
}

void CanBackend::FirstCycle() {
  const CanMap& map = options_.map;
  for (BusRuntime& bus : buses_) bus.heartbeats.Start(MonotonicUs());
  // One torque-free cycle; every node must answer its SYNC with its TPDOs.
  const std::int64_t deadline = MonotonicUs() + map.enable_timeout_ms * 1000LL;
  Cycle(MonotonicUs(), nullptr);
  for (;;) {
    const std::int64_t now = MonotonicUs();
    bool all = true;
    for (BusRuntime& bus : buses_) Drain(bus, now);
    for (const Node& n : nodes_) {
      all = all && n.sync_of_last_rx == buses_[static_cast<std::size_t>(n.bus)].syncs;
    }
    if (all) break;
    if (now > deadline) {
      std::string missing;
      for (const Node& n : nodes_) {
        if (n.sync_of_last_rx != buses_[static_cast<std::size_t>(n.bus)].syncs) {
          missing += (missing.empty() ? "" : ", ") + NodeName(*n.config, map);
        }
      }
      throw std::runtime_error(map.source + ": no TPDO after NMT start and SYNC within " +
                               std::to_string(map.enable_timeout_ms) + " ms from: " + missing);
    }
    if (options_.startup_idle) options_.startup_idle();
    SleepUs(200);
  }
}

void CanBackend::OnDeactivate() {
  // Torque-free, drives disabled, then the nodes stopped (no PDOs). When the daemon's heartbeat
  // then stops, the drives fault by their heartbeat consumer: they are torque-free already.
  Cycle(MonotonicUs(), nullptr);
  for (BusRuntime& bus : buses_) {
    bus.bus->Send(canopen::MakeNmtCommand(canopen::NmtCommand::kStop, canopen::kBroadcastNodeId));
  }
}

// ------------------------------------------------------------------------- the tick ----

void CanBackend::OnFrame(BusRuntime& bus, const can::Frame& f, std::int64_t now_us) noexcept {
  if (f.error) {
    can::ErrorFrameInfo info;
    if (can::DecodeErrorFrame(f, &info)) bus.state = can::NextBusState(bus.state, info);
    return;
  }
  if (f.extended || f.rtr || f.id >= kIds || bus.node_of_id[f.id] < 0) {
    ++bus.unknown_frames;
    return;
  }
  Node& n = nodes_[static_cast<std::size_t>(bus.node_of_id[f.id])];
  const std::int8_t kind = bus.kind_of_id[f.id];
  ++n.report.rx_frames;
  if (kind >= 0 && kind < kKindEmcy) {
    Pdo& p = n.tpdos[static_cast<std::size_t>(kind)];
    if (p.binding.Unpack(f, &n.image)) {
      n.tpdo_mask |= 1u << kind;
      if (n.tpdo_mask == (1u << n.tpdos.size()) - 1) {
        n.sync_of_last_rx = bus.syncs;  // the node answered the latest SYNC in full
        n.tpdo_mask = 0;
      }
      n.last_rx_us = f.stamp_us != 0 ? f.stamp_us : now_us;
    }
  } else if (kind == kKindEmcy) {
    canopen::NodeId node = 0;
    canopen::EmcyMessage emcy;
    if (canopen::DecodeEmcy(f, &node, &emcy)) {
      n.emcy_code = emcy.error_code;
      ++n.report.emcy_count;
      if (emcy.error_code != 0) n.report.error_code = emcy.error_code;
    }
  } else if (kind == kKindHeartbeat) {
    if (f.stamp_us != 0) {
      bus.heartbeats.Observe(f);
    } else {
      can::Frame stamped = f;  // a bus without receive stamps (the in-memory bus): now
      stamped.stamp_us = now_us;
      bus.heartbeats.Observe(stamped);
    }
  }
  // kKindSdo: a late SDO response after start-up; counted in rx_frames, nothing to do.
}

void CanBackend::Drain(BusRuntime& bus, std::int64_t now_us) noexcept {
  can::Frame f;
  for (;;) {
    const can::ReceiveStatus s = bus.bus->Receive(&f);
    if (s == can::ReceiveStatus::kEmpty) return;
    if (s == can::ReceiveStatus::kError) {
      bus.state = can::BusState::kStopped;  // the interface went away
      return;
    }
    OnFrame(bus, f, now_us);
  }
}

void CanBackend::SetFault(FaultKind kind, int device, int bus, std::uint32_t code) noexcept {
  // The first fault by precedence: bus-off, device fault, timeout, error-passive.
  const auto rank = [](FaultKind k) {
    switch (k) {
      case FaultKind::kBusOff:
        return 4;
      case FaultKind::kDeviceFault:
        return 3;
      case FaultKind::kDeviceTimeout:
      case FaultKind::kSensorStale:
        return 2;
      case FaultKind::kBusErrorPassive:
        return 1;
      case FaultKind::kNone:
        return 0;
    }
    return 0;
  };
  if (rank(kind) <= rank(fault_.kind)) return;
  fault_ = {kind, static_cast<std::int16_t>(device), static_cast<std::int16_t>(bus), code};
}

bool CanBackend::SensorStale(Node& n, const BusRuntime& bus, std::uint8_t sequence) noexcept {
  // A sensor node counts its samples; the same count for more than pdo_timeout_periods SYNCs
  // means it repeats an old sample (a stuck sensor), however fresh its PDOs are.
  if (sequence != n.sequence) {
    n.sequence = sequence;
    n.sync_of_new_sample = bus.syncs;
  }
  return bus.syncs - n.sync_of_new_sample > options_.map.pdo_timeout_periods;
}

bool CanBackend::AllAnswered() const noexcept {
  // Only the nodes that answered the SYNC before are waited for: a node already late (silent,
  // its bus off) costs the window once, not every tick.
  for (const Node& n : nodes_) {
    const std::int64_t syncs = buses_[static_cast<std::size_t>(n.bus)].syncs;
    if (n.sync_of_last_rx == syncs - 1) return false;
  }
  return true;
}

IoStatus CanBackend::OnRead(TimeUs time_us, State* state) noexcept {
  const CanMap& map = options_.map;
  now_us_ = MonotonicUs();
  fault_ = {};
  bool usable = true;
  for (BusRuntime& bus : buses_) Drain(bus, now_us_);
  // The synchronous window: wait (on the sockets, bounded) for the answers to the last SYNC
  // that are still out, so that a late node costs time, not a period of staleness.
  const std::int64_t deadline = now_us_ + map.tpdo_wait_us;
  while (map.tpdo_wait_us > 0 && num_poll_fds_ > 0 && !AllAnswered()) {
    const std::int64_t left = deadline - MonotonicUs();
    if (left <= 0) break;
    const timespec timeout{0, static_cast<long>(left * 1000)};
    if (ppoll(poll_fds_.data(), static_cast<nfds_t>(num_poll_fds_), &timeout, nullptr) <= 0) {
      break;
    }
    now_us_ = MonotonicUs();
    for (BusRuntime& bus : buses_) Drain(bus, now_us_);
  }
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    BusRuntime& bus = buses_[b];
    bus.heartbeats.Check(now_us_);
    if (bus.state == can::BusState::kBusOff || bus.state == can::BusState::kStopped) {
      SetFault(FaultKind::kBusOff, -1, static_cast<int>(b), 0);
      usable = false;
    } else if (bus.state == can::BusState::kErrorPassive) {
      SetFault(FaultKind::kBusErrorPassive, -1, static_cast<int>(b), 0);
    }
  }
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    Node& n = nodes_[i];
    const CanDeviceConfig& d = *n.config;
    BusRuntime& bus = buses_[static_cast<std::size_t>(n.bus)];
    const ProcessImage& im = n.image;
    // PDO age in SYNCs: the node's TPDOs answer each SYNC; more than pdo_timeout_periods SYNCs
    // without a complete answer is a timeout (time-free: a slow first tick is no timeout).
    const bool pdo_late = bus.syncs - n.sync_of_last_rx > map.pdo_timeout_periods;
    if (pdo_late && !n.pdo_timed_out) ++n.report.timeouts;
    n.pdo_timed_out = pdo_late;
    const canopen::NodeHeartbeat* hb = bus.heartbeats.Find(d.node_id);
    const bool silent = hb != nullptr && hb->timed_out;
    if (pdo_late || silent) {
      SetFault(FaultKind::kDeviceTimeout, static_cast<int>(i), n.bus, 0);
      usable = false;
    }
    n.report.age_us = n.last_rx_us > 0 ? now_us_ - n.last_rx_us : 0;
    bool in_fault = false;
    bool stale = false;
    switch (d.profile) {
      case CanProfile::kCia402Drive: {
        const auto j = static_cast<Eigen::Index>(d.joint);
        state->joint_position(j) =
            devices::PositionFromCounts(n.scaling, static_cast<std::int32_t>(im.value(n.in[1])));
        // n.in follows cia402::kTpdoObjects: statusword, position, velocity, torque.
        state->joint_velocity(j) =
            devices::VelocityFromCounts(n.scaling, static_cast<std::int32_t>(im.value(n.in[2])));
        state->joint_torque(j) =
            devices::TorqueFromPermille(n.scaling, static_cast<std::int16_t>(im.value(n.in[3])));
        const devices::Cia402State s =
            devices::DecodeStatusword(static_cast<std::uint16_t>(im.value(n.in[0])));
        in_fault =
            s == devices::Cia402State::kFault || s == devices::Cia402State::kFaultReactionActive;
        n.report.state = in_fault                                       ? DeviceHealth::kFault
                         : s == devices::Cia402State::kOperationEnabled ? DeviceHealth::kEnabled
                                                                        : DeviceHealth::kDisabled;
        break;
      }
      case CanProfile::kHydraulicJoint: {
        const auto j = static_cast<Eigen::Index>(d.joint);
        state->joint_position(j) =
            devices::PositionFromCounts(n.scaling, static_cast<std::int32_t>(im.value(n.in[1])));
        // n.in follows hydraulic::kTpdoObjects: status, position, torque, velocity, pA, pB.
        state->joint_torque(j) =
            devices::TorqueFromInt16(n.scaling, static_cast<std::int16_t>(im.value(n.in[2])));
        state->joint_velocity(j) =
            devices::VelocityFromCounts(n.scaling, static_cast<std::int32_t>(im.value(n.in[3])));
        const devices::HydraulicState s =
            devices::DecodeHydraulicStatus(static_cast<std::uint16_t>(im.value(n.in[0])));
        in_fault = s == devices::HydraulicState::kFault;
        n.report.state = in_fault                                ? DeviceHealth::kFault
                         : s == devices::HydraulicState::kActive ? DeviceHealth::kEnabled
                                                                 : DeviceHealth::kDisabled;
        break;
      }
      case CanProfile::kImu: {
        devices::ImuObjects o;
        for (int k = 0; k < 4; ++k) o.q_WB_wxyz[k] = static_cast<std::int16_t>(im.value(n.in[k]));
        for (int k = 0; k < 3; ++k) o.w_WB_B[k] = static_cast<std::int16_t>(im.value(n.in[4 + k]));
        o.status = static_cast<std::uint16_t>(im.value(n.in[7]));
        const devices::ImuSample s = devices::DecodeImu(o);
        state->imu_orientation_WB =
            Eigen::Quaterniond(s.q_WB_wxyz[0], s.q_WB_wxyz[1], s.q_WB_wxyz[2], s.q_WB_wxyz[3]);
        state->imu_angular_velocity_B = {s.w_WB_B[0], s.w_WB_B[1], s.w_WB_B[2]};
        in_fault = (s.status.flags & devices::kSensorValid) == 0 ||
                   (s.status.flags & devices::kSensorError) != 0 || n.emcy_code != 0;
        n.report.state = in_fault ? DeviceHealth::kFault : DeviceHealth::kEnabled;
        stale = SensorStale(n, bus, s.status.sequence);
        break;
      }
      case CanProfile::kBasePosition: {
        devices::BasePositionObjects o;
        for (int k = 0; k < 3; ++k) o.p_WBo_W[k] = static_cast<std::int32_t>(im.value(n.in[k]));
        for (int k = 0; k < 3; ++k) {
          o.v_WBo_W[k] = static_cast<std::int16_t>(im.value(n.in[3 + k]));
        }
        o.status = static_cast<std::uint16_t>(im.value(n.in[6]));
        const devices::BasePositionSample s = devices::DecodeBasePosition(o);
        state->base_position_W = {s.p_WBo_W[0], s.p_WBo_W[1], s.p_WBo_W[2]};
        state->base_velocity_W = {s.v_WBo_W[0], s.v_WBo_W[1], s.v_WBo_W[2]};
        in_fault = (s.status.flags & devices::kSensorValid) == 0 ||
                   (s.status.flags & devices::kSensorError) != 0 || n.emcy_code != 0;
        n.report.state = in_fault ? DeviceHealth::kFault : DeviceHealth::kEnabled;
        stale = SensorStale(n, bus, s.status.sequence);
        break;
      }
    }
    if (pdo_late || silent) n.report.state = DeviceHealth::kOffline;
    if (stale && !pdo_late && !silent) {
      SetFault(FaultKind::kSensorStale, static_cast<int>(i), n.bus, 0);
      usable = false;
    }
    if (in_fault) SetFault(FaultKind::kDeviceFault, static_cast<int>(i), n.bus, n.emcy_code);
  }
  state->stamp_us = time_us;
  state->wheel_contact_known = false;
  return usable ? IoStatus::kOk : IoStatus::kError;
}

IoStatus CanBackend::Cycle(TimeUs /*time_us*/, const Command* command) noexcept {
  const std::int64_t now = MonotonicUs();
  if (now < fault_reset_until_us_) {
    // A node whose master heartbeat timed out (a bus-off, a stall) fell back to
    // pre-operational (CiA 301 0x1029 default) and keeps its PDO mapping: NMT start it again
    // (once per node heartbeat period). A drive in FAULT gets its reset edge once its statuswords
    // flow again.
    for (Node& n : nodes_) {
      BusRuntime& bus = buses_[static_cast<std::size_t>(n.bus)];
      const canopen::NodeHeartbeat* hb = bus.heartbeats.Find(n.config->node_id);
      if (hb != nullptr && hb->state == canopen::NmtState::kPreOperational &&
          bus.state != can::BusState::kBusOff &&
          now - n.nmt_start_sent_us > options_.map.node_heartbeat_ms * 1000LL) {
        n.nmt_start_sent_us = now;
        bus.bus->Send(canopen::MakeNmtCommand(canopen::NmtCommand::kStart, n.config->node_id));
      }
      if (n.drive.in_fault() && !n.drive.fault_reset_pending()) n.drive.RequestFaultReset();
      if (n.hydraulic.in_fault() && !n.hydraulic.fault_reset_pending()) {
        n.hydraulic.RequestFaultReset();
      }
    }
  }
  for (Node& n : nodes_) {
    BusRuntime& bus = buses_[static_cast<std::size_t>(n.bus)];
    const CanDeviceConfig& d = *n.config;
    // Sensor nodes have no joint (joint -1) and no command.
    const double tau = command != nullptr && d.joint >= 0
                           ? command->joint_torque(static_cast<Eigen::Index>(d.joint))
                           : 0.0;
    const auto status = static_cast<std::uint16_t>(n.image.value(n.in[0]));
    if (d.profile == CanProfile::kCia402Drive) {
      n.drive.set_goal(command != nullptr ? devices::Cia402Goal::kEnabled
                                          : devices::Cia402Goal::kDisabled);
      n.image.set_value(n.out[0], n.drive.Update(status));
      n.image.set_value(n.out[1],
                        n.drive.TargetTorque(devices::PermilleFromTorque(n.scaling, tau)));
    } else if (d.profile == CanProfile::kHydraulicJoint) {
      n.hydraulic.set_goal(command != nullptr ? devices::HydraulicGoal::kActive
                                              : devices::HydraulicGoal::kHold);
      n.image.set_value(n.out[0], n.hydraulic.Update(status));
      n.image.set_value(n.out[1],
                        n.hydraulic.SetpointToSend(devices::Int16FromTorque(n.scaling, tau)));
    }
    if (bus.state == can::BusState::kBusOff) continue;  // the controller sends nothing
    for (Pdo& p : n.rpdos) {
      can::Frame f;
      p.binding.Pack(n.image, &f);
      f.fd = f.len > can::kMaxClassicLength || bus.bus->fd();
      f.brs = f.fd && options_.map.buses[static_cast<std::size_t>(n.bus)].data_bitrate_bps > 0;
      bus.bus->Send(f);  // a full queue is counted in the bus counters (tx_dropped)
    }
  }
  for (BusRuntime& bus : buses_) {
    if (bus.state == can::BusState::kBusOff) continue;
    const can::SendStatus s = bus.bus->Send(canopen::MakeSync());
    ++bus.syncs;  // counted even if dropped: the nodes' answers are then missing, as they are
    if (s == can::SendStatus::kDown) bus.state = can::BusState::kStopped;
    if (const auto hb = bus.heartbeat->Due(now)) bus.bus->Send(*hb);
  }
  return IoStatus::kOk;
}

IoStatus CanBackend::OnWrite(TimeUs time_us, const Command& command) noexcept {
  return Cycle(time_us, &command);
}

IoStatus CanBackend::OnIdle(TimeUs time_us) noexcept { return Cycle(time_us, nullptr); }

void CanBackend::RequestFaultReset() noexcept {
  fault_reset_until_us_ = MonotonicUs() + kFaultResetWindowUs;
  for (Node& n : nodes_) {
    n.emcy_code = 0;  // a sensor's EMCY is acknowledged; a persisting error sends another
  }
}

void CanBackend::ReadHealth(HealthReport* report) const noexcept {
  report->num_devices = static_cast<std::int32_t>(nodes_.size());
  for (std::size_t i = 0; i < nodes_.size(); ++i) report->devices[i] = nodes_[i].report;
  report->num_buses = static_cast<std::int32_t>(buses_.size());
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    const BusRuntime& bus = buses_[b];
    const can::BusCounters& c = bus.bus->counters();
    BusReport& r = report->buses[b];
    r.state = static_cast<std::int8_t>(bus.state);
    r.rx_frames = c.rx_frames;
    r.tx_frames = c.tx_frames;
    r.error_frames = c.error_frames;
    r.tx_dropped = c.tx_dropped;
    r.load = bus.load;
  }
}

}  // namespace hal
