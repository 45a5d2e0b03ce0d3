#include "daemon/rt_loop.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <string>

#include "common/robot_layout.h"
#include "daemon/config/controller_setup.h"
#include "wbc/controller/reference_extrapolation.h"
#include "wbc/dynamics/centroidal.h"
#include "wbc/dynamics/jacobians.h"
#include "wbc/dynamics/kinematics.h"
#include "wbc/errors.h"

namespace wbcd {
namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;

// The safety reason of a device or bus fault the backend reports.
Reason ToReason(hal::FaultKind kind) noexcept {
  switch (kind) {
    case hal::FaultKind::kNone:
      return Reason::kNone;
    case hal::FaultKind::kDeviceFault:
      return Reason::kDriveFault;
    case hal::FaultKind::kDeviceTimeout:
      return Reason::kDriveTimeout;
    case hal::FaultKind::kBusOff:
      return Reason::kCanBusOff;
    case hal::FaultKind::kBusErrorPassive:
      return Reason::kCanErrorPassive;
    case hal::FaultKind::kSensorStale:
      return Reason::kSensorTimeout;
    case hal::FaultKind::kDeviceReset:
      return Reason::kDriveFault;  // the journal's line says reset (HalWarnings)
  }
  return Reason::kBackendReadFailed;
}

double MonotonicSeconds() noexcept { return static_cast<double>(MonotonicUs()) * 1e-6; }

// The LCM messages carry the joints at fixed indices (lcmtypes/robot_state_t.lcm: NUM_JOINTS,
// WHEEL_OFFSET, ARM_OFFSET); the model's order comes from the URDF. A URDF whose order differs
// would publish every joint under another's name: refused at start-up.
void CheckMessageLayout(const wbc::Model& model, const std::array<int, 4>& wheel_joint,
                        int arm_root_body) {
  const int arm_joint =
      model.bodies()[static_cast<std::size_t>(arm_root_body)].v_index - wbc::kBaseNv;
  bool ok = model.num_joints() == robot_state_t::NUM_JOINTS && arm_joint == kArmOffset;
  for (std::size_t i = 0; i < wheel_joint.size(); ++i) {
    ok = ok && wheel_joint[i] == robot_state_t::WHEEL_OFFSET + static_cast<int>(i);
  }
  if (!ok) {
    throw wbc::ConfigError(
        "wbcd: the model's joints (" + std::to_string(model.num_joints()) + ", wheels from " +
        std::to_string(wheel_joint[0]) + ", arm from " + std::to_string(arm_joint) +
        ") do not match the messages' layout (" + std::to_string(robot_state_t::NUM_JOINTS) + ", " +
        std::to_string(robot_state_t::WHEEL_OFFSET) + ", " +
        std::to_string(robot_state_t::ARM_OFFSET) + "; lcmtypes/robot_state_t.lcm)");
  }
}

wbc::ControllerSetup MakeControllerSetup(const Config& c, bool host_clock) {
  wbc::ControllerSetup s = ControllerSetupFrom(c);
  // The QP's time budget needs a clock; CLOCK_MONOTONIC through the vDSO costs no system call.
  s.clock = host_clock ? &MonotonicSeconds : nullptr;
  return s;
}

// The gains of the stack's com, wheels and end_effector tasks, for the governor's demand limits.
GovernorGains GainsOf(const wbc::ControllerConfig& c) {
  GovernorGains g;
  for (const wbc::TaskConfig& t : c.tasks) {
    if (t.type == "com" && t.kp.size() == 6 && t.kd.size() == 6) {
      g.com_kp_angular = t.kp.head<3>();
      g.com_kd_angular = t.kd.head<3>();
      g.com_kp_linear = t.kp.tail<3>();
      g.com_kd_linear = t.kd.tail<3>();
    } else if (t.type == "end_effector" && t.kp.size() == 6 && t.kd.size() == 6) {
      g.ee_kp_angular = t.kp.head<3>();
      g.ee_kd_angular = t.kd.head<3>();
      g.ee_kp_linear = t.kp.tail<3>();
      g.ee_kd_linear = t.kd.tail<3>();
    } else if (t.type == "wheels" && t.kp.size() >= 1 && t.kd.size() >= 1) {
      g.wheel_kp = t.kp(0);
      g.wheel_kd = t.kd(0);
    }
  }
  return g;
}

timespec AddNs(timespec t, std::int64_t ns) noexcept {
  const std::int64_t total = static_cast<std::int64_t>(t.tv_nsec) + ns;
  t.tv_sec += static_cast<time_t>(total / kNsPerS);
  t.tv_nsec = static_cast<long>(total % kNsPerS);
  return t;
}

std::int64_t ToUs(const timespec& t) noexcept {
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000 + t.tv_nsec / 1000;
}

// Yaw of R (ZYX convention) [rad].
double Yaw(const Eigen::Matrix3d& R) noexcept { return std::atan2(R(1, 0), R(0, 0)); }

}  // namespace

