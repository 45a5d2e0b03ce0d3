#pragma once
// A reference is one sample of the planner's trajectory, valid from the tick it was accepted (the
// daemon) or sampled (wbcd-sim with a planner period, scenario/closed_loop.h). Between the
// planner's periods (10 ms at 100 Hz, ten ticks) the loop would otherwise hold that sample: at
// 1 m/s the CoM reference would lag up to 1 cm in a sawtooth and the wheels' angle references up
// to 0.1 rad. So each tick uses the sample carried forward by its age, with
// the rates and accelerations the sample itself gives (docs/daemon.md, "Reference age"). In the
// controller layer so that the daemon and the simulator's closed loop share it (both sit above).

#include "wbc/controller/controller_io.h"

namespace wbc {

/// `ref` carried forward by `age_s` [s] (>= 0; the caller bounds it by the reference's
/// validity): positions by p + v t + a t^2 / 2 and velocities by v + a t (CoM, wheels, hand),
/// orientations by their angular velocity (R_WB by w_WB_W, R_WE by w_WE + dw_WE t / 2, world
/// axes), angular rates by their accelerations where the sample has them. The suspension and
/// the posture are positions without rates: kept. No allocation.
void ExtrapolateReference(double age_s, ControllerReference* ref) noexcept;

}  // namespace wbc
