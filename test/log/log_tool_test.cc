// wbcd-log, run as a user would, on LCM logs this test writes itself with lcm::LogFile (no
// network): a 1.5 s drive of sim::ClosedLoop (the loop wbcd-sim runs, config/wbcd.yaml) is
// reported once by SimReport directly, as wbcd-sim does, and once through a log holding, per
// tick, the reference_t in use, the robot_state_t the daemon would publish and a wbc_status_t
// (plus 5 STANDBY ticks before the mission and a hal_status_t on a channel wbcd-log does not
// read). wbcd-log must reproduce the CSV and the metrics; a corrupted event, a tick gap, a log
// cut mid-event and a missing file must be reported as such.

#include <gtest/gtest.h>
#include <unistd.h>

#include <lcm/lcm-cpp.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <wbcd/hal_status_t.hpp>
#include <wbcd/reference_t.hpp>
#include <wbcd/robot_state_t.hpp>
#include <wbcd/wbc_status_t.hpp>

#include "daemon/config/config.h"
#include "sim_backend/closed_loop.h"
#include "test/support/run_tool.h"
#include "tools/sim/sim_report.h"

namespace {

namespace fs = std::filesystem;
using wbcd::test::ToolRun;

const std::string kConfig = std::string(WBCD_SOURCE_DIR) + "/config/wbcd.yaml";
const std::string kDrive = std::string(WBCD_SOURCE_DIR) + "/config/scenarios/drive.yaml";
const std::string kDoor = std::string(WBCD_SOURCE_DIR) + "/config/scenarios/door.yaml";
constexpr int kTicks = 1500;                        // 1.5 s at 1 kHz
constexpr int kStandbyTicks = 5;                    // before the mission: counted, not reported
constexpr std::int64_t kClockOffsetUs = 1'000'000;  // robot clock at the mission start [us]
// Wall-clock receive time of the first event, as lcm-logger stamps it [us since the epoch].
constexpr std::int64_t kWallStartUs = 1'800'000'000'000'000;

fs::path TempRoot() {
  return fs::temp_directory_path() / ("wbcd_log_tool_test_" + std::to_string(getpid()));
}

class TempRootCleanUp : public ::testing::Environment {
 public:
  void TearDown() override { fs::remove_all(TempRoot()); }
};
[[maybe_unused]] ::testing::Environment* const kCleanUp =
    ::testing::AddGlobalTestEnvironment(new TempRootCleanUp);

std::string TempDir(const std::string& name) {
  const fs::path dir = TempRoot() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

ToolRun RunLog(const std::string& args) {
  return wbcd::test::RunCommand(std::string(WBCD_LOG_TOOL) + " " + args);
}

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string f;
  while (std::getline(s, f, ',')) out.push_back(f);
  return out;
}

Csv ReadCsv(const std::string& path) {
  Csv c;
  std::ifstream in(path);
  std::string line;
  if (std::getline(in, line)) c.header = Split(line);
  while (std::getline(in, line)) c.rows.push_back(Split(line));
  return c;
}

// One logged event.
struct Event {
  std::string channel;
  std::int64_t timestamp_us = 0;
  std::vector<std::uint8_t> data;
};

template <typename T>
Event Encode(const std::string& channel, std::int64_t timestamp_us, const T& msg) {
  Event e{channel, timestamp_us, std::vector<std::uint8_t>(msg.getEncodedSize())};
  msg.encode(e.data.data(), 0, static_cast<int>(e.data.size()));
  return e;
}

void WriteLog(const std::string& path, const std::vector<Event>& events) {
  lcm::LogFile log(path, "w");
  ASSERT_TRUE(log.good()) << path;
  for (const Event& e : events) {
    lcm::LogEvent ev;
    ev.eventnum = 0;  // lcm_eventlog numbers the events itself
    ev.timestamp = e.timestamp_us;
    ev.channel = e.channel;
    ev.datalen = static_cast<std::int32_t>(e.data.size());
    ev.data = const_cast<std::uint8_t*>(e.data.data());
    ASSERT_EQ(log.writeEvent(&ev), 0);
  }
}

// The drive, reported by SimReport into DIR "sim", and its events.
struct DriveRun {
  std::string sim_dir;
  std::vector<Event> events;
  std::int64_t clamps = 0;
};

const DriveRun& Drive() {
  static const DriveRun run = [] {
    DriveRun r;
    const wbcd::LoadedRobot robot = wbcd::LoadConfigAndModel(kConfig);
    const wbc::Model& model = robot.model;
    const wbcd::LcmConfig& ch = robot.config.lcm;
    wbcd::sim::ClosedLoopSetup setup;
    setup.controller.config = robot.config.controller;
    setup.controller.wheel_radius_m = robot.config.robot.wheel_radius_m;
    setup.controller.end_effector_frame = robot.config.robot.end_effector_frame;
    setup.controller.control_period_s = robot.config.control_period_s;
    setup.nominal_posture = robot.config.robot.nominal_posture;
    setup.backend.initial_q = model.NeutralConfiguration();
    setup.backend.initial_q(2) = 0.5785;  // standing base height, docs/robot-model.md [m]
    setup.backend.initial_q.tail(model.num_joints()) = robot.config.robot.nominal_posture;
    setup.backend.world.time_step_s = robot.config.control_period_s;
    setup.backend.world.wheel_radius_m = robot.config.robot.wheel_radius_m;
    setup.drive.speed_m_s = 1.0;  // config/scenarios/drive.yaml's profile
    setup.drive.accel_m_s2 = 0.5;
    wbcd::sim::ClosedLoop loop(model, setup);

    wbcd::sim::ReportSetup report_setup;
    report_setup.phase_names = loop.mission().plan().PhaseNames();
    report_setup.contact_window = loop.mission().plan().ContactWindow();
    report_setup.mission = "drive";
    r.sim_dir = TempDir("sim");
    wbcd::sim::SimReport report(r.sim_dir, report_setup);

    Eigen::VectorXd q(model.nq()), v(model.nv());
    wbcd::robot_state_t state{};
    wbcd::reference_t ref{};
    ref.validity_us = 50000;
    wbcd::wbc_status_t status{};
    status.num_tasks = 0;
    wbcd::hal_status_t hal{};
    std::int64_t wall = kWallStartUs;
    wbcd::sim::TickRecord rec;
    for (int k = -kStandbyTicks; k < kTicks; ++k) {
      // The state the controller reads in this tick (ideal sensors: the true one).
      loop.backend().world().GetState(&q, &v);
      for (int w = 0; w < 4; ++w) {
        state.wheel_in_contact[w] =
            loop.backend().world().wheel_contacts()[static_cast<std::size_t>(w)].in_contact;
      }
      const std::int64_t utime = kClockOffsetUs + static_cast<std::int64_t>(k) * 1000;
      state.utime = utime;
      state.tick = k + kStandbyTicks;
      for (int i = 0; i < 3; ++i) {
        state.p_WB[i] = q(i);
        state.w_WB_B[i] = v(i);
        state.v_WBo_B[i] = v(3 + i);
      }
      for (int i = 0; i < 4; ++i) state.quat_WB_xyzw[i] = q(3 + i);
      for (int i = 0; i < model.num_joints(); ++i) {
        state.q[i] = q(7 + i);
        state.qd[i] = v(6 + i);
      }
      if (k < 0) {
        // STANDBY before ENABLE: the world is not stepped.
        state.mode = wbcd::wbc_status_t::MODE_STANDBY;
        r.events.push_back(Encode(ch.state_channel, wall += 1000, state));
        continue;
      }
      if (!loop.Step(&rec)) break;
      report.Add(rec);
      state.mode = wbcd::wbc_status_t::MODE_ACTIVE;
      const Eigen::VectorXd& tau = loop.backend().applied_torque();  // ideal: the clamped command
      for (int i = 0; i < model.num_joints(); ++i) {
        state.tau_commanded[i] = tau(i);
        state.tau_measured[i] = tau(i);
      }
      for (int w = 0; w < 4; ++w) {
        state.f_contact_W[w][2] = rec.normal_force_n[static_cast<std::size_t>(w)];
      }
      // The reference the controller used in this tick, as wbcd-planner publishes it.
      for (int i = 0; i < 3; ++i) {
        ref.p_WG[i] = rec.p_WG_ref(i);
        ref.p_WE[i] = rec.p_WE_ref(i);
      }
      for (int w = 0; w < 4; ++w) ref.q_wheel[w] = rec.q_wheel_ref(w);
      // R_WE* from its base-frame roll, pitch, yaw and the base orientation R_WB.
      const Eigen::Quaterniond R_WB(q.segment<4>(3));
      const Eigen::Matrix3d R_BE_ref =
          (Eigen::AngleAxisd(rec.rpy_BE_ref.z(), Eigen::Vector3d::UnitZ()) *
           Eigen::AngleAxisd(rec.rpy_BE_ref.y(), Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(rec.rpy_BE_ref.x(), Eigen::Vector3d::UnitX()))
              .toRotationMatrix();
      const Eigen::Quaterniond R_WE_ref(R_WB.toRotationMatrix() * R_BE_ref);
      for (int i = 0; i < 4; ++i) ref.quat_WE_xyzw[i] = R_WE_ref.coeffs()(i);
      ref.utime = utime;
      ref.seq = k + 1;
      status.utime = utime;
      status.tick = state.tick;
      status.mode = state.mode;
      status.controller_status = static_cast<std::int8_t>(rec.status);
      status.qp_status = static_cast<std::int8_t>(rec.qp_status);
      status.qp_iterations = rec.qp_iterations;
      status.qp_time_us = rec.qp_time_s * 1e6;
      status.tick_time_us = rec.tick_s * 1e6;
      hal.utime = utime;
      hal.tick = state.tick;
      r.events.push_back(Encode(ch.reference_channel, wall += 300, ref));
      r.events.push_back(Encode(ch.state_channel, wall += 300, state));
      r.events.push_back(Encode(ch.status_channel, wall += 200, status));
      if (k % 10 == 0) r.events.push_back(Encode(ch.hal_status_channel, wall += 100, hal));
      wall += 100;
    }
    r.clamps = loop.backend().torque_limit_clamps();
    report.Finish(loop.backend().world().time_s(), 1.0, r.clamps, kDrive);
    return r;
  }();
  return run;
}

// Index of the `n`-th state event (0-based) in the drive's events.
std::size_t StateEvent(const std::vector<Event>& events, int n) {
  int seen = 0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    if (events[i].channel == "WBCD_STATE" && seen++ == n) return i;
  }
  return events.size();
}

// Columns made of simulator truth, which the log does not carry (docs/logging.md).
const std::set<std::string> kNotInLog = {"fn_lf",      "fn_rf",     "fn_lh", "fn_rh",
                                         "ee_contact", "ee_object", "ee_fn", "door_angle"};

TEST(WbcdLogTool, ReproducesTheCsvAndMetricsOfTheRun) {
  const DriveRun& run = Drive();
  const std::string dir = TempDir("clean");
  WriteLog(dir + "/drive.lcmlog", run.events);
  const std::string out = dir + "/out";
  const ToolRun tool =
      RunLog(dir + "/drive.lcmlog --out " + out + " --config " + kConfig + " --scenario " + kDrive);
  ASSERT_EQ(tool.exit_code, 0) << tool.output;

  const Csv sim = ReadCsv(run.sim_dir + "/timeseries.csv");
  const Csv log = ReadCsv(out + "/timeseries.csv");
  ASSERT_EQ(log.header, sim.header);
  ASSERT_EQ(log.rows.size(), sim.rows.size());
  ASSERT_EQ(sim.rows.size(), static_cast<std::size_t>(kTicks));
  // The log carries the doubles the run used, and wbcd-log recomputes CoM and end-effector pose
  // with the same model code: they agree to the CSV's printing (%.7g: 5e-8 relative), up to a
  // last-digit flip from a quaternion normalisation (1e-16): 1e-6 relative, 1e-12 absolute.
  int compared = 0;
  for (std::size_t r = 0; r < sim.rows.size(); ++r) {
    ASSERT_EQ(log.rows[r].size(), sim.header.size());
    for (std::size_t c = 0; c < sim.header.size(); ++c) {
      const std::string& name = sim.header[c];
      if (kNotInLog.count(name) != 0) continue;
      const std::string& a = sim.rows[r][c];
      const std::string& b = log.rows[r][c];
      char* end = nullptr;
      const double x = std::strtod(a.c_str(), &end);
      if (*end != '\0') {
        EXPECT_EQ(b, a) << name << " row " << r;  // a status name
      } else {
        const double y = std::strtod(b.c_str(), nullptr);
        EXPECT_NEAR(y, x, 1e-6 * std::abs(x) + 1e-12) << name << " row " << r;
      }
      ++compared;
    }
  }
  EXPECT_EQ(compared, kTicks * static_cast<int>(sim.header.size() - kNotInLog.size()));

  const nlohmann::json s = ReadJson(run.sim_dir + "/summary.json");
  const nlohmann::json l = ReadJson(out + "/summary.json");
  // Sums of squares over the same values in the same order: 1e-9 relative.
  for (const char* key : {"com_x_rms_m", "com_z_rms_m", "com_max_err_m", "wheel_rms_rad",
                          "ee_pos_rms_m", "ee_rot_rms_rad", "base_pitch_max_rad",
                          "base_tilt_max_rad", "tick_us_p50", "tick_us_p99", "sim_time_s"}) {
    const double x = s[key].get<double>();
    EXPECT_NEAR(l[key].get<double>(), x, 1e-9 * std::abs(x) + 1e-12) << key;
  }
  for (const char* key : {"ticks", "qp_failures", "controller_failures", "contact_lost_ticks",
                          "qp_iterations_max", "fell", "mission"}) {
    EXPECT_EQ(l[key], s[key]) << key;
  }
  EXPECT_EQ(l["phases"].size(), s["phases"].size());
  EXPECT_NEAR(l["phases"]["drive"]["com_x_rms_m"].get<double>(),
              s["phases"]["drive"]["com_x_rms_m"].get<double>(), 1e-12);
  // The log has only the clamped command: ticks at a limit, as the sim counts them; whether a
  // limit was violated (the controller wanted more) it cannot tell.
  EXPECT_EQ(l["torque_at_limit_ticks"], s["torque_at_limit_ticks"]);
  EXPECT_TRUE(l["torque_limit_violations"].is_null());
  // Simulator truth: unknown, not zero.
  EXPECT_TRUE(l["door_max_angle_rad"].is_null());
  EXPECT_TRUE(l["ee_contact_fraction"].is_null());

  const nlohmann::json& g = l["log"];
  EXPECT_EQ(g["robot_state_t"], kTicks + kStandbyTicks);
  EXPECT_EQ(g["reference_t"], kTicks);
  EXPECT_EQ(g["wbc_status_t"], kTicks);
  EXPECT_EQ(g["other_events"], kTicks / 10);
  EXPECT_EQ(g["undecodable"], 0);
  EXPECT_EQ(g["tick_gaps"], 0);
  EXPECT_EQ(g["tick_gap_max"], 0);
  EXPECT_EQ(g["trailing_bytes"], 0);
  EXPECT_EQ(g["states_before_mission"], kStandbyTicks);
  EXPECT_EQ(g["states_with_own_status"], kTicks);
  EXPECT_EQ(g["states_without_status"], 0);
  EXPECT_EQ(g["mode_ticks"]["ACTIVE"], kTicks);
  EXPECT_EQ(g["mission_start_utime_us"], kClockOffsetUs);
  std::printf("wbcd-log reproduced %d CSV values and the metrics of a %d-tick drive\n", compared,
              kTicks);
}

TEST(WbcdLogTool, CorruptedEventsAreCountedAndSkipped) {
  std::vector<Event> events = Drive().events;
  // State 300 truncated to half its bytes; state 900 replaced by a reference_t (wrong
  // fingerprint on WBCD_STATE); one reference cut to 10 bytes.
  const std::size_t a = StateEvent(events, 300), b = StateEvent(events, 900);
  events[a].data.resize(events[a].data.size() / 2);
  events[b].data = events[b - 1].data;
  std::size_t c = b + 1;  // the next tick's reference_t
  while (events[c].channel != "WBCD_REFERENCE") ++c;
  events[c].data.resize(10);
  const std::string dir = TempDir("corrupt");
  WriteLog(dir + "/c.lcmlog", events);
  const ToolRun tool = RunLog(dir + "/c.lcmlog --out " + dir + "/out --config " + kConfig);
  ASSERT_EQ(tool.exit_code, 0) << tool.output;
  EXPECT_NE(tool.output.find("event " + std::to_string(a) + " on WBCD_STATE"), std::string::npos)
      << tool.output;
  EXPECT_NE(tool.output.find("event " + std::to_string(b) + " on WBCD_STATE"), std::string::npos);
  EXPECT_NE(tool.output.find("on WBCD_REFERENCE (10 bytes) does not decode as wbcd.reference_t"),
            std::string::npos);
  const nlohmann::json l = ReadJson(dir + "/out/summary.json");
  EXPECT_EQ(l["log"]["undecodable"], 3);
  ASSERT_EQ(l["log"]["undecodable_events"].size(), 3u);
  EXPECT_EQ(l["log"]["undecodable_events"][0]["event"], static_cast<std::int64_t>(a));
  EXPECT_EQ(l["log"]["undecodable_events"][0]["type"], "wbcd.robot_state_t");
  // A state that does not decode is a tick missing from the log.
  EXPECT_EQ(l["log"]["tick_gaps"], 2);
  EXPECT_EQ(l["log"]["robot_state_t"], kTicks + kStandbyTicks - 2);
  EXPECT_EQ(l["ticks"], kTicks - 2);
  // Without --scenario: one phase, mission unknown.
  EXPECT_EQ(l["mission"], "unknown");
  EXPECT_TRUE(l["phases"].contains("run"));
}

TEST(WbcdLogTool, TickGapIsReportedWithItsSize) {
  std::vector<Event> events = Drive().events;
  // Drop the states of mission ticks 700..709 (tick counter 705..714).
  for (int n = 0; n < 10; ++n) {
    const std::size_t i = StateEvent(events, kStandbyTicks + 700);
    ASSERT_LT(i, events.size());
    events.erase(events.begin() + static_cast<std::ptrdiff_t>(i));
  }
  const std::string dir = TempDir("gap");
  WriteLog(dir + "/g.lcmlog", events);
  const ToolRun tool =
      RunLog(dir + "/g.lcmlog --out " + dir + "/out --config " + kConfig + " --scenario " + kDrive);
  ASSERT_EQ(tool.exit_code, 0) << tool.output;
  EXPECT_NE(tool.output.find("1 gaps in the tick counter of WBCD_STATE, 10 ticks missing"),
            std::string::npos)
      << tool.output;
  const nlohmann::json g = ReadJson(dir + "/out/summary.json")["log"];
  EXPECT_EQ(g["tick_gaps"], 1);
  EXPECT_EQ(g["ticks_missing"], 10);
  EXPECT_EQ(g["tick_gap_max"], 10);
  EXPECT_EQ(g["tick_gap_max_after_tick"], kStandbyTicks + 699);
  EXPECT_NEAR(g["tick_drop_fraction"].get<double>(), 10.0 / (kTicks + kStandbyTicks), 1e-12);
  EXPECT_EQ(g["undecodable"], 0);
}

TEST(WbcdLogTool, StatusAtTheDaemonsRateIsHeldBetweenItsTicks) {
  // The daemon publishes wbc_status_t at 100 Hz: keep the status of every 10th tick only. Those
  // ticks get their own status; the 9 after each hold it (sample and hold).
  std::vector<Event> events;
  for (const Event& e : Drive().events) {
    if (e.channel == "WBCD_STATUS") {
      wbcd::wbc_status_t st;
      ASSERT_GE(st.decode(e.data.data(), 0, static_cast<int>(e.data.size())), 0);
      if (st.tick % 10 != 0) continue;
    }
    events.push_back(e);
  }
  const std::string dir = TempDir("status100");
  WriteLog(dir + "/s.lcmlog", events);
  const ToolRun tool = RunLog(dir + "/s.lcmlog --out " + dir + "/out --config " + kConfig);
  ASSERT_EQ(tool.exit_code, 0) << tool.output;
  const nlohmann::json g = ReadJson(dir + "/out/summary.json")["log"];
  EXPECT_EQ(g["wbc_status_t"], kTicks / 10);
  EXPECT_EQ(g["states_with_own_status"], kTicks / 10);
  // Mission ticks 0..4 (tick counter 5..9) come before the first status (tick 10).
  EXPECT_EQ(g["states_without_status"], 10 - kStandbyTicks);
  const Csv sim = ReadCsv(Drive().sim_dir + "/timeseries.csv");
  const Csv log = ReadCsv(dir + "/out/timeseries.csv");
  ASSERT_EQ(log.rows.size(), sim.rows.size());
  std::size_t col = 0;
  while (col < sim.header.size() && sim.header[col] != "qp_time_us") ++col;
  ASSERT_LT(col, sim.header.size());
  for (std::size_t r = 10 - kStandbyTicks; r < log.rows.size(); ++r) {
    // Row r is tick r + kStandbyTicks; its status is that of the last tick divisible by 10.
    const std::size_t held = (r + kStandbyTicks) / 10 * 10 - kStandbyTicks;
    EXPECT_EQ(log.rows[r][col], sim.rows[held][col]) << "row " << r;
  }
}

TEST(WbcdLogTool, LogCutInsideAnEventIsReported) {
  const std::string dir = TempDir("cut");
  WriteLog(dir + "/cut.lcmlog", Drive().events);
  const auto size = fs::file_size(dir + "/cut.lcmlog");
  fs::resize_file(dir + "/cut.lcmlog", size - 100);  // inside the last event
  const ToolRun tool = RunLog(dir + "/cut.lcmlog --out " + dir + "/out --config " + kConfig);
  ASSERT_EQ(tool.exit_code, 0) << tool.output;
  EXPECT_NE(tool.output.find("could not be read"), std::string::npos) << tool.output;
  const nlohmann::json g = ReadJson(dir + "/out/summary.json")["log"];
  EXPECT_GT(g["trailing_bytes"].get<std::int64_t>(), 0);
  EXPECT_EQ(g["events"].get<std::size_t>(), Drive().events.size() - 1);
}

TEST(WbcdLogTool, DoorScenarioGivesItsPhasesAndContactWindow) {
  // The door mission's plan rebuilt from the log's first ACTIVE state (the robot drove straight
  // here: only the report's structure is checked, not the door targets).
  const std::string dir = TempDir("door");
  WriteLog(dir + "/d.lcmlog", Drive().events);
  const ToolRun tool =
      RunLog(dir + "/d.lcmlog --out " + dir + "/out --config " + kConfig + " --scenario " + kDoor);
  ASSERT_EQ(tool.exit_code, 0) << tool.output;
  const nlohmann::json l = ReadJson(dir + "/out/summary.json");
  EXPECT_EQ(l["mission"], "door");
  EXPECT_TRUE(l["ee_rms_window_s"].is_array());
  EXPECT_GE(l["phases"].size(), 1u);
}

TEST(WbcdLogTool, MissingFileExitsOneWithAClearMessage) {
  const std::string dir = TempDir("missing");
  const ToolRun tool = RunLog(dir + "/nothing.lcmlog --out " + dir + "/out --config " + kConfig);
  EXPECT_EQ(tool.exit_code, 1);
  EXPECT_EQ(tool.output, "wbcd-log: " + dir + "/nothing.lcmlog: no such log file\n");
  const ToolRun usage = RunLog("");
  EXPECT_EQ(usage.exit_code, 1);
  EXPECT_NE(usage.output.find("usage: wbcd-log LOG --out DIR"), std::string::npos);
}

}  // namespace
