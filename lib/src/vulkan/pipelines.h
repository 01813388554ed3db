// The frame's compute pipelines, created once per builder from the embedded SPIR-V. Bindings,
// FrameInfo and push constants are declared once, in shaders/brickvox_frame.h.
#pragma once
#include <cstdint>

#include "brickvox/layout.h"
#include "brickvox_frame.h"
#include "vulkan/context.h"
#include "vulkan/radix_sort.h"

namespace bvx::vk {

using layout::GatherJob;
using layout::GatherPush;
using layout::ScanPush;
inline constexpr std::uint32_t kNoSlot = 0xFFFFFFFFu;

struct Pipelines {
    Pipeline setup, setupClip, coarseCount, coarseFill, coarseCountBig, coarseFillBig, coarseCopy, bricks, tree, fineCount, fineFill, scan, scanShared, scanEntries, scanRuns, scanMasks, bounds,
        grid, args, gather;
    RadixSortPipelines radix;
    Status create(const Context& ctx);
    void destroy(const Context& ctx);
};

}  // namespace bvx::vk
