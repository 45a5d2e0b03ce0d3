# Logging and monitoring tests (docs/logging.md, "Tests"): wbcd-log on logs the test writes, wbcd-spy
# under Xvfb. Paths relative to test/.
wbcd_add_gtest(log_tool_test
  SOURCES log/log_tool_test.cc
  LIBS wbcd_sim_report wbcd::scenario wbcd::config wbcd::lcmtypes wbcd_test_support
       nlohmann_json::nlohmann_json)
add_dependencies(log_tool_test wbcd-log)
target_compile_definitions(log_tool_test PRIVATE WBCD_LOG_TOOL="$<TARGET_FILE:wbcd-log>")

# Every wbcd type on its channel at 50 Hz, for the logger and lcm-spy tests.
add_executable(spy_publisher log/spy_publisher.cc)
wbcd_target_settings(spy_publisher)
target_link_libraries(spy_publisher PRIVATE wbcd::lcmtypes)

# wbcd-logger.service's ExecStart in a private network namespace, rotated by SIGHUP, read back by
# wbcd-log. Exit 77 = skipped (no network namespace).
find_program(JQ jq)
if(JQ)
  add_test(NAME logger_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/log/logger_test.sh
            ${PROJECT_SOURCE_DIR}/systemd/wbcd-logger.service $<TARGET_FILE:spy_publisher>
            $<TARGET_FILE:wbcd-log> ${PROJECT_SOURCE_DIR}/config/wbcd.yaml
            ${CMAKE_CURRENT_BINARY_DIR}/logger_test ${PROJECT_SOURCE_DIR}/scripts/lcm-netns)
  set_tests_properties(logger_test PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77)
endif()

# wbcd-spy: lcm-spy started by the script, under Xvfb, in a private network namespace, against
# spy_publisher; SpyProbe (a Java agent) reads lcm-spy's channel table. Exit 77 = skipped, with
# the missing prerequisite named in the output.
if(WBCD_LCMTYPES_JAR)

  set(probe_dir ${CMAKE_CURRENT_BINARY_DIR}/spy_probe)
  set(probe_jar ${CMAKE_CURRENT_BINARY_DIR}/spy_probe.jar)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/spy_probe.manifest "Premain-Class: SpyProbe\n")
  add_custom_command(
    OUTPUT ${probe_jar}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${probe_dir}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${probe_dir}
    COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -encoding UTF-8 -d ${probe_dir}
            ${CMAKE_CURRENT_SOURCE_DIR}/log/SpyProbe.java
    COMMAND ${Java_JAR_EXECUTABLE} cfm ${probe_jar} ${CMAKE_CURRENT_BINARY_DIR}/spy_probe.manifest
            -C ${probe_dir} .
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/log/SpyProbe.java
    COMMENT "javac + jar: spy_probe.jar (test agent for wbcd-spy)"
    VERBATIM)
  add_custom_target(spy_probe_jar ALL DEPENDS ${probe_jar})
  add_dependencies(spy_publisher spy_probe_jar wbcd_lcmtypes_jar)

  add_test(NAME spy_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/log/spy_test.sh ${PROJECT_BINARY_DIR}/tools/wbcd-spy
            $<TARGET_FILE:spy_publisher> ${probe_jar} ${CMAKE_CURRENT_BINARY_DIR}/spy_test
            ${PROJECT_SOURCE_DIR}/scripts/lcm-netns $<TARGET_FILE:wbcd>
            ${PROJECT_SOURCE_DIR}/config/wbcd.yaml)
  add_dependencies(spy_publisher wbcd)
  set_tests_properties(spy_test PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
endif()
