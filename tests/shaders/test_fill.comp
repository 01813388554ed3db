#version 450
// Test shader for test_vulkan_context: data[i] = i * 3 for i < count.
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) buffer Out { uint data[]; };
layout(push_constant) uniform Push { uint count; } pc;
void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i < pc.count) data[i] = i * 3u;
}
