include(WbcdTesting)

add_library(wbcd_test_support
  support/no_alloc_guard.cc
)
wbcd_target_settings(wbcd_test_support)
target_include_directories(wbcd_test_support PUBLIC ${PROJECT_SOURCE_DIR})
# Through wbc_spatial (the lowest wbc target; the guard itself uses no wbc code) it gets Eigen
# and, when WBCD_CHECK_RUNTIME_MALLOC is on, EIGEN_RUNTIME_NO_MALLOC: the same definition as
# every test that includes no_alloc_guard.h.
target_link_libraries(wbcd_test_support PUBLIC wbcd::wbc_spatial)

wbcd_add_gtest(model_loader_test SOURCES model_loader_test.cc LIBS wbcd::wbc_model)
wbcd_add_gtest(config_loader_test SOURCES config_loader_test.cc LIBS wbcd::config)
wbcd_add_gtest(command_line_test SOURCES command_line_test.cc LIBS wbcd::common)
wbcd_add_gtest(model_tool_test SOURCES model_tool_test.cc LIBS wbcd::wbc_model)
add_dependencies(model_tool_test wbcd-model)
target_compile_definitions(model_tool_test PRIVATE WBCD_MODEL_TOOL="$<TARGET_FILE:wbcd-model>")

# Each area registers its own tests in a fragment.
include(${CMAKE_CURRENT_SOURCE_DIR}/dynamics/tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/qp/tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/controller/tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim_backend/tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/scenario/tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/planner/tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/daemon/tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/log/tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cli/tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/hal/tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/vcan_vm/tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/layers/tests.cmake)
