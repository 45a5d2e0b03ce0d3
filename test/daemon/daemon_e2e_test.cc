// End to end over LCM udpm, in a private network namespace (ctest runs this binary through
// scripts/lcm-netns; outside one every test skips, so that no multicast ever reaches a real
// interface): wbcd on the sim backend in real time (1 kHz, realtime.enabled false) and
// wbcd-planner with the drive mission exchange robot_state_t and reference_t on loopback; then
// bad references are injected, the planner is killed, and the daemon gets SIGTERM.

#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include <wbcd/command_t.hpp>
#include <wbcd/reference_t.hpp>
#include <wbcd/robot_state_t.hpp>
#include <wbcd/wbc_status_t.hpp>

extern char** environ;

namespace {

// config/wbcd.yaml's lcm.url (the daemon's inputs) and lcm.state_url (its state and status).
constexpr const char* kUrl = "udpm://239.255.76.67:7667?ttl=0";
constexpr const char* kStateUrl = "udpm://239.255.76.67:7668?ttl=0";

// Under the sanitizers the daemon's tick is several times slower than the 1 ms period: it runs
// at 500 Hz there with a QP budget it can meet, and its overruns are not faults; the lockstep
// simulation then runs slower than the wall clock (the planner follows the robot's clock, so the
// mission slows down with it). Everything checked below is about the exchange and the safety
// reactions, not the rate; the thresholds that depend on the progress are scaled.
#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
constexpr double kPeriodS = 0.002;
constexpr double kMinStatesPerS = 100.0;  // [1/s]
constexpr double kMinDistanceM = 0.2;     // [m] in 4 s
const std::vector<std::string> kSlowSets = {"--set", "control_period_s=0.002",
                                            "--set", "controller.qp_time_budget_s=0.05",
                                            "--set", "safety.overrun_streak=10000"};
#else
constexpr double kPeriodS = 0.001;
constexpr double kMinStatesPerS = 750.0;
constexpr double kMinDistanceM = 1.8;  // 2.9 m nominal: 2 s ramp at 0.5 m/s^2, then 1 m/s
// Without real-time scheduling, on a 2-core machine shared with compilers, five overruns in a
// row happen (the RT loop test covers that fault): not what this test is about.
const std::vector<std::string> kSlowSets = {"--set", "safety.overrun_streak=100"};
#endif

std::vector<std::string> Concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

std::int64_t NowUs() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000 + t.tv_nsec / 1000;
}

// Starts args[0] with `extra_env` ("NAME=value") added to this process's environment.
pid_t Spawn(const std::vector<std::string>& args, const std::vector<std::string>& extra_env = {}) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::vector<char*> envp;
  for (char** e = environ; *e != nullptr; ++e) envp.push_back(*e);
  for (const std::string& e : extra_env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), envp.data()) != 0) return -1;
  return pid;
}

// Exit code of `pid`, waiting at most `timeout_s`; -1 if it did not exit normally, -2 on timeout
// (then it is killed).
int WaitExit(pid_t pid, double timeout_s) {
  const std::int64_t end = NowUs() + static_cast<std::int64_t>(timeout_s * 1e6);
  while (NowUs() < end) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return -2;
}

// What the test hears on LCM.
struct Listener {
  // C callbacks on the underlying lcm_t (LCM 1.3.1's C++ subscription templates trip UBSan
  // inside LCM's header).
  static void OnStateC(const lcm_recv_buf_t* rbuf, const char*, void* self) {
    static_cast<Listener*>(self)->OnState(rbuf);
  }
  static void OnStatusC(const lcm_recv_buf_t* rbuf, const char*, void* self) {
    static_cast<Listener*>(self)->OnStatus(rbuf);
  }
  void OnState(const lcm_recv_buf_t* rbuf) {
    wbcd::robot_state_t decoded;
    if (decoded.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) < 0) return;
    const wbcd::robot_state_t* m = &decoded;
    if (states > 0 && m->tick != state.tick + 1) gaps += m->tick - state.tick - 1;
    state = *m;
    ++states;
  }
  void OnStatus(const lcm_recv_buf_t* rbuf) {
    wbcd::wbc_status_t decoded;
    if (decoded.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) < 0) return;
    const wbcd::wbc_status_t* m = &decoded;
    status = *m;
    ++statuses;
    if (m->reason == wbcd::wbc_status_t::REASON_STALE_REFERENCE && stale_us < 0 &&
        m->transitions > stale_transitions_before) {
      stale_us = NowUs();
    }
  }
  wbcd::robot_state_t state;
  wbcd::wbc_status_t status;
  std::int64_t states = 0;
  std::int64_t gaps = 0;
  std::int64_t statuses = 0;
  std::int64_t stale_us = -1;
  std::int32_t stale_transitions_before = std::numeric_limits<std::int32_t>::max();
};

