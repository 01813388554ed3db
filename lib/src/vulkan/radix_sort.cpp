#include "vulkan/radix_sort.h"

#include <algorithm>
#include <cstdint>
#include <span>
#include <string>

#include "radix_layout.h"
// glslangValidator output; it does not include <cstdint> itself.
#include "radix_args_spv.h"
#include "radix_hist_spv.h"
#include "radix_hist_wide_spv.h"
#include "radix_scatter_reorder_spv.h"
#include "radix_scatter_spv.h"
#include "radix_scatter_wide_spv.h"

namespace bvx::vk {

static_assert(RadixSorter::kTileSize == RADIX_TILE);
static_assert(RadixSorter::kDigitBits == RADIX_DIGIT_BITS && RADIX_MAX_BINS == (1 << RADIX_DIGIT_BITS));
static_assert(RADIX_PER_THREAD % 4 == 0 && RADIX_PER_THREAD <= 16, "uvec4 loads; 4-bit run counters");
static_assert(RADIX_TILE < 65536, "16-bit packed counters");
static_assert(RADIX_THREADS % 8 == 0 && RADIX_THREADS / 8 * (RADIX_MAX_BINS / 2) <= RADIX_THREADS, "raking scan");

namespace {

template <std::size_t N>
std::span<const std::uint32_t> spv(const std::uint32_t (&code)[N]) {
    return {code, N};
}

constexpr VkPipelineStageFlags kCompute = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
constexpr VkAccessFlags kReadWrite = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;

std::uint64_t ceilDiv(std::uint64_t a, std::uint64_t b) { return (a + b - 1) / b; }

// Scratch sizes for `capacity` pairs (at least one tile, so no buffer is empty).
std::uint64_t histEntries(std::uint64_t capacity) {
    return std::max<std::uint64_t>(1, ceilDiv(capacity, RADIX_TILE)) * RADIX_MAX_BINS;
}

Status invalid(const std::string& what) { return Status(ErrorCode::InvalidArgument, "radix sort: " + what); }

}  // namespace

// ---- RadixSortPipelines

Status RadixSortPipelines::create(const Context& ctx, RadixScatter scatterKind) {
    // Shared memory of the reordering scatter: the raking scan (8 rows of 16-bit counter pairs, padded), two
    // 16-entry tables, the tile and the next digit's counts.
    constexpr std::uint32_t kReorderShared =
        4 * (8 * (RADIX_THREADS + RADIX_THREADS / 8) + 8 * (RADIX_THREADS / 8 + 1) + 8 + 2 * RADIX_MAX_BINS + RADIX_TILE) +
        4 * (2 * RADIX_MAX_BINS * RADIX_MAX_BINS + RADIX_MAX_BINS + 1);  // the next digit's counts
    const std::uint32_t shared = ctx.limits().maxComputeSharedMemorySize;
    if (scatterKind == RadixScatter::Reordered && shared < kReorderShared)
        return Status(ErrorCode::Unsupported, "radix sort: the reordering scatter needs " + std::to_string(kReorderShared) +
                                                  " bytes of shared memory; " + ctx.deviceName() + " has " +
                                                  std::to_string(shared));
    reordered = scatterKind == RadixScatter::Reordered ||
                (scatterKind == RadixScatter::Auto && ctx.properties().deviceType != VK_PHYSICAL_DEVICE_TYPE_CPU &&
                 shared >= 32768);
    struct Item {
        Pipeline* target;
        std::span<const std::uint32_t> code;
        const char* name;
    };
    const Item items[] = {
        {&args, spv(radix_args_spv), "radix_args"},
        {&hist, spv(radix_hist_spv), "radix_hist"},
        {&scatter, reordered ? spv(radix_scatter_reorder_spv) : spv(radix_scatter_spv),
         reordered ? "radix_scatter_reorder" : "radix_scatter"},
        {&histWide, spv(radix_hist_wide_spv), "radix_hist_wide"},
        {&scatterWide, spv(radix_scatter_wide_spv), "radix_scatter_wide"},
    };
    for (const Item& it : items) {
        auto p = createPipeline(ctx, it.code, RADIX_BINDINGS, sizeof(RadixPush), it.name);
        if (!p) {
            destroy(ctx);
            return p.status();
        }
        *it.target = *p;
    }
    return Status::ok();
}

void RadixSortPipelines::destroy(const Context& ctx) {
    for (Pipeline* p : {&args, &hist, &scatter, &histWide, &scatterWide}) destroyPipeline(ctx, *p);
}

// ---- RadixSorter

Status RadixSorter::bind(const Context& ctx, const RadixSortPipelines& pipelines, VkBuffer keysIn,
                         VkBuffer valuesIn, VkBuffer keysOut, VkBuffer valuesOut, VkBuffer countBuffer,
                         VkDeviceSize countOffset, std::uint64_t capacity, bool wideKeys) {
    // On a failure the sorter is left unbound (record() is a no-op) and the next bind rewrites all.
    auto fail = [&](Status s) {
        mPipelines = nullptr;
        std::fill(mBound, mBound + 5, VkBuffer(VK_NULL_HANDLE));
        return s;
    };
    if (pipelines.hist.pipeline == VK_NULL_HANDLE) return fail(invalid("pipelines not created"));
    if (!keysIn || !valuesIn || !keysOut || !valuesOut || !countBuffer) return fail(invalid("a buffer is VK_NULL_HANDLE"));
    const VkBuffer pairs[4] = {keysIn, valuesIn, keysOut, valuesOut};
    for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j)
            if (pairs[i] == pairs[j]) return fail(invalid("keysIn, valuesIn, keysOut and valuesOut must be distinct buffers"));
    if (countOffset % 4 != 0) return fail(invalid("count offset " + std::to_string(countOffset) + " is not a multiple of 4"));
    const VkDeviceSize range = std::max<std::uint64_t>(capacity, 1) * 4;
    const VkDeviceSize keyRange = range * (wideKeys ? 2 : 1);
    if (capacity > 0xFFFFFFFFull || keyRange > ctx.limits().maxStorageBufferRange)
        return fail(Status(ErrorCode::OutOfMemory, "radix sort: " + std::to_string(capacity) +
                                                       (wideKeys ? " pairs of wide keys" : " pairs") + " exceed maxStorageBufferRange (" +
                                                       std::to_string(ctx.limits().maxStorageBufferRange) + " bytes)"));
    VkDevice dev = ctx.device();

