// GPU linear blend skinning (shaders/skin.comp): static vertex data uploaded once, joint matrices
// per frame, the dispatch recorded into the caller's command buffer so later passes (the
// builder's setup) can consume the positions on the GPU.
#pragma once
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "brickvox/status.h"
#include "brickvox/vulkan.h"
#include "vulkan/context.h"

namespace bvx::vk {

// One mesh (bind positions + four influences per vertex), skinned for up to `maxInstances`
// instances per dispatch, each with its own `jointCount` joint matrices. Output: instance i,
// vertex v at vec3 element i * vertexCount + v (12 bytes each, packed) of output().
// Not thread-safe; the Context must outlive it.
class Skinner {
public:
    // Uploads the static data (blocking). `joints` and `weights` both empty: rigid, every vertex
    // uses its instance's matrix 0 (as skinCpu). InvalidArgument: sizes differ, jointCount or
    // maxInstances is 0, a joint index >= jointCount, or more vertices / instances than one
    // dispatch or one storage buffer holds. OutOfMemory / DeviceError from Vulkan.
    static Result<std::unique_ptr<Skinner>> create(std::shared_ptr<Context> ctx, std::span<const glm::vec3> bind,
                                                   std::span<const glm::uvec4> joints,
                                                   std::span<const glm::vec4> weights, std::uint32_t jointCount,
                                                   std::uint32_t maxInstances = 1);
    ~Skinner();
    Skinner(const Skinner&) = delete;
    Skinner& operator=(const Skinner&) = delete;

    // Stages the joint matrices of n instances (n * jointCount matrices, instance-major); the next
    // record() skins n instances. InvalidArgument unless 1 <= n <= maxInstances.
    // Precondition: no submitted work recorded by record() is still pending (it reads the staging).
    Status setJointMatrices(std::span<const glm::mat4> matrices);

    // Records: staging -> device copy of the joint matrices, the dispatch, and a barrier that makes
    // the positions visible to later compute-shader reads and transfers. Preconditions: `cmd` is
    // recording, on the Context's queue family; setJointMatrices succeeded since creation.
    void record(VkCommandBuffer cmd) const;

    // Sends the positions to [offset, offset + size) of a caller's buffer (STORAGE_BUFFER usage;
    // offset aligned to minStorageBufferOffsetAlignment; size >= maxInstances * vertexCount * 12)
    // instead of the skinner's own. Precondition: no pending work of this skinner.
    Status setOutput(const VulkanBufferRange& range);
    VulkanBufferRange output() const;

    // Standalone: stage, record, submit, wait, download (vertex-major per instance, as output()).
    Result<std::vector<glm::vec3>> run(std::span<const glm::mat4> matrices);

    std::uint32_t vertexCount() const { return mVertices; }
    std::uint32_t jointCount() const { return mJoints; }
    std::uint32_t maxInstances() const { return mMaxInstances; }
    std::uint32_t instances() const { return mInstances; }  // of the last setJointMatrices

private:
    Skinner() = default;
    Status init(std::span<const glm::vec3> bind, std::span<const glm::uvec4> joints,
                std::span<const glm::vec4> weights);
    void writeDescriptors();

    std::shared_ptr<Context> mCtx;
    std::uint32_t mVertices = 0, mJoints = 0, mMaxInstances = 0, mInstances = 0;
    bool mRigid = false;
    Pipeline mPipeline;
    VkDescriptorPool mPool = VK_NULL_HANDLE;
    VkDescriptorSet mSet = VK_NULL_HANDLE;
    Buffer mBind, mJointIdx, mWeights, mMatrices, mStaging, mOwnOutput, mReadback;
    VulkanBufferRange mOutput;
    std::unique_ptr<Submitter> mSubmitter;  // run() and the initial upload
};

}  // namespace bvx::vk