class DaemonE2eTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* in_netns = std::getenv("WBCD_IN_NETNS");
    if (in_netns == nullptr || std::string(in_netns) != "1") {
      GTEST_SKIP() << "not inside a private network namespace (run it through scripts/lcm-netns, "
                      "as ctest does): LCM udpm must not reach a real interface";
    }
    lcm_ = std::make_unique<lcm::LCM>(kStateUrl);
    ASSERT_TRUE(lcm_->good()) << "no multicast route in this namespace";
    in_ = std::make_unique<lcm::LCM>(kUrl);
    ASSERT_TRUE(in_->good());
    lcm_subscribe(lcm_->getUnderlyingLCM(), "WBCD_STATE", &Listener::OnStateC, &heard_);
    lcm_subscribe(lcm_->getUnderlyingLCM(), "WBCD_STATUS", &Listener::OnStatusC, &heard_);
  }
  void TearDown() override {
    if (planner_ > 0) WaitExit(planner_, 0.0);
    if (daemon_ > 0) WaitExit(daemon_, 0.0);
  }
  // Handles LCM for `seconds`.
  void Listen(double seconds) {
    const std::int64_t end = NowUs() + static_cast<std::int64_t>(seconds * 1e6);
    while (NowUs() < end) lcm_->handleTimeout(10);
  }
  void PublishReference(const wbcd::reference_t& r) { in_->publish("WBCD_REFERENCE", &r); }

  std::unique_ptr<lcm::LCM> lcm_;  // the daemon's state and status (lcm.state_url)
  std::unique_ptr<lcm::LCM> in_;   // its inputs (lcm.url)
  Listener heard_;
  pid_t daemon_ = -1;
  pid_t planner_ = -1;
};

