// SubdivEvaluator: stencil table and triangles uploaded once, the cage points per frame.
#include "subdiv/subdiv_vulkan.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>

// glslangValidator output; it does not include <cstdint> itself.
#include "subdiv_spv.h"

namespace bvx::vk {

namespace {

// A Vulkan info struct with sType set, the rest zero.
template <typename T>
T vkStruct(VkStructureType type) {
    T v{};
    v.sType = type;
    return v;
}

enum Binding : std::uint32_t { kCage, kSizes, kOffsets, kIndices, kWeights, kRefined, kBindings };
struct Push {
    std::uint32_t stencilCount;
};
constexpr std::uint32_t kGroupSize = 64;  // shaders/subdiv.comp local_size_x

Status deviceError(std::string msg) { return Status(ErrorCode::DeviceError, "subdivision (Vulkan): " + std::move(msg)); }


}  // namespace

Result<std::unique_ptr<SubdivEvaluator>> SubdivEvaluator::create(std::shared_ptr<Context> ctx, const SubdivSurface& surface,
                                                                 std::uint32_t ring) {
    if (!ctx) return Status(ErrorCode::InvalidArgument, "subdivision (Vulkan): no context");
    if (surface.refinedPointCount() == 0 || surface.refinedPointCount() > 0xffffffffu ||
        surface.stencilIndices().size() > 0xffffffffu)
        return Status(ErrorCode::InvalidArgument, "subdivision (Vulkan): surface is empty or too large");
    std::unique_ptr<SubdivEvaluator> ev(new SubdivEvaluator());
    ev->mCtx = std::move(ctx);
    ev->mCagePoints = std::uint32_t(surface.cagePointCount());
    ev->mStencils = std::uint32_t(surface.refinedPointCount());
    ev->mTriangleCount = std::uint32_t(surface.triangleCount());
    ev->mRing = std::max<std::uint32_t>(1, ring);

    const VkPhysicalDeviceLimits& lim = ev->mCtx->limits();
    const std::uint32_t groups = (ev->mStencils + kGroupSize - 1) / kGroupSize;
    ev->mGroupsX = std::min(groups, lim.maxComputeWorkGroupCount[0]);
    ev->mGroupsY = (groups + ev->mGroupsX - 1) / ev->mGroupsX;
    if (ev->mGroupsY > lim.maxComputeWorkGroupCount[1])
        return Status(ErrorCode::OutOfMemory, "subdivision (Vulkan): " + std::to_string(ev->mStencils) +
                                                  " refined points exceed the device's dispatch limits");

    auto pipeline = createPipeline(*ev->mCtx, subdiv_spv, kBindings, sizeof(Push), "subdiv");
    if (!pipeline) return pipeline.status();
    ev->mPipeline = pipeline.value();
    if (Status s = ev->upload(surface); !s) return s;

    // One descriptor set: the bindings never change after the upload.
    VkDevice dev = ev->mCtx->device();
    VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kBindings};
    auto pci = vkStruct<VkDescriptorPoolCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO);
    pci.maxSets = 1;
    pci.poolSizeCount = 1;
    pci.pPoolSizes = &size;
    if (VkResult r = vkCreateDescriptorPool(dev, &pci, nullptr, &ev->mPool); r != VK_SUCCESS) {
        ev->mPool = VK_NULL_HANDLE;
        return vkStatus(r, "subdivision (Vulkan): vkCreateDescriptorPool");
    }
    auto ai = vkStruct<VkDescriptorSetAllocateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO);
    ai.descriptorPool = ev->mPool;
    ai.descriptorSetCount = 1;
    ai.pSetLayouts = &ev->mPipeline.setLayout;
    if (VkResult r = vkAllocateDescriptorSets(dev, &ai, &ev->mSet); r != VK_SUCCESS)
        return vkStatus(r, "subdivision (Vulkan): vkAllocateDescriptorSets");
    const Buffer* bufs[kBindings] = {&ev->mCage, &ev->mSizes, &ev->mOffsets, &ev->mIndices, &ev->mWeights, &ev->mRefined};
    VkDescriptorBufferInfo infos[kBindings];
    VkWriteDescriptorSet writes[kBindings];
    for (std::uint32_t b = 0; b < kBindings; ++b) {
        infos[b] = VkDescriptorBufferInfo{bufs[b]->buffer, 0, VK_WHOLE_SIZE};
        writes[b] = vkStruct<VkWriteDescriptorSet>(VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET);
        writes[b].dstSet = ev->mSet;
        writes[b].dstBinding = b;
        writes[b].descriptorCount = 1;
        writes[b].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        writes[b].pBufferInfo = &infos[b];
    }
    vkUpdateDescriptorSets(dev, kBindings, writes, 0, nullptr);
    return ev;
}

