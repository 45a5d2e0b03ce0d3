#pragma once
// LogReplay: an LCM log of wbcd (lcm-logger's file, read with lcm::LogFile, no network) turned
// into the per-tick records of wbcd-sim's report (sim::TickRecord), so that wbcd-log writes the
// same timeseries.csv, summary.json and plots as wbcd-sim through sim::SimReport.
//
// Pairing: every robot_state_t (config lcm.channels.state) is paired with the latest reference_t
// before it in the log, and with the wbc_status_t of its own tick when one follows it before the
// next state (the daemon publishes a status right after its state), else the latest one before
// it (sample and hold: the daemon publishes the status at lcm.status_rate_hz, 100 Hz, so QP and
// timing fields repeat for ~10 ticks).
//
// Mission time is the robot's clock as in wbcd-planner: t = robot_state_t.utime minus the utime
// of the first state in MODE_ACTIVE [s]. States before it are counted, not reported. The
// scenario (optional) gives the mission's name, phases, contact window and wall force band; its
// end-effector plan is rebuilt from the first ACTIVE state, as wbcd-planner builds it.
//
// What the log cannot give (simulator truth, docs/logging.md): the door angle, the end
// effector's contact (flag, object, normal force) and the measured wheel normal forces. The
// records carry 0 for the first three, and the controller's QP-predicted contact force (z in W)
// for the wheels; summary.json sets the metrics made from them to null (log.not_in_log).
//
// Robustness: every message on the five wbcd channels of the configuration is decoded with
// DecodeLcm (lcmtypes/decode.h: noexcept, a throwing decoder counts as a failure), also the
// hal_status_t and command_t that the replay does not use otherwise. One that does not decode
// (wrong fingerprint, truncated, a bad string or array length) is counted per channel and
// skipped with a warning naming the channel and the event number; events on other channels are
// counted; a log that ends inside an event (a logger killed mid-write) is reported as trailing
// bytes. Nothing in a log makes the replay throw.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <wbcd/reference_t.hpp>

#include "daemon/config/config.h"
#include "planner/end_effector_plan.h"
#include "scenario/closed_loop.h"
#include "scenario/scenario.h"
#include "tools/sim/sim_report.h"
#include "wbc/dynamics/workspace.h"
#include "wbc/model.h"

namespace wbcd::log {

/// One undecodable event.
struct DecodeFailure {
  std::int64_t event = 0;  ///< lcm::LogEvent::eventnum [-]
  std::string channel;
  std::string type;  ///< the type the channel should carry, e.g. "wbcd.robot_state_t"
};

/// What the log held, beyond the records: for summary.json's "log" section.
struct LogStats {
  std::int64_t events = 0;                                ///< events read from the file [-]
  std::int64_t states = 0, references = 0, statuses = 0;  ///< decoded, per channel [-]
  std::int64_t hal_statuses = 0, commands = 0;  ///< decoded (checked only, not replayed) [-]
  /// Events on channels other than the three the ticks are rebuilt from (state, reference,
  /// status): the hal_status and command channels included, decodable or not [-].
  std::int64_t other_events = 0;
  std::int64_t undecodable = 0;  ///< events on our five channels that did not decode [-]
  /// `undecodable` per channel: every one of the five channels of the configuration, 0 too.
  std::map<std::string, std::int64_t> undecodable_by_channel;
  /// The first kMaxListedFailures of them (all are counted in `undecodable`).
  std::vector<DecodeFailure> failures;
  static constexpr std::size_t kMaxListedFailures = 20;

  /// robot_state_t.tick: first and last seen, and the gaps between consecutive states. A gap is
  /// a step of more than 1 (the log must hold every tick); its size is the number of
  /// ticks missing in it.
  std::int64_t tick_first = -1, tick_last = -1;
  std::int64_t tick_gaps = 0;            ///< gaps [-]
  std::int64_t ticks_missing = 0;        ///< missing ticks, all gaps together [-]
  std::int64_t tick_gap_max = 0;         ///< missing ticks in the largest gap [-]
  std::int64_t tick_gap_max_after = -1;  ///< the last tick before the largest gap [-]
  std::int64_t tick_not_increasing = 0;  ///< a tick not above the previous one (restart) [-]

