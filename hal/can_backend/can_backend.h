#pragma once
// CanBackend: hal::Backend over SocketCAN and CANopen (docs/can.md). It owns one Bus per map bus,
// a CANopen master per bus (SYNC producer, heartbeat producer and consumer) and, per node, the
// PDO bindings and the driver its profile makes (can_profile.h: CiA 402 drive, hydraulic joint,
// IMU, base position, each registered once in CanProfiles()).
//
// Configure() is the start-up (blocking, may throw, names the node and object on error):
//   1. open every bus (exact-id filters: the TPDO, EMCY, heartbeat and SDO-response ids);
//   2. NMT reset communication, then wait for every node's boot-up;
//   3. per node by SDO: heartbeat producer time (0x1017), consumer of the master's heartbeat
//      (0x1016:1), the PDO layout of the map (CiA 301 remapping sequence), then its profile's
//      configuration (CanDevice::Configure: a drive's mode of operation CST, the scaling objects
//      it reports, checked against the map);
//   4. NMT start, one SYNC, and every node's TPDOs within enable_timeout_ms.
// The tick (Read, Write, Idle) is noexcept and allocation-free:
//   Read   drains every bus, decodes TPDOs, EMCYs, heartbeats and error frames, checks each
//          node's PDO age (in SYNCs) and heartbeat, and has each node's driver decode its values
//          into the State in model order;
//   Write  has each driver run its master towards "enabled" and encode the torques, sends the
//          RPDOs, then the SYNC and (when due) the heartbeat on every bus;
//   Idle   the same with the drives held (402 switch-on-disabled with the brake, hydraulic HOLD)
//          and zero torque.
// A SYNC after the RPDOs means the nodes apply this tick's command at once and answer with
// their TPDOs, which the next Read takes: one period from measurement to actuation.

#include <poll.h>

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hal/backend.h"
#include "hal/can/bus.h"
#include "hal/can/error_frame.h"
#include "hal/can_backend/can_map.h"
#include "hal/can_backend/can_profile.h"
#include "hal/canopen/heartbeat.h"
#include "hal/canopen/pdo.h"
#include "hal/clock.h"

namespace hal {

/// The master's node id on every bus (its heartbeat is 0x77F). The map may not use it.
inline constexpr std::uint8_t kMasterNodeId = 127;

/// Opens the bus of `config` receiving only `accept_ids` (standard ids). The default opens a
/// SocketCanBus; tests give an in-memory bus.
using BusOpener = std::function<std::unique_ptr<can::Bus>(const CanBusConfig& config,
                                                          const std::vector<std::uint32_t>& ids)>;

struct CanBackendOptions {
  CanMap map;
  int num_joints = 0;
  std::vector<double> max_torque_nm;  ///< per model joint: commands saturate here [N m]
  std::vector<double> bus_loads;      ///< budgeted load of each bus (hal_status_t) [0..1]
  BusOpener open_bus;                 ///< empty: SocketCAN
  /// Called while Configure() waits (for the in-memory tests, which run the nodes in-process).
  std::function<void()> startup_idle;
  /// The heartbeat, start-up and fault-reset timers' time; nullptr: CLOCK_MONOTONIC. Outlives
  /// the backend. SocketCAN stamps frames with CLOCK_MONOTONIC: another clock only with buses
  /// that do not stamp (the in-memory bus).
  const Clock* clock = nullptr;
};

class CanBackend final : public Backend {
 public:
  explicit CanBackend(CanBackendOptions options);
  ~CanBackend() override;

  int num_joints() const override { return options_.num_joints; }
  FaultReport fault() const noexcept override { return fault_; }
  void ReadHealth(HealthReport* report) const noexcept override;
  std::vector<std::string> device_names() const override;
  std::vector<std::string> bus_names() const override;
  /// Asks every drive and hydraulic node in FAULT for a fault reset (the daemon's CLEAR_FAULT).
  void RequestFaultReset() noexcept override;