    bool rewrite = false;
    if (mHist.buffer == VK_NULL_HANDLE || capacity > mScratchCapacity) {
        destroyScratch(ctx);
        auto h = createBuffer(ctx, 2 * histEntries(capacity) * 4, MemoryKind::Device);  // two halves
        if (!h) return fail(h.status());
        mHist = *h;
        auto s = createBuffer(ctx, RADIX_STATE_WORDS * 4, MemoryKind::Device, VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT);
        if (!s) {
            destroyScratch(ctx);
            return fail(s.status());
        }
        mState = *s;
        mScratchCapacity = capacity;
        rewrite = true;
    }
    if (mPool == VK_NULL_HANDLE) {
        VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2 * RADIX_BINDINGS};
        VkDescriptorPoolCreateInfo dpci{};
        dpci.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
        dpci.maxSets = 2;
        dpci.poolSizeCount = 1;
        dpci.pPoolSizes = &ps;
        VkResult r = vkCreateDescriptorPool(dev, &dpci, nullptr, &mPool);
        if (r != VK_SUCCESS) {
            mPool = VK_NULL_HANDLE;
            return fail(vkStatus(r, "radix sort: vkCreateDescriptorPool failed"));
        }
        // Every radix pipeline has an identically defined set layout: the sets bind to all of them.
        VkDescriptorSetLayout layouts[2] = {pipelines.hist.setLayout, pipelines.hist.setLayout};
        VkDescriptorSetAllocateInfo dsai{};
        dsai.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
        dsai.descriptorPool = mPool;
        dsai.descriptorSetCount = 2;
        dsai.pSetLayouts = layouts;
        r = vkAllocateDescriptorSets(dev, &dsai, mSets);
        if (r != VK_SUCCESS) {
            vkDestroyDescriptorPool(dev, mPool, nullptr);
            mPool = VK_NULL_HANDLE;
            return fail(vkStatus(r, "radix sort: vkAllocateDescriptorSets failed"));
        }
        rewrite = true;
    }
    const VkBuffer bufs[5] = {keysIn, valuesIn, keysOut, valuesOut, countBuffer};
    if (!std::equal(bufs, bufs + 5, mBound) || countOffset != mCountOffset || capacity != mCapacity || wideKeys != mWide)
        rewrite = true;
    mPipelines = &pipelines;
    mCapacity = capacity;
    mWide = wideKeys;
    mMaxGroupsX = ctx.limits().maxComputeWorkGroupCount[0];
    if (!rewrite) return Status::ok();

    const VkDeviceSize align = std::max<VkDeviceSize>(ctx.limits().minStorageBufferOffsetAlignment, 4);
    const VkDeviceSize countBase = countOffset / align * align;
    mCountIndex = static_cast<std::uint32_t>((countOffset - countBase) / 4);
    std::copy(bufs, bufs + 5, mBound);
    mCountOffset = countOffset;

    VkDescriptorBufferInfo info[2][RADIX_BINDINGS];
    VkWriteDescriptorSet writes[2][RADIX_BINDINGS];
    for (int s = 0; s < 2; ++s) {
        const VkBuffer src[2] = {s == 0 ? keysIn : keysOut, s == 0 ? valuesIn : valuesOut};
        const VkBuffer dst[2] = {s == 0 ? keysOut : keysIn, s == 0 ? valuesOut : valuesIn};
        info[s][RADIX_BIND_KEYS_SRC] = {src[0], 0, keyRange};
        info[s][RADIX_BIND_VALUES_SRC] = {src[1], 0, range};
        info[s][RADIX_BIND_KEYS_DST] = {dst[0], 0, keyRange};
        info[s][RADIX_BIND_VALUES_DST] = {dst[1], 0, range};
        info[s][RADIX_BIND_HIST] = {mHist.buffer, 0, VK_WHOLE_SIZE};
        info[s][RADIX_BIND_STATE] = {mState.buffer, 0, VK_WHOLE_SIZE};
        info[s][RADIX_BIND_COUNT] = {countBuffer, countBase, countOffset - countBase + 4};
        for (std::uint32_t b = 0; b < RADIX_BINDINGS; ++b) {
            VkWriteDescriptorSet w{};
            w.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
            w.dstSet = mSets[s];
            w.dstBinding = b;
            w.descriptorCount = 1;
            w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
            w.pBufferInfo = &info[s][b];
            writes[s][b] = w;
        }
    }
    vkUpdateDescriptorSets(dev, 2 * RADIX_BINDINGS, &writes[0][0], 0, nullptr);
    return Status::ok();
}

