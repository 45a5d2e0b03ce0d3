# The simulation backend's tests (sim_backend/; docs/simulation.md, "Tests"). Paths relative
# to test/.
wbcd_add_gtest(sim_backend_test
  SOURCES sim_backend/sim_backend_test.cc
  LIBS wbcd::scenario wbcd::estimation wbcd::config wbcd_test_support)
wbcd_add_gtest(sim_world_objects_test
  SOURCES sim_backend/world_objects_test.cc
  LIBS wbcd::scenario wbcd::estimation wbcd::config wbcd_test_support)
wbcd_add_gtest(sim_sensor_model_test
  SOURCES sim_backend/sensor_model_test.cc
  LIBS wbcd::scenario wbcd::config wbcd_test_support)
# The plant's errors, joint limits and pushes, and the terrain pieces (docs/simulation.md, "The
# plant", "Terrain").
wbcd_add_gtest(sim_plant_terrain_test
  SOURCES sim_backend/plant_terrain_test.cc
  LIBS wbcd::sim_backend wbcd::estimation wbcd::config wbcd_test_support)
