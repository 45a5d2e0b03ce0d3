# The whole-body controller (docs/controller.md). Paths relative to wbc/.
list(APPEND WBC_CONTROLLER_SOURCES
  controller/contact_elimination.cc
  controller/truncated_inverse.cc
  controller/projected_task_maps.cc
  controller/nullspace_task_maps.cc
  controller/qp_cost.cc
  controller/qp_constraints.cc
  controller/hierarchical_qp.cc
  controller/controller_params.cc
  controller/hand_force.cc
  controller/tasks.cc
  controller/wheel_terrain.cc
  controller/wheel_slip.cc
  controller/reference_extrapolation.cc
  controller/controller.cc
  controller/motion_generator.cc
)
