#version 450
#extension GL_GOOGLE_include_directive : require
// Bounds of the frame's finite triangles (the fitted / anchored grid, stage `grid`): the same set
// of vertices as bvx::computeBounds on the CPU. Floats become order-preserving uint keys for
// atomics. (No shared-memory reduction: a barrier makes every invocation far slower on lavapipe.)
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
}
