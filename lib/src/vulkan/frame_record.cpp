#include "vulkan/frame_record.h"

#include <algorithm>
#include <cstring>
#include <vector>

namespace bvx::vk {

using namespace layout;

namespace {

constexpr std::uint32_t kMaxGroups = 65535;

// Between dependent passes: compute writes visible to compute reads/writes and indirect reads.
void passBarrier(VkCommandBuffer cmd) {
    memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                  VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT,
                  VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_INDIRECT_COMMAND_READ_BIT);
}

void dispatchLinear(VkCommandBuffer cmd, std::uint64_t groups) {
    if (groups == 0) return;
    const std::uint32_t x = std::uint32_t(std::min<std::uint64_t>(groups, kMaxGroups));
    const std::uint32_t y = std::uint32_t((groups + x - 1) / x);
    vkCmdDispatch(cmd, x, y, 1);
}

std::uint64_t groupsFor(std::uint64_t items, std::uint64_t perGroup) { return (items + perGroup - 1) / perGroup; }

}  // namespace

std::uint64_t automaticBudget(std::uint64_t budget, std::uint64_t maxStorageBufferRange) {
    return std::min(budget, 2 * maxStorageBufferRange);
}

std::uint32_t maxTreeLevels() {
    const std::uint32_t d = BVX_MAX_SUBCELLS_PER_AXIS / BVX_BRICK_DIM;
    return bvxTreeLevels(uvec3(d, d, d));
}

std::uint32_t keyBitsFor(std::uint64_t n) { return bvxKeyBits(n); }

