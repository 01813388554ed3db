// bvx::vk::Skinner: buffers, descriptors and the recorded skinning dispatch.
#include "anim/skin_vulkan.h"

#include <cstring>
#include <string>
#include <utility>

// glslangValidator output; it does not include <cstdint> itself.
#include <cstdint>
#include "skin_spv.h"

namespace bvx::vk {
namespace {

template <typename T>
T vkStruct(VkStructureType type) {
    T v{};
    v.sType = type;
    return v;
}

// The host arrays are uploaded as they are: packed like the shader's buffers.
static_assert(sizeof(glm::vec3) == 12 && sizeof(glm::uvec4) == 16 && sizeof(glm::vec4) == 16 && sizeof(glm::mat4) == 64);

struct SkinPush {
    std::uint32_t vertexCount, jointCount, rigid;
};
constexpr std::uint32_t kGroup = 64;  // skin.comp local_size_x
constexpr std::uint32_t kBindings = 5;

Status invalid(const std::string& s) { return Status(ErrorCode::InvalidArgument, "Skinner: " + s); }


}  // namespace

Result<std::unique_ptr<Skinner>> Skinner::create(std::shared_ptr<Context> ctx, std::span<const glm::vec3> bind,
                                                 std::span<const glm::uvec4> joints, std::span<const glm::vec4> weights,
                                                 std::uint32_t jointCount, std::uint32_t maxInstances) {
    if (!ctx) return invalid("no Vulkan context");
    const bool rigid = joints.empty() && weights.empty();
    if (!rigid && (joints.size() != bind.size() || weights.size() != bind.size()))
        return invalid(std::to_string(bind.size()) + " positions but " + std::to_string(joints.size()) + " joints and " +
                       std::to_string(weights.size()) + " weights");
    if (jointCount == 0 || maxInstances == 0) return invalid("jointCount and maxInstances must be at least 1");
    for (std::size_t v = 0; v < joints.size(); ++v)
        for (int i = 0; i < 4; ++i)
            if (joints[v][i] >= jointCount)
                return invalid("vertex " + std::to_string(v) + ": joint index " + std::to_string(joints[v][i]) +
                               " >= jointCount " + std::to_string(jointCount));
    const VkPhysicalDeviceLimits& lim = ctx->limits();
    const std::uint64_t groups = (std::uint64_t(bind.size()) + kGroup - 1) / kGroup;
    const std::uint64_t range = lim.maxStorageBufferRange;
    if (groups > lim.maxComputeWorkGroupCount[0] || maxInstances > lim.maxComputeWorkGroupCount[1] ||
        std::uint64_t(bind.size()) * 16 > range || std::uint64_t(maxInstances) * bind.size() * 12 > range ||
        std::uint64_t(maxInstances) * jointCount * 64 > range)
        return invalid(std::to_string(bind.size()) + " vertices x " + std::to_string(maxInstances) + " instances, " +
                       std::to_string(jointCount) + " joints exceed one dispatch or storage buffer of the device");
    std::unique_ptr<Skinner> s(new Skinner());
    s->mCtx = std::move(ctx);
    s->mVertices = std::uint32_t(bind.size());
    s->mJoints = jointCount;
    s->mMaxInstances = maxInstances;
    s->mRigid = rigid;
    if (Status st = s->init(bind, joints, weights); !st) return st;
    return s;
}

Status Skinner::init(std::span<const glm::vec3> bind, std::span<const glm::uvec4> joints,
                     std::span<const glm::vec4> weights) {
    const Context& c = *mCtx;
    auto pipe = createPipeline(c, std::span<const std::uint32_t>(skin_spv, sizeof(skin_spv) / 4), kBindings,
                               sizeof(SkinPush), "skin");
    if (!pipe) return pipe.status();
    mPipeline = *pipe;
    auto sub = Submitter::create(mCtx);
    if (!sub) return sub.status();
    mSubmitter = std::move(*sub);

    const VkDeviceSize bindBytes = bind.size_bytes(), jointBytes = joints.size_bytes(), weightBytes = weights.size_bytes();
    const VkDeviceSize matBytes = VkDeviceSize(mMaxInstances) * mJoints * sizeof(glm::mat4);
    const VkDeviceSize outBytes = VkDeviceSize(mMaxInstances) * mVertices * sizeof(glm::vec3);
    struct Make {
        Buffer* b;
        VkDeviceSize size;
        MemoryKind kind;
    };
    for (const Make& m : {Make{&mBind, bindBytes, MemoryKind::Device}, Make{&mJointIdx, jointBytes, MemoryKind::Device},
                          Make{&mWeights, weightBytes, MemoryKind::Device}, Make{&mMatrices, matBytes, MemoryKind::Device},
                          Make{&mStaging, matBytes, MemoryKind::HostVisible},
                          Make{&mOwnOutput, outBytes, MemoryKind::Device}}) {
        auto b = createBuffer(c, m.size, m.kind);
        if (!b) return b.status();
        *m.b = *b;
    }
    mOutput = {mOwnOutput.buffer, 0, outBytes ? outBytes : VK_WHOLE_SIZE};

    // One blocking upload of the static data through a temporary staging buffer.
    const VkDeviceSize total = bindBytes + jointBytes + weightBytes;
    if (total > 0) {
        auto up = createBuffer(c, total, MemoryKind::HostVisible);
        if (!up) return up.status();
        auto* dst = static_cast<unsigned char*>(up->mapped);
        if (bindBytes) std::memcpy(dst, bind.data(), bindBytes);
        if (jointBytes) std::memcpy(dst + bindBytes, joints.data(), jointBytes);
        if (weightBytes) std::memcpy(dst + bindBytes + jointBytes, weights.data(), weightBytes);
        VkCommandBuffer cmd = mSubmitter->begin();
        if (cmd == VK_NULL_HANDLE) {
            destroyBuffer(c, *up);
            return Status(ErrorCode::DeviceError, "Skinner: cannot begin the upload command buffer");
        }
        VkDeviceSize at = 0;
        for (auto [buf, size] : {std::pair{&mBind, bindBytes}, std::pair{&mJointIdx, jointBytes},
                                 std::pair{&mWeights, weightBytes}}) {
            if (size) {
                VkBufferCopy region{at, 0, size};
                vkCmdCopyBuffer(cmd, up->buffer, buf->buffer, 1, &region);
            }
            at += size;
        }
        memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                VK_ACCESS_SHADER_READ_BIT);
        Status st = mSubmitter->submitAndWait();
        destroyBuffer(c, *up);
        if (!st) return st;
    }

    VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kBindings};
    auto dpci = vkStruct<VkDescriptorPoolCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO);
    dpci.maxSets = 1;
    dpci.poolSizeCount = 1;
    dpci.pPoolSizes = &ps;
    VkResult r = vkCreateDescriptorPool(c.device(), &dpci, nullptr, &mPool);
    if (r != VK_SUCCESS) {
        mPool = VK_NULL_HANDLE;
        return vkStatus(r, "Skinner: vkCreateDescriptorPool failed");
    }
    auto dsai = vkStruct<VkDescriptorSetAllocateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO);
    dsai.descriptorPool = mPool;
    dsai.descriptorSetCount = 1;
    dsai.pSetLayouts = &mPipeline.setLayout;
    r = vkAllocateDescriptorSets(c.device(), &dsai, &mSet);
    if (r != VK_SUCCESS) return vkStatus(r, "Skinner: vkAllocateDescriptorSets failed");
    writeDescriptors();
    return Status::ok();
}

void Skinner::writeDescriptors() {
    VkDescriptorBufferInfo infos[kBindings] = {{mBind.buffer, 0, VK_WHOLE_SIZE},
                                               {mJointIdx.buffer, 0, VK_WHOLE_SIZE},
                                               {mWeights.buffer, 0, VK_WHOLE_SIZE},
                                               {mMatrices.buffer, 0, VK_WHOLE_SIZE},
                                               {mOutput.buffer, mOutput.offset, mOutput.size}};
    VkWriteDescriptorSet writes[kBindings];
    for (std::uint32_t i = 0; i < kBindings; ++i) {
        writes[i] = vkStruct<VkWriteDescriptorSet>(VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET);
        writes[i].dstSet = mSet;
        writes[i].dstBinding = i;
        writes[i].descriptorCount = 1;
        writes[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        writes[i].pBufferInfo = &infos[i];
    }
    vkUpdateDescriptorSets(mCtx->device(), kBindings, writes, 0, nullptr);
}

Skinner::~Skinner() {
    if (!mCtx) return;
    mSubmitter.reset();  // waits for its last submission
    const Context& c = *mCtx;
    if (mPool != VK_NULL_HANDLE) vkDestroyDescriptorPool(c.device(), mPool, nullptr);
    for (Buffer* b : {&mBind, &mJointIdx, &mWeights, &mMatrices, &mStaging, &mOwnOutput, &mReadback}) destroyBuffer(c, *b);
    destroyPipeline(c, mPipeline);
}

Status Skinner::setJointMatrices(std::span<const glm::mat4> matrices) {
    const std::size_t n = matrices.size() / mJoints;
    if (matrices.size() % mJoints != 0 || n == 0 || n > mMaxInstances)
        return invalid(std::to_string(matrices.size()) + " joint matrices: need a multiple of " +
                       std::to_string(mJoints) + " for 1.." + std::to_string(mMaxInstances) + " instances");
    std::memcpy(mStaging.mapped, matrices.data(), matrices.size_bytes());
    mInstances = std::uint32_t(n);
    return Status::ok();
}

void Skinner::record(VkCommandBuffer cmd) const {
    if (mInstances == 0) return;
    // The previous frame's dispatch may still read the matrices, and its consumers the output.
    memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, VK_PIPELINE_STAGE_TRANSFER_BIT, 0);
    VkBufferCopy region{0, 0, VkDeviceSize(mInstances) * mJoints * sizeof(glm::mat4)};
    vkCmdCopyBuffer(cmd, mStaging.buffer, mMatrices.buffer, 1, &region);
    memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
            VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
    if (mVertices > 0) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, mPipeline.pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, mPipeline.layout, 0, 1, &mSet, 0, nullptr);
        SkinPush push{mVertices, mJoints, mRigid ? 1u : 0u};
        vkCmdPushConstants(cmd, mPipeline.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
        vkCmdDispatch(cmd, (mVertices + kGroup - 1) / kGroup, mInstances, 1);
    }
    memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
            VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
            VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT);
}

