#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require
// Stage `deform` (DynamicScene on Vulkan): linear blend skinning of every skinned instance that
// changed, one dispatch, one thread per vertex (its job by binary search, brickvox_scene.h), with
// the operation order of bvx::skinPoint on the CPU (all `precise`), so both backends produce the
// same bits. The instance transform is applied afterwards by assemble.
layout(local_size_x = 64) in;
#include "brickvox_scene.h"

layout(scalar, binding = 0) readonly buffer Bind { vec3 bindPos[]; };
layout(std430, binding = 1) readonly buffer Joints { uvec4 joints[]; };
layout(std430, binding = 2) readonly buffer Weights { vec4 weights[]; };
layout(std430, binding = 3) readonly buffer Matrices { mat4 matrices[]; };
layout(scalar, binding = 4) writeonly buffer Out { vec3 outPos[]; };
layout(scalar, binding = 5) readonly buffer Jobs { DeformJob jobs[]; };
layout(push_constant, scalar) uniform Push { ScenePush pc; };

vec3 transformPoint(mat4 m, vec3 p) {
    precise float x = ((m[0][0] * p.x + m[1][0] * p.y) + m[2][0] * p.z) + m[3][0];
    precise float y = ((m[0][1] * p.x + m[1][1] * p.y) + m[2][1] * p.z) + m[3][1];
    precise float z = ((m[0][2] * p.x + m[1][2] * p.y) + m[2][2] * p.z) + m[3][2];
    return vec3(x, y, z);
}

void main() {
    uint t = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * gl_WorkGroupSize.x;
    if (t >= pc.threads) return;
    uint lo = 0u, hi = pc.jobCount - 1u;  // the last job whose first thread is <= t
    while (lo < hi) {
        uint mid = (lo + hi + 1u) >> 1u;
        if (jobs[mid].first <= t) lo = mid;
        else hi = mid - 1u;
    }
    DeformJob job = jobs[lo];
    uint v = job.bindBase + (t - job.first);
    vec3 p = bindPos[v];
    uvec4 j = joints[v];
    vec4 w = weights[v];
    vec3 r = vec3(0.0);
    for (int i = 0; i < 4; ++i) {
        if (w[i] == 0.0) continue;
        vec3 q = transformPoint(matrices[job.matrixBase + j[i]], p);
        precise float rx = r.x + w[i] * q.x;
        precise float ry = r.y + w[i] * q.y;
        precise float rz = r.z + w[i] * q.z;
        r = vec3(rx, ry, rz);
    }
    outPos[job.outBase + (t - job.first)] = r;
}
