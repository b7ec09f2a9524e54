# A separate project that uses an installed vkshade, as an application would.
cmake_minimum_required(VERSION 3.25)
project(vkshade_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(vkshade CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE vkshade::vkshade)
