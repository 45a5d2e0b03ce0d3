#include "tools/log/log_replay.h"

#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <system_error>
#include <utility>

#include <wbcd/command_t.hpp>
#include <wbcd/hal_status_t.hpp>
#include <wbcd/reference_t.hpp>
#include <wbcd/robot_state_t.hpp>
#include <wbcd/wbc_status_t.hpp>

#include "common/robot_layout.h"
#include "daemon/reference_convert.h"
#include "lcmtypes/decode.h"
#include "planner/door_plan.h"
#include "planner/wall_plan.h"
#include "wbc/controller/controller.h"
#include "wbc/controller/tasks.h"
#include "wbc/dynamics/centroidal.h"
#include "wbc/dynamics/jacobians.h"
#include "wbc/dynamics/kinematics.h"
#include "wbc/errors.h"

namespace wbcd::log {
namespace {

// a - b and a + b, saturated to the int64 range: the tick counters of a hostile log must not
// overflow.
std::int64_t SaturatingSub(std::int64_t a, std::int64_t b) noexcept {
  std::int64_t r = 0;
  if (!__builtin_sub_overflow(a, b, &r)) return r;
  return b < 0 ? std::numeric_limits<std::int64_t>::max()
               : std::numeric_limits<std::int64_t>::min();
}

std::int64_t SaturatingAdd(std::int64_t a, std::int64_t b) noexcept {
  std::int64_t r = 0;
  if (!__builtin_add_overflow(a, b, &r)) return r;
  return b > 0 ? std::numeric_limits<std::int64_t>::max()
               : std::numeric_limits<std::int64_t>::min();
}

// a - b [us] as a double: exact when it fits in int64 (any real clock), approximate when not.
double DifferenceUs(std::int64_t a, std::int64_t b) noexcept {
  std::int64_t r = 0;
  if (!__builtin_sub_overflow(a, b, &r)) return static_cast<double>(r);
  return static_cast<double>(a) - static_cast<double>(b);
}

// lcm_eventlog stops at the first event it cannot read whole: bytes after the last complete
// event (`good_end`) mean a log cut inside an event (or damaged beyond its sync word).
void CountTrailingBytes(const std::string& path, long good_end, LogStats* stats,
                        std::FILE* warnings) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || good_end < 0 || static_cast<std::uintmax_t>(good_end) >= size) return;
  stats->trailing_bytes = static_cast<std::int64_t>(size - static_cast<std::uintmax_t>(good_end));
  if (warnings != nullptr) {
    std::fprintf(warnings,
                 "wbcd-log: warning: %s: %lld bytes after event %lld could not be read (log "
                 "cut inside an event?)\n",
                 path.c_str(), static_cast<long long>(stats->trailing_bytes),
                 static_cast<long long>(stats->events - 1));
  }
}

template <int N>
Eigen::Map<const Eigen::Matrix<double, N, 1>> In(const double (&v)[N]) noexcept {
  return Eigen::Map<const Eigen::Matrix<double, N, 1>>(v);
}

// The QP and timing fields of a record from a wbc_status_t.
void ApplyStatus(const wbc_status_t& status, sim::TickRecord* rec) {
  rec->status = static_cast<wbc::ControllerStatus>(status.controller_status);
  rec->qp_status = static_cast<wbc::qp::QpStatus>(status.qp_status);
  rec->qp_iterations = status.qp_iterations;
  rec->qp_time_s = status.qp_time_us * 1e-6;
  rec->tick_s = status.tick_time_us * 1e-6;
}

}  // namespace

