// Device-side input for a Vulkan builder: GPU work (deformation, instancing) writes the frame's
// triangles into a buffer of the caller's that the build reads directly, with no copy and no
// round trip through the host.
#pragma once
#include <cstdint>
#include <functional>

#include <vulkan/vulkan.h>

#include "brickvox/builder.h"
#include "brickvox/vulkan_frame.h"

namespace bvx::vk {

// What a user of the builder records into the frame ahead of the build (DynamicScene's deformation).
struct ExternalPasses {
    // Copies, recorded after the frame's first barrier (which orders every earlier command before
    // them) and before its transfer -> compute barrier, beside the frame's own fills and copies.
    std::function<void(VkCommandBuffer)> transfers;
    // Dispatches that write the input, after the transfers; the frame's next barrier makes their
    // writes visible to the build. Barriers among them are theirs to record.
    std::function<void(VkCommandBuffer)> compute;
};

// Records `passes` (which write `triCount` InTri records — shaders/frame.glsl: p0, meshId, p1,
// primId, p2, instanceId; 48 bytes — into `input`, from offset 0) and the build reading `input`,
// into the builder's command buffer; submits and waits (build() semantics: grows and rebuilds on
// overflow). Fails for a builder that is not Backend::Vulkan.
Status buildFromBuffer(Builder& builder, std::uint32_t triCount, VkBuffer input, const ExternalPasses& passes, const GridSpec& spec);
// The same, recorded into the caller's `cmd` (the record path of vulkan_frame.h).
Result<VulkanRecordedFrame> recordFromBuffer(Builder& builder, VkCommandBuffer cmd, std::uint32_t triCount, VkBuffer input,
                                             const ExternalPasses& passes, const GridSpec& spec);

// Tests: waits for the device and reads back every frame buffer's guard band (the kGuardBytes
// past its capacity, which no pass may write); returns the names of those written, "" if none.
Result<std::string> guardViolations(Builder& builder);

// The ring length of a Vulkan builder (1 for others).
std::uint32_t framesInFlight(const Builder& builder);

// Runs `record` on the builder's queue and waits (uploads and one-off passes of its users).
Status runOnBuilderQueue(Builder& builder, const std::function<void(VkCommandBuffer)>& record);

}  // namespace bvx::vk
