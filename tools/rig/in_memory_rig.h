#pragma once
// The CAN backend and wbcd-rig's engine in one process, joined by in-memory buses (one
// MemoryBusNetwork per bus of config/can/towrisir.yaml): the whole CAN stack, start-up to
// faults, without a kernel. The VM test (test/vcan_vm) runs the same two over real vcan.
// The CAN backend's tests and its benchmark (tools/bench/can_backend_bench.cc) share it; it
// joins the configuration loaders, the scenario's standing start and the rig, which only a tool
// may (docs/architecture.md, "Layers").
//
// Both run on one manual clock that a cycle advances by one control period: the backend's
// heartbeat and start-up timers, the rig's heartbeats and the test see the same time. On the
// wall clock, a test process preempted for longer than the heartbeat timeout (a loaded CI
// machine) found its nodes silent, although they had been stopped with it.

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "daemon/config/can_map_loader.h"
#include "daemon/config/config.h"
#include "hal/can/error_frame.h"
#include "hal/can/memory_bus.h"
#include "hal/can_backend/can_backend.h"
#include "hal/clock.h"
#include "scenario/standing_robot.h"
#include "sim_backend/rig/rig.h"

namespace rig {

/// A Bus that forwards to an endpoint owned by its network.
class BorrowedBus final : public hal::can::Bus {
 public:
  explicit BorrowedBus(hal::can::MemoryEndpoint* e) : e_(e) {}
  hal::can::SendStatus Send(const hal::can::Frame& f) noexcept override { return e_->Send(f); }
  hal::can::ReceiveStatus Receive(hal::can::Frame* f) noexcept override { return e_->Receive(f); }
  const hal::can::BusCounters& counters() const noexcept override { return e_->counters(); }
  bool fd() const noexcept override { return e_->fd(); }

 private:
  hal::can::MemoryEndpoint* e_;
};

class InMemoryCanRig {
 public:
  /// `config_dir` holds wbcd.yaml (ending in '/'); `overrides` apply to it, `can_overrides` to
  /// the CAN map.
  InMemoryCanRig(const std::string& config_dir, const std::vector<std::string>& overrides,
                 const std::vector<std::string>& can_overrides) {
    const std::string& dir = config_dir;
    robot_ = std::make_unique<wbcd::LoadedRobot>(
        wbcd::LoadConfigAndModel(dir + "wbcd.yaml", nullptr, overrides));
    const wbcd::Config& c = robot_->config;
    period_us_ = static_cast<std::int64_t>(std::llround(c.control_period_s * 1e6));
    map_ = wbcd::LoadCanMap(c.can_map_path, c.robot.joints, can_overrides);
    for (std::size_t b = 0; b < map_.buses.size(); ++b) {
      networks_.push_back(std::make_unique<hal::can::MemoryBusNetwork>());
      networks_.back()->set_record_sent(false);
    }
    RigOptions ro;
    ro.map = map_;
    ro.period_s = c.control_period_s;
    ro.sim = wbcd::sim::StandingRobotParams(robot_->model, c.robot.nominal_posture,
                                            c.control_period_s, c.robot.wheel_radius_m, "");
    for (std::size_t b = 0; b < map_.buses.size(); ++b) {
      hal::can::MemoryEndpointOptions eo;
      eo.fd = map_.buses[b].fd;
      ro.buses.push_back(std::make_unique<BorrowedBus>(networks_[b]->AddEndpoint(eo)));
    }
    ro.inject_error = [this](int bus, bool off) {
      networks_[static_cast<std::size_t>(bus)]->InjectErrorFrame(
          off ? hal::can::MakeBusOffErrorFrame() : hal::can::MakeRestartedErrorFrame());
    };
    ro.log = [this](const std::string& line) { log_.push_back(line); };
    rig_ = std::make_unique<Rig>(robot_->model, std::move(ro));

    hal::CanBackendOptions bo;
    bo.map = map_;
    bo.num_joints = robot_->model.num_joints();
    bo.bus_loads = wbcd::BusLoads(map_, c.control_period_s);
    const Eigen::VectorXd effort = robot_->model.JointEffortLimits();
    bo.max_torque_nm.assign(effort.data(), effort.data() + effort.size());
    bo.open_bus = [this](const hal::CanBusConfig& config, const std::vector<std::uint32_t>& ids) {
      std::size_t b = 0;
      while (map_.buses[b].name != config.name) ++b;
      hal::can::MemoryEndpointOptions eo;
      eo.accept_ids = ids;
      eo.fd = config.fd;
      return std::unique_ptr<hal::can::Bus>(new BorrowedBus(networks_[b]->AddEndpoint(eo)));
    };
    // Configure() polls every 200 us of real time (SDO transfers, boot-ups): the same here.
    bo.startup_idle = [this] {
      clock_.Advance(200);
      rig_->Poll(NowUs());
    };
    bo.clock = &clock_;
    backend_ = std::make_unique<hal::CanBackend>(std::move(bo));
    state_ = backend_->MakeState();
    command_ = backend_->MakeCommand();
    rig_->Start(NowUs());
  }

  std::int64_t NowUs() const { return clock_.NowUs(); }
  /// The clock one control period on (the start of a cycle).
  void AdvancePeriod() { clock_.Advance(period_us_); }

  /// One control cycle, a period after the last: the backend reads, then writes `command_`
  /// (torque on) or idles, then the rig answers.
  hal::IoStatus Cycle(bool torque_on) {
    AdvancePeriod();
    const hal::IoStatus read = backend_->Read(NowUs(), &state_);
    if (torque_on) {
      backend_->Write(NowUs(), command_);
    } else {
      backend_->Idle(NowUs());
    }
    rig_->Poll(NowUs());
    return read;
  }

  /// Sends `frame` on bus `bus` from an endpoint of its own, as a foreign node would.
  void Inject(int bus, const hal::can::Frame& frame) {
    auto b = static_cast<std::size_t>(bus);
    if (injectors_.size() <= b) injectors_.resize(b + 1, nullptr);
    if (injectors_[b] == nullptr) {
      hal::can::MemoryEndpointOptions eo;
      eo.fd = map_.buses[b].fd;
      injectors_[b] = networks_[b]->AddEndpoint(eo);
    }
    injectors_[b]->Send(frame);
  }

  int DeviceIndex(const std::string& name) const {
    for (std::size_t i = 0; i < map_.devices.size(); ++i) {
      if (map_.devices[i].name == name) return static_cast<int>(i);
    }
    return -1;
  }
  int BusIndex(const std::string& name) const {
    for (std::size_t i = 0; i < map_.buses.size(); ++i) {
      if (map_.buses[i].name == name) return static_cast<int>(i);
    }
    return -1;
  }

  hal::ManualClock clock_;
  std::int64_t period_us_ = 1000;
  std::unique_ptr<wbcd::LoadedRobot> robot_;
  hal::CanMap map_;
  std::vector<std::unique_ptr<hal::can::MemoryBusNetwork>> networks_;
  std::unique_ptr<Rig> rig_;
  std::unique_ptr<hal::CanBackend> backend_;
  hal::State state_;
  hal::Command command_;
  std::vector<std::string> log_;
  std::vector<hal::can::MemoryEndpoint*> injectors_;  // by bus; owned by the networks
};

}  // namespace rig
