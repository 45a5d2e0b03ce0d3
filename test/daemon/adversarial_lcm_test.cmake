# The adversarial LCM test (test/daemon/adversarial_lcm_test.cc): a hostile process on the
# loopback against wbcd, wbcd-planner and lcm-logger, through scripts/lcm-netns like
# daemon_e2e_test (exit 77, a skip, where no namespace can be made). Label realtime: the
# processes run against the wall clock. RUN_SERIAL: it floods the loopback and loads both cores,
# which would disturb the other wall-clock tests. Not named daemon_*: the sanitizer passes
# (`ctest -R daemon`) do not build or run it (75 s of floods and storms against processes
# paced at 1 kHz, on 2 cores).
add_executable(adversarial_lcm_e2e_test daemon/adversarial_lcm_test.cc)
wbcd_target_settings(adversarial_lcm_e2e_test)
target_include_directories(adversarial_lcm_e2e_test PRIVATE ${PROJECT_SOURCE_DIR})
# LCM 1.3.1's lcm_coretypes.h encodes and decodes doubles through an int64_t* (a strict-aliasing
# violation): a message value-initialized and decoded in one function came out with every
# double 0 at -O2 here. This test builds and patches messages in place, so no type-based
# aliasing for it.
target_compile_options(adversarial_lcm_e2e_test PRIVATE -fno-strict-aliasing)
target_link_libraries(adversarial_lcm_e2e_test PRIVATE wbcd::lcmtypes nlohmann_json::nlohmann_json
  GTest::gtest GTest::gtest_main)
target_compile_definitions(adversarial_lcm_e2e_test PRIVATE WBCD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  WBCD_DAEMON_BIN_DIR="$<TARGET_FILE_DIR:wbcd>" WBCD_TOOLS_BIN_DIR="$<TARGET_FILE_DIR:wbcd-log>")
add_dependencies(adversarial_lcm_e2e_test wbcd wbcd-planner wbcd-cmd wbcd-log)
add_test(NAME adversarial_lcm_e2e_test
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/lcm-netns $<TARGET_FILE:adversarial_lcm_e2e_test>)
set_tests_properties(adversarial_lcm_e2e_test PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77
  LABELS realtime RUN_SERIAL TRUE)
