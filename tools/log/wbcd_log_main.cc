// wbcd-log LOG [INPUT_LOG] --out DIR [--config FILE] [--scenario SCENARIO.yaml]
//
// Turns an LCM log of wbcd (lcm-logger's file, e.g. /var/log/wbcd/wbcd.lcmlog.0 from
// wbcd-logger.service, and the inputs' log of the same run from wbcd-input-logger.service,
// merged by receive time: docs/daemon.md, "LCM URLs") into the outputs of wbcd-sim:
// DIR/timeseries.csv, DIR/summary.json with a "log" section (events per channel, undecodable
// events, tick-counter gaps) and the Fig. 6 plots (docs/logging.md lists what the log cannot give).
// Reads the file only, no network.
//
// --config: the daemon's configuration (channel names, the model for the CoM and the end
// effector); default /etc/wbcd/wbcd.yaml, the one wbcd.service runs with. --scenario: the
// mission the planner ran (its phases and contact window); without it one phase "run".
// Exit (docs/tools.md) 0 when the log was read (also with undecodable events or tick gaps: see
// summary.json; no event's content ends the run); 1 on a bad configuration, a missing or
// unreadable log or an output that cannot be written; 2 on a bad command line (one line on
// stderr).

#include <cstdio>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/command_line.h"
#include "daemon/config/config.h"
#include "scenario/scenario.h"
#include "tools/log/log_replay.h"
#include "tools/sim/sim_report.h"
#include "wbc/errors.h"

namespace {

constexpr const char* kDefaultConfig = "/etc/wbcd/wbcd.yaml";

// SimReport, made when the mission starts (its setup comes from the first ACTIVE state).
class ReportSink final : public wbcd::log::RecordSink {
 public:
  explicit ReportSink(std::string dir) : dir_(std::move(dir)) {}
  void Begin(const wbcd::sim::ReportSetup& setup) override {
    report_ = std::make_unique<wbcd::sim::SimReport>(dir_, setup);
  }
  void Add(const wbcd::sim::TickRecord& record) override { report_->Add(record); }
  wbcd::sim::SimReport* report() { return report_.get(); }

 private:
  std::string dir_;
  std::unique_ptr<wbcd::sim::SimReport> report_;
};

int Run(int argc, char** argv) {
  std::vector<std::string> log_paths;
  std::string log_path, input_log_path;
  std::string out_dir, config_path = kDefaultConfig, scenario_path;
  wbcd::cli::CommandLine line(
      "wbcd-log", "LOG [INPUT_LOG] --out DIR [--config FILE] [--scenario SCENARIO.yaml]",
      "Turns an LCM log of wbcd (lcm-logger's file, e.g. /var/log/wbcd/wbcd.lcmlog.0) into "
      "wbcd-sim's outputs: DIR/timeseries.csv, DIR/summary.json with a \"log\" section (events "
      "per channel, undecodable events, tick-counter gaps) and the Fig. 6 plots "
      "(docs/logging.md). Reads the files only, no network.");
  line.Positional("LOG", &log_path, "the LCM log of the daemon's outputs");
  line.Positional("INPUT_LOG", &input_log_path,
                  "the inputs' log of the same run (wbcd-input-logger.service), merged by "
                  "receive time (docs/daemon.md, \"LCM URLs\"); default: none",
                  false);
  line.Text("--out", "DIR", &out_dir, "the output directory (created when missing)");
  line.Require("--out");
  line.Text("--config", "FILE", &config_path,
            std::string("the daemon's configuration (channel names, the model); default ") +
                kDefaultConfig + ", the one wbcd.service runs with");
  line.Text("--scenario", "SCENARIO.yaml", &scenario_path,
            "the mission the planner ran (its phases and contact window); default: one phase "
            "\"run\"");
  line.Epilog(
      "exit status: 0 when the log was read (also with undecodable events or tick gaps: see "
      "summary.json); 1 for a bad configuration, a missing or unreadable log or an output that "
      "cannot be written; 2 for a bad command line.");
  if (line.Parse(argc, argv) != wbcd::cli::Outcome::kRun) return 0;
  log_paths.push_back(log_path);
  if (!input_log_path.empty()) log_paths.push_back(input_log_path);

  const wbcd::LoadedRobot robot = wbcd::LoadConfigAndModel(config_path);
  std::optional<wbcd::sim::Scenario> scenario;
  if (!scenario_path.empty()) scenario = wbcd::sim::LoadScenario(scenario_path, {});

  wbcd::log::LogReplay replay(robot.model, robot.config, scenario ? &*scenario : nullptr);
  ReportSink sink(out_dir);
  const wbcd::log::LogStats stats = replay.Run(log_paths, &sink, stderr);
  if (sink.report() == nullptr) {
    // No ACTIVE state: nothing to plot, but the log facts still go into summary.json.
    std::fprintf(stderr, "wbcd-log: warning: no robot_state_t in MODE_ACTIVE on %s: no mission\n",
                 robot.config.lcm.state_channel.c_str());
    wbcd::sim::ReportSetup none;
    none.mission = "unknown";
    none.phase_names = {"run"};
    sink.Begin(none);
  }
  // wall_s = 0: the "with logging" real-time factor of wbcd-sim has no meaning here (null).
  // The mission time the records cover, as wbcd-sim counts it: up to the end of the last tick.
  const double covered_s =
      stats.records > 0 ? stats.mission_s + robot.config.control_period_s : 0.0;
  const std::string summary = sink.report()->Finish(covered_s, 0.0, stats.torque_limit_ticks,
                                                    scenario ? scenario->file : "");
  const std::string text = wbcd::log::AddLogSection(summary, stats, log_paths);
  const std::string path = out_dir + "/summary.json";
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw wbc::ConfigError(path + ": cannot open for writing");
  std::fputs(text.c_str(), f);
  std::fclose(f);
  std::fputs(text.c_str(), stdout);
  if (stats.tick_gaps > 0) {
    std::fprintf(stderr,
                 "wbcd-log: warning: %lld gaps in the tick counter of %s, %lld ticks missing, "
                 "the largest %lld after tick %lld\n",
                 static_cast<long long>(stats.tick_gaps), robot.config.lcm.state_channel.c_str(),
                 static_cast<long long>(stats.ticks_missing),
                 static_cast<long long>(stats.tick_gap_max),
                 static_cast<long long>(stats.tick_gap_max_after));
  }
  if (stats.undecodable > 0) {
    // Each one had its own warning above; this is the count per channel, as in summary.json.
    std::string per_channel;
    for (const auto& [channel, n] : stats.undecodable_by_channel) {
      if (n == 0) continue;
      if (!per_channel.empty()) per_channel += ", ";
      per_channel += channel + " " + std::to_string(n);
    }
    std::fprintf(stderr, "wbcd-log: warning: %lld undecodable events skipped: %s\n",
                 static_cast<long long>(stats.undecodable), per_channel.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return wbcd::cli::Main("wbcd-log", [&] { return Run(argc, argv); });
}