Status SubdivEvaluator::upload(const SubdivSurface& surface) {
    const Context& ctx = *mCtx;
    const VkDeviceSize maxRange = ctx.limits().maxStorageBufferRange;
    struct Part {
        Buffer* dst;
        const void* data;
        VkDeviceSize bytes;
        const char* name;
        VkBufferUsageFlags usage;
    };
    const Part parts[] = {
        {&mSizes, surface.stencilSizes().data(), surface.stencilSizes().size_bytes(), "stencil sizes", 0},
        {&mOffsets, surface.stencilOffsets().data(), surface.stencilOffsets().size_bytes(), "stencil offsets", 0},
        {&mIndices, surface.stencilIndices().data(), surface.stencilIndices().size_bytes(), "stencil indices", 0},
        {&mWeights, surface.stencilWeights().data(), surface.stencilWeights().size_bytes(), "stencil weights", 0},
        {&mTriangles, surface.triangles().data(), surface.triangles().size_bytes(), "triangle indices", VK_BUFFER_USAGE_INDEX_BUFFER_BIT},  // an engine may draw them
    };
    const VkDeviceSize cageBytes = VkDeviceSize(mCagePoints) * sizeof(glm::vec3);
    const VkDeviceSize refinedBytes = VkDeviceSize(mStencils) * sizeof(glm::vec3);
    VkDeviceSize stagingBytes = 0;
    for (const Part& p : parts) {
        if (p.bytes > maxRange)
            return Status(ErrorCode::OutOfMemory, std::string("subdivision (Vulkan): ") + p.name + " need " +
                                                      std::to_string(p.bytes) + " bytes, over maxStorageBufferRange " +
                                                      std::to_string(maxRange));
        stagingBytes += p.bytes;
    }
    if (refinedBytes > maxRange)
        return Status(ErrorCode::OutOfMemory, "subdivision (Vulkan): refined points need " + std::to_string(refinedBytes) +
                                                  " bytes, over maxStorageBufferRange " + std::to_string(maxRange));

    for (const Part& p : parts) {
        auto b = createBuffer(ctx, p.bytes, MemoryKind::Device, p.usage);
        if (!b) return b.status();
        *p.dst = b.value();
    }
    auto cage = createBuffer(ctx, cageBytes, MemoryKind::Device);
    if (!cage) return cage.status();
    mCage = cage.value();
    auto staging = createBuffer(ctx, cageBytes * mRing, MemoryKind::HostVisible);
    if (!staging) return staging.status();
    mStaging = staging.value();
    // Storage for the builder's passes; vertex use for an engine drawing the surface.
    auto refined = createBuffer(ctx, refinedBytes, MemoryKind::Device, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    if (!refined) return refined.status();
    mRefined = refined.value();

    auto sub = Submitter::create(mCtx);
    if (!sub) return sub.status();
    mSubmitter = std::move(sub.value());
    auto upStaging = createBuffer(ctx, stagingBytes, MemoryKind::HostVisible);
    if (!upStaging) return upStaging.status();
    Buffer up = upStaging.value();
    VkCommandBuffer cmd = mSubmitter->begin();
    if (cmd == VK_NULL_HANDLE) {
        destroyBuffer(ctx, up);
        return deviceError("cannot begin the upload command buffer");
    }
    VkDeviceSize offset = 0;
    for (const Part& p : parts) {
        if (p.bytes == 0) continue;
        std::memcpy(static_cast<char*>(up.mapped) + offset, p.data, p.bytes);
        VkBufferCopy region{offset, 0, p.bytes};
        vkCmdCopyBuffer(cmd, up.buffer, p.dst->buffer, 1, &region);
        offset += p.bytes;
    }
    // Later submissions on this queue (ours and the builder's) read the uploaded tables.
    memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT,
                  VK_ACCESS_MEMORY_READ_BIT);
    Status s = mSubmitter->submitAndWait();
    destroyBuffer(ctx, up);
    return s;
}

