// The Vulkan backend behind the Builder interface: a ring of frame slots; each frame is recorded
// (frame_record.cpp) into the engine's command buffer (record path) or into the builder's own,
// submitted and waited for (build()). Capacities are checked on the GPU; the host grows buffers
// from the counts a frame reports, read back without a wait.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include "brickvox/builder.h"
#include "brickvox/vulkan_frame.h"
#include "core/gather.h"
#include "core/grid_scan.h"
#include "core/guard.h"
#include "vulkan/builder_device.h"
#include "vulkan/context.h"
#include "vulkan/frame.h"
#include "vulkan/frame_record.h"
#include "vulkan/pipelines.h"

namespace bvx::vk {

using namespace layout;

namespace {

// Occupied sub-cells subTriBegin holds: the shaders' subCellCap() (frame.glsl).
std::uint64_t subCellCap(const FrameSizes& c) { return std::min(c.brickCap * kBrickCells, c.subCap); }

std::string statusText(std::uint32_t status) {
    std::string s;
    auto add = [&](std::uint32_t bit, const char* what) {
        if (status & bit) s += std::string(s.empty() ? "" : ", ") + what;
    };
    add(BVX_STATUS_CELLS, "grid cells");
    add(BVX_STATUS_CELL_ENTRIES, "cell entries");
    add(BVX_STATUS_BRICKS, "bricks");
    add(BVX_STATUS_SUB_ENTRIES, "sub-cell entries");
    add(BVX_STATUS_GRID, "invalid grid");
    add(BVX_STATUS_CLIPPED, "clipped triangles");
    add(BVX_STATUS_NODES, "tree nodes");
    add(BVX_STATUS_EXTENT, "triangle too large");
    return s;
}

// The frame's finite bounds from the bounds pass's ordered keys (grid.comp's decodeKey), for the
// host to name why an automatic grid failed exactly as the CPU backend does.
Bounds decodeBounds(const FrameInfo& info) {
    Bounds b;
    if (info.boundsKeys[0] == 0xFFFFFFFFu) return b;  // no finite triangle
    auto decode = [](std::uint32_t k) {
        const std::uint32_t bits = (k & 0x80000000u) ? (k & 0x7FFFFFFFu) : ~k;
        float v;
        std::memcpy(&v, &bits, 4);
        return v;
    };
    for (int i = 0; i < 3; ++i) {
        b.lo[i] = decode(info.boundsKeys[i]);
        b.hi[i] = decode(info.boundsKeys[3 + i]);
    }
    return b;
}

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
        if (d.framesInFlight < 2 || d.framesInFlight > 16)
            return Status(ErrorCode::InvalidArgument, "framesInFlight " + std::to_string(d.framesInFlight) + " is out of range 2..16");
        auto ctx = Context::create(d.vulkan);
        if (!ctx) return ctx.status();
        mCtx = *ctx;
        auto sub = Submitter::create(mCtx);
        if (!sub) return sub.status();
        mSubmitter = std::move(*sub);
        if (Status s = mPipelines.create(*mCtx); !s) return s;
        mFrames = std::vector<FrameResources>(d.framesInFlight);
        const std::uint32_t sets = d.framesInFlight * (1 + kScanSets);
        VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, d.framesInFlight * (BVX_FRAME_BINDINGS + 4 * kScanSets)};
        VkDescriptorPoolCreateInfo pi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
        pi.maxSets = sets;
        pi.poolSizeCount = 1;
        pi.pPoolSizes = &ps;
        if (VkResult r = vkCreateDescriptorPool(mCtx->device(), &pi, nullptr, &mPool); r != VK_SUCCESS)
            return vkStatus(r, "vkCreateDescriptorPool");
        std::uint32_t families = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(mCtx->physicalDevice(), &families, nullptr);
        std::vector<VkQueueFamilyProperties> fp(families);
        vkGetPhysicalDeviceQueueFamilyProperties(mCtx->physicalDevice(), &families, fp.data());
        mRecorder.consumerStages = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
        if (mCtx->queueFamily() < families) {
            const VkQueueFamilyProperties& q = fp[mCtx->queueFamily()];
            if (q.queueFlags & VK_QUEUE_GRAPHICS_BIT)
                mRecorder.consumerStages |= VK_PIPELINE_STAGE_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT;
            if (q.timestampValidBits > 0) {
                VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
                qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
                qi.queryCount = kStamps * d.framesInFlight;
                if (vkCreateQueryPool(mCtx->device(), &qi, nullptr, &mQueries) != VK_SUCCESS) mQueries = VK_NULL_HANDLE;
            }
        }
        mRecorder.ctx = mCtx.get();
        mRecorder.pipelines = &mPipelines;
        mRecorder.queries = mQueries;
        return Status::ok();
    }

    // ---- build(): record into the builder's own command buffer, submit, wait.
    Status build(std::span<const MeshView> meshes, const GridSpec& spec) override {
        return detail::guarded("Vulkan build", "; the previous result is kept", [&] { return buildChecked(meshes, spec); });
    }
    Status buildChecked(std::span<const MeshView> meshes, const GridSpec& spec) {
        const auto start = std::chrono::steady_clock::now();
        if (Status s = checkSpec(spec); !s) return s;
        std::uint64_t total = 0;
        if (Status s = detail::checkMeshViews(meshes, total); !s) return s;
        if (total > 0xFFFFFFFFull) return Status(ErrorCode::InvalidArgument, "more than 2^32 triangles in one frame");
        FrameInput in;
        in.triangles = std::uint32_t(total);
        in.upload = true;
        return buildSync(in, spec, start, &meshes);
    }

    // Device-side input written by `passes` into `external` (DynamicScene), built and waited for.
    Status buildExternal(std::uint32_t triCount, VkBuffer external, const ExternalPasses& passes, const GridSpec& spec) {
        return detail::guarded("Vulkan build", "; the previous result is kept", [&] { return buildExternalChecked(triCount, external, passes, spec); });
    }
    Status buildExternalChecked(std::uint32_t triCount, VkBuffer external, const ExternalPasses& passes, const GridSpec& spec) {
        const auto start = std::chrono::steady_clock::now();
        if (Status s = checkSpec(spec); !s) return s;
        FrameInput in;
        in.triangles = triCount;
        in.external = external;
        in.transfers = passes.transfers;
        in.pre = passes.compute;
        return buildSync(in, spec, start, nullptr);
    }

    // ---- the record path
    Result<VulkanRecordedFrame> record(VkCommandBuffer cmd, FrameInput in, const GridSpec& spec, std::span<const MeshView>* host) {
        return detail::guarded("recordBuild", "", [&] { return recordChecked(cmd, in, spec, host); });
    }
    Result<VulkanRecordedFrame> recordChecked(VkCommandBuffer cmd, FrameInput in, const GridSpec& spec, std::span<const MeshView>* host) {
        const auto start = std::chrono::steady_clock::now();
        if (cmd == VK_NULL_HANDLE) return Status(ErrorCode::InvalidArgument, "recordBuild: no command buffer");
        if (Status s = checkSpec(spec); !s) return s;
        const std::uint32_t slot = std::uint32_t(mFrameCounter % mFrames.size());
        FrameResources& f = mFrames[slot];
        if (f.pending) harvest(f, true);  // frame k - N: done, by the frames-in-flight contract
        if (Status s = prepare(f, in.triangles, spec); !s) return s;
        if (host)
            if (Status s = gatherHost(f, *host); !s) return s;
        if (Status s = mRecorder.record(cmd, f, slot, mFrameCounter, in, spec); !s) return s;
        f.pending = true;
        f.hostCounts = false;
        f.frameIndex = mFrameCounter++;
        f.triangles = in.triangles;
        publish(slot);
        mRecordHostMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        VulkanRecordedFrame r;
        r.frameIndex = f.frameIndex;
        r.slot = slot;
        r.frameInfo = {f.buffers[BVX_B_INFO].buffer, 0, sizeof(FrameInfo)};
        return r;
    }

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
    const std::shared_ptr<Context>& context() const { return mCtx; }
    std::uint32_t framesInFlight() const { return std::uint32_t(mFrames.size()); }

    // Reads every slot's guard bands back (waits for the device): the names of the buffers whose
    // guard band was written, empty when all are intact.
    Result<std::string> guardViolations() {
        vkDeviceWaitIdle(mCtx->device());
        std::string bad;
        for (std::size_t slot = 0; slot < mFrames.size(); ++slot) {
            FrameResources& f = mFrames[slot];
            if (f.guardsPending) continue;  // never recorded since its buffers were made
            for (std::uint32_t b = 0; b < BVX_FRAME_BINDINGS; ++b) {
                const Buffer& buf = f.buffers[b];
                if (!buf.buffer) continue;
                const VkDeviceSize off = std::max<VkDeviceSize>(16, bindingBytes(b, f.capacity)), bytes = (buf.size - off) / 4 * 4;
                if (!mStaging.buffer || mStaging.size < bytes) {
                    destroyBuffer(*mCtx, mStaging);
                    auto r = createBuffer(*mCtx, std::max<VkDeviceSize>(bytes, 4096), MemoryKind::HostVisible);
                    if (!r) return r.status();
                    mStaging = *r;
                }
                VkCommandBuffer cmd = mSubmitter->begin();
                if (!cmd) return Status(ErrorCode::DeviceError, "the builder's command buffer is still in use");
                VkBufferCopy c{off, 0, bytes};
                vkCmdCopyBuffer(cmd, buf.buffer, mStaging.buffer, 1, &c);
                memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
                if (Status s = mSubmitter->submitAndWait(); !s) return s;
                const auto* w = static_cast<const std::uint32_t*>(mStaging.mapped);
                for (VkDeviceSize i = 0; i < bytes / 4; ++i)
                    if (w[i] != kGuardWord) {
                        bad += (bad.empty() ? "" : ", ") + std::string(bindingName(b)) + " (slot " + std::to_string(slot) + ")";
                        break;
                    }
            }
        }
        return bad;
    }

    VkCommandBuffer beginCommands() { return mSubmitter->begin(); }
    Status submitCommands() { return mSubmitter->submitAndWait(); }

