# Simulation tool (docs/simulation.md, "wbcd-sim"): wbcd-sim. Included from tools/CMakeLists.txt, so
# CMAKE_CURRENT_SOURCE_DIR is tools/.
# The report (CSV, summary.json, plots) is a library: wbcd-log (tools/log) writes the same.
add_library(wbcd_sim_report STATIC sim/sim_report.cc)
wbcd_target_settings(wbcd_sim_report)
target_include_directories(wbcd_sim_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wbcd_sim_report PUBLIC wbcd::scenario PRIVATE nlohmann_json::nlohmann_json)

add_executable(wbcd-sim
  sim/wbcd_sim_main.cc
)
wbcd_target_settings(wbcd-sim)
target_include_directories(wbcd-sim PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(wbcd-sim PRIVATE wbcd_sim_report wbcd::scenario wbcd::config wbcd::common
  yaml-cpp nlohmann_json::nlohmann_json)