RtLoop::RtLoop(const wbc::Model& model, const Config& config, hal::Backend* backend,
               DaemonChannels* channels, const RtLoopOptions& options)
    : model_(model),
      backend_(backend),
      ch_(channels),
      options_(options),
      safety_config_(config.safety),
      period_ns_(std::llround(config.control_period_s * 1e9)),
      nominal_posture_(config.robot.nominal_posture),
      controller_(model, MakeControllerSetup(config, options.host_clock)),
      estimator_(model, config.safety.estimator, config.controller.measurement_latency_s),
      safety_(std::llround(config.safety.damping_duration_s * 1e6),
              std::llround(config.safety.command_dwell_s * 1e6)),
      governor_(config.safety.governor, GainsOf(config.controller), model.JointLowerLimits(),
                model.JointUpperLimits(), config.robot.wheel_radius_m, kArmOffset,
                config.control_period_s),
      ws_(model) {
  if (model.num_joints() != robot_state_t::NUM_JOINTS) {
    throw wbc::ConfigError("wbcd: the model has " + std::to_string(model.num_joints()) +
                           " actuated joints; robot_state_t carries " +
                           std::to_string(robot_state_t::NUM_JOINTS));
  }
  if (controller_.num_tasks() > kMaxSnapshotTasks) {
    throw wbc::ConfigError("wbcd: more than " + std::to_string(kMaxSnapshotTasks) + " tasks");
  }
  ee_frame_ = model.FindFrame(config.robot.end_effector_frame);
  if (ee_frame_ < 0) {
    throw wbc::ConfigError("wbcd: no frame " + config.robot.end_effector_frame + " in the model");
  }
  for (std::size_t i = 0; i < common::kWheelJointNames.size(); ++i) {
    const std::string wheel(common::kWheelJointNames[i]);
    const int body = model.FindJoint(wheel);
    if (body < 0) throw wbc::ConfigError("wbcd: no wheel joint " + wheel);
    wheel_joint_[i] = model.bodies()[static_cast<std::size_t>(body)].v_index - wbc::kBaseNv;
    wheel_body_[i] = body;
  }
  q_lower_ = model.JointLowerLimits();
  q_upper_ = model.JointUpperLimits();
  arm_root_body_ = model.FindJoint(config.robot.arm_root_joint);
  if (arm_root_body_ < 0) {
    throw wbc::ConfigError("wbcd: no arm root joint " + config.robot.arm_root_joint);
  }
  CheckMessageLayout(model, wheel_joint_, arm_root_body_);
  wheel_radius_m_ = config.robot.wheel_radius_m;
  sensors_ = backend->MakeState();
  cmd_ = backend->MakeCommand();
  state_ = controller_.MakeState();
  hold_ = controller_.MakeReference();
  hold_.posture = nominal_posture_;
  in_use_ = hold_;
  out_ = controller_.MakeOutput();
  incoming_.ref = hold_;
  ref_.ref = hold_;
}

