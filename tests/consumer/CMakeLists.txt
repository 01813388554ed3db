# A tiny engine-side project that uses an installed brickvox through find_package.
cmake_minimum_required(VERSION 3.25)
project(brickvox_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(brickvox 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE brickvox::brickvox brickvox::vdb)

# The installed GLSL headers are self-contained: an engine shader that includes brickvox_trace.glsl
# (with and without brickvox_frame.h) compiles against the package's include directory alone.
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
find_program(SPIRV_VAL spirv-val)  # optional: also validate the SPIR-V (scalar layout, as the device enables it)
get_target_property(brickvox_includes brickvox::brickvox INTERFACE_INCLUDE_DIRECTORIES)
find_path(BRICKVOX_GLSL_DIR brickvox_trace.glsl PATHS ${brickvox_includes} NO_DEFAULT_PATH NO_CACHE REQUIRED)
set(consumer_spv "")
foreach(variant plain frame)
  set(defs "")
  if(variant STREQUAL "frame")
    set(defs -DBVX_CONSUMER_FRAME)
  endif()
  set(out ${CMAKE_CURRENT_BINARY_DIR}/trace_consumer_${variant}.spv)
  set(validate "")
  if(SPIRV_VAL)
    set(validate COMMAND ${SPIRV_VAL} --target-env vulkan1.2 --scalar-block-layout ${out})
  endif()
  add_custom_command(OUTPUT ${out}
    COMMAND ${GLSLANG_VALIDATOR} --target-env vulkan1.2 -V --quiet ${defs} -I${BRICKVOX_GLSL_DIR}
            -o ${out} ${CMAKE_CURRENT_SOURCE_DIR}/trace_consumer.comp
    ${validate}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/trace_consumer.comp VERBATIM)
  list(APPEND consumer_spv ${out})
endforeach()
add_custom_target(consumer_shaders ALL DEPENDS ${consumer_spv})
