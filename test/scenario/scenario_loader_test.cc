// The scenario keys of the plant (payload, base errors, joint limits), the pushes and the terrain
// pieces, read by LoadScenario with their defaults and refused by name when out of range; and
// `--set` reaching list entries and keys the file leaves out (docs/simulation.md, "Scenario
// files", "--set").

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/yaml_overrides.h"
#include "scenario/scenario.h"
#include "wbc/errors.h"

namespace {

using wbcd::sim::LoadScenario;
using wbcd::sim::Scenario;

// A drive scenario with `world_extra` inside world (indented two spaces) and `root_extra` at the
// end, written to a temporary file; returns its path.
std::string WriteScenario(const std::string& name, const std::string& world_extra,
                          const std::string& root_extra) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "wbcd_scenario_loader_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / (name + ".yaml")).string();
  std::ofstream out(path);
  out << "duration_s: 1.0\n"
         "controller_config: wbcd.yaml\n"
         "mission: drive\n"
         "drive: {speed_m_s: 1.0, accel_m_s2: 0.5}\n"
         "world:\n"
         "  wheel_friction: 0.8\n"
         "  wheel_rolling_friction: 0.0\n"
         "  bumps:\n"
         "    - {x_center_m: 2.0, height_m: 0.04, length_m: 0.4}\n"
         "    - {x_center_m: 4.0, height_m: 0.03, length_m: 0.5}\n"
         "  end_effector: {radius_m: 0.04, friction: 0.3}\n"
      << world_extra << root_extra;
  return path;
}

