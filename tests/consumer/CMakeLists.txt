# A tiny engine-side project that uses an installed brickvox through find_package.
cmake_minimum_required(VERSION 3.25)
project(brickvox_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(brickvox 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE brickvox::brickvox brickvox::vdb)
