#pragma once
// The controller's parameters as plain data: what config/wbcd.yaml's `controller` section holds
// (docs/configuration.md). wbc reads no files; daemon/config fills these structs.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "wbc/controller/nullspace_task_maps.h"
#include "wbc/controller/wheel_slip.h"

namespace wbc {

enum class Formulation {
  kNullspaceOpspace,     ///< Algorithm 1 maps, operational-space cost (eq. 12-20)
  kNullspaceJointspace,  ///< Algorithm 1 maps, joint-space cost with the QR projector (21-23)
  kWeighted,             ///< plain maps J_i Aq', no projections: the paper's baseline
  /// plain maps, one least-squares QP per task in priority order, each keeping the optimum of
  /// the ones above it (hierarchical_qp.h): the strict hierarchy the others are measured against
  kHierarchical,
};

const char* ToString(Formulation formulation);

/// What the com task's three angular rows control (tasks.h; docs/controller.md, "The CoM
/// task's angular rows").
enum class ComAngular {
  /// The base's attitude: P on the base orientation error, D on the base angular velocity,
  /// both of the same frame (the default: the trunk is held even when the legs move).
  kBaseOrientation,
  /// Eq. (26) as printed: D on the quadruped's average angular velocity inv(I_G) kG only
  /// (kp must be 0: the average angular velocity is not the rate of any orientation).
  kMomentum,
};

/// One task of the stack. Its dimension follows from its type:
/// com 6, wheels 4, end_effector 6, base_orientation 3, suspension 4, posture = joints.
struct TaskConfig {
  std::string name;
  std::string type;
  int priority = 0;        ///< 0 = highest; equal priorities are not allowed
  Eigen::VectorXd weight;  ///< diagonal of W (dimensionless, > 0)
  Eigen::VectorXd kp;      ///< stiffness [1/s^2] (task-space acceleration per unit error)
  Eigen::VectorXd kd;      ///< damping [1/s]
  ComAngular com_angular = ComAngular::kBaseOrientation;  ///< type com only
};

/// The force row of the end-effector task (hand_force.h; docs/controller.md, "Force-regulated
/// hand contact"): config/wbcd.yaml's controller.hand_force.
struct HandForceParams {
  double force_gain = 0.1;             ///< kf: normal acceleration per N of force error [m/s^2/N]
  double force_integral_gain = 1.0;    ///< ki: of the integrated force error [m/s^3/N]
  double normal_damping = 20.0;        ///< kv: along the axis [1/s]
  double filter_time_s = 0.005;        ///< time constant of the measurement's low-pass [s]
  double max_force_n = 50.0;           ///< largest commanded force and fed-forward force [N]
  double max_normal_accel_m_s2 = 5.0;  ///< bound of |a_n| [m/s^2]
  /// The contact point's distance from the end-effector frame's origin along the axis (the
  /// hand's sphere radius) [m]: where the fed-forward force acts.
  double contact_offset_m = 0.04;
};

/// The estimate of the hand's unknown load (hand_load.h; docs/controller.md, "The hand's unknown
/// load"): config/wbcd.yaml's controller.hand_load. Both gains 0: off.
struct HandLoadParams {
  double force_gain = 0.0;     ///< kF: force per position error and second [N/(m s)]
  double moment_gain = 0.0;    ///< kM: moment per rotation error and second [N m/(rad s)]
  double max_force_n = 0.0;    ///< bound of the estimated force [N]
  double max_moment_nm = 0.0;  ///< bound of the estimated moment [N m]
  /// The force learns only while the position error is at most this [m], the moment only while
  /// the rotation error is at most learn_max_rotation_rad [rad].
  double learn_max_error_m = 0.0;
  double learn_max_rotation_rad = 0.0;
  /// Nor while a joint of the hand's chain is within this of a position limit [rad].
  double learn_min_limit_distance_rad = 0.0;
};

struct ControllerConfig {
  Formulation formulation = Formulation::kNullspaceOpspace;
  /// Metric of Algorithm 1's projections: true = contact-consistent Phi = Nc inv(M) (default),
  /// false = inv(M) as printed in the paper (docs/controller.md, "The paper's claim, measured").
  bool contact_consistent_nullspace = true;
  /// Eq. (20)'s rule (nullspace_task_maps.h: TruncationRule) and its thresholds: eigen_threshold
  /// for kTrace (relative to trace(J G J')), task_inertia_threshold for kTaskInertia (the
  /// fraction of a direction's own freedom below which it is truncated).
  TruncationRule truncation = TruncationRule::kTrace;
  double eigen_threshold = 1e-6;
  double task_inertia_threshold = 0.05;
  double regularization = 1e-6;  ///< eps of H = A W A' + eps I
  double friction_mu = 0.6;      ///< friction pyramid coefficient (-)
  /// The pyramid at friction_mu * (1 - friction_margin) [-] (docs/controller.md, "Margins").
  double friction_margin = 0.0;
  SlipDetectionParams slip;  ///< controller.slip: detection and reaction (wheel_slip.h)
  /// The known latency of the measurements [s]: the state is predicted forward by it before the
  /// controller sees it (estimation/state_prediction.h; the daemon's estimator and wbcd-sim's
  /// closed loop do it, not Controller::Update). 0: none.
  double measurement_latency_s = 0.0;
  double normal_force_min_n = 10.0;  ///< per wheel [N]
  double normal_force_max_n = 1500.0;
  int qp_max_iterations = 200;
  double qp_time_budget_s = 4e-4;  ///< wall-time budget of one QP solve [s]
  std::vector<TaskConfig> tasks;   ///< in priority order after loading
  HandForceParams hand_force;
  HandLoadParams hand_load;
};

}  // namespace wbc
