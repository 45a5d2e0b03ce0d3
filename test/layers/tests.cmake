# Tests of scripts/check-layers (the layering of docs/architecture.md, "Layers") on the fake
# trees of test/data/layers/. Included from test/CMakeLists.txt.
add_test(NAME check_layers_test
  COMMAND ${PROJECT_SOURCE_DIR}/test/layers/check_layers_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(check_layers_test PROPERTIES TIMEOUT 60)
