// The GPU frame for engines: the Vulkan build recorded into the engine's own command buffer.
//
// recordBuild() records the whole frame — input (device mesh views or host meshes), bounds and
// grid, setup, coarse, bricks, fine and the list sort — into a VkCommandBuffer the engine owns and
// submits. brickvox neither submits nor waits on this path, allocates nothing and maps nothing in
// steady state (buffers grow only after a frame overflowed), and reads back only statistics that
// are a ring's length old.
//
// What the engine must do:
// - Queue: submit `cmd` on a queue of the builder's queue family (VulkanDeviceDesc::queueFamily,
//   or the one brickvox chose: builderQueueFamily()). Submit recorded frames in the order they
//   were recorded, on one queue (or order them with semaphores).
// - Frames in flight: at most BuilderDesc::framesInFlight (N) recorded frames may be pending on
//   the GPU. Before recording frame k + N, the engine must have waited for the submission holding
//   frame k (its own fence of that frame): brickvox reuses frame k's buffers and reads its
//   statistics then. The result of frame k stays valid until frame k + N is recorded. build() and
//   result() submit and wait on brickvox's own queue: call them only when the recorded frames
//   have completed (they reuse the ring's slots).
// - Before reading the result in the same queue: the recorded commands end with a global memory
//   barrier from compute-shader writes to compute shader reads (and vertex/fragment shader reads
//   where the queue family has graphics), indirect command reads and transfers, so commands recorded after recordBuild() into the same command buffer
//   (or submitted after it on the same queue) may read every result buffer with no further
//   barrier. Another queue family needs a queue family ownership transfer (buffers are EXCLUSIVE).
// - Before recordBuild(): no barrier is needed for the builder's own buffers. Device meshes (and a
//   DynamicScene's deformation) are read by compute shaders: writes the engine made to them
//   earlier in the same queue must be made visible to VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT /
//   VK_ACCESS_SHADER_READ_BIT by the engine (the recorded commands start with a barrier covering
//   compute and transfer writes only).
#pragma once
#include <cstdint>
#include <span>

#include <vulkan/vulkan.h>

#include "brickvox/builder.h"
#include "brickvox/grid.h"
#include "brickvox/mesh.h"
#include "brickvox/status.h"
#include "brickvox/vulkan.h"
#include "brickvox_frame.h"

namespace bvx {

// A triangle mesh whose vertices (and indices) already live in the engine's device buffers, e.g.
// the output of its own skinning pass. Preconditions: the buffers were created on the builder's
// device with VK_BUFFER_USAGE_STORAGE_BUFFER_BIT; vertexOffset, vertexStride and indexOffset are
// multiples of 4; each vertex is 3 floats (x, y, z) at vertexOffset + i * vertexStride; with an
// index buffer, triangle t uses indices 3t..3t+2 (uint16 or uint32, VkIndexType), without one
// vertices 3t..3t+2. An index >= vertexCount makes its triangle a rejected (NaN) triangle.
struct VulkanMeshView {
    VkBuffer vertexBuffer = VK_NULL_HANDLE;
    VkDeviceSize vertexOffset = 0;
    std::uint32_t vertexStride = 12;
    std::uint32_t vertexCount = 0;
    VkBuffer indexBuffer = VK_NULL_HANDLE;  // none: non-indexed
    VkDeviceSize indexOffset = 0;
    VkIndexType indexType = VK_INDEX_TYPE_UINT32;
    std::uint32_t triangleCount = 0;
    std::uint32_t meshId = 0;      // copied into TriRecord::meshId
    std::uint32_t instanceId = 0;  // copied into TriRecord::instanceId
};

// What recordBuild() recorded.
struct VulkanRecordedFrame {
    std::uint64_t frameIndex = 0;  // the builder's frame counter (stats().frameIndex refers to it)
    std::uint32_t slot = 0;        // ring slot, 0..framesInFlight-1
    // layout::FrameInfo of this frame (brickvox_frame.h): grid, counts, status bits and indirect
    // dispatch arguments, written on the GPU. Bind it as a storage buffer; its dispatch args are
    // usable with vkCmdDispatchIndirect (the buffer has INDIRECT_BUFFER usage).
    VulkanBufferRange frameInfo;
};

// Thread safety: recordBuild() is a build of `builder` (one thread at a time per builder) and a
// write to `cmd` (externally synchronized, as Vulkan requires of command buffers).
// Records a build of `meshes` (device buffers) into `cmd`. The builder must be Backend::Vulkan.
// `cmd` must be in the recording state, outside a render pass. After it, builder.vulkanBuffers()
// names this frame's buffers at their capacity (the exact counts are in frameInfo), and
// builder.stats() holds the statistics of frame frameIndex - framesInFlight (or older), with
// `complete` false if that frame overflowed. Errors (bad arguments, failed growth) record nothing.
Result<VulkanRecordedFrame> recordBuild(Builder& builder, VkCommandBuffer cmd, std::span<const VulkanMeshView> meshes,
                                        const GridSpec& spec);
// The same for host meshes: their triangles are copied into a host-visible staging buffer of the
// ring slot (persistently mapped) and uploaded by a copy recorded into `cmd`.
Result<VulkanRecordedFrame> recordBuild(Builder& builder, VkCommandBuffer cmd, std::span<const MeshView> meshes,
                                        const GridSpec& spec);

// The queue family a Vulkan builder's commands must be submitted to; UINT32_MAX for other builders.
std::uint32_t builderQueueFamily(const Builder& builder);
// The VkDevice of a Vulkan builder (for the engine's own command pools when brickvox made the
// device); VK_NULL_HANDLE for other builders. builderQueue() is the queue brickvox's build() uses.
VkDevice builderDevice(const Builder& builder);
VkQueue builderQueue(const Builder& builder);

}  // namespace bvx
