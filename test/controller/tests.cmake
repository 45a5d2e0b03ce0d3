wbcd_add_gtest(contact_elimination_test SOURCES controller/contact_elimination_test.cc
               LIBS wbcd::wbc_controller wbcd_test_support)
wbcd_add_gtest(nullspace_task_maps_test SOURCES controller/nullspace_task_maps_test.cc
               LIBS wbcd::wbc_controller wbcd_test_support)
wbcd_add_gtest(projected_task_maps_test SOURCES controller/projected_task_maps_test.cc
               LIBS wbcd::wbc_controller wbcd_test_support)
wbcd_add_gtest(qp_formulation_test SOURCES controller/qp_formulation_test.cc
               LIBS wbcd::wbc_controller wbcd_test_support)
wbcd_add_gtest(controller_test SOURCES controller/controller_test.cc
               LIBS wbcd::wbc_controller wbcd::ipopt wbcd::config wbcd_test_support)
wbcd_add_gtest(conflicting_tasks_test SOURCES controller/conflicting_tasks_test.cc
               LIBS wbcd::wbc_controller wbcd::config)
wbcd_add_gtest(tasks_test SOURCES controller/tasks_test.cc LIBS wbcd::wbc_controller wbcd::config)
wbcd_add_gtest(motion_generator_test SOURCES controller/motion_generator_test.cc
               LIBS wbcd::wbc_controller wbcd::config wbcd_test_support)
wbcd_add_gtest(hierarchy_test SOURCES controller/hierarchy_test.cc
               LIBS wbcd::wbc_controller wbcd::config)
wbcd_add_gtest(truncated_inverse_test SOURCES controller/truncated_inverse_test.cc
               LIBS wbcd::wbc_controller wbcd_test_support)
wbcd_add_gtest(reference_extrapolation_test SOURCES controller/reference_extrapolation_test.cc
               LIBS wbcd::wbc_controller wbcd_test_support)
wbcd_add_gtest(wheel_slip_test SOURCES controller/wheel_slip_test.cc
               LIBS wbcd::wbc_controller wbcd::config wbcd_test_support)
wbcd_add_gtest(wheel_terrain_test SOURCES controller/wheel_terrain_test.cc
               LIBS wbcd::wbc_controller wbcd::config wbcd_test_support)
# The hand's force row (docs/controller.md, "Force-regulated hand contact").
wbcd_add_gtest(hand_force_test SOURCES controller/hand_force_test.cc
               LIBS wbcd::wbc_controller wbcd::config)
# The hand's unknown load (docs/controller.md, "The hand's unknown load").
wbcd_add_gtest(hand_load_test SOURCES controller/hand_load_test.cc
               LIBS wbcd::wbc_controller wbcd::config)
