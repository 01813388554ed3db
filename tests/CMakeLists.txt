find_package(GTest REQUIRED)
include(GoogleTest)

# brickvox_test(NAME [extra sources...] [COST N]): COST (the CPU-seconds the suite takes, roughly)
# makes a parallel ctest start the long suites first instead of last, so that -j2 keeps both
# cores busy to the end.
function(brickvox_test name)
  cmake_parse_arguments(PARSE_ARGV 1 T "" "COST" "")
  if(NOT T_COST)
    set(T_COST 0)
  endif()
  add_executable(${name} ${name}.cpp ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE brickvox::brickvox GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/lib/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
  target_compile_definitions(${name} PRIVATE BRICKVOX_ASSETS="${BRICKVOX_ASSETS}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "BRICKVOX_ASSETS=${BRICKVOX_ASSETS}" COST ${T_COST})
endfunction()

brickvox_test(test_overlap)
brickvox_test(test_rasterize)
brickvox_test(test_build)
brickvox_test(test_gltf)
brickvox_test(test_obj)
brickvox_test(test_builtin_scene)
brickvox_test(test_auto_grid)
brickvox_test(test_builtin_animated)
brickvox_test(test_static_layer COST 20)
if(BRICKVOX_WITH_OPENVDB)
  brickvox_test(test_openvdb)
  target_link_libraries(test_openvdb PRIVATE brickvox::vdb)
  brickvox_test(test_stadium)
  target_link_libraries(test_stadium PRIVATE brickvox::vdb)
  brickvox_test(test_world_scale COST 30)
  target_link_libraries(test_world_scale PRIVATE brickvox::vdb)
endif()

# The tracer against Embree 3 (libembree-dev), an oracle that shares no code with it. CI installs
# Embree; there a missing one fails the configuration rather than dropping the test.
find_package(embree 3 CONFIG QUIET)
if(embree_FOUND)
  brickvox_test(test_trace_embree)
  target_link_libraries(test_trace_embree PRIVATE embree)
elseif("$ENV{CI}" STREQUAL "true")
  message(FATAL_ERROR "Embree 3 (libembree-dev) not found: test_trace_embree needs it under CI=true")
else()
  message(WARNING "Embree 3 (libembree-dev) not found: test_trace_embree is not built")
endif()

# Vulkan suites run on whatever device is present (lavapipe in CI) with the validation layer on.
set(test_spv ${CMAKE_CURRENT_BINARY_DIR}/spv/test_fill_spv.h)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/spv)
add_custom_command(OUTPUT ${test_spv}
  COMMAND ${GLSLANG_VALIDATOR} --target-env vulkan1.2 -V --quiet --vn test_fill_spv -o ${test_spv}
          ${CMAKE_CURRENT_SOURCE_DIR}/shaders/test_fill.comp
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/test_fill.comp VERBATIM)
brickvox_test(test_vulkan_context ${test_spv})
target_include_directories(test_vulkan_context PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/spv)
brickvox_test(test_vulkan_build)
brickvox_test(test_vulkan_record)

# The GPU halves of the exact snap (fdivRn, ...) against the CPU, through tiny test shaders that
# include the library's GLSL from shaders/.
set(snap_test_spv "")
foreach(shader test_fdiv test_snap test_edge)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/spv/${shader}_spv.h)
  add_custom_command(OUTPUT ${out}
    COMMAND ${GLSLANG_VALIDATOR} --target-env vulkan1.2 -V -I${PROJECT_SOURCE_DIR}/shaders --depfile ${out}.d
            --quiet --vn ${shader}_spv -o ${out} ${CMAKE_CURRENT_SOURCE_DIR}/shaders/${shader}.comp
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/${shader}.comp DEPFILE ${out}.d VERBATIM)
  list(APPEND snap_test_spv ${out})
endforeach()
brickvox_test(test_snap)
brickvox_test(test_snap_vulkan ${snap_test_spv})
target_include_directories(test_snap_vulkan PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/spv ${BRICKVOX_SPV_DIR})
brickvox_test(test_radix_sort)