RtLoop::~RtLoop() = default;

void RtLoop::ApplyCommands(bool healthy, std::int64_t now_us) noexcept {
  if (!ch_->commands.ReadLatest(&commands_now_)) return;
  // E-STOP first: of several requests in one tick the safest wins the first word.
  constexpr Request kOrder[] = {Request::kEstop, Request::kDamp, Request::kClearFault,
                                Request::kReleaseEstop, Request::kEnable};
  for (const Request r : kOrder) {
    const std::size_t k = static_cast<std::size_t>(r);
    if (commands_now_.count[k] != commands_seen_.count[k]) {
      commands_seen_.count[k] = commands_now_.count[k];
      if (r == Request::kClearFault && safety_.mode() == Mode::kFault) {
        // The drives' own faults first (a CiA 402 fault reset): they clear over the next cycles,
        // so an unhealthy clear is retried until they are back or the window closes.
        backend_->RequestFaultReset();
        if (!healthy) {
          clear_fault_until_us_ = now_us + kClearFaultWindowUs;
          continue;
        }
      }
      if (r == Request::kClearFault) clear_fault_until_us_ = 0;
      // ENABLE needs a robot the controller can take: a joint beyond its limit (a robot that
      // sank while damping) would fault at the first ACTIVE tick, with torque on a fallen robot.
      const bool ok = r == Request::kEnable ? healthy && !beyond_limit_ && Standing() : healthy;
      safety_.Apply(r, ok, tick_, now_us);
    }
  }
}

void RtLoop::MakeHoldReference() noexcept {
  const Eigen::VectorXd& q = state_.q;
  hold_.p_WG = wbc::ComputeCenterOfMass(model_, q, wbc::BodySubset::kQuadruped, &ws_);
  hold_.v_WG.setZero();
  hold_.a_WG.setZero();
  hold_.w_G.setZero();
  const Eigen::Quaterniond R_WB(q(6), q(3), q(4), q(5));
  hold_.R_WB = Eigen::Quaterniond(
      Eigen::AngleAxisd(Yaw(R_WB.normalized().toRotationMatrix()), Eigen::Vector3d::UnitZ()));
  hold_.w_WB_W.setZero();
  for (std::size_t i = 0; i < wheel_joint_.size(); ++i) {
    hold_.q_wheel(static_cast<Eigen::Index>(i)) = HereInReference(i);
  }
  hold_.qd_wheel.setZero();
  hold_.qdd_wheel.setZero();
  wbc::ForwardKinematics(model_, q, &ws_);
  const wbc::RigidTransform X_WE = wbc::FramePose(model_, ws_, ee_frame_);
  hold_.p_WE = X_WE.translation();
  hold_.R_WE = Eigen::Quaterniond(X_WE.rotation());
  hold_.v_WE.setZero();
  hold_.a_WE.setZero();
  hold_.w_WE.setZero();
  hold_.dw_WE.setZero();
  hold_.suspension_x_B = ref_.ref.suspension_x_B;
  // A hold pushes on nothing: the hand's force row off.
  hold_.hand_force_mode = wbc::HandForceMode::kNone;
  // Legs and wheels to the nominal posture, the arm where it is.
  hold_.posture = nominal_posture_;
  hold_.posture.segment<6>(kArmOffset) = q.segment<6>(wbc::kBaseNq + kArmOffset);
}

bool RtLoop::Standing() const noexcept {
  if (!measured_valid_) return false;
  const double up = (measured_.R_WB * Eigen::Vector3d::UnitZ()).z();
  const double height = measured_.p_WG.z() - measured_.ground_z;
  return up >= std::cos(kEnableMaxTiltRad) &&
         height >= safety_config_.governor.com_height_min_m - kEnableHeightMarginM;
}

