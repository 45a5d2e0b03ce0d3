#include "sim_backend/rig/rig.h"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "hal/canopen/cob_id.h"
#include "hal/canopen/nmt.h"
#include "hal/clock.h"
#include "wbc/dynamics/crba.h"
#include "wbc/dynamics/workspace.h"

namespace rig {

namespace {

// The hold of a joint whose actuator applies no torque (closed valves, a brake): a spring-damper
// about where the hold began, saturated at the joint's effort limit, tuned per joint from its
// inertia (the diagonal of M at the start posture) to a natural frequency w and damping ratio
// 0.7. The torque is explicit in Bullet, so w * dt stays at 0.4 (stable at the physics step) and
// w at most 100 rad/s. A wheel's brake is a damper (below).
constexpr double kHoldOmegaDt = 0.4;
constexpr double kHoldOmegaMax = 100.0;  // [rad/s]
constexpr double kHoldDampingRatio = 0.7;

// The physics step is at most 5 ms: at the VM's 50 Hz the rig steps four times per SYNC (the
// daemon's torques held). With 10 or 20 ms the holds and the contacts are unstable (tried;
// docs/can.md, "The VM test").
constexpr double kMaxPhysicsStepS = 0.005;

// SYNC-less periods after which the devices step on their own (the daemon is gone).
constexpr std::int64_t kFreeRunAfterPeriods = 10;

// Flood frames: id 0x001 outranks every PDO, SYNC and heartbeat of the map.
constexpr std::uint32_t kFloodId = 0x001;
constexpr int kFloodFramesPerPoll = 64;

}  // namespace

Rig::Rig(const wbc::Model& model, RigOptions options)
    : model_(model), options_(std::move(options)) {
  const hal::CanMap& map = options_.map;
  if (options_.buses.size() != map.buses.size()) {
    throw std::runtime_error("wbcd-rig: " + std::to_string(options_.buses.size()) +
                             " sockets for " + std::to_string(map.buses.size()) + " buses");
  }
  substeps_ = std::max(1, static_cast<int>(std::ceil(options_.period_s / kMaxPhysicsStepS - 1e-9)));
  options_.sim.world.time_step_s = options_.period_s / substeps_;
  ResetWorld();
  const Eigen::VectorXd effort = model_.JointEffortLimits();
  const int na = model_.num_joints();
  {
    wbc::Workspace ws(model_);
    const Eigen::MatrixXd& M = wbc::Crba(model_, options_.sim.initial_q, &ws);
    const double dt = options_.sim.world.time_step_s;
    const double omega = std::min(kHoldOmegaMax, kHoldOmegaDt / dt);
    hold_kp_.resize(static_cast<std::size_t>(na));
    hold_kd_.resize(static_cast<std::size_t>(na));
    for (int j = 0; j < na; ++j) {
      const double inertia = M(wbc::kBaseNv + j, wbc::kBaseNv + j);  // [kg m^2]
      bool wheel = false;
      for (const std::string& w : options_.sim.world.wheel_joints) {
        const int body = model_.FindJoint(w);
        wheel =
            wheel || (body >= 0 &&
                      model_.bodies()[static_cast<std::size_t>(body)].v_index - wbc::kBaseNv == j);
      }
      const auto ju = static_cast<std::size_t>(j);
      if (wheel) {
        // A brake holds the rate, not the angle: a damper that stops the rotor in one step
        // (kd dt / I = 1, the explicit limit is 2). Rolling, the robot's mass turns the wheel and
        // the torque saturates at the effort limit: it stops the robot within about 0.5 s.
        hold_kp_[ju] = 0.0;
        hold_kd_[ju] = inertia / dt;
      } else {
        hold_kp_[ju] = inertia * omega * omega;
        hold_kd_[ju] = 2.0 * kHoldDampingRatio * inertia * omega;
      }
    }
  }
  holding_.assign(static_cast<std::size_t>(na), false);
  hold_q_.assign(static_cast<std::size_t>(na), 0.0);
  held_tau_.assign(static_cast<std::size_t>(na), 0.0);
  nodes_of_bus_.resize(map.buses.size());
  for (const hal::CanDeviceConfig& d : map.devices) {
    const auto b = static_cast<std::size_t>(d.bus);
    const double max_tau = d.joint >= 0 ? effort(d.joint) : 0.0;
    nodes_.push_back(std::make_unique<RigNode>(d, options_.buses[b].get(), map.buses[b].fd,
                                               options_.period_s, max_tau,
                                               options_.hydraulic_bandwidth_hz));
    nodes_of_bus_[b].push_back(static_cast<int>(nodes_.size()) - 1);
  }
  syncs_.assign(map.buses.size(), 0);
  sync_pending_.assign(map.buses.size(), false);
  bus_off_.assign(map.buses.size(), false);
  flood_until_us_.assign(map.buses.size(), 0);
  last_state_.assign(nodes_.size(), "");
  period_us_ = static_cast<std::int64_t>(options_.period_s * 1e6);
}

Rig::~Rig() = default;

void Rig::ResetWorld() {
  // A new world from the same parameters: the robot standing where it started, at rest. The
  // holds are taken again where the joints are now.
  sim_ = std::make_unique<wbcd::sim::SimBackend>(model_, options_.sim);
  sim_->Configure();
  sim_->Activate();
  state_ = sim_->MakeState();
  command_ = sim_->MakeCommand();
  sim_->Read(0, &state_);
  std::fill(holding_.begin(), holding_.end(), false);
}

void Rig::Log(std::int64_t now_us, const std::string& what) const {
  if (!options_.log) return;
  char head[96];
  std::snprintf(head, sizeof(head),
                "wbcd-rig: t %lld us, sim %.3f s: ", static_cast<long long>(now_us), sim_time_s());
  options_.log(head + what);
}

void Rig::Start(std::int64_t now_us) {
  for (auto& n : nodes_) n->slave().PowerOn(now_us);
  Log(now_us, std::to_string(nodes_.size()) + " nodes powered on (boot-up sent)");
}

void Rig::Dispatch(int bus, const hal::can::Frame& frame, std::int64_t now_us) {
  for (int i : nodes_of_bus_[static_cast<std::size_t>(bus)]) {
    RigNode& n = *nodes_[static_cast<std::size_t>(i)];
    if (!n.silent()) n.slave().Process(frame, now_us);
  }
}

void Rig::Poll(std::int64_t now_us) {
  bool new_round = false;
  for (std::size_t b = 0; b < options_.buses.size(); ++b) {
    hal::can::Bus& bus = *options_.buses[b];
    hal::can::Frame f;
    while (bus.Receive(&f) == hal::can::ReceiveStatus::kFrame) {
      if (f.error || bus_off_[b]) continue;  // a bus-off master reaches no node
      if (hal::canopen::IsSync(f)) {
        ++syncs_[b];
        sync_pending_[b] = true;
        if (syncs_[b] > cycles_) new_round = true;
        continue;
      }
      Dispatch(static_cast<int>(b), f, now_us);
    }
  }
  // EMCYs first: a drive sends its EMCY when the fault happens, before the TPDOs of the next
  // SYNC show it in the statusword (and the daemon's transition can name the code).
  for (auto& np : nodes_) np->FlushEmcy();
  if (new_round) {
    // Every bus was drained above, so the round's RPDOs on all buses are in. The nodes sample
    // after the step and answer the SYNC with it (below): the daemon reads the world as its
    // command left it, without the extra period a sample at the SYNC would add (at the VM's
    // 50 Hz that period destabilises the loop; on the robot at 1 kHz it is the drives' way).
    const std::int64_t t0 = hal::MonotonicUs();
    Cycle(now_us);
    const std::int64_t took = hal::MonotonicUs() - t0;
    cycle_us_sum_ += took;
    cycle_us_max_ = std::max(cycle_us_max_, took);
    ++cycles_;
    last_cycle_us_ = now_us;
  } else if (now_us - last_cycle_us_ >= kFreeRunAfterPeriods * period_us_) {
    // No SYNC for a while (the daemon is gone): the devices still run on their own clock, so a
    // fault reaction completes; the world stays frozen (no time passes for it without SYNCs).
    // Not sooner: a late SYNC (the VM stalls) must not step the devices without the world.
    last_cycle_us_ = now_us;
    for (auto& np : nodes_) {
      if (!np->is_joint()) continue;
      np->Actuate();
      np->Measure(state_, held_tau_[static_cast<std::size_t>(np->config().joint)]);
    }
  }
  for (std::size_t b = 0; b < sync_pending_.size(); ++b) {
    if (!sync_pending_[b]) continue;
    sync_pending_[b] = false;
    Dispatch(static_cast<int>(b), hal::canopen::MakeSync(), now_us);  // the TPDOs go out
  }
  // The state log is built from strings: look at most once per cycle or 10 ms (the emulated CPU
  // of the VM is 50 times slower, and this loop runs every millisecond).
  const bool look = new_round || now_us - last_look_us_ >= 10000;
  if (look) last_look_us_ = now_us;
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    RigNode& n = *nodes_[i];
    if (!n.silent()) n.slave().Tick(now_us);
    n.FlushEmcy();
    if (!look) continue;
    const std::string s =
        n.DeviceState() + (n.slave().master_heartbeat_lost() ? ", master heartbeat lost" : "");
    if (s != last_state_[i]) {
      last_state_[i] = s;
      if (n.is_joint()) Log(now_us, n.config().name + ": " + s);
    }
  }
  if (!all_enabled_logged_ && look) {
    bool all = true;
    for (const auto& n : nodes_) all = all && n->enabled();
    if (all) {
      all_enabled_logged_ = true;
      Log(now_us, "start-up complete: every drive and hydraulic node enabled");
    }
  }
  for (std::size_t b = 0; b < flood_until_us_.size(); ++b) {
    if (now_us >= flood_until_us_[b]) continue;
    hal::can::Frame f;
    f.id = kFloodId;
    f.len = 8;
    for (int k = 0; k < kFloodFramesPerPoll; ++k) {
      if (options_.buses[b]->Send(f) != hal::can::SendStatus::kOk) break;
    }
  }
}

