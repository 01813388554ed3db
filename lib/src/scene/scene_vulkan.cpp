// DynamicScene on Vulkan: meshes uploaded once; each frame the moved instances are re-assembled
// (shaders/assemble.comp) into a persistent world-triangle buffer, which is copied into the
// builder's input inside the build's own command buffer: no host round trip.
#include <algorithm>
#include <cstdint>
#include <cstring>

#include "assemble_spv.h"
#include "brickvox/dynamic_scene.h"
#include "scene/scene_backend.h"
#include "vulkan/builder_context.h"
#include "vulkan/builder_device.h"
#include "vulkan/context.h"

namespace bvx::detail {

namespace {

struct AssemblePush {
    float row[3][4];
    std::uint32_t firstTri, triCount, meshId, instanceId;
};
static_assert(sizeof(AssemblePush) == 64);

struct GpuMesh {
    vk::Buffer positions, indices;
    VkDescriptorSet set = VK_NULL_HANDLE;
    std::uint32_t triangles = 0;
};

class VulkanSceneBackend final : public SceneBackend {
public:
    explicit VulkanSceneBackend(std::unique_ptr<Builder> b) : mBuilder(std::move(b)), mCtx(vk::builderContext(*mBuilder)) {}
    ~VulkanSceneBackend() override {
        if (!mCtx) return;
        vkDeviceWaitIdle(mCtx->device());
        for (auto& m : mMeshes) {
            vk::destroyBuffer(*mCtx, m.positions);
            vk::destroyBuffer(*mCtx, m.indices);
        }
        vk::destroyBuffer(*mCtx, mWorld);
        for (VkDescriptorPool p : mPools) vkDestroyDescriptorPool(mCtx->device(), p, nullptr);
        vk::destroyPipeline(*mCtx, mAssemble);
    }

    Status init() {
        if (!mCtx) return Status(ErrorCode::InvalidArgument, "DynamicScene: the builder has no Vulkan device");
        auto p = vk::createPipeline(*mCtx, assemble_spv, 3, sizeof(AssemblePush), "assemble");
        if (!p) return p.status();
        mAssemble = *p;
        return Status::ok();
    }

    Status uploadMesh(SceneMesh& m) override {
        GpuMesh g;
        g.triangles = std::uint32_t(m.indices.size() / 3);
        const VkDeviceSize pb = m.positions.size() * sizeof(glm::vec3), ib = m.indices.size() * 4;
        auto pos = vk::createBuffer(*mCtx, std::max<VkDeviceSize>(pb, 16), vk::MemoryKind::Device);
        if (!pos) return pos.status();
        g.positions = *pos;
        auto idx = vk::createBuffer(*mCtx, std::max<VkDeviceSize>(ib, 16), vk::MemoryKind::Device);
        if (!idx) {
            vk::destroyBuffer(*mCtx, g.positions);
            return idx.status();
        }
        g.indices = *idx;
        // One staging buffer for both, copied on the builder's queue.
        auto staging = vk::createBuffer(*mCtx, std::max<VkDeviceSize>(pb + ib, 16), vk::MemoryKind::HostVisible);
        if (!staging) return staging.status();
        std::memcpy(staging->mapped, m.positions.data(), pb);
        std::memcpy(static_cast<char*>(staging->mapped) + pb, m.indices.data(), ib);
        Status s = vk::runOnBuilderQueue(*mBuilder, [&](VkCommandBuffer cmd) {
            if (pb) {
                VkBufferCopy c{0, 0, pb};
                vkCmdCopyBuffer(cmd, staging->buffer, g.positions.buffer, 1, &c);
            }
            if (ib) {
                VkBufferCopy c{pb, 0, ib};
                vkCmdCopyBuffer(cmd, staging->buffer, g.indices.buffer, 1, &c);
            }
        });
        vk::destroyBuffer(*mCtx, *staging);
        if (!s) return s;
        m.gpu = std::uint32_t(mMeshes.size());
        mMeshes.push_back(g);
        mSetsDirty = true;
        return Status::ok();
    }