private:
    Status checkSpec(const GridSpec& spec) const {
        if (spec.automatic()) return Status::ok();  // the grid pass finds the grid, or marks the frame (BVX_STATUS_GRID)
        if (spec.anchored()) {
            if (!(spec.cellSize > 1e-30f) || !std::isfinite(spec.cellSize))
                return Status(ErrorCode::InvalidArgument, "grid: anchored cell size must be positive and finite");
            if (!std::isfinite(spec.anchor.x) || !std::isfinite(spec.anchor.y) || !std::isfinite(spec.anchor.z))
                return Status(ErrorCode::InvalidArgument, "grid: anchor is not finite");
            return Status::ok();
        }
        if (!spec.fitted) {
            if (Status s = validateGrid(spec.explicitGrid); !s) return s;
            return checkSnapRange(spec.explicitGrid, spec.explicitGrid.origin);
        }
        return fitGrid(Bounds{}, spec.resolution).status();  // the resolution's range
    }

    // Cell keys the coarse sort is recorded for (no buffer depends on them, only the sort's passes):
    // exact for fixed grids; for fitted ones the bound of the resolution, up to 2^21 keys (larger
    // grids start there and grow when a frame needs more); anchored and automatic grids start from a
    // guess and grow.
    std::uint64_t cellsFor(const GridSpec& spec) const {
        if (spec.automatic() || spec.anchored()) return std::max<std::uint64_t>(mCaps.cells, 1u << 15);
        if (!spec.fitted) return bvxKeySpace(spec.explicitGrid.dims);
        const std::uint32_t d = (spec.resolution + kBrickDim - 1) / kBrickDim + 1;
        return std::min<std::uint64_t>(bvxKeySpace(uvec3(d, d, d)), std::max<std::uint64_t>(mCaps.cells, 1u << 21));
    }

    // Sizes slot `f` for `triangles` and `spec` from the builder's capacities (which only grow).
    Status prepare(FrameResources& f, std::uint64_t triangles, const GridSpec& spec) {
        FrameSizes& c = mCaps;
        c.triangles = std::max<std::uint64_t>({c.triangles, triangles, 1});
        c.cells = std::max(c.cells, cellsFor(spec));
        // The first guesses stay within maxStorageBufferRange (the largest per-entry buffers: 8 bytes an
        // entry, 4 a sub-cell entry), so that a large scene starts from what the device can hold and
        // grows only where its counts need it (and are then refused, naming the buffer).
        const std::uint64_t maxRange = mCtx->limits().maxStorageBufferRange - kGuardBytes;
        if (c.cellCap == 0)
            c.cellCap = mDesc.initialCellEntries ? mDesc.initialCellEntries
                                                 : std::min<std::uint64_t>(std::max<std::uint64_t>(4096, 8 * triangles), maxRange / 8);
        if (c.brickCap == 0)
            // A guess that grows: a smaller brick capacity also means fewer sort passes (keys are sub-cells).
            c.brickCap = mDesc.initialBricks ? mDesc.initialBricks : std::max<std::uint64_t>(64, std::min<std::uint64_t>(c.cells, triangles / 8 + 1024));
        // Nodes follow the bricks (a tree typically has far fewer nodes than bricks; scattered
        // bricks need up to one per brick and level: that frame grows the nodes and is rebuilt).
        c.nodeCap = std::max(c.nodeCap, c.brickCap);
        if (c.clipCap == 0) c.clipCap = std::max<std::uint64_t>(256, triangles / 64);  // a guess that grows
        if (c.subCap == 0) c.subCap = mDesc.initialSubCellEntries ? mDesc.initialSubCellEntries : std::min(4 * c.cellCap, maxRange / 4);
        if (Status s = f.ensure(*mCtx, mPipelines, mPool, c); !s) return s;
        return Status::ok();
    }

    // Host meshes into the slot's persistently mapped upload buffer (InTri records).
    Status gatherHost(FrameResources& f, std::span<const MeshView> meshes) {
        const VkDeviceSize need = std::max<VkDeviceSize>(16, f.capacity.triangles * 48);
        if (!f.upload.buffer || f.upload.size < need) {
            destroyBuffer(*mCtx, f.upload);
            auto r = createBuffer(*mCtx, need, MemoryKind::HostVisible);
            if (!r) return r.status();
            f.upload = *r;
        }
        auto* out = static_cast<std::uint8_t*>(f.upload.mapped);
        std::uint32_t n = 0;
        // Non-finite triangles too: the setup shader rejects them, as it must for device-side input.
        return detail::forEachTriangle(meshes, [&](const glm::vec3 p[3], const MeshView& m, std::size_t t, bool) {
            TriRecord r;  // same 48-byte shape as InTri: p0, meshId, p1, primId, p2, instanceId
            r.v0 = p[0];
            r.v1 = p[1];
            r.v2 = p[2];
            r.meshId = m.meshId;
            r.primId = std::uint32_t(t);
            r.instanceId = m.instanceId;
            std::memcpy(out + std::size_t(n++) * sizeof r, &r, sizeof r);
        });
    }

    Status buildSync(FrameInput in, const GridSpec& spec, std::chrono::steady_clock::time_point start, std::span<const MeshView>* host) {
        // Any frame recorded through the record path must be complete before build() reuses a slot.
        const std::uint32_t slot = std::uint32_t(mCurrent < 0 ? 0 : (mCurrent + 1) % int(mFrames.size()));
        FrameResources& f = mFrames[slot];
        if (f.pending) harvest(f, true);
        std::uint32_t rebuilds = 0;
        std::string note;
        for (int attempt = 0;; ++attempt) {
            if (Status s = prepare(f, in.triangles, spec); !s) return s;
            if (host && (attempt == 0 || f.upload.size < f.capacity.triangles * 48))
                if (Status s = gatherHost(f, *host); !s) return s;
            VkCommandBuffer cmd = mSubmitter->begin();
            if (cmd == VK_NULL_HANDLE) return Status(ErrorCode::DeviceError, "the builder's command buffer is still in use");
            if (Status s = mRecorder.record(cmd, f, slot, mFrameCounter, in, spec); !s) {
                vkEndCommandBuffer(cmd);
                return s;
            }
            if (Status s = mSubmitter->submitAndWait(); !s) return s;
            f.pending = true;
            f.frameIndex = mFrameCounter++;
            f.triangles = in.triangles;
            const std::string grew = harvest(f, false);
            const std::uint32_t status = f.info.status;
            if ((status & BVX_STATUS_GRID) && spec.automatic()) {  // autoGrid's error (the only one an automatic grid has)
                const std::uint64_t accepted = f.triangles - std::min(f.triangles, f.info.rejected);
                return autoGridError(decodeBounds(f.info), f.memoryBudget, accepted);
            }
            if (status & BVX_STATUS_GRID) {
                // The CPU backend's own message where the host, from the same bounds, finds it.
                if (spec.fitted)
                    if (Result<GridDesc> g = fitGrid(decodeBounds(f.info), spec.resolution); !g) return g.status();
                if (spec.anchored())
                    if (Result<FrameGrid> g = anchorGrid(decodeBounds(f.info), spec.cellSize, spec.anchor); !g) return g.status();
                const bool exact = spec.anchored() && exactSnap(spec.cellSize, spec.anchor);
                const std::uint32_t maxDim = (exact ? BVX_MAX_SUBCELLS_PER_AXIS : BVX_MAX_SUBCELLS_INEXACT) / kBrickDim;
                const std::string range = spec.anchored() ? detail::snapRangeText(spec.cellSize, exact)
                                                          : "the snap's range: at most " + std::to_string(maxDim) + " cells";
                return Status(ErrorCode::InvalidArgument, "grid: the frame's " + std::string(spec.anchored() ? "anchored" : "fitted") +
                                                              " grid is invalid (" + range +
                                                              " along an axis; or bounds too far from the anchor)");
            }
            if (status & BVX_STATUS_EXTENT)
                return Status(ErrorCode::InvalidArgument,
                              "a triangle spans more than " + std::to_string(BVX_MAX_PIECE_EXTENT / BVX_LATTICE) +
                                  " sub-cells along an axis (at most that in one piece; use coarser sub-cells)");
            if (status == 0) break;
            ++rebuilds;
            note += (note.empty() ? "" : "; ") + grew;
            if (!mDesc.rebuildOnOverflow)
                return Status(ErrorCode::OutOfMemory, "capacity exceeded (" + grew + "); buffers grown for the next build");
            if (attempt >= 5) return Status(ErrorCode::DeviceError, "capacities did not converge: " + note);  // cells, then lists, then sub-cells
            // Grow this slot's buffers now and build the frame again.
        }
        mStats.capacityRebuilds = rebuilds;
        mStats.capacityNote = note;
        mStats.hostMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        publish(slot);
        return Status::ok();
    }

    // Reads slot `f`'s FrameInfo and timestamps (its frame has finished), makes them the stats
    // (on the record path: the latest complete information), and grows the builder's capacities
    // from what the frame needed. Returns what grew.
    std::string harvest(FrameResources& f, bool lagged) {
        f.pending = false;
        std::memcpy(&f.info, f.readback.mapped, sizeof(FrameInfo));
        f.hostCounts = true;
        const FrameInfo& I = f.info;
        BuildStats st;
        st.frameIndex = f.frameIndex;
        st.inputTriangles = f.triangles;
        st.rejectedTriangles = I.rejected;
        st.acceptedTriangles = f.triangles - std::min(f.triangles, I.rejected);
        st.clippedTriangles = I.clipped;
        st.outsideTriangles = I.outside;
        st.occupiedCells = st.bricks = I.bricks;
        st.cellEntries = I.cellEntries;
        st.subCellEntries = I.subCellEntries;
        st.occupiedSubCells = I.occupiedSubCells;
        // Brickmap::byteSize(): topNodes, nodes, cellTriBegin + brickCell + brickMask + brickSubBegin, cellTris,
        // subTriBegin, brickTris, triangles.
        const uvec3 top = bvxTopDims(I.grid.dims, bvxTreeLevels(I.grid.dims));
        st.bytes = sizeof(GridDesc) + std::uint64_t(top.x) * top.y * top.z * sizeof(TreeNode) + std::uint64_t(I.nodes) * sizeof(TreeNode) + 4 +
                   std::uint64_t(I.cellEntries) * 4 +
                   std::uint64_t(I.bricks) * (4 + 8 + 8 + 4) + 4 + (std::uint64_t(I.occupiedSubCells) + 1) * 4 +
                   std::uint64_t(I.subCellEntries) * 4 + std::uint64_t(f.triangles) * 48;
        st.complete = I.status == 0;
        if (f.gridMode == BVX_GRID_AUTO) {  // how the grid pass chose the grid (bvx::autoGrid's AutoGrid)
            AutoGridStats& a = st.autoGrid;
            a.used = true;
            a.medianBin = I.autoMedianBin;
            a.medianEdge = std::ldexp(I.grid.cellSize, -int(I.autoDoublings) - 1);  // H = 2L * 2^doublings, exact
            a.subCellSize = I.grid.cellSize * 0.25f;
            a.doublings = I.autoDoublings;
            a.estimateBytes = std::uint64_t(I.autoEstimateHi) << 32 | I.autoEstimateLo;
            a.budgetBytes = f.memoryBudget;
        }
        if (mQueries) {
            std::uint64_t ts[kStamps];
            const std::uint32_t slot = std::uint32_t(&f - mFrames.data());
            if (vkGetQueryPoolResults(mCtx->device(), mQueries, slot * kStamps, kStamps, sizeof ts, ts, sizeof ts[0], VK_QUERY_RESULT_64_BIT) ==
                VK_SUCCESS) {
                const double period = mCtx->limits().timestampPeriod * 1e-6;  // ns -> ms
                auto span = [&](std::uint32_t a, std::uint32_t b) { return double(ts[b] - ts[a]) * period; };
                // The four stages (grid fitting counts to setup), then every pass. The tree's passes
                // run beside the fine ones and count to fine.
                st.stages = {{"setup", span(0, 2)}, {"coarse", span(2, 6)}, {"bricks", span(6, 7)}, {"fine", span(7, 10)}};
                for (std::uint32_t i = 0; i + 1 < kStamps; ++i) st.passes.push_back({kPassNames[i], span(i, i + 1)});
            }
        }
        for (const auto& s : st.stages) st.totalMs += s.ms;
        // Growth, from the counts the frame made (exact where the frame got that far).
        std::string note;
        FrameSizes& c = mCaps;
        auto grow = [&](std::uint64_t need, std::uint64_t& cap, const char* name) {
            if (need <= cap) return;
            const std::uint64_t next = need + need / 4 + 64;
            note += std::string(note.empty() ? "" : ", ") + name + " " + std::to_string(cap) + " -> " + std::to_string(next);
            cap = next;
        };
        if ((I.status & BVX_STATUS_CELLS) && bvxKeyCapacity(I.keyBits) > c.cells) {
            note += std::string(note.empty() ? "" : ", ") + "cell key bits " + std::to_string(bvxKeyBits(c.cells)) + " -> " +
                    std::to_string(I.keyBits);
            c.cells = bvxKeyCapacity(I.keyBits);
        }
        grow(I.clipCount, c.clipCap, "clipped");
        const std::uint64_t oldCellCap = c.cellCap;
        grow(I.cellEntries, c.cellCap, "cellEntries");
        // Bricks are counted over the entries that fitted: past the entry capacity, scale the count.
        const std::uint64_t fitted = std::min<std::uint64_t>(I.cellEntries, oldCellCap);
        grow(fitted && I.cellEntries > fitted ? (std::uint64_t(I.bricks) * I.cellEntries + fitted - 1) / fitted : I.bricks, c.brickCap,
             "bricks");
        grow(I.nodes, c.nodeCap, "nodes");
        if (I.subEntriesValid) grow(I.subCellEntries, c.subCap, "subCellEntries");
        else if (c.cellCap > oldCellCap || (I.status & (BVX_STATUS_CELLS | BVX_STATUS_BRICKS | BVX_STATUS_CLIPPED)))  // partial counts
            c.subCap = std::max(c.subCap, std::min<std::uint64_t>(4 * c.cellCap, (mCtx->limits().maxStorageBufferRange - kGuardBytes) / 4));  // a guess: within the device
        if (!st.complete) {
            st.capacityNote = "frame " + std::to_string(f.frameIndex) + " incomplete (" + statusText(I.status) + ")" +
                              (note.empty() ? "" : "; grown: " + note);
        }
        if (!mHaveStats || f.frameIndex >= mStats.frameIndex) {  // never older statistics than those shown
            mStats = std::move(st);
            mStats.hostMs = lagged ? mRecordHostMs : 0.0;
            mHaveStats = true;
        }
        return note.empty() ? statusText(I.status) : note;
    }

    // Makes slot the current result: exact ranges when its counts are known (build()), the
    // buffers' capacities on the record path.
    void publish(std::uint32_t slot) {
        mCurrent = int(slot);
        mDownloaded = false;
        const FrameResources& f = mFrames[slot];
        // Never empty, so that each range binds as it is (Vulkan refuses a descriptor of size 0): an
        // exact range whose count is 0 spans kMinRangeBytes the shaders do not read (every buffer has
        // at least that, and nodeRecords the node capacity, beyond their contents).
        auto range = [&](std::uint32_t b, VkDeviceSize bytes) {
            return VulkanBufferRange{f.buffers[b].buffer, 0, std::max<VkDeviceSize>(bytes, kMinRangeBytes)};
        };
        mBuffers = VulkanBrickmapBuffers{};
        mBuffers.frameInfo = range(BVX_B_INFO, sizeof(FrameInfo));
        mBuffers.frameIndex = f.frameIndex;
        mBuffers.exact = f.hostCounts;
        if (f.hostCounts) {
            const FrameInfo& I = f.info;
            const std::uint64_t bricks = std::min<std::uint64_t>(I.bricks, f.capacity.brickCap);
            const std::uint64_t entries = std::min<std::uint64_t>(I.cellEntries, f.capacity.cellCap);
            const std::uint64_t subs = std::min<std::uint64_t>(I.subCellEntries, f.capacity.subCap);
            const std::uint64_t occupied = std::min<std::uint64_t>(I.occupiedSubCells, subCellCap(f.capacity));
            mBuffers.grid = I.grid;
            mBuffers.bricks = std::uint32_t(bricks);
            mBuffers.cellEntries = std::uint32_t(entries);
            mBuffers.subCellEntries = std::uint32_t(subs);
            mBuffers.occupiedSubCells = std::uint32_t(occupied);
            mBuffers.triangles = f.triangles;
            const uvec3 top = bvxTopDims(I.grid.dims, bvxTreeLevels(I.grid.dims));
            const std::uint64_t nodes = std::min<std::uint64_t>(I.nodes, f.capacity.nodeCap);
            mBuffers.nodes = std::uint32_t(nodes);
            mBuffers.topNodes = range(BVX_B_TREE, std::uint64_t(top.x) * top.y * top.z * sizeof(TreeNode));
            mBuffers.nodeRecords = VulkanBufferRange{f.buffers[BVX_B_TREE].buffer, kTopBytes,
                                                     std::max<VkDeviceSize>(nodes * sizeof(TreeNode), kMinRangeBytes)};
            mBuffers.cellTriBegin = range(BVX_B_CELL_TRI_BEGIN, (bricks + 1) * 4);
            mBuffers.cellTris = range(BVX_B_CELL_TRIS, entries * 4);
            mBuffers.brickCell = range(BVX_B_BRICK_CELL, bricks * 8);
            mBuffers.brickMask = range(BVX_B_BRICK_MASK, bricks * 8);
            mBuffers.brickSubBegin = range(BVX_B_BRICK_SUB_BEGIN, (bricks + 1) * 4);
            mBuffers.brickTris = range(BVX_B_BRICK_TRIS, subs * 4);
            mBuffers.triangleRecords = range(BVX_B_TRIANGLES, std::uint64_t(f.triangles) * 48);
            mBuffers.subTriBegin = range(BVX_B_SUB_TRI_BEGIN, (occupied + 1) * 4);
            return;
        }
        const FrameSizes& c = f.capacity;
        mBuffers.triangles = f.triangles;
        mBuffers.topNodes = range(BVX_B_TREE, kTopBytes);
        mBuffers.nodeRecords = VulkanBufferRange{f.buffers[BVX_B_TREE].buffer, kTopBytes, c.nodeCap * sizeof(TreeNode)};
        mBuffers.cellTriBegin = range(BVX_B_CELL_TRI_BEGIN, (c.brickCap + 1) * 4);
        mBuffers.cellTris = range(BVX_B_CELL_TRIS, c.cellCap * 4);
        mBuffers.brickCell = range(BVX_B_BRICK_CELL, c.brickCap * 8);
        mBuffers.brickMask = range(BVX_B_BRICK_MASK, c.brickCap * 8);
        mBuffers.brickSubBegin = range(BVX_B_BRICK_SUB_BEGIN, (c.brickCap + 1) * 4);
        mBuffers.brickTris = range(BVX_B_BRICK_TRIS, c.subCap * 4);
        mBuffers.triangleRecords = range(BVX_B_TRIANGLES, std::uint64_t(f.triangles) * 48);
        mBuffers.subTriBegin = range(BVX_B_SUB_TRI_BEGIN, (subCellCap(c) + 1) * 4);
    }

    // Copies the current frame's result buffers to mResult through one staging buffer. On the
    // record path the frame must have completed (the engine waited for it).
    Status download() {
        FrameResources& f = mFrames[mCurrent];
        if (!f.hostCounts) {
            harvest(f, true);
            publish(std::uint32_t(mCurrent));
        }
        const VulkanBufferRange* parts[] = {&mBuffers.topNodes,  &mBuffers.cellTriBegin, &mBuffers.cellTris,
                                            &mBuffers.brickCell, &mBuffers.brickMask,    &mBuffers.brickSubBegin,
                                            &mBuffers.brickTris, &mBuffers.triangleRecords, &mBuffers.subTriBegin,
                                            &mBuffers.nodeRecords};
        constexpr int kParts = int(std::size(parts));
        // The bytes each holds (the ranges span at least kMinRangeBytes, also where the count is 0).
        const VulkanBrickmapBuffers& c = mBuffers;
        const uvec3 topDims = bvxTopDims(c.grid.dims, bvxTreeLevels(c.grid.dims));
        const VkDeviceSize exact[kParts] = {VkDeviceSize(topDims.x) * topDims.y * topDims.z * sizeof(TreeNode),
                                            (VkDeviceSize(c.bricks) + 1) * 4,
                                            VkDeviceSize(c.cellEntries) * 4,
                                            VkDeviceSize(c.bricks) * 8,
                                            VkDeviceSize(c.bricks) * 8,
                                            (VkDeviceSize(c.bricks) + 1) * 4,
                                            VkDeviceSize(c.subCellEntries) * 4,
                                            VkDeviceSize(c.triangles) * sizeof(TriRecord),
                                            (VkDeviceSize(c.occupiedSubCells) + 1) * 4,
                                            VkDeviceSize(c.nodes) * sizeof(TreeNode)};
        VkDeviceSize total = 0, offsets[kParts];
        for (int i = 0; i < kParts; ++i) {
            offsets[i] = total;
            total += (exact[i] + 15) / 16 * 16;
        }
        if (!mStaging.buffer || mStaging.size < total) {
            destroyBuffer(*mCtx, mStaging);
            auto r = createBuffer(*mCtx, std::max<VkDeviceSize>(total, 16), MemoryKind::HostVisible);
            if (!r) return r.status();
            mStaging = *r;
        }
        VkCommandBuffer cmd = mSubmitter->begin();
        if (cmd == VK_NULL_HANDLE) return Status(ErrorCode::DeviceError, "the builder's command buffer is still in use");
        for (int i = 0; i < kParts; ++i) {
            if (exact[i] == 0) continue;
            VkBufferCopy copy{parts[i]->offset, offsets[i], exact[i]};
            vkCmdCopyBuffer(cmd, parts[i]->buffer, mStaging.buffer, 1, &copy);
        }
        memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
        if (Status s = mSubmitter->submitAndWait(); !s) return s;
        const auto* base = static_cast<const std::uint8_t*>(mStaging.mapped);
        auto take = [&](auto& vec, int i) {
            using T = typename std::remove_reference_t<decltype(vec)>::value_type;
            vec.resize(exact[i] / sizeof(T));
            if (!vec.empty()) std::memcpy(vec.data(), base + offsets[i], vec.size() * sizeof(T));
        };
        Brickmap m;
        m.grid = f.info.grid;
        take(m.topNodes, 0);
        take(m.cellTriBegin, 1);
        take(m.cellTris, 2);
        take(m.brickCell, 3);
        take(m.brickMask, 4);
        take(m.brickSubBegin, 5);
        take(m.brickTris, 6);
        take(m.triangles, 7);
        take(m.subTriBegin, 8);
        take(m.nodes, 9);
        mResult = std::move(m);
        mDownloaded = true;
        return Status::ok();
    }

    BuilderDesc mDesc;
    std::shared_ptr<Context> mCtx;
    std::unique_ptr<Submitter> mSubmitter;
    Pipelines mPipelines;
    FrameRecorder mRecorder;
    VkDescriptorPool mPool = VK_NULL_HANDLE;
    VkQueryPool mQueries = VK_NULL_HANDLE;
    std::vector<FrameResources> mFrames;
    FrameSizes mCaps;   // requested sizes: they only ever grow
    int mCurrent = -1;  // slot of the latest frame (build(): the last good result)
    std::uint64_t mFrameCounter = 0;
    double mRecordHostMs = 0;
    Buffer mStaging;
    BuildStats mStats;
    bool mHaveStats = false;
    VulkanBrickmapBuffers mBuffers;
    mutable Brickmap mResult;
    mutable bool mDownloaded = false;
};

