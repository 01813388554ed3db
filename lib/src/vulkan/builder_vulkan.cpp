// The Vulkan backend behind the Builder interface: records the frame's stages (setup, coarse,
// bricks, fine) into one command buffer, submits, waits, and grows buffers when a count overflows.
#include <algorithm>
#include <chrono>
#include <cstring>

#include "brickvox/builder.h"
#include "core/gather.h"
#include "vulkan/builder_device.h"
#include "vulkan/context.h"
#include "vulkan/frame.h"
#include "vulkan/pipelines.h"

namespace bvx::vk {

namespace {

constexpr std::uint32_t kMaxGroups = 65535;

// Between the frame's passes: every earlier write visible to every later read, write or indirect read.
void computeBarrier(VkCommandBuffer cmd) {
    memoryBarrier(cmd, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT,
                  VK_PIPELINE_STAGE_ALL_COMMANDS_BIT,
                  VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT |
                      VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_INDIRECT_COMMAND_READ_BIT);
}

// Dispatches `groups` workgroups split over x and y (the shaders linearize them).
void dispatchLinear(VkCommandBuffer cmd, std::uint64_t groups) {
    if (groups == 0) return;
    const std::uint32_t x = std::uint32_t(std::min<std::uint64_t>(groups, kMaxGroups));
    const std::uint32_t y = std::uint32_t((groups + x - 1) / x);
    vkCmdDispatch(cmd, x, y, 1);
}

std::uint64_t groupsFor(std::uint64_t items, std::uint64_t perGroup) { return (items + perGroup - 1) / perGroup; }

class VulkanBuilder final : public Builder {
public:
    ~VulkanBuilder() override {
        if (!mCtx) return;
        vkDeviceWaitIdle(mCtx->device());
        for (auto& f : mFrames) f.destroy(*mCtx);
        destroyBuffer(*mCtx, mStaging);
        if (mPool) vkDestroyDescriptorPool(mCtx->device(), mPool, nullptr);
        if (mQueries) vkDestroyQueryPool(mCtx->device(), mQueries, nullptr);
        mPipelines.destroy(*mCtx);
        mSubmitter.reset();
    }

    Status init(const BuilderDesc& d) {
        mDesc = d;
        auto ctx = Context::create(d.vulkan);
        if (!ctx) return ctx.status();
        mCtx = *ctx;
        auto sub = Submitter::create(mCtx);
        if (!sub) return sub.status();
        mSubmitter = std::move(*sub);
        if (Status s = mPipelines.create(*mCtx); !s) return s;
        VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2 * (kFrameBindings + 12)};  // frame set + 3 scan sets, 2 frames
        VkDescriptorPoolCreateInfo pi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
        pi.maxSets = 8;
        pi.poolSizeCount = 1;
        pi.pPoolSizes = &ps;
        if (VkResult r = vkCreateDescriptorPool(mCtx->device(), &pi, nullptr, &mPool); r != VK_SUCCESS)
            return Status(ErrorCode::DeviceError, "vkCreateDescriptorPool: " + resultString(r));
        std::uint32_t families = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(mCtx->physicalDevice(), &families, nullptr);
        std::vector<VkQueueFamilyProperties> fp(families);
        vkGetPhysicalDeviceQueueFamilyProperties(mCtx->physicalDevice(), &families, fp.data());
        if (mCtx->queueFamily() < families && fp[mCtx->queueFamily()].timestampValidBits > 0) {
            VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
            qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
            qi.queryCount = kStamps;
            if (vkCreateQueryPool(mCtx->device(), &qi, nullptr, &mQueries) != VK_SUCCESS) mQueries = VK_NULL_HANDLE;
        }
        return Status::ok();
    }

    Status build(std::span<const MeshView> meshes, const GridSpec& spec) override {
        const auto start = std::chrono::steady_clock::now();
        Result<GridDesc> grid = resolveGrid(spec, meshes);
        if (!grid) return grid.status();
        std::uint64_t total = 0;
        if (Status s = detail::checkMeshViews(meshes, total); !s) return s;
        FrameResources* f = nullptr;
        if (Status s = prepare(total, cellCount(*grid), f); !s) return s;
        // Gather every triangle into the upload buffer; non-finite ones too: the setup shader
        // rejects them, as it must for device-side input.
        auto* in = static_cast<std::uint8_t*>(f->buffers[kInTris].mapped);
        std::uint32_t n = 0;
        Status gs = detail::forEachTriangle(meshes, [&](const glm::vec3 p[3], const MeshView& m, std::size_t t, bool) {
            TriRecord r;  // same 48-byte shape as InTri: p0, meshId, p1, primId, p2, instanceId
            r.v0 = p[0];
            r.e1 = p[1];
            r.e2 = p[2];
            r.meshId = m.meshId;
            r.primId = std::uint32_t(t);
            r.instanceId = m.instanceId;
            std::memcpy(in + std::size_t(n++) * sizeof r, &r, sizeof r);
        });
        if (!gs) return gs;
        return run(*f, *grid, n, nullptr, start);
    }

