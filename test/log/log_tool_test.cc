// wbcd-log, run as a user would, on LCM logs this test writes itself with lcm::LogFile (no
// network): a 1.5 s drive of sim::ClosedLoop (the loop wbcd-sim runs, config/wbcd.yaml) is
// reported once by SimReport directly, as wbcd-sim does, and once through a log holding, per
// tick, the reference_t in use, the robot_state_t the daemon would publish and a wbc_status_t
// (plus 5 STANDBY ticks before the mission and a hal_status_t on a channel wbcd-log does not
// read). wbcd-log must reproduce the CSV and the metrics; a corrupted event, a tick gap, a log
// cut mid-event and a missing file must be reported as such; malformed messages on every wbcd
// channel (bad string and array lengths, truncation, wrong fingerprint, empty) are counted per
// channel and change nothing else. DecodeLcm (lcmtypes/decode.h) turns a throwing decoder into
// a failure.

#include <gtest/gtest.h>
#include <unistd.h>

#include <lcm/lcm-cpp.hpp>

#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <new>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <wbcd/command_t.hpp>
#include <wbcd/hal_status_t.hpp>
#include <wbcd/reference_t.hpp>
#include <wbcd/robot_state_t.hpp>
#include <wbcd/wbc_status_t.hpp>

#include "daemon/config/config.h"
#include "daemon/config/controller_setup.h"
#include "lcmtypes/decode.h"
#include "scenario/closed_loop.h"
#include "test/support/run_tool.h"
#include "tools/sim/sim_report.h"
#include "wbc/dynamics/standing_posture.h"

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
    setup.controller = wbcd::ControllerSetupFrom(robot.config);
    setup.nominal_posture = robot.config.robot.nominal_posture;
    setup.backend.initial_q = wbc::StandingConfiguration(model, robot.config.robot.nominal_posture,
                                                         robot.config.robot.wheel_radius_m);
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

// --- Malformed messages on every channel -------------------------------------------------------

