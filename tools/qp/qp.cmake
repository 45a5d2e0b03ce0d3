# QP tools (docs/qp.md): wbcd-qp and the QP benchmarks of wbcd-bench. Included from
# tools/CMakeLists.txt, so CMAKE_CURRENT_SOURCE_DIR is tools/.
add_executable(wbcd-qp
  qp/wbcd_qp_main.cc
  qp/qp_report.cc
)
wbcd_target_settings(wbcd-qp)
target_link_libraries(wbcd-qp PRIVATE wbcd::wbc_qp wbcd::ipopt wbcd::common)

list(APPEND WBCD_BENCH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench/qp_bench.cc)
list(APPEND WBCD_BENCH_LIBS wbcd::wbc_qp wbcd::ipopt)
