#include "tools/qp/qp_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace wbcd::tools {
namespace {

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

std::string JsonNumber(double v) { return std::isfinite(v) ? Number(v) : "null"; }

std::string Short(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3e", v);
  return buffer;
}

double MaxAbsDiff(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() > 0 && a.size() == b.size() ? (a - b).cwiseAbs().maxCoeff() : 0.0;
}

int ActiveSetDifferences(const wbc::qp::ActiveSet& a, const wbc::qp::ActiveSet& b) {
  int count = 0;
  for (std::size_t i = 0; i < a.rows.size() && i < b.rows.size(); ++i)
    count += a.rows[i] != b.rows[i];
  for (std::size_t j = 0; j < a.bounds.size() && j < b.bounds.size(); ++j) {
    count += a.bounds[j] != b.bounds[j];
  }
  return count;
}

}  // namespace

std::string FormatSolveText(const SolveReport& r) {
  std::string out;
  out += "solver: " + r.solver + "\n";
  out += std::string("status: ") + wbc::qp::ToString(r.result.status) + "\n";
  if (r.result.status == wbc::qp::QpStatus::kInvalidInput) {
    out += std::string("input_error: ") + wbc::qp::ToString(r.result.input_error) + "\n";
  }
  out += "objective: " + Number(r.result.objective) + "\n";
  out += "iterations: " + std::to_string(r.result.iterations) + "\n";
  out += "time_s: " + Short(r.result.solve_time_s) + "\n";
  out += "kkt_stationarity: " + Short(r.kkt.stationarity) + "\n";
  out += "kkt_primal_feasibility: " + Short(r.kkt.primal_feasibility) + "\n";
  out += "kkt_complementarity: " + Short(r.kkt.complementarity) + "\n";
  out += "active_constraints: " + std::to_string(r.result.active.size()) + "\n";
  out += "x:";
  for (Eigen::Index i = 0; i < r.result.x.size(); ++i) out += " " + Number(r.result.x(i));
  out += "\n";
  return out;
}

std::string FormatSolveJson(const SolveReport& r) {
  std::string out = "{";
  out += "\"solver\": \"" + r.solver + "\", ";
  out += std::string("\"status\": \"") + wbc::qp::ToString(r.result.status) + "\", ";
  out += std::string("\"input_error\": \"") + wbc::qp::ToString(r.result.input_error) + "\", ";
  out += "\"objective\": " + JsonNumber(r.result.objective) + ", ";
  out += "\"iterations\": " + std::to_string(r.result.iterations) + ", ";
  out += "\"time_s\": " + JsonNumber(r.result.solve_time_s) + ", ";
  out += "\"kkt\": {\"stationarity\": " + JsonNumber(r.kkt.stationarity) +
         ", \"primal_feasibility\": " + JsonNumber(r.kkt.primal_feasibility) +
         ", \"complementarity\": " + JsonNumber(r.kkt.complementarity) + "}, ";
  out += "\"active_constraints\": " + std::to_string(r.result.active.size()) + ", ";
  out += "\"x\": [";
  for (Eigen::Index i = 0; i < r.result.x.size(); ++i) {
    if (i > 0) out += ", ";
    out += JsonNumber(r.result.x(i));
  }
  out += "]}\n";
  return out;
}

double RelativeObjectiveGap(const SolveReport& a, const SolveReport& b) {
  return std::abs(a.result.objective - b.result.objective) /
         std::max(1.0, std::abs(b.result.objective));
}

std::string FormatCompareText(const SolveReport& a, const SolveReport& b) {
  std::string out;
  for (const SolveReport* r : {&a, &b}) {
    out += r->solver + ": status " + wbc::qp::ToString(r->result.status) + ", objective " +
           Number(r->result.objective) + ", iterations " + std::to_string(r->result.iterations) +
           ", time_s " + Short(r->result.solve_time_s) + ", kkt_max " + Short(r->kkt.max()) + "\n";
  }
  out += "objective_difference: " + Short(std::abs(a.result.objective - b.result.objective)) +
         " (relative " + Short(RelativeObjectiveGap(a, b)) + ")\n";
  out += "x_max_difference: " + Short(MaxAbsDiff(a.result.x, b.result.x)) + "\n";
  out += "y_eq_max_difference: " + Short(MaxAbsDiff(a.result.y_eq, b.result.y_eq)) + "\n";
  out += "z_ineq_max_difference: " + Short(MaxAbsDiff(a.result.z_ineq, b.result.z_ineq)) + "\n";
  out +=
      "z_bounds_max_difference: " + Short(MaxAbsDiff(a.result.z_bounds, b.result.z_bounds)) + "\n";
  out += "active_set_differences: " +
         std::to_string(ActiveSetDifferences(a.result.active, b.result.active)) + "\n";
  if (a.result.solve_time_s > 0.0) {
    out += "time_ratio: " + Short(b.result.solve_time_s / a.result.solve_time_s) + " (" + b.solver +
           " / " + a.solver + ")\n";
  }
  return out;
}

}  // namespace wbcd::tools
