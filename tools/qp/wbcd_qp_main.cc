// wbcd-qp: solve or compare QP instance files (docs/qp.md).
//
//   wbcd-qp solve FILE [--solver active-set|ipopt] [--json]
//   wbcd-qp compare FILE
//
// Exit status: 0 solved to optimality (compare: both optimal and objectives within 1e-6
// relative: agreement); 2 the solver did not reach kOptimal (compare: one solved and the other
// did not, or the objectives differ); 1 bad command line or bad file, or (compare) neither solver
// reached kOptimal, with a one-line message on stderr.
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "tools/qp/qp_report.h"
#include "wbc/errors.h"
#include "wbc/qp/active_set_solver.h"
#include "wbc/qp/ipopt_solver.h"
#include "wbc/qp/qp_file.h"

namespace {

constexpr const char* kUsage =
    "usage: wbcd-qp solve FILE [--solver active-set|ipopt] [--json] | wbcd-qp compare FILE";
constexpr double kAgreementTol = 1e-6;

std::unique_ptr<wbc::qp::QpSolver> MakeSolver(const std::string& name,
                                              const wbc::qp::QpDimensions& dims) {
  if (name == "active-set") return std::make_unique<wbc::qp::ActiveSetSolver>(dims);
  if (name == "ipopt") return std::make_unique<wbc::qp::IpoptSolver>(dims);
  throw wbc::ConfigError("--solver: unknown solver '" + name + "' (expected active-set or ipopt)");
}

wbcd::tools::SolveReport Run(const std::string& solver_name, const wbc::qp::QpProblem& problem) {
  const wbc::qp::QpDimensions dims = problem.dims();
  std::unique_ptr<wbc::qp::QpSolver> solver = MakeSolver(solver_name, dims);
  wbcd::tools::SolveReport report{solver_name, wbc::qp::QpResult(dims), {}};
  solver->Solve(problem, &report.result);
  report.kkt = wbc::qp::ComputeKktResiduals(problem, report.result);
  return report;
}

int Main(const std::vector<std::string>& args) {
  if (args.size() < 2) throw wbc::ConfigError(kUsage);
  const std::string& command = args[0];
  const std::string& file = args[1];
  if (command == "solve") {
    std::string solver = "active-set";
    bool json = false;
    for (std::size_t i = 2; i < args.size(); ++i) {
      if (args[i] == "--json") {
        json = true;
      } else if (args[i] == "--solver" && i + 1 < args.size()) {
        solver = args[++i];
      } else {
        throw wbc::ConfigError("unknown or incomplete option '" + args[i] + "'; " + kUsage);
      }
    }
    MakeSolver(solver, wbc::qp::QpDimensions{});  // Rejects a bad name before reading the file.
    const wbc::qp::QpProblem problem = wbc::qp::ReadQpFile(file);
    const wbcd::tools::SolveReport report = Run(solver, problem);
    const std::string text =
        json ? wbcd::tools::FormatSolveJson(report) : wbcd::tools::FormatSolveText(report);
    std::fputs(text.c_str(), stdout);
    return report.result.status == wbc::qp::QpStatus::kOptimal ? 0 : 2;
  }
  if (command == "compare") {
    if (args.size() != 2) throw wbc::ConfigError(kUsage);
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
    return agree ? 0 : 2;
  }
  throw wbc::ConfigError("unknown command '" + command + "'; " + kUsage);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Main(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const wbc::ConfigError& e) {
    std::fprintf(stderr, "wbcd-qp: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wbcd-qp: error: %s\n", e.what());
  }
  return 1;
}
