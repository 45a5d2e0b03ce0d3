#include "hal/can_backend/can_backend.h"

#include <time.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "hal/can/socketcan_bus.h"
#include "hal/can_backend/can_backend_internal.h"
#include "hal/canopen/cob_id.h"
#include "hal/canopen/emcy.h"
#include "hal/canopen/nmt.h"

namespace hal {

using can_backend_internal::kIds;
using can_backend_internal::kKindEmcy;
using can_backend_internal::kKindHeartbeat;

CanBackend::CanBackend(CanBackendOptions options)
    : options_(std::move(options)),
      clock_(options_.clock != nullptr ? *options_.clock : SystemClock()) {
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

// ------------------------------------------------------------------------- the tick ----

void CanBackend::OnTpdo(BusRuntime& bus, Node& n, int pdo, const can::Frame& f, std::int64_t now_us,
                        bool* decoded) noexcept {
  *decoded = n.tpdos[static_cast<std::size_t>(pdo)].binding.Unpack(f, &n.image);
  if (!*decoded) return;
  n.tpdo_mask |= 1u << pdo;
  if (n.tpdo_mask == (1u << n.tpdos.size()) - 1) {
    n.sync_of_last_rx = bus.syncs;  // the node answered the latest SYNC in full
    n.tpdo_mask = 0;
  }
  n.last_rx_us = f.stamp_us != 0 ? f.stamp_us : now_us;
}

void CanBackend::OnEmcy(Node& n, const can::Frame& f, bool* decoded) noexcept {
  canopen::NodeId node = 0;
  canopen::EmcyMessage emcy;
  *decoded = canopen::DecodeEmcy(f, &node, &emcy);
  if (!*decoded) return;
  n.emcy_code = emcy.error_code;
  ++n.report.emcy_count;
  if (emcy.error_code != 0) n.report.error_code = emcy.error_code;
}

void CanBackend::OnHeartbeat(BusRuntime& bus, Node& n, const can::Frame& f, std::int64_t now_us,
                             bool* decoded) noexcept {
  can::Frame stamped = f;
  if (stamped.stamp_us == 0) stamped.stamp_us = now_us;  // a bus without receive stamps
  *decoded = bus.heartbeats.Observe(stamped);
  if (*decoded && (f.data[0] & 0x7F) == static_cast<std::uint8_t>(canopen::NmtState::kBootUp)) {
    // A boot-up after the start-up configured the node (power loss, watchdog, someone else's
    // NMT reset): it has its default PDO mapping (a drive its default mode). Started as it
    // is, it would read the RPDOs with another layout: it stays pre-operational (no NMT
    // start, not even in the fault-reset window) until the daemon's next start configures it.
    n.lost_configuration = true;
    ++n.report.resets;
  }
}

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
  bool decoded = true;
  if (kind >= 0 && kind < kKindEmcy) {
    OnTpdo(bus, n, kind, f, now_us, &decoded);
  } else if (kind == kKindEmcy) {
    OnEmcy(n, f, &decoded);
  } else if (kind == kKindHeartbeat) {
    OnHeartbeat(bus, n, f, now_us, &decoded);
  }
  // kKindSdo: a late SDO response after start-up; counted in rx_frames, nothing to do.
  if (!decoded) {
    // Dropped: the node's state stays as its last good frame left it, and a node whose PDOs
    // keep failing times out after pdo_timeout_periods. The daemon warns with the id.
    ++n.report.bad_frames;
    n.report.last_bad_frame_id = f.id;
    n.report.last_bad_frame_len = f.len;
  }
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
      case FaultKind::kDeviceReset:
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

bool CanBackend::AllAnswered() const noexcept {
  // Only the nodes that answered the SYNC before are waited for: a node already late (silent,
  // its bus off) costs the window once, not every tick.
  for (const Node& n : nodes_) {
    const std::int64_t syncs = buses_[static_cast<std::size_t>(n.bus)].syncs;
    if (n.sync_of_last_rx == syncs - 1) return false;
  }
  return true;
}

std::int64_t CanBackend::DrainWithinWindow(std::int64_t now_us) noexcept {
  const CanMap& map = options_.map;
  for (BusRuntime& bus : buses_) Drain(bus, now_us);
  // The synchronous window: wait (on the sockets, bounded) for the answers to the last SYNC
  // that are still out, so that a late node costs time, not a period of staleness.
  const std::int64_t deadline = now_us + map.tpdo_wait_us;
  while (map.tpdo_wait_us > 0 && num_poll_fds_ > 0 && !AllAnswered()) {
    const std::int64_t left = deadline - clock_.NowUs();
    if (left <= 0) break;
    const timespec timeout{0, static_cast<long>(left * 1000)};
    if (ppoll(poll_fds_.data(), static_cast<nfds_t>(num_poll_fds_), &timeout, nullptr) <= 0) {
      break;
    }
    now_us = clock_.NowUs();
    for (BusRuntime& bus : buses_) Drain(bus, now_us);
  }
  return now_us;
}

bool CanBackend::CheckBuses(std::int64_t now_us) noexcept {
  bool usable = true;
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    BusRuntime& bus = buses_[b];
    bus.heartbeats.Check(now_us);
    if (bus.state == can::BusState::kBusOff || bus.state == can::BusState::kStopped) {
      SetFault(FaultKind::kBusOff, -1, static_cast<int>(b), 0);
      usable = false;
    } else if (bus.state == can::BusState::kErrorPassive) {
      SetFault(FaultKind::kBusErrorPassive, -1, static_cast<int>(b), 0);
    }
  }
  return usable;
}

bool CanBackend::ReadNode(int i, std::int64_t now_us, State* state) noexcept {
  const CanMap& map = options_.map;
  Node& n = nodes_[static_cast<std::size_t>(i)];
  BusRuntime& bus = buses_[static_cast<std::size_t>(n.bus)];
  bool usable = true;
  // PDO age in SYNCs: the node's TPDOs answer each SYNC; more than pdo_timeout_periods SYNCs
  // without a complete answer is a timeout (time-free: a slow first tick is no timeout).
  const bool pdo_late = bus.syncs - n.sync_of_last_rx > map.pdo_timeout_periods;
  if (pdo_late && !n.pdo_timed_out) ++n.report.timeouts;
  n.pdo_timed_out = pdo_late;
  const canopen::NodeHeartbeat* hb = bus.heartbeats.Find(n.config->node_id);
  const bool silent = hb != nullptr && hb->timed_out;
  if (pdo_late || silent) {
    SetFault(FaultKind::kDeviceTimeout, i, n.bus, 0);
    usable = false;
  }
  if (n.lost_configuration) {
    SetFault(FaultKind::kDeviceReset, i, n.bus, 0);
    usable = false;
  }
  n.report.age_us = n.last_rx_us > 0 ? now_us - n.last_rx_us : 0;
  const CanDeviceReading r =
      n.device->Decode({bus.syncs, map.pdo_timeout_periods, n.emcy_code}, state);
  n.report.state = r.health;
  if (pdo_late || silent) n.report.state = DeviceHealth::kOffline;
  if (n.lost_configuration) n.report.state = DeviceHealth::kPreoperational;
  if (r.stale && !pdo_late && !silent) {
    SetFault(FaultKind::kSensorStale, i, n.bus, 0);
    usable = false;
  }
  if (r.fault) SetFault(FaultKind::kDeviceFault, i, n.bus, n.emcy_code);
  return usable;
}

IoStatus CanBackend::OnRead(TimeUs time_us, State* state) noexcept {
  fault_ = {};
  const std::int64_t now_us = DrainWithinWindow(clock_.NowUs());
  bool usable = CheckBuses(now_us);
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    usable = ReadNode(static_cast<int>(i), now_us, state) && usable;
  }
  state->stamp_us = time_us;
  state->wheel_contact_known = false;
  return usable ? IoStatus::kOk : IoStatus::kError;
}

