#pragma once
// A reference is one sample of the planner's trajectory, valid from the tick the daemon accepted
// it. Between the planner's periods (10 ms at 100 Hz, ten ticks) the RT loop would otherwise hold
// that sample: at 1 m/s the CoM reference would lag up to 1 cm in a sawtooth and the wheels'
// angle references up to 0.1 rad. So each tick uses the sample carried forward by its age, with
// the rates and accelerations the sample itself gives (docs/daemon.md, "Reference age").

#include "wbc/controller/controller_io.h"

namespace wbcd {

/// `ref` carried forward by `age_s` [s] (>= 0; the caller bounds it by the reference's
/// validity): positions by p + v t + a t^2 / 2 and velocities by v + a t (CoM, wheels, hand),
/// orientations by their angular velocity (R_WB by w_WB_W, R_WE by w_WE + dw_WE t / 2, world
/// axes), angular rates by their accelerations where the sample has them. The suspension and
/// the posture are positions without rates: kept. No allocation.
void ExtrapolateReference(double age_s, wbc::ControllerReference* ref) noexcept;

}  // namespace wbcd
