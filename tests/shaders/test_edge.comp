#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require
// Test shader for test_snap_vulkan: out[i] = bits of bvxEdgeFunction(a, b, c, d) (brickvox_trace.glsl,
// the watertight test's exact-sign edge function) for i < count, operands and results as raw bits.
// The traversal's buffers go to set 1, which nothing here reads.
#define BVX_TRACE_SET 1
#include "brickvox_trace.glsl"
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) readonly buffer In { uvec4 operands[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Out { uint results[]; };
layout(push_constant) uniform Push { uint count; } pc;
void main() {
    uint i = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * 64u;
    if (i >= pc.count) return;
    uvec4 o = operands[i];
    results[i] = floatBitsToUint(bvxEdgeFunction(uintBitsToFloat(o.x), uintBitsToFloat(o.y), uintBitsToFloat(o.z), uintBitsToFloat(o.w)));
}
