// wbcd-sim, run as a user would: a 1 s flat-ground drive (config/scenarios/drive.yaml shortened
// with --set) writes the CSV, the summary and (with gnuplot) the plots; bad scenarios and bad
// overrides exit 1 with one line naming file:line:key; a loop that breaks exits 1.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "test/support/run_tool.h"
#include "wbc/qp/active_set_solver.h"
#include "wbc/qp/qp_file.h"

namespace {

using wbcd::test::ToolRun;

const std::string kDrive = std::string(WBCD_SOURCE_DIR) + "/config/scenarios/drive.yaml";

ToolRun RunSim(const std::string& args) {
  return wbcd::test::RunCommand(std::string(WBCD_SIM_TOOL) + " " + args);
}

std::filesystem::path TempRoot() {
  return std::filesystem::temp_directory_path() /
         ("wbcd_sim_tool_test_" + std::to_string(getpid()));
}

// Removes this process's temporary folder after all tests.
class TempRootCleanUp : public ::testing::Environment {
 public:
  void TearDown() override { std::filesystem::remove_all(TempRoot()); }
};
[[maybe_unused]] ::testing::Environment* const kCleanUp =
    ::testing::AddGlobalTestEnvironment(new TempRootCleanUp);

std::string TempDir(const std::string& name) {
  const std::filesystem::path dir = TempRoot() / name;
  std::filesystem::remove_all(dir);
  return dir.string();
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(WbcdSimTool, DriveOneSecondWritesCsvSummaryAndPlots) {
  const std::string out = TempDir("drive");
  const ToolRun run = RunSim("run " + kDrive + " --out " + out + " --set duration_s=1.0");
  ASSERT_EQ(run.exit_code, 0) << run.output;

  std::ifstream csv(out + "/timeseries.csv");
  ASSERT_TRUE(csv.good());
  std::string header, line;
  std::getline(csv, header);
  for (const char* column :
       {"t", "com_x_des", "com_x", "com_z_des", "com_z", "pitch", "wheel_lf_des", "wheel_rh",
        "ee_x_des", "ee_z", "fn_lf", "qp_status", "qp_iterations", "qp_time_us"}) {
    EXPECT_NE(("," + header + ",").find("," + std::string(column) + ","), std::string::npos)
        << column << " missing from: " << header;
  }
  int rows = 0;
  while (std::getline(csv, line)) {
    if (!line.empty()) ++rows;
  }
  EXPECT_EQ(rows, 1000);  // 1 s at 1 kHz

  const nlohmann::json summary = nlohmann::json::parse(ReadFile(out + "/summary.json"));
  for (const char* key :
       {"com_x_rms_m", "com_z_rms_m", "com_max_err_m", "wheel_rms_rad", "ee_pos_rms_m",
        "base_pitch_max_rad", "qp_failures", "realtime_factor", "fell"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }
  EXPECT_LT(summary["com_x_rms_m"].get<double>(), 0.01);
  EXPECT_FALSE(summary["fell"].get<bool>());
  EXPECT_EQ(summary["qp_failures"].get<int>(), 0);
  EXPECT_DOUBLE_EQ(summary["sim_time_s"].get<double>(), 1.0);

  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    for (const char* png :
         {"fig6a_com.png", "fig6b_wheels.png", "fig6c_end_effector.png", "contact.png"}) {
      const std::string path = out + "/" + png;
      ASSERT_TRUE(std::filesystem::exists(path)) << path << "\n" << run.output;
      EXPECT_GT(std::filesystem::file_size(path), 1000u) << path;
    }
  } else {
    std::printf("gnuplot not installed: plot check skipped\n");
    EXPECT_NE(run.output.find("gnuplot not found"), std::string::npos) << run.output;
  }
  std::filesystem::remove_all(out);
}

// --dump-qp DIR --every N: the controller's QPs of a run as instance files the solver re-solves
// (docs/qp.md), one per N ticks from tick 0.
TEST(WbcdSimTool, DumpQpWritesEveryNthTicksQpAsAnInstanceFile) {
  const std::string out = TempDir("dump");
  const std::string dump = TempDir("dump_qp");
  const ToolRun run = RunSim("run " + kDrive + " --out " + out +
                             " --set duration_s=0.05 --dump-qp " + dump + " --every 10");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dump)) {
    names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"tick_000000.qp", "tick_000010.qp", "tick_000020.qp",
                                             "tick_000030.qp", "tick_000040.qp"}));
  for (const std::string& name : names) {
    const wbc::qp::QpProblem problem = wbc::qp::ReadQpFile(dump + "/" + name);
    wbc::qp::ActiveSetSolver solver(problem.dims());
    wbc::qp::QpResult result(problem.dims());
    EXPECT_EQ(solver.Solve(problem, &result), wbc::qp::QpStatus::kOptimal) << name;
  }
  const ToolRun bad = RunSim("run " + kDrive + " --out " + out + " --set duration_s=0.01 " +
                             "--dump-qp " + dump + " --every 2.5");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--every 2.5"), std::string::npos) << bad.output;
}

