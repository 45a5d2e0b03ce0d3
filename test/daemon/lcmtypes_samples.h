#pragma once
// Sample values of every wbcd LCM type, every field set to something distinct: used by the
// round-trip test and by the sample writer of the C++ -> Java check (lcmtypes_interop_test).

#include <cstdint>
#include <type_traits>
#include <wbcd/command_t.hpp>
#include <wbcd/hal_status_t.hpp>
#include <wbcd/reference_t.hpp>
#include <wbcd/robot_state_t.hpp>
#include <wbcd/wbc_status_t.hpp>

namespace wbcd::test {

using wbcd::reference_t;
using wbcd::robot_state_t;

// Distinct, non-trivial values: k-th call gives a different number with a fractional part.
struct Filler {
  double next = 0.0;
  double operator()() { return next += 1.25; }
};

template <typename T, std::size_t M>
void Fill(T (&a)[M], Filler* f) {
  for (auto& x : a) {
    if constexpr (std::is_array_v<T>) {
      Fill(x, f);
    } else {
      x = static_cast<T>((*f)());
    }
  }
}

inline robot_state_t MakeRobotState() {
  Filler f;
  robot_state_t m{};
  m.utime = 1'700'000'123'456;
  m.tick = 123'456'789;
  m.mode = wbcd::wbc_status_t::MODE_ACTIVE;
  Fill(m.q, &f);
  Fill(m.qd, &f);
  Fill(m.tau_measured, &f);
  Fill(m.tau_commanded, &f);
  Fill(m.p_WB, &f);
  Fill(m.quat_WB_xyzw, &f);
  Fill(m.w_WB_B, &f);
  Fill(m.v_WBo_B, &f);
  Fill(m.f_contact_W, &f);
  m.wheel_in_contact[0] = true;
  m.wheel_in_contact[2] = true;
  return m;
}

inline reference_t MakeReference() {
  Filler f;
  reference_t m{};
  m.utime = 42;
  m.seq = 7;
  m.validity_us = 50'000;
  Fill(m.p_WG, &f);
  Fill(m.v_WG, &f);
  Fill(m.a_WG, &f);
  Fill(m.w_G, &f);
  Fill(m.quat_WB_xyzw, &f);
  Fill(m.w_WB_W, &f);
  m.wheel_mode[1] = reference_t::WHEEL_DRIVE;
  m.wheel_mode[3] = reference_t::WHEEL_DRIVE;
  Fill(m.q_wheel, &f);
  Fill(m.qd_wheel, &f);
  Fill(m.qdd_wheel, &f);
  Fill(m.p_WE, &f);
  Fill(m.v_WE, &f);
  Fill(m.a_WE, &f);
  Fill(m.quat_WE_xyzw, &f);
  Fill(m.w_WE, &f);
  Fill(m.dw_WE, &f);
  Fill(m.suspension_x_B, &f);
  m.use_arm_posture = true;
  Fill(m.q_arm_posture, &f);
  m.hand_force_mode = reference_t::HAND_FORCE_LIMIT;
  Fill(m.hand_force_axis_W, &f);
  m.hand_force_n = 12.5;
  return m;
}

inline wbcd::command_t MakeCommand() {
  wbcd::command_t m{};
  m.utime = 99;
  m.seq = 3;
  m.request = wbcd::command_t::REQUEST_ESTOP;
  m.source = "operator";
  return m;
}

inline wbcd::wbc_status_t MakeWbcStatus() {
  wbcd::wbc_status_t m{};
  m.utime = 1000;
  m.tick = 1;
  m.mode = wbcd::wbc_status_t::MODE_DAMPING;
  m.previous_mode = wbcd::wbc_status_t::MODE_ACTIVE;
  m.reason = wbcd::wbc_status_t::REASON_STALE_REFERENCE;
  m.transition_utime = 900;
  m.transition_tick = 2;
  m.transitions = 3;
  m.reason_text = "no valid reference for 120 ms";
  m.controller_status = 3;
  m.qp_status = 2;
  m.qp_iterations = 17;
  m.qp_active_constraints = 5;
  m.qp_consecutive_failures = 4;
  m.qp_time_us = 61.5;
  m.qp_time_max_us = 99.25;
  m.num_tasks = 3;
  m.task_name = {"com", "wheels", "end_effector"};
  m.task_error = {0.5, 1.5, 2.5};
  m.tick_time_us = 80.5;
  m.tick_time_max_us = 120.75;
  m.period_min_us = 950.0;
  m.period_max_us = 1100.0;
  m.wakeup_latency_max_us = 60.0;
  m.overruns = 11;
  m.overrun_streak = 1;
  m.references_accepted = 1000;
  m.references_rejected_decode = 1;
  m.references_rejected_nan = 2;
  m.references_rejected_range = 3;
  m.references_rejected_rate = 4;
  m.references_rejected_seq = 5;
  m.reference_age_us = 120'000;
  m.hand_force_ticks = 600;
  m.commands_accepted = 6;
  m.commands_rejected = 7;
  m.state_ring_dropped = 8;
  m.reference_mailbox_overwritten = 9;
  return m;
}

inline wbcd::hal_status_t MakeHalStatus() {
  wbcd::hal_status_t m{};
  m.utime = 5;
  m.tick = 6;
  m.backend = wbcd::hal_status_t::BACKEND_CAN;
  m.read_failures = 1;
  m.write_failures = 2;
  m.num_devices = 2;
  m.device_name = {"lf_wheel", "lf_hfe"};
  m.device_state = {wbcd::hal_status_t::DEVICE_ENABLED, wbcd::hal_status_t::DEVICE_FAULT};
  m.device_error_code = {0, 0x2310};
  m.device_age_us = {900, 15'000};
  m.device_timeouts = {0, 3};
  m.device_emcy_count = {0, 1};
  m.device_rx_frames = {100'000, 99'000};
  m.device_bad_frames = {0, 7};
  m.device_resets = {1, 0};
  m.num_buses = 1;
  m.bus_name = {"can0"};
  m.bus_state = {wbcd::hal_status_t::BUS_ERROR_PASSIVE};
  m.bus_rx_frames = {1'000'000};
  m.bus_tx_frames = {2'000'000};
  m.bus_error_frames = {12};
  m.bus_tx_dropped = {1};
  m.bus_rx_dropped = {3};
  m.bus_bad_frames = {4};
  m.bus_load = {0.42};
  return m;
}

}  // namespace wbcd::test
