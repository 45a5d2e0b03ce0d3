// spy_publisher URL SECONDS STATE REFERENCE COMMAND STATUS HAL_STATUS
//
// Test helper of spy_test.sh: publishes one message of each wbcd type on its channel every
// 20 ms (50 Hz) for SECONDS over LCM at URL, so that lcm-spy has every channel to decode. Only
// ever run inside a private network namespace (the test makes one). Exit 0, or 1 if LCM is not
// usable (no multicast route).

#include <time.h>

#include <lcm/lcm-cpp.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>

#include <wbcd/command_t.hpp>
#include <wbcd/hal_status_t.hpp>
#include <wbcd/reference_t.hpp>
#include <wbcd/robot_state_t.hpp>
#include <wbcd/wbc_status_t.hpp>

int main(int argc, char** argv) {
  if (argc != 8) {
    std::fprintf(stderr,
                 "usage: spy_publisher URL SECONDS STATE REFERENCE COMMAND STATUS HAL_STATUS\n");
    return 1;
  }
  lcm::LCM lcm(argv[1]);
  if (!lcm.good()) {
    std::fprintf(stderr, "spy_publisher: LCM at %s is not usable\n", argv[1]);
    return 1;
  }
  const double seconds = std::atof(argv[2]);
  wbcd::robot_state_t state{};
  state.quat_WB_xyzw[3] = 1.0;
  state.p_WB[2] = 0.5785;  // standing base height [m]
  state.mode = wbcd::wbc_status_t::MODE_ACTIVE;
  wbcd::reference_t reference{};
  reference.quat_WB_xyzw[3] = 1.0;
  reference.quat_WE_xyzw[3] = 1.0;
  reference.validity_us = 50000;
  wbcd::command_t command{};
  command.source = "spy_test";
  wbcd::wbc_status_t status{};
  status.num_tasks = 1;
  status.task_name = {"com"};
  status.task_error = {0.0};
  wbcd::hal_status_t hal{};
  hal.num_devices = 1;
  hal.device_name = {"sim"};
  hal.device_state = {wbcd::hal_status_t::DEVICE_ENABLED};
  hal.device_error_code = {0};
  hal.device_age_us = {0};
  hal.device_timeouts = {0};
  hal.device_emcy_count = {0};
  hal.device_rx_frames = {0};
  hal.device_bad_frames = {0};
  hal.device_resets = {0};
  hal.num_buses = 0;

  const long n = static_cast<long>(seconds * 50.0);
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  for (long k = 0; k < n; ++k) {
    const std::int64_t us = static_cast<std::int64_t>(k) * 20000;
    state.utime = reference.utime = command.utime = status.utime = hal.utime = us;
    state.tick = status.tick = hal.tick = k;
    reference.seq = command.seq = k + 1;
    lcm.publish(argv[3], &state);
    lcm.publish(argv[4], &reference);
    lcm.publish(argv[5], &command);
    lcm.publish(argv[6], &status);
    lcm.publish(argv[7], &hal);
    next.tv_nsec += 20'000'000L;
    if (next.tv_nsec >= 1'000'000'000L) {
      next.tv_nsec -= 1'000'000'000L;
      ++next.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
  }
  return 0;
}