LogReplay::LogReplay(const wbc::Model& model, const Config& config, const sim::Scenario* scenario)
    : model_(model), config_(config), scenario_(scenario), ws_(model) {
  if (model.num_joints() != robot_state_t::NUM_JOINTS) {
    throw wbc::ConfigError("wbcd-log: the model has " + std::to_string(model.num_joints()) +
                           " joints; robot_state_t carries " +
                           std::to_string(robot_state_t::NUM_JOINTS));
  }
  ee_frame_ = model.FindFrame(config.robot.end_effector_frame);
  if (ee_frame_ < 0) {
    throw wbc::ConfigError("wbcd-log: no frame " + config.robot.end_effector_frame);
  }
  for (std::size_t w = 0; w < common::kWheelJointNames.size(); ++w) {
    const std::string wheel(common::kWheelJointNames[w]);
    const int body = model.FindJoint(wheel);
    if (body < 0) throw wbc::ConfigError("wbcd-log: no wheel joint " + wheel);
    // robot_state_t.q is in the model's joint (velocity) order, after the 7 base coordinates.
    wheel_joint_[w] = model.bodies()[static_cast<std::size_t>(body)].q_index - 7;
  }
  effort_ = model.JointEffortLimits();
}

LogReplay::~LogReplay() = default;

void LogReplay::StartMission(const Eigen::VectorXd& q, RecordSink* sink) {
  sim::ReportSetup setup;
  if (scenario_ == nullptr) {
    setup.mission = "unknown";
    setup.phase_names = {"run"};
  } else {
    // The mission's start as wbcd-planner takes it: the robot in the first ACTIVE state.
    wbc::ForwardKinematics(model_, q, &ws_);
    const wbc::RigidTransform X_WE0 = wbc::FramePose(model_, ws_, ee_frame_);
    planner::Path path;
    path.drive = scenario_->drive;
    path.p_WB0 = q.head<3>();
    const planner::Pose ee0_rel{X_WE0.translation() - path.p_WB0,
                                Eigen::Quaterniond(X_WE0.rotation())};
    plan_ = sim::MakeArmPlan(*scenario_, path, ee0_rel);
    setup.mission = sim::ToString(scenario_->mission);
    setup.phase_names = plan_->PhaseNames();
    setup.contact_window = plan_->ContactWindow();
    setup.wall_force_min_n = scenario_->wall_force_min_n;
    setup.wall_force_max_n = scenario_->wall_force_max_n;
  }
  sink->Begin(setup);
}

void LogReplay::FillRecord(const Eigen::VectorXd& q, double t, const reference_t& ref,
                           sim::TickRecord* rec) {
  // The same quantities as sim::ClosedLoop::Step records, from the logged (estimated) state.
  rec->t_s = t;
  rec->phase = plan_ ? plan_->PhaseAt(t) : 0;
  rec->p_WG = wbc::ComputeCenterOfMass(model_, q, wbc::BodySubset::kQuadruped, &ws_);
  wbc::ForwardKinematics(model_, q, &ws_);
  const wbc::RigidTransform X_WE = wbc::FramePose(model_, ws_, ee_frame_);
  rec->p_WE = X_WE.translation();
  const Eigen::Matrix3d R = Eigen::Quaterniond(q.segment<4>(3)).normalized().toRotationMatrix();
  const Eigen::Vector3d p_WB = q.head<3>();
  rec->rpy = sim::RollPitchYaw(R);
  rec->base_z_m = p_WB.z();
  rec->tilt_rad = std::acos(std::clamp(R(2, 2), -1.0, 1.0));
  rec->p_BE = R.transpose() * (rec->p_WE - p_WB);
  rec->rpy_BE = sim::RollPitchYaw(R.transpose() * X_WE.rotation());

  // The reference in use: the latest one in the log (the daemon may have rejected it; the log
  // cannot tell which one it accepted).
  rec->p_WG_ref = In(ref.p_WG);
  rec->p_WE_ref = In(ref.p_WE);
  rec->q_wheel_ref = In(ref.q_wheel);
  const Eigen::Matrix3d R_WE_ref =
      Eigen::Quaterniond(In(ref.quat_WE_xyzw)).normalized().toRotationMatrix();
  rec->ee_rot_err_rad = wbc::RotationError(R_WE_ref, X_WE.rotation()).norm();
  rec->p_BE_ref = R.transpose() * (rec->p_WE_ref - p_WB);
  rec->rpy_BE_ref = sim::RollPitchYaw(R.transpose() * R_WE_ref);
  // The hand's force row as asked (an unknown mode, which the daemon refuses, as none). The push
  // it met is not in the log (no wrist sensor, no contact data): 0, and the summary's push
  // metrics are null (AddLogSection).
  const bool known_mode = ref.hand_force_mode == reference_t::HAND_FORCE_REGULATE ||
                          ref.hand_force_mode == reference_t::HAND_FORCE_LIMIT;
  rec->hand_force_mode = known_mode ? ref.hand_force_mode : reference_t::HAND_FORCE_NONE;
  rec->hand_force_cmd_n = known_mode ? ref.hand_force_n : 0.0;
  rec->hand_push_n = 0.0;
}