    // Device-side input (DynamicScene): `record` writes `triCount` InTri records into the given
    // buffer from GPU work recorded into the build's command buffer, before the setup stage; no
    // host round trip, except one extra submit to read the bounds when the grid is fitted.
    Status buildDevice(std::uint32_t triCount, const RecordInput& record, const GridSpec& spec) {
        const auto start = std::chrono::steady_clock::now();
        GridDesc grid{};
        FrameResources* f = nullptr;
        if (!spec.fitted) {
            if (Status s = validateGrid(spec.explicitGrid); !s) return s;
            grid = spec.explicitGrid;
            if (Status s = prepare(triCount, cellCount(grid), f); !s) return s;
            return run(*f, grid, triCount, &record, start);
        }
        if (Status s = prepare(triCount, std::max<std::uint64_t>(mCaps.cells, 1), f); !s) return s;
        Result<Bounds> b = deviceBounds(*f, triCount, record);
        if (!b) return b.status();
        Result<GridDesc> g = fitGrid(*b, spec.resolution);
        if (!g) return g.status();
        if (Status s = prepare(triCount, cellCount(*g), f); !s) return s;
        return run(*f, *g, triCount, nullptr, start);  // the input is already in inTris
    }

    const std::shared_ptr<Context>& contextRef() const { return mCtx; }
    VkCommandBuffer beginCommands() { return mSubmitter->begin(); }
    Status submitCommands() { return mSubmitter->submitAndWait(); }

    const Brickmap& result() const override {
        if (!mDownloaded && mCurrent >= 0) {
            Status s = const_cast<VulkanBuilder*>(this)->download();
            if (!s) mResult = Brickmap{};
        }
        return mResult;
    }
    const BuildStats& stats() const override { return mStats; }
    Backend backend() const override { return Backend::Vulkan; }
    const VulkanBrickmapBuffers* vulkanBuffers() const override { return mCurrent >= 0 ? &mBuffers : nullptr; }
    std::string deviceName() const override { return mCtx ? mCtx->deviceName() : "none"; }
    const std::shared_ptr<Context>& context() const { return mCtx; }  // for builderContext()

private:
    // Sizes the frame that the next build writes for `triangles` input triangles and `cells`.
    Status prepare(std::uint64_t triangles, std::uint64_t cells, FrameResources*& out) {
        FrameResources& f = mFrames[mCurrent < 0 ? 0 : 1 - mCurrent];
        // Capacities are the builder's (both frames grow together); sizes follow the frame.
        FrameSizes& sizes = mCaps;
        sizes.triangles = std::max<std::uint64_t>(triangles, 1);
        sizes.cells = cells;
        if (sizes.cellCap == 0) sizes.cellCap = mDesc.initialCellEntries ? mDesc.initialCellEntries : std::max<std::uint64_t>(4096, 8 * triangles);
        if (sizes.brickCap == 0) sizes.brickCap = mDesc.initialBricks ? mDesc.initialBricks : std::max<std::uint64_t>(64, std::min<std::uint64_t>(cells, 2 * triangles + 64));
        if (sizes.subCap == 0) sizes.subCap = mDesc.initialSubCellEntries ? mDesc.initialSubCellEntries : 4 * sizes.cellCap;
        if (Status s = f.ensure(*mCtx, mPipelines, mPool, sizes); !s) return s;
        out = &f;
        return Status::ok();
    }

