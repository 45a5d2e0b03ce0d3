#pragma once
// wbc::MotionGenerator: the decoupling motion generator of the paper's section 3.4
// (docs/motion_generator.md).
//
// Given the legs' and the arm's joint rates and accelerations, the desired quadruped CoM motion
// and the desired base angular motion, it finds the base twist and the wheel rates that make the
// whole motion consistent with the rolling constraint of the four wheels, eq. (7a) Jc v = 0, and
// with the quadruped centroidal momentum, eq. (5) (its linear part lG / m = J_com v is the CoM
// velocity); then the same at the acceleration level with eq. (7b) Jc vd + Jcd v = 0 and the
// derivative of eq. (5), J_com vd + Jd_com v = CoM acceleration.
//
// Unknowns x = [base twist (6); wheel rates (4)] (10). Equations:
//   E x = e   (6, hard): the quadruped CoM velocity in world (3) and the base angular velocity
//                        in world axes (3) equal the request;
//   A x ~ c   (12, least squares): the contact-point velocities of the four wheels are zero.
// The 6 x 6 base block of E is always invertible (the CoM moves one to one with the base
// translation, the base angular velocity one to one with the base rotation), so the hard rows
// are always satisfiable; eliminating the base twist leaves a 12 x 4 least-squares problem in
// the wheel rates. Why hard CoM/base rows and soft rolling rows: the CoM and the base attitude
// are the controller's highest-priority task (the paper's task G), so the generator never
// changes what was asked of them; the rolling rows then carry all the infeasibility, in a single
// unit (m/s of slip at the contact points, no weights to choose between rad/s and m/s), and the
// residual |Jc v| is directly the slip speed the request would need. An ordinary least-squares
// fit over all 18 rows would instead silently bend the requested CoM velocity.

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/QR>
#include <array>
#include <cstdint>
#include <string>

#include "wbc/dynamics/centroidal.h"
#include "wbc/dynamics/workspace.h"
#include "wbc/model.h"

namespace wbc {

/// Number of wheels of the generator (TowrISIR: LF RF LH RH).
inline constexpr int kMotionGeneratorWheels = 4;
/// Rows of the stacked rolling constraint, 3 per wheel (world x y z).
inline constexpr int kMotionGeneratorContactRows = 3 * kMotionGeneratorWheels;

/// The desired motion, in world axes.
struct MotionRequest {
  Eigen::Vector3d v_com_W = Eigen::Vector3d::Zero();    ///< quadruped CoM velocity [m/s]
  Eigen::Vector3d a_com_W = Eigen::Vector3d::Zero();    ///< quadruped CoM acceleration [m/s^2]
  Eigen::Vector3d w_base_W = Eigen::Vector3d::Zero();   ///< base angular velocity [rad/s]
  Eigen::Vector3d wd_base_W = Eigen::Vector3d::Zero();  ///< base angular acceleration [rad/s^2]
};

enum class MotionStatus : std::uint8_t {
  kOk,             ///< the request rolls: both residuals within the tolerances
  kNotRealizable,  ///< least-squares wheel motion returned, but a residual exceeds its tolerance
  kInvalidInput,   ///< wrong size or non-finite input; the outputs are zero
};

const char* ToString(MotionStatus status);

/// The generated motion, sized from the model once (allocation-free updates).
struct MotionReference {
  explicit MotionReference(const Model& model);

  MotionStatus status = MotionStatus::kInvalidInput;
  /// Base twist [w_WB_B (rad/s); v_WBo_B (m/s)], base frame, i.e. v.head<6>() (model.h).
  Vector6d base_twist = Vector6d::Zero();
  /// Base acceleration vd.head<6>() [rad/s^2; m/s^2], base frame.
  Vector6d base_acceleration = Vector6d::Zero();
  /// Wheel joint rates qd_w, order of MotionGeneratorParams::wheel_joints [rad/s].
  Eigen::Vector4d qd_wheels = Eigen::Vector4d::Zero();
  /// Wheel joint accelerations qdd_w [rad/s^2].
  Eigen::Vector4d qdd_wheels = Eigen::Vector4d::Zero();
  /// The whole generated generalized velocity (nv): base twist, the given leg and arm rates,
  /// the wheel rates.
  Eigen::VectorXd v;
  /// The whole generated generalized acceleration (nv).
  Eigen::VectorXd vd;
  /// Jc v, the contact-point velocities of the wheels in world, 3 rows per wheel [m/s]: the slip
  /// the request needs (zero when it rolls).
  Eigen::Matrix<double, kMotionGeneratorContactRows, 1> contact_velocity_W =
      Eigen::Matrix<double, kMotionGeneratorContactRows, 1>::Zero();
  /// Jc vd + Jcd v, 3 rows per wheel, world [m/s^2] (eq. 7b residual).
  Eigen::Matrix<double, kMotionGeneratorContactRows, 1> contact_acceleration_W =
      Eigen::Matrix<double, kMotionGeneratorContactRows, 1>::Zero();
  double velocity_residual = 0.0;      ///< |contact_velocity_W| [m/s]
  double acceleration_residual = 0.0;  ///< |contact_acceleration_W| [m/s^2]
  /// Quadruped centroidal momentum hG = [kG; lG] of v, eq. (5), G axes (= base axes)
  /// [N m s; N s].
  Vector6d h_G = Vector6d::Zero();
  /// Numerical rank of the 12 x 4 reduced rolling system (4 for wheels on the ground; less if
  /// a wheel's rolling direction degenerates, e.g. a spin axis along the ground normal).
  int rank = 0;
};

struct MotionGeneratorParams {
  double wheel_radius_m = 0.1;  ///< rolling radius of every wheel [m] (robot.wheel_radius_m)
  std::array<std::string, kMotionGeneratorWheels> wheel_joints = {"lf_wheel", "rf_wheel",
                                                                  "lh_wheel", "rh_wheel"};
  /// kNotRealizable above this velocity residual [m/s].
  double velocity_tolerance = 1e-6;
  /// kNotRealizable above this acceleration residual [m/s^2].
  double acceleration_tolerance = 1e-6;
};

class MotionGenerator {
 public:
  /// Sizes everything from `model`. Throws ConfigError if a wheel joint is missing or is not a
  /// 1-DOF joint, or if the radius or a tolerance is not positive.
  MotionGenerator(const Model& model, const MotionGeneratorParams& params);

