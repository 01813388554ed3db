find_package(GTest REQUIRED)
include(GoogleTest)
set(BRICKVOX_ASSETS "${PROJECT_SOURCE_DIR}/../shared/assets" CACHE PATH "Test models (../shared/assets)")

function(brickvox_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE brickvox::brickvox GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/lib/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
  target_compile_definitions(${name} PRIVATE BRICKVOX_ASSETS="${BRICKVOX_ASSETS}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "BRICKVOX_ASSETS=${BRICKVOX_ASSETS}")
endfunction()

brickvox_test(test_overlap)
brickvox_test(test_rasterize)
brickvox_test(test_build)
brickvox_test(test_gltf)
brickvox_test(test_obj)
brickvox_test(test_builtin_scene)
if(BRICKVOX_WITH_OPENVDB)
  brickvox_test(test_openvdb)
  target_link_libraries(test_openvdb PRIVATE brickvox::vdb)
endif()

# Vulkan suites run on whatever device is present (lavapipe in CI) with the validation layer on.
set(test_spv ${CMAKE_CURRENT_BINARY_DIR}/spv/test_fill_spv.h)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/spv)
add_custom_command(OUTPUT ${test_spv}
  COMMAND ${GLSLANG_VALIDATOR} --target-env vulkan1.2 -V --vn test_fill_spv -o ${test_spv}
          ${CMAKE_CURRENT_SOURCE_DIR}/shaders/test_fill.comp > /dev/null
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/test_fill.comp VERBATIM)
brickvox_test(test_vulkan_context ${test_spv})
target_include_directories(test_vulkan_context PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/spv)
brickvox_test(test_vulkan_build)