void Rig::Cycle(std::int64_t /*now_us*/) {
  const Eigen::VectorXd effort = model_.JointEffortLimits();
  // The devices once per SYNC: what each joint gets for this control period.
  for (auto& np : nodes_) {
    RigNode& n = *np;
    if (!n.is_joint()) continue;
    const auto j = static_cast<std::size_t>(n.config().joint);
    const Actuation a = n.Actuate();
    if (a.torque) {
      holding_[j] = false;
      held_tau_[j] = 0.0;
      command_.joint_torque(static_cast<Eigen::Index>(j)) = a.tau_nm;
    } else if (!holding_[j]) {
      holding_[j] = true;
      hold_q_[j] = state_.joint_position(static_cast<Eigen::Index>(j));
    }
  }
  // The physics in substeps of at most kMaxPhysicsStepS; the holds react within the period.
  for (int k = 0; k < substeps_; ++k) {
    for (std::size_t j = 0; j < holding_.size(); ++j) {
      if (!holding_[j]) continue;
      const auto ji = static_cast<Eigen::Index>(j);
      const double tau = -hold_kp_[j] * (state_.joint_position(ji) - hold_q_[j]) -
                         hold_kd_[j] * state_.joint_velocity(ji);
      held_tau_[j] = std::clamp(tau, -effort(ji), effort(ji));
      command_.joint_torque(ji) = held_tau_[j];
    }
    sim_->Write(0, command_);
    sim_->Read(0, &state_);
  }
  for (auto& np : nodes_) {
    const int j = np->config().joint;
    np->Measure(state_, j >= 0 ? held_tau_[static_cast<std::size_t>(j)] : 0.0);
  }
}

