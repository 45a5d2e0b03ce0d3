# Logging and monitoring tests (issue 7, item 5): wbcd-log on logs the test writes.
# Paths relative to test/.
wbcd_add_gtest(log_tool_test
  SOURCES log/log_tool_test.cc
  LIBS wbcd_sim_report wbcd::sim_backend wbcd::config wbcd::lcmtypes wbcd_test_support
       nlohmann_json::nlohmann_json)
add_dependencies(log_tool_test wbcd-log)
target_compile_definitions(log_tool_test PRIVATE WBCD_LOG_TOOL="$<TARGET_FILE:wbcd-log>")