    // Runs the device input and the bounds pass; returns the bounds of the finite triangles
    // (the same set as computeBounds on the CPU).
    Result<Bounds> deviceBounds(FrameResources& f, std::uint32_t n, const RecordInput& record) {
        VkCommandBuffer cmd = mSubmitter->begin();
        std::uint32_t init[6] = {0xFFFFFFFFu, 0xFFFFFFFFu, 0xFFFFFFFFu, 0, 0, 0};
        vkCmdUpdateBuffer(cmd, f.buffers[kCounters].buffer, kCntBounds * 4, sizeof init, init);
        computeBarrier(cmd);
        record(cmd, f.buffers[kInTris].buffer);
        computeBarrier(cmd);
        FramePush push{};
        push.triCount = n;
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, mPipelines.bounds.pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, mPipelines.bounds.layout, 0, 1, &f.frameSet, 0, nullptr);
        vkCmdPushConstants(cmd, mPipelines.bounds.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
        dispatchLinear(cmd, groupsFor(n, 64));
        memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
        if (Status s = mSubmitter->submitAndWait(); !s) return s;
        const auto* c = static_cast<const std::uint32_t*>(f.buffers[kCounters].mapped) + kCntBounds;
        auto decode = [](std::uint32_t k) {  // inverse of the ordered-uint key in bounds.comp
            std::uint32_t bits = (k & 0x80000000u) ? (k & 0x7FFFFFFFu) : ~k;
            float x;
            std::memcpy(&x, &bits, 4);
            return x;
        };
        Bounds b;
        if (c[0] == 0xFFFFFFFFu) return b;  // no finite triangle
        b.lo = glm::vec3(decode(c[0]), decode(c[1]), decode(c[2]));
        b.hi = glm::vec3(decode(c[3]), decode(c[4]), decode(c[5]));
        return b;
    }

    // Runs the frame (with `pre` recorded ahead of setup when given), grows capacities and
    // rebuilds on overflow, and publishes the result.
    Status run(FrameResources& f, const GridDesc& grid, std::uint32_t n, const RecordInput* pre,
               std::chrono::steady_clock::time_point start) {
        BuildStats st;
        st.inputTriangles = n;
        for (int attempt = 0;; ++attempt) {
            if (Status s = runFrame(f, grid, n, attempt == 0 ? pre : nullptr); !s) return s;
            const auto* c = static_cast<const std::uint32_t*>(f.buffers[kCounters].mapped);
            const std::uint64_t entries = c[kCntCellEntries], bricks = c[kCntBricks], subs = c[kCntSubEntries];
            FrameSizes& grow = mCaps;
            std::string note;
            auto check = [&](std::uint64_t need, std::uint64_t& cap, const char* name) {
                if (need <= cap) return;
                const std::uint64_t next = need + need / 4 + 64;
                note += std::string(note.empty() ? "" : ", ") + name + " " + std::to_string(cap) + " -> " + std::to_string(next);
                cap = next;
            };
            const std::uint64_t oldCellCap = grow.cellCap;
            check(entries, grow.cellCap, "cellEntries");
            check(bricks, grow.brickCap, "bricks");
            // Sub-cell counts are only complete when cells and bricks fitted; otherwise scale the
            // sub-cell capacity with the entry capacity, so the next attempt likely fits.
            if (note.empty()) check(subs, grow.subCap, "subCellEntries");
            else if (grow.cellCap > oldCellCap) grow.subCap = std::max(grow.subCap, grow.subCap * grow.cellCap / oldCellCap);
            if (note.empty()) {
                f.grid = grid;
                f.triangles = n;
                f.cellEntries = std::uint32_t(entries);
                f.bricks = std::uint32_t(bricks);
                f.subEntries = std::uint32_t(subs);
                st.clippedTriangles = c[kCntClipped];
                st.outsideTriangles = c[kCntOutside];
                st.occupiedSubCells = c[kCntSubCells];
                st.rejectedTriangles = c[kCntRejected];
                st.acceptedTriangles = n - c[kCntRejected];
                break;
            }
            st.capacityRebuilds++;
            st.capacityNote += (st.capacityNote.empty() ? "" : "; ") + note;
            if (Status s = f.ensure(*mCtx, mPipelines, mPool, grow); !s) return s;
            if (!mDesc.rebuildOnOverflow)
                return Status(ErrorCode::OutOfMemory, "capacity exceeded (" + note + "); buffers grown for the next build");
            if (attempt >= 3) return Status(ErrorCode::DeviceError, "capacities did not converge: " + note);
        }
        mCurrent = int(&f - mFrames);
        mDownloaded = false;
        fillStats(st, f);
        st.hostMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        mStats = std::move(st);
        fillBuffers(f);
        return Status::ok();
    }

    static constexpr std::uint32_t kStamps = 5;

