#pragma once
// The controller's state from one sensor reading, as every consumer of hal::State builds it: the
// daemon's estimator (daemon/estimator.h, which adds the checks) and the simulator's closed loop
// (scenario/closed_loop.h, ideal estimation). One description of the conversion
// (docs/architecture.md, "Layers": the estimation layer, below the daemon and the simulator).

#include <Eigen/Core>

#include "hal/backend.h"

namespace wbcd::estimation {

/// q (nq) and v (nv) in wbc conventions (wbc/model.h) from the sensors: the base position from
/// the base-position sensor (W) and the orientation from the IMU (quaternion x y z w, W from B),
/// the base twist in base axes B (angular from the IMU, linear rotated from W), the joints in the
/// model's order [m, rad, m/s, rad/s]. Allocation-free for sized q and v. With real sensors a
/// filter belongs before this (docs/daemon.md, "Faults and what the robot does").
void StateFromSensors(const hal::State& sensors, Eigen::VectorXd* q, Eigen::VectorXd* v) noexcept;

}  // namespace wbcd::estimation