// One Run over one log: the latest decoded reference and status, the record of the latest state
// (pending until the next state, so that the status of its own tick, which the daemon publishes
// right after the state, still applies to it) and the counts.
class LogReplay::Pass {
 public:
  Pass(LogReplay* replay, RecordSink* sink, std::FILE* warnings)
      : replay_(*replay),
        ch_(replay->config_.lcm),
        sink_(sink),
        warnings_(warnings),
        q_(replay->model_.NeutralConfiguration()) {
    for (const std::string* c : {&ch_.state_channel, &ch_.reference_channel, &ch_.status_channel,
                                 &ch_.hal_status_channel, &ch_.command_channel}) {
      stats_.undecodable_by_channel[*c] = 0;
    }
  }

  void OnEvent(const lcm::LogEvent& ev) {
    if (stats_.events == 0) stats_.first_timestamp_us = ev.timestamp;
    stats_.last_timestamp_us = ev.timestamp;
    ++stats_.events;
    if (ev.channel == ch_.reference_channel) {
      OnReference(ev);
    } else if (ev.channel == ch_.status_channel) {
      OnStatus(ev);
    } else if (ev.channel == ch_.state_channel) {
      OnState(ev);
    } else {
      ++stats_.other_events;
      // Not replayed, but a message that does not decode is counted like any other.
      if (ev.channel == ch_.hal_status_channel) {
        if (Decode(ev, &hal_status_in_)) ++stats_.hal_statuses;
      } else if (ev.channel == ch_.command_channel) {
        if (Decode(ev, &command_in_)) ++stats_.commands;
      }
    }
  }

  /// Hands the record of the latest state to the sink (after the last event, or at a new state).
  void Flush() {
    if (!pending_) return;
    if (pending_has_status_) ++stats_.states_with_own_status;
    if (!pending_has_status_ && !pending_held_) ++stats_.states_without_status;
    sink_->Add(rec_);
    ++stats_.records;
    stats_.mission_s = rec_.t_s;
    pending_ = false;
  }

  LogStats& stats() noexcept { return stats_; }

 private:
  // Decodes `ev` as T; on failure counts and warns (fingerprint mismatch, truncation and a bad
  // length field all make the generated decode() return a negative length; an exception out of
  // it is a failure too).
  template <typename T>
  bool Decode(const lcm::LogEvent& ev, T* msg) {
    if (DecodeLcm(ev.data, static_cast<std::uint32_t>(std::max(ev.datalen, 0)), msg)) return true;
    const std::string type = std::string("wbcd.") + T::getTypeName();
    ++stats_.undecodable;
    ++stats_.undecodable_by_channel[ev.channel];
    if (stats_.failures.size() < LogStats::kMaxListedFailures) {
      stats_.failures.push_back({ev.eventnum, ev.channel, type});
    }
    if (warnings_ != nullptr) {
      std::fprintf(warnings_,
                   "wbcd-log: warning: event %lld on %s (%d bytes) does not decode as %s (wrong "
                   "fingerprint, truncated or malformed): skipped\n",
                   static_cast<long long>(ev.eventnum), ev.channel.c_str(), ev.datalen,
                   type.c_str());
    }
    return false;
  }

