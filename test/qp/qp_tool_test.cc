// wbcd-qp end to end: run the executable on the data files and check output and exit status.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace {

const std::string kTool = WBCD_QP_TOOL;
const std::string kData = std::string(WBCD_TEST_DATA_DIR) + "/qp/";

struct ToolRun {
  int exit_code = -1;
  std::string out;  // stdout and stderr, merged.
};

ToolRun RunTool(const std::string& args) {
  ToolRun run;
  FILE* pipe = popen((kTool + " " + args + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return run;
  std::array<char, 4096> buffer;
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    run.out.append(buffer.data(), n);
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

bool Contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

int Lines(const std::string& s) {
  int lines = 0;
  for (char c : s) lines += c == '\n';
  return lines;
}

TEST(QpTool, SolvePrintsStatusObjectiveKktAndSolution) {
  for (const char* solver : {"active-set", "ipopt"}) {
    SCOPED_TRACE(solver);
    const ToolRun run = RunTool("solve " + kData + "controller_seed1.qp --solver " + solver);
    EXPECT_EQ(run.exit_code, 0) << run.out;
    EXPECT_TRUE(Contains(run.out, "status: optimal")) << run.out;
    for (const char* key : {"objective: ", "iterations: ", "time_s: ", "kkt_stationarity: ",
                            "kkt_primal_feasibility: ", "kkt_complementarity: ", "x: "}) {
      EXPECT_TRUE(Contains(run.out, key)) << key;
    }
  }
}

TEST(QpTool, SolveJson) {
  const ToolRun run = RunTool("solve " + kData + "small.qp --json");
  EXPECT_EQ(run.exit_code, 0) << run.out;
  EXPECT_TRUE(Contains(run.out, "\"status\": \"optimal\"")) << run.out;
  EXPECT_TRUE(Contains(run.out, "\"kkt\": {\"stationarity\": ")) << run.out;
  EXPECT_EQ(run.out.front(), '{');
  EXPECT_EQ(Lines(run.out), 1);
}

TEST(QpTool, CompareAgrees) {
  const ToolRun run = RunTool("compare " + kData + "controller_seed1.qp");
  EXPECT_EQ(run.exit_code, 0) << run.out;
  EXPECT_TRUE(Contains(run.out, "objective_difference: ")) << run.out;
  EXPECT_TRUE(Contains(run.out, "agreement: yes")) << run.out;
}

// 3: the run worked and found no optimum (1 and 2 are the convention's errors, docs/tools.md).
TEST(QpTool, NonOptimalStatusExitsThree) {
  const ToolRun infeasible = RunTool("solve " + kData + "infeasible.qp");
  EXPECT_EQ(infeasible.exit_code, 3) << infeasible.out;
  EXPECT_TRUE(Contains(infeasible.out, "status: infeasible")) << infeasible.out;
  const ToolRun indefinite = RunTool("solve " + kData + "indefinite.qp");
  EXPECT_EQ(indefinite.exit_code, 3) << indefinite.out;
  EXPECT_TRUE(Contains(indefinite.out, "status: invalid_input")) << indefinite.out;
  EXPECT_TRUE(Contains(indefinite.out, "not positive definite")) << indefinite.out;
}

TEST(QpTool, BadCommandLineGivesOneLineAndExitTwo) {
  const std::string cases[] = {
      "",
      "solve",
      "frobnicate " + kData + "small.qp",
      "solve " + kData + "small.qp --solver simplex",
      "solve " + kData + "small.qp --bogus",
  };
  for (const std::string& args : cases) {
    SCOPED_TRACE(args);
    const ToolRun run = RunTool(args);
    EXPECT_EQ(run.exit_code, 2) << run.out;
    EXPECT_EQ(Lines(run.out), 1) << run.out;
    EXPECT_TRUE(Contains(run.out, "wbcd-qp: ")) << run.out;
  }
}

TEST(QpTool, BadFileGivesOneLineAndExitOne) {
  const std::string cases[] = {
      "solve " + kData + "missing.qp",
      "solve " + kData + "bad/truncated.qp",
      "solve " + kData + "bad/row_length.qp",
      "compare " + kData + "bad/bad_number.qp",
  };
  for (const std::string& args : cases) {
    SCOPED_TRACE(args);
    const ToolRun run = RunTool(args);
    EXPECT_EQ(run.exit_code, 1) << run.out;
    EXPECT_EQ(Lines(run.out), 1) << run.out;
    EXPECT_TRUE(Contains(run.out, "wbcd-qp: ")) << run.out;
  }
}

// Agreement needs two solutions: two failures (the same invalid_input, the same infeasible
// verdict) compare nothing, so compare says no and exits 1 naming the file and both statuses.
TEST(QpTool, CompareWhenNeitherSolverSolvesIsNotAgreementAndExitsOne) {
  const struct {
    const char* file;
    const char* statuses;
  } cases[] = {
      {"indefinite.qp", "(active-set: invalid_input, ipopt: invalid_input)"},
      {"infeasible.qp", "(active-set: infeasible, ipopt: infeasible)"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.file);
    const ToolRun run = RunTool("compare " + kData + c.file);
    EXPECT_EQ(run.exit_code, 1) << run.out;
    EXPECT_FALSE(Contains(run.out, "agreement: yes")) << run.out;
    EXPECT_TRUE(Contains(run.out, "agreement: no (neither solver solved the problem)")) << run.out;
    EXPECT_TRUE(Contains(run.out, "wbcd-qp: " + kData + c.file +
                                      ": neither solver solved the problem " + c.statuses))
        << run.out;
  }
}

}  // namespace
