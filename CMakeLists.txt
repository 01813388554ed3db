cmake_minimum_required(VERSION 3.25)
project(brickvox VERSION 0.1.0 LANGUAGES CXX)

option(BRICKVOX_BUILD_TESTS "Build the GoogleTest suites" ON)
option(BRICKVOX_BUILD_TOOLS "Build the brickvox command-line tool" ON)
option(BRICKVOX_BUILD_SAMPLES "Build the samples" ON)
option(BRICKVOX_WITH_OPENVDB "Build brickvox::vdb (OpenVDB export and validation)" ON)
option(BRICKVOX_BUILD_BENCH "Build bench/ (tracer vs Embree 3; skipped without Embree)" ON)
option(BRICKVOX_BUILD_FUZZ "Build fuzz/ (libFuzzer targets; clang only, ASan + UBSan on every target)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# x86-64-v2 (POPCNT, SSE4.2; every x86-64 CPU since 2009): without it std::popcount, used by every
# tree lookup and sub-cell rank of the tracer, is a libgcc call. OFF for a baseline x86-64 build.
option(BRICKVOX_X86_64_V2 "Compile for x86-64-v2 on x86-64" ON)
if(BRICKVOX_X86_64_V2 AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$"
   AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-march=x86-64-v2)
endif()

# Sanitizer builds: ASan+UBSan or TSan over everything (cmake/brickvoxSanitizers.cmake, .ci/run).
set(BRICKVOX_SANITIZE "" CACHE STRING "Build with -fsanitize=LIST: address,undefined | thread (empty: none)")
include(cmake/brickvoxSanitizers.cmake)

# Fuzzing instruments the library too: coverage feedback and sanitizers must see the loaders and
# the builder, not just the harnesses. Use a build directory of its own (fuzz/run.sh does).
if(BRICKVOX_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BRICKVOX_BUILD_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(glm CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_package(Vulkan REQUIRED)

if(BRICKVOX_BUILD_TESTS)
  enable_testing()
  # Test models (never committed): tests/ and samples/ read them from here.
  set(BRICKVOX_ASSETS "${PROJECT_SOURCE_DIR}/../shared/assets" CACHE PATH "Test models (../shared/assets)")
endif()
add_subdirectory(shaders)
add_subdirectory(lib)
if(BRICKVOX_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(BRICKVOX_BUILD_SAMPLES)
  add_subdirectory(samples)
endif()
if(BRICKVOX_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(BRICKVOX_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(BRICKVOX_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
