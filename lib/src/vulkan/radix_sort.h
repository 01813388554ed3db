// A deterministic, stable GPU radix sort of (uint32 key, uint32 value) pairs, or (uint64 key, uint32 value)
// pairs with wide keys (bind's wideKeys: the keys stored as two uint32, low first), whose count lives on the GPU
// (shaders/radix.comp). LSD, 4-bit digits, reduce-then-scan: one tile histogram pass for the first digit
// (whose last tile to finish scans the digit-major histogram), then per digit one scatter by stable in-tile
// rank that also counts the next digit's tile histogram (and its last tile scans it): 1 + passes dependent
// steps; O(n * ceil(keyBits / 4)) whatever the
// key distribution, no readback, no wait, no inter-workgroup forward-progress assumption. Everything is
// recorded into the caller's command buffer; the dispatches are sized on the GPU (indirect) from the count.
//
// Pairs already in ascending value order come out ordered by (key, value).
#pragma once
#include <cstdint>

#include "radix_layout.h"
#include "vulkan/context.h"

namespace bvx::vk {

// How the scatter pass writes a tile: Reordered stages it in shared memory, sorted by digit, so that
// neighbouring invocations write neighbouring addresses (coalesced: GPUs; 26.2 KiB of shared memory);
// Direct writes each pair from its rank (fewer memory operations: CPU implementations such as lavapipe;
// 10.1 KiB). Auto: Direct on a VK_PHYSICAL_DEVICE_TYPE_CPU device or one with less than 32 KiB of
// shared memory, Reordered elsewhere. Both give the same result.
enum class RadixScatter { Auto, Direct, Reordered };

// Pipelines shared by every sorter of one device.
struct RadixSortPipelines {
    Pipeline args, hist, scatter;
    Pipeline histWide, scatterWide;  // wide keys (their scatter is always the direct one)
    bool reordered = false;  // the scatter variant in use
    Status create(const Context& ctx, RadixScatter scatterKind = RadixScatter::Auto);
    void destroy(const Context& ctx);
};

// Push constants of shaders/radix.comp.
using RadixPush = radix::RadixPush;  // shaders/radix_layout.h
static_assert(sizeof(RadixPush) == 32);

// One sort site: scratch buffers and descriptor sets bound to the caller's buffers.
class RadixSorter {
public:
    static constexpr std::uint32_t kTileSize = 4096;  // pairs per workgroup (RADIX_TILE)
    static constexpr std::uint32_t kDigitBits = 4;    // bits per pass

    RadixSorter() = default;
    RadixSorter(const RadixSorter&) = delete;
    RadixSorter& operator=(const RadixSorter&) = delete;
    // Holds Vulkan objects: call destroy() before the sorter (or the device) goes away.

    // (Re)binds to the caller's buffers; allocates scratch for `capacity` pairs (only grows; no allocation
    // when capacity and buffers are unchanged). keysIn/valuesIn are read (and may be used as ping-pong
    // scratch, i.e. clobbered); the sorted result ends in keysOut/valuesOut (distinct from the inputs).
    // The pair count is the uint32 at byte offset countOffset (a multiple of 4) of countBuffer, clamped to
    // capacity. The four pair buffers must each hold at least max(capacity, 1) uint32 from offset 0, and
    // capacity * 4 bytes must fit maxStorageBufferRange. wideKeys: keysIn and keysOut hold uint64 keys
    // (two uint32 each, low first: capacity * 8 bytes, which must fit maxStorageBufferRange). Rebinding updates the descriptor sets: no command
    // buffer recorded with this sorter may be pending then (and older recordings must not be resubmitted).
    // `pipelines` must stay alive while the sorter is bound.
    Status bind(const Context& ctx, const RadixSortPipelines& pipelines, VkBuffer keysIn, VkBuffer valuesIn,
                VkBuffer keysOut, VkBuffer valuesOut, VkBuffer countBuffer, VkDeviceSize countOffset,
                std::uint64_t capacity, bool wideKeys = false);

    // Records the sort of the low `keyBits` (1..32, clamped; 1..64 with wide keys) bits of each key:
    // ceil(keyBits / 4) passes.
    // Expects the inputs and the count written before it and made visible by the caller (a compute ->
    // compute barrier, or transfer -> compute for copies/fills); ends with a compute-write ->
    // compute-read|write + indirect-read barrier so later passes may read keysOut/valuesOut. Keys must be
    // < 2^keyBits. Only [0, n) of keysOut/valuesOut is written; keysIn/valuesIn [0, n) are clobbered when
    // keyBits > 4. Several sorts (of one or several sorters) may follow one another in one command buffer.
    // Recordings of one sorter share its scratch: they must not run concurrently. A no-op while unbound.
    // argsRecorded: the caller recorded recordArgs() itself, so the sort starts with its first pass.
    void record(VkCommandBuffer cmd, std::uint32_t keyBits, bool argsRecorded = false) const;
    // The sort's first dispatch (one invocation: the clamped count, the tiles, the indirect sizes, the
    // done counters), for a caller that folds it into a step of its own: after the count is written
    // and visible and after every earlier indirect read of this sorter's state (an execution
    // dependency from VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT), beside passes that write neither the
    // count's buffer nor this sorter's; then a compute-write -> compute + indirect-read barrier and
    // record(cmd, keyBits, true). Writes only the sorter's state buffer.
    void recordArgs(VkCommandBuffer cmd) const;

    void destroy(const Context& ctx);

    // Caps the x extent of the indirect dispatches below the device limit (0: no cap), so that tests can
    // exercise the x/y split without 65535 tiles. Takes effect at the next record().
    void capGroupsX(std::uint32_t cap) { mGroupsXCap = cap; }

    bool bound() const { return mPipelines != nullptr; }
    bool wideKeys() const { return mWide; }
    std::uint64_t capacity() const { return mCapacity; }
    // Device memory of the scratch buffers: hist (two halves of 16 uints per tile of the scratch capacity) and
    // state (16 uints): about capacity / 32 bytes.
    VkDeviceSize scratchBytes() const { return mHist.size + mState.size; }

private:
    const RadixSortPipelines* mPipelines = nullptr;
    void destroyScratch(const Context& ctx);

    Buffer mHist, mState;                   // tile digit histograms; indirect args, n and the done counters
    std::uint64_t mScratchCapacity = 0;     // pairs the scratch is sized for (only grows)
    std::uint64_t mCapacity = 0;            // pairs of the current binding
    bool mWide = false;                     // the binding's keys are uint64
    VkDescriptorPool mPool = VK_NULL_HANDLE;
    VkDescriptorSet mSets[2] = {};          // [0]: src = in, dst = out; [1]: src = out, dst = in
    VkBuffer mBound[5] = {};                // keysIn, valuesIn, keysOut, valuesOut, countBuffer
    VkDeviceSize mCountOffset = 0;
    std::uint32_t mCountIndex = 0;          // uint index of the count inside its bound range
    std::uint32_t mMaxGroupsX = 65535;     // maxComputeWorkGroupCount[0]
    std::uint32_t mGroupsXCap = 0;
};

}  // namespace bvx::vk