void RtLoop::Measure() noexcept {
  const Eigen::VectorXd& q = state_.q;
  wbc::ForwardKinematics(model_, q, state_.v, &ws_);
  GovernorMeasurement& m = measured_;
  m.p_WG = wbc::CenterOfMassAtPlacements(model_, ws_, wbc::BodySubset::kQuadruped);
  m.R_WB = Eigen::Quaterniond(q(6), q(3), q(4), q(5)).normalized();
  const wbc::RigidTransform X_WE = wbc::FramePose(model_, ws_, ee_frame_);
  m.p_WE = X_WE.translation();
  m.R_WE = Eigen::Quaterniond(X_WE.rotation());
  m.p_WA = ws_.X_WB[static_cast<std::size_t>(arm_root_body_)].translation();
  double z = 0.0;
  m.p_W_hubs.setZero();
  for (std::size_t i = 0; i < wheel_joint_.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    m.q_wheel(k) = HereInReference(i);  // the governor compares it with the planner's
    m.qd_wheel(k) = state_.v(6 + wheel_joint_[i]);
    const auto b = static_cast<std::size_t>(wheel_body_[i]);
    z += ws_.X_WB[b].translation().z();
    m.p_W_hubs += 0.25 * ws_.X_WB[b].translation().head<2>();
    // Rolling without slip on level ground: hub velocity = qd r (axis x z).
    const Eigen::Matrix3d& R = ws_.X_WB[b].rotation();
    const Eigen::Vector3d roll = (R * model_.bodies()[b].axis_B).cross(Eigen::Vector3d::UnitZ());
    const double n2 = roll.squaredNorm();
    const Eigen::Vector3d v_hub = R * ws_.V[b].tail<3>();
    m.qd_wheel_rolling(k) = n2 > 1e-6 ? v_hub.dot(roll) / (n2 * wheel_radius_m_) : m.qd_wheel(k);
  }
  m.ground_z = 0.25 * z - wheel_radius_m_;
  // The base's velocities in W (v holds them in base coordinates): the CoM's velocity and the
  // quadruped's angular velocity up to the legs' own motion.
  m.v_WG = m.R_WB * state_.v.segment<3>(3);
  m.w_G = state_.v.head<3>();
  m.w_WB = m.R_WB * m.w_G;
  // The hand's: its body's spatial velocity (body coordinates) at the frame's origin.
  const wbc::Frame& f = model_.frames()[static_cast<std::size_t>(ee_frame_)];
  const auto b = static_cast<std::size_t>(f.body);
  const Eigen::Matrix3d& R_WBody = ws_.X_WB[b].rotation();
  const Eigen::Vector3d w_b = ws_.V[b].head<3>();
  const Eigen::Vector3d v_b = ws_.V[b].tail<3>() + w_b.cross(f.X_BF.translation());
  m.w_WE = R_WBody * w_b;
  m.v_WE = R_WBody * v_b;
}

double RtLoop::HereInReference(std::size_t i) const noexcept {
  // The wheel task tracks the reference plus the angle the terrain took beyond it
  // (docs/controller.md, "Terrain under the wheels"): "where the wheel is" in the reference's
  // terms is the measured angle less that offset, or a held wheel would be pulled on by it.
  return state_.q(wbc::kBaseNq + wheel_joint_[i]) -
         controller_.terrain().angle_offset()(static_cast<Eigen::Index>(i));
}

