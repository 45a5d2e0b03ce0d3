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

// R at most `step` [rad] from `previous` (turned from it towards R by that much).
bool SlewRotation(const Eigen::Quaterniond& previous, double step, Eigen::Quaterniond* R) noexcept {
  const Eigen::AngleAxisd d(previous.conjugate() * *R);
  double angle = d.angle();
  Eigen::Vector3d axis = d.axis();
  if (angle > kPi) {
    angle = 2.0 * kPi - angle;
    axis = -axis;
  }
  if (angle <= step) return false;
  *R = (previous * Eigen::Quaterniond(Eigen::AngleAxisd(step, axis))).normalized();
  return true;
}

// `*axis` turned from the unit `previous` towards itself by at most `step` [rad]; true if
// limited. A turn of pi (the axis reversed) has no plane of its own: any one through
// `previous` will do.
bool TurnAxis(const Eigen::Vector3d& previous, double step, Eigen::Vector3d* axis) noexcept {
  const double n = axis->norm();
  if (!(n > 1e-9)) return false;  // not a direction: the controller refuses it
  const Eigen::Vector3d a = *axis / n;
  const Eigen::Vector3d k = previous.cross(a);
  const double angle = std::atan2(k.norm(), previous.dot(a));
  if (angle <= step) return false;
  const Eigen::Vector3d about = k.norm() > 1e-12 ? k.normalized() : previous.unitOrthogonal();
  *axis = Eigen::AngleAxisd(step, about) * previous;
  return true;
}

// R_WH of the heading frame H (x along the base's heading, z up), horizontal part.
Eigen::Matrix2d HeadingFrame(const Eigen::Quaterniond& R_WB) noexcept {
  return Eigen::Rotation2Dd(Yaw(R_WB)).toRotationMatrix();
}

// The CoM velocity reference along the measured heading [m/s].
double ForwardSpeed(const Eigen::Quaterniond& R_WB, const Eigen::Vector3d& v_WG) noexcept {
  const double yaw = Yaw(R_WB);
  return std::cos(yaw) * v_WG.x() + std::sin(yaw) * v_WG.y();
}

// The wheel rates (LF RF LH RH) [rad/s] agree with the rate `c` that rolls at the CoM's forward
// velocity reference: their mean within `drift` of it, the front and hind wheel of each side within
// 2 `drift` of each other, half the two sides' difference (a turn) within `drift`. The wheels
// roll where the hubs go: a mean that disagrees with the CoM (or a front wheel with its hind
// wheel) is a CoM that moves over its wheels, the legs sweeping until they reach their limits
// (the property test's CoM-velocity and wheel-rate streams fell that way with a 0.3 m/s band);
// a turn the robot cannot make (it does not steer, its contacts do not slip) sweeps them too
// (the CoM-and-wheels streams, with a 0.3 m/s turn band). Unchanged (bit for bit) when they agree.
bool AgreeWithCom(double c, double drift, Eigen::Vector4d* qd) noexcept {
  const Eigen::Vector4d d = qd->array() - c;
  const double left = 0.5 * (d(0) + d(2)), right = 0.5 * (d(1) + d(3));
  double mean = 0.5 * (left + right), half_diff = 0.5 * (right - left);
  double left_split = 0.5 * (d(0) - d(2)), right_split = 0.5 * (d(1) - d(3));
  bool cut = ClampScalar(&mean, -drift, drift);
  cut |= ClampScalar(&half_diff, -drift, drift);
  cut |= ClampScalar(&left_split, -drift, drift);
  cut |= ClampScalar(&right_split, -drift, drift);
  if (!cut) return false;
  const double l = mean - half_diff, r = mean + half_diff;
  *qd = Eigen::Vector4d(c + l + left_split, c + r + right_split, c + l - left_split,
                        c + r - right_split);
  return true;
}

