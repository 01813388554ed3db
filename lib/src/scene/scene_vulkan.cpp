// DynamicScene on Vulkan: meshes uploaded once into shared pools of points and indices; each frame
// the moved instances are skinned (shaders/deform.comp) and assembled (shaders/assemble.comp) into
// a persistent world-triangle buffer, which the build reads as its input, recorded into the same
// command buffer: no copy and no host round trip. Skinning and instancing are one dispatch each,
// whatever the number of instances, over per-frame job tables (shaders/brickvox_scene.h).
// Host-written per-frame data (joint matrices, jobs, cage points) is kept in a ring of
// framesInFlight copies.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "assemble_spv.h"
#include "deform_spv.h"
#include "brickvox/dynamic_scene.h"
#include "brickvox/vulkan_frame.h"
#include "brickvox_scene.h"
#include "scene/scene_backend.h"
#include "subdiv/subdiv_vulkan.h"
#include "vulkan/builder_context.h"
#include "vulkan/builder_device.h"
#include "vulkan/context.h"

namespace bvx::detail {

namespace {

using layout::AssembleJob;
using layout::DeformJob;
using layout::ScenePush;

// Where a mesh's data lives in the pools (element indices, not bytes).
struct GpuMesh {
    std::uint32_t pointBase = 0;  // points pool: static positions or refined points (not skinned meshes)
    std::uint32_t bindBase = 0;   // skinned meshes: bind pose, joints and weights pools
    std::uint32_t indexBase = 0;  // indices pool
    std::shared_ptr<vk::SubdivEvaluator> subdiv;  // subdivision meshes: writes their refined points
    std::uint32_t triangles = 0, vertices = 0;
};

// A skinned instance: its joint matrices and skinned positions in the pools.
struct GpuSkinned {
    std::uint32_t matrixBase = 0, outBase = 0;
};

// A device buffer of `stride`-byte elements that only grows (its contents kept, on the builder's
// queue, after the device is idle: frames in flight may read the old one).
struct Pool {
    vk::Buffer buffer;
    std::uint64_t used = 0;  // elements
    std::uint32_t stride = 4;
};

class VulkanSceneBackend final : public SceneBackend {
public:
    explicit VulkanSceneBackend(std::unique_ptr<Builder> b)
        : mBuilder(std::move(b)), mCtx(vk::builderContext(*mBuilder)), mRing(vk::framesInFlight(*mBuilder)) {
        mPoints.stride = mBind.stride = mSkinnedOut.stride = 12;
        mJoints.stride = mWeights.stride = 16;
        mMatrices.stride = 64;
        mIndices.stride = 4;
    }
    ~VulkanSceneBackend() override {
        if (!mCtx) return;
        vkDeviceWaitIdle(mCtx->device());
        for (Pool* p : pools()) vk::destroyBuffer(*mCtx, p->buffer);
        for (vk::Buffer* b : {&mWorld, &mMatrixStaging, &mJobStaging, &mAssembleJobs, &mDeformJobs}) vk::destroyBuffer(*mCtx, *b);
        if (mPool) vkDestroyDescriptorPool(mCtx->device(), mPool, nullptr);
        vk::destroyPipeline(*mCtx, mDeform);
        vk::destroyPipeline(*mCtx, mAssemble);
    }

    Status init() {
        if (!mCtx) return Status(ErrorCode::InvalidArgument, "DynamicScene: the builder has no Vulkan device");
        auto p = vk::createPipeline(*mCtx, assemble_spv, 5, sizeof(ScenePush), "assemble");
        if (!p) return p.status();
        mAssemble = *p;
        auto d = vk::createPipeline(*mCtx, deform_spv, 6, sizeof(ScenePush), "deform");
        if (!d) return d.status();
        mDeform = *d;
        return Status::ok();
    }

