// Recording one frame's passes (bounds, grid, setup, coarse, bricks, fine, sorts) into a command
// buffer: the body of the Vulkan build, shared by build() and the record path.
#pragma once
#include <cstdint>
#include <functional>
#include <span>

#include "brickvox/grid.h"
#include "brickvox/vulkan_frame.h"
#include "vulkan/frame.h"
#include "vulkan/pipelines.h"

namespace bvx::vk {

// Where the frame's InTri records come from.
struct FrameInput {
    std::uint32_t triangles = 0;
    bool upload = false;                          // host meshes already written to FrameResources::upload
    std::span<const VulkanMeshView> deviceMeshes; // gathered on the GPU
    VkBuffer external = VK_NULL_HANDLE;           // the caller's InTri buffer (DynamicScene)
    std::function<void(VkCommandBuffer)> transfers;  // copies beside the frame's own (ExternalPasses::transfers)
    std::function<void(VkCommandBuffer)> pre;        // recorded first (e.g. deformation writing `external`)
};

struct FrameRecorder {
    const Context* ctx = nullptr;
    const Pipelines* pipelines = nullptr;
    VkQueryPool queries = VK_NULL_HANDLE;  // kStamps per slot, or null
    VkPipelineStageFlags consumerStages = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;  // who may read the result next

    // Records the frame into `cmd` for slot `slot` of resources `f`. `spec` was validated.
    Status record(VkCommandBuffer cmd, FrameResources& f, std::uint32_t slot, std::uint64_t frameIndex, const FrameInput& in,
                  const GridSpec& spec) const;

};

// Number of key bits needed for keys < n.
std::uint32_t keyBitsFor(std::uint64_t n);
// The memory budget an automatic grid gets on a device: the caller's, at most twice
// maxStorageBufferRange (chosen when the fine stage's per-sub-cell counts, 256 of the 548 bytes
// estimateGridBytes counts per brick, had to fit one buffer; kept, so the grids chosen stay the same).
std::uint64_t automaticBudget(std::uint64_t budget, std::uint64_t maxStorageBufferRange);
// The most tree levels a valid grid has (the tree's flag buffers are sized for this many).
std::uint32_t maxTreeLevels();

}  // namespace bvx::vk
