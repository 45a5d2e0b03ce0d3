# Small command-line tools. Each area adds its tool in its own fragment; wbcd-bench collects the
# benchmark files of every area into one Google Benchmark binary.
set(WBCD_BENCH_SOURCES)
set(WBCD_BENCH_LIBS)

add_executable(wbcd-model
  model/wbcd_model_main.cc
  model/model_info.cc
)
wbcd_target_settings(wbcd-model)
target_include_directories(wbcd-model PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(wbcd-model PRIVATE wbcd::wbc_dynamics wbcd::config wbcd::common
  nlohmann_json::nlohmann_json)
include(${CMAKE_CURRENT_SOURCE_DIR}/model/dynamics.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/qp/qp.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim/sim.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/log/log.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/status/status.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/planner/planner.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/rig/rig.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/completion/completion.cmake)

# The controller tick (on synthetic states and on the door mission's recorded ticks).
list(APPEND WBCD_BENCH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench/controller_bench.cc)
list(APPEND WBCD_BENCH_LIBS wbcd::wbc_controller wbcd::config wbcd::scenario)

# The simulated closed loop: its real-time factor.
list(APPEND WBCD_BENCH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench/closed_loop_bench.cc)
list(APPEND WBCD_BENCH_LIBS wbcd::scenario)

# The CAN backend's cycle against the rig's nodes.
list(APPEND WBCD_BENCH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench/can_backend_bench.cc)
list(APPEND WBCD_BENCH_LIBS wbcd::hal_can_backend wbcd::rig_engine)

if(WBCD_BUILD_BENCHMARKS)
  add_executable(wbcd-bench ${WBCD_BENCH_SOURCES})
  wbcd_target_settings(wbcd-bench)
  target_include_directories(wbcd-bench PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(wbcd-bench PRIVATE WBCD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(wbcd-bench PRIVATE ${WBCD_BENCH_LIBS} benchmark::benchmark_main)
endif()

include(GNUInstallDirs)
install(TARGETS wbcd-model wbcd-sim wbcd-qp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