TEST_F(DaemonE2eTest, DriveMissionBadReferencesKilledPlannerAndSigterm) {
  const std::string bin = WBCD_DAEMON_BIN_DIR;
  const std::string config = std::string(WBCD_SOURCE_DIR) + "/config/wbcd.yaml";
  daemon_ = Spawn(Concat({bin + "/wbcd", "--config", config, "--set", "realtime.enabled=false",
                          "--set", "safety.damping_duration_s=0.5", "--autostart"},
                         kSlowSets));
  ASSERT_GT(daemon_, 0);
  planner_ = Spawn({bin + "/wbcd-planner", "--config", config, "--mission",
                    std::string(WBCD_SOURCE_DIR) + "/config/scenarios/drive.yaml", "--rate", "100",
                    "--horizon", "0.05"});
  ASSERT_GT(planner_, 0);

  // 1. The drive mission for 4 s: references flow, the robot drives and stays up.
  Listen(4.0);
  ASSERT_GT(heard_.states, kMinStatesPerS * 4.0) << "robot_state_t every tick";
  EXPECT_EQ(heard_.state.mode, wbcd::wbc_status_t::MODE_ACTIVE);
  EXPECT_GT(heard_.status.references_accepted, 300);
  EXPECT_EQ(heard_.status.references_rejected_seq + heard_.status.references_rejected_rate +
                heard_.status.references_rejected_range + heard_.status.references_rejected_nan,
            0);
  EXPECT_GT(heard_.state.p_WB[0], kMinDistanceM) << "drove forward";
  EXPECT_GT(heard_.state.p_WB[2], 0.5) << "still standing";
  std::printf(
      "drive: %lld states heard (%lld missing in the sequence: %.3f %%), x = %.2f m, "
      "%lld references accepted, overruns %lld, wake-up latency max %.0f us\n",
      static_cast<long long>(heard_.states), static_cast<long long>(heard_.gaps),
      100.0 * static_cast<double>(heard_.gaps) / static_cast<double>(heard_.states + heard_.gaps),
      heard_.state.p_WB[0], static_cast<long long>(heard_.status.references_accepted),
      static_cast<long long>(heard_.status.overruns), heard_.status.wakeup_latency_max_us);

  // 2. Bad references while the planner runs: NaN, replayed, out of range, wrong type.
  wbcd::reference_t bad{};
  bad.seq = std::numeric_limits<std::int64_t>::max() / 2;  // above the planner's: only NaN fails
  bad.validity_us = 50'000;
  bad.p_WG[0] = std::numeric_limits<double>::quiet_NaN();
  PublishReference(bad);
  wbcd::reference_t replay{};
  replay.seq = 1;  // far below the planner's CLOCK_MONOTONIC-seeded numbers
  replay.validity_us = 50'000;
  replay.p_WG[2] = 0.4735;
  replay.quat_WB_xyzw[3] = replay.quat_WE_xyzw[3] = 1.0;
  replay.p_WE[2] = 0.8;
  PublishReference(replay);
  wbcd::reference_t far = replay;
  far.seq = std::numeric_limits<std::int64_t>::max() / 2;
  far.p_WG[2] = 3.0;  // CoM 3 m up
  PublishReference(far);
  wbcd::command_t wrong_type{};
  wrong_type.source = "e2e";
  in_->publish("WBCD_REFERENCE", &wrong_type);
  Listen(0.5);
  EXPECT_GE(heard_.status.references_rejected_nan, 1);
  EXPECT_GE(heard_.status.references_rejected_seq, 1);
  EXPECT_GE(heard_.status.references_rejected_range, 1);
  EXPECT_GE(heard_.status.references_rejected_decode, 1);
  EXPECT_EQ(heard_.state.mode, wbcd::wbc_status_t::MODE_ACTIVE) << "the robot is unaffected";
  EXPECT_GT(heard_.state.p_WB[2], 0.5);
  EXPECT_GT(heard_.state.qd[wbcd::robot_state_t::WHEEL_OFFSET], 1.0) << "still driving";

  // 3. Kill the planner: hold and brake within the validity horizon (50 ms) plus the time the
  // status takes to come out (one tick, the LCM thread's poll, the network stack).
  heard_.stale_transitions_before = heard_.status.transitions;
  const std::int64_t killed_us = NowUs();
  kill(planner_, SIGKILL);
  waitpid(planner_, nullptr, 0);
  planner_ = -1;
  Listen(2.0);
  ASSERT_GT(heard_.stale_us, 0) << "no stale_reference report";
  const double hold_after_ms = static_cast<double>(heard_.stale_us - killed_us) * 1e-3;
  std::printf("planner killed: hold reported after %.1f ms\n", hold_after_ms);
  EXPECT_LT(hold_after_ms, 50.0 + 30.0);
  EXPECT_EQ(heard_.state.mode, wbcd::wbc_status_t::MODE_ACTIVE);
  for (int w = 0; w < 4; ++w) {
    EXPECT_LT(std::abs(heard_.state.qd[wbcd::robot_state_t::WHEEL_OFFSET + w]), 0.5)
        << "wheel " << w << " braked";
  }
  EXPECT_GT(heard_.state.p_WB[2], 0.5);

  // 4. SIGTERM: damping for damping_duration_s (0.5 s), torque off, exit 0.
  const std::int64_t term_us = NowUs();
  kill(daemon_, SIGTERM);
  bool saw_damping = false;
  int code = -2;
  while (NowUs() - term_us < 5'000'000) {
    lcm_->handleTimeout(5);
    saw_damping = saw_damping || heard_.state.mode == wbcd::wbc_status_t::MODE_DAMPING;
    int status = 0;
    if (waitpid(daemon_, &status, WNOHANG) == daemon_) {
      code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      break;
    }
  }
  daemon_ = -1;
  const double exit_after_s = static_cast<double>(NowUs() - term_us) * 1e-6;
  std::printf("SIGTERM: exit %d after %.2f s\n", code, exit_after_s);
  EXPECT_EQ(code, 0);
  EXPECT_TRUE(saw_damping);
  EXPECT_GE(exit_after_s, 0.5);
  EXPECT_EQ(heard_.status.reason, wbcd::wbc_status_t::REASON_SHUTDOWN);
  EXPECT_EQ(heard_.status.mode, wbcd::wbc_status_t::MODE_STANDBY) << "torque off";
}

