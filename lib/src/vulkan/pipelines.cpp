#include "vulkan/pipelines.h"

#include <cstdint>

#include "bounds_spv.h"
#include "bricks_spv.h"
#include "coarse_count_spv.h"
#include "coarse_fill_spv.h"
#include "fine_count_spv.h"
#include "fine_fill_spv.h"
#include "scan_spv.h"
#include "setup_spv.h"
#include "sort_spv.h"

namespace bvx::vk {

Status Pipelines::create(const Context& ctx) {
    struct Item {
        Pipeline* p;
        std::span<const std::uint32_t> code;
        std::uint32_t bindings, push;
        const char* name;
    };
    const Item items[] = {
        {&setup, setup_spv, kFrameBindings, sizeof(FramePush), "setup"},
        {&coarseCount, coarse_count_spv, kFrameBindings, sizeof(FramePush), "coarse_count"},
        {&coarseFill, coarse_fill_spv, kFrameBindings, sizeof(FramePush), "coarse_fill"},
        {&bricks, bricks_spv, kFrameBindings, sizeof(FramePush), "bricks"},
        {&fineCount, fine_count_spv, kFrameBindings, sizeof(FramePush), "fine_count"},
        {&fineFill, fine_fill_spv, kFrameBindings, sizeof(FramePush), "fine_fill"},
        {&sort, sort_spv, kFrameBindings, sizeof(FramePush), "sort"},
        {&scan, scan_spv, 4, sizeof(ScanPush), "scan"},
        {&bounds, bounds_spv, kFrameBindings, sizeof(FramePush), "bounds"},
    };
    for (const Item& it : items) {
        auto p = createPipeline(ctx, it.code, it.bindings, it.push, it.name);
        if (!p) {
            destroy(ctx);
            return p.status();
        }
        *it.p = *p;
    }
    return Status::ok();
}

void Pipelines::destroy(const Context& ctx) {
    for (Pipeline* p : {&setup, &coarseCount, &coarseFill, &bricks, &fineCount, &fineFill, &sort, &scan, &bounds}) destroyPipeline(ctx, *p);
}

}  // namespace bvx::vk
