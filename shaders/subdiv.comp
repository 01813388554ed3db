#version 450
// Subdivision: applies a Far::StencilTable (CSR, factorized to the cage) to the cage points.
// One thread per refined point: refined[i] = sum_k weights[k] * cage[indices[k]],
// k in [offsets[i], offsets[i] + sizes[i]). Same summation order as SubdivSurface::refineCpu.
#extension GL_EXT_scalar_block_layout : require
layout(local_size_x = 64) in;
layout(scalar, binding = 0) readonly buffer Cage { vec3 cage[]; };
layout(scalar, binding = 1) readonly buffer Sizes { uint sizes[]; };
layout(scalar, binding = 2) readonly buffer Offsets { uint offsets[]; };
layout(scalar, binding = 3) readonly buffer Indices { uint indices[]; };
layout(scalar, binding = 4) readonly buffer Weights { float weights[]; };
layout(scalar, binding = 5) writeonly buffer Refined { vec3 refined[]; };
layout(push_constant) uniform Params {
    uint stencilCount;
} pc;

void main() {
    // 2D grid: more than 65535 workgroups spill into y.
    uint i = (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * gl_WorkGroupSize.x + gl_LocalInvocationID.x;
    if (i >= pc.stencilCount) return;
    uint begin = offsets[i];
    uint end = begin + sizes[i];
    // precise: the same roundings as SubdivSurface::refineCpu (no fused multiply-add), so a
    // DynamicScene refined here equals the CPU's bit for bit.
    precise vec3 p = vec3(0.0);
    for (uint k = begin; k < end; ++k) p += weights[k] * cage[indices[k]];
    refined[i] = p;
}
