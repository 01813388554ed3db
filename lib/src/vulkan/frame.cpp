#include "vulkan/frame.h"

#include "vulkan/frame_record.h"

#include <string>
#include <vector>

namespace bvx::vk {

using namespace layout;

namespace {
constexpr const char* kBindingNames[BVX_FRAME_BINDINGS] = {
    "inTris", "snapped", "triangles", "frameInfo", "bigList", "spare5", "cellTriBegin", "triEntries", "cellTris",
    "entryKey", "runScan", "tree", "brickCell", "brickMask", "entryMask", "brickSubs", "brickEntryBegin", "brickTris",
    "pairKeys", "pairValues", "triEntryBegin", "treeFlags", "treeScan", "spare23", "spare24", "spare25",
    "spare26", "triCells", "clipList", "clipPieces", "brickSubBegin", "subTriBegin"};
constexpr VkDeviceSize kScanChunk = 1024;
// (input, output) of the scans: triangles -> pair offsets, sorted keys' run starts -> brick ids, the bricks'
// sub-cell entries -> their first list entries, tree flags -> node ids, brick masks (their
// popcounts, pipeline scanMasks) -> the bricks' first occupied sub-cells.
constexpr std::uint32_t kScanIo[kScanSets][2] = {{BVX_B_TRI_ENTRIES, BVX_B_TRI_ENTRY_BEGIN},
                                                 {BVX_B_ENTRY_KEY, BVX_B_RUN_SCAN},
                                                 {BVX_B_BRICK_SUBS, BVX_B_BRICK_ENTRY_BEGIN},
                                                 {BVX_B_TREE_FLAGS, BVX_B_TREE_SCAN},
                                                 {BVX_B_BRICK_MASK, BVX_B_BRICK_SUB_BEGIN}};
}  // namespace

const char* bindingName(std::uint32_t b) { return b < BVX_FRAME_BINDINGS ? kBindingNames[b] : "?"; }

// The tree's node-start flags: one per brick and level below the top (tree.comp).
static std::uint64_t treeFlagCap(const FrameSizes& s) { return std::uint64_t(maxTreeLevels() - 1) * s.brickCap; }

VkDeviceSize bindingBytes(std::uint32_t b, const FrameSizes& s) {
    const VkDeviceSize u = 4, subs = s.brickCap * kBrickCells;
    switch (b) {
        case BVX_B_IN_TRIS: case BVX_B_SNAPPED: case BVX_B_TRIANGLES: return s.triangles * 48;
        case BVX_B_INFO: return kInfoBytes;  // FrameInfo, then the edge histograms
        case BVX_B_BIG_LIST: case BVX_B_TRI_ENTRIES: return s.triangles * u;
        case BVX_B_TRI_ENTRY_BEGIN: return (s.triangles + 1) * u;
        case BVX_B_TRI_CELLS: return s.triangles * BVX_TRI_CELL_CACHE * u;
        case BVX_B_CLIP_LIST: return s.triangles * u;
        case BVX_B_CLIP_PIECES: return s.clipCap * BVX_MAX_PIECES * 36;
        case BVX_B_TREE: return kTopBytes + s.nodeCap * sizeof(TreeNode);
        case BVX_B_CELL_TRI_BEGIN: return (s.brickCap + 1) * u;
        case BVX_B_RUN_SCAN: return (s.cellCap + 1) * u;
        case BVX_B_TREE_FLAGS: return treeFlagCap(s) * u;
        case BVX_B_TREE_SCAN: return (treeFlagCap(s) + 1) * u;
        case BVX_B_CELL_TRIS: case BVX_B_PAIR_VALUES: return s.cellCap * u;
        case BVX_B_ENTRY_KEY: case BVX_B_PAIR_KEYS: return s.cellCap * u * keyWords(s);
        case BVX_B_ENTRY_MASK: return s.cellCap * 8;
        case BVX_B_BRICK_CELL: return s.brickCap * 8;
        case BVX_B_BRICK_MASK: return s.brickCap * 8;
        case BVX_B_BRICK_SUBS: return s.brickCap * u;
        case BVX_B_BRICK_ENTRY_BEGIN: return (s.brickCap + 1) * u;
        case BVX_B_BRICK_SUB_BEGIN: return (s.brickCap + 1) * u;
        // Occupied sub-cells are at most bricks * 64 and at most the sub-cell entries (the shaders' subCellCap()).
        case BVX_B_SUB_TRI_BEGIN: return (std::min(subs, s.subCap) + 1) * u;
        case BVX_B_BRICK_TRIS: return s.subCap * u;
        default: return 0;
    }
}

Status FrameResources::ensure(const Context& ctx, const Pipelines& pl, VkDescriptorPool pool, const FrameSizes& want) {
    const VkDeviceSize maxRange = ctx.limits().maxStorageBufferRange;
    // Only grow: a slot keeps what it has.
    FrameSizes s = want;
    s.triangles = std::max(s.triangles, capacity.triangles);
    s.cells = std::max(s.cells, capacity.cells);
    s.cellCap = std::max(s.cellCap, capacity.cellCap);
    s.brickCap = std::max(s.brickCap, capacity.brickCap);
    s.subCap = std::max(s.subCap, capacity.subCap);
    s.clipCap = std::max(s.clipCap, capacity.clipCap);
    s.nodeCap = std::max(s.nodeCap, capacity.nodeCap);
    // Stale descriptors outlive a failed call: a buffer replaced before a later step failed (out of
    // memory, a throw) is written into the sets by the next call that gets through.
    if (frameSet == VK_NULL_HANDLE) descriptorsStale = true;
    for (std::uint32_t b = 0; b < BVX_FRAME_BINDINGS; ++b) {
        const VkDeviceSize need = std::max<VkDeviceSize>(16, bindingBytes(b, s)) + kGuardBytes;
        if (need > maxRange)
            return Status(ErrorCode::OutOfMemory, std::string("Vulkan buffer '") + kBindingNames[b] + "' needs " + std::to_string(need) +
                                                      " bytes, more than this device's maxStorageBufferRange (" +
                                                      std::to_string(maxRange) + "); use a coarser grid or fewer triangles");
        if (buffers[b].buffer && buffers[b].size >= need) continue;
        descriptorsStale = true;
        guardsPending = true;
        destroyBuffer(ctx, buffers[b]);
        auto r = createBuffer(ctx, need, MemoryKind::Device, b == BVX_B_INFO ? VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT : 0);
        if (!r) return r.status().prefixed(std::string("Vulkan buffer '") + kBindingNames[b] + "': ");
        buffers[b] = *r;
    }
    const VkDeviceSize chunks =
        (std::max({s.brickCap + 1, s.triangles + 1, s.cellCap + 1, treeFlagCap(s) + 1}) + kScanChunk - 1) / kScanChunk;
    // One region of chunk totals per scan set, so that scans of different sets may share a step.
    if (!partials.buffer || partialsStride < chunks) {
        descriptorsStale = true;
        destroyBuffer(ctx, partials);
        partialsStride = chunks;
        auto r = createBuffer(ctx, (BVX_DONE_WORDS + kScanSets * chunks) * 4, MemoryKind::Device);
        if (!r) return r.status();
        partials = *r;
    }
    if (!readback.buffer) {
        auto r = createBuffer(ctx, sizeof(FrameInfo), MemoryKind::HostVisible);
        if (!r) return r.status();
        readback = *r;
    }
    capacity = s;
    if (!descriptorsStale) return Status::ok();

    if (frameSet == VK_NULL_HANDLE) {
        VkDescriptorSetLayout layouts[1 + kScanSets] = {pl.setup.setLayout};
        for (std::uint32_t i = 0; i < kScanSets; ++i) layouts[1 + i] = pl.scan.setLayout;
        VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
        ai.descriptorPool = pool;
        ai.descriptorSetCount = 1 + kScanSets;
        ai.pSetLayouts = layouts;
        VkDescriptorSet sets[1 + kScanSets];
        if (VkResult r = vkAllocateDescriptorSets(ctx.device(), &ai, sets); r != VK_SUCCESS)
            return vkStatus(r, "vkAllocateDescriptorSets");
        frameSet = sets[0];
        for (std::uint32_t i = 0; i < kScanSets; ++i) scanSets[i] = sets[i + 1];
    }
    std::vector<VkDescriptorBufferInfo> infos;
    infos.reserve(BVX_FRAME_BINDINGS + 4 * kScanSets);
    std::vector<VkWriteDescriptorSet> writes;
    auto write = [&](VkDescriptorSet set, std::uint32_t binding, VkBuffer buf) {
        infos.push_back({buf, 0, VK_WHOLE_SIZE});
        VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        w.dstSet = set;
        w.dstBinding = binding;
        w.descriptorCount = 1;
        w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        w.pBufferInfo = &infos.back();
        writes.push_back(w);
    };
    for (std::uint32_t b = 0; b < BVX_FRAME_BINDINGS; ++b)
        write(frameSet, b, b == BVX_B_IN_TRIS && boundInput ? boundInput : buffers[b].buffer);
    for (std::uint32_t i = 0; i < kScanSets; ++i) {
        write(scanSets[i], 0, buffers[kScanIo[i][0]].buffer);
        write(scanSets[i], 1, buffers[kScanIo[i][1]].buffer);
        write(scanSets[i], 2, partials.buffer);
        write(scanSets[i], 3, buffers[BVX_B_INFO].buffer);
    }
    vkUpdateDescriptorSets(ctx.device(), std::uint32_t(writes.size()), writes.data(), 0, nullptr);
    const VkBuffer info = buffers[BVX_B_INFO].buffer;
    auto& B = buffers;
    if (Status st = coarseSort.bind(ctx, pl.radix, B[BVX_B_PAIR_KEYS].buffer, B[BVX_B_PAIR_VALUES].buffer, B[BVX_B_ENTRY_KEY].buffer,
                                    B[BVX_B_CELL_TRIS].buffer, info, offsetof(FrameInfo, cellEntries), s.cellCap,
                                    keyWords(s) == 2);
        !st)
        return st;
    descriptorsStale = false;
    return Status::ok();
}

void FrameResources::bindInput(const Context& ctx, VkBuffer input) {
    const VkBuffer want = input ? input : buffers[BVX_B_IN_TRIS].buffer;
    const VkBuffer have = boundInput ? boundInput : buffers[BVX_B_IN_TRIS].buffer;
    boundInput = input;
    if (want == have || frameSet == VK_NULL_HANDLE) return;
    VkDescriptorBufferInfo bi{want, 0, VK_WHOLE_SIZE};
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstSet = frameSet;
    w.dstBinding = BVX_B_IN_TRIS;
    w.descriptorCount = 1;
    w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    w.pBufferInfo = &bi;
    vkUpdateDescriptorSets(ctx.device(), 1, &w, 0, nullptr);
}

Status FrameResources::ensureGatherSets(const Context& ctx, const Pipelines& pl, std::size_t count) {
    if (gatherSets.size() >= count) return Status::ok();
    // The slot is idle (the caller's frames-in-flight contract): its old pool and sets can go.
    if (gatherPool) vkDestroyDescriptorPool(ctx.device(), gatherPool, nullptr);
    gatherPool = VK_NULL_HANDLE;
    gatherSets.clear();
    destroyBuffer(ctx, gatherJobs);
    const std::uint32_t n = std::uint32_t(std::max<std::size_t>(8, count + count / 2));
    VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 4 * n};
    VkDescriptorPoolCreateInfo pi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pi.maxSets = n;
    pi.poolSizeCount = 1;
    pi.pPoolSizes = &ps;
    if (VkResult r = vkCreateDescriptorPool(ctx.device(), &pi, nullptr, &gatherPool); r != VK_SUCCESS) {
        gatherPool = VK_NULL_HANDLE;
        return vkStatus(r, "vkCreateDescriptorPool");
    }
    std::vector<VkDescriptorSetLayout> layouts(n, pl.gather.setLayout);
    VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    ai.descriptorPool = gatherPool;
    ai.descriptorSetCount = n;
    ai.pSetLayouts = layouts.data();
    gatherSets.resize(n);
    if (VkResult r = vkAllocateDescriptorSets(ctx.device(), &ai, gatherSets.data()); r != VK_SUCCESS) {
        gatherSets.clear();
        return vkStatus(r, "vkAllocateDescriptorSets");
    }
    auto jobs = createBuffer(ctx, VkDeviceSize(n) * sizeof(GatherJob), MemoryKind::HostVisible);
    if (!jobs) {
        gatherSets.clear();
        return jobs.status();
    }
    gatherJobs = *jobs;
    return Status::ok();
}

void FrameResources::destroy(const Context& ctx) {
    if (gatherPool) vkDestroyDescriptorPool(ctx.device(), gatherPool, nullptr);
    gatherPool = VK_NULL_HANDLE;
    gatherSets.clear();
    destroyBuffer(ctx, gatherJobs);
    for (auto& b : buffers) destroyBuffer(ctx, b);
    for (Buffer* b : {&partials, &readback, &upload}) destroyBuffer(ctx, *b);
    partialsStride = 0;
    coarseSort.destroy(ctx);
    frameSet = VK_NULL_HANDLE;  // freed with the pool
}

}  // namespace bvx::vk
