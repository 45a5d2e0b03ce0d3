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

canopen::PdoMapping MappingOf(const PdoConfig& pdo, std::uint32_t cob_id) {
  canopen::PdoMapping m;
  m.cob_id = cob_id;
  for (const PdoEntryConfig& e : pdo.entries) m.Add({e.index, e.sub, e.bits, e.is_signed});
  return m;
}

}  // namespace

void CanBackend::OnConfigure() {
  MakeNodes();
  OpenBuses();
  StartNodes();
  FirstCycle();
}

void CanBackend::MakeNodes() {
  const CanMap& map = options_.map;
  nodes_.clear();
  nodes_.resize(map.devices.size());
  for (std::size_t i = 0; i < map.devices.size(); ++i) {
    const CanDeviceConfig& d = map.devices[i];
    if (d.node_id == kMasterNodeId) {
      throw std::runtime_error(map.source + ": " + NodeName(d, map) + ": node id " +
                               std::to_string(kMasterNodeId) + " is the master's");
    }
    if (d.profile == nullptr) {
      throw std::runtime_error(map.source + ": " + NodeName(d, map) + ": no profile");
    }
    Node& n = nodes_[i];
    n.config = &d;
    n.bus = d.bus;
    BindPdos(n);
    // The profile's driver finds its objects in the image (they must be mapped in the direction
    // it needs them) and takes the joint's effort limit.
    const auto j = static_cast<std::size_t>(d.joint);
    const double max_torque_nm =
        d.joint >= 0 && j < options_.max_torque_nm.size() ? options_.max_torque_nm[j] : 1e9;
    n.device = d.profile->make({d, n.image, max_torque_nm, map.source + ": " + NodeName(d, map)});
  }
}

void CanBackend::BindPdos(Node& n) {
  const CanDeviceConfig& d = *n.config;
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
  for (BusRuntime& bus : buses_) {
    if (bus.bus->Send(canopen::MakeNmtCommand(canopen::NmtCommand::kResetCommunication,
                                              canopen::kBroadcastNodeId)) != can::SendStatus::kOk) {
      throw std::runtime_error(map.source + ": sending NMT reset communication failed");
    }
  }
  AwaitBootUps();
  for (Node& n : nodes_) ConfigureNode(n);
  for (BusRuntime& bus : buses_) {
    if (bus.bus->Send(canopen::MakeNmtCommand(canopen::NmtCommand::kStart,
                                              canopen::kBroadcastNodeId)) != can::SendStatus::kOk) {
      throw std::runtime_error(map.source + ": sending NMT start failed");
    }
  }
}

void CanBackend::AwaitBootUps() {
  const CanMap& map = options_.map;
  std::vector<bool> booted(nodes_.size(), false);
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
    canopen::SdoWriteValue<std::uint16_t>(bus, d.node_id, 0x1017, 0,
                                          static_cast<std::uint16_t>(map.node_heartbeat_ms), sdo);
    // 0x1016:1 consumer heartbeat time: the master's node id in bits 16-23, the time in ms.
    canopen::SdoWriteValue<std::uint32_t>(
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
    n.device->Configure({bus, d.node_id, sdo});
  } catch (const canopen::SdoError& e) {
    throw std::runtime_error(who + "start-up configuration failed: " + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(who + e.what());  // the profile's check of a read-back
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