# Every shader the library embeds, and the test shaders over its public GLSL headers: no float
# multiply feeding an add or subtract without NoContraction (`precise`), so real GPUs round as the
# CPU does. The self-test first shows the check fails on an unprotected a * b + c.
find_program(SPIRV_OPT spirv-opt REQUIRED)
add_test(NAME Spirv.ContractionCheckFindsUnprotected
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/spirv_contraction.sh --self-test ${GLSLANG_VALIDATOR} ${PROJECT_SOURCE_DIR}/shaders)
add_test(NAME Spirv.NoUnprotectedContraction
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/spirv_contraction.sh ${BRICKVOX_SPV_DIR} ${CMAKE_CURRENT_BINARY_DIR}/spv)

# bench/gpu-check.sh, the one-call check for a GPU machine, at lavapipe's sizes (so it keeps working).
if(TARGET brickvox_cli AND TARGET brickvox_viewer)
  add_test(NAME Bench.GpuCheckSmall
           COMMAND ${PROJECT_SOURCE_DIR}/bench/gpu-check.sh --small --build ${PROJECT_BINARY_DIR} --assets ${BRICKVOX_ASSETS}
                   --out ${CMAKE_CURRENT_BINARY_DIR}/gpu-check-out)
  set_tests_properties(Bench.GpuCheckSmall PROPERTIES TIMEOUT 900 COST 20)
endif()