VulkanBuilder* asVulkan(Builder& b) { return b.backend() == Backend::Vulkan ? static_cast<VulkanBuilder*>(&b) : nullptr; }
const VulkanBuilder* asVulkan(const Builder& b) {
    return b.backend() == Backend::Vulkan ? static_cast<const VulkanBuilder*>(&b) : nullptr;
}

}  // namespace

Result<std::unique_ptr<Builder>> createVulkanBuilder(const BuilderDesc& d) {
    auto b = std::make_unique<VulkanBuilder>();
    if (Status s = b->init(d); !s) return s;
    return std::unique_ptr<Builder>(std::move(b));
}

std::shared_ptr<Context> builderContext(const Builder& b) {
    // VulkanBuilder is the only Backend::Vulkan implementation of Builder.
    const VulkanBuilder* vb = asVulkan(b);
    return vb ? vb->context() : nullptr;
}

Status buildFromBuffer(Builder& b, std::uint32_t triCount, VkBuffer input, const ExternalPasses& passes, const GridSpec& spec) {
    VulkanBuilder* vb = asVulkan(b);
    if (!vb) return Status(ErrorCode::InvalidArgument, "buildFromBuffer needs a builder created with Backend::Vulkan");
    return vb->buildExternal(triCount, input, passes, spec);
}

