// DynamicScene on Vulkan: meshes uploaded once; each frame the moved instances are re-assembled
// (shaders/assemble.comp) into a persistent world-triangle buffer, which the build reads as its
// input, recorded into the same command buffer: no copy and no host round trip. Host-written
// per-frame data (joint matrices, cage points) is kept in a ring of framesInFlight copies.
#include <algorithm>
#include <cstdint>
#include <cstring>

#include "assemble_spv.h"
#include "deform_spv.h"
#include "brickvox/dynamic_scene.h"
#include "brickvox/vulkan_frame.h"
#include "scene/scene_backend.h"
#include "subdiv/subdiv_vulkan.h"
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
    vk::Buffer positions, indices, joints, weights;
    VkDescriptorSet set = VK_NULL_HANDLE;  // assemble: (world, positions, indices)
    std::shared_ptr<vk::SubdivEvaluator> subdiv;  // subdivision meshes: positions are its refined points
    std::uint32_t triangles = 0, vertices = 0;
};

// A skinned instance: its joint matrices (written by the host into a ring of host-visible copies,
// one per frame in flight, and copied to a device-local buffer inside the frame) and its skinned
// mesh-space positions, made by deform.comp and read by assemble.comp.
struct GpuSkinned {
    vk::Buffer staging, matrices, skinned;
    VkDescriptorSet deformSet = VK_NULL_HANDLE;    // (bind, joints, weights, matrices, skinned)
    VkDescriptorSet assembleSet = VK_NULL_HANDLE;  // (world, skinned, indices)
};

class VulkanSceneBackend final : public SceneBackend {
public:
    explicit VulkanSceneBackend(std::unique_ptr<Builder> b)
        : mBuilder(std::move(b)), mCtx(vk::builderContext(*mBuilder)), mRing(vk::framesInFlight(*mBuilder)) {}
    ~VulkanSceneBackend() override {
        if (!mCtx) return;
        vkDeviceWaitIdle(mCtx->device());
        for (auto& m : mMeshes)
            for (vk::Buffer* b : {&m.positions, &m.indices, &m.joints, &m.weights}) vk::destroyBuffer(*mCtx, *b);
        for (auto& s : mSkinned) {
            vk::destroyBuffer(*mCtx, s.staging);
            vk::destroyBuffer(*mCtx, s.matrices);
            vk::destroyBuffer(*mCtx, s.skinned);
        }
        vk::destroyPipeline(*mCtx, mDeform);
        vk::destroyBuffer(*mCtx, mWorld);
        for (VkDescriptorPool p : mPools) vkDestroyDescriptorPool(mCtx->device(), p, nullptr);
        vk::destroyPipeline(*mCtx, mAssemble);
    }

    Status init() {
        if (!mCtx) return Status(ErrorCode::InvalidArgument, "DynamicScene: the builder has no Vulkan device");
        auto p = vk::createPipeline(*mCtx, assemble_spv, 3, sizeof(AssemblePush), "assemble");
        if (!p) return p.status();
        mAssemble = *p;
        auto d = vk::createPipeline(*mCtx, deform_spv, 5, sizeof(std::uint32_t), "deform");
        if (!d) return d.status();
        mDeform = *d;
        return Status::ok();
    }

    // Device buffer holding `bytes` from `data`, through a staging copy on the builder's queue.
    Result<vk::Buffer> uploadBuffer(const void* data, VkDeviceSize bytes) {
        auto buf = vk::createBuffer(*mCtx, std::max<VkDeviceSize>(bytes, 16), vk::MemoryKind::Device);
        if (!buf || bytes == 0) return buf;
        auto staging = vk::createBuffer(*mCtx, bytes, vk::MemoryKind::HostVisible);
        if (!staging) {
            vk::destroyBuffer(*mCtx, *buf);
            return staging.status();
        }
        std::memcpy(staging->mapped, data, bytes);
        Status s = vk::runOnBuilderQueue(*mBuilder, [&](VkCommandBuffer cmd) {
            VkBufferCopy c{0, 0, bytes};
            vkCmdCopyBuffer(cmd, staging->buffer, buf->buffer, 1, &c);
        });
        vk::destroyBuffer(*mCtx, *staging);
        if (!s) {
            vk::destroyBuffer(*mCtx, *buf);
            return s;
        }
        return buf;
    }

