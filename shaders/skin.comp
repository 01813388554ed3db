#version 450
#extension GL_EXT_scalar_block_layout : require
// Linear blend skinning (4 influences), one thread per vertex and instance (gl_GlobalInvocationID.y).
// Instance i reads joint matrices [i * jointCount, (i + 1) * jointCount) and writes
// positions [i * vertexCount, (i + 1) * vertexCount). Same formula as bvx::skinCpu.
layout(local_size_x = 64) in;

layout(scalar, binding = 0) readonly buffer BindPositions { vec3 bindPos[]; };
layout(std430, binding = 1) readonly buffer Joints { uvec4 joints[]; };
layout(std430, binding = 2) readonly buffer Weights { vec4 weights[]; };
layout(std430, binding = 3) readonly buffer JointMatrices { mat4 jointMats[]; };
layout(scalar, binding = 4) writeonly buffer Positions { vec3 outPos[]; };

layout(push_constant, scalar) uniform Push {
    uint vertexCount;
    uint jointCount;  // matrices per instance
    uint rigid;       // 1: no joints/weights, every vertex uses the instance's matrix 0
} pc;

void main() {
    uint v = gl_GlobalInvocationID.x;
    uint inst = gl_GlobalInvocationID.y;
    if (v >= pc.vertexCount) return;
    uint base = inst * pc.jointCount;
    vec4 p = vec4(bindPos[v], 1.0);
    precise vec3 r;  // no contraction: the same rounding on every device
    if (pc.rigid != 0u) {
        r = (jointMats[base] * p).xyz;
    } else {
        uvec4 j = joints[v];
        vec4 w = weights[v];
        r = vec3(0.0);
        for (int i = 0; i < 4; ++i)
            if (w[i] != 0.0) r += w[i] * (jointMats[base + j[i]] * p).xyz;
    }
    outPos[inst * pc.vertexCount + v] = r;
}
