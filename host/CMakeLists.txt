# The renderer library: scenes, meshes, images and the backends behind one API.
add_library(vkshade_core STATIC
  scene.cpp
  mesh.cpp
  geometry.cpp
  image.cpp
  procedural.cpp
  backend.cpp
  renderer.cpp
  compute_backend.cpp
)
target_include_directories(vkshade_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vkshade_core
  PUBLIC glm::glm vkshade_vk
  PRIVATE vkshade_shaders assimp::assimp nlohmann_json::nlohmann_json PkgConfig::OIIO)

add_executable(vkshade_cli main.cpp)
set_target_properties(vkshade_cli PROPERTIES OUTPUT_NAME vkshade RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(vkshade_cli PRIVATE vkshade_core CLI11::CLI11)