 protected:
  void OnConfigure() override;
  void OnActivate() override {}
  void OnDeactivate() override;
  IoStatus OnRead(TimeUs time_us, State* state) noexcept override;
  IoStatus OnWrite(TimeUs time_us, const Command& command) noexcept override;
  IoStatus OnIdle(TimeUs time_us) noexcept override;

 private:
  struct Pdo {
    canopen::PdoBinding binding;
    int number = 1;
  };
  // One node at run time.
  struct Node {
    const CanDeviceConfig* config = nullptr;
    int bus = 0;
    canopen::ProcessImage image;
    std::vector<Pdo> rpdos;
    std::vector<Pdo> tpdos;
    std::unique_ptr<CanDevice> device;  // its profile's driver, on `image`
    std::uint32_t tpdo_mask = 0;        // TPDOs received since the last SYNC
    std::int64_t sync_of_last_rx = 0;   // bus SYNC count when the node's TPDOs last arrived
    std::int64_t last_rx_us = 0;
    bool pdo_timed_out = false;
    bool lost_configuration = false;     // it reset after operational (kDeviceReset), latched
    std::uint16_t emcy_code = 0;         // last EMCY error code (0: none / reset)
    std::int64_t nmt_start_sent_us = 0;  // the last NMT start for it (fault reset window)
    DeviceReport report;
  };
  // One bus at run time.
  struct BusRuntime {
    std::unique_ptr<can::Bus> bus;
    can::BusState state = can::BusState::kErrorActive;
    canopen::HeartbeatConsumer heartbeats;
    std::unique_ptr<canopen::HeartbeatProducer> heartbeat;
    std::int64_t syncs = 0;  // SYNCs sent
    double load = 0.0;       // budgeted load at the control rate [0..1]
    // Standard id -> node index (into nodes_) and message kind; -1: not ours.
    std::vector<std::int16_t> node_of_id;
    std::vector<std::int8_t> kind_of_id;
    std::int64_t unknown_frames = 0;
  };

  // Start-up (can_backend_startup.cc).
  void MakeNodes();
  void BindPdos(Node& node);
  void OpenBuses();
  void StartNodes();
  void AwaitBootUps();
  void ConfigureNode(Node& node);
  void FirstCycle();
  // The tick (can_backend.cc).
  void Drain(BusRuntime& bus, std::int64_t now_us) noexcept;
  bool AllAnswered() const noexcept;
  void OnFrame(BusRuntime& bus, const can::Frame& frame, std::int64_t now_us) noexcept;
  void OnTpdo(BusRuntime& bus, Node& node, int pdo, const can::Frame& frame, std::int64_t now_us,
              bool* decoded) noexcept;
  void OnEmcy(Node& node, const can::Frame& frame, bool* decoded) noexcept;
  void OnHeartbeat(BusRuntime& bus, Node& node, const can::Frame& frame, std::int64_t now_us,
                   bool* decoded) noexcept;
  std::int64_t DrainWithinWindow(std::int64_t now_us) noexcept;
  bool CheckBuses(std::int64_t now_us) noexcept;
  bool ReadNode(int index, std::int64_t now_us, State* state) noexcept;
  void FaultResetWindow(std::int64_t now_us) noexcept;
  void SendRpdos(Node& node) noexcept;
  void SendSyncs(std::int64_t now_us) noexcept;
  IoStatus Cycle(TimeUs time_us, const Command* command) noexcept;
  void SetFault(FaultKind kind, int device, int bus, std::uint32_t code) noexcept;

  CanBackendOptions options_;
  const Clock& clock_;
  std::vector<BusRuntime> buses_;
  std::array<pollfd, kMaxHealthBuses> poll_fds_{};  // the buses that have a poll fd
  int num_poll_fds_ = 0;
  std::vector<Node> nodes_;
  FaultReport fault_{};
  // RequestFaultReset opens a window in which each cycle restarts pre-operational nodes and asks
  // faulted drives for a reset, until they are back [us, clock_; 0: closed].
  static constexpr std::int64_t kFaultResetWindowUs = 1000000;
  std::int64_t fault_reset_until_us_ = 0;
};

}  // namespace hal
