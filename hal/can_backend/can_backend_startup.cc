// CanBackend's start-up (Configure, Deactivate): blocking, off the tick; every error names the
// node, its bus and the object (can_backend.h has the sequence).

#include <time.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "hal/can_backend/can_backend.h"
#include "hal/can_backend/can_backend_internal.h"
#include "hal/canopen/cob_id.h"
#include "hal/canopen/nmt.h"
#include "hal/canopen/sdo_client.h"
#include "hal/devices/base_position_node.h"
#include "hal/devices/imu_node.h"

namespace hal {

using can_backend_internal::kIds;
using can_backend_internal::kKindEmcy;
using can_backend_internal::kKindHeartbeat;
using can_backend_internal::kKindSdo;

namespace {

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
  const std::int64_t deadline = clock_.NowUs() + map.enable_timeout_ms * 1000LL;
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
    if (clock_.NowUs() > deadline) {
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
  sdo.clock = &clock_;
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
  for (BusRuntime& bus : buses_) bus.heartbeats.Start(clock_.NowUs());
  // One torque-free cycle; every node must answer its SYNC with its TPDOs.
  const std::int64_t deadline = clock_.NowUs() + map.enable_timeout_ms * 1000LL;
  Cycle(clock_.NowUs(), nullptr);
  for (;;) {
    const std::int64_t now = clock_.NowUs();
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
  Cycle(clock_.NowUs(), nullptr);
  for (BusRuntime& bus : buses_) {
    bus.bus->Send(canopen::MakeNmtCommand(canopen::NmtCommand::kStop, canopen::kBroadcastNodeId));
  }
}

}  // namespace hal