// Expects LoadScenario to throw a ConfigError containing every one of `parts`.
void ExpectError(const std::string& path, const std::vector<std::string>& overrides,
                 const std::vector<std::string>& parts) {
  try {
    (void)LoadScenario(path, overrides);
    ADD_FAILURE() << "no error, expected " << parts.front();
  } catch (const wbc::ConfigError& e) {
    for (const std::string& p : parts) {
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
  }
}

TEST(ScenarioLoaderTest, TheNewKeysAreOptionalWithThePaperDefaults) {
  const Scenario s = LoadScenario(WriteScenario("defaults", "", ""), {});
  EXPECT_EQ(s.plant.payload_mass_kg, 0.0);
  EXPECT_EQ(s.plant.base_mass_scale, 1.0);
  EXPECT_TRUE(s.plant.base_com_offset_B_m.isZero(0.0));
  EXPECT_TRUE(s.joint_limits);  // the simulated robot has the URDF's stops unless told not to
  EXPECT_TRUE(s.pushes.empty());
  EXPECT_TRUE(s.slopes.empty());
  EXPECT_TRUE(s.steps.empty());
  EXPECT_TRUE(s.friction_patches.empty());
  ASSERT_EQ(s.bumps.size(), 2u);
  EXPECT_EQ(s.bumps[0].y_center_m, 0.0);
  EXPECT_EQ(s.bumps[0].half_width_m, 3.0);
}

TEST(ScenarioLoaderTest, EveryNewKeyReachesItsField) {
  const std::string world =
      "  slopes: [{x_start_m: 3.0, angle_rad: 0.1, length_m: 1.5, plateau_length_m: 2.0}]\n"
      "  steps: [{x_m: 5.0, height_m: 0.03, length_m: 0.5, y_center_m: -0.25, "
      "half_width_m: 0.1}]\n"
      "  friction_patches: [{x_start_m: 1.0, x_end_m: 2.5, friction: 0.1}]\n";
  const std::string root =
      "plant:\n"
      "  payload_mass_kg: 2.5\n"
      "  payload_offset_m: [0.0, 0.0, 0.05]\n"
      "  base_mass_scale: 1.2\n"
      "  base_com_offset_m: [0.02, -0.01, 0.0]\n"
      "  joint_limits: false\n"
      "pushes:\n"
      "  - {time_s: 1.5, duration_s: 0.2, force_n: [0, 150, 0]}\n"
      "  - {time_s: 3.0, duration_s: 0.1, force_n: [50, 0, 0], torque_nm: [0, 0, 20], "
      "point_m: [0.4, 0, 0]}\n";
  Scenario s = LoadScenario(WriteScenario("full", world, root), {});
  EXPECT_EQ(s.plant.payload_mass_kg, 2.5);
  EXPECT_EQ(s.plant.payload_offset_E_m, Eigen::Vector3d(0.0, 0.0, 0.05));
  EXPECT_EQ(s.plant.base_mass_scale, 1.2);
  EXPECT_EQ(s.plant.base_com_offset_B_m, Eigen::Vector3d(0.02, -0.01, 0.0));
  EXPECT_FALSE(s.joint_limits);
  ASSERT_EQ(s.pushes.size(), 2u);
  EXPECT_EQ(s.pushes[0].force_W_n, Eigen::Vector3d(0, 150, 0));
  EXPECT_TRUE(s.pushes[0].torque_W_nm.isZero(0.0));
  EXPECT_EQ(s.pushes[1].time_s, 3.0);
  EXPECT_EQ(s.pushes[1].torque_W_nm, Eigen::Vector3d(0, 0, 20));
  EXPECT_EQ(s.pushes[1].point_B_m, Eigen::Vector3d(0.4, 0, 0));
  ASSERT_EQ(s.slopes.size(), 1u);
  EXPECT_EQ(s.slopes[0].angle_rad, 0.1);
  EXPECT_EQ(s.slopes[0].plateau_length_m, 2.0);
  ASSERT_EQ(s.steps.size(), 1u);
  EXPECT_EQ(s.steps[0].lateral.y_center_m, -0.25);
  EXPECT_EQ(s.steps[0].lateral.half_width_m, 0.1);
  ASSERT_EQ(s.friction_patches.size(), 1u);
  EXPECT_EQ(s.friction_patches[0].friction, 0.1);

  // ApplyWorld hands all of it to the simulator.
  wbcd::sim::SimWorldParams w;
  wbcd::sim::ApplyWorld(s, &w);
  EXPECT_EQ(w.plant.payload_mass_kg, 2.5);
  EXPECT_FALSE(w.joint_limits);
  EXPECT_EQ(w.base_pulses.size(), 2u);
  EXPECT_EQ(w.slopes.size(), 1u);
  EXPECT_EQ(w.steps.size(), 1u);
  EXPECT_EQ(w.friction_patches.size(), 1u);
}

TEST(ScenarioLoaderTest, BadValuesAreRefusedNamingFileLineAndKey) {
  const std::string f =
      WriteScenario("bad",
                    "  slopes: [{x_start_m: 3.0, angle_rad: 0.1, length_m: 1.5}]\n"
                    "  steps: [{x_m: 5.0, height_m: 0.03}]\n"
                    "  friction_patches: [{x_start_m: 1.0, x_end_m: 2.5, friction: 0.1}]\n",
                    "plant: {payload_mass_kg: 1.0}\n"
                    "pushes: [{time_s: 1.5, duration_s: 0.2, force_n: [0, 150, 0]}]\n");
  ExpectError(f, {"plant.payload_mass_kg=-1"}, {"bad.yaml:15: plant.payload_mass_kg", "range"});
  ExpectError(f, {"plant.base_mass_scale=3"}, {"plant.base_mass_scale: 3 is out of range"});
  ExpectError(f, {"plant.base_com_offset_m=[0, 0]"}, {"plant.base_com_offset_m", "3 values"});
  ExpectError(f, {"plant.joint_limits=maybe"}, {"plant.joint_limits"});
  ExpectError(f, {"pushes[0].duration_s=0"}, {"bad.yaml:16: pushes[0].duration_s", "range"});
  ExpectError(f, {"pushes[0].force_n=[0, 1e6, 0]"}, {"pushes[0].force_n[1]", "range"});
  ExpectError(f, {"world.slopes[0].angle_rad=0.9"}, {"bad.yaml:12: world.slopes[0].angle_rad"});
  ExpectError(f, {"world.steps[0].height_m=0.2"}, {"world.steps[0].height_m: 0.2 is out of"});
  ExpectError(f, {"world.friction_patches[0].x_end_m=0.5"},
              {"world.friction_patches[0].x_end_m: must be greater than x_start_m"});
  ExpectError(f, {"world.friction_patches[0].friction=-0.1"},
              {"world.friction_patches[0].friction"});
  ExpectError(f, {"world.bumps[1].half_width_m=0"}, {"world.bumps[1].half_width_m"});
  // A typo in a file is the strict reader's unknown key with its line.
  const std::string typo = WriteScenario("typo", "", "plant: {payload_mas_kg: 1.0}\n");
  ExpectError(typo, {}, {"typo.yaml:12: plant.payload_mas_kg: unknown key"});
  const std::string pushes =
      WriteScenario("no_force", "", "pushes: [{time_s: 1.0, duration_s: 0.1}]\n");
  ExpectError(pushes, {}, {"pushes[0].force_n: required key is missing"});
}

// The planner's period and the extrapolation of its samples (docs/simulation.md, "Planner
// period"): every tick and extrapolated by default, read, refused by name when bad.
TEST(ScenarioLoaderTest, PlannerPeriodKeys) {
  const std::string f = WriteScenario("planner", "", "");
  const Scenario defaults = LoadScenario(f, {});
  EXPECT_EQ(defaults.planner_period_s, 0.0);
  EXPECT_TRUE(defaults.extrapolate_reference);
  const Scenario s = LoadScenario(f, {"planner.period_s=0.01", "planner.extrapolate=false"});
  EXPECT_EQ(s.planner_period_s, 0.01);
  EXPECT_FALSE(s.extrapolate_reference);
  ExpectError(f, {"planner.period_s=-0.01"}, {"planner.yaml", "planner.period_s", "range"});
  ExpectError(f, {"planner.period_s=2"}, {"planner.period_s: 2 is out of range"});
  ExpectError(f, {"planner.extrapolate=maybe"}, {"planner.extrapolate"});
  ExpectError(f, {"planner.rate_hz=100"}, {"planner.rate_hz: unknown key"});
}

// The missions' timing and release keys (docs/simulation.md, "Scenario files"; docs/planner.md):
// read from the shipped files, refused by name when bad, and a drive too slow for the run's
// duration refused before the first tick naming the duration it needs.
TEST(ScenarioLoaderTest, MissionTimingAndReleaseKeys) {
  const std::string dir = std::string(WBCD_SOURCE_DIR) + "/config/scenarios/";
  const std::string door = dir + "door.yaml", wall = dir + "wall.yaml";
  const Scenario d = LoadScenario(door, {});
  EXPECT_EQ(d.door_plan.times_at_speed_m_s, 1.0);
  EXPECT_EQ(d.door_plan.slide_duration_s, 0.2);
  EXPECT_EQ(d.door_plan.slide_end_angle_rad, 0.5);
  EXPECT_EQ(LoadScenario(wall, {}).wall_plan.times_at_speed_m_s, 1.0);
  // Absent (door.yaml without them): the times as given (0), the door held through the slide
  // (open_angle_rad).
  const std::filesystem::path tmp =
      std::filesystem::temp_directory_path() / "wbcd_scenario_loader_test";
  std::filesystem::create_directories(tmp);
  const std::string bare = (tmp / "door_without_slide.yaml").string();
  {
    std::ifstream in(door);
    std::ofstream out(bare);
    for (std::string line; std::getline(in, line);) {
      if (line.find("slide_") == std::string::npos &&
          line.find("times_at_speed_m_s") == std::string::npos) {
        out << line << "\n";
      }
    }
  }
  const Scenario given = LoadScenario(bare, {});
  EXPECT_EQ(given.door_plan.times_at_speed_m_s, 0.0);
  EXPECT_EQ(given.door_plan.slide_end_angle_rad, given.door_plan.open_angle_rad);
  ExpectError(door, {"door_mission.times_at_speed_m_s=0"},
              {"door.yaml:", "door_mission.times_at_speed_m_s: 0 is out of range"});
  ExpectError(door, {"door_mission.times_at_speed_m_s=fast"}, {"door_mission.times_at_speed_m_s"});
  ExpectError(wall, {"wall_mission.times_at_speed_m_s=5"},
              {"wall.yaml:", "wall_mission.times_at_speed_m_s: 5 is out of range"});
  ExpectError(door, {"door_mission.slide_duration_s=0"},
              {"door_mission.slide_duration_s: 0 is out of range"});
  ExpectError(door, {"door_mission.slide_end_angle_rad=0.9"},
              {"door_mission.slide_end_angle_rad: must not exceed open_angle_rad"});
  ExpectError(door, {"door_mission.slide_end_angle_rad=-0.1"},
              {"door_mission.slide_end_angle_rad: -0.1 is out of range"});
  // At 0.5 m/s the door is met at 12.5 s, after door.yaml's 10 s: refused, naming what is needed.
  const Scenario slow = LoadScenario(door, {"drive.speed_m_s=0.5"});
  wbcd::planner::Path path;
  path.drive = slow.drive;
  const wbcd::planner::Pose ee0{Eigen::Vector3d(0.99, 0.0, 0.13), Eigen::Quaterniond::Identity()};
  try {
    (void)wbcd::sim::MakeArmPlan(slow, path, ee0);
    ADD_FAILURE() << "a contact after the run's end was accepted";
  } catch (const wbc::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("door.yaml: mission door: at drive.speed_m_s 0.50 m/s "
                                         "the plan's contact window is 12.50-13.70 s, past "
                                         "duration_s 10.00 s: the run needs duration_s >= "
                                         "13.70 s"),
              std::string::npos)
        << e.what();
  }
  const Scenario longer = LoadScenario(door, {"drive.speed_m_s=0.5", "duration_s=14"});
  EXPECT_NO_THROW((void)wbcd::sim::MakeArmPlan(longer, path, ee0));
}