    Status build(const std::vector<SceneMesh>& meshes, std::vector<SceneInstance>& instances, std::uint32_t triangles,
                 const GridSpec& spec, std::uint32_t& deformed) override {
        deformed = 0;
        const VkDeviceSize worldBytes = std::max<VkDeviceSize>(16, VkDeviceSize(triangles) * 48);
        if (!mWorld.buffer || mWorld.size < worldBytes) {
            vk::destroyBuffer(*mCtx, mWorld);
            auto w = vk::createBuffer(*mCtx, worldBytes + worldBytes / 2, vk::MemoryKind::Device);
            if (!w) return w.status();
            mWorld = *w;
            mSetsDirty = true;
            for (auto& in : instances) in.dirty = true;  // the new buffer holds nothing yet
        }
        if (mSetsDirty)
            if (Status s = writeSets(); !s) return s;
        std::vector<std::size_t> dirty;
        for (std::size_t i = 0; i < instances.size(); ++i)
            if (instances[i].dirty) dirty.push_back(i);
        auto record = [&](VkCommandBuffer cmd, VkBuffer inTris) {
            if (!dirty.empty()) {
                vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, mAssemble.pipeline);
                for (std::size_t i : dirty) {
                    const SceneInstance& in = instances[i];
                    const GpuMesh& g = mMeshes[meshes[in.mesh].gpu];
                    AssemblePush p{};
                    for (int r = 0; r < 3; ++r)
                        for (int c = 0; c < 4; ++c) p.row[r][c] = in.transform[c][r];
                    p.firstTri = in.firstTri;
                    p.triCount = g.triangles;
                    p.meshId = in.mesh;
                    p.instanceId = std::uint32_t(i);
                    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, mAssemble.layout, 0, 1, &g.set, 0, nullptr);
                    vkCmdPushConstants(cmd, mAssemble.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof p, &p);
                    const std::uint32_t groups = (g.triangles + 63) / 64;
                    const std::uint32_t x = std::min<std::uint32_t>(groups, 65535);
                    if (groups) vkCmdDispatch(cmd, x, (groups + x - 1) / x, 1);
                }
                VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
                mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
                mb.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
                vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 1, &mb, 0,
                                     nullptr, 0, nullptr);
            }
            if (triangles) {
                VkBufferCopy c{0, 0, VkDeviceSize(triangles) * 48};
                vkCmdCopyBuffer(cmd, mWorld.buffer, inTris, 1, &c);
            }
        };
        Status s = vk::buildFromDevice(*mBuilder, triangles, record, spec);
        if (s) {
            for (std::size_t i : dirty) instances[i].dirty = false;
            deformed = std::uint32_t(dirty.size());
        }
        return s;
    }

    Builder& builder() override { return *mBuilder; }

private:
    // One descriptor set per mesh: (world triangles, its positions, its indices).
    Status writeSets() {
        VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, std::uint32_t(3 * std::max<std::size_t>(1, mMeshes.size()))};
        VkDescriptorPoolCreateInfo pi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
        pi.maxSets = std::uint32_t(std::max<std::size_t>(1, mMeshes.size()));
        pi.poolSizeCount = 1;
        pi.pPoolSizes = &ps;
        VkDescriptorPool pool;
        if (VkResult r = vkCreateDescriptorPool(mCtx->device(), &pi, nullptr, &pool); r != VK_SUCCESS)
            return Status(ErrorCode::DeviceError, "vkCreateDescriptorPool: " + vk::resultString(r));
        // Old pools stay alive until destruction: sets of a finished frame only, few and small.
        mPools.push_back(pool);
        std::vector<VkDescriptorBufferInfo> infos(3 * mMeshes.size());
        std::vector<VkWriteDescriptorSet> writes;
        for (std::size_t i = 0; i < mMeshes.size(); ++i) {
            VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
            ai.descriptorPool = pool;
            ai.descriptorSetCount = 1;
            ai.pSetLayouts = &mAssemble.setLayout;
            if (VkResult r = vkAllocateDescriptorSets(mCtx->device(), &ai, &mMeshes[i].set); r != VK_SUCCESS)
                return Status(ErrorCode::DeviceError, "vkAllocateDescriptorSets: " + vk::resultString(r));
            const vk::Buffer* bufs[3] = {&mWorld, &mMeshes[i].positions, &mMeshes[i].indices};
            for (std::uint32_t b = 0; b < 3; ++b) {
                infos[3 * i + b] = {bufs[b]->buffer, 0, VK_WHOLE_SIZE};
                VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
                w.dstSet = mMeshes[i].set;
                w.dstBinding = b;
                w.descriptorCount = 1;
                w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
                w.pBufferInfo = &infos[3 * i + b];
                writes.push_back(w);
            }
        }
        vkUpdateDescriptorSets(mCtx->device(), std::uint32_t(writes.size()), writes.data(), 0, nullptr);
        mSetsDirty = false;
        return Status::ok();
    }

    std::unique_ptr<Builder> mBuilder;
    std::shared_ptr<vk::Context> mCtx;
    vk::Pipeline mAssemble;
    std::vector<GpuMesh> mMeshes;
    vk::Buffer mWorld;
    std::vector<VkDescriptorPool> mPools;
    bool mSetsDirty = true;
};

}  // namespace

Result<std::unique_ptr<SceneBackend>> makeVulkanSceneBackend(std::unique_ptr<Builder> b) {
    auto backend = std::make_unique<VulkanSceneBackend>(std::move(b));
    if (Status s = backend->init(); !s) return s;
    return std::unique_ptr<SceneBackend>(std::move(backend));
}

}  // namespace bvx::detail
