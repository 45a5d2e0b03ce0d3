// The paper's two missions in closed loop, run as a user runs them (`wbcd-sim run
// config/scenarios/{door,wall}.yaml`), against the targets of docs/simulation.md, "wbcd-sim".
// Full runs: 10 s and 16 s
// of simulated time, a few seconds each in Release. The real-time factor is printed, not
// asserted (a timing on a shared machine belongs in a benchmark: docs/benchmarks.md records it).

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "test/support/run_tool.h"

namespace {

nlohmann::json RunScenario(const std::string& name, const std::string& extra = "") {
  const std::filesystem::path out = std::filesystem::temp_directory_path() /
                                    ("wbcd_scenario_" + name + "_" + std::to_string(getpid()));
  const std::string scenario = std::string(WBCD_SOURCE_DIR) + "/config/scenarios/" + name + ".yaml";
  const wbcd::test::ToolRun run = wbcd::test::RunCommand(
      std::string(WBCD_SIM_TOOL) + " run " + scenario + " --out " + out.string() + extra);
  EXPECT_EQ(run.exit_code, 0) << run.output;
  std::ifstream in(out / "summary.json");
  std::stringstream text;
  text << in.rdbuf();
  std::filesystem::remove_all(out);
  if (text.str().empty()) {
    ADD_FAILURE() << "no summary.json: " << run.output;
    return nlohmann::json::object();
  }
  const nlohmann::json j = nlohmann::json::parse(text.str());
  std::printf("%s: realtime_factor %.2f, tick p50 %.1f us, p99 %.1f us\n", name.c_str(),
              j.value("realtime_factor", 0.0), j.value("tick_us_p50", 0.0),
              j.value("tick_us_p99", 0.0));
  return j;
}

TEST(Scenario, DoorMissionMeetsItsTargets) {
  const nlohmann::json j = RunScenario("door");
  ASSERT_TRUE(j.contains("com_x_rms_m")) << j.dump(2);
  EXPECT_FALSE(j["fell"].get<bool>());
  EXPECT_LE(j["com_x_rms_m"].get<double>(), 0.01) << j.dump(2);
  EXPECT_LE(j["wheel_rms_rad"].get<double>(), 0.02) << j.dump(2);
  // The target is over the push (docs/simulation.md, "wbcd-sim"): the push phase's own RMS.
  EXPECT_LE(j["phases"]["push"]["ee_pos_rms_m"].get<double>(), 0.03) << j.dump(2);
  // The top-level end-effector metrics are over the measured contact, which outlasts the push
  // (7.0-7.6 s): the hand leaves the panel during the release (docs/results.md).
  EXPECT_EQ(j["ee_rms_window_source"], "contact") << j.dump(2);
  EXPECT_GT(j["ee_rms_window_s"][1].get<double>(), 7.6) << j.dump(2);
  EXPECT_GT(j["phases"]["release"]["contact_ticks"].get<int>(), 0) << j.dump(2);
  EXPECT_GE(j["door_max_angle_rad"].get<double>(), 0.6) << j.dump(2);
  EXPECT_GE(j["ee_contact_fraction"].get<double>(), 0.9) << j.dump(2);
  EXPECT_EQ(j["qp_failures"].get<int>(), 0) << j.dump(2);
  EXPECT_EQ(j["torque_limit_violations"].get<int>(), 0) << j.dump(2);
}

TEST(Scenario, WallMissionMeetsItsTargets) {
  const nlohmann::json j = RunScenario("wall");
  ASSERT_TRUE(j.contains("com_z_rms_m")) << j.dump(2);
  EXPECT_FALSE(j["fell"].get<bool>());
  EXPECT_LE(j["com_z_rms_m"].get<double>(), 0.015) << j.dump(2);
  EXPECT_LE(j["base_pitch_max_rad"].get<double>(), 0.09) << j.dump(2);
  // Contact with the wall, the normal force in the configured band, over 9.6-14.6 s.
  EXPECT_GE(j["wall_contact_fraction"].get<double>(), 0.9) << j.dump(2);
  EXPECT_EQ(j["qp_failures"].get<int>(), 0) << j.dump(2);
}

// A door 200 times stiffer than the mission's barely moves although the plan still turns the end
// effector through 0.75 rad: door_max_angle_rad is the simulated door's angle, not the plan's.
TEST(Scenario, DoorAngleComesFromTheSimulatedDoor) {
  const nlohmann::json j =
      RunScenario("door", " --set world.door.stiffness_nm_per_rad=2000 --set duration_s=7.8");
  ASSERT_TRUE(j.contains("door_max_angle_rad")) << j.dump(2);
  EXPECT_LT(j["door_max_angle_rad"].get<double>(), 0.1) << j.dump(2);
}

}  // namespace