    Status uploadMesh(SceneMesh& m) override {
        GpuMesh g;
        g.triangles = std::uint32_t(m.indices.size() / 3);
        g.vertices = std::uint32_t(m.positions.size());
        if (m.subdiv) {
            auto ev = vk::SubdivEvaluator::create(mCtx, *m.subdiv, mRing);
            if (!ev) return ev.status();
            g.subdiv = std::move(*ev);
        }
        // Refined points are written on the GPU at an offset the evaluator's descriptor may take.
        const std::uint64_t align = m.subdiv ? pointAlignment() : 1;
        if (m.skinned()) {
            auto bind = append(mBind, m.positions.data(), m.positions.size(), 1);
            if (!bind) return bind.status();
            g.bindBase = std::uint32_t(*bind);
            if (auto j = append(mJoints, m.joints.data(), m.joints.size(), 1, g.bindBase); !j) return j.status();
            if (auto w = append(mWeights, m.weights.data(), m.weights.size(), 1, g.bindBase); !w) return w.status();
        } else {
            const std::uint64_t count = m.subdiv ? g.subdiv->refinedPointCount() : m.positions.size();
            auto base = append(mPoints, m.subdiv ? nullptr : m.positions.data(), count, align);
            if (!base) return base.status();
            g.pointBase = std::uint32_t(*base);
        }
        auto idx = append(mIndices, m.indices.data(), m.indices.size(), 1);
        if (!idx) return idx.status();
        g.indexBase = std::uint32_t(*idx);
        m.gpu = std::uint32_t(mMeshes.size());
        mMeshes.push_back(g);
        bindSubdivOutputs();  // (only the new evaluator, or all when the points pool moved)
        return Status::ok();  // the passes' sets change only with a pool's buffer (reserve)
    }

    Status updatePositions(const SceneMesh& m) override {
        const GpuMesh& g = mMeshes[m.gpu];
        if (m.positions.empty()) return Status::ok();
        Pool& pool = m.skinned() ? mBind : mPoints;
        return upload(pool, m.skinned() ? g.bindBase : g.pointBase, m.positions.data(), m.positions.size());
    }