// `p` within a ball of `radius` around `centre`.
bool ClampToBall(const Eigen::Vector3d& centre, double radius, Eigen::Vector3d* p) noexcept {
  Eigen::Vector3d d = *p - centre;
  if (!ClampNorm(&d, radius)) return false;
  *p = centre + d;
  return true;
}

// The factor s in (0, 1] that brings |ff + kp (.) e| to at most `max`: the feed-forward and the
// stiffness part of the demand. The damping part kd (v_ref - v) is left alone: scaling it too
// would take the damping away exactly when the robot moves fastest (tried: the closed loop
// then falls sooner); v_ref itself is bounded and slewed.
template <class V>
double DemandScale(const V& kp, const V& e, const V& ff, double max) noexcept {
  const double n = (ff + kp.cwiseProduct(e)).norm();
  return n > max ? max / n : 1.0;
}

// The rotation vector of R_ref R_meas' (world frame) [rad].
Eigen::Vector3d RotationVector(const Eigen::Quaterniond& R_ref,
                               const Eigen::Quaterniond& R_meas) noexcept {
  Eigen::AngleAxisd aa(R_ref * R_meas.conjugate());
  double angle = aa.angle();
  Eigen::Vector3d axis = aa.axis();
  if (angle > kPi) {
    angle = 2.0 * kPi - angle;
    axis = -axis;
  }
  return angle * axis;
}

// R_meas turned by s times the rotation vector e.
Eigen::Quaterniond Turned(const Eigen::Quaterniond& R_meas, const Eigen::Vector3d& e,
                          double s) noexcept {
  const double angle = s * e.norm();
  if (angle < 1e-15) return R_meas;
  return (Eigen::Quaterniond(Eigen::AngleAxisd(angle, e.normalized())) * R_meas).normalized();
}

// A position reference and its feed-forward scaled so that |a_ff + kp (p_ref - p)| <= max.
bool LimitPositionDemand(const Eigen::Vector3d& kp, double max, const Eigen::Vector3d& p,
                         Eigen::Vector3d* p_ref, Eigen::Vector3d* a_ref) noexcept {
  const Eigen::Vector3d e = *p_ref - p;
  const double s = DemandScale(kp, e, *a_ref, max);
  if (s >= 1.0) return false;
  *p_ref = p + s * e;
  *a_ref *= s;
  return true;
}

// The same for an orientation (its rotation vector from the measured one) and its angular
// acceleration feed-forward.
bool LimitRotationDemand(const Eigen::Vector3d& kp, double max, const Eigen::Quaterniond& R,
                         Eigen::Quaterniond* R_ref, Eigen::Vector3d* dw_ref) noexcept {
  const Eigen::Vector3d e = RotationVector(*R_ref, R);
  const double s = DemandScale(kp, e, *dw_ref, max);
  if (s >= 1.0) return false;
  *R_ref = Turned(R, e, s);
  *dw_ref *= s;
  return true;
}

}  // namespace

