# libFuzzer targets (configure with clang and -DHYBRID_FUZZ=ON; tools/fuzz.sh does it and runs them).
foreach(target fuzz_scene fuzz_gltf fuzz_vdb)
  add_executable(${target} ${target}.cpp)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_scene PRIVATE hybrid_compile)
target_link_libraries(fuzz_gltf PRIVATE hybrid_assets)
target_link_libraries(fuzz_vdb PRIVATE hybrid_assets)