    Status updatePositions(const SceneMesh& m) override {
        const GpuMesh& g = mMeshes[m.gpu];
        const VkDeviceSize bytes = m.positions.size() * sizeof(glm::vec3);
        if (bytes == 0) return Status::ok();
        auto staging = vk::createBuffer(*mCtx, bytes, vk::MemoryKind::HostVisible);
        if (!staging) return staging.status();
        std::memcpy(staging->mapped, m.positions.data(), bytes);
        Status s = vk::runOnBuilderQueue(*mBuilder, [&](VkCommandBuffer cmd) {
            VkBufferCopy c{0, 0, bytes};
            vkCmdCopyBuffer(cmd, staging->buffer, g.positions.buffer, 1, &c);
        });
        vk::destroyBuffer(*mCtx, *staging);
        return s;
    }

    Status addInstance(const SceneMesh& m, SceneInstance& in) override {
        if (!m.skinned()) return Status::ok();
        GpuSkinned s;
        const VkDeviceSize bytes = VkDeviceSize(m.jointCount) * 64;
        auto staging = vk::createBuffer(*mCtx, bytes * mRing, vk::MemoryKind::HostVisible);
        auto mats = vk::createBuffer(*mCtx, bytes, vk::MemoryKind::Device);
        auto out = vk::createBuffer(*mCtx, std::max<VkDeviceSize>(16, VkDeviceSize(m.positions.size()) * 12), vk::MemoryKind::Device);
        if (!staging || !mats || !out) {
            for (auto* r : {&staging, &mats, &out})
                if (*r) vk::destroyBuffer(*mCtx, **r);
            return !staging ? staging.status() : !mats ? mats.status() : out.status();
        }
        s.staging = *staging;
        s.matrices = *mats;
        s.skinned = *out;
        in.gpu = std::uint32_t(mSkinned.size());
        mSkinned.push_back(s);
        mSetsDirty = true;
        return Status::ok();
    }

    Status uploadMesh(SceneMesh& m) override {
        GpuMesh g;
        g.triangles = std::uint32_t(m.indices.size() / 3);
        g.vertices = std::uint32_t(m.positions.size());
        auto pos = uploadBuffer(m.positions.data(), m.positions.size() * sizeof(glm::vec3));
        if (!pos) return pos.status();
        g.positions = *pos;
        auto idx = uploadBuffer(m.indices.data(), m.indices.size() * 4);
        if (!idx) return idx.status();
        g.indices = *idx;
        if (m.skinned()) {
            auto j = uploadBuffer(m.joints.data(), m.joints.size() * sizeof(glm::uvec4));
            if (!j) return j.status();
            g.joints = *j;
            auto w = uploadBuffer(m.weights.data(), m.weights.size() * sizeof(glm::vec4));
            if (!w) return w.status();
            g.weights = *w;
        }
        if (m.subdiv) {
            auto ev = vk::SubdivEvaluator::create(mCtx, *m.subdiv, mRing);
            if (!ev) return ev.status();
            g.subdiv = std::move(*ev);
        }
        m.gpu = std::uint32_t(mMeshes.size());
        mMeshes.push_back(g);
        mSetsDirty = true;
        return Status::ok();
    }

    Status build(std::vector<SceneMesh>& meshes, std::vector<SceneInstance>& instances, std::uint32_t triangles,
                 const GridSpec& spec, std::uint32_t& deformed) override {
        return frame(meshes, instances, triangles, spec, deformed, VK_NULL_HANDLE).status();
    }

    Result<VulkanRecordedFrame> record(VkCommandBuffer cmd, std::vector<SceneMesh>& meshes, std::vector<SceneInstance>& instances,
                                       std::uint32_t triangles, const GridSpec& spec, std::uint32_t& deformed) override {
        if (cmd == VK_NULL_HANDLE) return Status(ErrorCode::InvalidArgument, "DynamicScene::record: no command buffer");
        return frame(meshes, instances, triangles, spec, deformed, cmd);
    }

