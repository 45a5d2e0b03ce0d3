// The paper's two missions in closed loop, run as a user runs them (`wbcd-sim run
// config/scenarios/{door,wall}.yaml`), against the targets of docs/simulation.md, "wbcd-sim".
// Full runs: 10 s and 16 s
// of simulated time, a few seconds each in Release. The real-time factor is printed, not
// asserted (a timing on a shared machine belongs in a benchmark: docs/benchmarks.md records it).
// Then the robustness subset: rows of scripts/robustness's table (docs/results.md,
// "Robustness"), passes under varied conditions (a stiffer door, one-sided bumps, both missions
// at 2 m/s) and documented failures; lockstep runs are deterministic, so each verdict is exact
// (about 60 s of simulated time in all).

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
  // (7.0-7.6 s): the hand leaves the panel during the slide to its free edge, and the hand
  // keeps its orientation over the whole contact (docs/planner.md, "The door's release").
  EXPECT_EQ(j["ee_rms_window_source"], "contact") << j.dump(2);
  EXPECT_GT(j["ee_rms_window_s"][1].get<double>(), 7.6) << j.dump(2);
  EXPECT_GT(j["phases"]["slide"]["contact_ticks"].get<int>(), 0) << j.dump(2);
  EXPECT_EQ(j["phases"]["release"]["contact_ticks"].get<int>(), 0) << j.dump(2);
  EXPECT_LE(j["ee_rot_rms_rad"].get<double>(), 0.1) << j.dump(2);
  EXPECT_GE(j["door_max_angle_rad"].get<double>(), 0.6) << j.dump(2);
  EXPECT_GE(j["ee_contact_fraction"].get<double>(), 0.9) << j.dump(2);
  EXPECT_EQ(j["qp_failures"].get<int>(), 0) << j.dump(2);
  EXPECT_EQ(j["torque_limit_violations"].get<int>(), 0) << j.dump(2);
  // wbcd-sim's own verdict on the same targets (scripts/robustness reads it).
  EXPECT_TRUE(j["targets_met"].get<bool>()) << j.dump(2);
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
  // The force-regulated wash (docs/controller.md, "Force-regulated hand contact"): the push
  // within 2 N RMS of its 5 N and the hand's orientation within 0.05 rad RMS.
  EXPECT_LE(j["hand_force_rms_err_n"].get<double>(), 2.0) << j.dump(2);
  EXPECT_GT(j["hand_force_ticks"].get<int>(), 5000) << j.dump(2);
  EXPECT_LE(j["phases"]["wash"]["ee_rot_rms_rad"].get<double>(), 0.05) << j.dump(2);
  EXPECT_TRUE(j["targets_met"].get<bool>()) << j.dump(2);
}

// The wash pressed by position, as before the force row (wall_mission.normal_force_n 0): the
// hand turns (0.25 rad RMS over the wash, docs/results.md), the targets are missed on it. Run to
// 11 s, 1.7 s into the wash.
TEST(Scenario, WallWithoutTheForceRowTurnsTheHand) {
  const nlohmann::json j =
      RunScenario("wall", " --set wall_mission.normal_force_n=0 --set duration_s=11");
  ASSERT_TRUE(j.contains("phases")) << j.dump(2);
  EXPECT_GT(j["phases"]["wash"]["ee_rot_rms_rad"].get<double>(), 0.15) << j.dump(2);
  EXPECT_TRUE(j["hand_force_rms_err_n"].is_null()) << j.dump(2);
  EXPECT_FALSE(j["targets_met"].get<bool>()) << j.dump(2);
}

// The robustness subset (docs/results.md, "Robustness"): rows of scripts/robustness's table,
// judged as the script judges them, by wbcd-sim's own summary (`targets`, `targets_met`:
// MissionTargets in tools/sim/sim_report.cc). Two varied conditions the missions meet, and
// documented failures asserted as such beyond their measured limits.

