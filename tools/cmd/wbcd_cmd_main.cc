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
// Exit (docs/tools.md) 0 when every request was published; 1 for a bad configuration, an
// unusable LCM or a failed publication; 2 for a bad command line.

#include <sys/random.h>
#include <time.h>

#include <lcm/lcm-cpp.hpp>

#include <cstdio>
#include <exception>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <wbcd/command_t.hpp>

#include "common/command_line.h"
#include "daemon/config/config.h"
#include "hal/clock.h"

namespace {

using hal::MonotonicUs;  // hal/clock.h

int Run(int argc, char** argv) {
  const std::map<std::string, std::int8_t> kRequests = {
      {"enable", wbcd::command_t::REQUEST_ENABLE},
      {"damp", wbcd::command_t::REQUEST_DAMP},
      {"estop", wbcd::command_t::REQUEST_ESTOP},
      {"clear-fault", wbcd::command_t::REQUEST_CLEAR_FAULT},
      {"release-estop", wbcd::command_t::REQUEST_RELEASE_ESTOP},
  };
  std::string config_path = "config/wbcd.yaml";
  std::string source = "wbcd-cmd";
  std::vector<std::string> words;
  wbcd::cli::CommandLine line(
      "wbcd-cmd", "[--config FILE] [--source NAME] REQUEST ...",
      "Sends operator requests to the daemon over LCM (command_t on lcm.channels.command), in "
      "order, 50 ms apart; an estop goes out three times. It does not wait for the daemon's "
      "answer: watch wbc_status_t (wbcd-spy, or the daemon's journal). Each run is a session of "
      "its own (docs/daemon.md, \"Commands and the threat model\").");
  line.Rest("REQUEST", &words,
            "enable | damp | estop | clear-fault | release-estop (the only way out of an E-stop)",
            true, {"enable", "damp", "estop", "clear-fault", "release-estop"});
  line.Text("--config", "FILE", &config_path,
            "the daemon's configuration, for the LCM URL and channel; default config/wbcd.yaml "
            "(on the robot: /etc/wbcd/wbcd.yaml)");
  line.Text("--source", "NAME", &source,
            "the sender's name in command_t.source (the daemon's journal shows it); default "
            "wbcd-cmd");
  line.Epilog(
      "exit status: 0 when every request was published; 1 for a bad configuration, an unusable "
      "LCM or a failed publication; 2 for a bad command line.");
  if (line.Parse(argc, argv) != wbcd::cli::Outcome::kRun) return 0;
  std::vector<std::int8_t> requests;
  for (const std::string& w : words) requests.push_back(kRequests.at(w));
  const wbcd::Config config = wbcd::LoadConfig(config_path);
  lcm::LCM lcm(config.lcm.url);
  if (!lcm.good()) {
    throw std::runtime_error("LCM at " + config.lcm.url +
                             " is not usable (no multicast route? scripts/lcm-netns)");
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
        throw std::runtime_error("publishing on " + config.lcm.command_channel + " failed");
      }
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return wbcd::cli::Main("wbcd-cmd", [&] { return Run(argc, argv); });
}