// The hand's force row keys (docs/planner.md, "Force in the contact directions").
TEST(ScenarioLoaderTest, ForceRowKeys) {
  const std::string dir = std::string(WBCD_SOURCE_DIR) + "/config/scenarios/";
  const std::string door = dir + "door.yaml", wall = dir + "wall.yaml";
  const Scenario w = LoadScenario(wall, {});
  EXPECT_EQ(w.wall_plan.normal_force_n, 5.0);
  EXPECT_EQ(w.wall_plan.force_ramp_s, 0.3);
  EXPECT_EQ(w.wall_face_error_m, 0.0);
  EXPECT_EQ(w.wall_plan.face_y_m, 0.65);
  EXPECT_EQ(LoadScenario(door, {}).door_plan.max_push_force_n, 50.0);
  EXPECT_TRUE(w.ee_force_sensor);
  EXPECT_FALSE(LoadScenario(wall, {"world.end_effector.force_sensor=false"}).ee_force_sensor);
  ExpectError(wall, {"world.end_effector.force_sensor=2"}, {"world.end_effector.force_sensor"});
  // Absent: no force row (the priority scenarios), the plan's wall the world's.
  EXPECT_EQ(LoadScenario(dir + "priority_stroke.yaml", {}).wall_plan.normal_force_n, 0.0);
  EXPECT_EQ(LoadScenario(dir + "priority_wrench.yaml", {}).door_plan.max_push_force_n, 0.0);
  // The world's wall 2 cm farther than the plan's: the plan's face is 2 cm nearer the path.
  EXPECT_NEAR(LoadScenario(wall, {"wall_mission.face_error_m=0.02"}).wall_plan.face_y_m, 0.63,
              1e-12);
  ExpectError(wall, {"wall_mission.normal_force_n=-1"},
              {"wall.yaml:", "wall_mission.normal_force_n: -1 is out of range"});
  ExpectError(wall, {"wall_mission.normal_force_n=.nan"}, {"wall_mission.normal_force_n"});
  ExpectError(wall, {"wall_mission.normal_force_n=5000"}, {"wall_mission.normal_force_n"});
  ExpectError(wall, {"wall_mission.force_ramp_s=0"}, {"wall_mission.force_ramp_s: 0 is out"});
  ExpectError(wall, {"wall_mission.face_error_m=0.5"}, {"wall_mission.face_error_m: 0.5 is out"});
  ExpectError(door, {"door_mission.max_push_force_n=-5"},
              {"door.yaml:", "door_mission.max_push_force_n: -5 is out of range"});
}

