# BRICKVOX_SANITIZE (issue 12): the whole tree (library, tools, samples, tests) built with
# -fsanitize=<list>, "address,undefined" or "thread" (g++ 12; ASan and TSan do not combine).
# Every ctest run of the build gets the runtime options and our suppressions from
# cmake/sanitizers/ through <build>/sanitizer_env.cmake, which ctest reads before any test.
#
# What was seen with g++ 12, Mesa 22.3.6 lavapipe, loader/validation layer 1.3.239 (Debian 12):
# - ASan + UBSan work with the Vulkan loader, the dlopen'ed lavapipe ICD and the validation layer
#   (none of them instrumented: their memory errors are not seen, their allocations are).
# - LeakSanitizer runs at exit, after vkDestroyInstance unloaded the layer: its frames print as
#   "<unknown module>" and no suppression can name them. The library and the viewer pin the ICDs
#   and layers with RTLD_NODELETE in ASan builds (pinVulkanModules): their globals
#   stay roots (lavapipe still points to blocks at unload) and lsan.supp can name the layer.
# - An LD_PRELOAD shim (samples/engine_loop/vkcount_test.sh) must come after the sanitizer
#   runtime ("ASan runtime does not come first"): the script preloads the runtime first.
# - ASan's detect_stack_use_after_return costs ~40% more CPU on the heavy tests (a fake frame per
#   call): left at its default (off) to keep .ci/run within its time.
# - TSan (in .ci/run): the internally multi-threaded and concurrently callable parts, i.e.
#   the CPU builder's parallelBlocks stages, traceRays/traceRaysBruteForce with threads, builders and
#   callers on distinct threads, SubdivSurface, DynamicScene on both backends:
#     cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1 -DNDEBUG" \
#       -DBRICKVOX_SANITIZE=thread -DBRICKVOX_BUILD_SAMPLES=OFF -DBRICKVOX_BUILD_BENCH=OFF
#     cmake --build build-tsan -j2 --target test_build test_trace test_auto_grid test_naive_voxelizer test_subdiv test_dynamic_scene test_static_layer
#     ctest --test-dir build-tsan -j2 -R '^(Build|Trace|Assets/TraceAssets|AutoGrid|NaiveVoxelizer|Subdiv|SubdivBadInput|SubdivObj|DynamicScene|StaticLayer)\.'
#   70 tests, clean (tsan.supp: TBB/OpenVDB only), ~2 min build + ~1.5 min on 2 cores.
if(NOT BRICKVOX_SANITIZE)
  return()
endif()
if(BRICKVOX_SANITIZE MATCHES "address|leak" AND BRICKVOX_SANITIZE MATCHES "thread")
  message(FATAL_ERROR "BRICKVOX_SANITIZE=${BRICKVOX_SANITIZE}: ThreadSanitizer does not combine with address/leak")
endif()
set(brickvox_sanitize_flags -fsanitize=${BRICKVOX_SANITIZE} -fno-omit-frame-pointer)
if(BRICKVOX_SANITIZE MATCHES "undefined")
  # A UB report fails the test (exit code) instead of printing and going on.
  list(APPEND brickvox_sanitize_flags -fno-sanitize-recover=undefined)
endif()
add_compile_options(${brickvox_sanitize_flags})
add_link_options(-fsanitize=${BRICKVOX_SANITIZE})
message(STATUS "brickvox: sanitizers ${BRICKVOX_SANITIZE}")

set(supp ${PROJECT_SOURCE_DIR}/cmake/sanitizers)
# Options: halt and exit non-zero on the first report; detect_leaks on for ASan (default on Linux,
# stated); abort_on_error off so ctest sees the report and an exit code, not a core dump. The
# quarantine of freed memory is 32 MB, not 256: the soak and repeated-build tests bound the
# resident set, and with 256 MB they measured the quarantine filling (Soak.TenThousandCpuFrames:
# 318 -> 380 MB over its last two scenes; 85 -> 84 MB with 32, 50 -> 47 with 8).
set(asan_opts "detect_leaks=1:abort_on_error=0:halt_on_error=1:strict_string_checks=1:check_initialization_order=1:quarantine_size_mb=32:suppressions=${supp}/asan.supp")
set(lsan_opts "suppressions=${supp}/lsan.supp:print_suppressions=0")
set(ubsan_opts "print_stacktrace=1:halt_on_error=1:suppressions=${supp}/ubsan.supp")
set(tsan_opts "halt_on_error=1:second_deadlock_stack=1:suppressions=${supp}/tsan.supp")
# ctest evaluates this file in its own process before running the tests; set(ENV) there is
# inherited by every test, gtest-discovered or not (gtest_discover_tests's PROPERTIES cannot
# carry a list of ENVIRONMENT entries). Options already in the caller's environment come last,
# so they win.
file(WRITE ${PROJECT_BINARY_DIR}/sanitizer_env.cmake
"# Written by cmake/brickvoxSanitizers.cmake (BRICKVOX_SANITIZE=${BRICKVOX_SANITIZE}).
set(ENV{ASAN_OPTIONS} \"${asan_opts}:\$ENV{ASAN_OPTIONS}\")
set(ENV{LSAN_OPTIONS} \"${lsan_opts}:\$ENV{LSAN_OPTIONS}\")
set(ENV{UBSAN_OPTIONS} \"${ubsan_opts}:\$ENV{UBSAN_OPTIONS}\")
set(ENV{TSAN_OPTIONS} \"${tsan_opts}:\$ENV{TSAN_OPTIONS}\")
")
set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY TEST_INCLUDE_FILES ${PROJECT_BINARY_DIR}/sanitizer_env.cmake)
