// Constants shared by shaders/radix.comp and lib/src/vulkan/radix_sort.cpp (GLSL and C++).
#ifndef BVX_RADIX_LAYOUT_H
#define BVX_RADIX_LAYOUT_H

#define RADIX_THREADS 256        // invocations per workgroup (every variant but `args`)
#define RADIX_PER_THREAD 16      // consecutive pairs per invocation in hist/scatter (multiple of 4, <= 16)
#define RADIX_TILE (RADIX_THREADS * RADIX_PER_THREAD)  // pairs per hist/scatter workgroup
#define RADIX_DIGIT_BITS 4       // bits per pass (<= 4: 16 packed 4-bit counters in a uint64)
#define RADIX_MAX_BINS 16        // 1 << RADIX_DIGIT_BITS
#define RADIX_SCAN_PER_THREAD 16
#define RADIX_SCAN_BLOCK (RADIX_THREADS * RADIX_SCAN_PER_THREAD)  // histogram entries per round of the last tile's scan
#define RADIX_MAX_PASSES 16      // 64 bits (wide keys) / RADIX_DIGIT_BITS

// The state buffer (32 uints, written by `args`): the tiles' indirect dispatch, the clamped count, the tiles,
// and one done counter per pass (zeroed by `args`, counted up by the pass's hist tiles).
#define RADIX_STATE_TILE_ARGS 0      // VkDispatchIndirectCommand for hist/scatter (tiles, split over x and y)
// words 3..5: unused (the scan passes' dispatch size before the last tile scanned the histogram)
#define RADIX_STATE_N 6              // min(count, capacity)
#define RADIX_STATE_TILES 7          // ceil(n / RADIX_TILE)
#define RADIX_STATE_DONE 8           // RADIX_MAX_PASSES counters of finished hist tiles
#define RADIX_STATE_WORDS 32

// Descriptor bindings (all storage buffers, one set).
#define RADIX_BIND_KEYS_SRC 0
#define RADIX_BIND_VALUES_SRC 1
#define RADIX_BIND_KEYS_DST 2
#define RADIX_BIND_VALUES_DST 3
#define RADIX_BIND_HIST 4
#define RADIX_BIND_STATE 5
#define RADIX_BIND_COUNT 6
#define RADIX_BINDINGS 7

#define RADIX_FLAG_COPY 1u           // hist also copies the tile's pairs src -> dst

// Push constants of every radix.comp variant (declared once for GLSL and C++).
#ifdef __cplusplus
#include <cstdint>
namespace bvx::vk::radix {
using uint = std::uint32_t;
#endif
struct RadixPush {
    uint shift;       // lowest bit of this pass's digit
    uint bits;        // digit width, 1..RADIX_DIGIT_BITS
    uint flags;       // RADIX_FLAG_COPY
    uint capacity;    // pairs the buffers hold: the count is clamped to it
    uint countIndex;  // uint index of the count in countBuf
    uint maxGroupsX;  // maxComputeWorkGroupCount[0]
    uint histStride;  // words of one half of the hist buffer (passes alternate between the halves)
    uint nextBits;    // digit width of the next pass (its histogram counted by this scatter), 0 after the last
};
#ifdef __cplusplus
}  // namespace bvx::vk::radix
#endif

#endif
