// One set of device buffers holding a frame's brickmap, with its descriptor sets. The builder
// keeps two and alternates, so a failed build leaves the previous result untouched.
#pragma once
#include <array>
#include <cstdint>

#include "brickvox/layout.h"
#include "vulkan/context.h"
#include "vulkan/pipelines.h"

namespace bvx::vk {

struct FrameSizes {
    std::uint64_t triangles = 0, cells = 0, cellCap = 0, brickCap = 0, subCap = 0;
};

class FrameResources {
public:
    // Ensures every buffer holds `sizes` (growing with headroom where it must) and rewrites the
    // descriptor sets when a buffer changed. Fails without allocating when a buffer would exceed
    // maxStorageBufferRange.
    Status ensure(const Context& ctx, const Pipelines& pl, VkDescriptorPool pool, const FrameSizes& sizes);
    void destroy(const Context& ctx);

    std::array<Buffer, kFrameBindings> buffers{};
    Buffer partials;
    VkDescriptorSet frameSet = VK_NULL_HANDLE;
    VkDescriptorSet scanSets[3] = {};  // cellCount->cellTriBegin, cellCursor->brickScan, subCount->brickTriBegin
    FrameSizes capacity;               // what the buffers hold now
    bool setsDirty = true;             // a buffer changed since the descriptor sets were written

    // The result of the last build written here.
    GridDesc grid{};
    std::uint32_t triangles = 0, cellEntries = 0, bricks = 0, subEntries = 0;
};

// Bytes each binding needs for `s`.
VkDeviceSize bindingBytes(FrameBinding b, const FrameSizes& s);

}  // namespace bvx::vk
