cmake_minimum_required(VERSION 3.25)
project(hybrid LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Threads must come before glslang (its exported targets reference Threads::Threads).
find_package(Threads REQUIRED)
find_package(glslang REQUIRED)
find_package(Vulkan REQUIRED)
find_package(glfw3 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(GTest REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)  # Debian's libimgui.a holds the GLFW and Vulkan backends
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

add_compile_options(-Wall -Wextra -Wno-missing-field-initializers)
# GCC 12 reports a false -Wfree-nonheap-object inside std::variant<unique_ptr, ...> (GCC bug 108088).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-free-nonheap-object)
endif()

# -DHYBRID_SANITIZE=ON: AddressSanitizer + UndefinedBehaviorSanitizer (CI's second build). vptr
# checks are off: Debian's glslang is built without RTTI.
option(HYBRID_SANITIZE "Build with ASan and UBSan" OFF)
if(HYBRID_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
  add_compile_definitions(HYBRID_SANITIZE=1)
endif()

# -DHYBRID_FUZZ=ON (with clang): every library instrumented for libFuzzer, plus the fuzz targets.
option(HYBRID_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(HYBRID_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()

# NanoVDB (header-only): its GridBuilder on the CPU, PNanoVDB.h compiled into the cloud shaders.
find_path(NANOVDB_INCLUDE_DIR nanovdb/PNanoVDB.h REQUIRED)
include(cmake/shaders.cmake)

# Static shaders: compiled to SPIR-V at build time and linked in as arrays.
hybrid_static_shaders(hybrid_static_spirv
  shaders/fullscreen.vert.glsl
  shaders/resolve.comp.glsl
  shaders/tonemap.comp.glsl
  shaders/resolve_sampled.comp.glsl
  shaders/temporal.comp.glsl
  shaders/temporal_tiles.comp.glsl
  shaders/lighting_tiles.comp.glsl
  shaders/lighting_tile.vert.glsl
  shaders/history_depth.frag.glsl
  shaders/sky_fill.frag.glsl
  shaders/mesh_depth.vert.glsl
  shaders/mesh_depth.frag.glsl
  shaders/mesh_gbuffer.vert.glsl
  shaders/mesh_gbuffer.frag.glsl
  shaders/mesh_forward.frag.glsl
  shaders/cloud_light_map.comp.glsl
  shaders/mesh_light_map.comp.glsl
  shaders/splat.comp.glsl
  shaders/splat_args.comp.glsl
  shaders/splat_keep.comp.glsl
  shaders/splat_compact.comp.glsl
  shaders/mesh_points_splat.comp.glsl
  shaders/mesh_points.frag.glsl
  shaders/upscale.vert.glsl
  shaders/upscale.frag.glsl
  NANOVDB  # (each cloud shader also with CLOUD_NANOVDB_LIB: clouds.layout nanovdb)
  shaders/clouds.comp.glsl
  shaders/clouds_grid.comp.glsl
  shaders/clouds_composite.comp.glsl
  shaders/clouds_sky.comp.glsl
  shaders/clouds_fallback.comp.glsl)
# Scene shaders: their sources are embedded and compiled at run time with the generated map().
hybrid_embed_sources(hybrid_shader_sources
  shaders/shared/bindings.h
  shaders/shared/sdf_shapes.h
  shaders/lib/camera.glsl
  shaders/lib/march.glsl
  shaders/lib/lights.glsl
  shaders/lib/lattice.glsl
  shaders/lib/brdf.glsl
  shaders/lib/sky.glsl
  shaders/lib/cull_grid.glsl
  shaders/lib/brick_field.glsl
  shaders/lib/mesh_instances.glsl
  shaders/lib/mesh_field.glsl
  shaders/lib/clouds.glsl
  shaders/lib/splat.glsl
  shaders/lib/splat_keep.glsl
  shaders/sdf.frag.glsl
  shaders/cone.frag.glsl
  shaders/splat_sample.comp.glsl
  shaders/lighting.frag.glsl)

add_library(hybrid_core STATIC
  src/core/log.cpp
  src/core/file_io.cpp
  src/core/isolated_call.cpp
  src/core/image_io.cpp
  src/core/hash.cpp)
target_include_directories(hybrid_core PUBLIC src ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hybrid_core PUBLIC PkgConfig::STB)

add_library(hybrid_scene STATIC
  src/scene/sdf_node.cpp
  src/scene/scene_json.cpp
  src/scene/camera.cpp
  src/scene/settings.cpp)
target_link_libraries(hybrid_scene PUBLIC hybrid_core nlohmann_json::nlohmann_json)

add_library(hybrid_compile STATIC
  src/compile/sdf_program.cpp
  src/compile/sdf_codegen.cpp
  src/compile/sdf_cull.cpp
  src/compile/sdf_eval.cpp
  src/compile/brick_volume.cpp)
target_link_libraries(hybrid_compile PUBLIC hybrid_scene)

add_library(hybrid_assets STATIC
  src/assets/gltf_import.cpp
  src/assets/mesh_processing.cpp
  src/assets/vdb_import.cpp
  src/assets/mesh_bake.cpp
  src/assets/mesh_operands.cpp
  src/assets/model_cache.cpp
  src/assets/cloud_volume.cpp
  src/assets/cloud_nanovdb.cpp)
target_link_libraries(hybrid_assets PUBLIC hybrid_core hybrid_compile nlohmann_json::nlohmann_json)
# OpenVDB: Debian ships no CMake config for it; its headers need Boost and Imath, its library TBB.
find_library(OPENVDB_LIBRARY openvdb REQUIRED)
find_library(IMATH_LIBRARY NAMES Imath-3_1 Imath REQUIRED)
find_package(TBB REQUIRED)
target_link_libraries(hybrid_assets PRIVATE ${OPENVDB_LIBRARY} ${IMATH_LIBRARY} TBB::tbb)

add_library(hybrid_gpu STATIC
  src/gpu/context.cpp
  src/gpu/resources.cpp
  src/gpu/shader_compiler.cpp
  src/gpu/pipelines.cpp
  src/gpu/timestamps.cpp
  src/gpu/swapchain.cpp)
target_link_libraries(hybrid_gpu PUBLIC hybrid_core Vulkan::Vulkan glfw
  glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits hybrid_shader_sources hybrid_static_spirv)

add_library(hybrid_render STATIC
  src/render/frame.cpp
  src/render/targets.cpp
  src/render/static_shaders.cpp
  src/render/gpu_scene.cpp
  src/render/sdf_pass.cpp
  src/render/lighting_pass.cpp
  src/render/resolve_pass.cpp
  src/render/tonemap_pass.cpp
  src/render/temporal_pass.cpp
  src/render/cone_pass.cpp
  src/render/splat_pass.cpp
  src/render/splat_edits.cpp
  src/render/mesh_points.cpp
  src/render/mesh_points_pass.cpp
  src/render/splat_points.cpp
  src/render/history_depth_pass.cpp
  src/render/clouds_pass.cpp
  src/render/cloud_volumes.cpp
  src/render/readback.cpp
  src/render/sky_texture.cpp
  src/render/gpu_meshes.cpp
  src/render/mesh_passes.cpp
  src/render/mesh_fields.cpp
  src/render/mesh_light_maps.cpp)
target_link_libraries(hybrid_render PUBLIC hybrid_gpu hybrid_compile hybrid_assets)

# The demo's game: rules and physics against the distance field (CPU only, no Vulkan).
add_library(hybrid_game STATIC
  src/game/animation.cpp
  src/game/collision_world.cpp
  src/game/marble.cpp
  src/game/game.cpp)
target_link_libraries(hybrid_game PUBLIC hybrid_compile hybrid_assets)

# The editor's model and viewport tools (no UI): the demo's panels use them, tests drive them.
add_library(hybrid_editor STATIC
  src/app/scene_editor.cpp
  src/app/editor_tools.cpp
  src/app/file_browser.cpp)
target_link_libraries(hybrid_editor PUBLIC hybrid_compile)

add_executable(hybrid
  src/app/main.cpp
  src/app/cmd_render.cpp
  src/app/cmd_inspect.cpp
  src/app/cmd_bench.cpp
  src/app/bench_sweep.cpp
  src/app/bench_bake.cpp
  src/app/cmd_demo.cpp
  src/app/demo_run.cpp
  src/app/demo_script.cpp
  src/app/demo_window.cpp
  src/app/demo_ui.cpp
  src/app/fly_camera.cpp)
target_link_libraries(hybrid PRIVATE hybrid_render hybrid_assets hybrid_game hybrid_editor PkgConfig::IMGUI)
target_compile_definitions(hybrid PRIVATE HYBRID_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# tools/make_cloud.cpp: fog-volume .vdb files (the default scene's cumulus, the analytic test cases).
add_executable(hybrid_make_cloud tools/make_cloud.cpp)
target_link_libraries(hybrid_make_cloud PRIVATE ${OPENVDB_LIBRARY} ${IMATH_LIBRARY} TBB::tbb)

enable_testing()
add_subdirectory(tests)
if(HYBRID_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
