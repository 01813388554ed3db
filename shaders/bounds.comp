#version 450
#extension GL_GOOGLE_include_directive : require
// Bounds of the frame's finite triangles (the fitted / anchored / automatic grid, stage `grid`):
// the same set of vertices as bvx::computeBounds on the CPU. Floats become order-preserving uint
// keys for atomics. (No shared-memory reduction: a barrier makes every invocation far slower on
// lavapipe.) Automatic grids also count the same triangles into the edge histograms, as
// bvx::EdgeHistogram::add does. Triangles with an index >= vertexCount arrive as NaN triangles
// (gather.comp) and are skipped here, as the CPU skips them.
layout(local_size_x = 64) in;
#include "frame.glsl"

uint orderedKey(float f) {
    uint b = floatBitsToUint(f);
    return (b & 0x80000000u) != 0u ? ~b : (b | 0x80000000u);
}

void main() {
    const uint t = linearThread();
    if (t >= pc.triCount) return;
    InTri it = inTris[t];
    vec3 p[3] = vec3[3](it.p0, it.p1, it.p2);
    for (int v = 0; v < 3; ++v)
        if (any(isnan(p[v])) || any(isinf(p[v]))) return;
    for (int i = 0; i < 3; ++i) {  // the triangle's own min / max first: 6 atomics, not 18
        uint lo = orderedKey(p[0][i]), hi = lo;
        for (int v = 1; v < 3; ++v) {
            uint key = orderedKey(p[v][i]);
            lo = min(lo, key);
            hi = max(hi, key);
        }
        atomicMin(info.boundsKeys[i], lo);
        atomicMax(info.boundsKeys[3 + i], hi);
    }
    if (pc.gridMode == BVX_GRID_AUTO) {
        // Squared edges (dx*dx + dy*dy) + dz*dz in fp32 without contraction; the shortest and the
        // longest binned by their biased exponents (no NaN: the vertices are finite).
        precise float l2[3];
        for (int e = 0; e < 3; ++e) {
            const vec3 a = p[e], b = p[e == 2 ? 0 : e + 1];
            precise float dx = b.x - a.x, dy = b.y - a.y, dz = b.z - a.z;
            precise float xx = dx * dx, yy = dy * dy, zz = dz * dz;
            l2[e] = (xx + yy) + zz;
        }
        const float lo = min(min(l2[0], l2[1]), l2[2]), hi = max(max(l2[0], l2[1]), l2[2]);
        atomicAdd(edgeShortest[(floatBitsToUint(lo) >> 23u) & 0xFFu], 1u);
        atomicAdd(edgeLongest[(floatBitsToUint(hi) >> 23u) & 0xFFu], 1u);
    }
}
