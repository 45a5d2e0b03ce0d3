#pragma once
// Estimator: the controller's state from one sensor reading, and the checks that decide whether
// that state can be used at all (docs/daemon.md, "Faults and what the robot does": invalid_state,
// joint_limit).
//
// The estimate is estimation/state_from_sensors.h's (the simulator's closed loop uses it too): base
// pose from the GPS-like position and the IMU, twist in base axes, joints from the encoders,
// predicted forward by the known measurement latency (estimation/state_prediction.h;
// controller.measurement_latency_s). The sim backend's sensors are ideal; a real one needs a
// filter here.

#include <cstdint>

#include <Eigen/Core>

#include "daemon/config/estimator_limits.h"
#include "daemon/safety_state_machine.h"
#include "hal/backend.h"
#include "wbc/controller/controller_io.h"
#include "wbc/model.h"

namespace wbcd {

class Estimator {
 public:
  /// \param measurement_latency_s the known latency the state is predicted forward by [s]
  Estimator(const wbc::Model& model, const EstimatorLimits& limits,
            double measurement_latency_s = 0.0);

  /// Fills `state` (sized by Controller::MakeState) from `sensors`. Returns Reason::kNone for a
  /// usable state, kInvalidState for NaN, infinity, a non-unit IMU quaternion or an absurd
  /// speed, kJointLimit for a joint beyond its position or velocity limit (with the margins).
  /// `joint` (optional) receives the index of the joint beyond its limit (model joint order), or
  /// -1.
  Reason Update(const hal::State& sensors, wbc::ControllerState* state,
                int* joint = nullptr) const noexcept;

 private:
  EstimatorLimits limits_;
  double latency_s_;
  Eigen::VectorXd q_lower_, q_upper_, qd_max_;  // na; infinite where unlimited
};

}  // namespace wbcd