SubdivEvaluator::~SubdivEvaluator() {
    if (!mCtx) return;
    mSubmitter.reset();  // waits for a pending submission
    const Context& ctx = *mCtx;
    if (mPool != VK_NULL_HANDLE) vkDestroyDescriptorPool(ctx.device(), mPool, nullptr);  // frees mSet
    destroyPipeline(ctx, mPipeline);
    for (Buffer* b : {&mStaging, &mCage, &mSizes, &mOffsets, &mIndices, &mWeights, &mRefined, &mTriangles, &mReadback})
        destroyBuffer(ctx, *b);
}

Status SubdivEvaluator::setCagePoints(std::span<const glm::vec3> points) {
    if (points.size() != mCagePoints)
        return Status(ErrorCode::InvalidArgument, "subdivision (Vulkan): " + std::to_string(points.size()) +
                                                      " cage points given, the surface was created with " +
                                                      std::to_string(mCagePoints) + " (the cage topology is fixed)");
    // A ring of staging copies: the copy of a frame still in flight reads another one.
    mStagingSlot = (mStagingSlot + 1) % mRing;
    std::memcpy(static_cast<char*>(mStaging.mapped) + std::size_t(mStagingSlot) * points.size_bytes(), points.data(), points.size_bytes());
    mHaveCage = true;
    return Status::ok();
}

void SubdivEvaluator::record(VkCommandBuffer cmd) const {
    // WAR: earlier reads of the cage and refined buffers (previous frame) finish first; the
    // transfer -> compute barrier below extends this execution dependency to the dispatch.
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                         VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0, nullptr, 0, nullptr);
    recordCopy(cmd);
    memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                  VK_ACCESS_SHADER_READ_BIT);
    recordDispatch(cmd);
    memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                  VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                  VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT);
}

void SubdivEvaluator::setOutput(VkBuffer buffer, VkDeviceSize offset) {
    if (buffer == mOutput && offset == mOutputOffset) return;  // unchanged: the set may be in use
    mOutput = buffer;
    mOutputOffset = offset;
    VkDescriptorBufferInfo info{buffer, offset, std::max<VkDeviceSize>(12, VkDeviceSize(mStencils) * 12)};
    auto w = vkStruct<VkWriteDescriptorSet>(VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET);
    w.dstSet = mSet;
    w.dstBinding = kRefined;
    w.descriptorCount = 1;
    w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    w.pBufferInfo = &info;
    vkUpdateDescriptorSets(mCtx->device(), 1, &w, 0, nullptr);
}

void SubdivEvaluator::recordCopy(VkCommandBuffer cmd) const {
    const VkDeviceSize bytes = VkDeviceSize(mCagePoints) * sizeof(glm::vec3);
    VkBufferCopy region{bytes * mStagingSlot, 0, bytes};
    vkCmdCopyBuffer(cmd, mStaging.buffer, mCage.buffer, 1, &region);
}

void SubdivEvaluator::recordDispatch(VkCommandBuffer cmd) const {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, mPipeline.pipeline);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, mPipeline.layout, 0, 1, &mSet, 0, nullptr);
    const Push push{mStencils};
    vkCmdPushConstants(cmd, mPipeline.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
    vkCmdDispatch(cmd, mGroupsX, mGroupsY, 1);
}

Status SubdivEvaluator::evaluate(std::span<const glm::vec3> points, std::vector<glm::vec3>& refined) {
    if (Status s = setCagePoints(points); !s) return s;
    const VkDeviceSize bytes = VkDeviceSize(mStencils) * sizeof(glm::vec3);
    if (mReadback.buffer == VK_NULL_HANDLE) {
        auto rb = createBuffer(*mCtx, bytes, MemoryKind::HostVisible);
        if (!rb) return rb.status();
        mReadback = rb.value();
    }
    VkCommandBuffer cmd = mSubmitter->begin();
    if (cmd == VK_NULL_HANDLE) return deviceError("cannot begin a command buffer");
    record(cmd);
    VkBufferCopy region{mOutput ? mOutputOffset : 0, 0, bytes};
    vkCmdCopyBuffer(cmd, mOutput ? mOutput : mRefined.buffer, mReadback.buffer, 1, &region);
    memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                  VK_ACCESS_HOST_READ_BIT);
    if (Status s = mSubmitter->submitAndWait(); !s) return s;
    refined.resize(mStencils);
    std::memcpy(refined.data(), mReadback.mapped, bytes);
    return Status::ok();
}

}  // namespace bvx::vk
