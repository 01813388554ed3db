# Compiles the compute shaders to SPIR-V headers (const uint32_t NAME_spv[]) embedded in the library.
# --quiet: no echo of the file name, but compile errors still reach the build log.
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
set(BRICKVOX_SPV_DIR ${CMAKE_CURRENT_BINARY_DIR}/spv PARENT_SCOPE)
set(spv_dir ${CMAKE_CURRENT_BINARY_DIR}/spv)
file(MAKE_DIRECTORY ${spv_dir})
set(BRICKVOX_SPV_HEADERS "")

# brickvox_shader(NAME SOURCE [DEFINES...]) -> ${spv_dir}/NAME_spv.h
function(brickvox_shader name source)
  set(out ${spv_dir}/${name}_spv.h)
  set(defs "")
  foreach(d ${ARGN})
    list(APPEND defs -D${d})
  endforeach()
  add_custom_command(OUTPUT ${out}
    COMMAND ${GLSLANG_VALIDATOR} --target-env vulkan1.2 -V ${defs} -I${CMAKE_CURRENT_SOURCE_DIR}
            --quiet --depfile ${out}.d --vn ${name}_spv -o ${out} ${CMAKE_CURRENT_SOURCE_DIR}/${source}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${source}
    DEPFILE ${out}.d
    COMMENT "glslang ${name}"
    VERBATIM)
  set(BRICKVOX_SPV_HEADERS ${BRICKVOX_SPV_HEADERS} ${out} PARENT_SCOPE)
endfunction()

brickvox_shader(setup setup.comp)
brickvox_shader(setup_clip setup_clip.comp)
brickvox_shader(coarse_count coarse.comp BVX_FILL=0)
brickvox_shader(coarse_fill coarse.comp BVX_FILL=1)
brickvox_shader(coarse_count_big coarse.comp BVX_FILL=0 BVX_BIG=1)
brickvox_shader(coarse_fill_big coarse.comp BVX_FILL=1 BVX_BIG=1)
brickvox_shader(coarse_copy coarse_copy.comp)
brickvox_shader(bricks bricks.comp)
brickvox_shader(tree tree.comp)
brickvox_shader(fine_count fine.comp BVX_FILL=0)
brickvox_shader(fine_fill fine.comp BVX_FILL=1)
brickvox_shader(scan scan.comp)
brickvox_shader(scan_shared scan.comp BVX_SCAN_SHARED=1)
brickvox_shader(scan_entries scan.comp BVX_SCAN_ENTRIES=1)
brickvox_shader(scan_runs scan.comp BVX_SCAN_RUNS=1)
brickvox_shader(scan_masks scan.comp BVX_SCAN_MASKS=1 BVX_SCAN_SHARED=1)
brickvox_shader(bounds bounds.comp)
brickvox_shader(grid grid.comp)
brickvox_shader(args args.comp)
brickvox_shader(gather gather.comp)
brickvox_shader(assemble assemble.comp)
brickvox_shader(deform deform.comp)
brickvox_shader(trace trace.comp)
brickvox_shader(subdiv subdiv.comp)
# Radix sort (lib/src/vulkan/radix_sort.cpp): one source, a variant per pass.
brickvox_shader(radix_args radix.comp RADIX_MODE=0)
brickvox_shader(radix_hist radix.comp RADIX_MODE=1)
brickvox_shader(radix_scatter radix.comp RADIX_MODE=4)
brickvox_shader(radix_scatter_reorder radix.comp RADIX_MODE=4 RADIX_REORDER=1)
brickvox_shader(radix_hist_wide radix.comp RADIX_MODE=1 RADIX_WIDE=1)
brickvox_shader(radix_scatter_wide radix.comp RADIX_MODE=4 RADIX_WIDE=1)
add_custom_target(brickvox_shaders DEPENDS ${BRICKVOX_SPV_HEADERS})
set(BRICKVOX_SPV_HEADERS ${BRICKVOX_SPV_HEADERS} PARENT_SCOPE)
