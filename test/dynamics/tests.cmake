# Rigid-body dynamics tests (docs/dynamics.md, "Verification"). Paths relative to test/.
wbcd_add_gtest(dynamics_bullet_crosscheck_test
  SOURCES dynamics/bullet_crosscheck_test.cc
  LIBS wbcd::wbc_dynamics wbcd::sim_backend wbcd_test_support)
wbcd_add_gtest(dynamics_crba_rnea_test
  SOURCES dynamics/crba_rnea_test.cc
  LIBS wbcd::wbc_dynamics wbcd_test_support)
wbcd_add_gtest(dynamics_mass_matrix_ltl_test
  SOURCES dynamics/mass_matrix_ltl_test.cc
  LIBS wbcd::wbc_dynamics wbcd_test_support)
wbcd_add_gtest(dynamics_kinematics_fd_test
  SOURCES dynamics/kinematics_fd_test.cc
  LIBS wbcd::wbc_dynamics wbcd_test_support)
wbcd_add_gtest(dynamics_energy_test
  SOURCES dynamics/energy_test.cc
  LIBS wbcd::wbc_dynamics wbcd_test_support)
wbcd_add_gtest(dynamics_no_alloc_test
  SOURCES dynamics/no_alloc_test.cc
  LIBS wbcd::wbc_dynamics wbcd_test_support)
wbcd_add_gtest(dynamics_tool_test
  SOURCES dynamics/dynamics_tool_test.cc ${PROJECT_SOURCE_DIR}/tools/model/dynamics_command.cc
  LIBS wbcd::wbc_dynamics nlohmann_json::nlohmann_json)
add_dependencies(dynamics_tool_test wbcd-model)
target_compile_definitions(dynamics_tool_test PRIVATE WBCD_MODEL_TOOL="$<TARGET_FILE:wbcd-model>")
