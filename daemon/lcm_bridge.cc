#include "daemon/lcm_bridge.h"

#include <poll.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <wbcd/command_t.hpp>

#include "daemon/rt_loop.h"

namespace wbcd {
namespace {

// Poll timeout of the LCM socket: the thread also drains the ring, so it must come round at
// least once per few ticks even without incoming traffic [ms].
constexpr int kPollMs = 1;
// Datagrams read per wake-up at most, so that the ring is drained at least this often even in a
// flood (512 per 1 ms poll: half a million a second) [-].
constexpr int kMaxDatagramsPerPoll = 512;

AcceptedReference Prototype(const Config& config) {
  AcceptedReference a;
  a.ref.posture = config.robot.nominal_posture;
  return a;
}

}  // namespace

LcmBridge::LcmBridge(const Config& config, DaemonChannels* channels)
    : config_(config),
      ch_(channels),
      lcm_(config.lcm.url),
      validator_(config.safety.reference_limits,
                 std::llround(config.safety.reference_timeout_s * 1e6)),
      status_period_us_(std::llround(1e6 / config.lcm.status_rate_hz)),
      accepted_(Prototype(config)),
      gate_(std::llround(config.safety.command_max_age_s * 1e6)),
      reference_rejections_(config.lcm.reference_channel, "reference"),
      command_rejections_(config.lcm.command_channel, "command") {
  if (!lcm_.good()) {
    throw std::runtime_error("LCM at " + config.lcm.url +
                             " is not usable (udpm needs a multicast route on lo: run inside "
                             "scripts/lcm-netns, or see docs/deploy.md)");
  }
  if (config.lcm.state_url != config.lcm.url) {
    state_lcm_ = std::make_unique<lcm::LCM>(config.lcm.state_url);
    if (!state_lcm_->good()) {
      throw std::runtime_error("LCM at " + config.lcm.state_url + " (lcm.state_url) is not usable");
    }
  }
  // On udpm the daemon reads the socket itself and never subscribes through liblcm, whose
  // receive thread then never starts (LCM 1.3.1 creates it on the first subscription).
  udp_ = LcmUdpReceiver::Open(config.lcm.url);
  if (udp_ != nullptr) {
    udp_->Subscribe(config.lcm.reference_channel,
                    [this](const void* data, std::uint32_t size) { OnReference(data, size); });
    udp_->Subscribe(config.lcm.command_channel,
                    [this](const void* data, std::uint32_t size) { OnCommand(data, size); });
  } else {
    lcm_subscribe(lcm_.getUnderlyingLCM(), config.lcm.reference_channel.c_str(),
                  &LcmBridge::OnReferenceC, this);
    lcm_subscribe(lcm_.getUnderlyingLCM(), config.lcm.command_channel.c_str(),
                  &LcmBridge::OnCommandC, this);
  }
  status_.num_tasks = static_cast<std::int32_t>(config.controller.tasks.size());
  for (const TaskConfig& t : config.controller.tasks) status_.task_name.push_back(t.name);
  status_.task_error.assign(config.controller.tasks.size(), 0.0);
  hal_status_.backend =
      config.backend == BackendType::kSim ? hal_status_t::BACKEND_SIM : hal_status_t::BACKEND_CAN;
  hal_status_.num_devices = 1;
  hal_status_.device_name = {config.backend == BackendType::kSim ? "sim" : "can"};
  hal_status_.device_state = {hal_status_t::DEVICE_UNKNOWN};
  hal_status_.device_error_code = {0};
  hal_status_.device_age_us = {0};
  hal_status_.device_timeouts = {0};
  hal_status_.device_emcy_count = {0};
  hal_status_.device_rx_frames = {0};
  hal_status_.device_bad_frames = {0};
  hal_status_.device_resets = {0};
  hal_status_.num_buses = 0;
}

LcmBridge::~LcmBridge() = default;

void LcmBridge::SetBackendNames(std::vector<std::string> devices, std::vector<std::string> buses) {
  device_names_ = std::move(devices);
  bus_names_ = std::move(buses);
  if (device_names_.empty()) return;
  hal_status_t& m = hal_status_;
  const std::size_t n = device_names_.size();
  m.num_devices = static_cast<std::int32_t>(n);
  m.device_name = device_names_;
  m.device_state.assign(n, hal_status_t::DEVICE_UNKNOWN);
  m.device_error_code.assign(n, 0);
  m.device_age_us.assign(n, 0);
  m.device_timeouts.assign(n, 0);
  m.device_emcy_count.assign(n, 0);
  m.device_rx_frames.assign(n, 0);
  m.device_bad_frames.assign(n, 0);
  m.device_resets.assign(n, 0);
  const std::size_t b = bus_names_.size();
  m.num_buses = static_cast<std::int32_t>(b);
  m.bus_name = bus_names_;
  m.bus_state.assign(b, hal_status_t::BUS_ERROR_ACTIVE);
  m.bus_rx_frames.assign(b, 0);
  m.bus_tx_frames.assign(b, 0);
  m.bus_error_frames.assign(b, 0);
  m.bus_tx_dropped.assign(b, 0);
  m.bus_rx_dropped.assign(b, 0);
  m.bus_bad_frames.assign(b, 0);
  m.bus_load.assign(b, 0.0);
  hal_warnings_ = HalWarnings(device_names_, bus_names_);
}

void LcmBridge::OnReferenceC(const lcm_recv_buf_t* rbuf, const char*, void* self) {
  static_cast<LcmBridge*>(self)->OnReference(rbuf->data, rbuf->data_size);
}

void LcmBridge::OnCommandC(const lcm_recv_buf_t* rbuf, const char*, void* self) {
  static_cast<LcmBridge*>(self)->OnCommand(rbuf->data, rbuf->data_size);
}

void LcmBridge::OnReference(const void* data, std::uint32_t size) noexcept {
  const std::int64_t now = MonotonicUs();
  const ReferenceVerdict verdict =
      validator_.CheckEncoded(data, static_cast<int>(size), now, &reference_msg_);
  if (verdict != ReferenceVerdict::kAccepted) {
    try {
      // The verdict and the field it names ("range: hand_force_n negative").
      const char* reason = validator_.reason();
      reference_rejections_.Note(now, *reason == '\0'
                                          ? std::string(ToString(verdict))
                                          : std::string(ToString(verdict)) + ": " + reason);
    } catch (const std::exception&) {
      ++callback_exceptions_;  // the journal line only (an allocation); the count stands
    }
    return;
  }
  FromLcm(reference_msg_, config_.robot.nominal_posture, &accepted_.ref, &accepted_.wheel_modes);
  accepted_.seq = reference_msg_.seq;
  accepted_.accepted_us = now;
  accepted_.valid_us = std::min<std::int64_t>(
      reference_msg_.validity_us, std::llround(config_.safety.reference_timeout_s * 1e6));
  ch_->references.Write(accepted_);
}

void LcmBridge::OnCommand(const void* data, std::uint32_t size) noexcept {
  // LCM calls this from C: an exception escaping it would end the daemon. The gate throws none
  // by design (decode is hardened, lcmtypes/harden_decoders.cmake); this is the last line.
  try {
    HandleCommand(data, size);
  } catch (const std::exception& e) {
    ++callback_exceptions_;
    std::fprintf(stderr, "wbcd: lcm: %s: a command raised %s (dropped)\n",
                 config_.lcm.command_channel.c_str(), e.what());
  }
}

void LcmBridge::HandleCommand(const void* data, std::uint32_t size) {
  const std::int64_t now = MonotonicUs();
  const CommandVerdict verdict =
      gate_.CheckEncoded(data, static_cast<int>(size), now, &command_msg_);
  if (verdict != CommandVerdict::kAccepted) {
    std::string why = ToString(verdict);
    if (verdict != CommandVerdict::kDecode) {
      why += " from '" + Printable(command_msg_.source, CommandGate::kMaxSourceChars) + "'";
    }
    command_rejections_.Note(now, why);
    return;
  }
  if (command_msg_.request == command_t::REQUEST_NONE) return;  // a heartbeat: nothing to hand over
  ++command_counts_.count[static_cast<std::size_t>(command_msg_.request)];
  ch_->commands.Write(command_counts_);
}

std::string LcmBridge::TransitionText(const Transition& t) const {
  std::string text =
      std::string(ToString(t.from)) + " -> " + ToString(t.to) + ": " + ToString(t.reason);
  if (t.cause != t.reason && t.cause != Reason::kNone) {
    text += std::string(" after ") + ToString(t.cause);
  }
  const FaultDetail& d = t.detail;
  if (d.device >= 0 && static_cast<std::size_t>(d.device) < device_names_.size()) {
    text += ": node " + device_names_[static_cast<std::size_t>(d.device)];
  }
  if (d.bus >= 0 && static_cast<std::size_t>(d.bus) < bus_names_.size()) {
    text += " on " + bus_names_[static_cast<std::size_t>(d.bus)];
  }
  if (d.joint >= 0 && static_cast<std::size_t>(d.joint) < config_.robot.joints.size()) {
    text += ": joint " + config_.robot.joints[static_cast<std::size_t>(d.joint)];
  }
  if (d.code != 0) {
    char code[32];
    std::snprintf(code, sizeof(code), " (error code 0x%04X)", static_cast<unsigned>(d.code));
    text += code;
  }
  if (t.reason == Reason::kStaleReference) {
    char buf[160];
    std::snprintf(buf, sizeof(buf),
                  " (no valid reference within its horizon, at most %.0f ms: holding the CoM, "
                  "wheels braked)",
                  config_.safety.reference_timeout_s * 1e3);
    text += buf;
  }
  return text;
}

void LcmBridge::LogTransition(const Transition& t) {
  // The CLOCK_MONOTONIC time lets a test on the same machine (the vcan rig) measure reaction
  // times against its own clock.
  std::fprintf(stderr, "wbcd: tick %lld (t %lld us): %s\n", static_cast<long long>(t.tick),
               static_cast<long long>(t.time_us), TransitionText(t).c_str());
}

void LcmBridge::PublishStatus(const TickSnapshot& s) {
  PublishStatus(s, s.last_transition(), s.transitions);
}

void LcmBridge::PublishStatus(const TickSnapshot& s, const Transition& t,
                              std::int32_t transitions) {
  const ReferenceCounters& rc = validator_.counters();
  wbc_status_t& m = status_;
  m.utime = s.monotonic_us;
  m.tick = s.state.tick;
  m.mode = s.state.mode;
  m.previous_mode = static_cast<std::int8_t>(t.from);
  m.reason = static_cast<std::int16_t>(t.reason);
  m.transition_utime = t.time_us;
  m.transition_tick = t.tick;
  m.transitions = transitions;
  m.reason_text = transitions > 0 ? TransitionText(t) : "";
  m.controller_status = s.controller_status;
  m.qp_status = s.qp_status;
  m.qp_iterations = s.qp_iterations;
  m.qp_active_constraints = s.qp_active_constraints;
  m.qp_consecutive_failures = s.qp_consecutive_failures;
  m.qp_time_us = s.qp_time_us;
  m.qp_time_max_us = qp_time_max_us_;
  for (std::int32_t i = 0; i < m.num_tasks && i < s.num_tasks; ++i) {
    m.task_error[static_cast<std::size_t>(i)] = s.task_error[static_cast<std::size_t>(i)];
  }
  m.tick_time_us = s.tick_time_us;
  m.tick_time_max_us = tick_time_max_us_;
  m.period_min_us = period_min_us_;
  m.period_max_us = period_max_us_;
  m.wakeup_latency_max_us = wakeup_latency_max_us_;
  m.overruns = s.overruns;
  m.overrun_streak = s.overrun_streak;
  m.references_accepted = rc.accepted;
  m.references_rejected_decode = rc.rejected_decode;
  m.references_rejected_nan = rc.rejected_nan;
  m.references_rejected_range = rc.rejected_range;
  m.references_rejected_rate = rc.rejected_rate;
  m.references_rejected_seq = rc.rejected_seq;
  m.references_rejected_resume = rc.rejected_resume;
  m.reference_age_us = s.reference_age_us;
  m.governor_limited_ticks = s.governor_limited_ticks;
  m.hand_force_ticks = s.hand_force_ticks;
  for (int k = 0; k < 4; ++k)
    m.wheel_slip_ticks[k] = s.wheel_slip_ticks[static_cast<std::size_t>(k)];
  const CommandCounts& cc = gate_.counts();
  m.commands_accepted = cc.accepted;
  m.commands_rejected = cc.rejected();
  m.commands_rejected_decode = cc.rejected_decode;
  m.commands_rejected_request = cc.rejected_request;
  m.commands_rejected_stale = cc.rejected_stale;
  m.commands_rejected_replay = cc.rejected_replay;
  m.requests_refused = s.requests_refused;
  m.requests_debounced = s.requests_debounced;
  if (udp_ != nullptr) {
    m.lcm_datagrams_dropped = udp_->counters().fragments + udp_->counters().malformed;
  }
  m.state_ring_dropped = static_cast<std::int64_t>(ch_->snapshots.dropped());
  m.reference_mailbox_overwritten = static_cast<std::int64_t>(ch_->references.overwritten());
  Out().publish(config_.lcm.status_channel, &m);
  window_empty_ = true;
}

void LcmBridge::PublishHalStatus(const TickSnapshot& s) {
  hal_status_t& m = hal_status_;
  m.utime = s.monotonic_us;
  m.tick = s.state.tick;
  m.read_failures = s.read_failures;
  m.write_failures = s.write_failures;
  if (!device_names_.empty()) {
    // A bus backend: its own table. Sizes fixed by SetBackendNames; the report holds at most
    // hal::kMaxHealthDevices / kMaxHealthBuses (the backend refuses larger maps).
    const hal::HealthReport& h = s.health;
    for (std::int32_t i = 0; i < m.num_devices && i < h.num_devices; ++i) {
      const hal::DeviceReport& d = h.devices[static_cast<std::size_t>(i)];
      const auto k = static_cast<std::size_t>(i);
      m.device_state[k] = static_cast<std::int8_t>(d.state);
      m.device_error_code[k] = d.error_code;
      m.device_age_us[k] = d.age_us;
      m.device_timeouts[k] = d.timeouts;
      m.device_emcy_count[k] = d.emcy_count;
      m.device_rx_frames[k] = d.rx_frames;
      m.device_bad_frames[k] = d.bad_frames;
      m.device_resets[k] = d.resets;
    }
    for (std::int32_t i = 0; i < m.num_buses && i < h.num_buses; ++i) {
      const hal::BusReport& b = h.buses[static_cast<std::size_t>(i)];
      const auto k = static_cast<std::size_t>(i);
      m.bus_state[k] = b.state;
      m.bus_rx_frames[k] = b.rx_frames;
      m.bus_tx_frames[k] = b.tx_frames;
      m.bus_error_frames[k] = b.error_frames;
      m.bus_tx_dropped[k] = b.tx_dropped;
      m.bus_rx_dropped[k] = b.rx_dropped;
      m.bus_bad_frames[k] = b.bad_frames;
      m.bus_load[k] = b.load;
    }
    Out().publish(config_.lcm.hal_status_channel, &m);
    for (const std::string& line : hal_warnings_.Update(h, s.monotonic_us)) {
      std::fprintf(stderr, "wbcd: hal: %s\n", line.c_str());
    }
    return;
  }
  const bool torque =
      s.state.mode == wbc_status_t::MODE_ACTIVE || s.state.mode == wbc_status_t::MODE_DAMPING;
  m.device_state[0] = s.read_failures > 0 && s.state.mode == wbc_status_t::MODE_FAULT
                          ? hal_status_t::DEVICE_FAULT
                      : torque ? hal_status_t::DEVICE_ENABLED
                               : hal_status_t::DEVICE_DISABLED;
  Out().publish(config_.lcm.hal_status_channel, &m);
}

void LcmBridge::Drain(std::int64_t now_us) {
  while (ch_->snapshots.TryPop(&snapshot_)) {
    have_snapshot_ = true;
    if (snapshot_.measured_valid) {
      double p_WG[3], p_WE[3];
      for (int k = 0; k < 3; ++k) {
        p_WG[k] = snapshot_.measured_p_WG[static_cast<std::size_t>(k)];
        p_WE[k] = snapshot_.measured_p_WE[static_cast<std::size_t>(k)];
      }
      validator_.SetMeasured(p_WG, p_WE, snapshot_.monotonic_us);
    }
    Out().publish(config_.lcm.state_channel, &snapshot_.state);
    ++states_published_;
    if (window_empty_) {
      tick_time_max_us_ = period_min_us_ = period_max_us_ = 0.0;
      wakeup_latency_max_us_ = qp_time_max_us_ = 0.0;
      period_min_us_ = snapshot_.period_us;
      window_empty_ = false;
    }
    tick_time_max_us_ = std::max(tick_time_max_us_, snapshot_.tick_time_us);
    period_min_us_ = std::min(period_min_us_, snapshot_.period_us);
    period_max_us_ = std::max(period_max_us_, snapshot_.period_us);
    wakeup_latency_max_us_ = std::max(wakeup_latency_max_us_, snapshot_.wakeup_latency_us);
    qp_time_max_us_ = std::max(qp_time_max_us_, snapshot_.qp_time_us);
    // One wbc_status_t per transition, in order, even when a tick made several. A reader
    // that fell more than kRecent transitions behind (ring drops) starts at the oldest kept.
    const std::int32_t first =
        std::max(published_transitions_, snapshot_.transitions - SafetyStateMachine::kRecent);
    for (std::int32_t n = first; n < snapshot_.transitions; ++n) {
      const Transition& t =
          snapshot_.recent[static_cast<std::size_t>(n % SafetyStateMachine::kRecent)];
      LogTransition(t);
      PublishStatus(snapshot_, t, n + 1);
    }
    published_transitions_ = snapshot_.transitions;
  }
  if (have_snapshot_ && now_us >= next_status_us_) {
    next_status_us_ = now_us + status_period_us_;
    PublishStatus(snapshot_);
    PublishHalStatus(snapshot_);
  }
}

void LcmBridge::Run() {
  pollfd fd{udp_ != nullptr ? udp_->fd() : lcm_.getFileno(), POLLIN, 0};
  while (!stop_.load(std::memory_order_relaxed)) {
    const bool done = ch_->loop_done.load(std::memory_order_acquire);
    fd.revents = 0;
    if (poll(&fd, 1, kPollMs) > 0 && (fd.revents & POLLIN) != 0) {
      // Every datagram waiting, not one per poll: a flood must not starve the real messages.
      if (udp_ != nullptr) {
        udp_->Drain(kMaxDatagramsPerPoll);
      } else {
        lcm_.handle();
      }
    }
    const std::int64_t now = MonotonicUs();
    Drain(now);
    reference_rejections_.Flush(now);
    command_rejections_.Flush(now);
    if (done) break;  // the loop had ended before this last drain: nothing more will come
  }
  if (have_snapshot_) {
    PublishStatus(snapshot_);
    PublishHalStatus(snapshot_);
  }
}

}  // namespace wbcd
