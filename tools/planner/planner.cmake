# wbcd-planner (docs/planner.md, "The planner process"): the process that runs a mission of
# planner/ over LCM. A process, like wbcd-sim, above the libraries it joins: the daemon's LCM
# conversions and udpm receiver, the scenario files, the planner (docs/architecture.md, "Layers").
# Included from tools/CMakeLists.txt. Its binary sits beside wbcd's in the build tree, as the two
# are installed together in /usr/lib/wbcd (the units, scripts/run-mission and the tests run them
# from there).
add_executable(wbcd-planner planner/wbcd_planner_main.cc)
wbcd_target_settings(wbcd-planner)
target_include_directories(wbcd-planner PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(wbcd-planner PRIVATE wbcd::daemon wbcd::planner wbcd::scenario wbcd::common)
set_target_properties(wbcd-planner PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/daemon)
install(TARGETS wbcd-planner RUNTIME DESTINATION lib/wbcd)