  // Decoded into scratch messages first: a decode that fails half-way must not leave a half
  // overwritten reference or status in use.
  void OnReference(const lcm::LogEvent& ev) {
    if (!Decode(ev, &reference_in_)) return;
    std::swap(reference_, reference_in_);
    have_reference_ = true;
    ++stats_.references;
  }

  void OnStatus(const lcm::LogEvent& ev) {
    if (!Decode(ev, &status_in_)) return;
    std::swap(status_, status_in_);
    have_status_ = true;
    ++stats_.statuses;
    stats_.controller_hand_force_ticks = status_.hand_force_ticks;
    if (pending_ && status_.tick == pending_tick_) {
      ApplyStatus(status_, &rec_);
      pending_has_status_ = true;
    }
  }

  void OnState(const lcm::LogEvent& ev) {
    if (!Decode(ev, &state_)) return;
    ++stats_.states;
    Flush();
    CountTick();
    ConfigurationFromLcm(state_, &q_);
    if (!InMission()) return;
    const double t = DifferenceUs(state_.utime, stats_.mission_start_utime) * 1e-6;
    replay_.FillRecord(q_, t, reference_, &rec_);
    FillFromState();
    HoldStatus();
  }

  // The tick counter (the log should hold every tick) and the mode.
  void CountTick() {
    if (stats_.tick_last >= 0) {
      const std::int64_t step = SaturatingSub(state_.tick, stats_.tick_last);
      if (step > 1) {
        ++stats_.tick_gaps;
        stats_.ticks_missing = SaturatingAdd(stats_.ticks_missing, step - 1);
        if (step - 1 > stats_.tick_gap_max) {
          stats_.tick_gap_max = step - 1;
          stats_.tick_gap_max_after = stats_.tick_last;
        }
      } else if (step < 1) {
        ++stats_.tick_not_increasing;
      }
    } else {
      stats_.tick_first = state_.tick;
    }
    stats_.tick_last = state_.tick;
    const int mode = state_.mode;
    if (mode >= 0 && mode < 6) ++stats_.mode_ticks[mode];
  }

  // Whether the state gets a record: the mission starts at the first ACTIVE state; it is what
  // the controller did, so DAMPING, FAULT and the rest after (or between) ACTIVE spans, such as
  // the shutdown's damping, are counted, not reported; and a state needs a reference.
  bool InMission() {
    if (!started_) {
      if (state_.mode != wbc_status_t::MODE_ACTIVE) {
        ++stats_.states_before_mission;
        return false;
      }
      started_ = true;
      stats_.mission_start_utime = state_.utime;
      replay_.StartMission(q_, sink_);
    }
    if (state_.mode != wbc_status_t::MODE_ACTIVE) {
      ++stats_.states_not_active;
      return false;
    }
    if (!have_reference_) {
      ++stats_.states_without_reference;
      return false;
    }
    return true;
  }

  // The wheels, contact forces and torques of the record, from the state.
  void FillFromState() {
    rec_.wheels_in_contact = 0;
    for (std::size_t w = 0; w < sim::kNumWheels; ++w) {
      rec_.q_wheel(static_cast<int>(w)) = state_.q[replay_.wheel_joint_[w]];
      // No force sensor on the wheels: the QP's predicted contact force, z in W [N].
      rec_.normal_force_n[w] = state_.f_contact_W[w][2];
      if (state_.wheel_in_contact[w]) ++rec_.wheels_in_contact;
    }
    // Simulator truth, not in the log (docs/logging.md).
    rec_.door_angle_rad = 0.0;
    rec_.ee_in_contact = false;
    rec_.ee_normal_force_n = 0.0;
    rec_.ee_contact_object = 0;

    bool at_limit = false;
    for (int i = 0; i < robot_state_t::NUM_JOINTS; ++i) {
      // tau_commanded is after the clamp: a torque at its effort limit was clamped.
      if (std::abs(state_.tau_commanded[i]) >= replay_.effort_(i) * (1.0 - 1e-9)) at_limit = true;
    }
    if (at_limit) ++stats_.torque_limit_ticks;
  }

