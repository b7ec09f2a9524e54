# libFuzzer targets for the parsers that read untrusted files: the scene JSON
# and the mesh loader (assimp) with world geometry after it. Built only with
# VKSHADE_FUZZ=ON (the `fuzz` preset, clang); the parser sources are compiled
# straight into each fuzzer, nothing of the Vulkan layer is linked.
# Run them with cmake/fuzz.sh SECONDS.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "VKSHADE_FUZZ needs clang (libFuzzer); use `cmake --preset fuzz`")
endif()

set(VKSHADE_HOST ${PROJECT_SOURCE_DIR}/host)
set(VKSHADE_MESH_SOURCES fuzz_mesh.cpp ${VKSHADE_HOST}/json.cpp ${VKSHADE_HOST}/scene.cpp ${VKSHADE_HOST}/mesh.cpp ${VKSHADE_HOST}/geometry.cpp)

# vkshade_fuzzer(NAME SANITIZERS SOURCES...)
function(vkshade_fuzzer name sanitizers)
  set(flags -fsanitize=${sanitizers} -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${VKSHADE_HOST})
  target_compile_options(${name} PRIVATE ${flags})
  target_link_options(${name} PRIVATE ${flags})
  target_link_libraries(${name} PRIVATE glm::glm assimp::assimp nlohmann_json::nlohmann_json)
endfunction()

vkshade_fuzzer(fuzz_scene fuzzer,address,undefined fuzz_scene.cpp ${VKSHADE_HOST}/json.cpp ${VKSHADE_HOST}/scene.cpp)
vkshade_fuzzer(fuzz_mesh fuzzer,address,undefined ${VKSHADE_MESH_SOURCES})
# The same without AddressSanitizer, for exploring: assimp's OBJ reader
# allocates a fresh 16 MiB buffer per file, which ASan maps, faults in and
# unmaps every time (10-30 inputs a second instead of 1000s). fuzz.sh explores
# with this one and replays everything it finds through fuzz_mesh.
vkshade_fuzzer(fuzz_mesh_fast fuzzer,undefined ${VKSHADE_MESH_SOURCES})