// The target named `metric` in the summary's list ({} when absent: the expectations then fail).
nlohmann::json Target(const nlohmann::json& j, const std::string& metric) {
  if (j.contains("targets")) {
    for (const nlohmann::json& t : j["targets"]) {
      if (t["metric"] == metric) return t;
    }
  }
  ADD_FAILURE() << "no target " << metric << " in " << j.dump(2);
  return nlohmann::json::object();
}

// The first target the run missed ("" when it met them all).
std::string FirstMissed(const nlohmann::json& j) {
  for (const nlohmann::json& t : j.value("targets", nlohmann::json::array())) {
    if (!t["met"].get<bool>()) return t["metric"].get<std::string>();
  }
  return "";
}

// A door spring twice the file's (20 N m/rad; it passes up to 32, docs/results.md): the hand
// stays on the push and pushes harder. With the measured force in the model (docs/controller.md,
// "Force-regulated hand contact") the door follows its plan as with the file's spring (0.768 rad
// against 0.769); the sustained push is 29.6 N against the file's 20.5 N (was: the door opened
// less, 0.76 rad against 0.78, before the force row).
TEST(Robustness, DoorWithASpringTwiceAsStiffMeetsItsTargets) {
  const nlohmann::json j = RunScenario("door", " --set world.door.stiffness_nm_per_rad=20");
  ASSERT_TRUE(j.contains("targets_met")) << j.dump(2);
  EXPECT_TRUE(j["targets_met"].get<bool>()) << j.dump(2);
  EXPECT_EQ(FirstMissed(j), "");
  EXPECT_GT(j["hand_push_sustained_max_n"].get<double>(), 25.0) << j.dump(2);
  EXPECT_LT(j["hand_push_sustained_max_n"].get<double>(), 50.0) << j.dump(2);  // the bound
}

// Both bumps twice as high (8 cm) and under the left wheels only: the base rolls, the wash holds.
TEST(Robustness, WallOverOneSidedBumpsTwiceAsHighMeetsItsTargets) {
  std::string sets;
  for (int i = 0; i < 2; ++i) {
    const std::string b = " --set world.bumps[" + std::to_string(i) + "].";
    sets += b + "height_m=0.08" + b + "y_center_m=0.25" + b + "half_width_m=0.15";
  }
  const nlohmann::json j = RunScenario("wall", sets);
  ASSERT_TRUE(j.contains("targets_met")) << j.dump(2);
  EXPECT_TRUE(j["targets_met"].get<bool>()) << j.dump(2);
  // The roll the one-sided bumps give: the tilt twice the nominal's 0.0016 rad (0.0035; 0.0034
  // and 0.0047 before the force row took the wash's pressing off the trunk), but below 0.01 rad,
  // which it passed while the controller took every contact on flat ground (docs/controller.md,
  // "Terrain under the wheels").
  EXPECT_GT(j["base_tilt_max_rad"].get<double>(), 0.003) << j.dump(2);
  EXPECT_LT(j["base_tilt_max_rad"].get<double>(), 0.01) << j.dump(2);
}

// Half a kilogram at the hand that the controller's model does not have: the load estimate
// (docs/controller.md, "The hand's unknown load") carries it and the push meets its target
// (measured 0.013 m RMS; 0.048 m with the estimate off, next test). Stopped at 7.8 s, after the
// push.
TEST(Robustness, DoorCarriesAnUnknownHalfKiloAtTheHand) {
  const nlohmann::json j =
      RunScenario("door", " --set plant.payload_mass_kg=0.5 --set duration_s=7.8");
  ASSERT_TRUE(j.contains("targets_met")) << j.dump(2);
  EXPECT_TRUE(j["targets_met"].get<bool>()) << j.dump(2);
  EXPECT_LT(Target(j, "phases.push.ee_pos_rms_m")["value"].get<double>(), 0.02) << j.dump(2);
}