  std::int64_t mode_ticks[6] = {};            ///< states per wbc_status_t.MODE_* [-]
  std::int64_t states_before_mission = 0;     ///< before the first ACTIVE state [-]
  std::int64_t states_not_active = 0;         ///< after it, not in ACTIVE: not reported [-]
  std::int64_t states_without_reference = 0;  ///< in the mission, no reference yet: skipped [-]
  std::int64_t states_without_status = 0;     ///< no wbc_status_t yet: QP fields default [-]
  std::int64_t states_with_own_status = 0;    ///< paired with the wbc_status_t of their tick [-]
  std::int64_t records = 0;                   ///< records handed to the sink [-]
  std::int64_t torque_limit_ticks = 0;        ///< a commanded torque at its effort limit [-]
  std::int64_t mission_start_utime = -1;      ///< robot_state_t.utime of t = 0 [us]
  double mission_s = 0.0;                     ///< t of the last record [s]
  std::int64_t first_timestamp_us = 0;        ///< logger's receive time, first event [us]
  std::int64_t last_timestamp_us = 0;         ///< and last event [us, wall clock]
  std::int64_t trailing_bytes = 0;  ///< bytes after the last complete event (a cut log) [-]
  /// wbc_status_t.hand_force_ticks of the last status: the ticks the daemon's controller ran
  /// with the hand's force row on (-1 without a status) [-].
  std::int64_t controller_hand_force_ticks = -1;
};

/// Where the records go: Begin once, when the mission starts (the report's setup is known only
/// then), then Add per tick.
class RecordSink {
 public:
  virtual ~RecordSink() = default;
  virtual void Begin(const sim::ReportSetup& setup) = 0;
  virtual void Add(const sim::TickRecord& record) = 0;
};

class LogReplay {
 public:
  /// Keeps `model`, `config` and `scenario` (null: no mission knowledge; the report then has
  /// one phase "run" and mission "unknown"). Throws wbc::ConfigError for a model without the
  /// end-effector frame or wheel joints of the configuration.
  LogReplay(const wbc::Model& model, const Config& config, const sim::Scenario* scenario);
  ~LogReplay();

  /// Reads the log at `path`, calls `sink`, prints warnings to `warnings`. Throws
  /// wbc::ConfigError if the file cannot be opened; never for its content.
  LogStats Run(const std::string& path, RecordSink* sink, std::FILE* warnings);
  /// Several logs of one run (the state's and the inputs', docs/daemon.md "LCM URLs") read as
  /// one, in the order of the loggers' receive times.
  LogStats Run(const std::vector<std::string>& paths, RecordSink* sink, std::FILE* warnings);

 private:
  class Pass;  // the state of one Run (log_replay.cc)

  void StartMission(const Eigen::VectorXd& q, RecordSink* sink);
  void FillRecord(const Eigen::VectorXd& q, double t, const reference_t& ref, sim::TickRecord* rec);

  const wbc::Model& model_;
  const Config& config_;
  const sim::Scenario* scenario_;
  wbc::Workspace ws_;
  int ee_frame_ = -1;
  std::array<int, sim::kNumWheels> wheel_joint_{};  // index into robot_state_t.q
  Eigen::VectorXd effort_;                          // na [N m]
  std::unique_ptr<planner::EndEffectorPlan> plan_;  // null without a scenario
};

/// summary.json's "log" section and the not-reconstructable metrics set to null: `summary` is
/// the text SimReport::Finish returned. Returns the new text.
/// `log_paths`: the state's log, then the inputs' if there was one ("file", "input_file").
std::string AddLogSection(const std::string& summary, const LogStats& stats,
                          const std::vector<std::string>& log_paths);

}  // namespace wbcd::log
