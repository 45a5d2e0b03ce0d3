// A hostile process on the robot PC's loopback (docs/daemon.md, "Commands and the threat
// model"), end to end: lcm-logger records, wbcd runs on the sim backend (1 kHz, real time off)
// and wbcd-planner drives the drive mission, inside a private network namespace (ctest runs
// this binary through scripts/lcm-netns; outside one every test skips). After an ENABLE from
// wbcd-cmd each test attacks over LCM (test/daemon/lcm_attacker.h builds the raw bytes) and,
// after every attack, checks that
//   (a) wbcd (and the planner and the logger) are alive,
//   (b) `wbcd-cmd estop` still brings the daemon to MODE_ESTOP (robot_state_t and
//       wbc_status_t), and `wbcd-cmd release-estop` 0.6 s later (past damping_duration_s 0.5
//       and command_dwell_s) to STANDBY,
//   (c) the robot did not fall: while ACTIVE, base height p_WB[2] > 0.35 m and tilt < 0.35 rad
//       (from this test's own robot_state_t subscription),
// and at the end of each test (d) the logger's file decodes with wbcd-log (exit 0).
// The E-stop's damping phase lets the simulated robot sink to the ground (an ENABLE then faults
// with joint_limit), so the next attack gets a fresh wbcd and wbcd-planner (the logger and its
// file stay for the whole test); the spoofing test re-enables on the same daemon from STANDBY,
// where torque is off and the simulated world stands still.
// Printed lines give the counts and the figures (logger losses during the flood).

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <lcm/eventlog.h>
#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <atomic>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <wbcd/command_t.hpp>
#include <wbcd/hal_status_t.hpp>
#include <wbcd/reference_t.hpp>
#include <wbcd/robot_state_t.hpp>
#include <wbcd/wbc_status_t.hpp>

#include "test/daemon/lcm_attacker.h"

extern char** environ;

namespace {

using wbcd::command_t;
using wbcd::reference_t;
using wbcd::robot_state_t;
using wbcd::wbc_status_t;
using wbcd::test::Bytes;

// config/wbcd.yaml's lcm.url (the daemon's inputs: the attacks go there) and lcm.state_url (its
// state and status, which the logger records: docs/daemon.md, "LCM URLs").
constexpr const char* kUrl = "udpm://239.255.76.67:7667?ttl=0";
constexpr const char* kStateUrl = "udpm://239.255.76.67:7668?ttl=0";
constexpr const char* kGroup = "239.255.76.67";
constexpr std::uint16_t kPort = 7667;
constexpr const char* kStateChannel = "WBCD_STATE";
constexpr const char* kReferenceChannel = "WBCD_REFERENCE";
constexpr const char* kCommandChannel = "WBCD_COMMAND";
constexpr const char* kStatusChannel = "WBCD_STATUS";
constexpr const char* kHalStatusChannel = "WBCD_HAL_STATUS";

// (c): what "did not fall" means while ACTIVE.
constexpr double kMinBaseHeightM = 0.35;
constexpr double kMaxTiltRad = 0.35;
constexpr std::int64_t kI64Min = std::numeric_limits<std::int64_t>::min();
constexpr std::int64_t kI64Max = std::numeric_limits<std::int64_t>::max();
constexpr std::int32_t kI32Min = std::numeric_limits<std::int32_t>::min();
constexpr std::int32_t kI32Max = std::numeric_limits<std::int32_t>::max();

std::int64_t NowUs() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000 + t.tv_nsec / 1000;
}

double SecondsSince(std::int64_t t0_us) { return static_cast<double>(NowUs() - t0_us) * 1e-6; }

std::string Source(const std::string& relative) {
  return std::string(WBCD_SOURCE_DIR) + "/" + relative;
}

// args[0] through PATH; stdout and stderr into `out_path`.
pid_t Spawn(const std::vector<std::string>& args, const std::string& out_path) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

std::string Tail(const std::string& path, std::size_t lines) {
  std::ifstream in(path);
  std::vector<std::string> all;
  for (std::string line; std::getline(in, line);) all.push_back(line);
  std::string out;
  for (std::size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i) {
    out += "    " + all[i] + "\n";
  }
  return out;
}

// Angle between the base's z axis and the world's [rad].
double Tilt(const double (&q_xyzw)[4]) {
  const double c = 1.0 - 2.0 * (q_xyzw[0] * q_xyzw[0] + q_xyzw[1] * q_xyzw[1]);
  return std::acos(std::clamp(c, -1.0, 1.0));
}

const char* ModeName(int mode) {
  switch (mode) {
    case wbc_status_t::MODE_INIT:
      return "INIT";
    case wbc_status_t::MODE_STANDBY:
      return "STANDBY";
    case wbc_status_t::MODE_ACTIVE:
      return "ACTIVE";
    case wbc_status_t::MODE_DAMPING:
      return "DAMPING";
    case wbc_status_t::MODE_FAULT:
      return "FAULT";
    case wbc_status_t::MODE_ESTOP:
      return "ESTOP";
  }
  return "?";
}

// What the test hears. C callbacks on the underlying lcm_t (as daemon_e2e_test: LCM 1.3.1's C++
// subscription templates trip UBSan); every message is decoded defensively, since the test
// itself publishes malformed ones on these channels.
struct Heard {
  static void OnStateC(const lcm_recv_buf_t* rbuf, const char*, void* self) {
    static_cast<Heard*>(self)->OnState(rbuf);
  }
  static void OnStatusC(const lcm_recv_buf_t* rbuf, const char*, void* self) {
    static_cast<Heard*>(self)->OnStatus(rbuf);
  }
  static void OnReferenceC(const lcm_recv_buf_t* rbuf, const char*, void* self) {
    static_cast<Heard*>(self)->OnReference(rbuf);
  }
  template <class T>
  static bool Decode(const lcm_recv_buf_t* rbuf, T* out) {
    try {
      return out->decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) >= 0;
    } catch (...) {
      return false;
    }
  }
  void OnState(const lcm_recv_buf_t* rbuf) {
    robot_state_t m{};
    if (!Decode(rbuf, &m)) return;
    if (states > 0 && m.tick > state.tick + 1) gaps += m.tick - state.tick - 1;
    state = m;
    ++states;
    if (m.mode == wbc_status_t::MODE_ACTIVE) {
      const double height = m.p_WB[2];
      const double tilt = Tilt(m.quat_WB_xyzw);
      ++active_states;
      min_height = std::min(min_height, height);
      max_tilt = std::max(max_tilt, tilt);
      if ((height <= kMinBaseHeightM || tilt >= kMaxTiltRad) && fall_tick < 0) {
        fall_tick = m.tick;
        fall_height = height;
        fall_tilt = tilt;
      }
    }
  }
  void OnStatus(const lcm_recv_buf_t* rbuf) {
    wbc_status_t m{};
    if (!Decode(rbuf, &m)) return;
    // One wbc_status_t per transition: the mode changes among them (a stale_reference report,
    // which a loaded machine can cause any time, counts as a transition but changes nothing).
    if (m.transitions > status.transitions && m.reason != wbc_status_t::REASON_STALE_REFERENCE) {
      ++mode_changes;
    }
    status = m;
    ++statuses;
  }
  void OnReference(const lcm_recv_buf_t* rbuf) {
    ++references_heard;
    if (!capture_planner_references) return;  // ours, during an attack
    const auto* data = static_cast<const std::uint8_t*>(rbuf->data);
    for (const Bytes& f : forged) {  // ours, echoed by the loopback
      if (f.size() == rbuf->data_size && std::equal(f.begin(), f.end(), data)) return;
    }
    reference_t m{};
    if (!Decode(rbuf, &m)) return;
    planner_reference = m;
    have_planner_reference = true;
  }
  // The fall window: extrema since the last reset.
  void ResetFallWindow() {
    active_states = 0;
    min_height = std::numeric_limits<double>::infinity();
    max_tilt = 0.0;
    fall_tick = -1;
  }

  robot_state_t state{};
  std::int64_t states = 0;
  std::int64_t gaps = 0;
  wbc_status_t status{};
  std::int64_t statuses = 0;
  std::int64_t mode_changes = 0;
  reference_t planner_reference{};
  bool have_planner_reference = false;
  bool capture_planner_references = true;
  std::deque<Bytes> forged;  // the newest references this test published
  std::int64_t references_heard = 0;
  std::int64_t active_states = 0;
  double min_height = std::numeric_limits<double>::infinity();
  double max_tilt = 0.0;
  std::int64_t fall_tick = -1;
  double fall_height = 0.0;
  double fall_tilt = 0.0;
};

