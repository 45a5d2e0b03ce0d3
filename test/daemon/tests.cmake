# Daemon tests (docs/daemon.md): lock-free primitives, LCM types, systemd units. Paths relative to
# test/. scripts/test-sanitizers builds the target wbcd_daemon_tests under tsan and asan and runs
# `ctest -R daemon`: every test registered here starts with daemon_ except systemd_units_test,
# lcmtypes_jar_test and lcmtypes_interop_test, which have nothing to sanitize.

find_package(Threads REQUIRED)

# The malloc-counting guard without wbc: the daemon tests then build in seconds under the
# sanitizers (no Eigen-heavy library to instrument). Only a path to Eigen's headers is needed.
add_library(wbcd_daemon_test_support STATIC support/no_alloc_guard.cc)
wbcd_target_settings(wbcd_daemon_test_support)
target_include_directories(wbcd_daemon_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wbcd_daemon_test_support PUBLIC Eigen3::Eigen)

wbcd_add_gtest(daemon_latest_mailbox_test
  SOURCES daemon/latest_mailbox_test.cc
  LIBS wbcd::rt wbcd_daemon_test_support)
wbcd_add_gtest(daemon_spsc_ring_test
  SOURCES daemon/spsc_ring_test.cc
  LIBS wbcd::rt wbcd_daemon_test_support)
wbcd_add_gtest(daemon_rt_stress_test
  SOURCES daemon/rt_stress_test.cc
  LIBS wbcd::rt Threads::Threads)
wbcd_add_gtest(daemon_lcmtypes_test
  SOURCES daemon/lcmtypes_test.cc
  LIBS wbcd::lcmtypes wbcd::wbc_controller)
target_include_directories(daemon_lcmtypes_test PRIVATE ${PROJECT_SOURCE_DIR})

add_custom_target(wbcd_daemon_tests DEPENDS
  daemon_latest_mailbox_test daemon_spsc_ring_test daemon_rt_stress_test daemon_lcmtypes_test)

# systemd-analyze verify on every unit (not under the sanitizers: no "daemon" in its name). The
# daemon binaries wbcd and wbcd-planner are passed as NAME=PATH (a unit naming a binary that is
# not a target here is verified against a stub, and the script says so).
find_program(SYSTEMD_ANALYZE systemd-analyze)
if(SYSTEMD_ANALYZE)
  set(built_daemon_binaries)
  foreach(binary IN ITEMS wbcd wbcd-planner)
    if(TARGET ${binary})
      list(APPEND built_daemon_binaries "${binary}=$<TARGET_FILE:${binary}>")
    endif()
  endforeach()
  add_test(NAME systemd_units_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/daemon/systemd_units_test.sh
            ${PROJECT_SOURCE_DIR}/systemd ${CMAKE_CURRENT_BINARY_DIR}/systemd_units_test
            ${built_daemon_binaries})
  set_tests_properties(systemd_units_test PROPERTIES TIMEOUT 60)
else()
  message(STATUS "wbcd: systemd-analyze not found: systemd_units_test is not registered")
endif()

