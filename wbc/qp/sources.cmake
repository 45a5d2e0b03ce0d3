# QP solvers (issue 4, docs/qp.md). Paths relative to wbc/.
list(APPEND WBC_QP_SOURCES
  qp/qp_problem.cc
  qp/kkt.cc
  qp/active_set_solver.cc
  qp/ipopt_solver.cc
  qp/qp_file.cc
)
