# wbcd-status: the daemon's state in a terminal (docs/tools.md, "The status view"). Included
# from tools/CMakeLists.txt, so CMAKE_CURRENT_SOURCE_DIR is tools/. The view is a library of its
# own (test/cli's status_view_unit_test feeds it messages); the main reads the state port with
# the daemon's own udpm receiver (wbcd::daemon).
add_library(wbcd_status_view STATIC status/status_view.cc)
wbcd_target_settings(wbcd_status_view)
target_include_directories(wbcd_status_view PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wbcd_status_view PUBLIC wbcd::lcmtypes nlohmann_json::nlohmann_json)

add_executable(wbcd-status status/wbcd_status_main.cc)
wbcd_target_settings(wbcd-status)
target_include_directories(wbcd-status PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(wbcd-status PRIVATE wbcd_status_view wbcd::daemon wbcd::config wbcd::common)
install(TARGETS wbcd-status RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