int Rig::FindNode(const std::string& name) const {
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    if (nodes_[i]->config().name == name) return static_cast<int>(i);
  }
  return -1;
}

int Rig::FindBus(const std::string& name) const {
  const auto& buses = options_.map.buses;
  for (std::size_t b = 0; b < buses.size(); ++b) {
    if (buses[b].name == name || buses[b].interface == name) return static_cast<int>(b);
  }
  return -1;
}

void Rig::Apply(const FaultCommand& c, std::int64_t now_us) {
  const bool on_bus = c.action == FaultAction::kFlood || c.action == FaultAction::kBusOff ||
                      c.action == FaultAction::kRestart;
  if (c.action == FaultAction::kQuit) return;
  if (c.action == FaultAction::kResetWorld) {
    ResetWorld();
    Log(now_us, "reset-world: the robot standing at the start again");
    return;
  }
  if (c.action == FaultAction::kReport) {
    for (const std::string& line : Report()) Log(now_us, "report: " + line);
    return;
  }
  const int index = on_bus ? FindBus(c.target) : FindNode(c.target);
  if (index < 0) {
    throw std::runtime_error(c.where + ": no " + (on_bus ? "bus" : "node") + " named '" + c.target +
                             "' in the CAN map");
  }
  char code[16];
  std::snprintf(code, sizeof(code), "0x%04X", c.code);
  Log(now_us, std::string("inject ") + ToString(c.action) + " " + c.target +
                  (c.code != 0 ? std::string(" ") + code : std::string()));
  const auto i = static_cast<std::size_t>(index);
  switch (c.action) {
    case FaultAction::kDriveFault:
      nodes_[i]->InjectFault(c.code);
      break;
    case FaultAction::kEmcy:
      nodes_[i]->SendEmcy(c.code);
      break;
    case FaultAction::kSilence:
      nodes_[i]->set_silent(true);
      break;
    case FaultAction::kResume:
      nodes_[i]->set_silent(false);
      break;
    case FaultAction::kStick:
      nodes_[i]->set_stuck(true);
      break;
    case FaultAction::kUnstick:
      nodes_[i]->set_stuck(false);
      break;
    case FaultAction::kFlood:
      flood_until_us_[i] = now_us + static_cast<std::int64_t>(c.duration_s * 1e6);
      break;
    case FaultAction::kBusOff:
    case FaultAction::kRestart: {
      const bool off = c.action == FaultAction::kBusOff;
      bus_off_[i] = off;
      for (int k : nodes_of_bus_[i]) nodes_[static_cast<std::size_t>(k)]->set_bus_off(off);
      if (options_.inject_error) options_.inject_error(index, off);
      break;
    }
    case FaultAction::kReport:
    case FaultAction::kResetWorld:
    case FaultAction::kQuit:
      break;
  }
}

