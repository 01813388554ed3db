// The frame's compute pipelines, created once per builder from the embedded SPIR-V.
#pragma once
#include <cstdint>

#include "brickvox/layout.h"
#include "vulkan/context.h"

namespace bvx::vk {

// Bindings of the frame descriptor set (shaders/frame.glsl).
enum FrameBinding : std::uint32_t {
    kInTris, kSnapped, kTriangles, kCounters, kBigList, kCellCount, kCellTriBegin, kCellCursor, kCellTris,
    kEntryCell, kBrickScan, kCellBrick, kBrickCell, kBrickMask, kEntryMask, kSubCount, kBrickTriBegin,
    kBrickTris, kCellTrisUnsorted, kBrickTrisUnsorted, kEntrySub, kFrameBindings
};

// counters[] slots (shaders/frame.glsl CNT_*).
enum Counter : std::uint32_t { kCntBigGroups = 0, kCntClipped = 3, kCntOutside = 4, kCntCellEntries = 5, kCntBricks = 6, kCntSubEntries = 7, kCntSubCells = 8, kCntFineGroups = 9, kCntSortGroups = 12, kCntRejected = 15, kCntBounds = 16, kCounterSlots = 32 };

// Push constants of the frame shaders (shaders/frame.glsl `Frame`, scalar layout).
struct FramePush {
    float origin[3];
    float cellSize;
    std::uint32_t dims[3];
    float scale;
    std::uint32_t triCount, mode, cellCap, brickCap, subCap, cells;
};
static_assert(sizeof(FramePush) == 56);

struct ScanPush {
    std::uint32_t n, mode, countSlot, countScale, totalSlot;
};
inline constexpr std::uint32_t kNoSlot = 0xFFFFFFFFu;

struct Pipelines {
    Pipeline setup, coarseCount, coarseFill, bricks, fineCount, fineFill, sort, scan, bounds;
    Status create(const Context& ctx);
    void destroy(const Context& ctx);
};

}  // namespace bvx::vk
