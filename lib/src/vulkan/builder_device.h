// Device-side input for a Vulkan builder: GPU work (deformation, instancing) writes the frame's
// triangles straight into the builder's input buffer, with no round trip through the host.
#pragma once
#include <cstdint>
#include <functional>

#include <vulkan/vulkan.h>

#include "brickvox/builder.h"

namespace bvx::vk {

// Records commands into `cmd` that write the frame's InTri records (shaders/frame.glsl: p0,
// meshId, p1, primId, p2, instanceId; 48 bytes) into `inTris`, starting at offset 0.
using RecordInput = std::function<void(VkCommandBuffer cmd, VkBuffer inTris)>;

// Builds a frame of `triCount` triangles produced by `record` on the builder's device and queue.
// Fails for a builder that is not Backend::Vulkan. A fitted grid costs one extra submit (the
// bounds are read back to fit it); a fixed grid builds in one submission.
Status buildFromDevice(Builder& builder, std::uint32_t triCount, const RecordInput& record, const GridSpec& spec);

// Runs `record` on the builder's queue and waits (uploads and one-off passes of its users).
Status runOnBuilderQueue(Builder& builder, const std::function<void(VkCommandBuffer)>& record);

}  // namespace bvx::vk