# The types jar as lcm-spy sees it: lcm.util.ClassDiscoverer (the class scan lcm-spy runs)
# lists all five wbcd types.
if(WBCD_LCMTYPES_JAR)
  add_test(NAME lcmtypes_jar_test
    COMMAND sh -c "n=$(${Java_JAVA_EXECUTABLE} -cp ${WBCD_LCM_JAR}:${WBCD_LCMTYPES_JAR} \
lcm.util.ClassDiscoverer | grep -cE ' class wbcd\\.(robot_state_t|reference_t|command_t|\
wbc_status_t|hal_status_t)$'); echo \"wbcd types found: $n\"; test \"$n\" -eq 5")
  set_tests_properties(lcmtypes_jar_test PROPERTIES TIMEOUT 60)

  # C++ encodes, Java (the classes lcm-spy loads) decodes and re-encodes the same bytes.
  add_executable(lcmtypes_sample_writer daemon/lcmtypes_sample_writer.cc)
  wbcd_target_settings(lcmtypes_sample_writer)
  target_include_directories(lcmtypes_sample_writer PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(lcmtypes_sample_writer PRIVATE wbcd::lcmtypes)
  set(interop_dir ${CMAKE_CURRENT_BINARY_DIR}/lcmtypes_interop)
  add_test(NAME lcmtypes_interop_test
    COMMAND sh -c "mkdir -p ${interop_dir} && $<TARGET_FILE:lcmtypes_sample_writer> ${interop_dir} && ${Java_JAVA_EXECUTABLE} -cp ${WBCD_LCM_JAR}:${WBCD_LCMTYPES_JAR} ${CMAKE_CURRENT_SOURCE_DIR}/daemon/LcmInterop.java ${interop_dir}")
  set_tests_properties(lcmtypes_interop_test PROPERTIES TIMEOUT 120)

  # Built with the daemon tests too, so that building only wbcd_daemon_tests leaves no test
  # without what it checks.
  add_dependencies(wbcd_daemon_tests wbcd_lcmtypes_jar lcmtypes_sample_writer)
endif()

# The daemon itself: the state machine and the reference validator (small: no wbc
# library), the RT loop on the sim backend.
wbcd_add_gtest(daemon_safety_state_machine_test
  SOURCES daemon/safety_state_machine_test.cc
  LIBS wbcd_daemon_core)
wbcd_add_gtest(daemon_estimator_test
  SOURCES daemon/estimator_test.cc
  LIBS wbcd::daemon wbcd::config wbcd::estimation wbcd_daemon_test_support)
wbcd_add_gtest(daemon_reference_validator_test
  SOURCES daemon/reference_validator_test.cc
  LIBS wbcd_daemon_core)
wbcd_add_gtest(daemon_rt_loop_test
  SOURCES daemon/rt_loop_test.cc
  LIBS wbcd::daemon wbcd::backend_factory wbcd::scenario wbcd_daemon_test_support)
# The governor's property over seconds of closed loop (84 runs of 3 s): label scenario, and no
# "daemon" in the name, so the sanitizer passes (ctest -R daemon) leave it to the ci pass.
wbcd_add_gtest(reference_governor_test
  SOURCES daemon/reference_governor_test.cc
  LIBS wbcd::daemon wbcd::backend_factory wbcd::scenario
  LABELS scenario)
# systemd/wbcd.service's TimeoutStopSec against the longest damping phase the loader accepts.
wbcd_add_gtest(systemd_stop_timeout_test
  SOURCES daemon/systemd_stop_timeout_test.cc
  LIBS wbcd::config)
wbcd_add_gtest(daemon_latency_histogram_test
  SOURCES daemon/latency_histogram_test.cc
  LIBS wbcd_daemon_test_support)
wbcd_add_gtest(daemon_command_gate_test
  SOURCES daemon/command_gate_test.cc
  LIBS wbcd_daemon_core)
wbcd_add_gtest(daemon_lcm_udp_receiver_test
  SOURCES daemon/lcm_udp_receiver_test.cc
  LIBS wbcd::daemon)
wbcd_add_gtest(daemon_hal_warnings_test
  SOURCES daemon/hal_warnings_test.cc
  LIBS wbcd_daemon_core)
wbcd_add_gtest(daemon_lcm_bridge_test
  SOURCES daemon/lcm_bridge_test.cc
  LIBS wbcd::daemon)
wbcd_add_gtest(daemon_reference_convert_test
  SOURCES daemon/reference_convert_test.cc
  LIBS wbcd::daemon)
add_dependencies(wbcd_daemon_tests daemon_safety_state_machine_test
  daemon_reference_validator_test daemon_estimator_test daemon_command_gate_test
  daemon_lcm_udp_receiver_test
  daemon_rt_loop_test daemon_latency_histogram_test
  daemon_hal_warnings_test daemon_lcm_bridge_test daemon_reference_convert_test)

# End to end over LCM udpm inside a private network namespace (scripts/lcm-netns; exit 77, a
# skip, where none can be made): wbcd + wbcd-planner on loopback.
add_executable(daemon_e2e_test daemon/daemon_e2e_test.cc)
wbcd_target_settings(daemon_e2e_test)
target_include_directories(daemon_e2e_test PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(daemon_e2e_test PRIVATE wbcd::lcmtypes GTest::gtest GTest::gtest_main)
target_compile_definitions(daemon_e2e_test PRIVATE WBCD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  WBCD_DAEMON_BIN_DIR="$<TARGET_FILE_DIR:wbcd>")
add_dependencies(daemon_e2e_test wbcd wbcd-planner)
add_test(NAME daemon_e2e_test
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/lcm-netns $<TARGET_FILE:daemon_e2e_test>)
# Label realtime: the processes run against the wall clock, which an -O0 build cannot keep up
# with (leave it out of a debug-preset run: -LE realtime; the sanitizer passes run it, relaxed).
set_tests_properties(daemon_e2e_test PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77 LABELS realtime)
add_dependencies(wbcd_daemon_tests daemon_e2e_test)

# The door mission in real time through wbcd, wbcd-planner and lcm-logger, converted by
# wbcd-log (scripts/run-mission). Label scenario: Release pass only; RUN_SERIAL: it is paced by
# the wall clock, so it runs alone.
wbcd_add_gtest(door_mission_e2e_test
  SOURCES daemon/door_mission_test.cc
  LIBS nlohmann_json::nlohmann_json
  LABELS scenario
  TIMEOUT 120)
target_include_directories(door_mission_e2e_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(door_mission_e2e_test PRIVATE WBCD_BUILD_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(door_mission_e2e_test wbcd wbcd-planner wbcd-log)
set_tests_properties(door_mission_e2e_test PROPERTIES RUN_SERIAL TRUE)

# The RT loop over the CAN backend against the rig (in-memory buses): the VM test's closed loop
# without the VM, at 1 kHz and at the VM's 50 Hz.
# Label scenario: closed loops of seconds (15 s of a fault and its recovery at 1 kHz), Release
# only like the missions.
wbcd_add_gtest(can_rt_loop_test
  SOURCES daemon/can_rt_loop_test.cc
  LIBS wbcd::daemon wbcd::hal_can_backend wbcd::scenario wbcd::rig_engine wbcd::planner
  LABELS scenario)

# A hostile process on the loopback against the daemon, planner and logger (lcm-netns).
include(${CMAKE_CURRENT_SOURCE_DIR}/daemon/adversarial_lcm_test.cmake)