# The installed package works for a consumer project (find_package(brickvox)).
add_test(NAME Install.ConsumerFindsPackage
  COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer-work -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(Install.ConsumerFindsPackage PROPERTIES TIMEOUT 600)

# Stage trace: CPU tracer vs brute force; Vulkan tracer vs CPU.
brickvox_test(test_trace)
brickvox_test(test_trace_vulkan)
# Watertightness: rays from inside closed meshes never leak (both tracers and the oracle).
brickvox_test(test_watertight)
# Both call trace/intersect.h's edgeFunction directly: compiled as the tracer is, without contraction.
set_source_files_properties(test_watertight.cpp test_snap_vulkan.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
# Garbage geometry and rays, the ray-buffer preconditions (both backends).
brickvox_test(test_garbage)
# Allocation failure injected at every point of a build (host and Vulkan), nothing leaked.
brickvox_test(test_alloc_failure COST 60)
target_link_libraries(test_alloc_failure PRIVATE ${CMAKE_DL_LIBS})
# Soak: 10,000 animated CPU frames, 600 Vulkan frames, 10,000 builder cycles; memory stays flat.
brickvox_test(test_soak COST 80)
target_link_libraries(test_soak PRIVATE ${CMAKE_DL_LIBS})
if(BRICKVOX_BUILD_TOOLS)
  # brickvox trace: every primary ray checked against brute force on the GPU tracer; --time is later work.
  add_test(NAME Cli.TraceCheckVulkan COMMAND $<TARGET_FILE:brickvox_cli> trace ${BRICKVOX_ASSETS}/gltf/CesiumMan/CesiumMan.glb
           --backend vulkan --vk-validation --check --size 160x160 --out ${CMAKE_CURRENT_BINARY_DIR}/trace_cesium.png --json)
  set_tests_properties(Cli.TraceCheckVulkan PROPERTIES PASS_REGULAR_EXPRESSION "\"mismatches\": 0, .*\"validation_messages\": 0" TIMEOUT 300)
  # The stadium (sparse top level, a fine automatic grid over a 200 m square): both tracers against
  # brute force, the camera on a corner head.
  foreach(backend cpu vulkan)
    add_test(NAME Cli.TraceStadiumCheck.${backend} COMMAND $<TARGET_FILE:brickvox_cli> trace stadium --resolution auto
             --camera 96,1.5,96,100,1,100,0,1,0,50 --check --size 128x128 --backend ${backend} --vk-validation --json)
    set_tests_properties(Cli.TraceStadiumCheck.${backend} PROPERTIES ENVIRONMENT "BRICKVOX_ASSETS=${BRICKVOX_ASSETS}"
                         PASS_REGULAR_EXPRESSION "\"mismatches\": 0" TIMEOUT 300)
  endforeach()
  # The town (1.1M triangles): validated on the CPU; on Vulkan (lavapipe: 128 MiB buffers) it builds
  # because the first capacity guesses stay within the device's maxStorageBufferRange.
  add_test(NAME Cli.VoxelizeTown.cpu COMMAND $<TARGET_FILE:brickvox_cli> voxelize town --cell-size 2 --validate)
  add_test(NAME Cli.VoxelizeTown.vulkan COMMAND $<TARGET_FILE:brickvox_cli> voxelize town --cell-size 2 --backend vulkan --vk-validation)
  set_tests_properties(Cli.VoxelizeTown.cpu PROPERTIES ENVIRONMENT "BRICKVOX_ASSETS=${BRICKVOX_ASSETS}"
                       PASS_REGULAR_EXPRESSION "triangles  1113440 accepted.*validation passed: missed 0, spurious 0" TIMEOUT 600)
  set_tests_properties(Cli.VoxelizeTown.vulkan PROPERTIES ENVIRONMENT "BRICKVOX_ASSETS=${BRICKVOX_ASSETS}"
                       PASS_REGULAR_EXPRESSION "triangles  1113440 accepted.*occupancy  [0-9]+ cells" TIMEOUT 600)
  add_test(NAME Cli.TraceTimeNeedsScene COMMAND $<TARGET_FILE:brickvox_cli> trace --time 1.5)
  set_tests_properties(Cli.TraceTimeNeedsScene PROPERTIES PASS_REGULAR_EXPRESSION "--time needs a SCENE file")
  add_test(NAME Cli.TraceAnimatedCheckVulkan COMMAND $<TARGET_FILE:brickvox_cli> trace ${BRICKVOX_ASSETS}/gltf/CesiumMan/CesiumMan.glb
           --time 0.5 --backend vulkan --vk-validation --check --size 120x120 --json)
  set_tests_properties(Cli.TraceAnimatedCheckVulkan PROPERTIES PASS_REGULAR_EXPRESSION "\"mismatches\": 0, .*\"validation_messages\": 0" TIMEOUT 300)
endif()

# The command-line tool: JSON keys, exit codes, errors that name the file.
if(BRICKVOX_BUILD_TOOLS)
  set(bvx $<TARGET_FILE:brickvox_cli>)
  add_test(NAME Cli.VoxelizeBuiltinJson COMMAND ${bvx} voxelize --resolution 64 --validate --json)
  set_tests_properties(Cli.VoxelizeBuiltinJson PROPERTIES PASS_REGULAR_EXPRESSION
    "\"input\": \"builtin:default\".*\"triangles\": 37484.*\"rejected\": 0.*\"outside\": 0.*\"grid\": {\"origin\": \\[.*\"cell_size\".*\"dims\": \\[.*\"occupied_cells\".*\"bricks\".*\"occupied_subcells\".*\"cell_entries\".*\"subcell_entries\".*\"bytes\".*\"stages_ms\": {\"setup\".*\"validation\": {\"missed\": 0, \"spurious\": 0, \"checked\": [1-9]")
  add_test(NAME Cli.VoxelizeVulkanCesiumMan COMMAND ${bvx} voxelize ${BRICKVOX_ASSETS}/gltf/CesiumMan/CesiumMan.glb
           --backend vulkan --vk-validation --resolution 256 --validate --json)
  set_tests_properties(Cli.VoxelizeVulkanCesiumMan PROPERTIES PASS_REGULAR_EXPRESSION
    "\"backend\": \"vulkan\".*\"triangles\": 4672.*\"validation\": {\"missed\": 0, \"spurious\": 0.*\"validation_messages\": 0")
  # The world-anchored grid from the command line, on the GPU (grid computed there), validated.
  add_test(NAME Cli.VoxelizeAnchoredVulkan COMMAND ${bvx} voxelize ${BRICKVOX_ASSETS}/gltf/CesiumMan/CesiumMan.glb
           --backend vulkan --vk-validation --cell-size 0.03125 --time 0.5 --validate --json)
  set_tests_properties(Cli.VoxelizeAnchoredVulkan PROPERTIES PASS_REGULAR_EXPRESSION
    "\"cell_size\": 0.03125,.*\"mode\": \"anchored\".*\"validation\": {\"missed\": 0, \"spurious\": 0.*\"gpu_equals_cpu\": true.*\"validation_messages\": 0")
  add_test(NAME Cli.BadCellSize COMMAND ${bvx} voxelize --cell-size -1)
  set_tests_properties(Cli.BadCellSize PROPERTIES PASS_REGULAR_EXPRESSION "--cell-size expects a positive cell size")
  add_test(NAME Cli.MissingFileNamesIt COMMAND ${bvx} voxelize /nonexistent/model.glb)
  set_tests_properties(Cli.MissingFileNamesIt PROPERTIES WILL_FAIL ON)
  add_test(NAME Cli.MissingFileMessage COMMAND ${bvx} voxelize /nonexistent/model.glb)
  set_tests_properties(Cli.MissingFileMessage PROPERTIES PASS_REGULAR_EXPRESSION "/nonexistent/model.glb")
  add_test(NAME Cli.BadResolution COMMAND ${bvx} voxelize --resolution 0)
  set_tests_properties(Cli.BadResolution PROPERTIES PASS_REGULAR_EXPRESSION "resolution 0 is out of range")
  add_test(NAME Cli.Help COMMAND ${bvx} voxelize --help)
  set_tests_properties(Cli.Help PROPERTIES PASS_REGULAR_EXPRESSION "usage: brickvox voxelize")
  add_test(NAME Cli.BenchHelp COMMAND ${bvx} bench --help)
  set_tests_properties(Cli.BenchHelp PROPERTIES PASS_REGULAR_EXPRESSION "usage: brickvox bench")
  add_test(NAME Cli.UnknownOption COMMAND ${bvx} voxelize --frobnicate)
  set_tests_properties(Cli.UnknownOption PROPERTIES PASS_REGULAR_EXPRESSION "unknown option --frobnicate")
endif()

# Subdivision: stencils vs OpenSubdiv's PrimvarRefiner (CPU, Vulkan); the sandwich on animated cages.
brickvox_test(test_subdiv)
target_link_libraries(test_subdiv PRIVATE OpenSubdiv::osdCPU)
if(BRICKVOX_WITH_OPENVDB)
  target_link_libraries(test_subdiv PRIVATE brickvox::vdb)
  target_compile_definitions(test_subdiv PRIVATE BVX_TEST_VDB=1)
endif()
brickvox_test(test_subdiv_vulkan)
target_link_libraries(test_subdiv_vulkan PRIVATE OpenSubdiv::osdCPU)
brickvox_test(test_dynamic_scene)

# glTF animation and skinning: sampling vs hand values, bad input, the sandwich; GPU skinning = CPU.
brickvox_test(test_animation)
if(BRICKVOX_WITH_OPENVDB)
  target_link_libraries(test_animation PRIVATE brickvox::vdb)
  target_compile_definitions(test_animation PRIVATE BVX_TEST_VDB=1)
endif()

if(BRICKVOX_BUILD_TOOLS)
  # Animated input through the command line: a skinned frame on the GPU, validated with the CPU-deformed
  # triangles of the same frame; a frame sequence of a waving subdivision surface.
  add_test(NAME Cli.VoxelizeCesiumManTimeVulkan COMMAND $<TARGET_FILE:brickvox_cli> voxelize ${BRICKVOX_ASSETS}/gltf/CesiumMan/CesiumMan.glb
           --time 0.7 --backend vulkan --vk-validation --validate --json)
  set_tests_properties(Cli.VoxelizeCesiumManTimeVulkan PROPERTIES PASS_REGULAR_EXPRESSION
    "\"time\": 0.7.*\"validation\": {\"missed\": 0, \"spurious\": 0, \"checked\": [1-9][0-9]*, \"ms\": [0-9.e+-]+, \"gpu_equals_cpu\": true}.*\"validation_messages\": 0")
  add_test(NAME Cli.VoxelizeSubdivFrames COMMAND $<TARGET_FILE:brickvox_cli> voxelize ${BRICKVOX_ASSETS}/opensubdiv/catmark_pawn.obj
           --subdiv 2 --frames 0:1:0.25 --backend vulkan --validate --json)
  set_tests_properties(Cli.VoxelizeSubdivFrames PROPERTIES PASS_REGULAR_EXPRESSION
    "\"frames\": \\[{\"time\": 0,.*\"time\": 1,.*\"gpu_equals_cpu\": true}}\\]")
  set_tests_properties(Cli.VoxelizeSubdivFrames PROPERTIES FAIL_REGULAR_EXPRESSION "\"missed\": [1-9]|\"spurious\": [1-9]|gpu_equals_cpu\": false")
endif()

if(BRICKVOX_BUILD_TOOLS)
  # Every skinned model at 5 animation times on the Vulkan backend: the sandwich holds and the GPU frame
  # equals the CPU-deformed one (voxelize validates each frame with the CPU's triangles).
  foreach(model SimpleSkin/SimpleSkin.gltf RiggedSimple/RiggedSimple.glb RiggedFigure/RiggedFigure.glb CesiumMan/CesiumMan.glb)
    get_filename_component(name ${model} NAME_WE)
    add_test(NAME Cli.AnimatedFramesVulkan.${name} COMMAND $<TARGET_FILE:brickvox_cli> voxelize ${BRICKVOX_ASSETS}/gltf/${model}
             --frames 0:1.2:0.3 --resolution 128 --backend vulkan --validate --json)
    set_tests_properties(Cli.AnimatedFramesVulkan.${name} PROPERTIES
      PASS_REGULAR_EXPRESSION "\"time\": 1.2[0-9]*,.*\"gpu_equals_cpu\": true}}\\]"
      FAIL_REGULAR_EXPRESSION "\"missed\": [1-9]|\"spurious\": [1-9]|gpu_equals_cpu\": false")
  endforeach()
endif()

# brickvox bench's naive exact voxelizer equals the CPU build, sub-cell for sub-cell.
if(BRICKVOX_BUILD_TOOLS)
  brickvox_test(test_naive_voxelizer ${PROJECT_SOURCE_DIR}/tools/naive_voxelizer.cpp)
  target_include_directories(test_naive_voxelizer PRIVATE ${PROJECT_SOURCE_DIR}/tools)
  set_source_files_properties(${PROJECT_SOURCE_DIR}/tools/naive_voxelizer.cpp DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
endif()

# Rays as data: the ray/hit file format, and `brickvox trace --rays IN --hits OUT` end to end.
if(BRICKVOX_BUILD_TOOLS)
  brickvox_test(test_ray_file ${PROJECT_SOURCE_DIR}/tools/ray_file.cpp)
  target_include_directories(test_ray_file PRIVATE ${PROJECT_SOURCE_DIR}/tools)
  add_test(NAME Cli.TraceRayFile COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/ray_file_cli.sh $<TARGET_FILE:brickvox_cli>
           ${BRICKVOX_ASSETS}/gltf/CesiumMan/CesiumMan.glb ${CMAKE_CURRENT_BINARY_DIR}/ray-file)
  set_tests_properties(Cli.TraceRayFile PROPERTIES PASS_REGULAR_EXPRESSION "ok: round trip" TIMEOUT 120)
  # Bad command-line values and malformed files: exit 2 and one line naming the problem, each row
  # of the README's "Bad input" table (the script prints the table with --table).
  add_test(NAME Cli.BadInputs COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs_cli.sh $<TARGET_FILE:brickvox_cli>
           ${BRICKVOX_ASSETS} ${CMAKE_CURRENT_BINARY_DIR}/bad-inputs)
  set_tests_properties(Cli.BadInputs PROPERTIES PASS_REGULAR_EXPRESSION "ok: [0-9]+ bad inputs" SKIP_REGULAR_EXPRESSION "^SKIP:"
                       TIMEOUT 600)
  # The output discipline (bvx::OutputFile): a full disk, links, outputs that are inputs.
  add_test(NAME Cli.Outputs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/outputs_cli.sh $<TARGET_FILE:brickvox_cli>
           ${BRICKVOX_ASSETS} ${CMAKE_CURRENT_BINARY_DIR}/outputs)
  set_tests_properties(Cli.Outputs PROPERTIES PASS_REGULAR_EXPRESSION "ok: outputs" TIMEOUT 600)
  # A --check that compared nothing fails (exit 1): a camera that sees nothing, replayed rays that hit nothing.
  set(expect ${PROJECT_SOURCE_DIR}/samples/anim_viewer/expect.sh)
  add_test(NAME Cli.TraceCheckComparedNothing COMMAND sh ${expect} 1 "check FAILED: nothing was compared: none of the 256 rays compared hit anything"
           $<TARGET_FILE:brickvox_cli> trace ${BRICKVOX_ASSETS}/gltf/CesiumMan/CesiumMan.glb --camera 0,0,5,0,0,10,0,1,0,50 --size 16x16 --check)
  add_test(NAME Cli.TraceReplayCheckComparedNothing COMMAND sh -c "\"$0\" trace --size 4x4 --write-rays \"$1/nothing-rays.bin\" > /dev/null && sh \"$2\" 1 'check FAILED: nothing was compared: none of the 16 rays' \"$0\" trace \"$3\" --rays \"$1/nothing-rays.bin\" --hits \"$1/nothing-hits.bin\" --check"
           $<TARGET_FILE:brickvox_cli> ${CMAKE_CURRENT_BINARY_DIR} ${expect} ${BRICKVOX_ASSETS}/gltf/CesiumMan/CesiumMan.glb)
  # The step cap bounds triangle tests too: 10^6 coincident triangles in one brick, 4096 rays capped
  # at 256 steps take milliseconds (uncapped, each ray tests every triangle: about 40 s here).
  add_test(NAME Cli.TraceStepCapBoundsTriangleTests COMMAND sh -c "awk 'BEGIN { print \"v 0 0 0\\nv 1 0 0\\nv 0 1 0\"; for (i = 0; i < 1000000; i++) print \"f 1 2 3\" }' > \"$1/pile.obj\" && sh \"$2\" 0 'primary    4096 rays, 0 hits, [0-9]+ capped' \"$0\" trace \"$1/pile.obj\" --resolution 4 --size 64x64 --max-steps 256"
           $<TARGET_FILE:brickvox_cli> ${CMAKE_CURRENT_BINARY_DIR} ${expect})
  set_tests_properties(Cli.TraceStepCapBoundsTriangleTests PROPERTIES TIMEOUT 30)
  add_test(NAME Cli.BenchBadResolution COMMAND ${bvx} bench --scene builtin --resolution 64)
  set_tests_properties(Cli.BenchBadResolution PROPERTIES PASS_REGULAR_EXPRESSION "--resolution must be 128..1024, got 64")
  add_test(NAME Cli.BenchSceneHelp COMMAND ${bvx} bench --scene builtin --help)
  set_tests_properties(Cli.BenchSceneHelp PROPERTIES PASS_REGULAR_EXPRESSION "usage: brickvox bench --scene crowd.subdiv.builtin.stadium.town.FILE")
  # The comparison's JSON keys on a small run (the built-in scene, small picture, no OpenVDB: seconds).
  add_test(NAME Cli.BenchSceneJson COMMAND ${bvx} bench --scene builtin --resolution 128 --repeat 1 --size 128x96 --no-openvdb --json)
  set_tests_properties(Cli.BenchSceneJson PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION
    "\"build_ms\": {\"brickvox\": [0-9.e+-]+, \"brickvox_deform\": [0-9.e+-]+, \"embree_low\": .*\"embree_refit\": .*\"embree_sah\": .*\"openvdb_udf\": null, \"naive\": [0-9.e+-]+}.*\"trace_mrays\": {\"brickvox_primary\": .*\"embree_primary\": .*\"brickvox_shadow\": .*\"embree_shadow\": .*\"brickvox_ao\": .*\"embree_ao\": .*\"frame_ms\": {\"brickvox\": .*\"embree\": .*\"ratios\": {\"build_vs_embree_low\": .*\"primary_vs_embree\": .*\"shadow_vs_embree\": .*\"frame_vs_embree\": .*\"build_vs_naive\": .*\"build_vs_openvdb\": .*\"naive_differs\": 0,")
endif()
