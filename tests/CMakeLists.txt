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

# CPU-only tests: one ctest per test case.
function(vkshade_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE vkshade_reference GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE VKSHADE_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
  # No Vulkan here: the source folder is compiled in, nothing else is needed.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# Tests on the Vulkan device: one ctest per binary, so one process creates the
# instance once. LeakSanitizer's exit scan of lavapipe's huge mappings costs
# ~30 s a process, so leak checking is off here (AddressSanitizer and UBSan
# stay on); vkshade's own leaks are checked by test_leaks.
# OWN_CTEST test cases (a program's longest) run as ctests of their own,
# named program.case, so that they spread over the cores; the program's ctest
# runs the others.
function(vkshade_gpu_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "OWN_CTEST")
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE vkshade_reference GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE VKSHADE_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
  set(tests ${name})
  if(arg_OWN_CTEST)
    list(JOIN arg_OWN_CTEST ":" own)
    add_test(NAME ${name} COMMAND ${name} --gtest_filter=-${own})
    foreach(case IN LISTS arg_OWN_CTEST)
      add_test(NAME ${name}.${case} COMMAND ${name} --gtest_filter=${case})
      list(APPEND tests ${name}.${case})
    endforeach()
  else()
    add_test(NAME ${name} COMMAND ${name})
  endif()
  set_tests_properties(${tests} PROPERTIES ENVIRONMENT "${VKSHADE_TEST_ENV};ASAN_OPTIONS=detect_leaks=0")
endfunction()

vkshade_test(test_scene test_scene.cpp)
vkshade_test(test_geometry test_geometry.cpp)
vkshade_test(test_reference test_reference.cpp)
vkshade_test(test_interpolation test_interpolation.cpp)
vkshade_test(test_bad_meshes test_bad_meshes.cpp)
vkshade_test(test_batches test_batches.cpp)
vkshade_gpu_test(test_render test_render.cpp)
vkshade_gpu_test(test_cli test_cli.cpp)
vkshade_gpu_test(test_cli_meshes test_cli_meshes.cpp)
vkshade_gpu_test(test_robust test_robust.cpp)
vkshade_gpu_test(test_embedding test_embedding.cpp)
vkshade_gpu_test(test_backends test_backends.cpp)
vkshade_gpu_test(test_split test_split.cpp)
# Its cases took 950 s and more in one process on a slower 2-core machine,
# past ctest's 900 s: the longest five (80-100 s each) run on their own.
vkshade_gpu_test(test_fast_paths test_fast_paths.cpp
                 OWN_CTEST FastPaths.TexelLoadsGiveTheStorageBufferBits
                           FastPaths.PlanesAgreeWithTheEdgeScanlineForm
                           FastPaths.PixelPairsGiveTheReferenceBits
                           FastPaths.FusedTilesGiveTheReferenceBits
                           FastPaths.BinnedTilesSkipOnlyHiddenBackFaces)
# Its three allocation sweeps of the compute backend take 180-330 s each in the debug build.
vkshade_gpu_test(test_faults test_faults.cpp
                 OWN_CTEST Faults.EveryFailedAllocationIsReportedAndRecoverableCompute
                           Faults.EveryFailedAllocationIsReportedAndRecoverableComputeStaging
                           Faults.EveryFailedAllocationIsReportedAndRecoverableComputeSplit)
# Issue 13's lighting (Blinn, spot lights, two-sided) in every renderer.
vkshade_gpu_test(test_lighting test_lighting.cpp)
# Issue 12's debug views (normals, depth, triangles) and the wireframe overlay.
vkshade_gpu_test(test_debug_views test_debug_views.cpp)
# Issue 13's fast Phong (Bishop and Weimer): agreement, error bound, fallback.
vkshade_gpu_test(test_fast_phong test_fast_phong.cpp)
# Issue 13's transparency (depth peeling in both backends).
vkshade_gpu_test(test_transparency test_transparency.cpp)
# `vkshade bench --quick --json` run by the test itself (VKSHADE_CLI), its records checked.
vkshade_gpu_test(test_bench test_bench.cpp)
target_link_libraries(test_bench PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(test_bench vkshade_cli)
target_compile_definitions(test_bench PRIVATE VKSHADE_CLI_DEFAULT="$<TARGET_FILE:vkshade_cli>")

# Install into a temporary prefix and build a separate project against it.
set(VKSHADE_CONSUMER_FLAGS "")
if(VKSHADE_SANITIZE)
  set(VKSHADE_CONSUMER_FLAGS "-fsanitize=address,undefined")
endif()
add_test(NAME install_and_consume
  COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer
          -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          -DCXX_FLAGS=${VKSHADE_CONSUMER_FLAGS} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(install_and_consume PROPERTIES ENVIRONMENT "${VKSHADE_TEST_ENV};ASAN_OPTIONS=detect_leaks=0")

# Leak check of the renderer over 100 frames: LeakSanitizer on (slow exit scan,
# one process), with the Vulkan stack's own process-lifetime allocations suppressed.
add_executable(test_leaks test_leaks.cpp)
target_link_libraries(test_leaks PRIVATE vkshade_reference GTest::gtest GTest::gtest_main)
target_compile_definitions(test_leaks PRIVATE VKSHADE_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
add_test(NAME test_leaks COMMAND test_leaks)
set_tests_properties(test_leaks PROPERTIES ENVIRONMENT
  "${VKSHADE_TEST_ENV};LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")

# The staging path (no mapped device memory), as on a discrete GPU.
add_test(NAME test_render_staging COMMAND test_render)
set_tests_properties(test_render_staging PROPERTIES ENVIRONMENT
  "${VKSHADE_TEST_ENV};ASAN_OPTIONS=detect_leaks=0;VKSHADE_FORCE_STAGING=1")

# `vkshade compare` / `vkshade profile` (pictures.h): the library calls and the command line.
vkshade_gpu_test(test_pictures test_pictures.cpp)
target_link_libraries(test_pictures PRIVATE nlohmann_json::nlohmann_json PkgConfig::OIIO)
add_dependencies(test_pictures vkshade_cli)
target_compile_definitions(test_pictures PRIVATE VKSHADE_CLI_DEFAULT="$<TARGET_FILE:vkshade_cli>")

# cmake/test.sh runs one test program per core. A fresh build tree has no
# timings yet, so ctest would start these last, by number; their COST (about
# their seconds in the debug build on a 2-core machine) starts the longest first.
foreach(test_cost IN ITEMS test_faults.Faults.EveryFailedAllocationIsReportedAndRecoverableComputeSplit:330
                           test_fast_paths:500
                           test_fast_paths.FastPaths.TexelLoadsGiveTheStorageBufferBits:100
                           test_fast_paths.FastPaths.PlanesAgreeWithTheEdgeScanlineForm:100
                           test_fast_paths.FastPaths.PixelPairsGiveTheReferenceBits:90
                           test_fast_paths.FastPaths.FusedTilesGiveTheReferenceBits:85
                           test_fast_paths.FastPaths.BinnedTilesSkipOnlyHiddenBackFaces:80
                           test_faults.Faults.EveryFailedAllocationIsReportedAndRecoverableComputeStaging:250
                           test_faults.Faults.EveryFailedAllocationIsReportedAndRecoverableCompute:180
                           test_split:195 test_cli_meshes:165 test_render:96 test_cli:91 test_robust:85
                           test_transparency:80 test_faults:60)
  string(REPLACE ":" ";" test_cost "${test_cost}")
  list(GET test_cost 0 name)
  list(GET test_cost 1 cost)
  set_tests_properties(${name} PROPERTIES COST ${cost})
endforeach()