    void stamp(VkCommandBuffer cmd, std::uint32_t i) {
        if (mQueries) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, mQueries, i);
    }

    // Exclusive scan of up to n elements (fewer with countSlot: see shaders/scan.comp).
    void scan(VkCommandBuffer cmd, VkDescriptorSet set, std::uint64_t n, std::uint32_t totalSlot,
              std::uint32_t countSlot = kNoSlot, std::uint32_t countScale = 1) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, mPipelines.scan.pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, mPipelines.scan.layout, 0, 1, &set, 0, nullptr);
        const std::uint64_t groups = groupsFor(n, 1024);
        for (std::uint32_t mode = 0; mode < 3; ++mode) {
            ScanPush p{std::uint32_t(n), mode, countSlot, countScale, totalSlot};
            vkCmdPushConstants(cmd, mPipelines.scan.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof p, &p);
            if (mode == 1) vkCmdDispatch(cmd, 1, 1, 1);
            else dispatchLinear(cmd, groups);
            computeBarrier(cmd);
        }
    }

    // Without sorting the unsorted lists are the result (copied whole: their length is on the GPU).
    void copyUnsorted(VkCommandBuffer cmd, FrameResources& f, FrameBinding from, FrameBinding to, std::uint64_t cap) {
        VkBufferCopy c{0, 0, cap * 4};
        vkCmdCopyBuffer(cmd, f.buffers[from].buffer, f.buffers[to].buffer, 1, &c);
        computeBarrier(cmd);
    }

    Status runFrame(FrameResources& f, const GridDesc& g, std::uint32_t n, const RecordInput* pre) {
        const FrameSizes& cap = f.capacity;
        FramePush push{};
        for (int i = 0; i < 3; ++i) {
            push.origin[i] = g.origin[i];
            push.dims[i] = g.dims[i];
        }
        push.cellSize = g.cellSize;
        push.scale = float(double(4 * layout::BVX_LATTICE) / double(g.cellSize));  // = detail::snapParams
        push.triCount = n;
        push.cellCap = std::uint32_t(cap.cellCap);
        push.brickCap = std::uint32_t(cap.brickCap);
        push.subCap = std::uint32_t(cap.subCap);
        push.cells = std::uint32_t(cap.cells);
        auto& B = f.buffers;

        VkCommandBuffer cmd = mSubmitter->begin();
        if (mQueries) vkCmdResetQueryPool(cmd, mQueries, 0, kStamps);
        std::uint32_t counters[kCounterSlots] = {};
        counters[1] = counters[2] = 1;  // indirect y, z of the big-triangle passes
        vkCmdUpdateBuffer(cmd, B[kCounters].buffer, 0, sizeof counters, counters);
        vkCmdFillBuffer(cmd, B[kCellCount].buffer, 0, VK_WHOLE_SIZE, 0);
        vkCmdFillBuffer(cmd, B[kBrickMask].buffer, 0, VK_WHOLE_SIZE, 0);
        vkCmdFillBuffer(cmd, B[kSubCount].buffer, 0, VK_WHOLE_SIZE, 0);
        computeBarrier(cmd);
        if (pre) {
            (*pre)(cmd, B[kInTris].buffer);
            computeBarrier(cmd);
        }
        stamp(cmd, 0);

        // indirect: byte offset of (x, y, z) in the counters buffer, or -1 for a direct dispatch.
        auto run = [&](const Pipeline& p, std::uint32_t mode, std::uint64_t groups, long indirect = -1) {
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
            vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.layout, 0, 1, &f.frameSet, 0, nullptr);
            push.mode = mode;
            vkCmdPushConstants(cmd, p.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
            if (indirect >= 0) vkCmdDispatchIndirect(cmd, B[kCounters].buffer, VkDeviceSize(indirect));
            else dispatchLinear(cmd, groups);
            computeBarrier(cmd);
        };
        const std::uint64_t triGroups = groupsFor(n, 64), cellGroups = groupsFor(cap.cells, 64);
        // setup
        run(mPipelines.setup, 0, triGroups);
        stamp(cmd, 1);
        // coarse: count -> scan -> fill -> sort
        run(mPipelines.coarseCount, 0, triGroups);
        run(mPipelines.coarseCount, 1, 0, kCntBigGroups * 4);
        scan(cmd, f.scanSets[0], cap.cells, kCntCellEntries);
        run(mPipelines.bricks, 2, 1);  // dispatch size of the per-entry passes
        VkBufferCopy cc{0, 0, cap.cells * 4};
        vkCmdCopyBuffer(cmd, B[kCellTriBegin].buffer, B[kCellCursor].buffer, 1, &cc);
        computeBarrier(cmd);
        run(mPipelines.coarseFill, 0, triGroups);
        run(mPipelines.coarseFill, 1, 0, kCntBigGroups * 4);
        if (mDesc.sortLists) run(mPipelines.sort, 0, 0, kCntFineGroups * 4);
        else copyUnsorted(cmd, f, kCellTrisUnsorted, kCellTris, cap.cellCap);
        stamp(cmd, 2);
        // bricks: occupied flags -> scan -> ids
        run(mPipelines.bricks, 0, cellGroups);
        scan(cmd, f.scanSets[1], cap.cells, kCntBricks);
        run(mPipelines.bricks, 1, cellGroups);
        stamp(cmd, 3);
        // fine: count -> scan -> fill -> sort
        const std::uint64_t subs = cap.brickCap * kBrickCells;
        run(mPipelines.fineCount, 0, 0, kCntFineGroups * 4);
        scan(cmd, f.scanSets[2], subs, kCntSubEntries, kCntBricks, kBrickCells);
        run(mPipelines.bricks, 3, 1);
        run(mPipelines.fineFill, 0, 0, kCntFineGroups * 4);
        if (mDesc.sortLists) run(mPipelines.sort, 1, 0, kCntSortGroups * 4);
        else copyUnsorted(cmd, f, kBrickTrisUnsorted, kBrickTris, cap.subCap);
        stamp(cmd, 4);
        // The totals are in the counters buffer (scans wrote them): make them visible to the host.
        memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
        return mSubmitter->submitAndWait();
    }

    void fillStats(BuildStats& st, const FrameResources& f) {
        st.occupiedCells = st.bricks = f.bricks;
        st.cellEntries = f.cellEntries;
        st.subCellEntries = f.subEntries;
        st.bytes = sizeof(GridDesc) + std::uint64_t(cellCount(f.grid)) * 8 + 4 + std::uint64_t(f.cellEntries) * 4 +
                   std::uint64_t(f.bricks) * (4 + 8 + 64 * 4) + 4 + std::uint64_t(f.subEntries) * 4 + std::uint64_t(f.triangles) * 48;
        if (mQueries) {
            std::uint64_t ts[kStamps];
            if (vkGetQueryPoolResults(mCtx->device(), mQueries, 0, kStamps, sizeof ts, ts, sizeof ts[0],
                                      VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT) == VK_SUCCESS) {
                const double period = mCtx->limits().timestampPeriod * 1e-6;  // ns -> ms
                const char* names[] = {"setup", "coarse", "bricks", "fine"};
                for (int i = 0; i < 4; ++i) st.stages.push_back({names[i], double(ts[i + 1] - ts[i]) * period});
            }
        }
        for (const auto& s : st.stages) st.totalMs += s.ms;
    }

    void fillBuffers(const FrameResources& f) {
        auto range = [&](FrameBinding b, VkDeviceSize bytes) { return VulkanBufferRange{f.buffers[b].buffer, 0, bytes}; };
        const std::uint64_t cells = cellCount(f.grid);
        mBuffers.grid = f.grid;
        mBuffers.bricks = f.bricks;
        mBuffers.cellEntries = f.cellEntries;
        mBuffers.subCellEntries = f.subEntries;
        mBuffers.triangles = f.triangles;
        mBuffers.cellBrick = range(kCellBrick, cells * 4);
        mBuffers.cellTriBegin = range(kCellTriBegin, (cells + 1) * 4);
        mBuffers.cellTris = range(kCellTris, std::uint64_t(f.cellEntries) * 4);
        mBuffers.brickCell = range(kBrickCell, std::uint64_t(f.bricks) * 4);
        mBuffers.brickMask = range(kBrickMask, std::uint64_t(f.bricks) * 8);
        mBuffers.brickTriBegin = range(kBrickTriBegin, (std::uint64_t(f.bricks) * kBrickCells + 1) * 4);
        mBuffers.brickTris = range(kBrickTris, std::uint64_t(f.subEntries) * 4);
        mBuffers.triangleRecords = range(kTriangles, std::uint64_t(f.triangles) * 48);
    }

    // Copies the current frame's result buffers to mResult through one staging buffer.
    Status download() {
        const FrameResources& f = mFrames[mCurrent];
        const VulkanBufferRange* parts[] = {&mBuffers.cellBrick, &mBuffers.cellTriBegin, &mBuffers.cellTris, &mBuffers.brickCell,
                                            &mBuffers.brickMask, &mBuffers.brickTriBegin, &mBuffers.brickTris, &mBuffers.triangleRecords};
        VkDeviceSize total = 0, offsets[8];
        for (int i = 0; i < 8; ++i) {
            offsets[i] = total;
            total += (parts[i]->size + 15) / 16 * 16;
        }
        if (!mStaging.buffer || mStaging.size < total) {
            destroyBuffer(*mCtx, mStaging);
            auto r = createBuffer(*mCtx, std::max<VkDeviceSize>(total, 16), MemoryKind::HostVisible);
            if (!r) return r.status();
            mStaging = *r;
        }
        VkCommandBuffer cmd = mSubmitter->begin();
        for (int i = 0; i < 8; ++i) {
            if (parts[i]->size == 0) continue;
            VkBufferCopy c{parts[i]->offset, offsets[i], parts[i]->size};
            vkCmdCopyBuffer(cmd, parts[i]->buffer, mStaging.buffer, 1, &c);
        }
        memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
        if (Status s = mSubmitter->submitAndWait(); !s) return s;
        const auto* base = static_cast<const std::uint8_t*>(mStaging.mapped);
        auto take = [&](auto& vec, int i) {
            using T = typename std::remove_reference_t<decltype(vec)>::value_type;
            vec.resize(parts[i]->size / sizeof(T));
            if (!vec.empty()) std::memcpy(vec.data(), base + offsets[i], vec.size() * sizeof(T));
        };
        Brickmap m;
        m.grid = f.grid;
        take(m.cellBrick, 0);
        take(m.cellTriBegin, 1);
        take(m.cellTris, 2);
        take(m.brickCell, 3);
        take(m.brickMask, 4);
        take(m.brickTriBegin, 5);
        take(m.brickTris, 6);
        take(m.triangles, 7);
        mResult = std::move(m);
        mDownloaded = true;
        return Status::ok();
    }

    BuilderDesc mDesc;
    std::shared_ptr<Context> mCtx;
    std::unique_ptr<Submitter> mSubmitter;
    Pipelines mPipelines;
    VkDescriptorPool mPool = VK_NULL_HANDLE;
    VkQueryPool mQueries = VK_NULL_HANDLE;
    FrameResources mFrames[2];
    FrameSizes mCaps;   // requested sizes: list and brick capacities only ever grow
    int mCurrent = -1;  // frame holding the last good result; the next build writes the other
    Buffer mStaging;
    BuildStats mStats;
    VulkanBrickmapBuffers mBuffers;
    mutable Brickmap mResult;
    mutable bool mDownloaded = false;
};

}  // namespace

