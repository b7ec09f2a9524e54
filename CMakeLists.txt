cmake_minimum_required(VERSION 3.25)
project(vkshade VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The Vulkan layer and shader code are linked into the shared vkshade library.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(VKSHADE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VKSHADE_TESTS "Build the test suite" ON)
option(VKSHADE_FUZZ "Build only the libFuzzer targets in tests/fuzz (clang; no Vulkan parts)" OFF)

find_package(Vulkan REQUIRED)
find_package(glslang CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(assimp CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)
# Debian's OpenImageIO CMake config refers to a missing OpenCV folder; pkg-config works.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

if(VKSHADE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_compile_options(-Wall -Wextra -Wno-missing-field-initializers)

include(cmake/Shaders.cmake)
if(NOT VKSHADE_FUZZ)
  add_subdirectory(shaders)
  add_subdirectory(vk)
  add_subdirectory(host)

  if(VKSHADE_TESTS)
    enable_testing()
    add_subdirectory(tests)
  endif()
endif()

if(VKSHADE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
