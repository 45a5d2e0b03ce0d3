// The priority benchmark's scenario files (config/scenarios/priority_*.yaml; docs/results.md,
// "Priority benchmark") load, validate and run: a broken file fails CI here, not in
// scripts/missions. Each runs 20 ms (the world, the controller configuration and the plan are
// all built, and the reach check over those 20 ms). The reach beyond the workspace is refused when
// the file's reach_check: false is undone, which is what makes it a reach beyond the workspace.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scenario/scenario.h"
#include "test/support/run_tool.h"
#include "wbc/errors.h"

namespace {

const std::string kScenarios = std::string(WBCD_SOURCE_DIR) + "/config/scenarios/";

std::string TempDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("wbcd_priority_" + name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  return dir.string();
}

wbcd::test::ToolRun RunSim(const std::string& name, const std::string& sets,
                           const std::string& out) {
  return wbcd::test::RunCommand(std::string(WBCD_SIM_TOOL) + " run " + kScenarios + name +
                                ".yaml --out " + out + sets);
}

class PriorityScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(PriorityScenario, LoadsAndRunsTwentyTicks) {
  const std::string name = GetParam();
  const wbcd::sim::Scenario s = wbcd::sim::LoadScenario(kScenarios + name + ".yaml", {});
  // The arm's demand is infeasible while the robot drives at 1 m/s (docs/results.md).
  EXPECT_DOUBLE_EQ(s.drive.speed_m_s, 1.0);
  const std::string out = TempDir(name);
  const wbcd::test::ToolRun run = RunSim(name, " --set duration_s=0.02", out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string text = wbcd::test::ReadFile(out + "/summary.json");
  std::filesystem::remove_all(out);
  ASSERT_FALSE(text.empty()) << run.output;
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j["ticks"].get<int>(), 20) << text;
  EXPECT_EQ(j["qp_failures"].get<int>(), 0) << text;
  EXPECT_TRUE(j.contains("controller_us_p99")) << text;
}

INSTANTIATE_TEST_SUITE_P(Files, PriorityScenario,
                         ::testing::Values("priority_reach", "priority_wrench", "priority_stroke"),
                         [](const auto& info) { return info.param; });

TEST(PriorityReach, IsBeyondTheWorkspace) {
  const std::string out = TempDir("reach_checked");
  // The file's whole duration: the check samples the plan over the run, and the hold starts at
  // 2.2 s. Refused before the first tick (it would otherwise run 8 s and fail below).
  const wbcd::test::ToolRun run = RunSim("priority_reach", " --set reach_check=true", out);
  std::filesystem::remove_all(out);
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("the arm cannot reach the end-effector target"), std::string::npos)
      << run.output;
}

// reach_check (scenario/scenario.h): a boolean, its error names the file, the line and the key.
TEST(ReachCheckKey, DefaultsToTrueAndRefusesANonBoolean) {
  EXPECT_TRUE(wbcd::sim::LoadScenario(kScenarios + "door.yaml", {}).reach_check);
  EXPECT_FALSE(wbcd::sim::LoadScenario(kScenarios + "priority_reach.yaml", {}).reach_check);
  try {
    wbcd::sim::LoadScenario(kScenarios + "priority_reach.yaml", {"reach_check=maybe"});
    ADD_FAILURE() << "reach_check: maybe was accepted";
  } catch (const wbc::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("priority_reach.yaml:"), std::string::npos) << what;
    EXPECT_NE(what.find("reach_check"), std::string::npos) << what;
    EXPECT_NE(what.find("expected true or false"), std::string::npos) << what;
  }
}

}  // namespace
