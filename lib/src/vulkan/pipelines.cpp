#include "vulkan/pipelines.h"

#include <cstdint>

#include "args_spv.h"
#include "bounds_spv.h"
#include "bricks_spv.h"
#include "coarse_count_big_spv.h"
#include "coarse_copy_spv.h"
#include "coarse_count_spv.h"
#include "coarse_fill_big_spv.h"
#include "coarse_fill_spv.h"
#include "fine_count_spv.h"
#include "tree_spv.h"
#include "fine_fill_spv.h"
#include "gather_spv.h"
#include "grid_spv.h"
#include "scan_masks_spv.h"
#include "scan_shared_spv.h"
#include "scan_entries_spv.h"
#include "scan_runs_spv.h"
#include "scan_spv.h"
#include "setup_clip_spv.h"
#include "setup_spv.h"

namespace bvx::vk {

using layout::BVX_FRAME_BINDINGS;
using layout::FramePush;

Status Pipelines::create(const Context& ctx) {
    struct Item {
        Pipeline* p;
        std::span<const std::uint32_t> code;
        std::uint32_t bindings, push;
        const char* name;
    };
    const Item items[] = {
        {&setup, setup_spv, BVX_FRAME_BINDINGS, sizeof(FramePush), "setup"},
        {&setupClip, setup_clip_spv, BVX_FRAME_BINDINGS, sizeof(FramePush), "setup_clip"},
        {&coarseCount, coarse_count_spv, BVX_FRAME_BINDINGS, sizeof(FramePush), "coarse_count"},
        {&coarseFill, coarse_fill_spv, BVX_FRAME_BINDINGS, sizeof(FramePush), "coarse_fill"},
        {&coarseCountBig, coarse_count_big_spv, BVX_FRAME_BINDINGS, sizeof(FramePush), "coarse_count_big"},
        {&coarseFillBig, coarse_fill_big_spv, BVX_FRAME_BINDINGS, sizeof(FramePush), "coarse_fill_big"},
        {&coarseCopy, coarse_copy_spv, BVX_FRAME_BINDINGS, sizeof(FramePush), "coarse_copy"},
        {&bricks, bricks_spv, BVX_FRAME_BINDINGS, sizeof(FramePush), "bricks"},
        {&tree, tree_spv, BVX_FRAME_BINDINGS, sizeof(FramePush), "tree"},
        {&fineCount, fine_count_spv, BVX_FRAME_BINDINGS, sizeof(FramePush), "fine_count"},
        {&fineFill, fine_fill_spv, BVX_FRAME_BINDINGS, sizeof(FramePush), "fine_fill"},
        {&scan, scan_spv, 4, sizeof(ScanPush), "scan"},
        {&scanShared, scan_shared_spv, 4, sizeof(ScanPush), "scan_shared"},  // scan's set layout
        {&scanEntries, scan_entries_spv, 4, sizeof(ScanPush), "scan_entries"},
        {&scanRuns, scan_runs_spv, 4, sizeof(ScanPush), "scan_runs"},
        {&scanMasks, scan_masks_spv, 4, sizeof(ScanPush), "scan_masks"},    // scan's set layout (scan set 4)
        {&bounds, bounds_spv, BVX_FRAME_BINDINGS, sizeof(FramePush), "bounds"},
        {&grid, grid_spv, BVX_FRAME_BINDINGS, sizeof(FramePush), "grid"},
        {&args, args_spv, BVX_FRAME_BINDINGS, sizeof(FramePush), "args"},
        {&gather, gather_spv, 4, sizeof(GatherPush), "gather"},
    };
    for (const Item& it : items) {
        auto p = createPipeline(ctx, it.code, it.bindings, it.push, it.name);
        if (!p) {
            destroy(ctx);
            return p.status();
        }
        *it.p = *p;
    }
    if (Status s = radix.create(ctx); !s) {
        destroy(ctx);
        return s;
    }
    return Status::ok();
}

void Pipelines::destroy(const Context& ctx) {
    for (Pipeline* p : {&setup, &setupClip, &coarseCount, &coarseFill, &coarseCountBig, &coarseFillBig, &coarseCopy, &bricks, &tree, &fineCount, &fineFill, &scan, &scanShared, &scanEntries, &scanRuns, &scanMasks, &bounds, &grid, &args, &gather})
        destroyPipeline(ctx, *p);
    radix.destroy(ctx);
}

}  // namespace bvx::vk
