# Logging and monitoring tools (docs/logging.md): wbcd-log and wbcd-spy. Included from
# tools/CMakeLists.txt, so CMAKE_CURRENT_SOURCE_DIR is tools/.
#
# wbcd_log_replay: an LCM log -> sim::TickRecord (a library: test/log drives it directly). It
# reads the scenario files with sim_backend's loader.
add_library(wbcd_log_replay STATIC log/log_replay.cc)
wbcd_target_settings(wbcd_log_replay)
target_include_directories(wbcd_log_replay PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wbcd_log_replay
  PUBLIC wbcd_sim_report wbcd::scenario wbcd::planner wbcd::config wbcd::lcmtypes
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json)

add_executable(wbcd-log log/wbcd_log_main.cc)
wbcd_target_settings(wbcd-log)
target_link_libraries(wbcd-log PRIVATE wbcd_log_replay wbcd::common)

# wbcd-spy: lcm-spy with the wbcd types jar (Debian's /usr/bin/lcm-spy does not start on Java
# 17). The build tree's copy points at the build tree's jar; the installed one at
# ${datadir}/wbcd/wbcd_lcmtypes.jar, where lcmtypes/ installs it.
include(GNUInstallDirs)
set(WBCD_SPY_DEFAULT_JAR ${WBCD_LCMTYPES_JAR})
configure_file(spy/wbcd-spy ${CMAKE_CURRENT_BINARY_DIR}/wbcd-spy @ONLY)
set(WBCD_SPY_DEFAULT_JAR ${CMAKE_INSTALL_FULL_DATADIR}/wbcd/wbcd_lcmtypes.jar)
configure_file(spy/wbcd-spy ${CMAKE_CURRENT_BINARY_DIR}/install/wbcd-spy @ONLY)
install(TARGETS wbcd-log RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS ${CMAKE_CURRENT_BINARY_DIR}/install/wbcd-spy DESTINATION ${CMAKE_INSTALL_BINDIR})