void RadixSorter::record(VkCommandBuffer cmd, std::uint32_t keyBits, bool argsRecorded) const {
    if (!mPipelines) return;
    const RadixSortPipelines& p = *mPipelines;
    keyBits = std::clamp<std::uint32_t>(keyBits, 1, mWide ? 64 : 32);
    const Pipeline& hist = mWide ? p.histWide : p.hist;
    const Pipeline& scatter = mWide ? p.scatterWide : p.scatter;
    const std::uint32_t passes = (keyBits + RADIX_DIGIT_BITS - 1) / RADIX_DIGIT_BITS;
    const bool evenPasses = passes % 2 == 0;

    RadixPush push{};
    push.capacity = static_cast<std::uint32_t>(mCapacity);
    push.countIndex = mCountIndex;
    push.maxGroupsX = mGroupsXCap > 0 ? std::min(mGroupsXCap, mMaxGroupsX) : mMaxGroupsX;
    push.histStride = static_cast<std::uint32_t>(histEntries(mScratchCapacity));
    auto dispatch = [&](const Pipeline& pipe, VkDescriptorSet set, bool indirect, VkDeviceSize argsWord) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipe.pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipe.layout, 0, 1, &set, 0, nullptr);
        vkCmdPushConstants(cmd, pipe.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
        if (indirect) vkCmdDispatchIndirect(cmd, mState.buffer, argsWord * 4);
        else vkCmdDispatch(cmd, 1, 1, 1);
    };
    auto computeToCompute = [&] { memoryBarrier(cmd, kCompute, VK_ACCESS_SHADER_WRITE_BIT, kCompute, kReadWrite); };

    if (!argsRecorded) {
        // A sort recorded earlier in this command buffer may still read the state buffer as indirect args.
        memoryBarrier(cmd, VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT | kCompute, 0, kCompute, 0);
        recordArgs(cmd);
        memoryBarrier(cmd, kCompute, VK_ACCESS_SHADER_WRITE_BIT, kCompute | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT,
                      kReadWrite | VK_ACCESS_INDIRECT_COMMAND_READ_BIT);
    }

    // Set 0 reads the inputs and writes the outputs, set 1 the other way round. Pass k reads set (k & 1)
    // for an odd pass count, so the last (even) pass writes the outputs; for an even count the first
    // histogram also copies inputs -> outputs and pass k then reads set (~k & 1).
    // One histogram pass (the first digit's); each scatter counts the next digit's histogram.
    for (std::uint32_t pass = 0; pass < passes; ++pass) {
        push.shift = pass * RADIX_DIGIT_BITS;
        push.bits = std::min<std::uint32_t>(RADIX_DIGIT_BITS, keyBits - push.shift);
        push.nextBits = pass + 1 < passes ? std::min<std::uint32_t>(RADIX_DIGIT_BITS, keyBits - push.shift - push.bits) : 0;
        VkDescriptorSet set = mSets[evenPasses ? (~pass & 1u) : (pass & 1u)];
        if (pass == 0) {
            const bool copy = evenPasses;
            push.flags = copy ? RADIX_FLAG_COPY : 0;
            dispatch(hist, copy ? mSets[0] : set, true, RADIX_STATE_TILE_ARGS);  // and its last tile's scan
            computeToCompute();
            push.flags = 0;
        }
        dispatch(scatter, set, true, RADIX_STATE_TILE_ARGS);  // and the next digit's histogram and scan
        if (pass + 1 < passes) computeToCompute();
    }
    memoryBarrier(cmd, kCompute, VK_ACCESS_SHADER_WRITE_BIT, kCompute | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT,
                  kReadWrite | VK_ACCESS_INDIRECT_COMMAND_READ_BIT);
}

