#include "vulkan/frame.h"

#include <string>

namespace bvx::vk {

namespace {
const char* kBindingNames[kFrameBindings] = {"inTris", "snapped", "triangles", "counters", "bigList", "cellCount",
                                             "cellTriBegin", "cellCursor", "cellTris", "entryCell", "brickScan",
                                             "cellBrick", "brickCell", "brickMask", "entryMask", "subCount",
                                             "brickTriBegin", "brickTris", "cellTrisUnsorted",
                                             "brickTrisUnsorted", "entrySub"};
constexpr VkDeviceSize kScanChunk = 1024;
}  // namespace

VkDeviceSize bindingBytes(FrameBinding b, const FrameSizes& s) {
    const VkDeviceSize u = 4, subs = s.brickCap * kBrickCells;
    switch (b) {
        case kInTris: case kSnapped: case kTriangles: return s.triangles * 48;
        case kCounters: return kCounterSlots * u;
        case kBigList: return s.triangles * u;
        case kCellCount: case kCellCursor: case kCellBrick: return s.cells * u;
        case kCellTriBegin: case kBrickScan: return (s.cells + 1) * u;
        case kCellTris: case kEntryCell: case kCellTrisUnsorted: return s.cellCap * u;
        case kEntryMask: return s.cellCap * 8;
        case kBrickCell: return s.brickCap * u;
        case kBrickMask: return s.brickCap * 8;
        case kSubCount: return subs * u;
        case kBrickTriBegin: return (subs + 1) * u;
        case kBrickTris: case kBrickTrisUnsorted: case kEntrySub: return s.subCap * u;
        default: return 0;
    }
}

Status FrameResources::ensure(const Context& ctx, const Pipelines& pl, VkDescriptorPool pool, const FrameSizes& s) {
    const VkDeviceSize maxRange = ctx.limits().maxStorageBufferRange;
    if (frameSet == VK_NULL_HANDLE) setsDirty = true;
    for (std::uint32_t b = 0; b < kFrameBindings; ++b) {
        const VkDeviceSize need = std::max<VkDeviceSize>(16, bindingBytes(FrameBinding(b), s));
        if (need > maxRange)
            return Status(ErrorCode::OutOfMemory, std::string("Vulkan buffer '") + kBindingNames[b] + "' needs " +
                                                      std::to_string(need) + " bytes, more than this device's maxStorageBufferRange (" +
                                                      std::to_string(maxRange) + "); use a coarser grid or fewer triangles");
        if (buffers[b].buffer && buffers[b].size >= need) continue;
        destroyBuffer(ctx, buffers[b]);
        const bool host = b == kInTris || b == kCounters;  // written / read by the host every frame
        auto r = createBuffer(ctx, need, host ? MemoryKind::HostVisible : MemoryKind::Device,
                              b == kCounters ? VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT : 0);
        if (!r) return Status(r.status().code(), std::string("Vulkan buffer '") + kBindingNames[b] + "': " + r.status().message());
        buffers[b] = *r;
        setsDirty = true;
    }
    const VkDeviceSize chunks = (std::max(s.cells + 1, s.brickCap * kBrickCells + 1) + kScanChunk - 1) / kScanChunk;
    if (!partials.buffer || partials.size < chunks * 4) {
        destroyBuffer(ctx, partials);
        auto r = createBuffer(ctx, std::max<VkDeviceSize>(16, chunks * 4), MemoryKind::Device);
        if (!r) return r.status();
        partials = *r;
        setsDirty = true;
    }
    capacity = s;
    if (!setsDirty) return Status::ok();

    if (frameSet == VK_NULL_HANDLE) {
        VkDescriptorSetLayout layouts[4] = {pl.setup.setLayout, pl.scan.setLayout, pl.scan.setLayout, pl.scan.setLayout};
        VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
        ai.descriptorPool = pool;
        ai.descriptorSetCount = 4;
        ai.pSetLayouts = layouts;
        VkDescriptorSet sets[4];
        if (VkResult r = vkAllocateDescriptorSets(ctx.device(), &ai, sets); r != VK_SUCCESS)
            return Status(ErrorCode::DeviceError, "vkAllocateDescriptorSets: " + resultString(r));
        frameSet = sets[0];
        for (int i = 0; i < 3; ++i) scanSets[i] = sets[i + 1];
    }
    std::vector<VkDescriptorBufferInfo> infos;
    infos.reserve(kFrameBindings + 12);
    std::vector<VkWriteDescriptorSet> writes;
    auto write = [&](VkDescriptorSet set, std::uint32_t binding, const Buffer& buf) {
        infos.push_back({buf.buffer, 0, VK_WHOLE_SIZE});
        VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        w.dstSet = set;
        w.dstBinding = binding;
        w.descriptorCount = 1;
        w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        w.pBufferInfo = &infos.back();
        writes.push_back(w);
    };
    for (std::uint32_t b = 0; b < kFrameBindings; ++b) write(frameSet, b, buffers[b]);
    const FrameBinding scanIo[3][2] = {{kCellCount, kCellTriBegin}, {kCellCursor, kBrickScan}, {kSubCount, kBrickTriBegin}};
    for (int i = 0; i < 3; ++i) {
        write(scanSets[i], 0, buffers[scanIo[i][0]]);
        write(scanSets[i], 1, buffers[scanIo[i][1]]);
        write(scanSets[i], 2, partials);
        write(scanSets[i], 3, buffers[kCounters]);
    }
    vkUpdateDescriptorSets(ctx.device(), std::uint32_t(writes.size()), writes.data(), 0, nullptr);
    setsDirty = false;
    return Status::ok();
}

void FrameResources::destroy(const Context& ctx) {
    for (auto& b : buffers) destroyBuffer(ctx, b);
    destroyBuffer(ctx, partials);
    frameSet = VK_NULL_HANDLE;  // freed with the pool
}

}  // namespace bvx::vk