Result<VulkanRecordedFrame> recordFromBuffer(Builder& b, VkCommandBuffer cmd, std::uint32_t triCount, VkBuffer input,
                                             const ExternalPasses& passes, const GridSpec& spec) {
    VulkanBuilder* vb = asVulkan(b);
    if (!vb) return Status(ErrorCode::InvalidArgument, "recording a build needs a builder created with Backend::Vulkan");
    FrameInput in;
    in.triangles = triCount;
    in.external = input;
    in.transfers = passes.transfers;
    in.pre = passes.compute;
    return vb->record(cmd, in, spec, nullptr);
}

Result<std::string> guardViolations(Builder& b) {
    VulkanBuilder* vb = asVulkan(b);
    if (!vb) return Status(ErrorCode::InvalidArgument, "guardViolations needs a Vulkan builder");
    return vb->guardViolations();
}

std::uint32_t framesInFlight(const Builder& b) {
    const VulkanBuilder* vb = asVulkan(b);
    return vb ? vb->framesInFlight() : 1;
}

Status runOnBuilderQueue(Builder& b, const std::function<void(VkCommandBuffer)>& record) {
    VulkanBuilder* vb = asVulkan(b);
    if (!vb) return Status(ErrorCode::InvalidArgument, "runOnBuilderQueue needs a builder created with Backend::Vulkan");
    VkCommandBuffer cmd = vb->beginCommands();
    if (cmd == VK_NULL_HANDLE) return Status(ErrorCode::DeviceError, "the builder's command buffer is still in use");
    record(cmd);
    return vb->submitCommands();
}

}  // namespace bvx::vk