TEST(ScenarioLoaderTest, SetReachesListEntriesAndKeysTheFileLeavesOut) {
  const std::string f = WriteScenario("set", "", "");
  Scenario s = LoadScenario(
      f, {"world.bumps[1].height_m=0.08", "plant.payload_mass_kg=3",
          "plant.payload_offset_m=[0, 0, 0.1]", "pushes[0].time_s=1", "pushes[0].duration_s=0.2",
          "pushes[0].force_n=[0, 100, 0]", "world.steps[0].x_m=3", "world.steps[0].height_m=0.02"});
  ASSERT_EQ(s.bumps.size(), 2u);
  EXPECT_EQ(s.bumps[0].height_m, 0.04);  // the other entry is untouched
  EXPECT_EQ(s.bumps[1].height_m, 0.08);
  EXPECT_EQ(s.plant.payload_mass_kg, 3.0);
  EXPECT_EQ(s.plant.payload_offset_E_m, Eigen::Vector3d(0, 0, 0.1));
  ASSERT_EQ(s.pushes.size(), 1u);
  EXPECT_EQ(s.pushes[0].force_W_n, Eigen::Vector3d(0, 100, 0));
  ASSERT_EQ(s.steps.size(), 1u);
  EXPECT_EQ(s.steps[0].height_m, 0.02);
  // An entry appended to a list in the file.
  s = LoadScenario(f, {"world.bumps[2].x_center_m=6", "world.bumps[2].height_m=0.02",
                       "world.bumps[2].length_m=0.3", "world.bumps[2].y_center_m=0.25"});
  ASSERT_EQ(s.bumps.size(), 3u);
  EXPECT_EQ(s.bumps[2].y_center_m, 0.25);

  // Bad paths, each named.
  ExpectError(
      f, {"world.bumps[5].height_m=0.1"},
      {"--set world.bumps[5].height_m=0.1", "world.bumps has 2 entries (no [5]; [2] appends one)"});
  ExpectError(f, {"world.bumps[x].height_m=0.1"}, {"bad list index in 'bumps[x]'"});
  ExpectError(f, {"world.bumps[1.height_m=0.1"}, {"bad list index"});
  ExpectError(f, {"duration_s[0]=1"}, {"set.yaml: duration_s is not a list"});
  ExpectError(f, {"world.wheel_friction.x=1"}, {"world.wheel_friction is not a mapping"});
  ExpectError(f, {"world=1"}, {"world is a mapping: set one of its keys"});
  ExpectError(f, {"world.bumps=1"}, {"world.bumps is a list"});
  // A created key the schema does not know: the strict reader's error, placed at --set.
  ExpectError(f, {"plant.payload_mas_kg=1"},
              {"set.yaml (--set): plant.payload_mas_kg: unknown key"});
  ExpectError(f, {"drive.sped=1"}, {"drive.sped: unknown key"});
  // A created entry that misses a required key.
  ExpectError(f, {"pushes[0].time_s=1"}, {"pushes[0].duration_s: required key is missing"});
  // The values go through the same range checks as the file's.
  ExpectError(f, {"world.bumps[1].height_m=0.5"}, {"set.yaml:10: world.bumps[1].height_m: 0.5"});
}

TEST(ScenarioLoaderTest, WithoutCreateMissingAnAbsentKeyIsRefused) {
  // The daemon's configuration and the CAN map keep the strict rule: only keys in the file.
  YAML::Node root = YAML::Load("a: {b: 1, list: [{c: 2}]}");
  wbcd::ApplyOverrides(root, "f.yaml", {"a.list[0].c=5"});
  EXPECT_EQ(root["a"]["list"][0]["c"].as<int>(), 5);
  try {
    wbcd::ApplyOverrides(root, "f.yaml", {"a.x=1"});
    ADD_FAILURE() << "no error";
  } catch (const wbc::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("f.yaml has no key a.x"), std::string::npos) << e.what();
  }
  try {
    wbcd::ApplyOverrides(root, "f.yaml", {"a.list[1].c=1"});
    ADD_FAILURE() << "no error";
  } catch (const wbc::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("a.list has 1 entries (no [1])"), std::string::npos)
        << e.what();
  }
}

}  // namespace
