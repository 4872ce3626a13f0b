# Build-time shader handling.
#  hybrid_static_shaders(TARGET files... [NANOVDB files...]): glslangValidator → SPIR-V C arrays
#    (with depfiles), one header per shader, plus spirv_table.h listing them. The files after
#    NANOVDB are compiled a second time with CLOUD_NANOVDB_LIB defined (spirv_NAME_nanovdb).
#  hybrid_embed_sources(TARGET files...): GLSL sources as C++ raw strings, for run-time compilation.

function(hybrid_static_shaders target)
  set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/spirv)
  file(MAKE_DIRECTORY ${out_dir})
  set(headers)
  set(table "#pragma once\n// Generated: static shaders compiled at build time.\n#include <cstdint>\n")
  set(variants plain)  # (each file once; after NANOVDB, twice)
  foreach(arg ${ARGN})
    if(arg STREQUAL "NANOVDB")
      set(variants plain nanovdb)
      continue()
    endif()
    foreach(variant IN LISTS variants)
      set(src ${arg})
      get_filename_component(name ${src} NAME)
      string(REGEX REPLACE "\\.glsl$" "" stem ${name})
      string(REGEX MATCH "[a-z]+$" stage ${stem})
      string(REPLACE "." "_" var ${stem})
      set(defines)
      if(variant STREQUAL "nanovdb")
        set(var ${var}_nanovdb)
        set(defines -DCLOUD_NANOVDB_LIB)
      endif()
      set(header ${out_dir}/${var}.h)
      add_custom_command(
        OUTPUT ${header}
        COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.3 -S ${stage} --vn spirv_${var} ${defines}
                -I${CMAKE_CURRENT_SOURCE_DIR}/shaders -I${NANOVDB_INCLUDE_DIR} --depfile ${header}.d
                -o ${header} ${CMAKE_CURRENT_SOURCE_DIR}/${src} > /dev/null
        DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${src}
        DEPFILE ${header}.d
        COMMENT "glslang ${src} (${variant})")
      list(APPEND headers ${header})
      string(APPEND table "#include \"${var}.h\"\n")
    endforeach()
  endforeach()
  file(GENERATE OUTPUT ${out_dir}/spirv_table.h CONTENT "${table}")
  add_custom_target(${target}_gen DEPENDS ${headers})
  add_library(${target} INTERFACE)
  add_dependencies(${target} ${target}_gen)
  target_include_directories(${target} INTERFACE ${out_dir})
endfunction()

function(hybrid_embed_sources target)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/generated/shader_sources.cpp)
  set(abs)
  foreach(src ${ARGN})
    list(APPEND abs ${CMAKE_CURRENT_SOURCE_DIR}/${src})
  endforeach()
  string(REPLACE ";" "," joined "${abs}")  # a list cannot cross the command line as is
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DOUT=${out} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/shaders
            "-DFILES=${joined}" -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed.cmake
    DEPENDS ${abs} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed.cmake
    COMMENT "embedding shader sources")
  add_library(${target} STATIC ${out})
  target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
endfunction()