    Status addInstance(const SceneMesh& m, SceneInstance& in) override {
        if (Status s = ensureJobs(mInstances + 1); !s) return s;
        ++mInstances;
        if (!m.skinned()) return Status::ok();
        GpuSkinned s;
        auto mats = append(mMatrices, nullptr, m.jointCount, 1);
        if (!mats) return mats.status();
        s.matrixBase = std::uint32_t(*mats);
        auto out = append(mSkinnedOut, nullptr, m.positions.size(), 1);
        if (!out) return out.status();
        s.outBase = std::uint32_t(*out);
        if (Status st = ensureMatrixStaging(); !st) return st;
        in.gpu = std::uint32_t(mSkinned.size());
        mSkinned.push_back(s);
        return Status::ok();  // the passes' sets change only with a pool's buffer (reserve)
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
            if (Status s = writeSets(); !s) return s;
        std::vector<const GpuMesh*> refine;  // subdivision meshes whose cage moved
        for (const SceneMesh& m : meshes)
            if (m.subdiv && m.cageDirty) {
                const GpuMesh& g = mMeshes[m.gpu];
                if (Status s = g.subdiv->setCagePoints(m.cage); !s) return s;
                refine.push_back(&g);
            }
        // This frame's jobs and joint matrices, into its ring copies (a frame still in flight reads another).
        char* jobs = static_cast<char*>(mJobStaging.mapped) + VkDeviceSize(slot) * jobSlotBytes();
        auto* assembleJobs = reinterpret_cast<AssembleJob*>(jobs);
        auto* deformJobs = reinterpret_cast<DeformJob*>(jobs + mJobCap * sizeof(AssembleJob));
        std::uint32_t nAssemble = 0, nDeform = 0, assembleThreads = 0, deformThreads = 0;
        std::vector<VkBufferCopy> matrixCopies;
        std::vector<std::size_t> dirty;
        for (std::size_t i = 0; i < instances.size(); ++i) {
            SceneInstance& in = instances[i];
            if (!in.dirty) continue;
            dirty.push_back(i);
            const SceneMesh& m = meshes[in.mesh];
            const GpuMesh& g = mMeshes[m.gpu];
            AssembleJob a{};
            a.row0 = glm::vec4(in.transform[0][0], in.transform[1][0], in.transform[2][0], in.transform[3][0]);
            a.row1 = glm::vec4(in.transform[0][1], in.transform[1][1], in.transform[2][1], in.transform[3][1]);
            a.row2 = glm::vec4(in.transform[0][2], in.transform[1][2], in.transform[2][2], in.transform[3][2]);
            a.firstTri = in.firstTri;
            a.triCount = g.triangles;
            a.meshId = in.mesh;
            a.instanceId = std::uint32_t(i);
            a.pointBase = m.skinned() ? mSkinned[in.gpu].outBase : g.pointBase;
            a.indexBase = g.indexBase;
            a.skinned = m.skinned() ? 1 : 0;
            a.first = assembleThreads;
            if (g.triangles) {
                assembleJobs[nAssemble++] = a;
                assembleThreads += g.triangles;
            }
            if (!m.skinned()) continue;
            const GpuSkinned& s = mSkinned[in.gpu];
            const VkDeviceSize bytes = VkDeviceSize(in.jointMatrices.size()) * 64;
            const VkDeviceSize src = VkDeviceSize(slot) * mMatrixStagingSlot + VkDeviceSize(s.matrixBase) * 64;
            std::memcpy(static_cast<char*>(mMatrixStaging.mapped) + src, in.jointMatrices.data(), bytes);
            if (bytes) matrixCopies.push_back({src, VkDeviceSize(s.matrixBase) * 64, bytes});
            in.jointsDirty = false;
            if (g.vertices) {
                deformJobs[nDeform++] = DeformJob{g.bindBase, g.vertices, s.matrixBase, s.outBase, deformThreads, 0, 0, 0};
                deformThreads += g.vertices;
            }
        }
        // Copies beside the frame's own: the cages, this frame's joint matrices and jobs (the
        // frame's first barrier ordered earlier reads of their targets).
        vk::ExternalPasses passes;
        passes.transfers = [&](VkCommandBuffer cmd) {
            for (const GpuMesh* g : refine) g->subdiv->recordCopy(cmd);
            if (!matrixCopies.empty())
                vkCmdCopyBuffer(cmd, mMatrixStaging.buffer, mMatrices.buffer.buffer, std::uint32_t(matrixCopies.size()), matrixCopies.data());
            const VkDeviceSize base = VkDeviceSize(slot) * jobSlotBytes();
            if (nAssemble) {
                const VkBufferCopy c{base, 0, VkDeviceSize(nAssemble) * sizeof(AssembleJob)};
                vkCmdCopyBuffer(cmd, mJobStaging.buffer, mAssembleJobs.buffer, 1, &c);
            }
            if (nDeform) {
                const VkBufferCopy c{base + mJobCap * sizeof(AssembleJob), 0, VkDeviceSize(nDeform) * sizeof(DeformJob)};
                vkCmdCopyBuffer(cmd, mJobStaging.buffer, mDeformJobs.buffer, 1, &c);
            }
        };
        // Two steps whatever the scene: subdivision and skinning (independent), then instancing.
        passes.compute = [&](VkCommandBuffer cmd) {
            for (const GpuMesh* g : refine) g->subdiv->recordDispatch(cmd);
            if (nDeform) run(cmd, mDeform, mDeformSet, ScenePush{nDeform, deformThreads});
            if (!refine.empty() || nDeform)
                vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                                  VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
            if (nAssemble) run(cmd, mAssemble, mAssembleSet, ScenePush{nAssemble, assembleThreads});
        };  // the build's next barrier makes mWorld visible to its passes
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
    std::array<Pool*, 7> pools() { return {&mPoints, &mBind, &mJoints, &mWeights, &mIndices, &mMatrices, &mSkinnedOut}; }

    // In elements of 12 bytes: a descriptor offset that is a multiple of 12 and of the device's
    // minStorageBufferOffsetAlignment (a power of two): 12 * align elements of 12 bytes.
    std::uint64_t pointAlignment() const { return std::max<std::uint64_t>(1, mCtx->limits().minStorageBufferOffsetAlignment); }
    VkDeviceSize jobSlotBytes() const { return mJobCap * (sizeof(AssembleJob) + sizeof(DeformJob)); }

    static void run(VkCommandBuffer cmd, const vk::Pipeline& p, VkDescriptorSet set, const ScenePush& push) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.layout, 0, 1, &set, 0, nullptr);
        vkCmdPushConstants(cmd, p.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
        const std::uint32_t groups = (push.threads + 63) / 64;
        const std::uint32_t x = std::min<std::uint32_t>(groups, 65535);
        if (groups) vkCmdDispatch(cmd, x, (groups + x - 1) / x, 1);
    }

    // Grows `pool` to hold `count` elements (keeping what it has; waits for the device).
    Status reserve(Pool& pool, std::uint64_t count) {
        const VkDeviceSize need = std::max<std::uint64_t>(count, 1) * pool.stride;
        if (pool.buffer.buffer && pool.buffer.size >= need) return Status::ok();
        if (need > mCtx->limits().maxStorageBufferRange)
            return Status(ErrorCode::OutOfMemory, "DynamicScene: the scene's meshes need a " + std::to_string(need) +
                                                      "-byte buffer, more than this device's maxStorageBufferRange (" +
                                                      std::to_string(mCtx->limits().maxStorageBufferRange) + ")");
        const VkDeviceSize size = std::min<VkDeviceSize>(std::max<VkDeviceSize>({need, 2 * pool.buffer.size, 4096}),
                                                         std::max<VkDeviceSize>(need, mCtx->limits().maxStorageBufferRange));
        auto grown = vk::createBuffer(*mCtx, size, vk::MemoryKind::Device);
        if (!grown) return grown.status();
        if (pool.buffer.buffer) {
            vkDeviceWaitIdle(mCtx->device());  // frames in flight may read the old buffer
            const VkBufferCopy c{0, 0, pool.used * pool.stride};
            if (c.size)
                if (Status s = vk::runOnBuilderQueue(*mBuilder, [&](VkCommandBuffer cmd) { vkCmdCopyBuffer(cmd, pool.buffer.buffer, grown->buffer, 1, &c); });
                    !s) {
                    vk::destroyBuffer(*mCtx, *grown);
                    return s;
                }
            vk::destroyBuffer(*mCtx, pool.buffer);
        }
        pool.buffer = *grown;
        mSetsDirty = true;
        return Status::ok();
    }

