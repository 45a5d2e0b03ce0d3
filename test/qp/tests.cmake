# QP solver tests (docs/qp.md, "Checks"). Included from test/CMakeLists.txt.
wbcd_add_gtest(qp_active_set_solver_test
  SOURCES qp/active_set_solver_test.cc
  LIBS wbcd::wbc_qp wbcd_test_support)
wbcd_add_gtest(qp_ipopt_solver_test
  SOURCES qp/ipopt_solver_test.cc
  LIBS wbcd::wbc_qp wbcd::ipopt wbcd_test_support
  TIMEOUT 600)
wbcd_add_gtest(qp_file_test
  SOURCES qp/qp_file_test.cc
  LIBS wbcd::wbc_qp wbcd_test_support)
if(TARGET wbcd-qp)
  wbcd_add_gtest(qp_tool_test
    SOURCES qp/qp_tool_test.cc
    LIBS wbcd::wbc_qp wbcd_test_support)
  add_dependencies(qp_tool_test wbcd-qp)
  target_compile_definitions(qp_tool_test PRIVATE WBCD_QP_TOOL="$<TARGET_FILE:wbcd-qp>")
endif()
wbcd_add_gtest(qp_corpus_test
  SOURCES qp/qp_corpus_test.cc
  LIBS wbcd::wbc_qp wbcd::ipopt wbcd_test_support)
