#version 450
// Exclusive scan of n uints in two dependent passes, with no workgroup waiting on another:
// mode 0 `reduce`: partials[base + g] = sum of chunk g (1024 elements per workgroup); the last
//   workgroup to finish (counted by partials[doneSlot], one of the partials buffer's first
//   BVX_DONE_WORDS words, zeroed every frame) then scans the partials in place and writes the
//   total to out[n] (and counters[totalSlot]). Nobody spins: the workgroups that finish earlier
//   just leave, so this is safe under any scheduling.
// mode 2 `apply`: out[i] = partials[base + g] + exclusive scan of chunk g.
// n is an upper bound (it sizes the dispatch); with countSlot != ~0 the scan covers only
// min(n, counters[countSlot] * countScale) elements, a count produced earlier on the GPU, so a
// frame costs what it holds, not what the buffers can hold. totalSlot != ~0 also stores the total
// in counters[totalSlot] for the host. Scans with distinct partialsBase and doneSlot and no
// totalSlot (they write nothing in FrameInfo, which the others read) may run in the same step.
// BVX_SCAN_SHARED (the variants scan_shared and scan_masks): no totalSlot, and FrameInfo bound
// read-only, so the scan can share a step with others that read FrameInfo (synchronization
// validation judges a binding by whether the shader can write it).
// BVX_SCAN_MASKS (the variant scan_masks): the input holds uvec2 sub-cell masks, element i is
// their popcount (bitCount of words 2i and 2i + 1): the occupied sub-cells per brick.
// BVX_SCAN_RUNS (scan_runs): the input holds the sorted entries' keys, element i is 1 where a run
// of equal keys starts; the last workgroup then does the bookkeeping of the bricks (afterBricks,
// frame_args.glsl, pc.cap = brickCap) instead of writing totalSlot.
// BVX_SCAN_ENTRIES (scan_entries): the triangles' entry counts, and the last workgroup does the
// entries' bookkeeping (afterEntries, pc.cap = cellCap).
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
layout(local_size_x = 256) in;
#include "brickvox_frame.h"
layout(scalar, binding = 0) readonly buffer In { uint inData[]; };
layout(scalar, binding = 1) buffer Out { uint outData[]; };
layout(scalar, binding = 2) coherent buffer Partials { uint partials[]; };
#ifdef BVX_SCAN_SHARED
layout(scalar, binding = 3) readonly buffer Counters { uint counters[]; };
#elif defined(BVX_SCAN_RUNS) || defined(BVX_SCAN_ENTRIES)
// FrameInfo as a struct for the bookkeeping, and as words for the count: the count (cellEntries)
// is read first and is none of the words the bookkeeping writes.
layout(scalar, binding = 3) readonly buffer Counters { uint counters[]; };
layout(scalar, binding = 3) buffer InfoView { FrameInfo info; };
#include "frame_args.glsl"
#else
layout(scalar, binding = 3) buffer Counters { uint counters[]; };
#endif
layout(push_constant, scalar) uniform Push { ScanPush pc; };

#ifdef BVX_SCAN_MASKS
uint load(uint i) { return bitCount(inData[2u * i]) + bitCount(inData[2u * i + 1u]); }
#elif defined(BVX_SCAN_RUNS)
// The keys have info.keyWords words each.
uint load(uint i) {
    if (i == 0u) return 1u;
    if (info.keyWords != 2u) return inData[i] != inData[i - 1u] ? 1u : 0u;
    return inData[2u * i] != inData[2u * i - 2u] || inData[2u * i + 1u] != inData[2u * i - 1u] ? 1u : 0u;
}
#else
uint load(uint i) { return inData[i]; }
#endif

uint elementCount() {
    if (pc.countSlot == 0xFFFFFFFFu) return pc.n;
    return uint(min(uint64_t(pc.n), uint64_t(counters[pc.countSlot]) * uint64_t(pc.countScale)));
}

const uint PER_THREAD = 4u;
const uint CHUNK = 256u * PER_THREAD;
shared uint sums[256];
shared bool sLast;

// Exclusive scan of one value per thread over the workgroup; returns this thread's prefix and the
// workgroup's total through `total`.
uint workgroupScan(uint v, out uint total) {
    uint lid = gl_LocalInvocationID.x;
    sums[lid] = v;
    barrier();
    for (uint off = 1u; off < 256u; off <<= 1u) {
        uint add = lid >= off ? sums[lid - off] : 0u;
        barrier();
        sums[lid] += add;
        barrier();
    }
    total = sums[255];
    uint r = sums[lid] - v;
    barrier();
    return r;
}

// The last reduce workgroup: the chunk totals, scanned in place; the total after them.
void scanPartials(uint n, uint groups) {
    uint lid = gl_LocalInvocationID.x;
    uint carry = 0u;
    for (uint base = 0u; base < groups; base += 256u) {
        uint i = base + lid;
        uint v = i < groups ? partials[pc.partialsBase + i] : 0u;
        uint total;
        uint ex = workgroupScan(v, total);
        if (i < groups) partials[pc.partialsBase + i] = carry + ex;
        carry += total;
    }
    if (lid == 0u) {
        outData[n] = carry;
#if defined(BVX_SCAN_RUNS)
        afterBricks(carry, pc.cap);
#elif defined(BVX_SCAN_ENTRIES)
        afterEntries(carry, pc.cap);
#elif !defined(BVX_SCAN_SHARED)
        if (pc.totalSlot != 0xFFFFFFFFu) counters[pc.totalSlot] = carry;
#endif
    }
}

void main() {
    uint g = gl_WorkGroupID.x + gl_WorkGroupID.y * gl_NumWorkGroups.x;
    uint lid = gl_LocalInvocationID.x;
    const uint n = elementCount();
    const uint groups = (n + CHUNK - 1u) / CHUNK;
    if (n == 0u) {  // nothing to scan: the first workgroup writes the total
        if (pc.mode == 0u && g == 0u) scanPartials(0u, 0u);
        return;
    }
    uint first = g * CHUNK + lid * PER_THREAD;
    if (g >= groups) return;  // whole workgroup: uniform exit
    uint v[PER_THREAD];
    uint local = 0u;
    for (uint k = 0u; k < PER_THREAD; ++k) {
        v[k] = first + k < n ? load(first + k) : 0u;
        local += v[k];
    }
    uint total;
    uint ex = workgroupScan(local, total);
    if (pc.mode == 0u) {
        if (lid == 0u) {
            partials[pc.partialsBase + g] = total;
            memoryBarrierBuffer();
            sLast = atomicAdd(partials[pc.doneSlot], 1u) == groups - 1u;
        }
        barrier();
        if (!sLast) return;
        memoryBarrierBuffer();
        scanPartials(n, groups);
        return;
    }
    uint run = partials[pc.partialsBase + g] + ex;
    for (uint k = 0u; k < PER_THREAD; ++k) {
        if (first + k < n) outData[first + k] = run;
        run += v[k];
    }
}