Status Skinner::setOutput(const VulkanBufferRange& range) {
    const VkDeviceSize need = VkDeviceSize(mMaxInstances) * mVertices * sizeof(glm::vec3);
    const VkDeviceSize align = mCtx->limits().minStorageBufferOffsetAlignment;
    if (range.buffer == VK_NULL_HANDLE) return invalid("setOutput: no buffer");
    if (align > 0 && range.offset % align != 0)
        return invalid("setOutput: offset " + std::to_string(range.offset) + " is not a multiple of " +
                       std::to_string(align));
    if (range.size < need)
        return invalid("setOutput: " + std::to_string(range.size) + " bytes, need " + std::to_string(need));
    mOutput = range;
    writeDescriptors();
    return Status::ok();
}

VulkanBufferRange Skinner::output() const { return mOutput; }

Result<std::vector<glm::vec3>> Skinner::run(std::span<const glm::mat4> matrices) {
    if (Status s = setJointMatrices(matrices); !s) return s;
    const VkDeviceSize bytes = VkDeviceSize(mInstances) * mVertices * sizeof(glm::vec3);
    if (bytes > 0 && mReadback.size < bytes) {
        destroyBuffer(*mCtx, mReadback);
        auto b = createBuffer(*mCtx, VkDeviceSize(mMaxInstances) * mVertices * sizeof(glm::vec3), MemoryKind::HostVisible);
        if (!b) return b.status();
        mReadback = *b;
    }
    VkCommandBuffer cmd = mSubmitter->begin();
    if (cmd == VK_NULL_HANDLE) return Status(ErrorCode::DeviceError, "Skinner: cannot begin a command buffer");
    record(cmd);
    if (bytes > 0) {
        VkBufferCopy region{mOutput.offset, 0, bytes};
        vkCmdCopyBuffer(cmd, mOutput.buffer, mReadback.buffer, 1, &region);
        memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                VK_ACCESS_HOST_READ_BIT);
    }
    if (Status s = mSubmitter->submitAndWait(); !s) return s;
    std::vector<glm::vec3> out(std::size_t(mInstances) * mVertices);
    if (bytes > 0) std::memcpy(out.data(), mReadback.mapped, bytes);
    return out;
}

}  // namespace bvx::vk
