// wbcd-model, run as a user would: the JSON facts of the robot and a non-zero exit with one
// clear line for every broken file of the corpus.

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "test/support/bad_corpus.h"
#include "test/support/run_tool.h"

namespace {

using wbcd::test::ToolRun;

ToolRun RunTool(const std::string& args) {
  return wbcd::test::RunCommand(std::string(WBCD_MODEL_TOOL) + " " + args);
}

const std::string kUrdf = std::string(WBCD_SOURCE_DIR) + "/config/towrisir.urdf";

TEST(WbcdModelInfo, JsonReports23BodiesAnd28Dof) {
  const ToolRun run = RunTool("info " + kUrdf + " --json");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json doc = nlohmann::json::parse(run.output);
  EXPECT_EQ(doc["bodies"], 23);
  EXPECT_EQ(doc["dof"], 28);
  EXPECT_EQ(doc["nq"], 29);
  EXPECT_GT(doc["mass_kg"].get<double>(), doc["quadruped_mass_kg"].get<double>());
  ASSERT_EQ(doc["joints"].size(), 22u);
  const nlohmann::json& wheel = doc["joints"][12];
  EXPECT_EQ(wheel["name"], "lf_wheel");
  EXPECT_EQ(wheel["type"], "continuous");
  EXPECT_TRUE(wheel["lower"].is_null());
  for (const auto& joint : doc["joints"]) {
    for (const char* key : {"name", "type", "lower", "upper", "velocity", "effort"}) {
      EXPECT_TRUE(joint.contains(key)) << key;
    }
  }
}

TEST(WbcdModelInfo, NominalPostureStandsTheQuadrupedCoMAtThePapersHeight) {
  // docs/robot-model.md: wheels straight below the HFE joints, base at 0.5785 m, quadruped CoM
  // at 0.4735 m (the paper's rough-terrain run), computed here by the model's own kinematics.
  const ToolRun run = RunTool("info " + kUrdf + " --json --config " + std::string(WBCD_SOURCE_DIR) +
                              "/config/wbcd.yaml");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json doc = nlohmann::json::parse(run.output);
  const nlohmann::json& nominal = doc["nominal_posture"];
  EXPECT_NEAR(nominal["quadruped_com_height_m"].get<double>(), 0.4735, 5e-4);
  EXPECT_NEAR(nominal["base_height_m"].get<double>(), 0.5785, 5e-4);
  EXPECT_NEAR(nominal["quadruped_com_in_base_m"][1].get<double>(), 0.0, 1e-9);
}

TEST(WbcdModelInfo, PrintsTheDefaultsTheLoaderApplied) {
  // The shipped file writes every key: no default.
  const ToolRun none = RunTool("info " + kUrdf + " --print-defaults");
  ASSERT_EQ(none.exit_code, 0) << none.output;
  EXPECT_NE(none.output.find("0 default(s) applied"), std::string::npos) << none.output;
  EXPECT_EQ(RunTool("info " + kUrdf + " --no-config --print-defaults").exit_code, 2);
}

TEST(WbcdModelInfo, TextFormListsEveryJoint) {
  const ToolRun run = RunTool("info " + kUrdf);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  for (const char* joint : {"lf_haa", "rh_kfe", "lh_wheel", "arm_6"}) {
    EXPECT_NE(run.output.find(joint), std::string::npos) << joint;
  }
}

TEST(WbcdModelInfo, BadUsageExitsWith2) {
  EXPECT_EQ(RunTool("").exit_code, 2);
  EXPECT_EQ(RunTool("frobnicate").exit_code, 2);
  EXPECT_EQ(RunTool("info").exit_code, 2);
}

TEST(WbcdModelInfo, EveryBrokenUrdfExitsNonZeroWithOneClearLine) {
  const std::string dir = std::string(WBCD_TEST_DATA_DIR) + "/bad/";
  for (const auto& c : wbcd::test::ReadBadCorpus(dir + "manifest.txt")) {
    if (c.file.substr(c.file.size() - 5) != ".urdf") continue;
    const ToolRun run = RunTool("info " + dir + c.file);
    EXPECT_EQ(run.exit_code, 1) << c.file << ": " << run.output;
    EXPECT_NE(run.output.find(c.expected), std::string::npos) << c.file << ": " << run.output;
    EXPECT_EQ(run.output.rfind("wbcd-model: ", 0), 0u) << run.output;
  }
}

TEST(WbcdModelInfo, BrokenConfigExitsNonZero) {
  const std::string dir = std::string(WBCD_TEST_DATA_DIR) + "/bad/";
  const ToolRun run = RunTool("info " + kUrdf + " --config " + dir + "unknown_key.yaml");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("unknown key"), std::string::npos) << run.output;
}

}  // namespace
