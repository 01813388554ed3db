#version 450
#extension GL_GOOGLE_include_directive : require
// Bounds of the frame's finite triangles (device-side input with a fitted grid): the same set of
// vertices as bvx::computeBounds on the CPU. Floats become order-preserving uint keys for atomics.
layout(local_size_x = 64) in;
#include "frame.glsl"

uint orderedKey(float f) {
    uint b = floatBitsToUint(f);
    return (b & 0x80000000u) != 0u ? ~b : (b | 0x80000000u);
}

void main() {
    uint t = linearThread();
    if (t >= pc.triCount) return;
    InTri it = inTris[t];
    vec3 p[3] = vec3[3](it.p0, it.p1, it.p2);
    for (int k = 0; k < 3; ++k)
        if (any(isnan(p[k])) || any(isinf(p[k]))) return;
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i) {
            uint key = orderedKey(p[k][i]);
            atomicMin(counters[CNT_BOUNDS + uint(i)], key);
            atomicMax(counters[CNT_BOUNDS + 3u + uint(i)], key);
        }
}
