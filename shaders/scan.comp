#version 450
// Exclusive scan of n uints (reduce-then-scan; no inter-workgroup forward-progress assumption).
// mode 0 `reduce`: partials[g] = sum of chunk g (1024 elements per workgroup).
// mode 1 `partials`: one workgroup scans partials in place (any count) and writes the total to out[n].
// mode 2 `apply`: out[i] = partials[g] + exclusive scan of chunk g.
// n is an upper bound (it sizes the dispatch); with countSlot != ~0 the scan covers only
// min(n, counters[countSlot] * countScale) elements, a count produced earlier on the GPU, so a
// frame costs what it holds, not what the buffers can hold. totalSlot != ~0 also stores the total
// in counters[totalSlot] for the host.
// BVX_SCAN_MASKS (the variant scan_masks): the input holds uvec2 sub-cell masks, element i is
// their popcount (bitCount of words 2i and 2i + 1): the occupied sub-cells per brick.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
layout(local_size_x = 256) in;
#include "brickvox_frame.h"
layout(scalar, binding = 0) readonly buffer In { uint inData[]; };
layout(scalar, binding = 1) buffer Out { uint outData[]; };
layout(scalar, binding = 2) buffer Partials { uint partials[]; };
layout(scalar, binding = 3) buffer Counters { uint counters[]; };
layout(push_constant, scalar) uniform Push { ScanPush pc; };

#ifdef BVX_SCAN_MASKS
uint load(uint i) { return bitCount(inData[2u * i]) + bitCount(inData[2u * i + 1u]); }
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

// Exclusive scan of one value per thread over the workgroup; returns this thread's prefix and
// leaves the workgroup total in sums[255] + last value... returned through `total`.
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

void main() {
    uint g = gl_WorkGroupID.x + gl_WorkGroupID.y * gl_NumWorkGroups.x;
    uint lid = gl_LocalInvocationID.x;
    const uint n = elementCount();
    if (pc.mode == 1u) {
        uint groups = (n + CHUNK - 1u) / CHUNK;
        uint carry = 0u;
        for (uint base = 0u; base < groups; base += 256u) {
            uint i = base + lid;
            uint v = i < groups ? partials[i] : 0u;
            uint total;
            uint ex = workgroupScan(v, total);
            if (i < groups) partials[i] = carry + ex;
            carry += total;
        }
        if (lid == 0u) {
            outData[n] = carry;
            if (pc.totalSlot != 0xFFFFFFFFu) counters[pc.totalSlot] = carry;
        }
        return;
    }
    uint first = g * CHUNK + lid * PER_THREAD;
    if (g * CHUNK >= n) return;  // whole workgroup: uniform exit
    uint v[PER_THREAD];
    uint local = 0u;
    for (uint k = 0u; k < PER_THREAD; ++k) {
        v[k] = first + k < n ? load(first + k) : 0u;
        local += v[k];
    }
    uint total;
    uint ex = workgroupScan(local, total);
    if (pc.mode == 0u) {
        if (lid == 0u) partials[g] = total;
        return;
    }
    uint run = partials[g] + ex;
    for (uint k = 0u; k < PER_THREAD; ++k) {
        if (first + k < n) outData[first + k] = run;
        run += v[k];
    }
}
