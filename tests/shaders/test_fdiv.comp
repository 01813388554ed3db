#version 450
#extension GL_GOOGLE_include_directive : require
// Test shader for test_snap_vulkan: out[i] = bits of fdivRn(a[i], b[i]) for i < count, operands
// and results passed as raw bits so nothing flushes them on the way.
#include "fdiv.glsl"
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) readonly buffer In { uvec2 operands[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Out { uint quotients[]; };
layout(push_constant) uniform Push { uint count; } pc;
void main() {
    uint i = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * 64u;
    if (i >= pc.count) return;
    uvec2 o = operands[i];
    quotients[i] = floatBitsToUint(fdivRn(uintBitsToFloat(o.x), uintBitsToFloat(o.y)));
}