    // `count` elements from `data` (or left unwritten when null) at the pool's end, at an index
    // that is a multiple of `align` (or at `at` when given): returns their first index.
    Result<std::uint64_t> append(Pool& pool, const void* data, std::uint64_t count, std::uint64_t align,
                                 std::uint64_t at = ~std::uint64_t(0)) {
        const std::uint64_t base = at != ~std::uint64_t(0) ? at : (pool.used + align - 1) / align * align;
        if (base + count > 0xFFFFFFFFull) return Status(ErrorCode::OutOfMemory, "DynamicScene: more than 2^32 elements in a pool");
        if (Status s = reserve(pool, base + count); !s) return s;
        pool.used = std::max(pool.used, base + count);
        if (data && count)
            if (Status s = upload(pool, base, data, count); !s) return s;
        return base;
    }

    // Writes `count` elements at index `base` through a staging copy on the builder's queue.
    Status upload(Pool& pool, std::uint64_t base, const void* data, std::uint64_t count) {
        const VkDeviceSize bytes = count * pool.stride;
        auto staging = vk::createBuffer(*mCtx, bytes, vk::MemoryKind::HostVisible);
        if (!staging) return staging.status();
        std::memcpy(staging->mapped, data, bytes);
        Status s = vk::runOnBuilderQueue(*mBuilder, [&](VkCommandBuffer cmd) {
            const VkBufferCopy c{0, base * pool.stride, bytes};
            vkCmdCopyBuffer(cmd, staging->buffer, pool.buffer.buffer, 1, &c);
        });
        vk::destroyBuffer(*mCtx, *staging);
        return s;
    }

    // The subdivision meshes write into the points pool (moved when it grows; setOutput skips an
    // evaluator whose output is unchanged, so frames in flight keep valid sets).
    void bindSubdivOutputs() {
        for (const GpuMesh& g : mMeshes)
            if (g.subdiv) g.subdiv->setOutput(mPoints.buffer.buffer, VkDeviceSize(g.pointBase) * 12);
    }

    // Job tables for `instances` instances: a host ring and the device copies the passes read.
    Status ensureJobs(std::uint64_t instances) {
        if (instances <= mJobCap) return Status::ok();
        const std::uint64_t cap = std::max<std::uint64_t>({instances, 2 * mJobCap, 16});
        if (mJobStaging.buffer) vkDeviceWaitIdle(mCtx->device());
        for (vk::Buffer* b : {&mJobStaging, &mAssembleJobs, &mDeformJobs}) vk::destroyBuffer(*mCtx, *b);
        mJobCap = cap;
        auto st = vk::createBuffer(*mCtx, jobSlotBytes() * mRing, vk::MemoryKind::HostVisible);
        auto as = vk::createBuffer(*mCtx, cap * sizeof(AssembleJob), vk::MemoryKind::Device);
        auto de = vk::createBuffer(*mCtx, cap * sizeof(DeformJob), vk::MemoryKind::Device);
        if (!st || !as || !de) {
            for (auto* r : {&st, &as, &de})
                if (*r) vk::destroyBuffer(*mCtx, **r);
            mJobCap = 0;
            return !st ? st.status() : !as ? as.status() : de.status();
        }
        mJobStaging = *st;
        mAssembleJobs = *as;
        mDeformJobs = *de;
        mSetsDirty = true;
        return Status::ok();
    }

    // The joint matrices' host ring: one copy of the matrices pool per frame in flight.
    Status ensureMatrixStaging() {
        const VkDeviceSize slotBytes = mMatrices.buffer.size;
        if (mMatrixStaging.buffer && mMatrixStagingSlot >= slotBytes) return Status::ok();
        if (mMatrixStaging.buffer) vkDeviceWaitIdle(mCtx->device());
        vk::destroyBuffer(*mCtx, mMatrixStaging);
        auto st = vk::createBuffer(*mCtx, slotBytes * mRing, vk::MemoryKind::HostVisible);
        if (!st) {
            mMatrixStagingSlot = 0;
            return st.status();
        }
        mMatrixStaging = *st;
        mMatrixStagingSlot = slotBytes;
        return Status::ok();
    }