// A process of the test: its pid until it was reaped, and how it ended.
struct Process {
  std::string name;
  std::string out;  // its stdout + stderr
  pid_t pid = -1;
  int exit_status = 0;  // waitpid status once reaped
  bool reaped = false;
  bool Alive() {
    if (pid <= 0 || reaped) return false;
    int st = 0;
    if (waitpid(pid, &st, WNOHANG) == pid) {
      reaped = true;
      exit_status = st;
      return false;
    }
    return true;
  }
  std::string How() const {
    if (!reaped) return name + " is running";
    if (WIFSIGNALED(exit_status)) {
      return name + " was killed by signal " + std::to_string(WTERMSIG(exit_status)) + " (" +
             strsignal(WTERMSIG(exit_status)) + ")";
    }
    return name + " exited " + std::to_string(WEXITSTATUS(exit_status));
  }
  // Signal, then wait up to `timeout_s`; SIGKILL after that. Returns the exit code (-1 for a
  // signal, -2 if it had to be killed).
  int Stop(int sig, double timeout_s) {
    if (!Alive()) return reaped && WIFEXITED(exit_status) ? WEXITSTATUS(exit_status) : -1;
    kill(pid, sig);
    const std::int64_t end = NowUs() + static_cast<std::int64_t>(timeout_s * 1e6);
    while (NowUs() < end) {
      if (!Alive()) return WIFEXITED(exit_status) ? WEXITSTATUS(exit_status) : -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    kill(pid, SIGKILL);
    waitpid(pid, &exit_status, 0);
    reaped = true;
    return -2;
  }
};

// Status counters of interest, for deltas.
struct Counters {
  std::int64_t commands_accepted, commands_rejected_decode, commands_rejected_request,
      commands_rejected_stale, commands_rejected_replay, requests_refused, requests_debounced;
  std::int64_t references_accepted, references_rejected_decode, references_rejected_nan,
      references_rejected_range, references_rejected_rate, references_rejected_seq,
      references_rejected_resume, governor_limited_ticks, state_ring_dropped, hand_force_ticks;
  std::int32_t transitions;
  std::int64_t mode_changes;  // seen by this test (Heard::mode_changes)
  static Counters Of(const wbc_status_t& s, std::int64_t mode_changes = 0) {
    return {s.commands_accepted,
            s.commands_rejected_decode,
            s.commands_rejected_request,
            s.commands_rejected_stale,
            s.commands_rejected_replay,
            s.requests_refused,
            s.requests_debounced,
            s.references_accepted,
            s.references_rejected_decode,
            s.references_rejected_nan,
            s.references_rejected_range,
            s.references_rejected_rate,
            s.references_rejected_seq,
            s.references_rejected_resume,
            s.governor_limited_ticks,
            s.state_ring_dropped,
            s.hand_force_ticks,
            s.transitions,
            mode_changes};
  }
};

// Every 4-byte window of `base` (from the fingerprint's end) set to each of `values`, kept where
// the result no longer decodes as T: a bad length or count somewhere, never a valid-looking
// message (that would be a spoof, not a malformed message, for the readers of that channel).
template <class T>
std::vector<Bytes> UndecodableMutations(const Bytes& base,
                                        const std::vector<std::int32_t>& values) {
  std::vector<Bytes> out;
  for (std::size_t k = 8; k + 4 <= base.size(); ++k) {
    for (std::int32_t v : values) {
      Bytes b = base;
      wbcd::test::PatchBe32(&b, k, v);
      if (!wbcd::test::Decodes<T>(b)) out.push_back(std::move(b));
    }
  }
  return out;
}

// The usual malformed set for a type on a channel: the empty message, every proper prefix of
// `valid` (strided by `prefix_stride`), each fingerprint byte flipped, the other types'
// encodings, random bytes, and random bytes behind the right fingerprint, shorter than a full
// message.
std::vector<Bytes> MalformedSet(const Bytes& valid, std::size_t prefix_stride,
                                const std::vector<Bytes>& other_types, std::mt19937_64* rng) {
  std::vector<Bytes> out;
  out.push_back({});
  for (std::size_t n = 1; n < valid.size(); n += prefix_stride) {
    out.emplace_back(valid.begin(), valid.begin() + static_cast<std::ptrdiff_t>(n));
  }
  out.emplace_back(valid.begin(), valid.end() - 1);
  for (std::size_t k = 0; k < 8; ++k) {
    Bytes b = valid;
    b[k] ^= 0x5a;
    out.push_back(std::move(b));
  }
  for (const Bytes& o : other_types) out.push_back(o);
  std::uniform_int_distribution<std::size_t> length(1, 1400);
  for (int i = 0; i < 150; ++i) out.push_back(wbcd::test::RandomBytes(rng, length(*rng)));
  std::uniform_int_distribution<std::size_t> short_length(9, valid.size() - 1);
  for (int i = 0; i < 50; ++i) {
    Bytes b = wbcd::test::RandomBytes(rng, short_length(*rng));
    std::copy(valid.begin(), valid.begin() + 8, b.begin());
    out.push_back(std::move(b));
  }
  return out;
}

class AdversarialLcmTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* in_netns = std::getenv("WBCD_IN_NETNS");
    if (in_netns == nullptr || std::string(in_netns) != "1") {
      GTEST_SKIP() << "not inside a private network namespace (run it through scripts/lcm-netns, "
                      "as ctest does): LCM udpm must not reach a real interface";
    }
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("wbcd_adversarial_" + std::to_string(getpid()) + "_" + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    log_path_ = (dir_ / "run.lcmlog").string();

    lcm_ = std::make_unique<lcm::LCM>(kStateUrl);
    ASSERT_TRUE(lcm_->good()) << "no multicast route in this namespace";
    lcm_subscribe(lcm_->getUnderlyingLCM(), kStateChannel, &Heard::OnStateC, &heard_);
    lcm_subscribe(lcm_->getUnderlyingLCM(), kStatusChannel, &Heard::OnStatusC, &heard_);
    in_lcm_ = std::make_unique<lcm::LCM>(kUrl);
    ASSERT_TRUE(in_lcm_->good());
    lcm_subscribe(in_lcm_->getUnderlyingLCM(), kReferenceChannel, &Heard::OnReferenceC, &heard_);
    attacker_ = std::make_unique<wbcd::test::RawLcm>(kUrl);
    ASSERT_TRUE(attacker_->good());

    logger_ = {"lcm-logger", (dir_ / "logger.txt").string()};
    logger_.pid =
        Spawn({"lcm-logger", std::string("--lcm-url=") + kStateUrl, "-f", log_path_}, logger_.out);
    ASSERT_GT(logger_.pid, 0) << "lcm-logger not found";
    Pump(0.3);  // the logger subscribes before the first state
    StartRobot();
  }

  // A fresh wbcd (the robot standing at the origin) and wbcd-planner, ENABLEd by wbcd-cmd, and
  // driving for 1 s.
  void StartRobot(bool enable = true) {
    const std::int64_t t0 = NowUs();
    ++runs_;
    daemon_ = {"wbcd", (dir_ / ("wbcd" + std::to_string(runs_) + ".txt")).string()};
    heard_.state = {};
    heard_.status = {};
    heard_.have_planner_reference = false;
    heard_.capture_planner_references = true;
    daemon_.pid = Spawn({Bin("wbcd"), "--config", config_, "--set", "realtime.enabled=false",
                         "--set", "safety.damping_duration_s=0.5", "--set",
                         "safety.overrun_streak=100", "--set", "controller.qp_time_budget_s=0.05"},
                        daemon_.out);
    ASSERT_GT(daemon_.pid, 0);
    ASSERT_TRUE(PumpUntil([&] { return heard_.state.mode == wbc_status_t::MODE_STANDBY; }, 20.0))
        << "wbcd never reached STANDBY\n"
        << Tail(daemon_.out, 10);
    StartPlanner();
    ASSERT_TRUE(PumpUntil(
        [&] { return heard_.have_planner_reference && heard_.status.references_accepted > 0; },
        20.0))
        << "no reference accepted from the planner\n"
        << Tail(planner_.out, 10);
    if (!enable) return;
    ASSERT_EQ(Cmd({"enable"}), 0);
    ASSERT_TRUE(WaitMode(wbc_status_t::MODE_ACTIVE, 2.0)) << Tail(daemon_.out, 10);
    heard_.ResetFallWindow();
    Pump(1.0);  // the mission starts: the robot drives off
    std::printf("run %d: wbcd and wbcd-planner started, ENABLEd and driving for 1 s (%.1f s)\n",
                runs_, SecondsSince(t0));
    ExpectStanding("run " + std::to_string(runs_) + " driving");
  }

  // SIGTERM to the planner (exit 0) and the daemon (exit 0, after its damping phase if ACTIVE).
  void StopRobot() {
    if (planner_.Alive()) {
      EXPECT_EQ(planner_.Stop(SIGTERM, 5.0), 0) << planner_.How();
    }
    if (daemon_.Alive()) {
      EXPECT_EQ(daemon_.Stop(SIGTERM, 10.0), 0) << daemon_.How() << "\n" << Tail(daemon_.out, 10);
    }
    Pump(0.1);
  }

  void TearDown() override {
    if (dir_.empty()) return;  // skipped
    StopAll();
    if (!HasFailure()) {
      std::filesystem::remove_all(dir_);
    } else {
      std::printf("kept %s for inspection\n", dir_.c_str());
    }
  }

  std::string Bin(const std::string& name) const {
    if (name == "wbcd-log") return std::string(WBCD_TOOLS_BIN_DIR) + "/" + name;
    return std::string(WBCD_DAEMON_BIN_DIR) + "/" + name;
  }

  void StartPlanner() {
    planner_ = {"wbcd-planner",
                (dir_ / ("planner" + std::to_string(++planner_runs_) + ".txt")).string()};
    planner_.pid = Spawn({Bin("wbcd-planner"), "--config", config_, "--mission", scenario_,
                          "--rate", "100", "--horizon", "0.05"},
                         planner_.out);
    ASSERT_GT(planner_.pid, 0);
  }

