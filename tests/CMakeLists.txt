# Unit tests (no GPU) and render tests (lavapipe with the validation layer on).
add_executable(unit_tests
  unit/settings_test.cpp
  unit/scene_json_test.cpp
  unit/sdf_eval_test.cpp)
target_link_libraries(unit_tests PRIVATE hybrid_compile GTest::gtest_main)
target_compile_definitions(unit_tests PRIVATE HYBRID_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(unit_tests DISCOVERY_TIMEOUT 60)
