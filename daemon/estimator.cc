#include "daemon/estimator.h"

#include <cmath>

#include "estimation/state_from_sensors.h"
#include "estimation/state_prediction.h"

namespace wbcd {

Estimator::Estimator(const wbc::Model& model, const EstimatorLimits& limits,
                     double measurement_latency_s)
    : limits_(limits),
      latency_s_(measurement_latency_s),
      q_lower_(model.JointLowerLimits()),
      q_upper_(model.JointUpperLimits()),
      qd_max_(model.JointVelocityLimits()) {}

Reason Estimator::Update(const hal::State& sensors, wbc::ControllerState* state,
                         int* joint) const noexcept {
  if (joint != nullptr) *joint = -1;
  estimation::StateFromSensors(sensors, &state->q, &state->v);
  if (sensors.wheel_contact_known) state->wheel_in_contact = sensors.wheel_contact;
  if (!state->q.allFinite() || !state->v.allFinite()) return Reason::kInvalidState;
  if (std::abs(sensors.imu_orientation_WB.norm() - 1.0) > 1e-3) return Reason::kInvalidState;
  if (state->v.cwiseAbs().maxCoeff() > limits_.max_speed) return Reason::kInvalidState;
  const Eigen::Index na = sensors.joint_position.size();
  for (Eigen::Index i = 0; i < na; ++i) {
    const double q = sensors.joint_position(i);
    // Continuous joints (the wheels) have no position limit: lower >= upper or infinite.
    const bool limited =
        std::isfinite(q_lower_(i)) && std::isfinite(q_upper_(i)) && q_lower_(i) < q_upper_(i);
    if (limited && (q < q_lower_(i) - limits_.joint_limit_margin ||
                    q > q_upper_(i) + limits_.joint_limit_margin)) {
      if (joint != nullptr) *joint = static_cast<int>(i);
      return Reason::kJointLimit;
    }
    if (std::isfinite(qd_max_(i)) && qd_max_(i) > 0.0 &&
        std::abs(sensors.joint_velocity(i)) > limits_.velocity_limit_factor * qd_max_(i)) {
      if (joint != nullptr) *joint = static_cast<int>(i);
      return Reason::kJointLimit;
    }
  }
  // The checks are on the measurements; the controller gets the state of now.
  estimation::PredictState(latency_s_, state->v, &state->q);
  return Reason::kNone;
}

}  // namespace wbcd