void RtLoop::RunController() noexcept {
  if (fresh_) {
    holding_ = false;
    in_use_ = ref_.ref;
    // The sample at this tick, not at its acceptance (reference_extrapolation.h).
    wbc::ExtrapolateReference(ref_age_s_, &in_use_);
    // A driven wheel tracks its rate only: its angle reference is where it is.
    for (std::size_t i = 0; i < wheel_joint_.size(); ++i) {
      if (ref_.wheel_modes[i] == reference_t::WHEEL_DRIVE) {
        in_use_.q_wheel(static_cast<Eigen::Index>(i)) = HereInReference(i);
      }
    }
  } else {
    if (!holding_) {
      MakeHoldReference();
      holding_ = true;
      safety_.Report(Reason::kStaleReference, tick_, snap_.monotonic_us);
    }
    for (std::size_t i = 0; i < wheel_joint_.size(); ++i) {
      // Braking: rate 0, and the angle held where the wheel is (kp of the wheels task).
      hold_.q_wheel(static_cast<Eigen::Index>(i)) = HereInReference(i);
    }
    in_use_ = hold_;
  }
  // The governor: whatever the reference, nothing beyond what the robot can follow.
  if (!controlled_last_tick_) governor_.Reset(measured_, in_use_);
  if (governor_.Apply(measured_, &in_use_)) ++governor_limited_ticks_;
  if (in_use_.hand_force_mode != wbc::HandForceMode::kNone) ++hand_force_ticks_;
  controller_.Update(state_, in_use_, &out_);
  controller_ran_ = true;
  if (out_.consecutive_failures >= safety_config_.qp_failure_ticks) {
    safety_.Fault(Reason::kQpFailure, tick_, snap_.monotonic_us);
  }
  cmd_.joint_torque = out_.tau;
}