void RadixSorter::recordArgs(VkCommandBuffer cmd) const {
    if (!mPipelines) return;
    RadixPush push{};
    push.capacity = static_cast<std::uint32_t>(mCapacity);
    push.countIndex = mCountIndex;
    push.maxGroupsX = mGroupsXCap > 0 ? std::min(mGroupsXCap, mMaxGroupsX) : mMaxGroupsX;
    const Pipeline& pipe = mPipelines->args;
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipe.pipeline);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipe.layout, 0, 1, &mSets[0], 0, nullptr);
    vkCmdPushConstants(cmd, pipe.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
    vkCmdDispatch(cmd, 1, 1, 1);
}

void RadixSorter::destroyScratch(const Context& ctx) {
    destroyBuffer(ctx, mHist);
    destroyBuffer(ctx, mState);
    mScratchCapacity = 0;
}

void RadixSorter::destroy(const Context& ctx) {
    if (mPool != VK_NULL_HANDLE) vkDestroyDescriptorPool(ctx.device(), mPool, nullptr);  // frees the sets
    mPool = VK_NULL_HANDLE;
    mSets[0] = mSets[1] = VK_NULL_HANDLE;
    destroyScratch(ctx);
    mPipelines = nullptr;
    mCapacity = 0;
    mWide = false;
    std::fill(mBound, mBound + 5, VkBuffer(VK_NULL_HANDLE));
    mCountOffset = 0;
    mCountIndex = 0;
}

}  // namespace bvx::vk
