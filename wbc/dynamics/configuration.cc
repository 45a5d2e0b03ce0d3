#include "wbc/dynamics/configuration.h"

#include <Eigen/Geometry>
#include <cmath>

#include "wbc/spatial/spatial_inertia.h"

namespace wbc {

namespace {

// V(w) = I + (1 - cos t)/t^2 S + (t - sin t)/t^3 S^2, t = |w| (the SE(3) exponential's
// translation factor), with Taylor series near t = 0.
Eigen::Matrix3d LeftJacobianSO3(const Eigen::Vector3d& w) {
  const double t2 = w.squaredNorm();
  const double t = std::sqrt(t2);
  double a = 0.0;
  double b = 0.0;
  if (t < 1e-4) {
    a = 0.5 - t2 / 24.0;
    b = 1.0 / 6.0 - t2 / 120.0;
  } else {
    a = (1.0 - std::cos(t)) / t2;
    b = (t - std::sin(t)) / (t2 * t);
  }
  const Eigen::Matrix3d S = Skew(w);
  return Eigen::Matrix3d::Identity() + a * S + b * S * S;
}

// Inverse of V(w): I - S/2 + (1/t^2) (1 - t sin t / (2 (1 - cos t))) S^2.
Eigen::Matrix3d LeftJacobianSO3Inverse(const Eigen::Vector3d& w) {
  const double t2 = w.squaredNorm();
  const double t = std::sqrt(t2);
  double c = 0.0;
  if (t < 1e-4) {
    c = 1.0 / 12.0 + t2 / 720.0;
  } else {
    c = (1.0 - t * std::sin(t) / (2.0 * (1.0 - std::cos(t)))) / t2;
  }
  const Eigen::Matrix3d S = Skew(w);
  return Eigen::Matrix3d::Identity() - 0.5 * S + c * S * S;
}

Eigen::Quaterniond ExpSO3(const Eigen::Vector3d& w) {
  const double t = w.norm();
  if (t < 1e-12) return Eigen::Quaterniond(1.0, 0.5 * w.x(), 0.5 * w.y(), 0.5 * w.z()).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(t, w / t));
}

Eigen::Vector3d LogSO3(Eigen::Quaterniond q) {
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  const double angle = 2.0 * std::atan2(s, q.w());
  if (s < 1e-12) return 2.0 * q.vec() / q.w();
  return angle * q.vec() / s;
}

Eigen::Quaterniond QuaternionOf(const Eigen::Ref<const Eigen::VectorXd>& q) {
  return Eigen::Quaterniond(q(6), q(3), q(4), q(5)).normalized();
}

}  // namespace

void Integrate(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
               const Eigen::Ref<const Eigen::VectorXd>& v, double dt,
               Eigen::Ref<Eigen::VectorXd> q_out) noexcept {
  const Eigen::Quaterniond quat = QuaternionOf(q);
  const Eigen::Vector3d w = v.head<3>() * dt;
  const Eigen::Vector3d u = v.segment<3>(3) * dt;
  const Eigen::Vector3d p_new = q.head<3>() + quat * (LeftJacobianSO3(w) * u);
  const Eigen::Quaterniond quat_new = (quat * ExpSO3(w)).normalized();
  const int n = model.num_joints();
  q_out.tail(n) = q.tail(n) + v.tail(n) * dt;
  q_out.head<3>() = p_new;
  q_out(3) = quat_new.x();
  q_out(4) = quat_new.y();
  q_out(5) = quat_new.z();
  q_out(6) = quat_new.w();
}

void Difference(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q1,
                const Eigen::Ref<const Eigen::VectorXd>& q2,
                Eigen::Ref<Eigen::VectorXd> v_out) noexcept {
  const Eigen::Quaterniond quat1 = QuaternionOf(q1);
  const Eigen::Quaterniond quat2 = QuaternionOf(q2);
  const Eigen::Vector3d w = LogSO3(quat1.conjugate() * quat2);
  const Eigen::Vector3d p_rel = quat1.conjugate() * (q2.head<3>() - q1.head<3>());
  v_out.head<3>() = w;
  v_out.segment<3>(3) = LeftJacobianSO3Inverse(w) * p_rel;
  const int n = model.num_joints();
  v_out.tail(n) = q2.tail(n) - q1.tail(n);
}

}  // namespace wbc
