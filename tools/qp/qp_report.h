#pragma once
// Text and JSON reports of wbcd-qp: one solve, or the comparison of two solves.

#include <string>

#include "wbc/qp/kkt.h"
#include "wbc/qp/qp_problem.h"

namespace wbcd::tools {

/// One solve as shown by `wbcd-qp solve`.
struct SolveReport {
  std::string solver;         ///< "active-set" or "ipopt".
  wbc::qp::QpResult result;   ///< The solver's output.
  wbc::qp::KktResiduals kkt;  ///< Residuals at result.
};

/// Human-readable report: one "key: value" per line, the solution last.
std::string FormatSolveText(const SolveReport& report);

/// One JSON object (non-finite numbers are null).
std::string FormatSolveJson(const SolveReport& report);

/// `wbcd-qp compare`: both solves and their differences (objective, x, multipliers, active set).
std::string FormatCompareText(const SolveReport& a, const SolveReport& b);

/// Relative objective difference |fa - fb| / max(1, |fb|).
double RelativeObjectiveGap(const SolveReport& a, const SolveReport& b);

}  // namespace wbcd::tools
