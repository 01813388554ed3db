#version 450
#extension GL_GOOGLE_include_directive : require
// Stage `gather` (device input): VulkanMeshViews — the engine's own vertex and index buffers —
// read into the frame's InTri records, one thread per triangle, with no pass through the host; one
// dispatch for all the views that share a vertex and an index buffer (a table of GatherJobs, each
// thread's found by binary search).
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
layout(scalar, binding = 3) readonly buffer Jobs { GatherJob jobs[]; };
layout(push_constant, scalar) uniform Push { GatherPush pc; };

uint readIndex(GatherJob job, uint k) {
    if (job.indexType == 0u) return k;
    if (job.indexType == 2u) return indexWords[job.indexWord + k];
    uint w = indexWords[job.indexWord + k / 2u];
    return (k & 1u) == 0u ? (w & 0xFFFFu) : (w >> 16u);
}

vec3 readVertex(GatherJob job, uint i, inout bool ok) {
    if (i >= job.vertexCount) {
        ok = false;
        return vec3(0.0);
    }
    uint w = job.vertexWord + i * job.strideWords;
    return vec3(uintBitsToFloat(vertexWords[w]), uintBitsToFloat(vertexWords[w + 1u]), uintBitsToFloat(vertexWords[w + 2u]));
}

void main() {
    uint g = (gl_WorkGroupID.x + gl_WorkGroupID.y * gl_NumWorkGroups.x) * 64u + gl_LocalInvocationID.x;
    if (g >= pc.threads) return;
    uint lo = pc.jobBase, hi = pc.jobBase + pc.jobCount - 1u;  // the last view whose first thread is <= g
    while (lo < hi) {
        uint mid = (lo + hi + 1u) >> 1u;
        if (jobs[mid].first <= g) lo = mid;
        else hi = mid - 1u;
    }
    GatherJob job = jobs[lo];
    uint t = g - job.first;
    bool ok = true;
    InTri r;
    r.p0 = readVertex(job, readIndex(job, 3u * t), ok);
    r.p1 = readVertex(job, readIndex(job, 3u * t + 1u), ok);
    r.p2 = readVertex(job, readIndex(job, 3u * t + 2u), ok);
    if (!ok) r.p0 = vec3(uintBitsToFloat(0x7fc00000u));
    r.meshId = job.meshId;
    r.primId = t;
    r.instanceId = job.instanceId;
    outTris[job.firstTri + t] = r;
}
