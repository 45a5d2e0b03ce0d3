#include "daemon/reference_governor.h"

#include <algorithm>
#include <cmath>

namespace wbcd {
namespace {

constexpr double kPi = 3.141592653589793;

// Scales `v` to norm at most `max`; true if it did.
template <class V>
bool ClampNorm(V* v, double max) noexcept {
  const double n = v->norm();
  if (n <= max) return false;
  *v *= max / n;
  return true;
}

// `*v` moved towards `target` by at most `step` (in norm); true if limited.
template <class V>
bool Slew(const V& previous, double step, V* v) noexcept {
  V d = *v - previous;
  if (!ClampNorm(&d, step)) return false;
  *v = previous + d;
  return true;
}

bool ClampScalar(double* x, double lo, double hi) noexcept {
  const double c = std::clamp(*x, lo, hi);
  if (c == *x) return false;
  *x = c;
  return true;
}

double WrapPi(double a) noexcept { return std::remainder(a, 2.0 * kPi); }

double Yaw(const Eigen::Quaterniond& q) noexcept {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

// R_WB with its tilt (angle of its z axis from world z) at most `max_tilt` and its heading
// within `max_yaw` of `yaw_measured`.
bool LimitBaseOrientation(double max_tilt, double max_yaw, double yaw_measured,
                          Eigen::Quaterniond* R) noexcept {
  bool limited = false;
  const Eigen::Vector3d z = *R * Eigen::Vector3d::UnitZ();
  const double tilt = std::acos(std::clamp(z.z(), -1.0, 1.0));
  if (tilt > max_tilt) {
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ().cross(z);
    // Upside down (axis 0): tilt about x, any horizontal axis will do.
    if (axis.norm() < 1e-12) axis = Eigen::Vector3d::UnitX();
    *R = Eigen::AngleAxisd(-(tilt - max_tilt), axis.normalized()) * *R;
    limited = true;
  }
  const double dyaw = WrapPi(Yaw(*R) - yaw_measured);
  if (std::abs(dyaw) > max_yaw) {
    const double target = std::copysign(max_yaw, dyaw);
    *R = Eigen::AngleAxisd(target - dyaw, Eigen::Vector3d::UnitZ()) * *R;
    limited = true;
  }
  R->normalize();
  return limited;
}

// R within `max_angle` of `measured` (the shorter rotation between them, cut).
bool LimitRotationError(const Eigen::Quaterniond& measured, double max_angle,
                        Eigen::Quaterniond* R) noexcept {
  const Eigen::AngleAxisd err(measured.conjugate() * *R);
  double angle = err.angle();
  Eigen::Vector3d axis = err.axis();
  if (angle > kPi) {
    angle = 2.0 * kPi - angle;
    axis = -axis;
  }
  if (angle <= max_angle) return false;
  *R = (measured * Eigen::Quaterniond(Eigen::AngleAxisd(max_angle, axis))).normalized();
  return true;
}

// `p` within a ball of `radius` around `centre`.
bool ClampToBall(const Eigen::Vector3d& centre, double radius, Eigen::Vector3d* p) noexcept {
  Eigen::Vector3d d = *p - centre;
  if (!ClampNorm(&d, radius)) return false;
  *p = centre + d;
  return true;
}

}  // namespace

ReferenceGovernor::ReferenceGovernor(const GovernorLimits& limits,
                                     const Eigen::VectorXd& posture_lower,
                                     const Eigen::VectorXd& posture_upper, double wheel_radius_m,
                                     int arm_offset, double period_s)
    : l_(limits), r_(wheel_radius_m), arm_offset_(arm_offset), dt_(period_s) {
  const int n = static_cast<int>(posture_lower.size()) - arm_offset;
  arm_lower_ = posture_lower.tail(std::max(0, n)).array() + limits.posture_limit_margin_rad;
  arm_upper_ = posture_upper.tail(std::max(0, n)).array() - limits.posture_limit_margin_rad;
  // A joint range narrower than twice the margin: its middle.
  for (Eigen::Index i = 0; i < arm_lower_.size(); ++i) {
    if (arm_lower_(i) > arm_upper_(i)) {
      arm_lower_(i) = arm_upper_(i) = 0.5 * (arm_lower_(i) + arm_upper_(i));
    }
  }
}

void ReferenceGovernor::Reset(const GovernorMeasurement& m,
                              const wbc::ControllerReference& ref) noexcept {
  v_WG_ = m.v_WG;
  v_WE_.setZero();
  qd_wheel_ = m.qd_wheel;
  suspension0_ = ref.suspension_x_B;
  suspension_ = ref.suspension_x_B;
  started_ = true;
}

bool ReferenceGovernor::Apply(const GovernorMeasurement& m,
                              wbc::ControllerReference* ref) noexcept {
  if (!started_) Reset(m, *ref);
  bool limited = false;
  wbc::ControllerReference& r = *ref;

  // CoM: speed, then its slew (acceleration), then the position near the measured CoM and in
  // the height band. The position clamp bounds the feedback kp * error the controller turns
  // into a CoM acceleration; the slew bounds the feed-forward.
  limited |= ClampNorm(&r.v_WG, l_.max_speed_m_s);
  limited |= Slew(v_WG_, l_.max_accel_m_s2 * dt_, &r.v_WG);
  v_WG_ = r.v_WG;
  limited |= ClampNorm(&r.a_WG, l_.max_accel_m_s2);
  Eigen::Vector2d e_xy = r.p_WG.head<2>() - m.p_WG.head<2>();
  if (ClampNorm(&e_xy, l_.com_max_error_xy_m)) {
    r.p_WG.head<2>() = m.p_WG.head<2>() + e_xy;
    limited = true;
  }
  limited |= ClampScalar(&r.p_WG.z(), m.p_WG.z() - l_.com_max_error_z_m,
                         m.p_WG.z() + l_.com_max_error_z_m);
  limited |=
      ClampScalar(&r.p_WG.z(), m.ground_z + l_.com_height_min_m, m.ground_z + l_.com_height_max_m);
  limited |= ClampNorm(&r.w_G, l_.max_angular_rate_rad_s);

  // Base orientation and rate.
  limited |= LimitBaseOrientation(l_.max_tilt_rad, l_.max_yaw_error_rad, Yaw(m.R_WB), &r.R_WB);
  limited |= ClampNorm(&r.w_WB_W, l_.max_angular_rate_rad_s);

  // Wheels: rates as the CoM's over the radius; a held wheel's angle near where it is.
  const double w_max = l_.max_speed_m_s / r_;
  const double dw_max = l_.max_accel_m_s2 / r_;
  for (int i = 0; i < 4; ++i) {
    limited |= ClampScalar(&r.qd_wheel(i), -w_max, w_max);
    limited |=
        ClampScalar(&r.qd_wheel(i), qd_wheel_(i) - dw_max * dt_, qd_wheel_(i) + dw_max * dt_);
    limited |= ClampScalar(&r.qdd_wheel(i), -dw_max, dw_max);
    limited |= ClampScalar(&r.q_wheel(i), m.q_wheel(i) - l_.max_wheel_angle_error_rad,
                           m.q_wheel(i) + l_.max_wheel_angle_error_rad);
  }
  qd_wheel_ = r.qd_wheel;

  // Hand: near where it is, inside the reach; rates bounded and slewed.
  limited |= ClampToBall(m.p_WE, l_.ee_max_error_m, &r.p_WE);
  limited |= ClampToBall(m.p_WA, l_.ee_max_reach_m, &r.p_WE);
  limited |= ClampNorm(&r.v_WE, l_.ee_max_speed_m_s);
  limited |= Slew(v_WE_, l_.ee_max_accel_m_s2 * dt_, &r.v_WE);
  v_WE_ = r.v_WE;
  limited |= ClampNorm(&r.a_WE, l_.ee_max_accel_m_s2);
  limited |= LimitRotationError(m.R_WE, l_.ee_max_rotation_error_rad, &r.R_WE);
  limited |= ClampNorm(&r.w_WE, l_.ee_max_angular_rate_rad_s);
  limited |= ClampNorm(&r.dw_WE, l_.ee_max_angular_accel_rad_s2);

  // Arm posture inside the joint limits (the legs' and wheels' posture is the configuration's).
  for (Eigen::Index i = 0; i < arm_lower_.size(); ++i) {
    double& q = r.posture(arm_offset_ + i);
    limited |= ClampScalar(&q, arm_lower_(i), arm_upper_(i));
  }

  // Suspension (eq. 31): near its value at ENABLE, slewed.
  for (int i = 0; i < 4; ++i) {
    limited |= ClampScalar(&r.suspension_x_B(i), suspension0_(i) - l_.max_suspension_offset_m,
                           suspension0_(i) + l_.max_suspension_offset_m);
    const double step = l_.max_suspension_rate_m_s * dt_;
    limited |= ClampScalar(&r.suspension_x_B(i), suspension_(i) - step, suspension_(i) + step);
  }
  suspension_ = r.suspension_x_B;
  return limited;
}

}  // namespace wbcd
