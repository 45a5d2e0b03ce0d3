# The command-line convention of every tool (docs/tools.md): one gtest executable running the
# built binaries, one ctest per tool (cli_TOOL) so that a failure names the tool.
set(WBCD_CLI_TOOLS wbcd wbcd-planner wbcd-cmd wbcd-rig wbcd-sim wbcd-log wbcd-model wbcd-qp
  wbcd-status)
add_executable(cli_convention_test cli/cli_convention_test.cc)
wbcd_target_settings(cli_convention_test)
target_link_libraries(cli_convention_test PRIVATE GTest::gtest GTest::gtest_main)
# test/support/run_tool.h (header-only) runs the tools.
target_include_directories(cli_convention_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(cli_convention_test PRIVATE WBCD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
foreach(tool IN LISTS WBCD_CLI_TOOLS)
  string(REPLACE "-" "_" id ${tool})
  add_dependencies(cli_convention_test ${tool})
  target_compile_definitions(cli_convention_test PRIVATE WBCD_TOOL_${id}="$<TARGET_FILE:${tool}>")
  add_test(NAME cli_${tool} COMMAND cli_convention_test --gtest_filter=Tools/CliConvention.*/${id})
  # A filter that selects nothing (a tool left out of Tools()) must not pass.
  set_tests_properties(cli_${tool} PROPERTIES TIMEOUT 60 LABELS cli
    FAIL_REGULAR_EXPRESSION "Running 0 tests")
endforeach()

# wbcd --check on the shipped files and broken ones (docs/deploy.md, "Checking a configuration").
wbcd_add_gtest(wbcd_check_test SOURCES cli/wbcd_check_test.cc LABELS cli TIMEOUT 60)
add_dependencies(wbcd_check_test wbcd)
target_include_directories(wbcd_check_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(wbcd_check_test PRIVATE WBCD_TOOL_wbcd="$<TARGET_FILE:wbcd>")

# wbcd-status in tmux against the running daemon, in a private network namespace (about 6 s).
add_test(NAME status_view_test
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/lcm-netns ${CMAKE_CURRENT_SOURCE_DIR}/cli/status_view_test.sh
          ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(status_view_test PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77 LABELS "cli;realtime")

# wbcd-sim's progress line on a terminal, and none in a pipe (about 1 s).
add_test(NAME sim_progress_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/sim_progress_test.sh $<TARGET_FILE:wbcd-sim>
          ${PROJECT_SOURCE_DIR})
set_tests_properties(sim_progress_test PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77 LABELS cli)

# Bash completion from the tools' own --help (tools/completion/wbcd.bash).
add_test(NAME completion_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/completion_test.sh
          ${PROJECT_SOURCE_DIR}/tools/completion/wbcd.bash
          $<TARGET_FILE_DIR:wbcd> $<TARGET_FILE_DIR:wbcd-model>)
set_tests_properties(completion_test PROPERTIES TIMEOUT 60 LABELS cli)

# wbcd-status's view fed with messages: a drive fault with its node and bus, a bus off.
wbcd_add_gtest(status_view_unit_test SOURCES cli/status_view_unit_test.cc LIBS wbcd_status_view
  LABELS cli TIMEOUT 30)
