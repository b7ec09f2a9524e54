find_package(GTest REQUIRED)
include(GoogleTest)

# The CPU reference renderer: the spec's image, computed in double precision.
add_library(vkshade_reference STATIC reference.cpp compare.cpp)
target_include_directories(vkshade_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(vkshade_reference PUBLIC vkshade_core)

# Every GPU test runs with the Khronos validation layer on (a message fails the
# test) and lavapipe poisoning fresh memory, so reads of unwritten data show.
set(VKSHADE_TEST_ENV
  VKSHADE_VALIDATION=1
  LVP_POISON_MEMORY=1
  VKSHADE_SOURCE_DIR=${PROJECT_SOURCE_DIR}
  VKSHADE_CLI=$<TARGET_FILE:vkshade_cli>)

function(vkshade_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE vkshade_reference GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${VKSHADE_TEST_ENV}")
endfunction()

vkshade_test(test_scene test_scene.cpp)
vkshade_test(test_geometry test_geometry.cpp)
vkshade_test(test_reference test_reference.cpp)
vkshade_test(test_interpolation test_interpolation.cpp)
vkshade_test(test_render test_render.cpp)
target_compile_definitions(test_render PRIVATE VKSHADE_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
