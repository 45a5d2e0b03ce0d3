#include "sim_backend/plant.h"

#include <cmath>

#include "wbc/errors.h"

namespace wbcd::sim {

namespace {

[[noreturn]] void Fail(const std::string& what, const char* name, const char* expected) {
  throw wbc::ConfigError("sim world: " + what + "." + name + " must be " + expected);
}

void CheckFinite(const Eigen::Vector3d& v, const std::string& what, const char* name) {
  if (!v.allFinite()) Fail(what, name, "finite");
}

}  // namespace

void Validate(const PlantMismatch& p) {
  if (!(p.payload_mass_kg >= 0.0) || !std::isfinite(p.payload_mass_kg)) {
    Fail("plant", "payload_mass_kg", ">= 0 and finite");
  }
  CheckFinite(p.payload_offset_E_m, "plant", "payload_offset_E_m");
  if (!(p.base_mass_scale > 0.0) || !std::isfinite(p.base_mass_scale)) {
    Fail("plant", "base_mass_scale", "positive and finite");
  }
  CheckFinite(p.base_com_offset_B_m, "plant", "base_com_offset_B_m");
}

void Validate(const WrenchPulse& p, const std::string& what) {
  if (!(p.time_s >= 0.0) || !std::isfinite(p.time_s)) Fail(what, "time_s", ">= 0 and finite");
  if (!(p.duration_s > 0.0) || !std::isfinite(p.duration_s)) {
    Fail(what, "duration_s", "positive and finite");
  }
  CheckFinite(p.force_W_n, what, "force_W_n");
  CheckFinite(p.torque_W_nm, what, "torque_W_nm");
  CheckFinite(p.point_B_m, what, "point_B_m");
}

std::vector<wbc::SpatialInertia> PlantInertias(const wbc::Model& model, const PlantMismatch& p,
                                               const std::string& ee_frame) {
  std::vector<wbc::SpatialInertia> inertias;
  inertias.reserve(model.bodies().size());
  for (const wbc::Body& b : model.bodies()) inertias.push_back(b.inertia);
  const wbc::SpatialInertia& base = inertias[0];
  inertias[0] =
      wbc::SpatialInertia(p.base_mass_scale * base.mass(), base.com() + p.base_com_offset_B_m,
                          p.base_mass_scale * base.inertia_com());
  if (p.payload_mass_kg > 0.0) {
    const int frame = model.FindFrame(ee_frame);
    if (frame < 0) {
      throw wbc::ConfigError("sim world: plant.payload_mass_kg: no end-effector frame '" +
                             ee_frame + "' in " + model.source());
    }
    const wbc::Frame& f = model.frames()[static_cast<std::size_t>(frame)];
    // The payload's position in its body's frame: p_B = p_BF + R_BF p_E.
    const Eigen::Vector3d p_B = f.X_BF.translation() + f.X_BF.rotation() * p.payload_offset_E_m;
    const wbc::SpatialInertia point(p.payload_mass_kg, p_B, Eigen::Matrix3d::Zero());
    auto& carrier = inertias[static_cast<std::size_t>(f.body)];
    carrier = carrier.Combined(point);
  }
  return inertias;
}

}  // namespace wbcd::sim
