// One slot of the Vulkan builder's ring: the device buffers of a frame's brickmap, its FrameInfo
// and readback, its descriptor sets and sorters. The builder keeps framesInFlight of them, so a
// frame may be read (by the engine) while the next ones are built.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "brickvox/layout.h"
#include "brickvox_frame.h"
#include "vulkan/context.h"
#include "vulkan/pipelines.h"
#include "vulkan/radix_sort.h"

namespace bvx::vk {

// Capacities of a slot's buffers.
struct FrameSizes {
    std::uint64_t triangles = 0;  // input triangles
    std::uint64_t cells = 0;      // cell keys the coarse sort orders (bvxKeySpace of the grid; keys of two
                                  // words past 2^32 - 64: bvxKeyBits)
    std::uint64_t cellCap = 0;    // coarse list entries
    std::uint64_t brickCap = 0;   // bricks
    std::uint64_t subCap = 0;     // sub-cell list entries
    std::uint64_t clipCap = 0;    // clipped triangles (their pieces)
    std::uint64_t nodeCap = 0;    // tree nodes
};

// Timestamps of a frame: start, then after grid, setup, coarse count / scans / fill / sort, bricks,
// fine count (with the tree's flags) / scans (with the tree's) / fill (with the tree's nodes) (kPassNames).
inline constexpr std::uint32_t kStamps = 11;
inline constexpr const char* kPassNames[kStamps - 1] = {"grid", "setup", "coarse.count", "coarse.scan", "coarse.fill", "coarse.sort",
                                                       "bricks", "fine.count", "fine.scan", "fine.fill"};
// Every frame buffer has this many bytes past its capacity, filled with kGuardWord when the buffer
// is made: a guard band that no pass may touch (checked by the tests after overflowing frames).
inline constexpr VkDeviceSize kGuardBytes = 64;
// The smallest range VulkanBrickmapBuffers hands out (a count of 0 still binds): every frame buffer
// has at least these bytes before its guard band.
inline constexpr VkDeviceSize kMinRangeBytes = 16;
inline constexpr std::uint32_t kGuardWord = 0xB0B0B0B0u;  // start, after setup, coarse, bricks, fine
inline constexpr std::uint32_t kScanSets = 5;
// The tree binding (BVX_B_TREE) holds topNodes (BVX_TOP_MAX TreeNodes), then the lower levels'.
inline constexpr VkDeviceSize kTopBytes = VkDeviceSize(layout::BVX_TOP_MAX) * sizeof(layout::TreeNode);  // kScanIo in frame.cpp; the last runs scanMasks
// The FrameInfo buffer: FrameInfo, then the automatic grid's two edge histograms (brickvox_frame.h).
inline constexpr VkDeviceSize kInfoBytes = sizeof(layout::FrameInfo) + 2 * VkDeviceSize(layout::BVX_EDGE_BINS) * 4;

class FrameResources {
public:
    // Ensures every buffer holds `sizes` (growing only) and rewrites the descriptor sets and
    // sorter bindings when a buffer changed. Fails without allocating when a buffer would exceed
    // maxStorageBufferRange. No allocation when the buffers already hold `sizes`.
    Status ensure(const Context& ctx, const Pipelines& pl, VkDescriptorPool pool, const FrameSizes& sizes);
    // Binds `input` (InTri records) to the input binding: the slot's own upload target when null.
    void bindInput(const Context& ctx, VkBuffer input);
    // At least `count` gather descriptor sets (device mesh views), each (inTris, vertices, indices,
    // jobs), and room for `count` GatherJobs.
    Status ensureGatherSets(const Context& ctx, const Pipelines& pl, std::size_t count);
    void destroy(const Context& ctx);

    std::array<Buffer, layout::BVX_FRAME_BINDINGS> buffers{};
    Buffer partials;   // the scans' done words (BVX_DONE_WORDS), then kScanSets regions of partialsStride chunk totals
    std::uint64_t partialsStride = 0;
    Buffer readback;   // host-visible copy of FrameInfo, written at the end of the frame
    Buffer upload;     // host-visible InTri staging for host meshes
    VkDescriptorSet frameSet = VK_NULL_HANDLE;
    VkDescriptorSet scanSets[kScanSets] = {};
    RadixSorter coarseSort;
    FrameSizes capacity;  // what the buffers hold now
    VkBuffer boundInput = VK_NULL_HANDLE;
    bool guardsPending = false;  // guard bands to fill at the next recorded frame
    bool descriptorsStale = true;  // the sets do not hold the current buffers yet
    VkDescriptorPool gatherPool = VK_NULL_HANDLE;
    std::vector<VkDescriptorSet> gatherSets;  // one per group of views sharing their buffers
    Buffer gatherJobs;                        // host-visible GatherJobs, one per view (gatherSets.size() of room)

    // Ring bookkeeping.
    bool pending = false;          // recorded; its readback not harvested yet
    std::uint64_t frameIndex = 0;  // builder frame recorded into this slot
    std::uint32_t triangles = 0;   // input triangles of that frame
    std::uint32_t gridMode = 0;    // its BVX_GRID_* mode
    std::uint64_t memoryBudget = 0;  // its automatic grid's budget (BVX_GRID_AUTO)
    bool hostCounts = false;       // the counts below are known (harvested)
    layout::FrameInfo info{};      // harvested FrameInfo
};

// uints per cell key in the key buffers (FrameInfo::keyWords).
inline std::uint32_t keyWords(const FrameSizes& s) { return layout::bvxKeyBits(s.cells) > 32 ? 2 : 1; }
// Bytes each binding needs for `s`.
VkDeviceSize bindingBytes(std::uint32_t binding, const FrameSizes& s);
const char* bindingName(std::uint32_t binding);

}  // namespace bvx::vk