ReferenceGovernor::ReferenceGovernor(const GovernorLimits& limits, const GovernorGains& gains,
                                     const Eigen::VectorXd& posture_lower,
                                     const Eigen::VectorXd& posture_upper, double wheel_radius_m,
                                     int arm_offset, double period_s)
    : l_(limits), k_(gains), r_(wheel_radius_m), arm_offset_(arm_offset), dt_(period_s) {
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
  R_WE_ = m.R_WE;
  qd_wheel_ = m.qd_wheel;
  suspension0_ = ref.suspension_x_B;
  support0_H_ = HeadingFrame(m.R_WB).transpose() * (m.p_WG.head<2>() - m.p_W_hubs);
  suspension_ = ref.suspension_x_B;
  hand_force_n_ = 0.0;
  have_hand_axis_ = false;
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
  {
    // Heading frame H: x along the measured heading, z up. Across it and vertically the wheels
    // cannot move the robot: no velocity reference there beyond a small band.
    const double yaw = Yaw(m.R_WB);
    const Eigen::Matrix3d R_WH =
        Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    Eigen::Vector3d v_H = R_WH.transpose() * r.v_WG;
    bool cut = ClampScalar(&v_H.y(), -l_.max_lateral_speed_m_s, l_.max_lateral_speed_m_s);
    cut |= ClampScalar(&v_H.z(), -l_.max_vertical_speed_m_s, l_.max_vertical_speed_m_s);
    // At the ends of the height band no velocity further out.
    const double height = m.p_WG.z() - m.ground_z;
    if (height <= l_.com_height_min_m) cut |= ClampScalar(&v_H.z(), 0.0, l_.max_vertical_speed_m_s);
    if (height >= l_.com_height_max_m)
      cut |= ClampScalar(&v_H.z(), -l_.max_vertical_speed_m_s, 0.0);
    if (cut) {
      r.v_WG = R_WH * v_H;
      limited = true;
    }
    // Roll and pitch rates (w_G is in G = base axes) near zero. And the yaw rate: the wheels do
    // not steer and the rolling contacts (eq. 6-8) do not slip, so a yaw only sweeps the legs
    // sideways. A yaw reference of 1 rad/s in place (the planner's is 0) turned the quadruped
    // under a held hand until the arm wound up and the QP failed; tried, a yaw band around the
    // rate the wheels' side difference turns the robot (skid steering) made the CoM-and-wheels
    // streams sweep the legs to their limits (property test, com_angular_rate, com_and_wheels).
    limited |= ClampScalar(&r.w_G.x(), -l_.max_tilt_rate_rad_s, l_.max_tilt_rate_rad_s);
    limited |= ClampScalar(&r.w_G.y(), -l_.max_tilt_rate_rad_s, l_.max_tilt_rate_rad_s);
    limited |= ClampScalar(&r.w_G.z(), -l_.max_yaw_rate_rad_s, l_.max_yaw_rate_rad_s);
  }
  // The wheels roll with the CoM as asked (a reference whose wheels agree with its CoM passes
  // bit for bit). Those of a reference that disagrees are kept with the CoM as governed, below.
  wheels_disagree_ =
      AgreeWithCom(ForwardSpeed(m.R_WB, r.v_WG) / r_, l_.max_wheel_drift_m_s / r_, &r.qd_wheel);
  limited |= wheels_disagree_;
  limited |= Slew(v_WG_, l_.max_accel_m_s2 * dt_, &r.v_WG);
  v_WG_ = r.v_WG;
  limited |= ClampNorm(&r.a_WG, l_.max_accel_m_s2);
  Eigen::Vector2d e_xy = r.p_WG.head<2>() - m.p_WG.head<2>();
  if (ClampNorm(&e_xy, l_.com_max_error_xy_m)) {
    r.p_WG.head<2>() = m.p_WG.head<2>() + e_xy;
    limited = true;
  }
  // Over its wheels (the support polygon moves with them): the horizontal offset from the hubs'
  // centre near the one at ENABLE. The clamp around the measured CoM alone is a carrot: a target
  // far to the side, re-clamped 5 cm beside the measured CoM every tick, pulled the base sideways
  // over wheels that do not slip until the abduction joints reached their limits (property test,
  // com_and_wheels).
  {
    const Eigen::Matrix2d R_WH = HeadingFrame(m.R_WB);
    Eigen::Vector2d o_H = R_WH.transpose() * (r.p_WG.head<2>() - m.p_W_hubs);
    bool cut = ClampScalar(&o_H.x(), support0_H_.x() - l_.com_max_support_offset_x_m,
                           support0_H_.x() + l_.com_max_support_offset_x_m);
    cut |= ClampScalar(&o_H.y(), support0_H_.y() - l_.com_max_support_offset_y_m,
                       support0_H_.y() + l_.com_max_support_offset_y_m);
    if (cut) {
      r.p_WG.head<2>() = m.p_W_hubs + R_WH * o_H;
      limited = true;
    }
  }
  limited |= ClampScalar(&r.p_WG.z(), m.p_WG.z() - l_.com_max_error_z_m,
                         m.p_WG.z() + l_.com_max_error_z_m);
  limited |=
      ClampScalar(&r.p_WG.z(), m.ground_z + l_.com_height_min_m, m.ground_z + l_.com_height_max_m);
  limited |= ClampNorm(&r.w_G, l_.max_angular_rate_rad_s);

  // Base orientation and rate.
  limited |= LimitBaseOrientation(l_.max_tilt_rad, l_.max_yaw_error_rad, Yaw(m.R_WB), &r.R_WB);
  limited |= ClampNorm(&r.w_WB_W, l_.max_angular_rate_rad_s);

  // Wheels: rates as the CoM's over the radius; a held wheel's angle near where it is. And the
  // wheels agree with the CoM: each rate within max_wheel_disagreement_m_s / r of the rate that
  // rolls at the CoM's forward velocity reference (a CoM asked to move with its wheels braked,
  // or the reverse, has the robot skid).
  const double w_max = l_.max_speed_m_s / r_;
  const double dw_max = l_.max_accel_m_s2 / r_;
  const double yaw_m = Yaw(m.R_WB);
  const double v_forward = std::cos(yaw_m) * r.v_WG.x() + std::sin(yaw_m) * r.v_WG.y();
  const double w_agree = l_.max_wheel_disagreement_m_s / r_;
  for (int i = 0; i < 4; ++i) {
    limited |= ClampScalar(&r.qd_wheel(i), v_forward / r_ - w_agree, v_forward / r_ + w_agree);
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
  // The orientation moves from the last governed one at a bounded rate (a reference that jumps
  // to a far orientation is turned towards at that rate), and stays near the measured one.
  limited |= SlewRotation(R_WE_, l_.ee_max_rotation_rate_rad_s * dt_, &r.R_WE);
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

  limited |= LimitHandForce(&r);

  limited |= LimitDemands(m, &r);
  v_WG_ = r.v_WG;
  v_WE_ = r.v_WE;
  qd_wheel_ = r.qd_wheel;
  R_WE_ = r.R_WE;
  return limited;
}

// The hand's force row (docs/daemon.md, "Reference governor"). The daemon has no wrist force
// sensor: kRegulate feeds the commanded push forward as a known force (F_ff = -f_d n,
// docs/controller.md "Force-regulated hand contact"), so a step of hand_force_n is a step of
// arm torque and an axis that jumps turns that torque with it. The push grows from the last
// governed one (0 when the row was off: a row that starts, or restarts after a tick off, ramps
// up) and may fall at once (releasing, like braking, is never limited); the axis turns from the
// last governed one while the row stays on. kLimit's force is a bound, which only takes push
// away: it passes.
bool ReferenceGovernor::LimitHandForce(wbc::ControllerReference* r) noexcept {
  if (r->hand_force_mode == wbc::HandForceMode::kNone) {
    hand_force_n_ = 0.0;
    have_hand_axis_ = false;
    return false;
  }
  bool limited = false;
  if (have_hand_axis_) {
    limited |=
        TurnAxis(hand_axis_W_, l_.hand_force_axis_max_rate_rad_s * dt_, &r->hand_force_axis_W);
  }
  const double n = r->hand_force_axis_W.norm();
  have_hand_axis_ = n > 1e-9;
  if (have_hand_axis_) hand_axis_W_ = r->hand_force_axis_W / n;
  if (r->hand_force_mode == wbc::HandForceMode::kRegulate) {
    const double top = hand_force_n_ + l_.hand_force_max_rate_n_s * dt_;
    if (r->hand_force_n > top) {
      r->hand_force_n = top;
      limited = true;
    }
    hand_force_n_ = r->hand_force_n;
  } else {
    hand_force_n_ = 0.0;
  }
  return limited;
}

// v_ref within a band of the measured v, per row: the damping part kd (v_ref - v) of a task's
// demand bounded (kd times the band) like its stiffness part. A velocity reference the robot does
// not follow (the wheels braked while the CoM is asked to move, or the reverse) then pulls it at a
// bounded rate instead of asking for an acceleration the wheels cannot transmit. Braking is never
// limited: the band always reaches to rest (a reference towards zero from a robot moving fast the
// wrong way keeps all its damping).
bool ClampRateBand(double v, double band, double* v_ref) noexcept {
  const double lo = v > 0.0 ? std::min(v - band, 0.0) : v - band;
  const double hi = v < 0.0 ? std::max(v + band, 0.0) : v + band;
  return ClampScalar(v_ref, lo, hi);
}

template <class V>
bool LimitRate(double band, const V& v, V* v_ref) noexcept {
  bool limited = false;
  for (Eigen::Index i = 0; i < v.size(); ++i) limited |= ClampRateBand(v(i), band, &(*v_ref)(i));
  return limited;
}

bool ReferenceGovernor::LimitDemands(const GovernorMeasurement& m,
                                     wbc::ControllerReference* ref) noexcept {
  wbc::ControllerReference& r = *ref;
  bool limited = false;
  // The rates of the tasks that move the whole robot: the CoM (linear and angular rows) and
  // the wheels. (The hand's are left to its own slew and speed limits: the arm is light, and
  // bounding its damping reference made hand-orientation streams tip the robot in the
  // property test.)
  limited |= LimitRate(l_.com_max_velocity_error_m_s, m.v_WG, &r.v_WG);
  limited |= LimitRate(l_.com_max_angular_rate_error_rad_s, m.w_G, &r.w_G);
  for (int i = 0; i < 4; ++i) {
    limited |= ClampRateBand(m.qd_wheel_rolling(i), l_.wheel_max_rate_error_rad_s, &r.qd_wheel(i));
  }
  // Wheels that disagreed with the CoM as asked roll with the CoM as governed (slewed, banded):
  // clamped only towards the asked CoM, the two would be governed apart (the CoM's band follows
  // the base, the wheels' the hubs) and the legs sweep again. A consistent reference keeps its
  // wheels (the door mission's do not follow a CoM that the panel holds back).
  if (wheels_disagree_) {
    limited |=
        AgreeWithCom(ForwardSpeed(m.R_WB, r.v_WG) / r_, l_.max_wheel_drift_m_s / r_, &r.qd_wheel);
  }
  // CoM (eq. 26): linear rows; angular rows (the base orientation, no feed-forward).
  Eigen::Vector3d no_feed_forward = Eigen::Vector3d::Zero();
  limited |=
      LimitPositionDemand(k_.com_kp_linear, l_.com_max_demand_m_s2, m.p_WG, &r.p_WG, &r.a_WG);
  limited |= LimitRotationDemand(k_.com_kp_angular, l_.com_max_angular_demand_rad_s2, m.R_WB,
                                 &r.R_WB, &no_feed_forward);
  // Wheels (eq. 27), each on its own.
  for (int i = 0; i < 4; ++i) {
    const double e = r.q_wheel(i) - m.q_wheel(i);
    const double n = std::abs(r.qdd_wheel(i) + k_.wheel_kp * e);
    if (n > l_.wheel_max_demand_rad_s2) {
      const double s = l_.wheel_max_demand_rad_s2 / n;
      r.q_wheel(i) = m.q_wheel(i) + s * e;
      r.qdd_wheel(i) *= s;
      limited = true;
    }
  }
  // Hand (eq. 29), linear and angular rows.
  limited |= LimitPositionDemand(k_.ee_kp_linear, l_.ee_max_demand_m_s2, m.p_WE, &r.p_WE, &r.a_WE);
  limited |= LimitRotationDemand(k_.ee_kp_angular, l_.ee_max_angular_demand_rad_s2, m.R_WE, &r.R_WE,
                                 &r.dw_WE);
  return limited;
}

}  // namespace wbcd