TEST(WbcdSimTool, UnknownKeyExits1NamingFileLineKey) {
  const std::string file = std::string(WBCD_TEST_DATA_DIR) + "/sim/unknown_key.yaml";
  const ToolRun run = RunSim("run " + file + " --out " + TempDir("unknown"));
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("unknown_key.yaml:7: drive.acel_m_s2: unknown key"), std::string::npos)
      << run.output;
}

TEST(WbcdSimTool, OverridesAreValidatedLikeTheFile) {
  const std::string out = TempDir("set");
  ToolRun run = RunSim("run " + kDrive + " --out " + out + " --set drive.speed_m_s=9");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("drive.yaml:9: drive.speed_m_s: 9 is out of range"), std::string::npos)
      << run.output;

  run = RunSim("run " + kDrive + " --out " + out + " --set drive.sped=1");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  // A key the file lacks is created and then refused by the strict reader (docs/simulation.md,
  // "--set").
  EXPECT_NE(run.output.find("drive.yaml (--set): drive.sped: unknown key"), std::string::npos)
      << run.output;

  run = RunSim("run " + kDrive + " --out " + out + " --set duration_s=abc");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("drive.yaml:4: duration_s: expected a number"), std::string::npos)
      << run.output;

  run = RunSim("run " + kDrive);  // no --out: a usage error (docs/tools.md)
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("--out DIR is missing (wbcd-sim run --help)"), std::string::npos)
      << run.output;

  run = RunSim("run " + kDrive + " --out " + out + " --set duration_s=");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("empty value"), std::string::npos) << run.output;
  std::filesystem::remove_all(out);
}

// `--set config.<key>` reaches the controller configuration (wbcd.yaml) with its validation.
TEST(WbcdSimTool, ConfigOverridesReachTheControllerConfiguration) {
  const std::string out = TempDir("config_set");
  ToolRun run = RunSim("run " + kDrive + " --out " + out +
                       " --set duration_s=0.2 --set config.controller.formulation=weighted");
  EXPECT_EQ(run.exit_code, 0) << run.output;

  run = RunSim("run " + kDrive + " --out " + out +
               " --set duration_s=0.2 --set config.controller.formulation=fastest");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("wbcd.yaml:"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("controller.formulation"), std::string::npos) << run.output;

  run = RunSim("run " + kDrive + " --out " + out + " --set config.controller.no_such_key=1");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("has no key controller.no_such_key"), std::string::npos) << run.output;
  std::filesystem::remove_all(out);
}

// Sensor noise, bias and latency and first-order actuators from the scenario file reach the
// backend: the run differs from the ideal one and still drives without falling.
TEST(WbcdSimTool, NoisySensorsAndSlowActuatorsFromTheScenario) {
  const std::string noisy = std::string(WBCD_TEST_DATA_DIR) + "/sim/noisy_drive.yaml";
  const std::string out = TempDir("noisy"), ideal_out = TempDir("ideal");
  ToolRun run = RunSim("run " + noisy + " --out " + out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out + "/summary.json"));
  run = RunSim("run " + kDrive + " --out " + ideal_out +
               " --set duration_s=2.0 --set drive.speed_m_s=0.5");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json ideal = nlohmann::json::parse(ReadFile(ideal_out + "/summary.json"));
  EXPECT_FALSE(j["fell"].get<bool>());
  EXPECT_EQ(j["qp_failures"].get<int>(), 0);
  EXPECT_LT(j["com_x_rms_m"].get<double>(), 0.01);
  // The noise shows: the errors are larger than with the ideal sensors.
  EXPECT_GT(j["com_x_rms_m"].get<double>(), ideal["com_x_rms_m"].get<double>());
  std::filesystem::remove_all(out);
  std::filesystem::remove_all(ideal_out);
}

// `realtime: true` paces one tick per control period: the run cannot be faster than real time.
TEST(WbcdSimTool, RealtimePacingIsNeverFasterThanRealTime) {
  const std::string out = TempDir("paced");
  const ToolRun run =
      RunSim("run " + kDrive + " --out " + out + " --set duration_s=0.3 --set realtime=true");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out + "/summary.json"));
  EXPECT_LE(j["realtime_factor_with_logging"].get<double>(), 1.001);
  EXPECT_GT(j["realtime_factor_with_logging"].get<double>(), 0.0);
  std::filesystem::remove_all(out);
}

