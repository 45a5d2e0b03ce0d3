#include "sim_backend/terrain.h"

#include <cmath>

#include "wbc/errors.h"

namespace wbcd::sim {

namespace {

[[noreturn]] void Fail(const std::string& what, const char* name, const char* expected) {
  throw wbc::ConfigError("sim world: " + what + "." + name + " must be " + expected);
}

void CheckFinite(double value, const std::string& what, const char* name) {
  if (!std::isfinite(value)) Fail(what, name, "finite");
}

void CheckPositive(double value, const std::string& what, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value)) Fail(what, name, "positive and finite");
}

void Validate(const LateralExtent& p, const std::string& what) {
  CheckFinite(p.y_center_m, what, "y_center_m");
  CheckPositive(p.half_width_m, what, "half_width_m");
}

}  // namespace

bool LateralExtent::Contains(double y_m) const {
  return std::abs(y_m - y_center_m) <= half_width_m;
}

double SlopeParams::top_height_m() const { return length_m * std::tan(angle_rad); }

void Validate(const SlopeParams& p, const std::string& what) {
  CheckFinite(p.x_start_m, what, "x_start_m");
  if (!(p.angle_rad > 0.0 && p.angle_rad <= 0.5)) Fail(what, "angle_rad", "in (0, 0.5]");
  CheckPositive(p.length_m, what, "length_m");
  if (!(p.plateau_length_m >= 0.0) || !std::isfinite(p.plateau_length_m)) {
    Fail(what, "plateau_length_m", ">= 0 and finite");
  }
  Validate(p.lateral, what);
}

void Validate(const StepParams& p, const std::string& what) {
  CheckFinite(p.x_m, what, "x_m");
  CheckPositive(p.height_m, what, "height_m");
  CheckPositive(p.length_m, what, "length_m");
  Validate(p.lateral, what);
}

void Validate(const FrictionPatchParams& p, const std::string& what) {
  CheckFinite(p.x_start_m, what, "x_start_m");
  CheckFinite(p.x_end_m, what, "x_end_m");
  if (!(p.x_end_m > p.x_start_m)) Fail(what, "x_end_m", "> x_start_m");
  if (!(p.friction >= 0.0) || !std::isfinite(p.friction)) Fail(what, "friction", ">= 0 and finite");
  Validate(p.lateral, what);
}

}  // namespace wbcd::sim
