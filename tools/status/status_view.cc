#include "tools/status/status_view.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>

namespace wbcd::status {
namespace {

const char* const kModes[] = {"INIT", "STANDBY", "ACTIVE", "DAMPING", "FAULT", "ESTOP"};
const char* const kQpStatus[] = {"optimal",    "infeasible",      "iteration_limit",
                                 "time_limit", "numerical_error", "invalid_input"};
const char* const kControllerStatus[] = {"ok", "invalid_input", "dynamics_error", "qp_failed"};
const char* const kDeviceStates[] = {"UNKNOWN",  "OFFLINE", "PREOPERATIONAL",
                                     "DISABLED", "ENABLED", "FAULT"};
const char* const kBusStates[] = {"ERROR_ACTIVE", "ERROR_WARNING", "ERROR_PASSIVE", "BUS_OFF",
                                  "STOPPED"};

template <std::size_t N>
std::string Name(const char* const (&names)[N], int value) {
  return value >= 0 && static_cast<std::size_t>(value) < N ? names[value]
                                                           : "?" + std::to_string(value);
}

// A fault reason: anything but the start-up, the operator's requests, the shutdown and the end
// of a damping phase (wbc_status_t.REASON_*).
bool IsFaultReason(int reason) {
  return reason >= wbc_status_t::REASON_SENSOR_TIMEOUT &&
         reason <= wbc_status_t::REASON_OVERRUN_STREAK;
}

std::string Printf(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string Printf(const char* format, ...) {
  char text[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(text, sizeof(text), format, args);
  va_end(args);
  return text;
}

double AgeS(std::int64_t since_us, std::int64_t now_us) {
  return since_us < 0 ? std::numeric_limits<double>::quiet_NaN()
                      : static_cast<double>(now_us - since_us) * 1e-6;
}

// How close |value| is to `limit` [0..], for the joint table's mark; 0 without a limit.
double Fraction(double value, double limit) {
  return limit > 0.0 && std::isfinite(limit) ? std::abs(value) / limit : 0.0;
}

// Where q sits in [lower, upper]: 0 in the middle, 1 at either end.
double RangeFraction(double q, double lower, double upper) {
  if (!(upper > lower) || !std::isfinite(lower) || !std::isfinite(upper)) return 0.0;
  const double half = 0.5 * (upper - lower);
  return std::abs(q - 0.5 * (upper + lower)) / half;
}

}  // namespace

void StatusInputs::OnStatus(const wbc_status_t& m, std::int64_t now_us) {
  status = m;
  status_us = now_us;
  ++statuses;
  tick_times_.emplace_back(now_us, m.tick_time_us);
  while (!tick_times_.empty() && tick_times_.front().first < now_us - kWindowUs) {
    tick_times_.pop_front();
  }
}

void StatusInputs::OnState(const robot_state_t& m, std::int64_t now_us) {
  state = m;
  state_us = now_us;
  ++states;
}

void StatusInputs::OnHal(const hal_status_t& m, std::int64_t now_us) {
  hal = m;
  hal_us = now_us;
  ++hals;
}

double StatusInputs::TickTimePercentile(double p) const {
  if (tick_times_.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> v;
  v.reserve(tick_times_.size());
  for (const auto& [at, us] : tick_times_) v.push_back(us);
  std::sort(v.begin(), v.end());
  const std::size_t k = std::min(
      v.size() - 1, static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size()))) - 1);
  return v[p <= 0.0 ? 0 : k];
}

std::string ModeName(int mode) { return Name(kModes, mode); }

std::vector<std::string> Faults(const StatusInputs& in, const RobotInfo& robot) {
  std::vector<std::string> out;
  if (in.statuses > 0 && in.status.transitions > 0 && IsFaultReason(in.status.reason)) {
    out.push_back(in.status.reason_text);
  }
  if (in.hals > 0) {
    const hal_status_t& h = in.hal;
    for (int d = 0; d < h.num_devices; ++d) {
      const auto k = static_cast<std::size_t>(d);
      const int state = h.device_state[k];
      if (state != hal_status_t::DEVICE_OFFLINE && state != hal_status_t::DEVICE_FAULT) continue;
      const auto bus = robot.device_bus.find(h.device_name[k]);
      const std::string on = bus == robot.device_bus.end() ? "" : " on bus " + bus->second;
      out.push_back(Printf("device %s%s: %s, error code 0x%04X, %lld timeouts, %lld EMCY",
                           h.device_name[k].c_str(), on.c_str(), Name(kDeviceStates, state).c_str(),
                           static_cast<unsigned>(h.device_error_code[k]),
                           static_cast<long long>(h.device_timeouts[k]),
                           static_cast<long long>(h.device_emcy_count[k])));
    }
    for (int b = 0; b < h.num_buses; ++b) {
      const auto k = static_cast<std::size_t>(b);
      if (h.bus_state[k] == hal_status_t::BUS_ERROR_ACTIVE) continue;
      out.push_back(Printf("bus %s: %s, %lld error frames", h.bus_name[k].c_str(),
                           Name(kBusStates, h.bus_state[k]).c_str(),
                           static_cast<long long>(h.bus_error_frames[k])));
    }
  }
  return out;
}

std::string FormatText(const StatusInputs& in, const RobotInfo& joints, const std::string& url,
                       std::int64_t now_us, int width) {
  std::vector<std::string> lines;
  const wbc_status_t& s = in.status;
  lines.push_back(Printf("wbcd-status  %s  tick %lld  status %.1f s ago, state %.1f s ago",
                         url.c_str(), static_cast<long long>(s.tick), AgeS(in.status_us, now_us),
                         AgeS(in.state_us, now_us)));
  if (in.statuses == 0) {
    lines.push_back("no wbc_status_t yet: is wbcd running, on this LCM URL?");
  } else {
    lines.push_back(Printf("mode      %s since %.1f s (tick %lld), %d transitions; last: %s",
                           ModeName(s.mode).c_str(),
                           static_cast<double>(s.utime - s.transition_utime) * 1e-6,
                           static_cast<long long>(s.transition_tick), s.transitions,
                           s.transitions > 0 ? s.reason_text.c_str() : "none"));
    const std::vector<std::string> faults = Faults(in, joints);
    if (faults.empty()) lines.push_back("faults    none");
    for (std::size_t k = 0; k < faults.size(); ++k) {
      lines.push_back((k == 0 ? "faults    " : "          ") + faults[k]);
    }
    lines.push_back(Printf(
        "reference age %.1f ms; accepted %lld, rejected decode %lld nan %lld range %lld rate %lld "
        "seq %lld resume %lld; governor limited %lld ticks; hand force row on %lld ticks",
        static_cast<double>(s.reference_age_us) * 1e-3,
        static_cast<long long>(s.references_accepted),
        static_cast<long long>(s.references_rejected_decode),
        static_cast<long long>(s.references_rejected_nan),
        static_cast<long long>(s.references_rejected_range),
        static_cast<long long>(s.references_rejected_rate),
        static_cast<long long>(s.references_rejected_seq),
        static_cast<long long>(s.references_rejected_resume),
        static_cast<long long>(s.governor_limited_ticks),
        static_cast<long long>(s.hand_force_ticks)));
    lines.push_back(
        Printf("qp        %s (controller %s), %d iterations, %d active, %.0f us (max %.0f us), %d "
               "failures in a row",
               Name(kQpStatus, s.qp_status).c_str(),
               Name(kControllerStatus, s.controller_status).c_str(), s.qp_iterations,
               s.qp_active_constraints, s.qp_time_us, s.qp_time_max_us, s.qp_consecutive_failures));
    lines.push_back(Printf(
        "tick      %.0f us p50, %.0f us p99 (last 10 s), max %.0f us; wake-up latency max %.0f "
        "us; period %.0f..%.0f us; overruns %lld",
        in.TickTimePercentile(0.5), in.TickTimePercentile(0.99), s.tick_time_max_us,
        s.wakeup_latency_max_us, s.period_min_us, s.period_max_us,
        static_cast<long long>(s.overruns)));
    lines.push_back(Printf(
        "lcm       commands accepted %lld rejected %lld (replay %lld stale %lld), requests "
        "refused %lld; datagrams dropped %lld; state ring dropped %lld",
        static_cast<long long>(s.commands_accepted), static_cast<long long>(s.commands_rejected),
        static_cast<long long>(s.commands_rejected_replay),
        static_cast<long long>(s.commands_rejected_stale),
        static_cast<long long>(s.requests_refused), static_cast<long long>(s.lcm_datagrams_dropped),
        static_cast<long long>(s.state_ring_dropped)));
  }
  if (in.hals > 0) {
    const hal_status_t& h = in.hal;
    lines.push_back(Printf("hal       read failures %lld, write failures %lld",
                           static_cast<long long>(h.read_failures),
                           static_cast<long long>(h.write_failures)));
    for (int b = 0; b < h.num_buses; ++b) {
      const auto k = static_cast<std::size_t>(b);
      lines.push_back(Printf(
          "bus %-8s %-13s rx %lld tx %lld errors %lld dropped rx %lld tx %lld, load %.1f %%",
          h.bus_name[k].c_str(), Name(kBusStates, h.bus_state[k]).c_str(),
          static_cast<long long>(h.bus_rx_frames[k]), static_cast<long long>(h.bus_tx_frames[k]),
          static_cast<long long>(h.bus_error_frames[k]),
          static_cast<long long>(h.bus_rx_dropped[k]), static_cast<long long>(h.bus_tx_dropped[k]),
          100.0 * h.bus_load[k]));
    }
  }
  if (in.states > 0) {
    // '!' marks a value beyond 90 % of its limit (of the half range for positions).
    lines.push_back("joint        q [rad]   lower   upper   qd [rad/s]  limit   tau [Nm]   limit");
    const robot_state_t& r = in.state;
    const std::size_t n = std::min<std::size_t>(joints.names.size(), robot_state_t::NUM_JOINTS);
    for (std::size_t j = 0; j < n; ++j) {
      const bool near_q = RangeFraction(r.q[j], joints.lower[j], joints.upper[j]) > 0.9;
      const bool near_qd = Fraction(r.qd[j], joints.velocity[j]) > 0.9;
      const bool near_tau = Fraction(r.tau_commanded[j], joints.effort[j]) > 0.9;
      lines.push_back(Printf("%-11s %8.3f%c %7.2f %7.2f %9.3f%c %7.1f %9.1f%c %7.0f",
                             joints.names[j].c_str(), r.q[j], near_q ? '!' : ' ', joints.lower[j],
                             joints.upper[j], r.qd[j], near_qd ? '!' : ' ', joints.velocity[j],
                             r.tau_commanded[j], near_tau ? '!' : ' ', joints.effort[j]));
    }
  }
  std::string out;
  for (std::string& line : lines) {
    if (width > 0 && line.size() > static_cast<std::size_t>(width)) {
      line.resize(static_cast<std::size_t>(width));
    }
    out += line + "\n";
  }
  return out;
}

nlohmann::json ToJson(const StatusInputs& in, const RobotInfo& joints, std::int64_t now_us) {
  nlohmann::json j;
  const wbc_status_t& s = in.status;
  j["tick"] = s.tick;
  j["status_age_s"] = in.statuses > 0 ? nlohmann::json(AgeS(in.status_us, now_us)) : nullptr;
  j["mode"] = ModeName(s.mode);
  j["previous_mode"] = ModeName(s.previous_mode);
  j["transitions"] = s.transitions;
  j["last_transition"] = s.transitions > 0 ? s.reason_text : "";
  j["faults"] = Faults(in, joints);
  j["reference"] = {{"age_ms", static_cast<double>(s.reference_age_us) * 1e-3},
                    {"accepted", s.references_accepted},
                    {"rejected_decode", s.references_rejected_decode},
                    {"rejected_nan", s.references_rejected_nan},
                    {"rejected_range", s.references_rejected_range},
                    {"rejected_rate", s.references_rejected_rate},
                    {"rejected_seq", s.references_rejected_seq},
                    {"rejected_resume", s.references_rejected_resume},
                    {"governor_limited_ticks", s.governor_limited_ticks},
                    {"hand_force_ticks", s.hand_force_ticks}};
  j["qp"] = {{"status", Name(kQpStatus, s.qp_status)},
             {"controller", Name(kControllerStatus, s.controller_status)},
             {"iterations", s.qp_iterations},
             {"active_constraints", s.qp_active_constraints},
             {"time_us", s.qp_time_us},
             {"time_max_us", s.qp_time_max_us},
             {"consecutive_failures", s.qp_consecutive_failures}};
  const double p50 = in.TickTimePercentile(0.5), p99 = in.TickTimePercentile(0.99);
  j["tick_time_us"] = {{"p50", std::isfinite(p50) ? nlohmann::json(p50) : nullptr},
                       {"p99", std::isfinite(p99) ? nlohmann::json(p99) : nullptr},
                       {"max", s.tick_time_max_us},
                       {"wakeup_latency_max", s.wakeup_latency_max_us},
                       {"overruns", s.overruns}};
  j["lcm"] = {{"commands_accepted", s.commands_accepted},
              {"commands_rejected", s.commands_rejected},
              {"requests_refused", s.requests_refused},
              {"datagrams_dropped", s.lcm_datagrams_dropped},
              {"state_ring_dropped", s.state_ring_dropped}};
  nlohmann::json buses = nlohmann::json::array();
  for (int b = 0; b < in.hal.num_buses; ++b) {
    const auto k = static_cast<std::size_t>(b);
    buses.push_back({{"name", in.hal.bus_name[k]},
                     {"state", Name(kBusStates, in.hal.bus_state[k])},
                     {"rx_frames", in.hal.bus_rx_frames[k]},
                     {"tx_frames", in.hal.bus_tx_frames[k]},
                     {"error_frames", in.hal.bus_error_frames[k]},
                     {"load", in.hal.bus_load[k]}});
  }
  j["buses"] = buses;
  nlohmann::json js = nlohmann::json::array();
  if (in.states > 0) {
    const std::size_t n = std::min<std::size_t>(joints.names.size(), robot_state_t::NUM_JOINTS);
    for (std::size_t k = 0; k < n; ++k) {
      js.push_back({{"name", joints.names[k]},
                    {"q", in.state.q[k]},
                    {"lower", joints.lower[k]},
                    {"upper", joints.upper[k]},
                    {"qd", in.state.qd[k]},
                    {"qd_limit", joints.velocity[k]},
                    {"tau", in.state.tau_commanded[k]},
                    {"tau_limit", joints.effort[k]}});
    }
  }
  j["joints"] = js;
  return j;
}

}  // namespace wbcd::status