Status FrameRecorder::record(VkCommandBuffer cmd, FrameResources& f, std::uint32_t slot, std::uint64_t frameIndex,
                             const FrameInput& in, const GridSpec& spec) const {
    const Pipelines& P = *pipelines;
    const FrameSizes& cap = f.capacity;
    auto& B = f.buffers;
    const VkBuffer info = B[BVX_B_INFO].buffer;
    const std::uint32_t n = in.triangles;
    f.bindInput(*ctx, in.external);

    if (!in.deviceMeshes.empty())
        if (Status s = f.ensureGatherSets(*ctx, P, in.deviceMeshes.size()); !s) return s;

    FramePush push{};
    push.triCount = n;
    push.cellCap = std::uint32_t(cap.cellCap);
    push.brickCap = std::uint32_t(cap.brickCap);
    push.subCap = std::uint32_t(cap.subCap);
    push.keyBits = keyBitsFor(cap.cells);
    push.clipCap = std::uint32_t(cap.clipCap);
    push.nodeCap = std::uint32_t(cap.nodeCap);
    push.gridMode = spec.automatic() ? BVX_GRID_AUTO : spec.anchored() ? BVX_GRID_ANCHORED : spec.fitted ? BVX_GRID_FITTED : BVX_GRID_FIXED;
    push.resolution = spec.resolution;
    const std::uint64_t budget = automaticBudget(spec.memoryBudget, ctx->limits().maxStorageBufferRange);
    if (push.gridMode == BVX_GRID_AUTO) {
        push.budgetLo = std::uint32_t(budget);
        push.budgetHi = std::uint32_t(budget >> 32);
    }
    f.gridMode = push.gridMode;
    f.memoryBudget = push.gridMode == BVX_GRID_AUTO ? budget : 0;

    std::uint32_t done = 0;  // done words used (each scan takes one)
    const std::uint32_t q0 = slot * kStamps;
    auto stamp = [&](std::uint32_t i) {
        if (queries) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, queries, q0 + i);
    };
    if (queries) vkCmdResetQueryPool(cmd, queries, q0, kStamps);

    // The frame's FrameInfo starts from the host's part: the fixed grid or the anchored cell size
    // (automatic grids: all from the GPU, anchored at the origin).
    FrameInfo init{};
    init.autoMedianBin = -1;
    if (push.gridMode == BVX_GRID_FIXED) init.grid = spec.explicitGrid;
    if (push.gridMode == BVX_GRID_ANCHORED) {
        init.grid.cellSize = spec.cellSize;
        init.anchor = spec.anchor;
    }
    init.frameIndex = std::uint32_t(frameIndex);
    init.keyWords = push.keyBits > 32 ? 2 : 1;  // (the grid pass writes it too)
    // Dispatches the passes that list the work grow (BVX_GROW_DISPATCH): empty until they do.
    for (DispatchArgs* a : {&init.clipArgs, &init.bigArgs, &init.manyArgs}) *a = DispatchArgs{0, 1, 1};
    for (int i = 0; i < 3; ++i) {
        init.boundsKeys[i] = 0xFFFFFFFFu;
        init.boundsKeys[3 + i] = 0;
    }
    // Writes of earlier commands (the previous use of this slot's buffers, the caller's input)
    // before this frame's transfers and shaders.
    // (DRAW_INDIRECT: the sorter's state, read as indirect arguments by the slot's previous frame, is
    // written again by this one's.)
    memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT,
                  VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT,
                  VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                  VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
    vkCmdUpdateBuffer(cmd, info, 0, sizeof init, &init);
    // The edge histograms after it start every frame at zero (the bounds pass counts into them in automatic mode).
    vkCmdFillBuffer(cmd, info, sizeof init, kInfoBytes - sizeof init, 0);
    vkCmdFillBuffer(cmd, B[BVX_B_TREE].buffer, 0, kTopBytes, 0);  // topNodes: empty (the tree's nodes pass fills them)
    vkCmdFillBuffer(cmd, f.partials.buffer, 0, BVX_DONE_WORDS * 4, 0);  // the scans' done words
    if (f.guardsPending) {  // new buffers: fill their guard bands (see kGuardBytes)
        for (std::uint32_t b = 0; b < BVX_FRAME_BINDINGS; ++b)
            vkCmdFillBuffer(cmd, B[b].buffer, std::max<VkDeviceSize>(16, bindingBytes(b, cap)), VK_WHOLE_SIZE, kGuardWord);
        f.guardsPending = false;
    }
    if (in.upload && n) {
        VkBufferCopy c{0, 0, VkDeviceSize(n) * 48};
        vkCmdCopyBuffer(cmd, f.upload.buffer, B[BVX_B_IN_TRIS].buffer, 1, &c);
    }
    if (in.transfers) in.transfers(cmd);
    memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                  VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
    if (in.pre) {
        in.pre(cmd);
        passBarrier(cmd);
    }
    if (!in.deviceMeshes.empty()) {
        // One dispatch per run of views that share their vertex and index buffers (an engine's
        // pooled geometry: one), over their GatherJobs (the slot's own host-visible table: the
        // frame that used it last is done, as the slot's reuse requires).
        auto* jobs = static_cast<GatherJob*>(f.gatherJobs.mapped);
        struct Group {
            VkBuffer vertices, indices;
            std::uint32_t jobBase, jobCount, threads;
        };
        std::vector<Group> groups;
        std::uint32_t first = 0;
        for (std::size_t i = 0; i < in.deviceMeshes.size(); ++i) {
            const VulkanMeshView& m = in.deviceMeshes[i];
            const VkBuffer indices = m.indexBuffer ? m.indexBuffer : m.vertexBuffer;
            if (groups.empty() || groups.back().vertices != m.vertexBuffer || groups.back().indices != indices)
                groups.push_back({m.vertexBuffer, indices, std::uint32_t(i), 0, 0});
            Group& g = groups.back();
            GatherJob& j = jobs[i];
            j = GatherJob{};
            j.vertexWord = std::uint32_t(m.vertexOffset / 4);
            j.strideWords = m.vertexStride / 4;
            j.vertexCount = m.vertexCount;
            j.indexWord = std::uint32_t(m.indexOffset / 4);
            j.indexType = !m.indexBuffer ? 0u : m.indexType == VK_INDEX_TYPE_UINT16 ? 1u : 2u;
            j.triCount = m.triangleCount;
            j.firstTri = first;
            j.meshId = m.meshId;
            j.instanceId = m.instanceId;
            j.first = g.threads;
            first += m.triangleCount;
            g.threads += m.triangleCount;
            ++g.jobCount;
        }
        std::vector<VkDescriptorBufferInfo> infos;
        std::vector<VkWriteDescriptorSet> writes;
        infos.reserve(4 * groups.size());
        for (std::size_t k = 0; k < groups.size(); ++k) {
            const VkBuffer bufs[4] = {B[BVX_B_IN_TRIS].buffer, groups[k].vertices, groups[k].indices, f.gatherJobs.buffer};
            for (std::uint32_t b = 0; b < 4; ++b) {
                infos.push_back({bufs[b], 0, VK_WHOLE_SIZE});
                VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
                w.dstSet = f.gatherSets[k];
                w.dstBinding = b;
                w.descriptorCount = 1;
                w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
                w.pBufferInfo = &infos.back();
                writes.push_back(w);
            }
        }
        vkUpdateDescriptorSets(ctx->device(), std::uint32_t(writes.size()), writes.data(), 0, nullptr);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, P.gather.pipeline);
        for (std::size_t k = 0; k < groups.size(); ++k) {
            if (groups[k].threads == 0) continue;
            const GatherPush gp{groups[k].jobBase, groups[k].jobCount, groups[k].threads};
            vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, P.gather.layout, 0, 1, &f.gatherSets[k], 0, nullptr);
            vkCmdPushConstants(cmd, P.gather.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof gp, &gp);
            dispatchLinear(cmd, groupsFor(groups[k].threads, 64));
        }
        passBarrier(cmd);
    }
    stamp(0);

    // indirect: byte offset of DispatchArgs in FrameInfo, or -1 for `groups` workgroups.
    auto run = [&](const Pipeline& p, std::uint32_t mode, std::uint64_t groups, long indirect = -1) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.layout, 0, 1, &f.frameSet, 0, nullptr);
        push.mode = mode;
        vkCmdPushConstants(cmd, p.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
        if (indirect >= 0) vkCmdDispatchIndirect(cmd, info, VkDeviceSize(indirect));
        else dispatchLinear(cmd, groups);
    };
    // Scans that share their two dependent steps (their reduce passes, a barrier, their apply
    // passes, a barrier): exclusive scans of up to `bound` elements (count from FrameInfo word
    // countSlot times countScale when given), the passes sized by the DispatchArgs at `indirect`
    // when given (at least one group per 1024 elements, and one group at least: the last reduce
    // workgroup writes the total; surplus groups return at once); `pipe`: a variant of scan.comp.
    struct Scan {
        std::uint32_t set;
        std::uint64_t bound;
        std::uint32_t totalSlot, countSlot, countScale;
        long indirect;
        const Pipeline* pipe = nullptr;
        std::uint32_t cap = 0;  // scan_entries / scan_runs: the capacity their bookkeeping checks
    };
    auto scans = [&](std::initializer_list<Scan> list) {
        std::uint32_t doneSlot[kScanSets];
        std::uint32_t i = 0;
        for (std::size_t k = 0; k < list.size(); ++k) doneSlot[i++] = done++;
        for (std::uint32_t mode : {0u, 2u}) {
            i = 0;
            for (const Scan& s : list) {
                const Pipeline& sp = s.pipe ? *s.pipe : P.scan;
                vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, sp.pipeline);
                vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, sp.layout, 0, 1, &f.scanSets[s.set], 0, nullptr);
                ScanPush push{std::uint32_t(s.bound), mode, s.countSlot, s.countScale, s.totalSlot,
                              std::uint32_t(BVX_DONE_WORDS + s.set * f.partialsStride), doneSlot[i++], s.cap};
                vkCmdPushConstants(cmd, sp.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
                if (s.indirect >= 0) vkCmdDispatchIndirect(cmd, info, VkDeviceSize(s.indirect));
                else dispatchLinear(cmd, std::max<std::uint64_t>(1, groupsFor(s.bound, 1024)));
            }
            passBarrier(cmd);
        }
    };
    const std::uint64_t triGroups = groupsFor(n, 64);

    // grid: bounds (fitted / anchored / automatic, with the edge histogram) -> grid -> cell dispatch sizes
    if (push.gridMode != BVX_GRID_FIXED) {
        run(P.bounds, 0, triGroups);
        passBarrier(cmd);
    }
    run(P.grid, 0, 1);
    passBarrier(cmd);
    stamp(1);
    run(P.setup, 0, triGroups);
    passBarrier(cmd);
    run(P.setupClip, 0, 0, offsetof(FrameInfo, clipArgs));
    passBarrier(cmd);
    stamp(2);
    // coarse: count per triangle -> scan -> (key, triangle) pairs in triangle order -> sort by key
    run(P.coarseCount, 0, triGroups);
    passBarrier(cmd);
    run(P.coarseCountBig, 0, 0, offsetof(FrameInfo, bigArgs));
    passBarrier(cmd);
    stamp(3);
    // (its last workgroup: the entries' count, checks and the entry passes' sizes)
    scans({{0, n, kNoSlot, kNoSlot, 1, -1, &P.scanEntries, push.cellCap}});
    stamp(4);
    run(P.coarseCopy, 0, triGroups);  // the three fills write other triangles' slots: no barrier between
    run(P.coarseFill, 0, 0, offsetof(FrameInfo, manyArgs));
    run(P.coarseFillBig, 0, 0, offsetof(FrameInfo, bigArgs));
    f.coarseSort.recordArgs(cmd);  // reads cellEntries, writes only the sorter's state: beside the fills
    passBarrier(cmd);
    stamp(5);
    f.coarseSort.record(cmd, keyBitsFor(cap.cells), true);
    stamp(6);
    // bricks: the sorted entries' run starts scanned (its last workgroup: the bricks' count, checks
    // and the brick passes' sizes) -> ids (and the bricks' masks and counts cleared)
    scans({{1, cap.cellCap, kNoSlot, BVX_INFO_SLOT(cellEntries), 1, offsetof(FrameInfo, entryScanArgs), &P.scanRuns, push.brickCap}});
    run(P.bricks, 0, 0, offsetof(FrameInfo, entryArgs));
    passBarrier(cmd);
    stamp(7);
    // fine: each entry's sub-cell mask (and per brick: the mask, its sub-cell entries), beside the
    // tree's node-start flags of every level
    run(P.fineCount, 0, 0, offsetof(FrameInfo, entryArgs));
    run(P.tree, 0, 0, offsetof(FrameInfo, brickArgs));
    passBarrier(cmd);
    stamp(8);
    // Three scans in the same two steps: the bricks' sub-cell entries (-> each brick's first list
    // entry), their masks' popcounts (-> each brick's first occupied sub-cell) and the tree's flags
    // (-> node ids). They write nothing in FrameInfo, which the others read; their totals, at the end
    // of their outputs, go into FrameInfo in args 4 (subCellEntries, occupiedSubCells, nodes).
    scans({{2, cap.brickCap, kNoSlot, BVX_INFO_SLOT(bricks), 1, offsetof(FrameInfo, brickScanArgs), &P.scanShared},
           {4, cap.brickCap, kNoSlot, BVX_INFO_SLOT(bricks), 1, offsetof(FrameInfo, brickScanArgs), &P.scanMasks},
           {3, std::uint64_t(maxTreeLevels() - 1) * cap.brickCap, kNoSlot, BVX_INFO_SLOT(treeFlags), 1, offsetof(FrameInfo, treeScanArgs),
            &P.scanShared}});
    stamp(9);
    // The sub-cell lists, a workgroup per brick, and the tree's nodes (independent: one barrier).
    run(P.fineFill, 0, 0, offsetof(FrameInfo, brickGroupArgs));
    run(P.tree, 1, 0, offsetof(FrameInfo, brickArgs));
    passBarrier(cmd);
    run(P.args, 4, 1);  // (the closing barrier below orders it for every reader)
    stamp(10);
    if (done > BVX_DONE_WORDS) return Status(ErrorCode::DeviceError, "frame recording: more scans than done words (BVX_DONE_WORDS)");
    // The result for whoever reads it next on this queue, and FrameInfo for the host a frame later.
    memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                  consumerStages | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                  VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT);
    VkBufferCopy c{0, 0, sizeof(FrameInfo)};
    vkCmdCopyBuffer(cmd, info, f.readback.buffer, 1, &c);
    memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
    return Status::ok();
}

}  // namespace bvx::vk