Result<std::unique_ptr<Builder>> createVulkanBuilder(const BuilderDesc& d) {
    auto b = std::make_unique<VulkanBuilder>();
    if (Status s = b->init(d); !s) return s;
    return std::unique_ptr<Builder>(std::move(b));
}

std::shared_ptr<Context> builderContext(const Builder& b) {
    // VulkanBuilder is the only Backend::Vulkan implementation of Builder.
    return b.backend() == Backend::Vulkan ? static_cast<const VulkanBuilder&>(b).context() : nullptr;
}

}  // namespace bvx::vk

namespace bvx::vk {

Status buildFromDevice(Builder& b, std::uint32_t triCount, const RecordInput& record, const GridSpec& spec) {
    auto* vb = dynamic_cast<VulkanBuilder*>(&b);
    if (!vb) return Status(ErrorCode::InvalidArgument, "buildFromDevice needs a builder created with Backend::Vulkan");
    return vb->buildDevice(triCount, record, spec);
}

Status runOnBuilderQueue(Builder& b, const std::function<void(VkCommandBuffer)>& record) {
    auto* vb = dynamic_cast<VulkanBuilder*>(&b);
    if (!vb) return Status(ErrorCode::InvalidArgument, "runOnBuilderQueue needs a builder created with Backend::Vulkan");
    VkCommandBuffer cmd = vb->beginCommands();
    if (cmd == VK_NULL_HANDLE) return Status(ErrorCode::DeviceError, "the builder's command buffer is still in use");
    record(cmd);
    return vb->submitCommands();
}

}  // namespace bvx::vk
