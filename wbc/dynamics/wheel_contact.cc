#include "wbc/dynamics/wheel_contact.h"

#include "wbc/dynamics/jacobians.h"

namespace wbc {

namespace {

struct ContactGeometry {
  Eigen::Vector3d a_W;  // spin axis in world
  Eigen::Vector3d w;    // n - (n.a) a
  double w_norm;
  Eigen::Vector3d s;    // unit direction from the centre towards the ground, negated
  Eigen::Vector3d d_W;  // P - C in world
};

ContactGeometry Geometry(const Model& model, const Workspace& ws, int wheel_body, double radius,
                         const Eigen::Vector3d& n_W) {
  ContactGeometry g;
  const auto k = static_cast<std::size_t>(wheel_body);
  g.a_W = ws.X_WB[k].rotation() * model.bodies()[k].axis_B;
  g.w = n_W - n_W.dot(g.a_W) * g.a_W;
  g.w_norm = g.w.norm();
  g.s = g.w / g.w_norm;
  g.d_W = -radius * g.s;
  return g;
}

}  // namespace

Eigen::Vector3d WheelContactPoint(const Model& model, const Workspace& ws, int wheel_body,
                                  double radius, const Eigen::Vector3d& n_W) noexcept {
  return ws.X_WB[static_cast<std::size_t>(wheel_body)].translation() +
         Geometry(model, ws, wheel_body, radius, n_W).d_W;
}

void WheelContactJacobian(const Model& model, const Workspace& ws, int wheel_body, double radius,
                          Eigen::Ref<Eigen::Matrix<double, 3, Eigen::Dynamic>> Jc,
                          const Eigen::Vector3d& n_W) noexcept {
  const ContactGeometry g = Geometry(model, ws, wheel_body, radius, n_W);
  const auto k = static_cast<std::size_t>(wheel_body);
  const Eigen::Vector3d p_BP = ws.X_WB[k].rotation().transpose() * g.d_W;
  PointJacobian(model, ws, wheel_body, p_BP, Jc);
}

Eigen::Vector3d WheelContactJdotV(const Model& model, const Workspace& ws, int wheel_body,
                                  double radius, const Eigen::Vector3d& n_W) noexcept {
  const ContactGeometry g = Geometry(model, ws, wheel_body, radius, n_W);
  const auto k = static_cast<std::size_t>(wheel_body);
  const Eigen::Matrix3d& R = ws.X_WB[k].rotation();
  const Eigen::Vector3d w_W = R * ws.V[k].head<3>();
  // Centre acceleration and angular acceleration at vd = 0.
  const Eigen::Vector3d a_C = PointJdotV(model, ws, wheel_body, Eigen::Vector3d::Zero());
  const Eigen::Vector3d wd_W = R * ws.A_bias[k].head<3>();
  // ds/dt from da/dt = w x a.
  const Eigen::Vector3d a_dot = w_W.cross(g.a_W);
  const double na = n_W.dot(g.a_W);
  const Eigen::Vector3d w_dot = -n_W.dot(a_dot) * g.a_W - na * a_dot;
  const Eigen::Vector3d s_dot = (w_dot - g.s * g.s.dot(w_dot)) / g.w_norm;
  const Eigen::Vector3d d_dot = -radius * s_dot;
  return a_C + wd_W.cross(g.d_W) + w_W.cross(d_dot);
}

}  // namespace wbc
