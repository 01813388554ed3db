#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require
// Stage `assemble` (DynamicScene on Vulkan): the triangles of every instance that changed, mesh
// space -> world, into the builder's InTri input; one dispatch, one thread per triangle (its job by
// binary search, brickvox_scene.h). Same operation order as bvx::transformPoint on the CPU.
layout(local_size_x = 64) in;
#include "brickvox_scene.h"

struct InTri {
    vec3 p0;
    uint meshId;
    vec3 p1;
    uint primId;
    vec3 p2;
    uint instanceId;
};
layout(scalar, binding = 0) writeonly buffer InTris { InTri inTris[]; };
layout(scalar, binding = 1) readonly buffer Points { vec3 points[]; };     // static and refined mesh points
layout(scalar, binding = 2) readonly buffer Skinned { vec3 skinned[]; };   // skinned instances' points
layout(scalar, binding = 3) readonly buffer Indices { uint indices[]; };
layout(scalar, binding = 4) readonly buffer Jobs { AssembleJob jobs[]; };
layout(push_constant, scalar) uniform Push { ScenePush pc; };

vec3 transformPoint(AssembleJob job, vec3 p) {
    precise float x = ((job.row0.x * p.x + job.row0.y * p.y) + job.row0.z * p.z) + job.row0.w;
    precise float y = ((job.row1.x * p.x + job.row1.y * p.y) + job.row1.z * p.z) + job.row1.w;
    precise float z = ((job.row2.x * p.x + job.row2.y * p.y) + job.row2.z * p.z) + job.row2.w;
    return vec3(x, y, z);
}

vec3 point(AssembleJob job, uint i) { return job.skinned != 0u ? skinned[job.pointBase + i] : points[job.pointBase + i]; }

void main() {
    uint g = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * gl_WorkGroupSize.x;
    if (g >= pc.threads) return;
    uint lo = 0u, hi = pc.jobCount - 1u;  // the last job whose first thread is <= g
    while (lo < hi) {
        uint mid = (lo + hi + 1u) >> 1u;
        if (jobs[mid].first <= g) lo = mid;
        else hi = mid - 1u;
    }
    AssembleJob job = jobs[lo];
    uint t = g - job.first;
    uint i = job.indexBase + 3u * t;
    InTri r;
    r.p0 = transformPoint(job, point(job, indices[i]));
    r.p1 = transformPoint(job, point(job, indices[i + 1u]));
    r.p2 = transformPoint(job, point(job, indices[i + 2u]));
    r.meshId = job.meshId;
    r.primId = t;
    r.instanceId = job.instanceId;
    inTris[job.firstTri + t] = r;
}
