# planner: the missions of the paper (drive, door, wall) as reference generators, and the arm
# IK. A library: wbcd-sim runs it in the closed loop and the wbcd-planner process links it
# (docs/planner.md).
set(PLANNER_SOURCES)
include(${CMAKE_CURRENT_SOURCE_DIR}/sources.cmake)
add_library(planner ${PLANNER_SOURCES})
add_library(wbcd::planner ALIAS planner)
wbcd_target_settings(planner)
target_include_directories(planner PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(planner PUBLIC wbcd::wbc_controller)
