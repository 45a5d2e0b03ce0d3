// The door mission through the product's processes, in real time (docs/daemon.md, "The tick and
// its timing"):
// scripts/run-mission runs lcm-logger, wbcd (1 kHz, sim backend in the door world) and
// wbcd-planner (references at 1 kHz) in a private network namespace, then wbcd-log converts the
// log. Checked: every robot_state_t tick is in the log (drop <= 0.1 %), the door targets
// (docs/simulation.md, "wbcd-sim") that a log can show (CoM, wheels, end effector over the push, no
// fall, no QP failure), that the controller ran the hand's force row over the push (the daemon's
// wbc_status_t.hand_force_ticks), and the daemon's and cyclictest's wake-up latencies are
// printed side by side. Skipped (exit 77 of scripts/lcm-netns) where no network namespace can be
// made.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "test/support/run_tool.h"

namespace {

TEST(DoorMission, RealTimeThroughDaemonPlannerAndLogger) {
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("wbcd_door_mission_" + std::to_string(getpid()));
  const wbcd::test::ToolRun run =
      wbcd::test::RunCommand(std::string(WBCD_SOURCE_DIR) + "/scripts/run-mission " +
                             WBCD_BUILD_DIR + " door " + out.string());
  if (run.exit_code == 77) GTEST_SKIP() << "no private network namespace here: " << run.output;
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::printf("%s", run.output.c_str());  // the two latency lines

  std::ifstream in(out / "door" / "summary.json");
  std::stringstream text;
  text << in.rdbuf();
  ASSERT_FALSE(text.str().empty()) << run.output;
  const nlohmann::json j = nlohmann::json::parse(text.str());
  const nlohmann::json& log = j["log"];
  EXPECT_GT(log["robot_state_t"].get<int>(), 9000) << log.dump(2);
  EXPECT_LE(log["tick_drop_fraction"].get<double>(), 0.001) << log.dump(2);
  EXPECT_EQ(log["undecodable"].get<int>(), 0) << log.dump(2);
  EXPECT_FALSE(j["fell"].get<bool>()) << j.dump(2);
  EXPECT_LE(j["com_x_rms_m"].get<double>(), 0.01) << j.dump(2);
  EXPECT_LE(j["wheel_rms_rad"].get<double>(), 0.02) << j.dump(2);
  EXPECT_LE(j["ee_pos_rms_m"].get<double>(), 0.03) << j.dump(2);
  EXPECT_EQ(j["qp_failures"].get<int>(), 0) << j.dump(2);
  // The hand's force row crossed the daemon (reference_t's force fields, docs/daemon.md "LCM
  // messages"): the controller ran with it on over the push, 7.0-7.6 s of mission time (600
  // ticks at 1 kHz; the plan's kLimit row), and only then.
  const long long force_ticks = log["controller_hand_force_ticks"].get<long long>();
  EXPECT_GT(force_ticks, 400) << log.dump(2);
  EXPECT_LT(force_ticks, 800) << log.dump(2);
  std::filesystem::remove_all(out);
}

}  // namespace
