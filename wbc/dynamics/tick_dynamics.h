#pragma once
// TickDynamics: everything one controller tick needs from the dynamics layer, computed in one
// allocation-free call: M and its Cholesky factor, Mquad, C+G, G, the four stacked wheel contact
// Jacobians Jc (eq. 6) and Jcd v, the end-effector Jacobian (mixed frame) and Jd v, and the
// quadruped centroidal quantities (CoM, IG, JG, hG, JGd v; eq. 3, 5).

#include <Eigen/Core>
#include <array>
#include <string>

#include "wbc/dynamics/centroidal.h"
#include "wbc/dynamics/workspace.h"
#include "wbc/model.h"

namespace wbc {

struct TickDynamicsConfig {
  std::array<std::string, 4> wheel_bodies{"lf_wheel", "rf_wheel", "lh_wheel", "rh_wheel"};
  double wheel_radius_m = 0.1;  ///< config/wbcd.yaml robot.wheel_radius_m
  std::string end_effector_frame = "arm_ee";
};

class TickDynamics {
 public:
  /// Throws ConfigError if a wheel body or the end-effector frame is not in the model.
  TickDynamics(const Model& model, const TickDynamicsConfig& config);

  /// Computes everything for q (dim nq), v (dim nv). Returns false if M is not positive
  /// definite (the factor is then unusable).
  bool Update(const Eigen::Ref<const Eigen::VectorXd>& q,
              const Eigen::Ref<const Eigen::VectorXd>& v) noexcept;

  const Workspace& workspace() const { return ws_; }
  const Eigen::MatrixXd& M() const { return ws_.M; }
  const Eigen::MatrixXd& M_quad() const { return ws_.M_quad; }
  const Eigen::LLT<Eigen::MatrixXd>& M_llt() const { return ws_.M_llt; }
  const Eigen::VectorXd& nle() const { return ws_.nle; }    ///< C + G
  const Eigen::VectorXd& gravity() const { return ws_.g; }  ///< G
  /// Rows 3c..3c+2: contact c in config order, world coordinates (12 x nv).
  const Eigen::MatrixXd& Jc() const { return Jc_; }
  const Eigen::VectorXd& Jc_dot_v() const { return Jc_dot_v_; }  ///< 12
  const std::array<Eigen::Vector3d, 4>& contact_points_W() const { return p_WC_; }
  const Matrix6Xd& J_ee() const { return J_ee_; }  ///< mixed frame, 6 x nv
  const Vector6d& J_ee_dot_v() const { return J_ee_dot_v_; }
  const RigidTransform& X_W_ee() const { return X_W_ee_; }
  const Centroidal& quadruped() const { return quadruped_; }

 private:
  const Model& model_;
  TickDynamicsConfig config_;
  std::array<int, 4> wheels_{};
  int ee_frame_ = -1;
  Workspace ws_;
  Eigen::MatrixXd Jc_;
  Eigen::VectorXd Jc_dot_v_;
  std::array<Eigen::Vector3d, 4> p_WC_{};
  Eigen::Matrix3Xd Jc_block_;
  Matrix6Xd J_ee_;
  Vector6d J_ee_dot_v_ = Vector6d::Zero();
  RigidTransform X_W_ee_;
  Centroidal quadruped_;
};

}  // namespace wbc