template <typename T>
std::vector<std::uint8_t> Bytes(const T& msg) {
  std::vector<std::uint8_t> b(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

// The first byte where two encodings differ: found this way, the offsets below follow the
// .lcm files instead of repeating their layout.
std::size_t FirstDifference(const std::vector<std::uint8_t>& a,
                            const std::vector<std::uint8_t>& b) {
  std::size_t i = 0;
  while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
  return i;
}

void PutInt32(std::vector<std::uint8_t>* b, std::size_t at, std::int32_t v) {
  const auto u = static_cast<std::uint32_t>(v);
  for (int k = 0; k < 4; ++k) (*b)[at + static_cast<std::size_t>(k)] = (u >> (24 - 8 * k)) & 0xFF;
}

// `valid` with the length prefix of its string that starts at `text_at` set to `length` (LCM
// counts the terminating NUL: a well-formed prefix is >= 1).
std::vector<std::uint8_t> WithStringLength(std::vector<std::uint8_t> valid, std::size_t text_at,
                                           std::int32_t length) {
  PutInt32(&valid, text_at - 4, length);
  return valid;
}

struct Malformed {
  std::string channel;
  std::string what;
  std::vector<std::uint8_t> data;
};

// Every kind of malformed message on every channel wbcd-log decodes: an empty event, a wrong
// fingerprint and a truncated message on each; a string length of 0 and of -1 in command_t
// (source), wbc_status_t (reason_text) and hal_status_t (device_name); a hal_status_t with
// num_devices = INT32_MAX in a 60-byte message.
std::vector<Malformed> MalformedEvents(const wbcd::LcmConfig& ch) {
  wbcd::robot_state_t state{};
  state.mode = wbcd::wbc_status_t::MODE_ACTIVE;
  wbcd::reference_t ref{};
  wbcd::command_t cmd_a{}, cmd_b{};
  cmd_a.source = "AAAA";
  cmd_b.source = "BAAA";
  wbcd::wbc_status_t st_a{}, st_b{};
  st_a.reason_text = "AAAA";
  st_b.reason_text = "BAAA";
  wbcd::hal_status_t hal_a{}, hal_b{}, hal_none{}, hal_one{};
  for (wbcd::hal_status_t* h : {&hal_a, &hal_b, &hal_one}) {
    h->num_devices = 1;
    h->device_name = {"AAAA"};
    h->device_state = {0};
    h->device_error_code = {0};
    h->device_age_us = h->device_timeouts = h->device_emcy_count = h->device_rx_frames =
        h->device_bad_frames = h->device_resets = {0};
  }
  hal_b.device_name = {"BAAA"};
  const std::vector<std::uint8_t> cmd = Bytes(cmd_a), st = Bytes(st_a), hal = Bytes(hal_a);
  const std::size_t cmd_text = FirstDifference(cmd, Bytes(cmd_b));
  const std::size_t st_text = FirstDifference(st, Bytes(st_b));
  const std::size_t hal_text = FirstDifference(hal, Bytes(hal_b));
  // num_devices: the last of its 4 bytes is where 0 and 1 device differ.
  const std::size_t num_devices_at = FirstDifference(Bytes(hal_none), Bytes(hal_one)) - 3;

  const std::map<std::string, std::vector<std::uint8_t>> valid = {
      {ch.state_channel, Bytes(state)}, {ch.reference_channel, Bytes(ref)},
      {ch.command_channel, cmd},        {ch.status_channel, st},
      {ch.hal_status_channel, hal},
  };
  std::vector<Malformed> out;
  for (const auto& [channel, bytes] : valid) {
    out.push_back({channel, "empty", {}});
    std::vector<std::uint8_t> fingerprint = bytes;
    fingerprint[0] ^= 0x01;
    out.push_back({channel, "wrong fingerprint", fingerprint});
    out.push_back(
        {channel, "truncated", std::vector<std::uint8_t>(bytes.begin(), bytes.end() - 1)});
  }
  for (const std::int32_t length : {0, -1}) {
    const std::string what = "string length " + std::to_string(length);
    out.push_back({ch.command_channel, what, WithStringLength(cmd, cmd_text, length)});
    out.push_back({ch.status_channel, what, WithStringLength(st, st_text, length)});
    out.push_back({ch.hal_status_channel, what, WithStringLength(hal, hal_text, length)});
  }
  std::vector<std::uint8_t> huge = Bytes(hal_none);
  PutInt32(&huge, num_devices_at, INT32_MAX);
  huge.resize(60);
  out.push_back({ch.hal_status_channel, "num_devices INT32_MAX in 60 bytes", huge});
  return out;
}

TEST(DecodeLcm, AnExceptionOutOfDecodeIsAFailure) {
  // What LCM 1.3.1's generated decoders did on a string length <= 0 (std::length_error) or a
  // huge array count (std::bad_alloc), and anything else a decoder might throw.
  struct LengthError {
    int decode(const void*, int, int) { throw std::length_error("basic_string::_M_create"); }
  };
  struct BadAlloc {
    int decode(const void*, int, int) { throw std::bad_alloc(); }
  };
  struct NotAnException {
    int decode(const void*, int, int) { throw 42; }
  };
  const std::uint8_t byte = 0;
  LengthError a;
  BadAlloc b;
  NotAnException c;
  EXPECT_FALSE(wbcd::DecodeLcm(&byte, 1, &a));
  EXPECT_FALSE(wbcd::DecodeLcm(&byte, 1, &b));
  EXPECT_FALSE(wbcd::DecodeLcm(&byte, 1, &c));
  static_assert(noexcept(wbcd::DecodeLcm(&byte, 1, &a)));

  wbcd::robot_state_t state{};
  state.tick = 42;
  const std::vector<std::uint8_t> bytes = Bytes(state);
  wbcd::robot_state_t out{};
  ASSERT_TRUE(wbcd::DecodeLcm(bytes.data(), static_cast<std::uint32_t>(bytes.size()), &out));
  EXPECT_EQ(out.tick, 42);
  EXPECT_FALSE(wbcd::DecodeLcm(bytes.data(), static_cast<std::uint32_t>(bytes.size() - 1), &out));
  EXPECT_FALSE(wbcd::DecodeLcm(nullptr, 8, &out));
  EXPECT_FALSE(wbcd::DecodeLcm(bytes.data(), 0, &out));
  EXPECT_FALSE(wbcd::DecodeLcm(bytes.data(), static_cast<std::uint32_t>(INT_MAX) + 1u, &out));
}

TEST(DecodeLcm, MalformedMessagesOfEveryTypeFailWithoutThrowing) {
  const wbcd::LcmConfig ch = wbcd::LoadConfigAndModel(kConfig).config.lcm;
  for (const Malformed& m : MalformedEvents(ch)) {
    const auto size = static_cast<std::uint32_t>(m.data.size());
    bool decoded = true;
    if (m.channel == ch.state_channel) {
      wbcd::robot_state_t msg;
      decoded = wbcd::DecodeLcm(m.data.data(), size, &msg);
    } else if (m.channel == ch.reference_channel) {
      wbcd::reference_t msg;
      decoded = wbcd::DecodeLcm(m.data.data(), size, &msg);
    } else if (m.channel == ch.command_channel) {
      wbcd::command_t msg;
      decoded = wbcd::DecodeLcm(m.data.data(), size, &msg);
    } else if (m.channel == ch.status_channel) {
      wbcd::wbc_status_t msg;
      decoded = wbcd::DecodeLcm(m.data.data(), size, &msg);
    } else {
      wbcd::hal_status_t msg;
      decoded = wbcd::DecodeLcm(m.data.data(), size, &msg);
    }
    EXPECT_FALSE(decoded) << m.channel << ": " << m.what;
  }
}

TEST(WbcdLogTool, MalformedEventsOnEveryChannelAreCountedPerChannel) {
  const wbcd::LcmConfig ch = wbcd::LoadConfigAndModel(kConfig).config.lcm;
  std::vector<Event> clean = Drive().events;
  // A few valid commands before the mission (the operator's ENABLE, a heartbeat).
  wbcd::command_t enable{};
  enable.seq = 1;
  enable.request = wbcd::command_t::REQUEST_ENABLE;
  enable.source = "wbcd-cmd";
  wbcd::command_t heartbeat = enable;
  heartbeat.seq = 2;
  heartbeat.request = wbcd::command_t::REQUEST_NONE;
  clean.insert(clean.begin() + 3, Encode(ch.command_channel, kWallStartUs + 3000, heartbeat));
  clean.insert(clean.begin() + 3, Encode(ch.command_channel, kWallStartUs + 3000, enable));

  // Each malformed event right after a mission state, before that tick's status: the place
  // where a skipped event could disturb the pairing.
  const std::vector<Malformed> bad = MalformedEvents(ch);
  std::vector<Event> events = clean;
  std::map<std::string, int> expected;
  for (std::size_t k = bad.size(); k-- > 0;) {
    const std::size_t at = StateEvent(events, kStandbyTicks + 100 + 37 * static_cast<int>(k)) + 1;
    ASSERT_LT(at, events.size());
    events.insert(events.begin() + static_cast<std::ptrdiff_t>(at),
                  Event{bad[k].channel, events[at - 1].timestamp_us, bad[k].data});
    ++expected[bad[k].channel];
  }
  ASSERT_EQ(expected.size(), 5u);  // every channel has its malformed events

  const std::string dir = TempDir("malformed");
  WriteLog(dir + "/clean.lcmlog", clean);
  WriteLog(dir + "/bad.lcmlog", events);
  const std::string args = " --config " + kConfig + " --scenario " + kDrive;
  const ToolRun ref = RunLog(dir + "/clean.lcmlog --out " + dir + "/clean" + args);
  ASSERT_EQ(ref.exit_code, 0) << ref.output;
  const ToolRun tool = RunLog(dir + "/bad.lcmlog --out " + dir + "/bad" + args);
  ASSERT_EQ(tool.exit_code, 0) << tool.output;

  // Every valid event made it: the same CSV, byte for byte, as the log without the bad events.
  const auto read = [](const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string csv = read(dir + "/bad/timeseries.csv");
  EXPECT_EQ(csv, read(dir + "/clean/timeseries.csv"));
  EXPECT_EQ(ReadCsv(dir + "/bad/timeseries.csv").rows.size(), static_cast<std::size_t>(kTicks));

  const nlohmann::json g = ReadJson(dir + "/bad/summary.json")["log"];
  const nlohmann::json c = ReadJson(dir + "/clean/summary.json")["log"];
  EXPECT_EQ(g["events"], c["events"].get<std::int64_t>() + static_cast<std::int64_t>(bad.size()));
  EXPECT_EQ(g["robot_state_t"], kTicks + kStandbyTicks);
  EXPECT_EQ(g["reference_t"], kTicks);
  EXPECT_EQ(g["wbc_status_t"], kTicks);
  EXPECT_EQ(g["hal_status_t"], kTicks / 10);
  EXPECT_EQ(g["command_t"], 2);
  EXPECT_EQ(c["undecodable"], 0);
  EXPECT_EQ(g["undecodable"], static_cast<int>(bad.size()));
  for (const auto& [channel, n] : expected) {
    EXPECT_EQ(g["undecodable_by_channel"][channel], n) << channel;
    EXPECT_EQ(c["undecodable_by_channel"][channel], 0) << channel;
  }
  EXPECT_EQ(g["undecodable_by_channel"].size(), 5u);
  EXPECT_EQ(g["undecodable_events"].size(), std::min<std::size_t>(bad.size(), 20));
  // The pairing did not notice: no gap, every mission state with the status of its own tick.
  for (const char* key : {"tick_gaps", "states_with_own_status", "states_without_status",
                          "states_before_mission", "trailing_bytes"}) {
    EXPECT_EQ(g[key], c[key]) << key;
  }
  EXPECT_EQ(g["states_with_own_status"], kTicks);
  // The hal_status and command channels are not replayed: still "other" events.
  EXPECT_EQ(c["other_events"], kTicks / 10 + 2);
  EXPECT_EQ(g["other_events"],
            kTicks / 10 + 2 + expected[ch.hal_status_channel] + expected[ch.command_channel]);
  // One warning per event, and the counts per channel at the end.
  std::size_t warnings = 0;
  for (std::size_t at = 0;
       (at = tool.output.find("does not decode as wbcd.", at)) != std::string::npos; ++at) {
    ++warnings;
  }
  EXPECT_EQ(warnings, bad.size());
  std::string line =
      "wbcd-log: warning: " + std::to_string(bad.size()) + " undecodable events skipped: ";
  for (const auto& [channel, n] : expected) {
    line += channel + " " + std::to_string(n) + (channel == expected.rbegin()->first ? "\n" : ", ");
  }
  EXPECT_NE(tool.output.find(line), std::string::npos) << line << "\n" << tool.output;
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

TEST(WbcdLogTool, TheHandsForceRowIsCarriedAndItsPushIsUnknown) {
  // The drive's references with a regulated 10 N row from tick 500 on, and statuses counting the
  // controller's force ticks as the daemon does (wbc_status_t.hand_force_ticks).
  std::vector<Event> events;
  std::int64_t references = 0;
  for (Event e : Drive().events) {
    if (e.channel == "WBCD_REFERENCE") {
      wbcd::reference_t r;
      ASSERT_GE(r.decode(e.data.data(), 0, static_cast<int>(e.data.size())), 0);
      if (++references > 500) {
        r.hand_force_mode = wbcd::reference_t::HAND_FORCE_REGULATE;
        r.hand_force_axis_W[0] = 1.0;
        r.hand_force_n = 10.0;
      }
      e = Encode(e.channel, e.timestamp_us, r);
    } else if (e.channel == "WBCD_STATUS") {
      wbcd::wbc_status_t st;
      ASSERT_GE(st.decode(e.data.data(), 0, static_cast<int>(e.data.size())), 0);
      st.hand_force_ticks = 1000 + st.tick;
      e = Encode(e.channel, e.timestamp_us, st);
    }
    events.push_back(e);
  }
  const std::string dir = TempDir("force");
  WriteLog(dir + "/f.lcmlog", events);
  const ToolRun tool = RunLog(dir + "/f.lcmlog --out " + dir + "/out --config " + kConfig);
  ASSERT_EQ(tool.exit_code, 0) << tool.output;
  const Csv log = ReadCsv(dir + "/out/timeseries.csv");
  std::size_t col = 0;
  while (col < log.header.size() && log.header[col] != "hand_force_cmd") ++col;
  ASSERT_LT(col, log.header.size());
  ASSERT_EQ(log.rows.size(), static_cast<std::size_t>(kTicks));
  int rows_with_row = 0;
  for (const auto& row : log.rows) rows_with_row += std::stod(row[col]) == 10.0 ? 1 : 0;
  EXPECT_EQ(rows_with_row, kTicks - 500);
  const nlohmann::json l = ReadJson(dir + "/out/summary.json");
  EXPECT_EQ(l["hand_force_ticks"], kTicks - 500);  // the log's references regulated
  // The push the row met is not in a log: unknown, not an error of 10 N.
  EXPECT_TRUE(l["hand_force_rms_err_n"].is_null()) << l.dump(2);
  EXPECT_TRUE(l["hand_push_max_n"].is_null());
  EXPECT_TRUE(l["hand_push_sustained_max_n"].is_null());
  // The daemon's own count, from its last status.
  wbcd::wbc_status_t last;
  for (const Event& e : events) {
    if (e.channel == "WBCD_STATUS") last.decode(e.data.data(), 0, static_cast<int>(e.data.size()));
  }
  EXPECT_EQ(l["log"]["controller_hand_force_ticks"], last.hand_force_ticks);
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
  const ToolRun usage = RunLog("");  // a usage error (docs/tools.md)
  EXPECT_EQ(usage.exit_code, 2);
  EXPECT_NE(usage.output.find("wbcd-log: "), std::string::npos) << usage.output;
  EXPECT_NE(usage.output.find("(wbcd-log --help)"), std::string::npos) << usage.output;
}

}  // namespace
