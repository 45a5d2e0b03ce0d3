// wbcd-cmd [--config config/wbcd.yaml] [--source NAME] REQUEST...
//
// Sends operator requests to the daemon over LCM (command_t on lcm.channels.command), one after
// the other with a 50 ms gap: enable, damp, estop, clear-fault, release-estop (the only way out
// of an E-stop). Each run is a session of its own: a random session number (getrandom) and
// sequence numbers 1, 2, ... within it, stamped with CLOCK_MONOTONIC, so that nothing an earlier
// run or another sender published can make these look like replays (docs/daemon.md, "Commands
// and the threat model").
// It does not wait for the daemon's answer: watch wbc_status_t (wbcd-spy, or the daemon's log).
// LCM only inside a private network namespace in tests (scripts/lcm-netns).
// Exit 0 when every request was published, 1 for a bad command line or configuration, 2 when
// LCM is not usable.

#include <sys/random.h>
#include <time.h>

#include <lcm/lcm-cpp.hpp>

#include <cstdio>
#include <exception>
#include <map>
#include <string>
#include <vector>

#include <wbcd/command_t.hpp>

#include "daemon/config/config.h"

namespace {

std::int64_t MonotonicUs() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1000000LL + t.tv_nsec / 1000;
}

int Usage() {
  std::fprintf(stderr,
               "usage: wbcd-cmd [--config FILE] [--source NAME] "
               "enable|damp|estop|clear-fault|release-estop ...\n");
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::map<std::string, std::int8_t> kRequests = {
      {"enable", wbcd::command_t::REQUEST_ENABLE},
      {"damp", wbcd::command_t::REQUEST_DAMP},
      {"estop", wbcd::command_t::REQUEST_ESTOP},
      {"clear-fault", wbcd::command_t::REQUEST_CLEAR_FAULT},
      {"release-estop", wbcd::command_t::REQUEST_RELEASE_ESTOP},
  };
  std::string config_path = "config/wbcd.yaml";
  std::string source = "wbcd-cmd";
  std::vector<std::int8_t> requests;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--config" && i + 1 < argc) {
      config_path = argv[++i];
    } else if (arg == "--source" && i + 1 < argc) {
      source = argv[++i];
    } else if (kRequests.count(arg) != 0) {
      requests.push_back(kRequests.at(arg));
    } else {
      std::fprintf(stderr, "wbcd-cmd: unknown argument '%s'\n", arg.c_str());
      return Usage();
    }
  }
  if (requests.empty()) return Usage();
  wbcd::Config config;
  try {
    config = wbcd::LoadConfig(config_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wbcd-cmd: %s\n", e.what());
    return 1;
  }
  lcm::LCM lcm(config.lcm.url);
  if (!lcm.good()) {
    std::fprintf(stderr, "wbcd-cmd: LCM at %s is not usable (no multicast route?)\n",
                 config.lcm.url.c_str());
    return 2;
  }
  // The session: random, so that no earlier message (a spoofed seq = INT64_MAX among them) can
  // fall into it. Without entropy, the clock (still unlike any earlier run's).
  std::int64_t session = 0;
  if (getrandom(&session, sizeof(session), 0) != static_cast<ssize_t>(sizeof(session))) {
    session = MonotonicUs();
  }
  std::int64_t seq = 1;
  for (std::size_t k = 0; k < requests.size(); ++k) {
    if (k > 0) {
      const timespec gap{0, 50 * 1000 * 1000};
      nanosleep(&gap, nullptr);
    }
    // The E-stop goes out three times, 5 ms apart: a datagram lost on a flooded loopback must
    // not lose it, and the daemon takes any number of them (it latches on the first).
    const int copies = requests[k] == wbcd::command_t::REQUEST_ESTOP ? 3 : 1;
    for (int c = 0; c < copies; ++c) {
      if (c > 0) {
        const timespec pause{0, 5 * 1000 * 1000};
        nanosleep(&pause, nullptr);
      }
      wbcd::command_t cmd;
      cmd.utime = MonotonicUs();
      cmd.session = session;
      cmd.seq = seq++;
      cmd.request = requests[k];
      cmd.source = source;
      if (lcm.publish(config.lcm.command_channel, &cmd) != 0) {
        std::fprintf(stderr, "wbcd-cmd: publishing on %s failed\n",
                     config.lcm.command_channel.c_str());
        return 2;
      }
    }
  }
  return 0;
}
