# The Vulkan layer: context, buffers, programs, submission and timestamps.
add_library(vkshade_vk STATIC check.cpp context.cpp buffer.cpp program.cpp timer.cpp)
target_include_directories(vkshade_vk PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vkshade_vk PUBLIC Vulkan::Vulkan)
