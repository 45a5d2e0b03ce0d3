// libFuzzer target for the QP instance parser (wbc/qp/qp_file.cc). Any input must either parse
// or throw wbc::ConfigError; small problems that parse are also solved, to fuzz the solver's
// input checks (a solve must return a status, never crash). Built and run by scripts/fuzz-qp.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "wbc/errors.h"
#include "wbc/qp/active_set_solver.h"
#include "wbc/qp/qp_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  wbc::qp::QpProblem problem;
  try {
    problem = wbc::qp::ParseQpText(text, "fuzz");
  } catch (const wbc::ConfigError&) {
    return 0;
  }
  // A parsed problem formats and parses back to the same sizes.
  const wbc::qp::QpProblem again = wbc::qp::ParseQpText(wbc::qp::FormatQpText(problem), "again");
  if (!(again.dims() == problem.dims())) __builtin_trap();
  if (problem.dims().num_vars <= 64 && problem.dims().num_ineq <= 256 &&
      problem.dims().num_eq <= 64) {
    wbc::qp::ActiveSetSolver solver(problem.dims());
    wbc::qp::QpResult result(problem.dims());
    solver.Solve(problem, &result);
  }
  return 0;
}