  // Until a status of this tick follows: the latest one (sample and hold), or defaults. The
  // record is pending until the next state.
  void HoldStatus() {
    if (have_status_) {
      ApplyStatus(status_, &rec_);
    } else {
      rec_.status = wbc::ControllerStatus::kOk;
      rec_.qp_status = wbc::qp::QpStatus::kOptimal;
      rec_.qp_iterations = 0;
      rec_.qp_time_s = 0.0;
      rec_.tick_s = 0.0;
    }
    pending_ = true;
    pending_held_ = have_status_;
    pending_has_status_ = have_status_ && status_.tick == state_.tick;
    pending_tick_ = state_.tick;
  }

  LogReplay& replay_;
  const LcmConfig& ch_;
  RecordSink* sink_;
  std::FILE* warnings_;
  LogStats stats_;
  robot_state_t state_{};
  reference_t reference_{}, reference_in_{};
  wbc_status_t status_{}, status_in_{};
  hal_status_t hal_status_in_{};  // checked only
  command_t command_in_{};        // checked only
  bool have_reference_ = false, have_status_ = false, started_ = false;
  Eigen::VectorXd q_;
  sim::TickRecord rec_;
  bool pending_ = false, pending_has_status_ = false, pending_held_ = false;
  std::int64_t pending_tick_ = 0;
};

LogStats LogReplay::Run(const std::string& path, RecordSink* sink, std::FILE* warnings) {
  return Run(std::vector<std::string>{path}, sink, warnings);
}

namespace {

// One log of a merged replay: its file and the event read next (null at its end).
struct LogCursor {
  std::string path;
  std::unique_ptr<lcm::LogFile> file;
  const lcm::LogEvent* next = nullptr;
  long good_end = 0;  // file offset after the last complete event [bytes]

  void Advance() {
    next = file->readNextEvent();
    std::FILE* fp = file->getFilePtr();
    if (next != nullptr && fp != nullptr) good_end = std::ftell(fp);
  }
};

}  // namespace

LogStats LogReplay::Run(const std::vector<std::string>& paths, RecordSink* sink,
                        std::FILE* warnings) {
  std::vector<LogCursor> logs(paths.size());
  for (std::size_t i = 0; i < paths.size(); ++i) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(paths[i], ec)) {
      throw wbc::ConfigError(paths[i] + ": no such log file");
    }
    logs[i].path = paths[i];
    logs[i].file = std::make_unique<lcm::LogFile>(paths[i], "r");
    if (!logs[i].file->good()) throw wbc::ConfigError(paths[i] + ": cannot open the LCM log");
    logs[i].Advance();
  }
  // The logs of the state and of the inputs (docs/daemon.md, "LCM URLs") merged by the loggers'
  // receive time, one wall clock of one host; on a tie the earlier file first (the state's).
  Pass pass(this, sink, warnings);
  for (;;) {
    LogCursor* first = nullptr;
    for (LogCursor& c : logs) {
      if (c.next != nullptr && (first == nullptr || c.next->timestamp < first->next->timestamp)) {
        first = &c;
      }
    }
    if (first == nullptr) break;
    pass.OnEvent(*first->next);
    first->Advance();
  }
  pass.Flush();
  LogStats stats = std::move(pass.stats());
  for (const LogCursor& c : logs) {
    LogStats one;
    one.events = stats.events;
    CountTrailingBytes(c.path, c.good_end, &one, warnings);
    stats.trailing_bytes += one.trailing_bytes;
  }
  return stats;
}

