# wbcd-model dynamics and the dynamics benchmarks (docs/dynamics.md).
target_sources(wbcd-model PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/model/dynamics_command.cc)
list(APPEND WBCD_BENCH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench/dynamics_bench.cc)
list(APPEND WBCD_BENCH_LIBS wbcd::wbc_dynamics)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/bench/dynamics_bench.cc PROPERTIES
  COMPILE_DEFINITIONS "WBCD_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