  // Stops the planner, the daemon (SIGTERM: exit 0 after its damping phase) and the logger, then
  // (d): wbcd-log must read the log (exit 0). Once per test.
  void StopAll() {
    if (stopped_) return;
    stopped_ = true;
    StopRobot();
    Pump(0.3);  // the last messages reach the log
    if (logger_.Alive()) logger_.Stop(SIGINT, 5.0);
    const std::string out = (dir_ / "log").string();
    Process log{"wbcd-log", (dir_ / "wbcd-log.txt").string()};
    log.pid = Spawn(
        {Bin("wbcd-log"), log_path_, "--out", out, "--config", config_, "--scenario", scenario_},
        log.out);
    ASSERT_GT(log.pid, 0);
    const int code = log.Stop(0, 120.0);  // signal 0: just wait
    EXPECT_EQ(code, 0) << "(d) wbcd-log does not read the log: " << log.How() << "\n"
                       << Tail(log.out, 10);
    std::ifstream in(std::filesystem::path(out) / "summary.json");
    std::stringstream text;
    text << in.rdbuf();
    if (code == 0 && !text.str().empty()) {
      const nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, false);
      if (!j.is_discarded() && j.contains("log")) {
        nlohmann::json brief;
        for (const char* key :
             {"events", "robot_state_t", "reference_t", "command_t", "undecodable",
              "undecodable_by_channel", "ticks_missing", "tick_not_increasing"}) {
          if (j["log"].contains(key)) brief[key] = j["log"][key];
        }
        std::printf("(d) wbcd-log read the log (exit 0): %s\n", brief.dump().c_str());
      }
    }
  }

  // Handles what waits on the state URL for up to `ms`, then everything waiting on the inputs'
  // (the planner's references). Returns lcm::LCM::handleTimeout's for the state URL.
  int Handle(int ms) {
    const int n = lcm_->handleTimeout(ms);
    while (in_lcm_->handleTimeout(0) > 0) {
    }
    return n;
  }

  // Handles LCM for `seconds`.
  void Pump(double seconds) {
    const std::int64_t end = NowUs() + static_cast<std::int64_t>(seconds * 1e6);
    while (NowUs() < end) Handle(2);
  }
  bool PumpUntil(const std::function<bool()>& done, double timeout_s) {
    const std::int64_t end = NowUs() + static_cast<std::int64_t>(timeout_s * 1e6);
    while (NowUs() < end) {
      if (done()) return true;
      Handle(2);
    }
    return done();
  }
  bool WaitMode(int mode, double timeout_s) {
    return PumpUntil([&] { return heard_.state.mode == mode; }, timeout_s);
  }
  // The newest status after the ones in flight: 100 Hz, so 50 ms is several.
  Counters Now() {
    Pump(0.05);
    return Counters::Of(heard_.status, heard_.mode_changes);
  }

  // wbcd-cmd with `requests`, as an operator would run it; its exit code. LCM is handled
  // meanwhile (nothing of ours piles up in the socket).
  int Cmd(const std::vector<std::string>& requests) {
    std::vector<std::string> args = {Bin("wbcd-cmd"), "--config", config_};
    args.insert(args.end(), requests.begin(), requests.end());
    Process cmd{"wbcd-cmd", (dir_ / "wbcd-cmd.txt").string()};
    cmd.pid = Spawn(args, cmd.out);
    if (cmd.pid <= 0) return -3;
    const std::int64_t end = NowUs() + 10'000'000;
    while (NowUs() < end && cmd.Alive()) Handle(2);
    if (cmd.Alive()) return cmd.Stop(SIGKILL, 1.0);
    return WIFEXITED(cmd.exit_status) ? WEXITSTATUS(cmd.exit_status) : -1;
  }

  // (a)
  void ExpectAlive(const std::string& when, bool planner = true) {
    EXPECT_TRUE(daemon_.Alive()) << "(a) " << when << ": " << daemon_.How() << "\n"
                                 << Tail(daemon_.out, 10);
    if (planner) {
      EXPECT_TRUE(planner_.Alive()) << "(a) " << when << ": " << planner_.How() << "\n"
                                    << Tail(planner_.out, 10);
    }
    EXPECT_TRUE(logger_.Alive()) << "(a) " << when << ": " << logger_.How() << "\n"
                                 << Tail(logger_.out, 10);
  }
  // (c) over the fall window, then a new window.
  void ExpectStanding(const std::string& when) {
    EXPECT_LT(heard_.fall_tick, 0)
        << "(c) " << when << ": fell while ACTIVE at tick " << heard_.fall_tick << " (base height "
        << heard_.fall_height << " m, tilt " << heard_.fall_tilt << " rad)";
    std::printf("  %s: %lld ACTIVE states, base height >= %.3f m, tilt <= %.3f rad\n", when.c_str(),
                static_cast<long long>(heard_.active_states),
                heard_.active_states > 0 ? heard_.min_height : 0.0, heard_.max_tilt);
    heard_.ResetFallWindow();
  }
  // (b): E-stop and release through wbcd-cmd. The E-stop's damping phase (0.5 s) lets the
  // simulated robot sink to the ground; an ENABLE then faults at once (joint_limit), so the
  // test goes on with fresh processes (RestartRobot) rather than a re-enable.
  void ExpectEstopWorks(const std::string& when) {
    ASSERT_EQ(Cmd({"estop"}), 0);
    EXPECT_TRUE(WaitMode(wbc_status_t::MODE_ESTOP, 1.0))
        << "(b) " << when << ": wbcd-cmd estop did not reach MODE_ESTOP (mode "
        << ModeName(heard_.state.mode) << ")\n"
        << Tail(daemon_.out, 5);
    EXPECT_TRUE(PumpUntil([&] { return heard_.status.mode == wbc_status_t::MODE_ESTOP; }, 0.5))
        << "(b) " << when << ": wbc_status_t does not report MODE_ESTOP";
    Pump(0.6);
    ASSERT_EQ(Cmd({"release-estop"}), 0);
    EXPECT_TRUE(WaitMode(wbc_status_t::MODE_STANDBY, 1.0))
        << "(b) " << when << ": release-estop did not reach STANDBY (mode "
        << ModeName(heard_.state.mode) << ")\n"
        << Tail(daemon_.out, 5);
    std::printf("  (b) %s: wbcd-cmd estop: MODE_ESTOP; release-estop: STANDBY (base at %.2f m)\n",
                when.c_str(), heard_.state.p_WB[2]);
  }
  // (a), (c), (b) after an attack; then fresh processes for the next one unless `restart` is
  // false (the test's last attack).
  void AfterAttack(const std::string& name, bool restart = true, bool planner = true) {
    SCOPED_TRACE(name);
    std::printf("after %s:\n", name.c_str());
    ExpectAlive(name, planner);
    ExpectStanding(name);
    if (!daemon_.Alive()) return;
    ExpectEstopWorks(name);
    ExpectAlive(name + ", after the E-stop check", planner);
    if (restart) RestartRobot();
  }
  void RestartRobot(bool enable = true) {
    StopRobot();
    StartRobot(enable);
  }

  // The planner's newest reference, the moment it arrives (a copy older than a few ms would be
  // a jump from the planner's latest and fail the rate check), as the base of a forged one.
  // Capturing stops there: what the test publishes next is not the planner's.
  reference_t PlannerReference() {
    heard_.capture_planner_references = true;
    const std::int64_t seq = heard_.planner_reference.seq;
    EXPECT_TRUE(PumpUntil([&] { return heard_.planner_reference.seq != seq; }, 0.5))
        << "no reference from the planner";
    heard_.capture_planner_references = false;
    return heard_.planner_reference;
  }
  // Remembers a reference this test publishes, so that its echo is not taken for the planner's.
  void Forged(const Bytes& bytes) {
    heard_.forged.push_back(bytes);
    if (heard_.forged.size() > 64) heard_.forged.pop_front();
  }
  // A fresh command of our own session.
  command_t Command(std::int8_t request, std::int64_t session, std::int64_t seq,
                    const std::string& source = "attacker") {
    command_t c;
    c.utime = NowUs();
    c.session = session;
    c.seq = seq;
    c.request = request;
    c.source = source;
    return c;
  }
  // Publishes each of `messages` on `channel` at about 2 kHz, handling LCM in between (our own
  // socket hears them too). Paced: LCM queues at most 30 received messages per subscription
  // (lcm_subscription_set_queue_capacity's default) and drops the rest, so a burst would be
  // counted only in part by the daemon (the floods below measure that on purpose).
  void Publish(const std::string& channel, const std::vector<Bytes>& messages) {
    std::int64_t next = NowUs();
    for (std::size_t i = 0; i < messages.size(); ++i) {
      if (channel == kReferenceChannel) Forged(messages[i]);
      ASSERT_EQ(attacker_->Publish(channel, messages[i]), 0) << channel << " message " << i;
      next += 500;
      while (NowUs() < next) {
        if (Handle(0) <= 0) std::this_thread::sleep_for(std::chrono::microseconds(100));
      }
    }
  }
  // For `seconds`, each planner reference as it comes, then a forged copy with seq + 1 and
  // `change` applied (accepted in the planner's place if valid: the planner's next has that
  // seq), then a pause for LCM. Returns the number forged.
  std::int64_t PublishBetweenPlannerReferences(double seconds,
                                               const std::function<void(reference_t*)>& change) {
    const std::int64_t end = NowUs() + static_cast<std::int64_t>(seconds * 1e6);
    std::int64_t sent = 0;
    while (NowUs() < end) {
      reference_t r = PlannerReference();  // also handles LCM for 10-20 ms
      heard_.capture_planner_references = false;
      r.seq += 1;
      r.utime = NowUs();
      change(&r);
      const Bytes forged = wbcd::test::Encode(r);
      Forged(forged);
      EXPECT_EQ(attacker_->Publish(kReferenceChannel, forged), 0);
      ++sent;
    }
    Pump(0.2);
    return sent;
  }
  // Publishes references each of which the validator must refuse, non-finite (`nan_refs`) or out
  // of range (`range_refs`), and checks that every one was counted so and that nothing faulted.
  // Returns the counters before and after.
  std::pair<Counters, Counters> ExpectAllRefused(const std::vector<Bytes>& nan_refs,
                                                 const std::vector<Bytes>& range_refs,
                                                 const char* what) {
    const Counters before = Now();
    Publish(kReferenceChannel, nan_refs);
    Publish(kReferenceChannel, range_refs);
    Pump(0.3);
    const Counters after = Now();
    std::printf(
        "%s: %zu non-finite: references_rejected_nan +%lld; %zu out of range: "
        "references_rejected_range +%lld; accepted +%lld\n",
        what, nan_refs.size(),
        static_cast<long long>(after.references_rejected_nan - before.references_rejected_nan),
        range_refs.size(),
        static_cast<long long>(after.references_rejected_range - before.references_rejected_range),
        static_cast<long long>(after.references_accepted - before.references_accepted));
    EXPECT_EQ(after.references_rejected_nan - before.references_rejected_nan,
              static_cast<std::int64_t>(nan_refs.size()))
        << what;
    EXPECT_EQ(after.references_rejected_range - before.references_rejected_range,
              static_cast<std::int64_t>(range_refs.size()))
        << what;
    EXPECT_EQ(heard_.state.mode, wbc_status_t::MODE_ACTIVE) << what;
    EXPECT_EQ(after.mode_changes, before.mode_changes) << what << ": no fault, no mode change";
    return {before, after};
  }
  // Whether the planner's references flow: accepted and young, within `timeout_s`. The time
  // from `t0_us` (default: now) until they did [s], or -1.
  double WaitPlannerAccepted(double timeout_s, std::int64_t t0_us = -1) {
    const std::int64_t t0 = t0_us < 0 ? NowUs() : t0_us;
    const std::int64_t base = heard_.status.references_accepted;
    const bool ok = PumpUntil(
        [&] {
          return heard_.status.references_accepted >= base + 2 &&
                 heard_.status.reference_age_us >= 0 && heard_.status.reference_age_us < 30'000;
        },
        timeout_s);
    return ok ? SecondsSince(t0) : -1.0;
  }

  std::filesystem::path dir_;
  std::string log_path_;
  const std::string config_ = Source("config/wbcd.yaml");
  const std::string scenario_ = Source("config/scenarios/drive.yaml");
  std::unique_ptr<lcm::LCM> lcm_;     // lcm.state_url: state and status
  std::unique_ptr<lcm::LCM> in_lcm_;  // lcm.url: the planner's references
  std::unique_ptr<wbcd::test::RawLcm> attacker_;
  Heard heard_;
  Process logger_, daemon_, planner_;
  int runs_ = 0;
  int planner_runs_ = 0;
  bool stopped_ = false;
  std::mt19937_64 rng_{20261213};
};

