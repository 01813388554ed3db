#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require
// An engine-style shader over the installed brickvox_trace.glsl (glslangValidator -I<prefix>/include):
// its own set (1) and bindings (the brickmap's ten buffers at 3..12), its own buffers around
// them, both entry points. BVX_CONSUMER_FRAME: the record path, the grid read from FrameInfo.
layout(local_size_x = 64) in;
#include "brickvox_layout.h"
#ifdef BVX_CONSUMER_FRAME
#include "brickvox_frame.h"
#endif
#define BVX_TRACE_SET 1
#define BVX_TRACE_BINDING 3
#include "brickvox_trace.glsl"

// Names an engine might use itself: the header's are all prefixed.
layout(scalar, set = 1, binding = 0) readonly buffer Rays { Ray rays[]; };
layout(scalar, set = 1, binding = 1) writeonly buffer Hits { Hit hits[]; };
layout(scalar, set = 1, binding = 2) writeonly buffer Heat { uint heat[]; };
#ifdef BVX_CONSUMER_FRAME
layout(scalar, set = 1, binding = 13) readonly buffer Info { FrameInfo info; };
#else
layout(push_constant, scalar) uniform Push { BvxTraceGrid grid; uint count; } pc;
#endif

void main() {
    uint id = gl_GlobalInvocationID.x;
#ifdef BVX_CONSUMER_FRAME
    if (info.status != 0u || id >= 4096u) return;
    BvxTraceGrid g = bvxTraceGridFromFrame(info);
#else
    if (id >= pc.count) return;
    BvxTraceGrid g = pc.grid;
#endif
    Hit h = bvxTraceClosest(g, rays[id], 0u);
    uint cost = bvxTraceCost.x + bvxTraceCost.y + bvxTraceCost.z;
    if ((h.flags & BVX_HIT) != 0u) {
        Ray shadow = Ray(rays[id].origin + h.t * rays[id].dir, 1e-3, vec3(0.0, 1.0, 0.0), 1e30);
        if ((bvxTraceAny(g, shadow, 256u).flags & BVX_HIT) != 0u) h.normal = vec3(0.0);
        cost += bvxTraceCost.x + bvxTraceCost.y + bvxTraceCost.z;
    }
    hits[id] = h;
    heat[id] = cost;
}
