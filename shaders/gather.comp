#version 450
#extension GL_GOOGLE_include_directive : require
// Stage `gather` (device input): a VulkanMeshView — the engine's own vertex and index buffers —
// read into the frame's InTri records, one thread per triangle, with no pass through the host.
// Vertices are 3 floats at byte vertexOffset + i * stride (both multiples of 4); indices are
// uint32 or uint16 at byte indexOffset (a multiple of 4), or none (triangle t = vertices 3t..3t+2).
// An index >= vertexCount makes the triangle a NaN triangle, rejected (counted) by setup.
#extension GL_EXT_scalar_block_layout : require
layout(local_size_x = 64) in;
#include "brickvox_layout.h"
#include "brickvox_frame.h"

struct InTri {
    vec3 p0;
    uint meshId;
    vec3 p1;
    uint primId;
    vec3 p2;
    uint instanceId;
};
layout(scalar, binding = 0) writeonly buffer Out { InTri outTris[]; };
layout(scalar, binding = 1) readonly buffer Vertices { uint vertexWords[]; };
layout(scalar, binding = 2) readonly buffer Indices { uint indexWords[]; };
layout(push_constant, scalar) uniform Push { GatherPush pc; };

uint readIndex(uint k) {
    if (pc.indexType == 0u) return k;
    if (pc.indexType == 2u) return indexWords[pc.indexWord + k];
    uint w = indexWords[pc.indexWord + k / 2u];
    return (k & 1u) == 0u ? (w & 0xFFFFu) : (w >> 16u);
}

vec3 readVertex(uint i, inout bool ok) {
    if (i >= pc.vertexCount) {
        ok = false;
        return vec3(0.0);
    }
    uint w = pc.vertexWord + i * pc.strideWords;
    return vec3(uintBitsToFloat(vertexWords[w]), uintBitsToFloat(vertexWords[w + 1u]), uintBitsToFloat(vertexWords[w + 2u]));
}

void main() {
    uint t = (gl_WorkGroupID.x + gl_WorkGroupID.y * gl_NumWorkGroups.x) * 64u + gl_LocalInvocationID.x;
    if (t >= pc.triCount) return;
    bool ok = true;
    InTri r;
    r.p0 = readVertex(readIndex(3u * t), ok);
    r.p1 = readVertex(readIndex(3u * t + 1u), ok);
    r.p2 = readVertex(readIndex(3u * t + 2u), ok);
    if (!ok) r.p0 = vec3(uintBitsToFloat(0x7fc00000u));
    r.meshId = pc.meshId;
    r.primId = t;
    r.instanceId = pc.instanceId;
    outTris[pc.firstTri + t] = r;
}