namespace bvx {

Result<VulkanRecordedFrame> recordBuild(Builder& b, VkCommandBuffer cmd, std::span<const VulkanMeshView> meshes, const GridSpec& spec) {
    vk::VulkanBuilder* vb = vk::asVulkan(b);
    if (!vb) return Status(ErrorCode::InvalidArgument, "recordBuild needs a builder created with Backend::Vulkan");
    std::uint64_t total = 0;
    for (std::size_t i = 0; i < meshes.size(); ++i) {
        const VulkanMeshView& m = meshes[i];
        auto bad = [&](const std::string& what) {
            return Status(ErrorCode::InvalidArgument, "recordBuild: mesh " + std::to_string(i) + ": " + what);
        };
        if (m.triangleCount == 0) continue;
        if (!m.vertexBuffer) return bad("no vertex buffer");
        if (m.vertexOffset % 4 || m.vertexStride % 4 || m.indexOffset % 4) return bad("vertexOffset, vertexStride and indexOffset must be multiples of 4");
        if (m.vertexStride < 12) return bad("vertexStride " + std::to_string(m.vertexStride) + " is less than 12 bytes");
        if (m.indexBuffer && m.indexType != VK_INDEX_TYPE_UINT16 && m.indexType != VK_INDEX_TYPE_UINT32) return bad("indexType must be UINT16 or UINT32");
        if (!m.indexBuffer && std::uint64_t(m.triangleCount) * 3 > m.vertexCount)
            return bad("non-indexed, " + std::to_string(m.triangleCount) + " triangles need " + std::to_string(3ull * m.triangleCount) +
                       " vertices, vertexCount is " + std::to_string(m.vertexCount));
        total += m.triangleCount;
    }
    if (total > 0xFFFFFFFFull) return Status(ErrorCode::InvalidArgument, "recordBuild: more than 2^32 triangles in one frame");
    vk::FrameInput in;
    in.triangles = std::uint32_t(total);
    in.deviceMeshes = meshes;
    return vb->record(cmd, in, spec, nullptr);
}

Result<VulkanRecordedFrame> recordBuild(Builder& b, VkCommandBuffer cmd, std::span<const MeshView> meshes, const GridSpec& spec) {
    vk::VulkanBuilder* vb = vk::asVulkan(b);
    if (!vb) return Status(ErrorCode::InvalidArgument, "recordBuild needs a builder created with Backend::Vulkan");
    std::uint64_t total = 0;
    if (Status s = detail::checkMeshViews(meshes, total); !s) return s;
    if (total > 0xFFFFFFFFull) return Status(ErrorCode::InvalidArgument, "recordBuild: more than 2^32 triangles in one frame");
    vk::FrameInput in;
    in.triangles = std::uint32_t(total);
    in.upload = true;
    return vb->record(cmd, in, spec, &meshes);
}

std::uint32_t builderQueueFamily(const Builder& b) {
    auto ctx = vk::builderContext(b);
    return ctx ? ctx->queueFamily() : 0xFFFFFFFFu;
}
VkDevice builderDevice(const Builder& b) {
    auto ctx = vk::builderContext(b);
    return ctx ? ctx->device() : VK_NULL_HANDLE;
}
VkQueue builderQueue(const Builder& b) {
    auto ctx = vk::builderContext(b);
    return ctx ? ctx->queue() : VK_NULL_HANDLE;
}

}  // namespace bvx
