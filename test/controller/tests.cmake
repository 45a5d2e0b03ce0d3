wbcd_add_gtest(contact_elimination_test SOURCES controller/contact_elimination_test.cc
               LIBS wbcd::wbc wbcd_test_support)
wbcd_add_gtest(nullspace_task_maps_test SOURCES controller/nullspace_task_maps_test.cc
               LIBS wbcd::wbc wbcd_test_support)
wbcd_add_gtest(qp_formulation_test SOURCES controller/qp_formulation_test.cc
               LIBS wbcd::wbc wbcd_test_support)
wbcd_add_gtest(controller_test SOURCES controller/controller_test.cc
               LIBS wbcd::wbc wbcd::config wbcd_test_support)
