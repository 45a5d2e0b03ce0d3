# Simulation tool (issue 6): wbcd-sim. Included from tools/CMakeLists.txt, so
# CMAKE_CURRENT_SOURCE_DIR is tools/.
add_executable(wbcd-sim
  sim/wbcd_sim_main.cc
  sim/sim_report.cc
)
wbcd_target_settings(wbcd-sim)
target_include_directories(wbcd-sim PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(wbcd-sim PRIVATE wbcd::sim_backend wbcd::config yaml-cpp
  nlohmann_json::nlohmann_json)