    // The two passes' descriptor sets, rewritten when a buffer they name changed.
    Status writeSets() {
        for (Pool* p : pools())
            if (Status s = reserve(*p, p->used); !s) return s;  // every pool exists (a 4 KiB one at least)
        if (Status s = ensureJobs(1); !s) return s;
        bindSubdivOutputs();
        if (mPool == VK_NULL_HANDLE) {
            VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 11};
            VkDescriptorPoolCreateInfo pi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
            pi.maxSets = 2;
            pi.poolSizeCount = 1;
            pi.pPoolSizes = &ps;
            if (VkResult r = vkCreateDescriptorPool(mCtx->device(), &pi, nullptr, &mPool); r != VK_SUCCESS) {
                mPool = VK_NULL_HANDLE;
                return vk::vkStatus(r, "vkCreateDescriptorPool");
            }
            const VkDescriptorSetLayout layouts[2] = {mAssemble.setLayout, mDeform.setLayout};
            VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
            ai.descriptorPool = mPool;
            ai.descriptorSetCount = 2;
            ai.pSetLayouts = layouts;
            VkDescriptorSet sets[2];
            if (VkResult r = vkAllocateDescriptorSets(mCtx->device(), &ai, sets); r != VK_SUCCESS) return vk::vkStatus(r, "vkAllocateDescriptorSets");
            mAssembleSet = sets[0];
            mDeformSet = sets[1];
        }
        // Every frame that named the old buffers is idle: each pool growth waited for the device.
        std::vector<VkDescriptorBufferInfo> infos;
        infos.reserve(11);
        std::vector<VkWriteDescriptorSet> writes;
        auto write = [&](VkDescriptorSet set, std::initializer_list<VkBuffer> bufs) {
            std::uint32_t b = 0;
            for (VkBuffer buf : bufs) {
                infos.push_back({buf, 0, VK_WHOLE_SIZE});
                VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
                w.dstSet = set;
                w.dstBinding = b++;
                w.descriptorCount = 1;
                w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
                w.pBufferInfo = &infos.back();
                writes.push_back(w);
            }
        };
        write(mAssembleSet, {mWorld.buffer, mPoints.buffer.buffer, mSkinnedOut.buffer.buffer, mIndices.buffer.buffer, mAssembleJobs.buffer});
        write(mDeformSet, {mBind.buffer.buffer, mJoints.buffer.buffer, mWeights.buffer.buffer, mMatrices.buffer.buffer,
                           mSkinnedOut.buffer.buffer, mDeformJobs.buffer});
        vkUpdateDescriptorSets(mCtx->device(), std::uint32_t(writes.size()), writes.data(), 0, nullptr);
        mSetsDirty = false;
        return Status::ok();
    }

    std::unique_ptr<Builder> mBuilder;
    std::shared_ptr<vk::Context> mCtx;
    vk::Pipeline mAssemble, mDeform;
    std::vector<GpuMesh> mMeshes;
    std::vector<GpuSkinned> mSkinned;
    Pool mPoints, mBind, mJoints, mWeights, mIndices, mMatrices, mSkinnedOut;
    vk::Buffer mWorld;
    vk::Buffer mMatrixStaging;            // mRing copies of the matrices pool (host-visible)
    VkDeviceSize mMatrixStagingSlot = 0;  // bytes per copy
    vk::Buffer mJobStaging;               // mRing slots of mJobCap assemble jobs, then mJobCap deform jobs
    vk::Buffer mAssembleJobs, mDeformJobs;
    std::uint64_t mJobCap = 0, mInstances = 0;
    std::uint32_t mRing = 2;   // the builder's frames in flight
    std::uint64_t mFrame = 0;  // frames deformed (selects the ring copy)
    VkDescriptorPool mPool = VK_NULL_HANDLE;
    VkDescriptorSet mAssembleSet = VK_NULL_HANDLE, mDeformSet = VK_NULL_HANDLE;
    bool mSetsDirty = true;
};

}  // namespace

Result<std::unique_ptr<SceneBackend>> makeVulkanSceneBackend(std::unique_ptr<Builder> b) {
    auto backend = std::make_unique<VulkanSceneBackend>(std::move(b));
    if (Status s = backend->init(); !s) return s;
    return std::unique_ptr<SceneBackend>(std::move(backend));
}

}  // namespace bvx::detail
