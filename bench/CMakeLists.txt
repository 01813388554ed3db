# bench_static_world: the CPU static layer's per-frame cost against the dynamic meshes alone and a
# full build (a tool, not a test: static_world.cpp).
set(BRICKVOX_BENCH_ASSETS "${PROJECT_SOURCE_DIR}/../shared/assets" CACHE PATH "Models for the benchmarks")
add_executable(bench_static_world static_world.cpp)
target_compile_options(bench_static_world PRIVATE -Wall -Wextra)
target_link_libraries(bench_static_world PRIVATE brickvox::brickvox)
target_compile_definitions(bench_static_world PRIVATE BRICKVOX_ASSETS="${BRICKVOX_BENCH_ASSETS}")

# bench_trace: Mrays/s of the brickmap tracer (CPU, Vulkan) beside Embree 3 on the same rays and scene.
# A tool, not a test. Skipped when Embree 3 is not installed (libembree-dev).
find_package(embree 3 CONFIG QUIET)
if(NOT embree_FOUND)
  message(STATUS "bench_trace: Embree 3 not found, benchmark skipped")
  return()
endif()
add_executable(bench_trace bench_trace.cpp)
target_compile_options(bench_trace PRIVATE -Wall -Wextra)
target_include_directories(bench_trace PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(bench_trace PRIVATE brickvox::brickvox embree Threads::Threads)
target_compile_definitions(bench_trace PRIVATE BRICKVOX_ASSETS="${BRICKVOX_BENCH_ASSETS}")
