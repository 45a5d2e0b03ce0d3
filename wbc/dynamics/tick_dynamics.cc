#include "wbc/dynamics/tick_dynamics.h"

#include "wbc/dynamics/crba.h"
#include "wbc/dynamics/jacobians.h"
#include "wbc/dynamics/kinematics.h"
#include "wbc/dynamics/rnea.h"
#include "wbc/dynamics/wheel_contact.h"
#include "wbc/errors.h"

namespace wbc {

TickDynamics::TickDynamics(const Model& model, const TickDynamicsConfig& config)
    : model_(model),
      config_(config),
      ws_(model),
      Jc_(Eigen::MatrixXd::Zero(12, model.nv())),
      Jc_dot_v_(Eigen::VectorXd::Zero(12)),
      Jc_block_(Eigen::Matrix3Xd::Zero(3, model.nv())),
      J_ee_(Matrix6Xd::Zero(6, model.nv())),
      quadruped_(model) {
  for (std::size_t c = 0; c < 4; ++c) {
    wheels_[c] = model.FindBody(config.wheel_bodies[c]);
    if (wheels_[c] < 0) {
      throw ConfigError(model.source() + ": wheel body '" + config.wheel_bodies[c] +
                        "' is not in the model");
    }
  }
  ee_frame_ = model.FindFrame(config.end_effector_frame);
  if (ee_frame_ < 0) {
    throw ConfigError(model.source() + ": end-effector frame '" + config.end_effector_frame +
                      "' is not in the model");
  }
}

bool TickDynamics::Update(const Eigen::Ref<const Eigen::VectorXd>& q,
                          const Eigen::Ref<const Eigen::VectorXd>& v) noexcept {
  ForwardKinematics(model_, q, v, &ws_);
  CrbaAtPlacements(model_, &ws_);
  const bool ok = FactorizeMassMatrix(&ws_);
  NonlinearEffectsAtKinematics(model_, &ws_);
  GravityAtPlacements(model_, &ws_);
  for (std::size_t c = 0; c < 4; ++c) {
    WheelContactJacobian(model_, ws_, wheels_[c], config_.wheel_radius_m, Jc_block_);
    Jc_.middleRows<3>(3 * static_cast<Eigen::Index>(c)) = Jc_block_;
    Jc_dot_v_.segment<3>(3 * static_cast<Eigen::Index>(c)) =
        WheelContactJdotV(model_, ws_, wheels_[c], config_.wheel_radius_m);
    p_WC_[c] = WheelContactPoint(model_, ws_, wheels_[c], config_.wheel_radius_m);
  }
  const Frame& ee = model_.frames()[static_cast<std::size_t>(ee_frame_)];
  FrameJacobian(model_, ws_, ee.body, ee.X_BF, JacobianFrame::kMixed, J_ee_);
  J_ee_dot_v_ = FrameJdotV(model_, ws_, ee.body, ee.X_BF, JacobianFrame::kMixed);
  X_W_ee_ = FramePose(model_, ws_, ee_frame_);
  ComputeCentroidal(model_, ws_, BodySubset::kQuadruped, &quadruped_);
  return ok;
}

}  // namespace wbc