    // One frame: deformation of what changed, recorded ahead of the build that reads mWorld; into
    // `cmd` (record path) or the builder's own command buffer (submitted and waited for).
    Result<VulkanRecordedFrame> frame(std::vector<SceneMesh>& meshes, std::vector<SceneInstance>& instances, std::uint32_t triangles,
                                      const GridSpec& spec, std::uint32_t& deformed, VkCommandBuffer cmd) {
        deformed = 0;
        const std::uint32_t slot = std::uint32_t(mFrame % mRing);
        const VkDeviceSize worldBytes = std::max<VkDeviceSize>(16, VkDeviceSize(triangles) * 48);
        if (!mWorld.buffer || mWorld.size < worldBytes) {
            // The scene grew (instances added): frames in flight may still read the old buffer.
            if (mWorld.buffer) vkDeviceWaitIdle(mCtx->device());
            vk::destroyBuffer(*mCtx, mWorld);
            auto w = vk::createBuffer(*mCtx, worldBytes + worldBytes / 2, vk::MemoryKind::Device);
            if (!w) return w.status();
            mWorld = *w;
            mSetsDirty = true;
            for (auto& in : instances) in.dirty = true;  // the new buffer holds nothing yet
        }
        if (mSetsDirty)
            if (Status s = writeSets(meshes, instances); !s) return s;
        std::vector<const GpuMesh*> refine;  // subdivision meshes whose cage moved
        for (const SceneMesh& m : meshes)
            if (m.subdiv && m.cageDirty) {
                const GpuMesh& g = mMeshes[m.gpu];
                if (Status s = g.subdiv->setCagePoints(m.cage); !s) return s;
                refine.push_back(&g);
            }
        std::vector<std::size_t> dirty, skin;
        for (std::size_t i = 0; i < instances.size(); ++i) {
            SceneInstance& in = instances[i];
            if (!in.dirty) continue;
            dirty.push_back(i);
            if (!meshes[in.mesh].skinned()) continue;
            skin.push_back(i);
            // This frame's ring copy (a frame still in flight reads another one).
            std::memcpy(static_cast<char*>(mSkinned[in.gpu].staging.mapped) + std::size_t(slot) * in.jointMatrices.size() * 64,
                        in.jointMatrices.data(), in.jointMatrices.size() * 64);
            in.jointsDirty = false;
        }
        // Copies beside the frame's own: the cages and this frame's joint matrices (the frame's first
        // barrier ordered earlier reads of their targets).
        vk::ExternalPasses passes;
        passes.transfers = [&](VkCommandBuffer cmd) {
            for (const GpuMesh* g : refine) g->subdiv->recordCopy(cmd);
            for (std::size_t i : skin) {
                const VkDeviceSize bytes = VkDeviceSize(meshes[instances[i].mesh].jointCount) * 64;
                const VkBufferCopy c{bytes * slot, 0, bytes};
                vkCmdCopyBuffer(cmd, mSkinned[instances[i].gpu].staging.buffer, mSkinned[instances[i].gpu].matrices.buffer, 1, &c);
            }
        };
        // Two steps whatever the scene: subdivision and skinning (independent), then instancing.
        passes.compute = [&](VkCommandBuffer cmd) {
            for (const GpuMesh* g : refine) g->subdiv->recordDispatch(cmd);
            if (!skin.empty()) {
                vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, mDeform.pipeline);
                for (std::size_t i : skin) {
                    const GpuMesh& g = mMeshes[meshes[instances[i].mesh].gpu];
                    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, mDeform.layout, 0, 1,
                                            &mSkinned[instances[i].gpu].deformSet, 0, nullptr);
                    vkCmdPushConstants(cmd, mDeform.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, 4, &g.vertices);
                    dispatch(cmd, g.vertices);
                }
            }
            if (!refine.empty() || !skin.empty())
                vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                                  VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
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
                    const VkDescriptorSet set = meshes[in.mesh].skinned() ? mSkinned[in.gpu].assembleSet : g.set;
                    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, mAssemble.layout, 0, 1, &set, 0, nullptr);
                    vkCmdPushConstants(cmd, mAssemble.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof p, &p);
                    dispatch(cmd, g.triangles);
                }
            }  // the build's next barrier makes mWorld visible to its passes
        };
        Result<VulkanRecordedFrame> r = VulkanRecordedFrame{};
        if (cmd) r = vk::recordFromBuffer(*mBuilder, cmd, triangles, mWorld.buffer, passes, spec);
        else if (Status s = vk::buildFromBuffer(*mBuilder, triangles, mWorld.buffer, passes, spec); !s) r = s;
        if (r) {
            for (std::size_t i : dirty) instances[i].dirty = false;
            deformed = std::uint32_t(dirty.size());
            ++mFrame;
        }
        return r;
    }

    Builder& builder() override { return *mBuilder; }

