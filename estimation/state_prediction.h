#pragma once
// The state a known measurement latency hides: a measurement of T seconds ago carried forward to
// now, so that the controller acts on where the robot is and not where it was (docs/controller.md,
// "Margins"). The daemon's estimator (daemon/estimator.h) and wbcd-sim's closed loop
// (scenario/closed_loop.h) both predict with it, by controller.measurement_latency_s.
//
// With the velocities held over T (first order): joint positions q_j += qd_j T, the base position
// p_WB += R_WB v_B T (v_B the base's linear velocity in base axes), the orientation
// R_WB <- R_WB Exp(w_B T) (w_B the base's angular velocity in base axes; exact for a constant
// rate). The velocities are left as measured: the accelerations that would carry them forward
// are the controller's own output of the last T, not known here, and at T <= 5 ms the rates'
// change is an order below the positions' (docs/controller.md, "Margins", has the measurement).

#include <Eigen/Core>

namespace wbcd::estimation {

/// Carries q (nq: [p_WB; quaternion x y z w; joints]) forward by `latency_s` [s] with v (nv:
/// [w_B; v_B; joint rates]). latency_s <= 0 leaves q unchanged (bit for bit). noexcept,
/// allocation-free.
void PredictState(double latency_s, const Eigen::VectorXd& v, Eigen::VectorXd* q) noexcept;

}  // namespace wbcd::estimation