void RtLoop::Tick(const TickTiming& timing) noexcept {
  const std::int64_t now = timing.wake_us;
  snap_.monotonic_us = now;
  controller_ran_ = false;

  // Read and estimate.
  const hal::IoStatus read = backend_->Read(now, &sensors_);
  Reason state_fault = Reason::kNone;
  hal_fault_ = backend_->fault();
  if (read != hal::IoStatus::kOk) {
    ++read_failures_;
    // A bus backend says why (a silent node, bus-off); otherwise the read itself failed.
    state_fault = hal_fault_.kind != hal::FaultKind::kNone ? ToReason(hal_fault_.kind)
                                                           : Reason::kBackendReadFailed;
  } else {
    state_fault = estimator_.Update(sensors_, &state_, &limit_joint_);
    // A joint beyond its position limit (a robot that sank while damping); a velocity beyond
    // the limit is a moment, not a posture, and does not count here.
    beyond_limit_ = false;
    if (state_fault == Reason::kJointLimit && limit_joint_ >= 0) {
      const double q = state_.q(wbc::kBaseNq + limit_joint_);
      const double margin = safety_config_.estimator.joint_limit_margin;
      beyond_limit_ = q < q_lower_(limit_joint_) - margin || q > q_upper_(limit_joint_) + margin;
    }
    // A joint beyond its limit is a fault of the control (ACTIVE) only. While damping the robot
    // sinks under gravity towards its limits by design, and with torque off nothing the daemon
    // does moves it; the state stays usable either way (and a fault can be cleared).
    if (state_fault == Reason::kJointLimit && !safety_.controller_active()) {
      state_fault = Reason::kNone;
    }
  }
  // Usable for damping: read, finite and in range; a joint beyond its limit still is.
  state_ok_ = state_fault == Reason::kNone || state_fault == Reason::kJointLimit;
  // The devices and buses: a fault there leaves the state usable (damping works) but not the
  // actuators; the backend names the node or bus.
  if (state_fault == Reason::kNone && hal_fault_.kind != hal::FaultKind::kNone) {
    state_fault = ToReason(hal_fault_.kind);
  }
  healthy_ = state_fault == Reason::kNone;
  // The measured CoM and hand: for the governor, and (in the snapshot) for the validator's
  // check of a stream that resumes after a gap.
  measured_valid_ = state_ok_;
  if (state_ok_) Measure();
  if (safety_.mode() == Mode::kInit && healthy_) {
    safety_.StartupDone(tick_, now);
    if (options_.autostart) safety_.Autostart(tick_, now);
  }
  if (!healthy_) {
    safety_.Fault(state_fault, tick_, now,
                  FaultDetail{hal_fault_.device, hal_fault_.bus, hal_fault_.code,
                              static_cast<std::int16_t>(
                                  state_fault == Reason::kJointLimit ? limit_joint_ : -1)});
  }

  // Commands, shutdown, timing faults.
  ApplyCommands(healthy_, now);
  if (clear_fault_until_us_ != 0) {
    if (healthy_ && now <= clear_fault_until_us_) {
      safety_.Apply(Request::kClearFault, true, tick_, now);
      clear_fault_until_us_ = 0;
    } else if (now > clear_fault_until_us_) {
      safety_.Apply(Request::kClearFault, false, tick_, now);  // refused and counted
      clear_fault_until_us_ = 0;
    }
  }
  if (ch_->shutdown.load(std::memory_order_relaxed)) safety_.Shutdown(tick_, now);
  if (timing.overrun_streak >= safety_config_.overrun_streak) {
    safety_.Fault(Reason::kOverrunStreak, tick_, now);
  }

  // Reference: the newest valid one, if it is still within its horizon.
  if (ch_->references.ReadLatest(&incoming_)) {
    ref_ = incoming_;
    have_ref_ = true;
  }
  fresh_ = have_ref_ && now - ref_.accepted_us <= ref_.valid_us;
  ref_age_s_ = fresh_ ? 1e-6 * static_cast<double>(now - ref_.accepted_us) : 0.0;

  // Controller (ACTIVE) or damping; then the end of damping phases.
  if (safety_.controller_active() && healthy_) {
    // A new control phase (ENABLE, or back from a commanded damp) starts from a clean slate.
    if (!controlled_last_tick_) controller_.Reset();
    RunController();
  } else {
    holding_ = false;  // a new hold is made from the state of the next ACTIVE tick
  }
  controlled_last_tick_ = controller_ran_;
  safety_.Advance(tick_, now);
  if (safety_.damping() && state_ok_) controller_.DampingTorque(state_, cmd_.joint_torque);

  // Write (only with torque on: otherwise torque off, brakes on). A damping phase without a
  // usable state (a silent node, a bus off) has no velocity to damp with: the actuators are
  // held instead (Idle: closed valves, brakes), which is safer than zero torque on a
  // hydraulic leg.
  bool wrote = false;
  if (safety_.torque_on() && (state_ok_ || !safety_.damping())) {
    if (backend_->Write(now, cmd_) == hal::IoStatus::kOk) {
      wrote = true;
    } else {
      ++write_failures_;
      safety_.Fault(Reason::kBackendWriteFailed, tick_, now);
    }
  }
  if (!wrote) {
    cmd_.joint_torque.setZero();
    // Torque off: a bus backend still runs its cycle (SYNC, heartbeat, drives held).
    if (backend_->Idle(now) != hal::IoStatus::kOk) ++write_failures_;
  }
  FillSnapshot(timing, MonotonicUs());
  ch_->snapshots.TryPush(snap_);
  ++tick_;
  ch_->heartbeat.store(static_cast<std::uint64_t>(tick_), std::memory_order_release);
}

