// Every tool follows the command-line convention (docs/tools.md, "The command-line convention"):
// --help prints the usage with every option described and exits 0, --version prints the
// version and the git commit, a usage error is one line on stderr and exit 2, a runtime error
// one line and exit 1. The built binaries run as a user runs them; ctest runs one tool per test
// (--gtest_filter=CliConvention/TOOL.*, test/cli/tests.cmake).
//
// Nothing here opens LCM: the runtime errors are files that do not exist, which every tool
// reads before it touches the network.

#include <gtest/gtest.h>

#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "test/support/run_tool.h"

namespace {

using wbcd::test::RunCommandSplit;
using wbcd::test::SplitRun;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

struct Tool {
  const char* name;
  const char* path;
  std::vector<std::string> commands;  // a tool with commands: each one's --help is checked
  std::string usage_error;            // arguments that are a usage error
  std::string runtime_error;          // arguments that are a runtime error
  std::string runtime_message;        // a part of its one line
};

const std::string kData = WBCD_SOURCE_DIR;

std::vector<Tool> Tools() {
  const std::string missing = "/nonexistent/wbcd-cli-test";
  const std::string config = kData + "/config/wbcd.yaml";
  return {
      {"wbcd",
       WBCD_TOOL_wbcd,
       {},
       "--config " + config + " --duration 2s",
       "--config " + missing + ".yaml",
       missing + ".yaml"},
      {"wbcd-planner",
       WBCD_TOOL_wbcd_planner,
       {},
       "--config " + config,
       "--config " + config + " --mission " + missing + ".yaml",
       missing + ".yaml"},
      {"wbcd-cmd",
       WBCD_TOOL_wbcd_cmd,
       {},
       "--config " + config + " fly",
       "--config " + missing + ".yaml estop",
       missing + ".yaml"},
      {"wbcd-rig",
       WBCD_TOOL_wbcd_rig,
       {},
       "--config " + config + " --faults",
       "--config " + missing + ".yaml",
       missing + ".yaml"},
      {"wbcd-sim",
       WBCD_TOOL_wbcd_sim,
       {"run"},
       "run " + missing + ".yaml",
       "run " + missing + ".yaml --out " + testing::TempDir() + "/cli_sim",
       missing + ".yaml"},
      {"wbcd-log",
       WBCD_TOOL_wbcd_log,
       {},
       missing + ".lcmlog",
       missing + ".lcmlog --out " + testing::TempDir() + "/cli_log --config " + missing + ".yaml",
       missing + ".yaml"},
      {"wbcd-model",
       WBCD_TOOL_wbcd_model,
       {"info", "dynamics"},
       "info --jsn x.urdf",
       "info " + missing + ".urdf --no-config",
       missing + ".urdf"},
      {"wbcd-qp",
       WBCD_TOOL_wbcd_qp,
       {"solve", "compare"},
       "solve",
       "solve " + missing + ".qp",
       missing + ".qp"},
      {"wbcd-status",
       WBCD_TOOL_wbcd_status,
       {},
       "--rate 0",
       "--config " + missing + ".yaml",
       missing + ".yaml"},
  };
}

class CliConvention : public testing::TestWithParam<Tool> {};

// The help: stdout only, "usage: TOOL ..." first, every option with a description, --help and
// --version among them.
void ExpectHelp(const std::string& tool, const std::string& program) {
  SCOPED_TRACE(program + " --help");
  const SplitRun r = RunCommandSplit(tool + (program.find(' ') != std::string::npos
                                                 ? program.substr(program.find(' ')) + " --help"
                                                 : " --help"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const std::vector<std::string> lines = Lines(r.out);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0].rfind("usage: " + program, 0), 0u) << lines[0];
  EXPECT_NE(r.out.find("\n  --help "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\n  --version "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nexit status: "), std::string::npos) << r.out;
  // Each entry "  NAME description": a description on its line, or (a long NAME) on the next.
  for (std::size_t k = 0; k < lines.size(); ++k) {
    if (lines[k].rfind("  -", 0) != 0) continue;
    const std::regex with_text(R"(  \S.*\S\s{2,}\S.*)");
    const bool described =
        std::regex_match(lines[k], with_text) ||
        (k + 1 < lines.size() && lines[k + 1].rfind(std::string(26, ' '), 0) == 0);
    EXPECT_TRUE(described) << "no description: " << lines[k];
  }
}

TEST_P(CliConvention, HelpExitsZeroWithEveryOptionDescribed) {
  const Tool& t = GetParam();
  ExpectHelp(t.path, t.name);
  for (const std::string& c : t.commands) ExpectHelp(t.path, std::string(t.name) + " " + c);
}

TEST_P(CliConvention, VersionPrintsTheVersionAndTheCommit) {
  const Tool& t = GetParam();
  const SplitRun r = RunCommandSplit(std::string(t.path) + " --version");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_TRUE(std::regex_match(
      r.out, std::regex(std::string(t.name) +
                        R"( \d+\.\d+\.\d+ \(git ([0-9a-f]{12}(-dirty)?|unknown)\)\n)")))
      << r.out;
}

TEST_P(CliConvention, UsageErrorIsOneLineAndExitTwo) {
  const Tool& t = GetParam();
  for (const std::string& args : {t.usage_error, std::string("--no-such-option")}) {
    SCOPED_TRACE(args);
    const std::string line =
        t.commands.empty() || args.rfind("--", 0) != 0 ? args : t.commands[0] + " " + args;
    const SplitRun r = RunCommandSplit(std::string(t.path) + " " + line);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.out, "");
    ASSERT_EQ(Lines(r.err).size(), 1u) << r.err;
    EXPECT_EQ(r.err.rfind(std::string(t.name) + ": ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("--help)"), std::string::npos) << r.err;
  }
}

TEST_P(CliConvention, RuntimeErrorIsOneLineAndExitOne) {
  const Tool& t = GetParam();
  const SplitRun r = RunCommandSplit(std::string(t.path) + " " + t.runtime_error);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  ASSERT_EQ(Lines(r.err).size(), 1u) << r.err;
  EXPECT_EQ(r.err.rfind(std::string(t.name) + ": ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(t.runtime_message), std::string::npos) << r.err;
}

// A tool with commands: none, or an unknown one, is a usage error naming the known ones.
TEST_P(CliConvention, MissingOrUnknownCommandIsAUsageError) {
  const Tool& t = GetParam();
  if (t.commands.empty()) GTEST_SKIP() << t.name << " has no commands";
  for (const char* args : {"", "frobnicate"}) {
    const SplitRun r = RunCommandSplit(std::string(t.path) + " " + args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    ASSERT_EQ(Lines(r.err).size(), 1u) << r.err;
    EXPECT_NE(r.err.find(t.commands[0]), std::string::npos) << r.err;
  }
}

std::string ToolName(const testing::TestParamInfo<Tool>& info) {
  std::string name = info.param.name;
  for (char& c : name) {
    if (c == '-') c = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(Tools, CliConvention, testing::ValuesIn(Tools()), ToolName);

}  // namespace
