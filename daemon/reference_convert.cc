#include "daemon/reference_convert.h"

namespace wbcd {
namespace {

template <int N>
Eigen::Map<const Eigen::Matrix<double, N, 1>> In(const double (&v)[N]) noexcept {
  return Eigen::Map<const Eigen::Matrix<double, N, 1>>(v);
}

template <int N>
Eigen::Map<Eigen::Matrix<double, N, 1>> Out(double (&v)[N]) noexcept {
  return Eigen::Map<Eigen::Matrix<double, N, 1>>(v);
}

// reference_t.hand_force_mode <-> wbc::HandForceMode. An unknown value (which the validator
// rejects before FromLcm sees it, docs/daemon.md "Reference validation") is the row off, never
// an enum value cast from the wire.
wbc::HandForceMode HandForceModeFromLcm(std::int8_t mode) noexcept {
  switch (mode) {
    case reference_t::HAND_FORCE_REGULATE:
      return wbc::HandForceMode::kRegulate;
    case reference_t::HAND_FORCE_LIMIT:
      return wbc::HandForceMode::kLimit;
    default:
      return wbc::HandForceMode::kNone;
  }
}

std::int8_t HandForceModeToLcm(wbc::HandForceMode mode) noexcept {
  switch (mode) {
    case wbc::HandForceMode::kRegulate:
      return reference_t::HAND_FORCE_REGULATE;
    case wbc::HandForceMode::kLimit:
      return reference_t::HAND_FORCE_LIMIT;
    case wbc::HandForceMode::kNone:
      break;
  }
  return reference_t::HAND_FORCE_NONE;
}

}  // namespace

void FromLcm(const reference_t& m, const Eigen::VectorXd& nominal_posture,
             wbc::ControllerReference* ref, WheelModes* wheel_modes) noexcept {
  ref->p_WG = In(m.p_WG);
  ref->v_WG = In(m.v_WG);
  ref->a_WG = In(m.a_WG);
  ref->w_G = In(m.w_G);
  ref->R_WB.coeffs() = In(m.quat_WB_xyzw);
  ref->R_WB.normalize();
  ref->w_WB_W = In(m.w_WB_W);
  ref->q_wheel = In(m.q_wheel);
  ref->qd_wheel = In(m.qd_wheel);
  ref->qdd_wheel = In(m.qdd_wheel);
  ref->p_WE = In(m.p_WE);
  ref->v_WE = In(m.v_WE);
  ref->a_WE = In(m.a_WE);
  ref->R_WE.coeffs() = In(m.quat_WE_xyzw);
  ref->R_WE.normalize();
  ref->w_WE = In(m.w_WE);
  ref->dw_WE = In(m.dw_WE);
  ref->suspension_x_B = In(m.suspension_x_B);
  ref->posture = nominal_posture;
  if (m.use_arm_posture && ref->posture.size() >= kArmOffset + reference_t::NUM_ARM_JOINTS) {
    ref->posture.segment<reference_t::NUM_ARM_JOINTS>(kArmOffset) = In(m.q_arm_posture);
  }
  for (int i = 0; i < reference_t::NUM_WHEELS; ++i) {
    (*wheel_modes)[static_cast<std::size_t>(i)] = m.wheel_mode[i];
  }
  ref->hand_force_mode = HandForceModeFromLcm(m.hand_force_mode);
  ref->hand_force_axis_W = In(m.hand_force_axis_W);
  ref->hand_force_n = m.hand_force_n;
}

void ToLcm(const wbc::ControllerReference& ref, const WheelModes& wheel_modes,
           reference_t* m) noexcept {
  Out(m->p_WG) = ref.p_WG;
  Out(m->v_WG) = ref.v_WG;
  Out(m->a_WG) = ref.a_WG;
  Out(m->w_G) = ref.w_G;
  Out(m->quat_WB_xyzw) = ref.R_WB.coeffs();
  Out(m->w_WB_W) = ref.w_WB_W;
  Out(m->q_wheel) = ref.q_wheel;
  Out(m->qd_wheel) = ref.qd_wheel;
  Out(m->qdd_wheel) = ref.qdd_wheel;
  Out(m->p_WE) = ref.p_WE;
  Out(m->v_WE) = ref.v_WE;
  Out(m->a_WE) = ref.a_WE;
  Out(m->quat_WE_xyzw) = ref.R_WE.coeffs();
  Out(m->w_WE) = ref.w_WE;
  Out(m->dw_WE) = ref.dw_WE;
  Out(m->suspension_x_B) = ref.suspension_x_B;
  m->use_arm_posture = ref.posture.size() >= kArmOffset + reference_t::NUM_ARM_JOINTS;
  if (m->use_arm_posture) {
    Out(m->q_arm_posture) = ref.posture.segment<reference_t::NUM_ARM_JOINTS>(kArmOffset);
  }
  for (int i = 0; i < reference_t::NUM_WHEELS; ++i) {
    m->wheel_mode[i] = wheel_modes[static_cast<std::size_t>(i)];
  }
  m->hand_force_mode = HandForceModeToLcm(ref.hand_force_mode);
  Out(m->hand_force_axis_W) = ref.hand_force_axis_W;
  m->hand_force_n = ref.hand_force_n;
}

}  // namespace wbcd