void RtLoop::FillSnapshot(const TickTiming& timing, std::int64_t write_done_us) noexcept {
  snap_.hal_fault = hal_fault_;
  backend_->ReadHealth(&snap_.health);
  robot_state_t& s = snap_.state;
  s.utime = sensors_.stamp_us;
  s.tick = tick_;
  s.mode = static_cast<std::int8_t>(safety_.mode());
  const int na = robot_state_t::NUM_JOINTS;
  for (int i = 0; i < na; ++i) {
    s.q[i] = sensors_.joint_position(i);
    s.qd[i] = sensors_.joint_velocity(i);
    s.tau_measured[i] = sensors_.joint_torque(i);
    s.tau_commanded[i] = cmd_.joint_torque(i);
  }
  for (int k = 0; k < 3; ++k) {
    s.p_WB[k] = sensors_.base_position_W(k);
    s.w_WB_B[k] = state_.v(k);
    s.v_WBo_B[k] = state_.v(3 + k);
  }
  for (int k = 0; k < 4; ++k) s.quat_WB_xyzw[k] = sensors_.imu_orientation_WB.coeffs()(k);
  for (int w = 0; w < 4; ++w) {
    s.wheel_in_contact[w] = state_.wheel_in_contact[static_cast<std::size_t>(w)];
    for (int k = 0; k < 3; ++k) {
      s.f_contact_W[w][k] = controller_ran_ ? out_.contact_force(3 * w + k) : 0.0;
    }
  }
  snap_.transitions = safety_.transitions();
  for (std::int32_t n = std::max(0, snap_.transitions - SafetyStateMachine::kRecent);
       n < snap_.transitions; ++n) {
    snap_.recent[static_cast<std::size_t>(n % SafetyStateMachine::kRecent)] = safety_.recent(n);
  }
  snap_.holding = holding_ && safety_.controller_active();
  snap_.controller_status = static_cast<std::int8_t>(out_.status);
  snap_.qp_status = static_cast<std::int8_t>(out_.qp_status);
  snap_.qp_iterations = out_.qp_iterations;
  snap_.qp_active_constraints = out_.qp_active_constraints;
  snap_.qp_consecutive_failures = out_.consecutive_failures;
  snap_.qp_time_us = out_.times.qp * 1e6;
  snap_.num_tasks = controller_.num_tasks();
  for (int t = 0; t < snap_.num_tasks; ++t) {
    const int row = controller_.task_row(t);
    const int rows = controller_.task_row(t + 1) - row;
    snap_.task_error[static_cast<std::size_t>(t)] = out_.task_error.segment(row, rows).norm();
  }
  snap_.tick_time_us = static_cast<double>(write_done_us - timing.wake_us);
  snap_.period_us = timing.period_us;
  snap_.wakeup_latency_us = timing.wakeup_latency_us;
  snap_.overruns = timing.overruns;
  snap_.overrun_streak = timing.overrun_streak;
  snap_.reference_seq = have_ref_ ? ref_.seq : -1;
  snap_.reference_age_us = have_ref_ ? timing.wake_us - ref_.accepted_us : -1;
  snap_.read_failures = read_failures_;
  snap_.governor_limited_ticks = governor_limited_ticks_;
  snap_.hand_force_ticks = hand_force_ticks_;
  for (int k = 0; k < 4; ++k) {
    snap_.wheel_slip_ticks[static_cast<std::size_t>(k)] = controller_.slip().slip_ticks(k);
  }
  snap_.requests_refused = safety_.refused();
  snap_.requests_debounced = safety_.debounced();
  for (int k = 0; k < 3; ++k) {
    snap_.measured_p_WG[k] = measured_.p_WG(k);
    snap_.measured_p_WE[k] = measured_.p_WE(k);
  }
  snap_.measured_valid = measured_valid_;
  snap_.write_failures = write_failures_;
}

void RtLoop::Run() noexcept {
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  TickTiming timing;
  std::int64_t previous_wake_us = ToUs(next);
  while (!safety_.shutdown_complete()) {
    next = AddNs(next, period_ns_);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) == EINTR) {
    }
    timing.wake_us = MonotonicUs();
    timing.wakeup_latency_us = static_cast<double>(timing.wake_us - ToUs(next));
    wakeup_latency_.Add(timing.wakeup_latency_us);
    timing.period_us = static_cast<double>(timing.wake_us - previous_wake_us);
    previous_wake_us = timing.wake_us;
    Tick(timing);
    // Overrun: the work ran past the next deadline. Skip it: the schedule restarts from now,
    // one period later, instead of firing the missed ticks back to back.
    timespec end{};
    clock_gettime(CLOCK_MONOTONIC, &end);
    if (ToUs(end) > ToUs(next) + period_ns_ / 1000) {
      ++timing.overruns;
      ++timing.overrun_streak;
      next = end;
    } else {
      timing.overrun_streak = 0;
    }
  }
  ch_->loop_done.store(true, std::memory_order_release);
}

}  // namespace wbcd
