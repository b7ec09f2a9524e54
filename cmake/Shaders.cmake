# vkshade_add_shaders(TARGET name SOURCES a.comp b.vert ...)
# Compiles each GLSL file with glslangValidator into a C header in the build
# tree (array kSpv_<stem>_<stage>), tracking #include dependencies through a
# depfile, so editing a shared include rebuilds every shader that uses it.
# A GLSL error fails the build with glslang's message, and so does SPIR-V
# that spirv-val rejects (glslang 11 can emit invalid SPIR-V for valid GLSL,
# which lavapipe then fails on at pipeline creation or crashes on; its own
# --spirv-val reports the error but exits 0).
find_program(VKSHADE_SPIRV_VAL spirv-val REQUIRED)
function(vkshade_add_shaders)
  cmake_parse_arguments(ARG "" "TARGET" "SOURCES" ${ARGN})
  set(outDir ${CMAKE_CURRENT_BINARY_DIR}/spv)
  file(MAKE_DIRECTORY ${outDir})
  set(headers)
  foreach(src ${ARG_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    get_filename_component(ext ${src} LAST_EXT)
    string(SUBSTRING ${ext} 1 -1 stage)
    set(var kSpv_${name}_${stage})
    set(out ${outDir}/${name}.${stage}.h)
    add_custom_command(
      OUTPUT ${out}
      COMMAND glslang::glslangValidator -V --target-env vulkan1.2 -g0
              -I${CMAKE_CURRENT_SOURCE_DIR} -o ${out}.spv
              ${CMAKE_CURRENT_SOURCE_DIR}/${src}
      COMMAND ${VKSHADE_SPIRV_VAL} --target-env vulkan1.2 ${out}.spv
      COMMAND glslang::glslangValidator -V --target-env vulkan1.2 -g0
              -I${CMAKE_CURRENT_SOURCE_DIR}
              --vn ${var} --depfile ${out}.d -o ${out}
              ${CMAKE_CURRENT_SOURCE_DIR}/${src}
      DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${src}
      DEPFILE ${out}.d
      COMMENT "glslang ${src}"
      VERBATIM)
    list(APPEND headers ${out})
  endforeach()
  add_custom_target(${ARG_TARGET}_gen DEPENDS ${headers})
  add_library(${ARG_TARGET} INTERFACE)
  add_dependencies(${ARG_TARGET} ${ARG_TARGET}_gen)
  target_include_directories(${ARG_TARGET} INTERFACE ${outDir} ${CMAKE_CURRENT_SOURCE_DIR})
endfunction()
