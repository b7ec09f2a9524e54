# The renderer library, vkshade::vkshade: scenes, meshes, images and the two
# backends behind one API (renderer.h). Shared, so that its private
# dependencies (assimp, OpenImageIO, the Vulkan layer, the SPIR-V) stay inside it.
add_library(vkshade SHARED
  json.cpp
  scene.cpp
  mesh.cpp
  geometry.cpp
  image.cpp
  procedural.cpp
  backend.cpp
  batches.cpp
  renderer.cpp
  compute_backend.cpp
  bench.cpp
  pictures.cpp
  outputs.cpp
  raster_backend.cpp
)
# The commit `vkshade bench` records, read at configure time (re-run when HEAD moves).
find_package(Git QUIET)
execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  OUTPUT_VARIABLE VKSHADE_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE git_result)
if(NOT GIT_FOUND OR NOT git_result EQUAL 0 OR VKSHADE_COMMIT STREQUAL "")
  set(VKSHADE_COMMIT unknown)
elseif(EXISTS ${PROJECT_SOURCE_DIR}/.git/logs/HEAD)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/.git/logs/HEAD)
endif()
set_source_files_properties(bench.cpp PROPERTIES COMPILE_DEFINITIONS VKSHADE_COMMIT="${VKSHADE_COMMIT}")
add_library(vkshade::vkshade ALIAS vkshade)
add_library(vkshade_core ALIAS vkshade)
set_target_properties(vkshade PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(vkshade PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>)
target_link_libraries(vkshade
  PUBLIC glm::glm Vulkan::Vulkan
  PRIVATE vkshade_vk vkshade_shaders assimp::assimp nlohmann_json::nlohmann_json PkgConfig::OIIO)
# Internal headers (backend.h) include the Vulkan layer's.
target_include_directories(vkshade PRIVATE ${PROJECT_SOURCE_DIR}/vk)

add_executable(vkshade_cli main.cpp)
set_target_properties(vkshade_cli PROPERTIES OUTPUT_NAME vkshade RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(vkshade_cli PRIVATE vkshade CLI11::CLI11)

# cmake --install: the library, its public headers and a CMake package, so that
# find_package(vkshade CONFIG REQUIRED) + target_link_libraries(app vkshade::vkshade) work.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS vkshade EXPORT vkshadeTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS vkshade_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES error.h scene.h mesh.h geometry.h image.h renderer.h procedural.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vkshade)
install(EXPORT vkshadeTargets NAMESPACE vkshade:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vkshade)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/vkshade-config.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/vkshade-config.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vkshade)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/vkshade-config-version.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vkshade-config.cmake ${CMAKE_CURRENT_BINARY_DIR}/vkshade-config-version.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vkshade)
