// systemd/wbcd.service's TimeoutStopSec covers the longest shutdown the configuration allows:
// SIGTERM starts a damping phase (safety.damping_duration_s, at most kMaxDampingDurationS) and
// then the final status; systemd sends SIGKILL after TimeoutStopSec, which would end the daemon
// mid-damping with torque still on the robot.

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <string>

#include "daemon/config/config.h"

namespace wbcd {
namespace {

// TimeoutStopSec of the unit [s]: "10s", "10", "1min 30s" are the forms systemd accepts; the
// unit uses seconds.
double TimeoutStopSeconds(const std::string& unit_path) {
  std::ifstream in(unit_path);
  std::string line;
  const std::regex re(R"(^TimeoutStopSec=([0-9.]+)s?\s*$)");
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_match(line, m, re)) return std::stod(m[1].str());
  }
  return -1.0;
}

TEST(SystemdStopTimeout, CoversTheLongestDampingPhaseTheLoaderAccepts) {
  const double timeout_s = TimeoutStopSeconds(WBCD_SOURCE_DIR "/systemd/wbcd.service");
  ASSERT_GT(timeout_s, 0.0) << "no TimeoutStopSec=Ns line in systemd/wbcd.service";
  // The damping phase, then the last status and the LCM thread's exit: 2 s is ample (the
  // daemon's own exit after the phase takes milliseconds).
  constexpr double kExitMarginS = 2.0;
  EXPECT_GE(timeout_s, kMaxDampingDurationS + kExitMarginS);
}

TEST(SystemdStopTimeout, TheLoaderRefusesALongerDampingPhase) {
  EXPECT_THROW(
      LoadConfig(WBCD_SOURCE_DIR "/config/wbcd.yaml", nullptr,
                 {"safety.damping_duration_s=" + std::to_string(kMaxDampingDurationS + 1)}),
      std::exception);
  EXPECT_NO_THROW(
      LoadConfig(WBCD_SOURCE_DIR "/config/wbcd.yaml", nullptr,
                 {"safety.damping_duration_s=" + std::to_string(kMaxDampingDurationS)}));
}

}  // namespace
}  // namespace wbcd