private:
    static void dispatch(VkCommandBuffer cmd, std::uint32_t threads) {
        const std::uint32_t groups = (threads + 63) / 64;
        const std::uint32_t x = std::min<std::uint32_t>(groups, 65535);
        if (groups) vkCmdDispatch(cmd, x, (groups + x - 1) / x, 1);
    }

    // Descriptor sets: per mesh (world, positions, indices); per skinned instance the deform set
    // and (world, skinned positions, indices). Rewritten when a buffer they name changes.
    Status writeSets(const std::vector<SceneMesh>& meshes, const std::vector<SceneInstance>& instances) {
        const std::size_t sets = mMeshes.size() + 2 * mSkinned.size();
        VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, std::uint32_t(5 * std::max<std::size_t>(1, sets))};
        VkDescriptorPoolCreateInfo pi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
        pi.maxSets = std::uint32_t(std::max<std::size_t>(1, sets));
        pi.poolSizeCount = 1;
        pi.pPoolSizes = &ps;
        VkDescriptorPool pool;
        if (VkResult r = vkCreateDescriptorPool(mCtx->device(), &pi, nullptr, &pool); r != VK_SUCCESS)
            return vk::vkStatus(r, "vkCreateDescriptorPool");
        // The previous pool is idle (every build waits) and is freed with its sets.
        for (VkDescriptorPool p : mPools) vkDestroyDescriptorPool(mCtx->device(), p, nullptr);
        mPools = {pool};
        std::vector<VkDescriptorBufferInfo> infos;
        infos.reserve(5 * sets);
        std::vector<VkWriteDescriptorSet> writes;
        auto make = [&](const vk::Pipeline& p, std::initializer_list<const vk::Buffer*> bufs, VkDescriptorSet& set) -> Status {
            VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
            ai.descriptorPool = pool;
            ai.descriptorSetCount = 1;
            ai.pSetLayouts = &p.setLayout;
            if (VkResult r = vkAllocateDescriptorSets(mCtx->device(), &ai, &set); r != VK_SUCCESS)
                return vk::vkStatus(r, "vkAllocateDescriptorSets");
            std::uint32_t b = 0;
            for (const vk::Buffer* buf : bufs) {
                infos.push_back({buf->buffer, 0, VK_WHOLE_SIZE});
                VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
                w.dstSet = set;
                w.dstBinding = b++;
                w.descriptorCount = 1;
                w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
                w.pBufferInfo = &infos.back();
                writes.push_back(w);
            }
            return Status::ok();
        };
        for (GpuMesh& g : mMeshes)
            if (Status s = make(mAssemble, {&mWorld, g.subdiv ? &g.subdiv->refinedPoints() : &g.positions, &g.indices}, g.set); !s)
                return s;
        for (const SceneInstance& in : instances) {
            if (!meshes[in.mesh].skinned()) continue;
            GpuMesh& g = mMeshes[meshes[in.mesh].gpu];
            GpuSkinned& s = mSkinned[in.gpu];
            if (Status st = make(mDeform, {&g.positions, &g.joints, &g.weights, &s.matrices, &s.skinned}, s.deformSet); !st) return st;
            if (Status st = make(mAssemble, {&mWorld, &s.skinned, &g.indices}, s.assembleSet); !st) return st;
        }
        vkUpdateDescriptorSets(mCtx->device(), std::uint32_t(writes.size()), writes.data(), 0, nullptr);
        mSetsDirty = false;
        return Status::ok();
    }

    std::unique_ptr<Builder> mBuilder;
    std::shared_ptr<vk::Context> mCtx;
    vk::Pipeline mAssemble, mDeform;
    std::vector<GpuMesh> mMeshes;
    std::vector<GpuSkinned> mSkinned;
    vk::Buffer mWorld;
    std::uint32_t mRing = 2;   // the builder's frames in flight
    std::uint64_t mFrame = 0;  // frames deformed (selects the ring copy)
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
