// GPU subdivision: a SubdivSurface's stencil table applied to the cage points in a compute pass.
#pragma once
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "brickvox/status.h"
#include "brickvox/subdivision.h"
#include "vulkan/context.h"

namespace bvx::vk {

// Uploads the stencil table (CSR sizes/offsets/indices/weights) and the refined triangles once;
// per frame only the cage points travel. Usage inside a frame:
//   ev->setCagePoints(points);  ev->record(cmd);  ...passes that read ev->refinedPoints()...
// or standalone (tests): ev->evaluate(points, refined).
// Not thread-safe. Keeps `ctx` alive; destroy before the device is lost.
class SubdivEvaluator {
public:
    // Waits for the one-time upload. `ring`: staging copies of the cage points, one per frame that
    // may be in flight (setCagePoints writes the next one; record() copies from it).
    static Result<std::unique_ptr<SubdivEvaluator>> create(std::shared_ptr<Context> ctx, const SubdivSurface& surface,
                                                           std::uint32_t ring = 1);
    ~SubdivEvaluator();
    SubdivEvaluator(const SubdivEvaluator&) = delete;
    SubdivEvaluator& operator=(const SubdivEvaluator&) = delete;

    // Copies this frame's cage points into the next of the `ring` host-visible staging copies.
    // Preconditions: points.size() == cagePointCount() (else InvalidArgument: the topology is
    // fixed); the command buffer recorded `ring` calls ago is no longer pending on the device.
    Status setCagePoints(std::span<const glm::vec3> points);

    // Records: staging -> cage copy, the stencil dispatch, and a barrier that makes the refined
    // points visible to later compute-shader reads and transfers in submission order.
    // Precondition: setCagePoints succeeded at least once; `cmd` is recording on ctx's queue family.
    void record(VkCommandBuffer cmd) const;
    // The same in two parts, for a caller that orders them itself (and many meshes' in one step):
    // the staging -> cage copy, then (after a transfer -> compute barrier) the stencil dispatch,
    // whose writes a later barrier of the caller's makes visible.
    void recordCopy(VkCommandBuffer cmd) const;
    void recordDispatch(VkCommandBuffer cmd) const;

    // Writes the refined points to `buffer` from byte `offset` (a multiple of
    // minStorageBufferOffsetAlignment; refinedPointCount() * 12 bytes) instead of refinedPoints():
    // a caller's pool of points (DynamicScene). No recording of this evaluator may be pending when
    // the buffer or the offset changes (a call with the current ones does nothing).
    void setOutput(VkBuffer buffer, VkDeviceSize offset);

    // Standalone: setCagePoints + record + submit + wait + download (of the output).
    Status evaluate(std::span<const glm::vec3> points, std::vector<glm::vec3>& refined);

    // Device buffers: refined points (vec3, 12-byte stride, refinedPointCount()) and the
    // triangles over them (3 uint32 each, triangleCount()).
    const Buffer& refinedPoints() const { return mRefined; }
    const Buffer& triangleIndices() const { return mTriangles; }
    std::uint32_t cagePointCount() const { return mCagePoints; }
    std::uint32_t refinedPointCount() const { return mStencils; }
    std::uint32_t triangleCount() const { return mTriangleCount; }

private:
    SubdivEvaluator() = default;
    Status upload(const SubdivSurface& surface);

    std::shared_ptr<Context> mCtx;
    Pipeline mPipeline;
    VkDescriptorPool mPool = VK_NULL_HANDLE;
    VkDescriptorSet mSet = VK_NULL_HANDLE;
    Buffer mStaging;  // host-visible cage points
    Buffer mCage, mSizes, mOffsets, mIndices, mWeights, mRefined, mTriangles;
    Buffer mReadback;  // host-visible, evaluate() only
    VkBuffer mOutput = VK_NULL_HANDLE;  // setOutput's buffer (null: mRefined)
    VkDeviceSize mOutputOffset = 0;
    std::unique_ptr<Submitter> mSubmitter;
    std::uint32_t mCagePoints = 0, mStencils = 0, mTriangleCount = 0;
    std::uint32_t mGroupsX = 1, mGroupsY = 1;
    bool mHaveCage = false;
    std::uint32_t mRing = 1, mStagingSlot = 0;
};

}  // namespace bvx::vk
