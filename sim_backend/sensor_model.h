#pragma once
// SensorModel: noise, bias and latency of the simulated sensors (SimBackend).
//
// Each group of hal::State has its own error model: measured = truth + bias + n, n ~ N(0, std^2)
// independently per component and per control period, then delayed by a whole number of control
// periods. The orientation's error is a rotation vector in the base frame B:
//   R_WB measured = R_WB Exp(bias + n)    [rad]
// (each of the three components has the std, so the angle's RMS is sqrt(3) std).
// The noise of a sample is drawn when the sample is taken (once per control period), so reading
// twice in the same period gives the same values. Before `latency_periods` periods have passed
// the output is the first sample. The default of every group is the paper's ideal sensor (no
// noise, bias or latency); such a group is copied unchanged (bit-identical, no random draws).
// Wheel contact flags and the stamp are not modelled (the stamp is the time of the read: the
// consumer does not know the latency, as on the robot).

#include <Eigen/Core>
#include <cstdint>
#include <random>

#include "hal/backend.h"

namespace wbcd::sim {

/// Error model of one sensor group, in the group's unit (SensorModelParams).
struct SensorErrorParams {
  double noise_std = 0.0;  ///< Gaussian white noise, std of each component, >= 0
  /// Constant offset: empty = none, one entry = the same for every component, or one per
  /// component (na for the joint groups, 3 for the others).
  Eigen::VectorXd bias;
  int latency_periods = 0;  ///< delay in whole control periods, >= 0
};

struct SensorModelParams {
  SensorErrorParams joint_position;        ///< encoders [rad]
  SensorErrorParams joint_velocity;        ///< [rad/s]
  SensorErrorParams joint_torque;          ///< torque sensors [N m]
  SensorErrorParams imu_orientation;       ///< rotation vector in B [rad]
  SensorErrorParams imu_angular_velocity;  ///< w_WB in B [rad/s]
  SensorErrorParams gps_position;          ///< p_WBo in W [m]
  SensorErrorParams gps_velocity;          ///< v_WBo in W [m/s]
  std::uint64_t seed = 1;                  ///< of the noise generator (runs are reproducible)
};

class SensorModel {
 public:
  static constexpr int kNumGroups = 7;

  /// Sizes the delay lines for `num_joints` joints. Throws wbc::ConfigError naming the group and
  /// the field for a negative or non-finite std, a bias of the wrong size or not finite, or a
  /// negative latency.
  SensorModel(const SensorModelParams& params, int num_joints);

  /// Fills every delay line with one measurement of `truth` (at configure time).
  void Reset(const hal::State& truth) noexcept;
  /// Takes the sample of a new control period from `truth` (after each step).
  void Push(const hal::State& truth) noexcept;
  /// Takes the current period's sample again (after the truth changed without a step, e.g. the
  /// actuators were switched off).
  void Retake(const hal::State& truth) noexcept;
  /// Writes the delayed measurements into the joint, IMU and GPS fields of `out` (sized).
  void Output(hal::State* out) const noexcept;

 private:
  // One group's ring of latency + 1 samples, a column each.
  struct Line {
    Eigen::MatrixXd samples;
    Eigen::VectorXd bias;  // per component (the orientation's: a rotation vector)
    double noise_std = 0.0;
    int head = 0;  // column of the newest sample
    bool ideal = true;
    Eigen::Ref<const Eigen::VectorXd> Delayed() const;
  };

  void Measure(int group, const hal::State& truth, Line* line) noexcept;
  double Noise() noexcept;

  Line lines_[kNumGroups];
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
};

}  // namespace wbcd::sim
