# brickvox::brickvox — core, CPU reference backend, loaders.
add_library(brickvox
  src/core/brickmap.cpp
  src/core/tree.cpp
  src/core/grid.cpp
  src/core/raster.cpp
  src/core/snap.cpp
  src/cpu/setup.cpp
  src/cpu/coarse.cpp
  src/cpu/bricks.cpp
  src/cpu/fine.cpp
  src/cpu/static_layer.cpp
  src/cpu/builder_cpu.cpp
  src/io/gltf.cpp
  src/io/obj.cpp
  src/io/scene.cpp
  src/io/builtin_scene.cpp
  src/io/builtin_animated.cpp
  src/io/stadium.cpp
  src/io/town.cpp
  src/io/output_file.cpp
  src/vulkan/builder_vulkan.cpp
  src/vulkan/frame.cpp
  src/vulkan/frame_record.cpp
  src/vulkan/pipelines.cpp
  src/vulkan/radix_sort.cpp
  src/scene/dynamic_scene.cpp
  src/scene/transform.cpp
  src/scene/scene_cpu.cpp
  src/scene/scene_vulkan.cpp
  src/trace/trace_cpu.cpp
  src/trace/camera.cpp
  src/trace/trace_vulkan.cpp
  src/subdiv/subdiv_obj.cpp
  src/subdiv/subdivision.cpp
  src/subdiv/subdiv_vulkan.cpp
  src/io/gltf_access.cpp
  src/anim/gltf_anim.cpp
  src/anim/animation.cpp
)
include(src/vulkan/vulkan.cmake)
add_dependencies(brickvox brickvox_shaders)
target_include_directories(brickvox PRIVATE ${BRICKVOX_SPV_DIR})
# Vulkan structs are value-initialized from their sType only ({VK_STRUCTURE_TYPE_...}), on purpose.
set_source_files_properties(src/vulkan/builder_vulkan.cpp src/vulkan/frame.cpp src/vulkan/frame_record.cpp src/vulkan/pipelines.cpp src/vulkan/context.cpp src/scene/scene_vulkan.cpp
  PROPERTIES COMPILE_OPTIONS "-Wno-missing-field-initializers")
add_library(brickvox::brickvox ALIAS brickvox)
set(BRICKVOX_WARNINGS -Wall -Wextra)
target_compile_options(brickvox PRIVATE ${BRICKVOX_WARNINGS})
# The lattice snap must round identically on CPU and GPU: no FMA contraction.
set_source_files_properties(src/core/snap.cpp src/core/grid.cpp src/scene/transform.cpp src/subdiv/subdivision.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
# The tracer takes the same float decisions as shaders/brickvox_trace.glsl (precise): no contraction either.
set_source_files_properties(src/trace/trace_cpu.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
target_include_directories(brickvox
  PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/shaders>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(brickvox PUBLIC glm::glm PRIVATE TinyGLTF::TinyGLTF Threads::Threads)
# OpenSubdiv (subdivision surfaces): an imported target of our own, also installed for the package.
include(${PROJECT_SOURCE_DIR}/cmake/brickvoxOpenSubdiv.cmake)
target_link_libraries(brickvox PRIVATE OpenSubdiv::osdCPU)
install(FILES ${PROJECT_SOURCE_DIR}/cmake/brickvoxOpenSubdiv.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/brickvox)
set_target_properties(brickvox PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME brickvox)
if(BRICKVOX_SANITIZE)
  # A sanitized static brickvox needs the sanitizer runtime wherever it is linked (the installed package too).
  target_link_options(brickvox INTERFACE -fsanitize=${BRICKVOX_SANITIZE})
endif()
set(BRICKVOX_EXPORTED brickvox)

if(BRICKVOX_WITH_OPENVDB)
  list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
  # FindOpenVDB sets BUILD_SHARED_LIBS ON as a side effect: keep the caller's choice.
  set(brickvox_shared_saved ${BUILD_SHARED_LIBS})
  find_package(OpenVDB REQUIRED COMPONENTS openvdb)
  set(BUILD_SHARED_LIBS ${brickvox_shared_saved})
  # brickvox::vdb — OpenVDB export and validation, kept apart so the core does not need OpenVDB.
  add_library(brickvox_vdb src/vdb/vdb.cpp)
  add_library(brickvox::vdb ALIAS brickvox_vdb)
  target_compile_options(brickvox_vdb PRIVATE ${BRICKVOX_WARNINGS})
  target_link_libraries(brickvox_vdb PUBLIC brickvox PRIVATE OpenVDB::openvdb)
  target_include_directories(brickvox_vdb PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  set_target_properties(brickvox_vdb PROPERTIES EXPORT_NAME vdb POSITION_INDEPENDENT_CODE ON)
  list(APPEND BRICKVOX_EXPORTED brickvox_vdb)
endif()

install(TARGETS ${BRICKVOX_EXPORTED} EXPORT brickvoxTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/brickvox DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The GLSL headers engines include (-I<prefix>/include): layout, frame info, and the traversal
# brickvox_trace.glsl with the correctly rounded division it uses (fdiv.glsl).
install(FILES ${PROJECT_SOURCE_DIR}/shaders/brickvox_layout.h ${PROJECT_SOURCE_DIR}/shaders/brickvox_frame.h
  ${PROJECT_SOURCE_DIR}/shaders/brickvox_trace.glsl ${PROJECT_SOURCE_DIR}/shaders/fdiv.glsl DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT brickvoxTargets NAMESPACE brickvox:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/brickvox)
set(BRICKVOX_CONFIG_WITH_OPENVDB ${BRICKVOX_WITH_OPENVDB})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/brickvoxConfig.cmake.in
  ${PROJECT_BINARY_DIR}/brickvoxConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/brickvox)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/brickvoxConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/brickvoxConfig.cmake ${PROJECT_BINARY_DIR}/brickvoxConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/brickvox)
