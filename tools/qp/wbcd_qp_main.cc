// wbcd-qp: solve or compare QP instance files (docs/qp.md).
//
//   wbcd-qp solve FILE [--solver active-set|ipopt] [--json]
//   wbcd-qp compare FILE
//
// Exit status (docs/tools.md): 0 solved to optimality (compare: both optimal and objectives
// within 1e-6 relative: agreement); 3 the solver did not reach kOptimal (compare: one solved and
// the other did not, or the objectives differ); 1 bad file, or (compare) neither solver reached
// kOptimal; 2 bad command line; with a one-line message on stderr.
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "common/command_line.h"
#include "tools/qp/qp_report.h"
#include "wbc/errors.h"
#include "wbc/qp/active_set_solver.h"
#include "wbc/qp/ipopt_solver.h"
#include "wbc/qp/qp_file.h"

namespace {

constexpr double kAgreementTol = 1e-6;
// The exit status of a run that worked but found no optimum (solve) or no agreement (compare):
// 1 and 2 are the convention's runtime and usage errors (docs/tools.md).
constexpr int kExitNotOptimal = 3;

std::unique_ptr<wbc::qp::QpSolver> MakeSolver(const std::string& name,
                                              const wbc::qp::QpDimensions& dims) {
  if (name == "active-set") return std::make_unique<wbc::qp::ActiveSetSolver>(dims);
  if (name == "ipopt") return std::make_unique<wbc::qp::IpoptSolver>(dims);
  throw wbcd::cli::UsageError("--solver: unknown solver '" + name +
                              "' (expected active-set or ipopt)");
}

wbcd::tools::SolveReport Run(const std::string& solver_name, const wbc::qp::QpProblem& problem) {
  const wbc::qp::QpDimensions dims = problem.dims();
  std::unique_ptr<wbc::qp::QpSolver> solver = MakeSolver(solver_name, dims);
  wbcd::tools::SolveReport report{solver_name, wbc::qp::QpResult(dims), {}};
  solver->Solve(problem, &report.result);
  report.kkt = wbc::qp::ComputeKktResiduals(problem, report.result);
  return report;
}

int Main(int argc, char** argv) {
  wbcd::cli::CommandSet tool("wbcd-qp", "Solves or compares QP instance files (docs/qp.md).");
  std::string file;
  std::string solver = "active-set";
  bool json = false;
  wbcd::cli::CommandLine& solve =
      tool.Add("solve", "FILE [--solver active-set|ipopt] [--json]",
               "solve one instance: solver, status, objective, iterations, time, KKT residuals, "
               "active constraints and x");
  solve.Positional("FILE", &file, "the QP instance file (docs/qp.md, \"Instance files\")");
  solve.Text("--solver", "NAME", &solver,
             "active-set (the real-time solver) or ipopt (the reference); default active-set");
  solve.Flag("--json", &json, "one JSON object on one line instead of text");
  wbcd::cli::CommandLine& compare =
      tool.Add("compare", "FILE",
               "solve with both solvers and print the differences (objective, x, multipliers, "
               "active set, time ratio) and whether they agree");
  compare.Positional("FILE", &file, "the QP instance file");
  tool.Epilog(
      "exit status: 0 solved to optimality (compare: both optimal and objectives within 1e-6 "
      "relative); 3 the solver did not reach optimal (compare: one did and the other not, or the "
      "objectives differ); 1 a bad file, or (compare) neither solver solved the problem; 2 a bad "
      "command line.");
  std::string command;
  if (tool.Parse(argc, argv, &command) != wbcd::cli::Outcome::kRun) return 0;
  if (command == "solve") {
    MakeSolver(solver, wbc::qp::QpDimensions{});  // Rejects a bad name before reading the file.
    const wbc::qp::QpProblem problem = wbc::qp::ReadQpFile(file);
    const wbcd::tools::SolveReport report = Run(solver, problem);
    const std::string text =
        json ? wbcd::tools::FormatSolveJson(report) : wbcd::tools::FormatSolveText(report);
    std::fputs(text.c_str(), stdout);
    return report.result.status == wbc::qp::QpStatus::kOptimal ? 0 : kExitNotOptimal;
  }
  {
    const wbc::qp::QpProblem problem = wbc::qp::ReadQpFile(file);
    const wbcd::tools::SolveReport a = Run("active-set", problem);
    const wbcd::tools::SolveReport b = Run("ipopt", problem);
    std::fputs(wbcd::tools::FormatCompareText(a, b).c_str(), stdout);
    // Agreement is two solutions with the same objective. Two failures are not: a shared
    // invalid_input or infeasible verdict compares no solution, so the comparison did not run.
    const bool a_solved = a.result.status == wbc::qp::QpStatus::kOptimal;
    const bool b_solved = b.result.status == wbc::qp::QpStatus::kOptimal;
    if (!a_solved && !b_solved) {
      std::printf("agreement: no (neither solver solved the problem)\n");
      std::fflush(stdout);
      std::fprintf(
          stderr, "wbcd-qp: %s: neither solver solved the problem (active-set: %s, ipopt: %s)\n",
          file.c_str(), wbc::qp::ToString(a.result.status), wbc::qp::ToString(b.result.status));
      return 1;
    }
    const bool agree =
        a_solved && b_solved && wbcd::tools::RelativeObjectiveGap(a, b) <= kAgreementTol;
    std::printf("agreement: %s\n", agree ? "yes" : "no");
    return agree ? 0 : kExitNotOptimal;
  }
}

}  // namespace

int main(int argc, char** argv) {
  return wbcd::cli::Main("wbcd-qp", [&] { return Main(argc, argv); });
}