  MotionGenerator(const MotionGenerator&) = delete;
  MotionGenerator& operator=(const MotionGenerator&) = delete;

  /// Generates the wheel and base motion for `request`.
  /// \param q configuration (nq): [p_WB; quaternion x y z w; joints] (model.h).
  /// \param v velocity (nv); only the leg and arm joint rates are read (the base twist and the
  ///        wheel rates are the unknowns).
  /// \param qdd_joints joint accelerations (nv - 6, joint order); only the leg and arm entries
  ///        are read.
  /// \param out sized by MotionReference(model). Returns out->status.
  /// The acceleration level, eq. (7b) and d/dt (5), evaluates Jcd v and Jd_com v at the
  /// generated velocity out->v, so that (out->v, out->vd) is a consistent pair.
  MotionStatus Update(const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& v,
                      const Eigen::Ref<const Eigen::VectorXd>& qdd_joints,
                      const MotionRequest& request, MotionReference* out) noexcept;

  /// As above with zero leg and arm accelerations (the paper's scenarios: the legs do not walk).
  MotionStatus Update(const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& v, const MotionRequest& request,
                      MotionReference* out) noexcept;

  /// Bodies of the wheels, order of MotionGeneratorParams::wheel_joints.
  const std::array<int, kMotionGeneratorWheels>& wheel_bodies() const { return wheel_bodies_; }
  const MotionGeneratorParams& params() const { return params_; }

 private:
  using ContactMatrix = Eigen::Matrix<double, kMotionGeneratorContactRows, Eigen::Dynamic>;
  using ContactVector = Eigen::Matrix<double, kMotionGeneratorContactRows, 1>;
  using ReducedMatrix = Eigen::Matrix<double, kMotionGeneratorContactRows, kMotionGeneratorWheels>;

  // Solves E x = e exactly and A x ~ c in least squares for x = [base (6); wheels (4)], with
  // e = target - E given - e_bias and c = -Jc given - c_bias; the factorisations of the current
  // configuration are reused. Writes the base and wheel parts into `full` (nv).
  void Solve(const Vector6d& target, const Vector6d& e_bias, const ContactVector& c_bias,
             Eigen::VectorXd* full) noexcept;

  const Model& model_;
  MotionGeneratorParams params_;
  std::array<int, kMotionGeneratorWheels> wheel_bodies_{};
  std::array<int, kMotionGeneratorWheels> wheel_columns_{};

  Workspace ws_;
  Centroidal quadruped_;
  Eigen::Matrix<double, 3, Eigen::Dynamic> Jc_wheel_;  // 3 x nv scratch
  Matrix6Xd J_base_;                                   // 6 x nv scratch (base, kMixed)
  ContactMatrix Jc_;                                   // 12 x nv, eq. (7a)
  Matrix6Xd E_;                                        // 6 x nv: [J_com_W; base angular, world]
  Eigen::VectorXd zero_joint_accelerations_;           // nv - 6

  // Reduced problem of the current configuration.
  Matrix6d E_base_ = Matrix6d::Zero();
  Eigen::PartialPivLU<Matrix6d> E_base_lu_;
  Eigen::Matrix<double, 6, kMotionGeneratorWheels> E_base_inv_E_wheels_;
  Eigen::Matrix<double, kMotionGeneratorContactRows, 6> A_base_;
  ReducedMatrix A_reduced_;
  Eigen::ColPivHouseholderQR<ReducedMatrix> qr_;
};

}  // namespace wbc