// sd_notify as systemd would see it: a datagram socket at NOTIFY_SOCKET, a 100 ms watchdog.
TEST_F(DaemonE2eTest, NotifiesReadyWatchdogAndStopping) {
  const std::string path = ::testing::TempDir() + "/wbcd_notify_" + std::to_string(getpid());
  unlink(path.c_str());
  const int fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  ASSERT_LT(path.size(), sizeof(addr.sun_path));
  std::copy(path.begin(), path.end(), addr.sun_path);
  ASSERT_EQ(bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)), 0);
  daemon_ =
      Spawn({std::string(WBCD_DAEMON_BIN_DIR) + "/wbcd", "--config",
             std::string(WBCD_SOURCE_DIR) + "/config/wbcd.yaml", "--set", "realtime.enabled=false",
             "--duration", "1.5", "--set", "control_period_s=" + std::to_string(kPeriodS)},
            {"NOTIFY_SOCKET=" + path, "WATCHDOG_USEC=100000"});
  ASSERT_GT(daemon_, 0);
  std::vector<std::string> messages;
  const std::int64_t end = NowUs() + 10'000'000;
  int code = -2;
  while (NowUs() < end) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 10) > 0) {
      char buf[512];
      const ssize_t n = recv(fd, buf, sizeof(buf), 0);
      if (n > 0) messages.emplace_back(buf, static_cast<std::size_t>(n));
    }
    int status = 0;
    if (waitpid(daemon_, &status, WNOHANG) == daemon_) {
      code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      break;
    }
  }
  daemon_ = -1;
  close(fd);
  unlink(path.c_str());
  EXPECT_EQ(code, 0);
  int ready = -1, stopping = -1, watchdogs = 0;
  for (std::size_t i = 0; i < messages.size(); ++i) {
    if (messages[i].rfind("READY=1", 0) == 0 && ready < 0) ready = static_cast<int>(i);
    if (messages[i] == "STOPPING=1") stopping = static_cast<int>(i);
    if (messages[i] == "WATCHDOG=1") ++watchdogs;
  }
  std::printf("sd_notify: %zu messages, READY at %d, %d WATCHDOG, STOPPING at %d\n",
              messages.size(), ready, watchdogs, stopping);
  EXPECT_EQ(ready, 0) << "READY=1 first";
  EXPECT_GT(stopping, ready);
  // Every 50 ms over about 1.5 s (the loop ticks all along, damping included): about 30-40.
  EXPECT_GE(watchdogs, 20);
  EXPECT_LE(watchdogs, 60);
}

TEST_F(DaemonE2eTest, CanBackendIsAClearError) {
  const std::string bin = WBCD_DAEMON_BIN_DIR;
  const pid_t pid =
      Spawn({bin + "/wbcd", "--config", std::string(WBCD_SOURCE_DIR) + "/config/wbcd.yaml", "--set",
             "backend=can", "--set", "realtime.enabled=false"});
  ASSERT_GT(pid, 0);
  EXPECT_EQ(WaitExit(pid, 30.0), 1);
}

}  // namespace

#if defined(__SANITIZE_THREAD__)
// glib (LCM's udpm provider) is not instrumented: its lazily allocated static mutexes look like
// races to ThreadSanitizer.
extern "C" const char* __tsan_default_suppressions() { return "race:libglib-2.0.so\n"; }
#endif