std::string AddLogSection(const std::string& summary, const LogStats& s,
                          const std::vector<std::string>& log_paths) {
  nlohmann::json j = nlohmann::json::parse(summary);
  // Made from simulator truth that the log does not carry: unknown, not zero.
  const char* unknown[] = {"door_max_angle_rad",        "ee_contact_fraction",
                           "wall_contact_fraction",     "wall_force_min_n",
                           "wall_force_max_n",          "wall_force_mean_n",
                           "hand_force_rms_err_n",      "hand_push_max_n",
                           "hand_push_sustained_max_n", "realtime_factor_with_logging"};
  for (const char* key : unknown) {
    if (j.contains(key)) j[key] = nullptr;
  }
  nlohmann::json l;
  l["file"] = log_paths.empty() ? std::string() : log_paths.front();
  if (log_paths.size() > 1) l["input_file"] = log_paths[1];
  l["events"] = s.events;
  l["robot_state_t"] = s.states;
  l["reference_t"] = s.references;
  l["wbc_status_t"] = s.statuses;
  l["hal_status_t"] = s.hal_statuses;
  l["command_t"] = s.commands;
  l["other_events"] = s.other_events;
  l["undecodable"] = s.undecodable;
  nlohmann::json by_channel = nlohmann::json::object();
  for (const auto& [channel, n] : s.undecodable_by_channel) by_channel[channel] = n;
  l["undecodable_by_channel"] = by_channel;
  nlohmann::json failures = nlohmann::json::array();
  for (const DecodeFailure& f : s.failures) {
    failures.push_back({{"event", f.event}, {"channel", f.channel}, {"type", f.type}});
  }
  l["undecodable_events"] = failures;
  l["trailing_bytes"] = s.trailing_bytes;
  l["tick_first"] = s.tick_first;
  l["tick_last"] = s.tick_last;
  l["tick_gaps"] = s.tick_gaps;
  l["ticks_missing"] = s.ticks_missing;
  l["tick_gap_max"] = s.tick_gap_max;
  l["tick_gap_max_after_tick"] =
      s.tick_gap_max_after >= 0 ? nlohmann::json(s.tick_gap_max_after) : nlohmann::json(nullptr);
  l["tick_not_increasing"] = s.tick_not_increasing;
  const std::int64_t span = SaturatingAdd(SaturatingSub(s.tick_last, s.tick_first), 1);
  l["tick_drop_fraction"] =
      span > 0 ? static_cast<double>(s.ticks_missing) / static_cast<double>(span) : 0.0;
  const char* modes[] = {"INIT", "STANDBY", "ACTIVE", "DAMPING", "FAULT", "ESTOP"};
  nlohmann::json mode_ticks = nlohmann::json::object();
  for (int m = 0; m < 6; ++m) mode_ticks[modes[m]] = s.mode_ticks[m];
  l["mode_ticks"] = mode_ticks;
  l["states_not_active"] = s.states_not_active;
  l["states_before_mission"] = s.states_before_mission;
  l["states_without_reference"] = s.states_without_reference;
  l["states_without_status"] = s.states_without_status;
  l["states_with_own_status"] = s.states_with_own_status;
  l["mission_start_utime_us"] = s.mission_start_utime;
  l["wall_span_s"] = DifferenceUs(s.last_timestamp_us, s.first_timestamp_us) * 1e-6;
  l["not_in_log"] = {"door_angle", "ee_contact", "ee_object",
                     "ee_fn",      "hand_push",  "torque_limit_violations"};
  l["controller_hand_force_ticks"] = s.controller_hand_force_ticks;
  l["wheel_normal_force"] =
      "QP-predicted contact force (robot_state_t.f_contact_W z), not measured";
  // The log has the commanded (clamped) torque only, not what the controller wanted: a clamp
  // cannot be told from a QP solution on its torque bound. So the violations are unknown here
  // and the ticks at a limit are given (wbcd-sim's torque_at_limit_ticks).
  j["torque_limit_violations"] = nullptr;
  j["torque_at_limit_ticks"] = s.torque_limit_ticks;
  j["log"] = l;
  // A channel name or path that is not UTF-8 is written with U+FFFD, not thrown at.
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace wbcd::log
