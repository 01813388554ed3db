#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require
// Stage `assemble` (DynamicScene on Vulkan): one instance's triangles, mesh space -> world, into
// the builder's InTri input. Same operation order as bvx::transformPoint on the CPU.
layout(local_size_x = 64) in;

struct InTri {
    vec3 p0;
    uint meshId;
    vec3 p1;
    uint primId;
    vec3 p2;
    uint instanceId;
};
layout(scalar, binding = 0) writeonly buffer InTris { InTri inTris[]; };
layout(scalar, binding = 1) readonly buffer Positions { vec3 positions[]; };
layout(scalar, binding = 2) readonly buffer Indices { uint indices[]; };

layout(push_constant, scalar) uniform Instance {
    vec4 row0, row1, row2;  // rows of the affine transform
    uint firstTri;          // where this instance's triangles start in inTris
    uint triCount;
    uint meshId;
    uint instanceId;
} pc;

vec3 transformPoint(vec3 p) {
    precise float x = ((pc.row0.x * p.x + pc.row0.y * p.y) + pc.row0.z * p.z) + pc.row0.w;
    precise float y = ((pc.row1.x * p.x + pc.row1.y * p.y) + pc.row1.z * p.z) + pc.row1.w;
    precise float z = ((pc.row2.x * p.x + pc.row2.y * p.y) + pc.row2.z * p.z) + pc.row2.w;
    return vec3(x, y, z);
}

void main() {
    uint t = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * gl_WorkGroupSize.x;
    if (t >= pc.triCount) return;
    InTri r;
    r.p0 = transformPoint(positions[indices[3u * t]]);
    r.p1 = transformPoint(positions[indices[3u * t + 1u]]);
    r.p2 = transformPoint(positions[indices[3u * t + 2u]]);
    r.meshId = pc.meshId;
    r.primId = t;
    r.instanceId = pc.instanceId;
    inTris[pc.firstTri + t] = r;
}
