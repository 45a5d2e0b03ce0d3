# wbcd-status: the daemon's state in a terminal (docs/tools.md, "The status view"). Included
# from tools/CMakeLists.txt, so CMAKE_CURRENT_SOURCE_DIR is tools/. It reads the state port
# with the daemon's own udpm receiver (wbcd::daemon).
add_executable(wbcd-status status/wbcd_status_main.cc status/status_view.cc)
wbcd_target_settings(wbcd-status)
target_include_directories(wbcd-status PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(wbcd-status PRIVATE wbcd::daemon wbcd::config wbcd::lcmtypes
  nlohmann_json::nlohmann_json)
install(TARGETS wbcd-status RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