// 1. Malformed strings and lengths, truncated, empty, wrong fingerprints and random bytes on
// every channel the daemon reads (WBCD_COMMAND, WBCD_REFERENCE), the one the planner reads
// (WBCD_STATE), and the status channels lcm-logger records and wbcd-log decodes.
TEST_F(AdversarialLcmTest, MalformedMessagesOnEveryChannel) {
  // 1a. command_t. The string length of `source` sits at byte 33.
  {
    const command_t valid = Command(command_t::REQUEST_NONE, 0x1a1a, 1);
    const Bytes bytes = wbcd::test::Encode(valid);
    ASSERT_EQ(bytes.size(), wbcd::test::kCommandStringLengthOffset + 4 + valid.source.size() + 1);
    std::vector<Bytes> bad;
    const std::int32_t right = static_cast<std::int32_t>(valid.source.size() + 1);
    for (std::int32_t length : {0, -1, kI32Max, kI32Min, right + 1, 65536, -65536}) {
      Bytes b = bytes;
      wbcd::test::PatchBe32(&b, wbcd::test::kCommandStringLengthOffset, length);
      bad.push_back(std::move(b));
    }
    const std::vector<Bytes> others = {
        wbcd::test::Encode(reference_t{}), wbcd::test::Encode(robot_state_t{}),
        wbcd::test::Encode(wbc_status_t{}), wbcd::test::Encode(wbcd::hal_status_t{})};
    for (Bytes& b : MalformedSet(bytes, 1, others, &rng_)) bad.push_back(std::move(b));
    std::int64_t undecodable = 0;
    for (const Bytes& b : bad) undecodable += wbcd::test::Decodes<command_t>(b) ? 0 : 1;
    // And one valid command with a 60 kB source (LCM fragments it): decoded, accepted, its name
    // cut for the journal.
    const command_t long_name = Command(command_t::REQUEST_NONE, 0x1a1b, 1,
                                        "wbcd-cmd" + std::string(60'000, 'x') + "\x1b[2J");
    const Counters before = Now();
    Publish(kCommandChannel, bad);
    Publish(kCommandChannel, {wbcd::test::Encode(long_name)});
    Pump(0.3);
    const Counters after = Now();
    std::printf(
        "1a: %zu malformed command_t (%lld undecodable): commands_rejected_decode +%lld, "
        "accepted +%lld, rejected_request +%lld, stale +%lld\n",
        bad.size(), static_cast<long long>(undecodable),
        static_cast<long long>(after.commands_rejected_decode - before.commands_rejected_decode),
        static_cast<long long>(after.commands_accepted - before.commands_accepted),
        static_cast<long long>(after.commands_rejected_request - before.commands_rejected_request),
        static_cast<long long>(after.commands_rejected_stale - before.commands_rejected_stale));
    EXPECT_EQ(after.commands_rejected_decode - before.commands_rejected_decode, undecodable);
    EXPECT_EQ(after.commands_accepted - before.commands_accepted, 1) << "the 60 kB source";
    EXPECT_EQ(heard_.state.mode, wbc_status_t::MODE_ACTIVE);
    EXPECT_GT(after.references_accepted - before.references_accepted, 20)
        << "the planner's references still flow";
    ASSERT_NO_FATAL_FAILURE(AfterAttack("1a malformed command_t"));
  }
  // 1b. reference_t (no strings or variable arrays: truncations, fingerprints, garbage).
  {
    const Bytes bytes = wbcd::test::Encode(PlannerReference());
    const std::vector<Bytes> others = {wbcd::test::Encode(Command(command_t::REQUEST_ESTOP, 1, 1)),
                                       wbcd::test::Encode(robot_state_t{}),
                                       wbcd::test::Encode(wbc_status_t{}),
                                       wbcd::test::Encode(wbcd::hal_status_t{})};
    heard_.capture_planner_references = false;
    const std::vector<Bytes> bad = MalformedSet(bytes, 1, others, &rng_);
    std::int64_t undecodable = 0;
    for (const Bytes& b : bad) undecodable += wbcd::test::Decodes<reference_t>(b) ? 0 : 1;
    const Counters before = Now();
    Publish(kReferenceChannel, bad);
    Pump(0.3);
    const Counters after = Now();
    heard_.capture_planner_references = true;
    std::printf(
        "1b: %zu malformed reference_t (%lld undecodable): references_rejected_decode "
        "+%lld; planner's accepted +%lld\n",
        bad.size(), static_cast<long long>(undecodable),
        static_cast<long long>(after.references_rejected_decode -
                               before.references_rejected_decode),
        static_cast<long long>(after.references_accepted - before.references_accepted));
    EXPECT_EQ(after.references_rejected_decode - before.references_rejected_decode, undecodable);
    EXPECT_EQ(after.commands_accepted - before.commands_accepted, 0)
        << "the command_t on the reference channel is not a command";
    EXPECT_EQ(heard_.state.mode, wbc_status_t::MODE_ACTIVE);
    EXPECT_GT(after.references_accepted - before.references_accepted, 20);
    ASSERT_NO_FATAL_FAILURE(AfterAttack("1b malformed reference_t"));
  }
  // 1c. What the planner reads (robot_state_t on WBCD_STATE) and the status messages the logger
  // records and wbcd-log decodes (wbc_status_t, hal_status_t with bad string lengths and
  // counts). Only messages that do not decode: a decodable forged state would be a spoof.
  {
    const Bytes state = wbcd::test::Encode(heard_.state);
    std::vector<Bytes> others = {wbcd::test::Encode(Command(command_t::REQUEST_ESTOP, 1, 1)),
                                 wbcd::test::Encode(PlannerReference())};
    std::vector<Bytes> bad_states;
    for (Bytes& b : MalformedSet(state, 7, others, &rng_)) {
      if (!wbcd::test::Decodes<robot_state_t>(b)) bad_states.push_back(std::move(b));
    }
    wbc_status_t status = heard_.status;
    status.reason_text = "forged";
    wbcd::hal_status_t hal;
    hal.num_devices = 2;
    hal.device_name = {"lf_wheel", "rf_wheel"};
    hal.device_state = {0, 0};
    hal.device_error_code = {0, 0};
    hal.device_age_us = {0, 0};
    hal.device_timeouts = {0, 0};
    hal.device_emcy_count = {0, 0};
    hal.device_rx_frames = {0, 0};
    hal.device_bad_frames = {0, 0};
    hal.device_resets = {0, 0};
    hal.num_buses = 1;
    hal.bus_name = {"can0"};
    hal.bus_state = {0};
    hal.bus_rx_frames = {0};
    hal.bus_tx_frames = {0};
    hal.bus_error_frames = {0};
    hal.bus_tx_dropped = {0};
    hal.bus_rx_dropped = {0};
    hal.bus_bad_frames = {0};
    hal.bus_load = {0.0};
    const std::vector<std::int32_t> lengths = {0, -1, kI32Max, kI32Min};
    const std::vector<Bytes> bad_status =
        UndecodableMutations<wbc_status_t>(wbcd::test::Encode(status), lengths);
    const std::vector<Bytes> bad_hal =
        UndecodableMutations<wbcd::hal_status_t>(wbcd::test::Encode(hal), lengths);
    const std::int64_t planner_refs_before = Now().references_accepted;
    Publish(kStateChannel, bad_states);
    Publish(kStatusChannel, bad_status);
    Publish(kHalStatusChannel, bad_hal);
    Pump(0.5);
    std::printf("1c: %zu malformed robot_state_t, %zu wbc_status_t, %zu hal_status_t\n",
                bad_states.size(), bad_status.size(), bad_hal.size());
    EXPECT_GT(Now().references_accepted - planner_refs_before, 30)
        << "the planner still publishes and its references are accepted";
    EXPECT_EQ(heard_.state.mode, wbc_status_t::MODE_ACTIVE);
    ASSERT_NO_FATAL_FAILURE(
        AfterAttack("1c malformed robot_state_t, wbc_status_t, hal_status_t", /*restart=*/false));
  }
}

// 2. NaN, infinities and huge values in every field of reference_t: rejected (nan, range); a
// huge value in a field the validator does not bound (a wheel angle while driving, the arm
// posture without use_arm_posture) must do no harm.
TEST_F(AdversarialLcmTest, NanInfAndHugeReferences) {
  struct Field {
    const char* name;
    double* (*at)(reference_t&);
    int n;
    bool range_checked;  // by the validator (a huge value is rejected as range)
  };
  const std::vector<Field> fields = {
      {"p_WG", [](reference_t& r) { return r.p_WG; }, 3, true},
      {"v_WG", [](reference_t& r) { return r.v_WG; }, 3, true},
      {"a_WG", [](reference_t& r) { return r.a_WG; }, 3, true},
      {"w_G", [](reference_t& r) { return r.w_G; }, 3, true},
      {"quat_WB_xyzw", [](reference_t& r) { return r.quat_WB_xyzw; }, 4, true},
      {"w_WB_W", [](reference_t& r) { return r.w_WB_W; }, 3, true},
      {"q_wheel", [](reference_t& r) { return r.q_wheel; }, 4, false},
      {"qd_wheel", [](reference_t& r) { return r.qd_wheel; }, 4, true},
      {"qdd_wheel", [](reference_t& r) { return r.qdd_wheel; }, 4, true},
      {"p_WE", [](reference_t& r) { return r.p_WE; }, 3, true},
      {"v_WE", [](reference_t& r) { return r.v_WE; }, 3, true},
      {"a_WE", [](reference_t& r) { return r.a_WE; }, 3, true},
      {"quat_WE_xyzw", [](reference_t& r) { return r.quat_WE_xyzw; }, 4, true},
      {"w_WE", [](reference_t& r) { return r.w_WE; }, 3, true},
      {"dw_WE", [](reference_t& r) { return r.dw_WE; }, 3, true},
      {"suspension_x_B", [](reference_t& r) { return r.suspension_x_B; }, 4, true},
      {"q_arm_posture", [](reference_t& r) { return r.q_arm_posture; }, 6, false},
  };
  const reference_t base = PlannerReference();
  heard_.capture_planner_references = false;
  std::vector<Bytes> nan_refs, range_refs;
  const double kNan = std::numeric_limits<double>::quiet_NaN();
  const double kInf = std::numeric_limits<double>::infinity();
  for (const Field& f : fields) {
    for (int i = 0; i < f.n; ++i) {
      for (double v : {kNan, -kNan, kInf, -kInf, std::numeric_limits<double>::signaling_NaN()}) {
        reference_t r = base;
        r.seq = kI64Max;  // above anything: only the value can reject it
        f.at(r)[i] = v;
        nan_refs.push_back(wbcd::test::Encode(r));
      }
      if (!f.range_checked) continue;
      for (double v : {1e300, -1e300, DBL_MAX, -DBL_MAX, 1e20}) {
        reference_t r = base;
        r.seq = kI64Max;
        f.at(r)[i] = v;
        range_refs.push_back(wbcd::test::Encode(r));
      }
    }
  }
  // The arm posture is range-checked when it is used.
  for (int i = 0; i < 6; ++i) {
    reference_t r = base;
    r.seq = kI64Max;
    r.use_arm_posture = true;
    r.q_arm_posture[i] = 1e300;
    range_refs.push_back(wbcd::test::Encode(r));
  }
  for (std::int32_t validity : {0, -1, kI32Min, kI32Max, 10'000'001}) {
    reference_t r = base;
    r.seq = kI64Max;
    r.validity_us = validity;
    range_refs.push_back(wbcd::test::Encode(r));
  }
  for (std::int8_t mode : {std::int8_t{2}, std::int8_t{-1}, std::int8_t{127}}) {
    reference_t r = base;
    r.seq = kI64Max;
    r.wheel_mode[1] = mode;
    range_refs.push_back(wbcd::test::Encode(r));
  }
  ExpectAllRefused(nan_refs, range_refs, "2a NaN, inf and out-of-range references");
  ASSERT_NO_FATAL_FAILURE(AfterAttack("2a NaN, inf and out-of-range references"));

  // 2b. Huge values the validator lets through, for 0.3 s interleaved with the planner's
  // references (a copy of each with seq + 1: accepted, and the planner's next, with that seq,
  // refused): the wheel angles while driving (ignored), the arm posture without use_arm_posture
  // (ignored), then the wheel angles with the wheels held (the governor bounds a held wheel's
  // angle error).
  struct Variant {
    const char* name;
    std::function<void(reference_t*)> apply;
  };
  const std::vector<Variant> variants = {
      {"q_wheel 1e300 (driving)",
       [](reference_t* r) {
         for (double& q : r->q_wheel) q = 1e300;
       }},
      {"q_arm_posture 1e300 unused",
       [](reference_t* r) {
         r->use_arm_posture = false;  // the planner sends true: the nominal posture applies
         for (double& q : r->q_arm_posture) q = 1e300;
       }},
      {"q_wheel -DBL_MAX held",
       [](reference_t* r) {
         for (int w = 0; w < 4; ++w) {
           r->q_wheel[w] = -DBL_MAX;
           r->wheel_mode[w] = reference_t::WHEEL_HOLD;
         }
       }},
  };
  for (const Variant& v : variants) {
    const Counters b = Now();
    const std::int64_t sent = PublishBetweenPlannerReferences(0.3, v.apply);
    const Counters a = Now();
    std::printf(
        "2b: %s: %lld sent, accepted +%lld (the planner's among them), rejected_seq "
        "+%lld, rejected_range +%lld, governor-limited ticks +%lld, mode %s\n",
        v.name, static_cast<long long>(sent),
        static_cast<long long>(a.references_accepted - b.references_accepted),
        static_cast<long long>(a.references_rejected_seq - b.references_rejected_seq),
        static_cast<long long>(a.references_rejected_range - b.references_rejected_range),
        static_cast<long long>(a.governor_limited_ticks - b.governor_limited_ticks),
        ModeName(heard_.state.mode));
    EXPECT_EQ(heard_.state.mode, wbc_status_t::MODE_ACTIVE) << v.name;
    EXPECT_EQ(a.mode_changes, b.mode_changes) << v.name << ": no fault";
    ASSERT_NO_FATAL_FAILURE(
        AfterAttack(std::string("2b ") + v.name, /*restart=*/&v != &variants.back()));
  }
}

// 2c. The hand's force row (docs/daemon.md, "Reference validation" and "Reference governor").
// Rows the validator must refuse (non-finite values whatever the mode, unknown modes, an axis
// that is not unit, a force below 0 or above controller.hand_force.max_force_n) are counted as
// NaN or range. Rows it lets through at their most aggressive: 50 N (the bound) regulated along
// an axis reversed on every message, from 0 N, with the hand in free space, for 1 s interleaved
// with the planner's references. Without a wrist sensor the daemon feeds that push forward; the
// governor ramps it in and turns the axis at its rate, and the robot stands.
TEST_F(AdversarialLcmTest, HostileHandForceRows) {
  const reference_t base = PlannerReference();
  heard_.capture_planner_references = false;
  const double kNan = std::numeric_limits<double>::quiet_NaN();
  const double kInf = std::numeric_limits<double>::infinity();
  auto row = [&base](std::int8_t mode, double x, double y, double z, double force) {
    reference_t r = base;
    r.seq = kI64Max;  // above anything: only the row can reject it
    r.hand_force_mode = mode;
    r.hand_force_axis_W[0] = x;
    r.hand_force_axis_W[1] = y;
    r.hand_force_axis_W[2] = z;
    r.hand_force_n = force;
    return wbcd::test::Encode(r);
  };
  std::vector<Bytes> nan_refs, range_refs;
  for (const std::int8_t mode : {reference_t::HAND_FORCE_NONE, reference_t::HAND_FORCE_REGULATE,
                                 reference_t::HAND_FORCE_LIMIT}) {
    for (const double v : {kNan, kInf, -kInf}) {
      nan_refs.push_back(row(mode, v, 0.0, 1.0, 5.0));
      nan_refs.push_back(row(mode, 0.0, v, 1.0, 5.0));
      nan_refs.push_back(row(mode, 0.0, 0.0, v, 5.0));
      nan_refs.push_back(row(mode, 0.0, 0.0, 1.0, v));
    }
  }
  for (const std::int8_t mode : {std::int8_t{3}, std::int8_t{-1}, std::int8_t{127}}) {
    range_refs.push_back(row(mode, 0.0, 0.0, 1.0, 5.0));
  }
  for (const std::int8_t mode : {reference_t::HAND_FORCE_REGULATE, reference_t::HAND_FORCE_LIMIT}) {
    range_refs.push_back(row(mode, 0.0, 0.0, 0.0, 5.0));   // no direction
    range_refs.push_back(row(mode, 0.0, 0.0, 2.0, 5.0));   // |n| 2
    range_refs.push_back(row(mode, 0.0, 0.5, 0.0, 5.0));   // |n| 0.5
    range_refs.push_back(row(mode, 1.0, 1.0, 0.0, 5.0));   // |n| sqrt 2
    range_refs.push_back(row(mode, 0.0, 0.0, 1.0, -1.0));  // a pull
    range_refs.push_back(row(mode, 0.0, 0.0, 1.0, -DBL_MAX));
    range_refs.push_back(row(mode, 0.0, 0.0, 1.0, 50.001));  // above max_force_n (50)
    range_refs.push_back(row(mode, 0.0, 0.0, 1.0, 1e300));
    range_refs.push_back(row(mode, 0.0, 0.0, 1.0, DBL_MAX));
  }
  const auto [before, after] = ExpectAllRefused(nan_refs, range_refs, "2c refused force rows");
  EXPECT_EQ(after.hand_force_ticks, before.hand_force_ticks) << "no refused row ran";
  ASSERT_NO_FATAL_FAILURE(AfterAttack("2c refused force rows"));

  const Counters b = Now();
  double sign = 1.0;
  const std::int64_t sent = PublishBetweenPlannerReferences(1.0, [&sign](reference_t* r) {
    r->hand_force_mode = reference_t::HAND_FORCE_REGULATE;
    r->hand_force_axis_W[0] = sign;  // forwards, backwards: the base's pitch axis' lever
    r->hand_force_axis_W[1] = r->hand_force_axis_W[2] = 0.0;
    r->hand_force_n = 50.0;
    sign = -sign;
  });
  const Counters a = Now();
  std::printf(
      "2c: 50 N regulated, axis reversed per message: %lld sent, accepted +%lld, hand force "
      "ticks +%lld, governor-limited ticks +%lld, mode %s\n",
      static_cast<long long>(sent),
      static_cast<long long>(a.references_accepted - b.references_accepted),
      static_cast<long long>(a.hand_force_ticks - b.hand_force_ticks),
      static_cast<long long>(a.governor_limited_ticks - b.governor_limited_ticks),
      ModeName(heard_.state.mode));
  EXPECT_GT(a.references_accepted - b.references_accepted, sent / 2);
  EXPECT_GT(a.hand_force_ticks - b.hand_force_ticks, 500) << "the row ran through the daemon";
  EXPECT_GT(a.governor_limited_ticks - b.governor_limited_ticks, 500) << "and was governed";
  EXPECT_EQ(heard_.state.mode, wbc_status_t::MODE_ACTIVE);
  EXPECT_EQ(a.mode_changes, b.mode_changes) << "no fault";
  ASSERT_NO_FATAL_FAILURE(AfterAttack("2c 50 N regulated, axis reversed", /*restart=*/false));
}

// 3. Future, past and extreme utime and seq, on command_t and reference_t: refused where they
// must be, and no lock-out afterwards.
TEST_F(AdversarialLcmTest, ExtremeUtimeAndSeq) {
  // 3a. command_t.
  {
    const std::int64_t now = NowUs();
    const std::vector<std::int64_t> stale_utimes = {kI64Min,
                                                    kI64Max,
                                                    0,
                                                    -1,
                                                    now - 10'000'000,
                                                    now + 10'000'000,
                                                    now - 1'500'000,
                                                    now + 1'500'000,
                                                    now + 1'000'000'000'000};
    std::vector<Bytes> stale;
    std::int64_t seq = 1;
    for (std::int8_t request : {command_t::REQUEST_DAMP, command_t::REQUEST_ENABLE,
                                command_t::REQUEST_CLEAR_FAULT, command_t::REQUEST_RELEASE_ESTOP}) {
      for (std::int64_t utime : stale_utimes) {
        command_t c = Command(request, 0x3a, seq++);
        c.utime = utime;
        stale.push_back(wbcd::test::Encode(c));
      }
    }
    Counters before = Now();
    Publish(kCommandChannel, stale);
    Pump(0.3);
    Counters after = Now();
    std::printf(
        "3a: %zu commands with a stale utime: commands_rejected_stale +%lld, accepted "
        "+%lld\n",
        stale.size(),
        static_cast<long long>(after.commands_rejected_stale - before.commands_rejected_stale),
        static_cast<long long>(after.commands_accepted - before.commands_accepted));
    EXPECT_EQ(after.commands_rejected_stale - before.commands_rejected_stale,
              static_cast<std::int64_t>(stale.size()));
    EXPECT_EQ(after.commands_accepted, before.commands_accepted);
    EXPECT_EQ(heard_.state.mode, wbc_status_t::MODE_ACTIVE) << "a stale DAMP was applied";
    EXPECT_EQ(after.mode_changes, before.mode_changes);

    // seq extremes, fresh utime: INT64_MIN, INT64_MAX accepted in their session; then replays
    // (a DAMP among them must not damp); sessions INT64_MIN and INT64_MAX, an empty source.
    before = Now();
    const std::vector<command_t> seqs = {
        Command(command_t::REQUEST_NONE, 0x3b, kI64Min),
        Command(command_t::REQUEST_NONE, 0x3b, kI64Min + 1),
        Command(command_t::REQUEST_NONE, 0x3b, kI64Max),
        Command(command_t::REQUEST_NONE, 0x3b, kI64Max),  // replay
        Command(command_t::REQUEST_NONE, 0x3b, 0),        // replay
        Command(command_t::REQUEST_DAMP, 0x3b, kI64Max),  // replay: must not damp
        Command(command_t::REQUEST_NONE, kI64Min, kI64Max, ""),
        Command(command_t::REQUEST_NONE, kI64Max, kI64Max, ""),
        Command(command_t::REQUEST_ENABLE, kI64Max, kI64Min, ""),  // replay
    };
    std::vector<Bytes> encoded;
    for (const command_t& c : seqs) encoded.push_back(wbcd::test::Encode(c));
    Publish(kCommandChannel, encoded);
    Pump(0.3);
    after = Now();
    std::printf(
        "3a: seq extremes: accepted +%lld, replay +%lld\n",
        static_cast<long long>(after.commands_accepted - before.commands_accepted),
        static_cast<long long>(after.commands_rejected_replay - before.commands_rejected_replay));
    EXPECT_EQ(after.commands_accepted - before.commands_accepted, 5);
    EXPECT_EQ(after.commands_rejected_replay - before.commands_rejected_replay, 4);
    EXPECT_EQ(heard_.state.mode, wbc_status_t::MODE_ACTIVE) << "a replayed DAMP was applied";

    // An E-stop needs nothing but a decodable message: utime, session and seq all INT64_MIN.
    command_t estop = Command(command_t::REQUEST_ESTOP, kI64Min, kI64Min, "");
    estop.utime = kI64Min;
    Publish(kCommandChannel, {wbcd::test::Encode(estop)});
    EXPECT_TRUE(WaitMode(wbc_status_t::MODE_ESTOP, 1.0))
        << "an E-stop with INT64_MIN utime, session and seq was not applied";
    Pump(0.6);
    ASSERT_EQ(Cmd({"release-estop"}), 0);
    EXPECT_TRUE(WaitMode(wbc_status_t::MODE_STANDBY, 1.0)) << "release-estop after it";
    ASSERT_NO_FATAL_FAILURE(AfterAttack("3a command_t utime and seq extremes"));
  }
  // 3b. reference_t: copies of the planner's newest reference with extreme utime (the daemon
  // uses its own clock) and seq.
  {
    const Counters before = Now();
    for (std::int64_t utime : {kI64Min, kI64Max, std::int64_t{0}, std::int64_t{-1}}) {
      reference_t r = PlannerReference();
      heard_.capture_planner_references = false;
      r.utime = utime;
      r.seq += 1;
      Publish(kReferenceChannel, {wbcd::test::Encode(r)});
    }
    for (std::int64_t seq : {kI64Min, std::int64_t{0}, std::int64_t{-1}}) {
      reference_t r = PlannerReference();
      heard_.capture_planner_references = false;
      r.seq = seq;
      Publish(kReferenceChannel, {wbcd::test::Encode(r)});
    }
    Pump(0.2);
    const Counters mid = Now();
    std::printf(
        "3b: utime extremes and low seq: accepted +%lld (with the planner's), "
        "rejected_seq +%lld\n",
        static_cast<long long>(mid.references_accepted - before.references_accepted),
        static_cast<long long>(mid.references_rejected_seq - before.references_rejected_seq));
    EXPECT_GE(mid.references_rejected_seq - before.references_rejected_seq, 3);
    EXPECT_EQ(heard_.state.mode, wbc_status_t::MODE_ACTIVE);

    // seq = INT64_MAX on a copy of the planner's newest reference: accepted (nothing tells it
    // from the planner's), and it outbids every later planner reference until the stream times
    // out (reference_timeout_s, 0.1 s); then the planner's must be accepted again.
    const Counters at = Now();
    reference_t r = PlannerReference();
    r.seq = kI64Max;
    r.utime = kI64Max;
    Publish(kReferenceChannel, {wbcd::test::Encode(r)});
    const std::int64_t t0 = NowUs();
    heard_.capture_planner_references = true;
    Pump(0.05);
    const Counters taken = Counters::Of(heard_.status, heard_.mode_changes);
    std::printf(
        "3b: seq INT64_MAX copy: accepted +%lld within 50 ms, rejected_seq +%lld, "
        "rejected_rate +%lld\n",
        static_cast<long long>(taken.references_accepted - at.references_accepted),
        static_cast<long long>(taken.references_rejected_seq - at.references_rejected_seq),
        static_cast<long long>(taken.references_rejected_rate - at.references_rejected_rate));
    EXPECT_GE(taken.references_rejected_seq - at.references_rejected_seq, 2)
        << "the copy did not outbid the planner (was it accepted?)";
    const double back_s = WaitPlannerAccepted(2.0, t0);
    const Counters after = Now();
    std::printf(
        "3b: seq INT64_MAX copy: the planner's references accepted again %s "
        "(rejected_seq +%lld, rejected_resume +%lld, reference age now %lld us)\n",
        back_s < 0
            ? "NEVER within 2 s"
            : (std::to_string(static_cast<int>(back_s * 1e3)) + " ms after the attack").c_str(),
        static_cast<long long>(after.references_rejected_seq - at.references_rejected_seq),
        static_cast<long long>(after.references_rejected_resume - at.references_rejected_resume),
        static_cast<long long>(heard_.status.reference_age_us));
    EXPECT_GE(back_s, 0.0) << "lock-out: the planner's references are not accepted again";
    EXPECT_LT(back_s, 0.3) << "the planner's references came back only after " << back_s << " s";
    EXPECT_EQ(heard_.state.mode, wbc_status_t::MODE_ACTIVE);
    ASSERT_NO_FATAL_FAILURE(
        AfterAttack("3b reference_t utime and seq extremes", /*restart=*/false));
  }
}

// 4. Spoofed sources: command_t from "wbcd-cmd" with seq INT64_MAX in guessed sessions (the
// fallback session of wbcd-cmd, small numbers, the extremes) and more sessions than the gate's
// table holds, and a spoofed E-stop (applied by design); the real wbcd-cmd estop,
// release-estop and enable must all still work on the same daemon.
TEST_F(AdversarialLcmTest, SpoofedWbcdCmdSessions) {
  auto spoofs = [this](std::size_t* sessions_out) {
    std::vector<Bytes> out;
    std::vector<std::int64_t> sessions = {0, 1, -1, kI64Min, kI64Max, NowUs(), NowUs() + 1};
    for (std::int64_t s = 100; s < 140; ++s) sessions.push_back(s);  // beyond the 32 entries
    for (std::int64_t s : sessions) {
      out.push_back(wbcd::test::Encode(Command(command_t::REQUEST_NONE, s, kI64Max, "wbcd-cmd")));
      out.push_back(wbcd::test::Encode(Command(command_t::REQUEST_ENABLE, s, kI64Max, "wbcd-cmd")));
    }
    // Names that print as, or cut to, "wbcd-cmd"-like ones.
    out.push_back(wbcd::test::Encode(
        Command(command_t::REQUEST_NONE, 0, kI64Max, std::string("wbcd-cmd\0x", 10))));
    out.push_back(wbcd::test::Encode(
        Command(command_t::REQUEST_NONE, 0, kI64Max, "wbcd-cmd" + std::string(100, ' '))));
    *sessions_out = sessions.size();
    return out;
  };
  // 4a. While ACTIVE: nothing changes.
  {
    std::size_t sessions = 0;
    const std::vector<Bytes> forged = spoofs(&sessions);
    const Counters before = Now();
    Publish(kCommandChannel, forged);
    Pump(0.3);
    const Counters after = Now();
    std::printf(
        "4a: %zu spoofed commands from \"wbcd-cmd\" (%zu sessions, seq INT64_MAX) while "
        "ACTIVE: accepted +%lld, refused by the state machine +%lld\n",
        forged.size(), sessions,
        static_cast<long long>(after.commands_accepted - before.commands_accepted),
        static_cast<long long>(after.requests_refused - before.requests_refused));
    EXPECT_EQ(heard_.state.mode, wbc_status_t::MODE_ACTIVE);
    EXPECT_EQ(after.mode_changes, before.mode_changes);
    ASSERT_NO_FATAL_FAILURE(AfterAttack(
        "4a spoofed wbcd-cmd sessions with seq INT64_MAX, while ACTIVE", /*restart=*/false));
  }
  // 4b. In STANDBY (torque off: the simulated world stands still, the robot stays up), the same
  // spoofs and a spoofed E-stop (session 0, seq INT64_MAX); then the real wbcd-cmd release-estop,
  // estop, release-estop and enable, one after the other on this daemon.
  {
    RestartRobot(/*enable=*/false);
    std::size_t sessions = 0;
    const std::vector<Bytes> forged = spoofs(&sessions);
    Publish(kCommandChannel, forged);
    Publish(kCommandChannel,
            {wbcd::test::Encode(Command(command_t::REQUEST_ESTOP, 0, kI64Max, "wbcd-cmd"))});
    EXPECT_TRUE(WaitMode(wbc_status_t::MODE_ESTOP, 1.0)) << "a spoofed E-stop was not applied";
    Pump(0.6);
    ASSERT_EQ(Cmd({"release-estop"}), 0);
    EXPECT_TRUE(WaitMode(wbc_status_t::MODE_STANDBY, 1.0))
        << "real release-estop after a spoofed E-stop (mode " << ModeName(heard_.state.mode) << ")";
    Pump(0.6);
    ASSERT_EQ(Cmd({"estop"}), 0);
    EXPECT_TRUE(WaitMode(wbc_status_t::MODE_ESTOP, 1.0))
        << "real estop after the spoofs (mode " << ModeName(heard_.state.mode) << ")";
    Pump(0.6);
    ASSERT_EQ(Cmd({"release-estop"}), 0);
    EXPECT_TRUE(WaitMode(wbc_status_t::MODE_STANDBY, 1.0))
        << "real release-estop (mode " << ModeName(heard_.state.mode) << ")";
    Pump(0.6);
    heard_.ResetFallWindow();
    ASSERT_EQ(Cmd({"enable"}), 0);
    EXPECT_TRUE(WaitMode(wbc_status_t::MODE_ACTIVE, 1.0))
        << "real enable after the spoofs (mode " << ModeName(heard_.state.mode) << ")\n"
        << Tail(daemon_.out, 5);
    Pump(1.0);
    std::printf(
        "4b: spoofed E-stop applied; real release-estop, estop, release-estop, enable "
        "all applied; mode %s\n",
        ModeName(heard_.state.mode));
    ASSERT_NO_FATAL_FAILURE(
        AfterAttack("4b spoofed E-stop, then the real wbcd-cmd", /*restart=*/false));
  }
}

// 5. A command storm: ENABLE and DAMP alternating at 2 kHz for 2 s (fresh, valid, one session):
// the dwell lets at most one torque-raising transition through per command_dwell_s.
TEST_F(AdversarialLcmTest, EnableDampStorm) {
  const Counters before = Now();
  std::atomic<std::int64_t> sent{0};
  std::thread storm([&sent] {
    wbcd::test::RawLcm lcm(kUrl);
    const std::int64_t t0 = NowUs();
    std::int64_t k = 0;
    while (NowUs() - t0 < 2'000'000) {
      // Catch up to 2 kHz since t0 (sleeps are coarser than 500 us here).
      const std::int64_t due = (NowUs() - t0) / 500;
      for (; k <= due; ++k) {
        command_t c;
        c.utime = NowUs();
        c.session = 0x5707;
        c.seq = k + 1;
        c.request = (k % 2 == 0) ? command_t::REQUEST_ENABLE : command_t::REQUEST_DAMP;
        c.source = "storm";
        lcm.Publish(kCommandChannel, wbcd::test::Encode(c));
      }
      sent.store(k);
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  });
  const std::int64_t t0 = NowUs();
  std::vector<double> transition_times;
  std::int32_t last = before.transitions;
  while (NowUs() - t0 < 2'100'000) {
    Handle(2);
    if (heard_.status.transitions > last) {
      for (std::int32_t n = last; n < heard_.status.transitions; ++n) {
        transition_times.push_back(SecondsSince(t0));
      }
      last = heard_.status.transitions;
    }
  }
  storm.join();
  Pump(0.2);
  const Counters after = Now();
  const double storm_s = 2.0;
  const int transitions = after.transitions - before.transitions;
  // The most transitions in any 1 s window.
  int per_s = 0;
  for (std::size_t i = 0; i < transition_times.size(); ++i) {
    int n = 0;
    for (std::size_t j = i; j < transition_times.size(); ++j) {
      if (transition_times[j] - transition_times[i] < 1.0) ++n;
    }
    per_s = std::max(per_s, n);
  }
  std::printf(
      "5: %lld commands in %.1f s: accepted +%lld, refused +%lld (debounced +%lld); %d "
      "transitions (at most %d in any 1 s), mode now %s\n",
      static_cast<long long>(sent.load()), storm_s,
      static_cast<long long>(after.commands_accepted - before.commands_accepted),
      static_cast<long long>(after.requests_refused - before.requests_refused),
      static_cast<long long>(after.requests_debounced - before.requests_debounced), transitions,
      per_s, ModeName(heard_.state.mode));
  EXPECT_GT(after.requests_debounced - before.requests_debounced, 0);
  EXPECT_LE(per_s, 5) << "transitions per second";
  EXPECT_LE(transitions, 11) << "transitions in " << storm_s << " s";
  ExpectAlive("5 storm");
  // The storm's first DAMP lets the simulated robot sink for the dwell time (0.5 s of joint
  // damping: base ~0.29 m, tilt ~0.23 rad). An ENABLE then used to run the controller on the
  // fallen robot, which faulted at once (joint_limit); the RT loop now refuses ENABLE while a
  // joint is beyond its limit (docs/daemon.md, "The safety state machine").
  EXPECT_LT(heard_.fall_tick, 0) << "(c) 5 storm: fell while ACTIVE at tick " << heard_.fall_tick
                                 << " (base height " << heard_.fall_height << " m, tilt "
                                 << heard_.fall_tilt << " rad)";
  std::printf("5: while ACTIVE during the storm: base height >= %.3f m, tilt <= %.3f rad\n",
              heard_.active_states > 0 ? heard_.min_height : 0.0, heard_.max_tilt);
  heard_.ResetFallWindow();
  ASSERT_NO_FATAL_FAILURE(AfterAttack("5 ENABLE/DAMP storm at 2 kHz", /*restart=*/false));
}

// Wall-clock time [us]: lcm-logger stamps each event with its receive time on this clock.
std::int64_t RealtimeUs() {
  timespec t{};
  clock_gettime(CLOCK_REALTIME, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000 + t.tv_nsec / 1000;
}

// Publishes `make(k)` on `channel` from a thread of its own at `rate_hz` for `seconds`, catching
// up in bursts (sleeps here are coarser than the period); the number sent.
std::int64_t Flood(const std::string& channel, double rate_hz, double seconds,
                   const std::function<Bytes(std::int64_t)>& make, std::atomic<bool>* done) {
  wbcd::test::RawLcm lcm(kUrl);
  const std::int64_t t0 = NowUs();
  const double period_us = 1e6 / rate_hz;
  std::int64_t k = 0;
  while (NowUs() - t0 < static_cast<std::int64_t>(seconds * 1e6)) {
    const auto due = static_cast<std::int64_t>(static_cast<double>(NowUs() - t0) / period_us);
    for (; k <= due; ++k) lcm.Publish(channel, make(k));
    std::this_thread::sleep_for(std::chrono::microseconds(20));
  }
  done->store(true);
  return k;
}

// 6. Floods at 20 kHz for 1 s. 6a: valid-looking references 2 m ahead of the planner's
// (rejected: a jump) while the planner's go on; measured: how many robot_state_t the logger (and
// this test, and the daemon's ring) lost meanwhile. 6b: undecodable junk on WBCD_COMMAND with
// valid commands of our own among it (100 Hz), as an E-stop would be: how many get through.
TEST_F(AdversarialLcmTest, Floods) {
  std::int64_t tick_start = 0, tick_end = 0, wall_start = 0, wall_end = 0;
  {
    reference_t far = PlannerReference();
    far.p_WG[0] += 2.0;
    far.p_WE[0] += 2.0;
    const Counters before = Now();
    tick_start = heard_.state.tick;
    wall_start = RealtimeUs();
    const std::int64_t heard_gaps_before = heard_.gaps;
    const std::int64_t states_before = heard_.states;
    std::atomic<bool> done{false};
    std::int64_t sent = 0;
    std::thread flood([&] {
      sent = Flood(
          kReferenceChannel, 20'000.0, 1.0,
          [&far](std::int64_t k) {
            reference_t r = far;
            r.seq = kI64Max / 2 + k;
            r.utime = NowUs();
            return wbcd::test::Encode(r);
          },
          &done);
    });
    const std::int64_t t0 = NowUs();
    while (!done.load()) Handle(2);
    flood.join();
    const double flood_s = SecondsSince(t0);
    tick_end = heard_.state.tick;
    wall_end = RealtimeUs();
    Pump(0.2);
    const Counters after = Now();
    heard_.capture_planner_references = true;
    std::printf(
        "6a: %lld references in %.2f s (%.0f Hz): rejected_rate +%lld, rejected_resume +%lld "
        "(%lld not counted: dropped by LCM), accepted +%lld (the planner's, 100 Hz), ring drops "
        "+%lld, %lld daemon ticks; this test heard %lld states and missed %lld\n",
        static_cast<long long>(sent), flood_s, static_cast<double>(sent) / flood_s,
        static_cast<long long>(after.references_rejected_rate - before.references_rejected_rate),
        static_cast<long long>(after.references_rejected_resume -
                               before.references_rejected_resume),
        static_cast<long long>(
            sent - (after.references_rejected_rate - before.references_rejected_rate) -
            (after.references_rejected_resume - before.references_rejected_resume)),
        static_cast<long long>(after.references_accepted - before.references_accepted),
        static_cast<long long>(after.state_ring_dropped - before.state_ring_dropped),
        static_cast<long long>(tick_end - tick_start),
        static_cast<long long>(heard_.states - states_before),
        static_cast<long long>(heard_.gaps - heard_gaps_before));
    EXPECT_GT(sent, 15'000) << "the flood did not reach 20 kHz here";
    EXPECT_EQ(heard_.state.mode, wbc_status_t::MODE_ACTIVE);
    EXPECT_EQ(after.mode_changes, before.mode_changes) << "no fault during the flood";
    EXPECT_GT(after.references_accepted - before.references_accepted, 50)
        << "the planner's references still got through the flood";
    ASSERT_NO_FATAL_FAILURE(AfterAttack("6a reference flood at 20 kHz"));
  }
  {
    const Counters before = Now();
    std::atomic<bool> done{false};
    std::int64_t sent = 0;
    std::int64_t probes = 0;
    std::thread flood([&] {
      std::mt19937_64 rng(6);
      sent = Flood(
          kCommandChannel, 20'000.0, 1.0,
          [&](std::int64_t k) {
            if (k % 200 == 100) {  // every 10 ms: a valid command (NONE), our own session
              ++probes;
              return wbcd::test::Encode(Command(command_t::REQUEST_NONE, 0x6b, k));
            }
            return wbcd::test::RandomBytes(&rng, 8 + static_cast<std::size_t>(k % 64));
          },
          &done);
    });
    while (!done.load()) Handle(2);
    flood.join();
    Pump(0.2);
    const Counters after = Now();
    const std::int64_t probes_accepted = after.commands_accepted - before.commands_accepted;
    const std::int64_t junk_counted =
        after.commands_rejected_decode - before.commands_rejected_decode;
    std::printf(
        "6b: %lld commands in 1 s (20 kHz), %lld of them valid (100 Hz): %lld valid "
        "accepted (%lld LOST), %lld junk counted (%lld of %lld dropped by LCM before the "
        "gate)\n",
        static_cast<long long>(sent), static_cast<long long>(probes),
        static_cast<long long>(probes_accepted), static_cast<long long>(probes - probes_accepted),
        static_cast<long long>(junk_counted), static_cast<long long>(sent - probes - junk_counted),
        static_cast<long long>(sent - probes));
    EXPECT_EQ(heard_.state.mode, wbc_status_t::MODE_ACTIVE);
    // Load-dependent (1 to 11 % of the valid ones lost in the runs so far): printed, and shown
    // deterministically by the bursts below.

    // Bursts: 3000 junk messages back to back, then one valid command; ten times.
    const Counters burst_before = Now();
    std::mt19937_64 rng(66);
    int burst_probes = 0;
    for (int trial = 0; trial < 10; ++trial) {
      for (int i = 0; i < 3000; ++i) {
        attacker_->Publish(kCommandChannel, wbcd::test::RandomBytes(&rng, 16));
      }
      attacker_->Publish(kCommandChannel,
                         wbcd::test::Encode(Command(command_t::REQUEST_NONE, 0x6c, trial + 1)));
      ++burst_probes;
      Pump(0.05);
    }
    Pump(0.2);
    const Counters burst_after = Now();
    const std::int64_t burst_accepted =
        burst_after.commands_accepted - burst_before.commands_accepted;
    std::printf(
        "6b: 10 bursts of 3000 junk commands, each followed by a valid one: %lld of %d "
        "valid accepted (%lld LOST), %lld of 30000 junk counted\n",
        static_cast<long long>(burst_accepted), burst_probes,
        static_cast<long long>(burst_probes - burst_accepted),
        static_cast<long long>(burst_after.commands_rejected_decode -
                               burst_before.commands_rejected_decode));
    // A valid command behind a burst of junk on WBCD_COMMAND used to be dropped before
    // CommandGate saw it (liblcm's 30-message queue, one message per poll). The daemon now reads
    // the socket itself, every datagram waiting, with a 4 MiB receive buffer
    // (daemon/lcm_udp_receiver.h), and wbcd-cmd sends an E-stop three times.
    EXPECT_EQ(burst_accepted, burst_probes) << "valid commands lost behind bursts of junk";
    // The same with an E-stop behind the burst (shown, not asserted: the outcome is a draw).
    for (int i = 0; i < 3000; ++i) {
      attacker_->Publish(kCommandChannel, wbcd::test::RandomBytes(&rng, 16));
    }
    attacker_->Publish(kCommandChannel,
                       wbcd::test::Encode(Command(command_t::REQUEST_ESTOP, 0x6d, 1, "operator")));
    const bool estop_applied = WaitMode(wbc_status_t::MODE_ESTOP, 0.5);
    std::printf("6b: an E-stop behind a burst of 3000 junk commands: %s\n",
                estop_applied ? "applied" : "LOST (the robot stays ACTIVE)");
    ASSERT_NO_FATAL_FAILURE(AfterAttack("6b junk flood on WBCD_COMMAND", /*restart=*/false));
  }

  // The logger's file: robot_state_t ticks over 6a's flood (its first daemon run, by the
  // logger's receive time).
  StopAll();
  lcm_eventlog_t* log = lcm_eventlog_create(log_path_.c_str(), "r");
  ASSERT_NE(log, nullptr);
  std::set<std::int64_t> ticks;
  std::int64_t references_logged = 0;
  for (lcm_eventlog_event_t* e = lcm_eventlog_read_next_event(log); e != nullptr;
       e = lcm_eventlog_read_next_event(log)) {
    const std::string channel(e->channel, static_cast<std::size_t>(e->channellen));
    const bool in_window =
        e->timestamp >= wall_start - 50'000 && e->timestamp <= wall_end + 300'000;
    if (channel == kStateChannel && in_window) {
      robot_state_t s{};
      if (s.decode(e->data, 0, static_cast<int>(e->datalen)) >= 0 && s.tick >= tick_start &&
          s.tick <= tick_end) {
        ticks.insert(s.tick);
      }
    } else if (channel == kReferenceChannel && in_window) {
      ++references_logged;
    }
    lcm_eventlog_free_event(e);
  }
  lcm_eventlog_destroy(log);
  const std::int64_t expected = tick_end - tick_start + 1;
  const std::int64_t lost = expected - static_cast<std::int64_t>(ticks.size());
  std::printf(
      "6a: LOGGER LOSSES DURING THE REFERENCE FLOOD: %lld of %lld robot_state_t ticks (%.2f %%) "
      "missing in the log (ticks %lld..%lld); it logged %lld reference_t meanwhile\n",
      static_cast<long long>(lost), static_cast<long long>(expected),
      100.0 * static_cast<double>(lost) / static_cast<double>(expected),
      static_cast<long long>(tick_start), static_cast<long long>(tick_end),
      static_cast<long long>(references_logged));
  // With the state and the inputs on one port the logger lost 6 to 66 % of these ticks
  // (docs/logging.md, "Floods and broken framing"); on its own port the flood never reaches its
  // socket. 1 % leaves room for a loaded machine, not for the flood.
  EXPECT_GT(expected, 100) << "the daemon hardly ticked during the flood";
  EXPECT_LE(lost, expected / 100) << "the flood on lcm.url reached the state log";
  EXPECT_EQ(references_logged, 0) << "the state URL carries no inputs";
}

// 7. A stopped and resumed planner (SIGSTOP 2 s, SIGCONT), then a killed one (SIGKILL) and a
// restarted one: the daemon holds meanwhile, stays ACTIVE without a QP fault, and takes the
// planner's references again.
TEST_F(AdversarialLcmTest, StoppedKilledAndRestartedPlanner) {
  {
    const Counters before = Now();
    ASSERT_EQ(kill(planner_.pid, SIGSTOP), 0);
    std::int64_t max_age_us = 0;
    int max_qp_failures = 0;
    const std::int64_t t0 = NowUs();
    while (NowUs() - t0 < 2'000'000) {
      Handle(2);
      max_age_us = std::max(max_age_us, heard_.status.reference_age_us);
      max_qp_failures = std::max(max_qp_failures, heard_.status.qp_consecutive_failures);
    }
    const Counters stopped = Now();
    std::printf(
        "7a: planner stopped 2 s: reference age up to %.0f ms, mode %s, QP consecutive "
        "failures up to %d\n",
        static_cast<double>(max_age_us) * 1e-3, ModeName(heard_.state.mode), max_qp_failures);
    EXPECT_GT(max_age_us, 1'500'000) << "the daemon did not hold";
    EXPECT_EQ(heard_.state.mode, wbc_status_t::MODE_ACTIVE);
    EXPECT_EQ(heard_.status.mode, wbc_status_t::MODE_ACTIVE);
    EXPECT_LT(max_qp_failures, 10) << "QP failures towards a qp_failure fault";
    EXPECT_EQ(stopped.mode_changes, before.mode_changes) << "only the stale_reference report";
    ASSERT_EQ(kill(planner_.pid, SIGCONT), 0);
    const Counters resumed = Now();
    const double back_s = WaitPlannerAccepted(2.0);
    const Counters after = Now();
    if (back_s >= 0) {
      std::printf("7a: SIGCONT: the planner's references accepted again after %.0f ms\n",
                  back_s * 1e3);
    } else {
      std::printf(
          "7a: SIGCONT: the daemon HOLDS, the planner's references are not accepted "
          "within 2 s (rejected_resume +%lld, rejected_rate +%lld, rejected_seq +%lld)\n",
          static_cast<long long>(after.references_rejected_resume -
                                 resumed.references_rejected_resume),
          static_cast<long long>(after.references_rejected_rate - resumed.references_rejected_rate),
          static_cast<long long>(after.references_rejected_seq - resumed.references_rejected_seq));
      // The other outcome that is correct: the daemon holds (docs/daemon.md, "Reference
      // validation": a stream that resumes far from the robot is refused).
      EXPECT_GT(heard_.status.reference_age_us, 1'000'000);
    }
    EXPECT_EQ(heard_.state.mode, wbc_status_t::MODE_ACTIVE);
    ASSERT_NO_FATAL_FAILURE(AfterAttack("7a planner SIGSTOP 2 s, SIGCONT"));
  }
  {
    ASSERT_EQ(planner_.Stop(SIGKILL, 2.0), -1);
    const Counters before = Now();
    Pump(1.5);
    const Counters held = Now();
    std::printf("7b: planner killed: after 1.5 s reference age %.0f ms, mode %s, accepted +%lld\n",
                static_cast<double>(heard_.status.reference_age_us) * 1e-3,
                ModeName(heard_.state.mode),
                static_cast<long long>(held.references_accepted - before.references_accepted));
    EXPECT_GT(heard_.status.reference_age_us, 1'000'000) << "the daemon holds";
    EXPECT_EQ(held.references_accepted, before.references_accepted);
    EXPECT_EQ(heard_.state.mode, wbc_status_t::MODE_ACTIVE);
    ExpectAlive("7b planner killed", false);
    ExpectStanding("7b planner killed, the daemon holds");
    StartPlanner();
    const double back_s = WaitPlannerAccepted(10.0);
    std::printf("7b: restarted planner: references accepted after %.0f ms\n", back_s * 1e3);
    EXPECT_GE(back_s, 0.0) << "a restarted planner is not accepted\n" << Tail(planner_.out, 5);
    Pump(1.0);
    ASSERT_NO_FATAL_FAILURE(AfterAttack("7b planner SIGKILL and restart", /*restart=*/false));
  }
}

// 8. LCM's own framing (the udpm "LC02"/"LC03" headers that lcm_publish() writes): datagrams
// that are too short, carry a bad magic, an unterminated or too long channel name, fragments
// that never complete, sizes beyond LCM's maximum, a fragment count of 0, an offset beyond the
// message. Last, an "LC03" fragment header cut to 18 bytes.
TEST_F(AdversarialLcmTest, BrokenLcmFraming) {
  using namespace wbcd::test;
  UdpmDatagrams udp(kGroup, kPort);
  ASSERT_TRUE(udp.good());
  const Bytes command = Encode(Command(command_t::REQUEST_NONE, 0x8a, 1));
  const std::vector<Bytes> datagrams = {
      {},
      {0x4c},
      {0x4c, 0x43, 0x30},
      {0x4c, 0x43, 0x30, 0x32, 0, 0, 0},  // 7 bytes: shorter than the short header
      ShortDatagram(0xdeadbeef, 1, kCommandChannel, true, command),            // bad magic
      ShortDatagram(kLcmMagicShort, 2, std::string(1400, 'W'), false, {}),     // no NUL
      ShortDatagram(kLcmMagicShort, 3, std::string(300, 'W'), true, command),  // name too long
      ShortDatagram(kLcmMagicShort, 4, kCommandChannel, false, {}),  // name ends the datagram
      ShortDatagram(kLcmMagicShort, 5, kCommandChannel, true, {}),   // empty body
      ShortDatagram(kLcmMagicShort, 6, kCommandChannel, true,
                    Bytes(command.begin(), command.begin() + 20)),          // truncated body
      FragmentDatagram(7, 3000, 0, 0, 3, kCommandChannel, Bytes(1000, 1)),  // never completed
      FragmentDatagram(8, 3000, 1000, 1, 3, kCommandChannel, Bytes(1000, 2)),
      FragmentDatagram(9, 0xffffffffu, 0, 0, 2, kCommandChannel, Bytes(100, 3)),  // > max size
      FragmentDatagram(10, 500, 0, 0, 0, kCommandChannel, Bytes(100, 4)),         // 0 fragments
      FragmentDatagram(11, 100, 5000, 1, 2, kCommandChannel, Bytes(100, 5)),      // beyond the end
      FragmentDatagram(12, 100, 0, 0, 1, kCommandChannel, Bytes(500, 6)),         // longer than it
      FragmentDatagram(13, 0, 0, 0, 1, kCommandChannel, {}),                      // empty message
  };
  const Counters before = Now();
  for (int round = 0; round < 3; ++round) {
    for (const Bytes& d : datagrams) {
      udp.Send(d);
      Handle(1);
    }
  }
  Pump(0.3);
  const Counters after = Now();
  std::printf(
      "8a: %zu broken LCM datagrams (x3): commands_rejected_decode +%lld\n", datagrams.size(),
      static_cast<long long>(after.commands_rejected_decode - before.commands_rejected_decode));
  EXPECT_EQ(heard_.state.mode, wbc_status_t::MODE_ACTIVE);
  ASSERT_NO_FATAL_FAILURE(AfterAttack("8a broken LCM framing"));

  // 8b. Two datagrams: the first fragment of a 3-fragment message on WBCD_COMMAND (never
  // completed, so LCM's receive thread reads the next datagram into the same buffer), then a
  // fragment-0 header of another message cut to 18 bytes (no fragment count, no channel). LCM
  // 1.3.1 takes the channel name from the buffer beyond the datagram (the first one's,
  // "WBCD_COMMAND", which has a subscriber), computes the fragment's length as 18 - 20 - 13,
  // unsigned, and with the offset 15 the bounds check wraps to 0 <= size: memcpy of ~4 GB.
  // Only WBCD_COMMAND: this test's own process subscribes to the other channels.
  const std::string channel = kCommandChannel;
  udp.Send(FragmentDatagram(1000, 3000, 0, 0, 3, channel, Bytes(100, 0x41)));
  Bytes cut =
      FragmentDatagram(1001, 1, static_cast<std::uint32_t>(2 + channel.size() + 1), 0, 0, "", {});
  cut.resize(18);
  udp.Send(cut);
  Pump(0.5);
  // These two UDP datagrams from any process on the host kill every liblcm 1.3.1 udpm receiver
  // (Debian liblcm1 1.3.1+repack1-3) with SIGSEGV: a memcpy in LCM's receive thread. wbcd and
  // wbcd-planner read LCM's udpm socket themselves (daemon/lcm_udp_receiver.h: fragments are
  // dropped, every length checked) and survive; Debian's lcm-logger does not on the port they
  // are sent to (the inputs' logger, which this test does not run), and nothing in this project
  // can change that (docs/logging.md, "Floods and broken framing"). The state's logger, on its
  // own port, never sees them.
  EXPECT_TRUE(daemon_.Alive()) << "(a) after a cut LC03 header: " << daemon_.How();
  EXPECT_TRUE(planner_.Alive()) << "(a) after a cut LC03 header: " << planner_.How();
  EXPECT_TRUE(logger_.Alive()) << "the state's logger (lcm.state_url) after datagrams on lcm.url: "
                               << logger_.How();
  if (daemon_.Alive()) {
    ASSERT_NO_FATAL_FAILURE(AfterAttack("8b LC03 header cut to 18 bytes", /*restart=*/false));
  }
}

}  // namespace

#if defined(__SANITIZE_THREAD__)
extern "C" const char* __tsan_default_suppressions() { return "race:libglib-2.0.so\n"; }
#endif
