#include "tools/model/model_info.h"

#include <cmath>
#include <iomanip>

namespace wbcd::tools {
namespace {

// JSON has no infinity: unbounded limits are written as null.
nlohmann::json Number(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

const char* GroupName(wbc::BodyGroup group) {
  return group == wbc::BodyGroup::kQuadruped ? "quadruped" : "arm";
}

}  // namespace

nlohmann::json ModelInfoJson(const wbc::Model& model, const wbc::StandingPosture* standing) {
  nlohmann::json doc;
  doc["name"] = model.name();
  doc["source"] = model.source();
  doc["bodies"] = model.num_bodies();
  doc["dof"] = model.nv();
  doc["nq"] = model.nq();
  doc["nv"] = model.nv();
  doc["actuated_joints"] = model.num_joints();
  doc["mass_kg"] = model.total_mass();
  doc["quadruped_mass_kg"] = model.quadruped_mass();
  doc["arm_mass_kg"] = model.total_mass() - model.quadruped_mass();
  nlohmann::json bodies = nlohmann::json::array();
  nlohmann::json joints = nlohmann::json::array();
  for (int i = 0; i < model.num_bodies(); ++i) {
    const wbc::Body& b = model.body(i);
    bodies.push_back({{"index", i},
                      {"name", b.name},
                      {"parent", b.parent},
                      {"group", GroupName(b.group)},
                      {"mass_kg", b.inertia.mass()}});
    if (i == 0) continue;
    joints.push_back({{"name", b.joint_name},
                      {"type", wbc::ToString(b.joint_type)},
                      {"axis", {b.axis_B.x(), b.axis_B.y(), b.axis_B.z()}},
                      {"v_index", b.v_index},
                      {"q_index", b.q_index},
                      {"lower", Number(b.limits.lower)},
                      {"upper", Number(b.limits.upper)},
                      {"velocity", Number(b.limits.velocity)},
                      {"effort", Number(b.limits.effort)}});
  }
  doc["body_list"] = bodies;
  doc["joints"] = joints;
  nlohmann::json frames = nlohmann::json::array();
  for (const wbc::Frame& f : model.frames()) {
    frames.push_back({{"name", f.name}, {"body", model.body(f.body).name}});
  }
  doc["frames"] = frames;
  if (standing != nullptr) {
    doc["nominal_posture"] = {{"quadruped_com_in_base_m",
                               {standing->com_B.x(), standing->com_B.y(), standing->com_B.z()}},
                              {"base_height_m", standing->base_height_m},
                              {"quadruped_com_height_m", standing->com_height_m}};
  }
  return doc;
}

void PrintModelInfo(const wbc::Model& model, const wbc::StandingPosture* standing,
                    std::ostream& out) {
  out << "model " << model.name() << " (" << model.source() << ")\n"
      << "  bodies " << model.num_bodies() << ", DOF " << model.nv() << " (nq " << model.nq()
      << "), actuated joints " << model.num_joints() << "\n"
      << std::fixed << std::setprecision(3) << "  mass " << model.total_mass() << " kg, quadruped "
      << model.quadruped_mass() << " kg, arm " << model.total_mass() - model.quadruped_mass()
      << " kg\n";
  out << "  joints (velocity order):\n";
  out << "    " << std::left << std::setw(4) << "v" << std::setw(14) << "name" << std::setw(12)
      << "type" << std::setw(12) << "axis" << std::setw(18) << "position [rad]" << std::setw(12)
      << "vel [rad/s]"
      << "effort [N m]\n";
  for (int i = 1; i < model.num_bodies(); ++i) {
    const wbc::Body& b = model.body(i);
    std::ostringstream axis;
    axis << std::setprecision(0) << std::fixed << b.axis_B.x() << " " << b.axis_B.y() << " "
         << b.axis_B.z();
    std::ostringstream range;
    if (std::isfinite(b.limits.lower)) {
      range << std::setprecision(2) << std::fixed << "[" << b.limits.lower << ", " << b.limits.upper
            << "]";
    } else {
      range << "continuous";
    }
    out << "    " << std::setw(4) << b.v_index << std::setw(14) << b.joint_name << std::setw(12)
        << wbc::ToString(b.joint_type) << std::setw(12) << axis.str() << std::setw(18)
        << range.str() << std::setw(12) << std::setprecision(1) << b.limits.velocity
        << b.limits.effort << "\n";
  }
  out << std::right;
  for (const wbc::Frame& f : model.frames()) {
    out << "  frame " << f.name << " on body " << model.body(f.body).name << "\n";
  }
  if (standing != nullptr) {
    out << std::setprecision(4) << "  nominal posture, wheels on flat ground: base at "
        << standing->base_height_m << " m, quadruped CoM at " << standing->com_height_m
        << " m (in the base frame: " << standing->com_B.x() << ", " << standing->com_B.y() << ", "
        << standing->com_B.z() << " m)\n";
  }
}

}  // namespace wbcd::tools