// Without the estimate the same half kilogram pulls the hand off the push: the end-effector
// task's stiffness against a force is its inertia times kp (docs/controller.md, "The hand's
// unknown load").
TEST(Robustness, DoorWithoutTheLoadEstimateMissesThePushUnderHalfAKilo) {
  const nlohmann::json j = RunScenario("door",
                                       " --set plant.payload_mass_kg=0.5 --set duration_s=7.8"
                                       " --set config.controller.hand_load.force_gain=0"
                                       " --set config.controller.hand_load.moment_gain=0");
  ASSERT_TRUE(j.contains("targets_met")) << j.dump(2);
  EXPECT_FALSE(j["targets_met"].get<bool>()) << j.dump(2);
  EXPECT_EQ(FirstMissed(j), "phases.push.ee_pos_rms_m") << j.dump(2);
  EXPECT_GT(Target(j, "phases.push.ee_pos_rms_m")["value"].get<double>(), 0.04) << j.dump(2);
  EXPECT_FALSE(j["fell"].get<bool>());
}

// Documented failure: a 10 cm step up across the path at x = 3 m (the wheel's radius): the
// robot falls after its front wheels meet it (measured at 5.71 s with the slip reaction of
// docs/controller.md, "Margins", at 4.26 s without; the limit is between 5 and 10 cm).
TEST(Robustness, DoorOverATenCentimetreStepFalls) {
  const nlohmann::json j = RunScenario(
      "door", " --set world.steps[0].x_m=3.0 --set world.steps[0].height_m=0.1 --set duration_s=6");
  ASSERT_TRUE(j.contains("targets_met")) << j.dump(2);
  EXPECT_FALSE(j["targets_met"].get<bool>());
  EXPECT_EQ(FirstMissed(j), "fell") << j.dump(2);
  EXPECT_TRUE(j["fell"].get<bool>());
  EXPECT_LT(j["sim_time_s"].get<double>(), 6.0) << j.dump(2);  // stopped at the fall
}

// The same files at 2 m/s: their phases are placed along the path (times_at_speed_m_s, docs/
// planner.md), so the door is met with the base where it is at 1 m/s and the wall is washed over
// the same stretch; both meet their targets (docs/results.md, "Robustness": until 2026-12-25
// both were refused at 1.5 m/s, the door by the reach check, the wall past its end).
TEST(Robustness, DoorAndWallAtTwoMetresPerSecondMeetTheirTargets) {
  const nlohmann::json door = RunScenario("door", " --set drive.speed_m_s=2");
  ASSERT_TRUE(door.contains("targets_met")) << door.dump(2);
  EXPECT_TRUE(door["targets_met"].get<bool>()) << door.dump(2);
  EXPECT_LE(door["ee_rot_rms_rad"].get<double>(), 0.1) << door.dump(2);
  // The contact begins at 4.96 s: 6.0 m down the path, as at 7 s at 1 m/s.
  EXPECT_NEAR(door["ee_rms_window_s"][0].get<double>(), 4.96, 0.05) << door.dump(2);
  const nlohmann::json wall = RunScenario("wall", " --set drive.speed_m_s=2");
  ASSERT_TRUE(wall.contains("targets_met")) << wall.dump(2);
  EXPECT_TRUE(wall["targets_met"].get<bool>()) << wall.dump(2);
}

// Documented refusal: at 0.5 m/s door.yaml's contact (6.0 m down the path) comes at 12.5 s,
// after the file's 10 s: refused before the first tick, naming the duration the run needs.
TEST(Robustness, DoorAtHalfAMetrePerSecondIsRefusedNamingTheDurationItNeeds) {
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("wbcd_scenario_slow_" + std::to_string(getpid()));
  const wbcd::test::ToolRun run = wbcd::test::RunCommand(
      std::string(WBCD_SIM_TOOL) + " run " + WBCD_SOURCE_DIR +
      "/config/scenarios/door.yaml --out " + out.string() + " --set drive.speed_m_s=0.5");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("contact window is 12.50-13.70 s, past duration_s 10.00 s: the run "
                            "needs duration_s >= 13.70 s"),
            std::string::npos)
      << run.output;
  EXPECT_FALSE(std::filesystem::exists(out / "summary.json"));
  std::filesystem::remove_all(out);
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
