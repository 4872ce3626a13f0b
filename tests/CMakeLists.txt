# Unit tests (no GPU) and render tests (lavapipe with the validation layer on).
# (Sanitizer builds: tools/test.sh sets LSAN_OPTIONS with tools/lsan.supp for the whole run.)
add_executable(unit_tests
  unit/settings_test.cpp
  unit/scene_json_test.cpp
  unit/sdf_eval_test.cpp
  unit/sdf_cull_test.cpp
  unit/gltf_import_test.cpp
  unit/vdb_import_test.cpp
  unit/isolated_call_test.cpp
  unit/mesh_bake_test.cpp
  unit/brick_volume_test.cpp
  unit/game_test.cpp
  unit/editor_test.cpp)
target_link_libraries(unit_tests PRIVATE hybrid_compile hybrid_assets hybrid_game hybrid_editor GTest::gtest_main)
target_compile_definitions(unit_tests PRIVATE HYBRID_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "HYBRID_CACHE_DIR=${CMAKE_BINARY_DIR}/test-cache")

add_executable(render_tests
  render/cpu_gpu_agreement_test.cpp
  render/golden_test.cpp
  render/pipeline_test.cpp
  render/lighting_test.cpp
  render/depth_contract_test.cpp
  render/soak_test.cpp
  render/hard_cases_test.cpp
  render/culling_test.cpp
  render/temporal_test.cpp
  render/clouds_test.cpp
  render/splat_test.cpp)
target_link_libraries(render_tests PRIVATE hybrid_render GTest::gtest_main)
target_compile_definitions(render_tests PRIVATE HYBRID_SOURCE_DIR="${CMAKE_SOURCE_DIR}" HYBRID_BINARY_DIR="${CMAKE_BINARY_DIR}"
                           HYBRID_MAKE_CLOUD="$<TARGET_FILE:hybrid_make_cloud>")
add_dependencies(render_tests hybrid_make_cloud)
target_include_directories(render_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Mesh distance fields are cached in the build folder, not the user's cache.
gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60 PROPERTIES
                     ENVIRONMENT "HYBRID_VALIDATION=1;HYBRID_CACHE_DIR=${CMAKE_BINARY_DIR}/test-cache" TIMEOUT 300)

add_executable(cli_tests cli/cli_test.cpp)
target_link_libraries(cli_tests PRIVATE hybrid_core hybrid_editor nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(cli_tests PRIVATE HYBRID_SOURCE_DIR="${CMAKE_SOURCE_DIR}" HYBRID_BINARY="$<TARGET_FILE:hybrid>")
add_dependencies(cli_tests hybrid)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES
                     ENVIRONMENT "HYBRID_VALIDATION=1;HYBRID_CACHE_DIR=${CMAKE_BINARY_DIR}/test-cache" TIMEOUT 300)
