add_executable(brickvox_cli brickvox.cpp voxelize.cpp frames.cpp bench.cpp trace.cpp render.cpp naive_voxelizer.cpp
  bench_compare.cpp bench_measure.cpp bench_scenes.cpp bench_plot.cpp bench_stubs.cpp chart.cpp ray_file.cpp)
# The snap of the naive voxelizer rounds the subtraction and the multiplication separately.
set_source_files_properties(naive_voxelizer.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
set_target_properties(brickvox_cli PROPERTIES OUTPUT_NAME brickvox)
target_compile_options(brickvox_cli PRIVATE -Wall -Wextra)
target_link_libraries(brickvox_cli PRIVATE brickvox::brickvox)
# PNG output of `brickvox trace` (stb_image_write; the implementation is in libstb).
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
target_link_libraries(brickvox_cli PRIVATE PkgConfig::STB)
if(BRICKVOX_WITH_OPENVDB)
  list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
  set(brickvox_shared_saved ${BUILD_SHARED_LIBS})  # FindOpenVDB sets BUILD_SHARED_LIBS ON as a side effect
  find_package(OpenVDB REQUIRED COMPONENTS openvdb)
  set(BUILD_SHARED_LIBS ${brickvox_shared_saved})
  target_link_libraries(brickvox_cli PRIVATE brickvox::vdb OpenVDB::openvdb)
  target_compile_definitions(brickvox_cli PRIVATE BRICKVOX_WITH_OPENVDB=1)
  # bench: OpenVDB's unsigned distance field as a peer (its own translation unit: MeshToVolume is heavy).
  target_sources(brickvox_cli PRIVATE bench_openvdb.cpp)
endif()
# bench: Embree 3 as a peer (libembree-dev); without it `brickvox bench --scene` reports it unavailable.
find_package(embree 3 CONFIG QUIET)
if(embree_FOUND)
  target_sources(brickvox_cli PRIVATE bench_embree.cpp)
  target_link_libraries(brickvox_cli PRIVATE embree)
  target_compile_definitions(brickvox_cli PRIVATE BRICKVOX_WITH_EMBREE=1)
endif()
install(TARGETS brickvox_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