// A mission whose arm cannot reach its targets is refused before the robot moves.
TEST(WbcdSimTool, UnreachableMissionIsRefusedNamingTheTime) {
  const std::string wall = std::string(WBCD_SOURCE_DIR) + "/config/scenarios/wall.yaml";
  const ToolRun run =
      RunSim("run " + wall + " --out " + TempDir("reach") + " --set world.wall.face_y_m=2.5");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("cannot reach the end-effector target from t = "), std::string::npos)
      << run.output;
}

// A loop that breaks (the backend refuses I/O or the state becomes non-finite) is a run that did
// not complete: exit 1, one line on stderr, no summary (not even an earlier run's in DIR), the
// CSV with the ticks before. No valid model and scenario break the loop on demand, so the tool's
// test hook WBCD_SIM_TEST_BREAK_AT_TICK stands in for the backend's refusal.
TEST(WbcdSimTool, BrokenLoopExits1WithOneLineAndNoSummary) {
  const std::string out = TempDir("broken");
  const std::string args = "run " + kDrive + " --out " + out + " --set duration_s=0.2";
  ASSERT_EQ(RunSim(args).exit_code, 0);
  ASSERT_TRUE(std::filesystem::exists(out + "/summary.json"));

  // stderr alone (stdout to /dev/null).
  const ToolRun run =
      wbcd::test::RunCommand("{ WBCD_SIM_TEST_BREAK_AT_TICK=100 " + std::string(WBCD_SIM_TOOL) +
                             " " + args + " 2>&1 >/dev/null; }");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_EQ(run.output.rfind("wbcd-sim: closed loop broke at t = 0.099 s", 0), 0u) << run.output;
  EXPECT_EQ(std::count(run.output.begin(), run.output.end(), '\n'), 1) << run.output;
  EXPECT_FALSE(std::filesystem::exists(out + "/summary.json"));
  std::ifstream csv(out + "/timeseries.csv");
  std::string line;
  int rows = -1;  // the header
  while (std::getline(csv, line)) rows += !line.empty();
  EXPECT_EQ(rows, 100);

  const ToolRun bad = wbcd::test::RunCommand("WBCD_SIM_TEST_BREAK_AT_TICK=soon " +
                                             std::string(WBCD_SIM_TOOL) + " " + args);
  EXPECT_EQ(bad.exit_code, 1) << bad.output;
  EXPECT_NE(bad.output.find("WBCD_SIM_TEST_BREAK_AT_TICK: expected a tick number, got 'soon'"),
            std::string::npos)
      << bad.output;
  std::filesystem::remove_all(out);
}

// The model loader's refusals reach the tool: an inertial origin of 1e30 m, which the loader
// once accepted and the simulation then ran with, exits 1 naming the URDF's line.
TEST(WbcdSimTool, AbsurdUrdfIsRefusedBeforeTheRun) {
  const std::string urdf = std::string(WBCD_TEST_DATA_DIR) + "/bad/huge_inertial_origin.urdf";
  const ToolRun run =
      RunSim("run " + kDrive + " --out " + TempDir("absurd") + " --set config.robot.urdf=" + urdf);
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("huge_inertial_origin.urdf:7: link 'thigh': <inertial> <origin xyz>"),
            std::string::npos)
      << run.output;
}

// A lockstep run reads no host clock: the same scenario gives the same CSV, byte for byte, what
// ever the machine's load (the stiff-door variant through the release, where the QP works hardest:
// with the wall-time budget it gave 3 or 5 QP failures depending on the load).
TEST(WbcdSimTool, ALockstepRunIsBitIdenticalRunToRun) {
  const std::string door = std::string(WBCD_SOURCE_DIR) + "/config/scenarios/door.yaml";
  const std::string args = " --set world.door.stiffness_nm_per_rad=20 --set duration_s=8.2";
  const std::string a = TempDir("repeat_a");
  const std::string b = TempDir("repeat_b");
  const ToolRun first = RunSim("run " + door + " --out " + a + args);
  const ToolRun second = RunSim("run " + door + " --out " + b + args);
  ASSERT_EQ(first.exit_code, 0) << first.output;
  ASSERT_EQ(second.exit_code, 0) << second.output;
  const std::string csv = ReadFile(a + "/timeseries.csv");
  ASSERT_GT(csv.size(), 1000u);
  EXPECT_TRUE(csv == ReadFile(b + "/timeseries.csv")) << "the two runs' timeseries.csv differ";
}

}  // namespace
