#include "tools/model/dynamics_command.h"

#include <fstream>
#include <iomanip>
#include <iostream>

#include "wbc/dynamics/tick_dynamics.h"
#include "wbc/errors.h"

namespace wbcd::tools {

namespace {

Eigen::VectorXd ReadArray(const nlohmann::json& doc, const std::string& path,
                          const std::string& key, int size) {
  if (!doc.contains(key)) throw wbc::ConfigError(path + ": missing key '" + key + "'");
  const nlohmann::json& a = doc.at(key);
  if (!a.is_array() || static_cast<int>(a.size()) != size) {
    throw wbc::ConfigError(path + ": '" + key + "' must be an array of " + std::to_string(size) +
                           " numbers");
  }
  Eigen::VectorXd out(size);
  for (int i = 0; i < size; ++i) {
    if (!a[static_cast<std::size_t>(i)].is_number()) {
      throw wbc::ConfigError(path + ": '" + key + "'[" + std::to_string(i) + "] is not a number");
    }
    out(i) = a[static_cast<std::size_t>(i)].get<double>();
  }
  return out;
}

nlohmann::json ToJson(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json ToJson(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

}  // namespace

void LoadDynamicsState(const std::string& path, const wbc::Model& model, Eigen::VectorXd* q,
                       Eigen::VectorXd* v) {
  std::ifstream in(path);
  if (!in) throw wbc::ConfigError(path + ": cannot open the state file");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw wbc::ConfigError(path + ": not valid JSON (" + e.what() + ")");
  }
  const int n = model.num_joints();
  const Eigen::VectorXd quat = ReadArray(doc, path, "base_quaternion_xyzw", 4);
  if (std::abs(quat.norm() - 1.0) > 1e-6) {
    throw wbc::ConfigError(path + ": 'base_quaternion_xyzw' is not a unit quaternion (norm " +
                           std::to_string(quat.norm()) + ")");
  }
  q->resize(model.nq());
  v->resize(model.nv());
  *q << ReadArray(doc, path, "base_position", 3), quat, ReadArray(doc, path, "joint_positions", n);
  *v << ReadArray(doc, path, "base_twist", 6), ReadArray(doc, path, "joint_velocities", n);
}

nlohmann::json DynamicsJson(const wbc::Model& model, const Eigen::VectorXd& q,
                            const Eigen::VectorXd& v) {
  const wbc::TickDynamicsConfig config;
  wbc::TickDynamics dyn(model, config);
  dyn.Update(q, v);
  nlohmann::json doc;
  doc["nq"] = model.nq();
  doc["nv"] = model.nv();
  doc["M"] = ToJson(dyn.M());
  doc["C_plus_G"] = ToJson(dyn.nle());
  doc["G"] = ToJson(dyn.gravity());
  nlohmann::json contacts = nlohmann::json::array();
  for (std::size_t c = 0; c < 4; ++c) {
    nlohmann::json entry;
    entry["wheel"] = config.wheel_bodies[c];
    entry["point_W"] = ToJson(Eigen::VectorXd(dyn.contact_points_W()[c]));
    entry["Jc"] = ToJson(Eigen::MatrixXd(dyn.Jc().middleRows<3>(3 * static_cast<Eigen::Index>(c))));
    contacts.push_back(entry);
  }
  doc["contacts"] = contacts;
  doc["wheel_radius_m"] = config.wheel_radius_m;
  doc["end_effector"]["frame"] = config.end_effector_frame;
  doc["end_effector"]["J_mixed"] = ToJson(Eigen::MatrixXd(dyn.J_ee()));
  doc["quadruped_com_W"] = ToJson(Eigen::VectorXd(dyn.quadruped().p_WG));
  doc["JG"] = ToJson(Eigen::MatrixXd(dyn.quadruped().J_G));
  doc["hG"] = ToJson(Eigen::VectorXd(dyn.quadruped().h_G));
  return doc;
}

int RunDynamicsCommand(const std::string& urdf, const std::string& state, bool json) {
  const wbc::Model model = wbc::Model::FromUrdfFile(urdf);
  Eigen::VectorXd q;
  Eigen::VectorXd v;
  LoadDynamicsState(state, model, &q, &v);
  const nlohmann::json doc = DynamicsJson(model, q, v);
  if (json) {
    std::cout << doc.dump(1) << "\n";
    return 0;
  }
  // Text form: one labelled block per quantity, the same numbers.
  std::cout << std::setprecision(6);
  for (const char* key : {"quadruped_com_W", "hG", "C_plus_G", "G"}) {
    std::cout << key << ": " << doc[key].dump() << "\n";
  }
  std::cout << "M (" << model.nv() << " x " << model.nv() << "):\n";
  for (const auto& row : doc["M"]) std::cout << "  " << row.dump() << "\n";
  for (const auto& c : doc["contacts"]) {
    std::cout << "Jc " << c["wheel"].get<std::string>() << " at " << c["point_W"].dump() << ":\n";
    for (const auto& row : c["Jc"]) std::cout << "  " << row.dump() << "\n";
  }
  std::cout << "J end effector (mixed):\n";
  for (const auto& row : doc["end_effector"]["J_mixed"]) std::cout << "  " << row.dump() << "\n";
  std::cout << "JG:\n";
  for (const auto& row : doc["JG"]) std::cout << "  " << row.dump() << "\n";
  return 0;
}

}  // namespace wbcd::tools