std::vector<std::string> Rig::Report() const {
  std::vector<std::string> lines;
  char buf[256];
  std::snprintf(buf, sizeof(buf), "cycles %lld, simulated %.3f s, base at (%.3f, %.3f, %.3f) m",
                static_cast<long long>(cycles_), sim_time_s(), state_.base_position_W(0),
                state_.base_position_W(1), state_.base_position_W(2));
  lines.push_back(buf);
  std::snprintf(
      buf, sizeof(buf), "cycle (devices and physics) mean %.0f us, max %lld us",
      cycles_ > 0 ? static_cast<double>(cycle_us_sum_) / static_cast<double>(cycles_) : 0.0,
      static_cast<long long>(cycle_us_max_));
  lines.push_back(buf);
  for (const auto& n : nodes_) {
    const CanopenSlave& s = n->slave();
    std::snprintf(
        buf, sizeof(buf),
        "node %s: NMT %s, device %s, syncs %lld, rpdos %lld, tpdos %lld, emcys %lld, "
        "master heartbeat losses %lld",
        n->config().name.c_str(), hal::canopen::ToString(s.state()), n->DeviceState().c_str(),
        static_cast<long long>(s.counters().syncs), static_cast<long long>(s.counters().rpdos),
        static_cast<long long>(s.counters().tpdos), static_cast<long long>(s.counters().emcys),
        static_cast<long long>(s.counters().master_heartbeat_losses));
    lines.push_back(buf);
  }
  return lines;
}

}  // namespace rig
