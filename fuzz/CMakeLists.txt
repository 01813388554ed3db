# libFuzzer targets (BRICKVOX_BUILD_FUZZ, clang only): the glTF and OBJ loaders, the subdivision
# cage loader, the CPU build and the CPU tracer on hostile input. The top-level CMakeLists adds
# ASan + UBSan (+ libFuzzer coverage) to every target of such a build; fuzz/run.sh runs them.
function(brickvox_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE brickvox::brickvox)
  target_compile_options(${name} PRIVATE -Wall -Wextra -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

brickvox_fuzzer(fuzz_gltf)
brickvox_fuzzer(fuzz_obj)
brickvox_fuzzer(fuzz_subdiv_obj)
brickvox_fuzzer(fuzz_build)
brickvox_fuzzer(fuzz_trace)