void CanBackend::FaultResetWindow(std::int64_t now) noexcept {
  // A node whose master heartbeat timed out (a bus-off, a stall) fell back to pre-operational
  // (CiA 301 0x1029 default) and keeps its PDO mapping: NMT start it again (once per node
  // heartbeat period). A master in FAULT gets its reset edge once its status words flow again.
  for (Node& n : nodes_) {
    BusRuntime& bus = buses_[static_cast<std::size_t>(n.bus)];
    const canopen::NodeHeartbeat* hb = bus.heartbeats.Find(n.config->node_id);
    if (hb != nullptr && hb->state == canopen::NmtState::kPreOperational && !n.lost_configuration &&
        bus.state != can::BusState::kBusOff &&
        now - n.nmt_start_sent_us > options_.map.node_heartbeat_ms * 1000LL) {
      n.nmt_start_sent_us = now;
      bus.bus->Send(canopen::MakeNmtCommand(canopen::NmtCommand::kStart, n.config->node_id));
    }
    n.device->OnFaultResetWindow();
  }
}

void CanBackend::SendRpdos(Node& n) noexcept {
  BusRuntime& bus = buses_[static_cast<std::size_t>(n.bus)];
  if (bus.state == can::BusState::kBusOff) return;  // the controller sends nothing
  const bool brs = options_.map.buses[static_cast<std::size_t>(n.bus)].data_bitrate_bps > 0;
  for (Pdo& p : n.rpdos) {
    can::Frame f;
    p.binding.Pack(n.image, &f);
    f.fd = f.len > can::kMaxClassicLength || bus.bus->fd();
    f.brs = f.fd && brs;
    bus.bus->Send(f);  // a full queue is counted in the bus counters (tx_dropped)
  }
}

void CanBackend::SendSyncs(std::int64_t now) noexcept {
  for (BusRuntime& bus : buses_) {
    if (bus.state == can::BusState::kBusOff) continue;
    const can::SendStatus s = bus.bus->Send(canopen::MakeSync());
    ++bus.syncs;  // counted even if dropped: the nodes' answers are then missing, as they are
    if (s == can::SendStatus::kDown) bus.state = can::BusState::kStopped;
    if (const auto hb = bus.heartbeat->Due(now)) bus.bus->Send(*hb);
  }
}

IoStatus CanBackend::Cycle(TimeUs /*time_us*/, const Command* command) noexcept {
  const std::int64_t now = clock_.NowUs();
  if (now < fault_reset_until_us_) FaultResetWindow(now);
  for (Node& n : nodes_) {
    n.device->Encode(command);
    SendRpdos(n);
  }
  SendSyncs(now);
  return IoStatus::kOk;
}

IoStatus CanBackend::OnWrite(TimeUs time_us, const Command& command) noexcept {
  return Cycle(time_us, &command);
}

IoStatus CanBackend::OnIdle(TimeUs time_us) noexcept { return Cycle(time_us, nullptr); }

void CanBackend::RequestFaultReset() noexcept {
  fault_reset_until_us_ = clock_.NowUs() + kFaultResetWindowUs;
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
    r.rx_dropped = c.rx_overflow;
    r.bad_frames = c.rx_malformed + bus.unknown_frames;
    r.load = bus.load;
  }
}

}  // namespace hal
