// wbcd --check (daemon/config_check.h; docs/deploy.md, "Checking a configuration"): the built
// daemon on the shipped files and on broken ones. It opens no socket: nothing starts.

#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "test/support/run_tool.h"

namespace {

const std::string kSource = WBCD_SOURCE_DIR;
const std::string kConfig = kSource + "/config/wbcd.yaml";

using CheckRun = wbcd::test::SplitRun;
using wbcd::test::ReadFile;

CheckRun Check(const std::string& args) {
  return wbcd::test::RunCommandSplit(std::string(WBCD_TOOL_wbcd) + " --check " + args);
}

bool Has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(WbcdCheck, TheShippedFilesPassWithASummary) {
  const CheckRun r = Check("--config " + kConfig);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.err, "");
  for (const char* item :
       {"configuration", "model", "reference limits", "real time", "CAN map", "world"}) {
    EXPECT_TRUE(std::regex_search(r.out, std::regex(std::string("\n  ") + item + " +ok \\(")))
        << item << "\n"
        << r.out;
  }
  EXPECT_TRUE(Has(r.out, "8 buses")) << r.out;
  EXPECT_TRUE(Has(r.out, "wbcd --check: 0 error(s)\n")) << r.out;
}

TEST(WbcdCheck, ABrokenConfigurationIsItsFileAndLine) {
  const CheckRun r = Check("--config " + kSource + "/test/data/bad/unknown_key.yaml");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_TRUE(Has(r.err, "unknown_key.yaml:28: controller.friction_muu: unknown key")) << r.err;
  EXPECT_TRUE(Has(r.out, "model             skipped (no configuration)")) << r.out;
  EXPECT_TRUE(Has(r.out, "wbcd --check: 1 error(s)")) << r.out;
}

// At 5 kHz every bus is over its budget: one error per bus, each at the bus's line of the map.
TEST(WbcdCheck, EveryBusOverItsBudgetIsAnError) {
  const CheckRun r = Check("--config " + kConfig + " --set control_period_s=0.0002");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_TRUE(std::regex_search(
      r.err,
      std::regex(R"(config/can/towrisir\.yaml:\d+: bus 'leg_lf' \(can0\): budgeted load \d+ %)")))
      << r.err;
  EXPECT_TRUE(Has(r.out, "CAN map           FAILED (8 errors)")) << r.out;
  EXPECT_TRUE(Has(r.out, "wbcd --check: 8 error(s)")) << r.out;
  EXPECT_TRUE(Has(r.out, "model             ok")) << r.out;  // the others are still checked
}

// A CoM band that excludes the standing robot would reject every reference before it moves.
TEST(WbcdCheck, ReferenceLimitsMustHoldTheStandingRobot) {
  const CheckRun r =
      Check("--config " + kConfig + " --set safety.reference_limits.com_z_min_m=0.9");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_TRUE(std::regex_search(
      r.err,
      std::regex(
          R"(wbcd\.yaml:\d+: safety\.reference_limits: the standing CoM height 0\.\d+ m is outside)")))
      << r.err;
}

TEST(WbcdCheck, ABrokenScenarioIsItsFileAndLine) {
  const CheckRun r =
      Check("--config " + kConfig + " --sim-world " + kSource + "/test/data/sim/unknown_key.yaml");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_TRUE(Has(r.err, "unknown_key.yaml:7: drive.acel_m_s2: unknown key")) << r.err;
  EXPECT_TRUE(Has(r.out, "world             FAILED")) << r.out;
}

// wbcd.service checks the files before it starts the daemon, with ExecStart='s configuration.
TEST(WbcdCheck, TheUnitRunsItBeforeTheDaemon) {
  const std::string unit = ReadFile(kSource + "/systemd/wbcd.service");
  const std::size_t pre =
      unit.find("\nExecStartPre=/usr/lib/wbcd/wbcd --check --config /etc/wbcd/wbcd.yaml\n");
  const std::size_t start =
      unit.find("\nExecStart=/usr/lib/wbcd/wbcd --config /etc/wbcd/wbcd.yaml");
  ASSERT_NE(pre, std::string::npos) << unit;
  ASSERT_NE(start, std::string::npos) << unit;
  EXPECT_LT(pre, start);
}

}  // namespace
