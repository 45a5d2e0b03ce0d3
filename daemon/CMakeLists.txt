# daemon: the configuration loader, the lock-free primitives, and wbcd itself.
find_package(Threads REQUIRED)
add_library(wbcd_config
  config/config_loader.cc
  config/can_map_loader.cc
  config/controller_setup.cc
)
add_library(wbcd::config ALIAS wbcd_config)
wbcd_target_settings(wbcd_config)
target_include_directories(wbcd_config PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(wbcd_config PUBLIC wbcd::wbc_controller wbcd::hal_can_map PRIVATE wbcd::common yaml-cpp)

# Lock-free primitives between the RT thread and the others (header-only; docs/daemon.md,
# "Lock-free primitives").
add_library(wbcd_rt INTERFACE)
add_library(wbcd::rt ALIAS wbcd_rt)
target_include_directories(wbcd_rt INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_compile_features(wbcd_rt INTERFACE cxx_std_20)

# The daemon (docs/daemon.md): everything but main in a library, so that the tests drive the RT loop,
# the state machine and the validator directly.
# The state machine and the reference validator need no wbc library (headers only: Eigen, the
# LCM types): the sanitizer builds of their tests stay small.
add_library(wbcd_daemon_core
  safety_state_machine.cc
  reference_validator.cc
  command_gate.cc
  hal_warnings.cc
)
wbcd_target_settings(wbcd_daemon_core)
target_include_directories(wbcd_daemon_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(wbcd_daemon_core PUBLIC wbcd::lcmtypes)

add_library(wbcd_daemon
  reference_convert.cc
  estimator.cc
  rt_loop.cc
  reference_governor.cc
  rt_setup.cc
  sd_notify.cc
  lcm_bridge.cc
  lcm_udp_receiver.cc
)
add_library(wbcd::daemon ALIAS wbcd_daemon)
wbcd_target_settings(wbcd_daemon)
target_include_directories(wbcd_daemon PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
# The daemon core runs on any hal::Backend and links none (docs/architecture.md, "Layers").
target_link_libraries(wbcd_daemon PUBLIC wbcd_daemon_core wbcd::config wbcd::rt wbcd::lcmtypes wbcd::hal
  wbcd::wbc_controller PkgConfig::SYSTEMD Threads::Threads PRIVATE wbcd::estimation)

# The backend the configuration names: linked by the wbcd main (and the tests that run the loop
# on a backend); sim_backend and scenario PRIVATE, so that nothing above sees Bullet.
add_library(wbcd_backend_factory backend_factory.cc)
add_library(wbcd::backend_factory ALIAS wbcd_backend_factory)
wbcd_target_settings(wbcd_backend_factory)
target_include_directories(wbcd_backend_factory PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(wbcd_backend_factory PUBLIC wbcd::config wbcd::hal PRIVATE
  wbcd::hal_can_backend wbcd::sim_backend wbcd::scenario)

add_executable(wbcd wbcd_main.cc config_check.cc)
wbcd_target_settings(wbcd)
target_link_libraries(wbcd PRIVATE wbcd::daemon wbcd::backend_factory wbcd::common)

# Where the units expect them (systemd/wbcd.service, wbcd-planner.service: /usr/lib/wbcd/NAME).
include(GNUInstallDirs)
install(TARGETS wbcd RUNTIME DESTINATION lib/wbcd)

# wbcd-cmd: operator requests (enable, damp, estop, clear-fault) over LCM.
add_executable(wbcd-cmd ${PROJECT_SOURCE_DIR}/tools/cmd/wbcd_cmd_main.cc)
wbcd_target_settings(wbcd-cmd)
target_include_directories(wbcd-cmd PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(wbcd-cmd PRIVATE wbcd::config wbcd::common wbcd::lcmtypes)
install(TARGETS wbcd-cmd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
