# QP solvers (docs/qp.md). Paths relative to wbc/. The Ipopt reference solver is its
# own target (wbc/CMakeLists.txt: wbc_ipopt), so that the daemon does not link Ipopt and MUMPS.
list(APPEND WBC_QP_SOURCES
  qp/qp_problem.cc
  qp/kkt.cc
  qp/active_set_solver.cc
  qp/qp_file.cc
)
