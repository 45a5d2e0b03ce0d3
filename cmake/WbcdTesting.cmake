# wbcd_add_gtest(NAME SOURCES a.cc b.cc LIBS x y [LABELS l] [TIMEOUT s])
# One gtest executable per unit, registered as one ctest test (docs/architecture.md, "Code
# conventions").
# Tests run from test/ so that data paths are stable: ${WBCD_TEST_DATA_DIR} is test/data.
function(wbcd_add_gtest name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  wbcd_target_settings(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    WBCD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    WBCD_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/test/data")
  add_test(NAME ${name} COMMAND ${name})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT})
  if(ARG_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}")
  endif()
endfunction()
