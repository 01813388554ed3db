#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require
// Stage `trace`: one thread per ray, over the public traversal header brickvox_trace.glsl (the
// same walk as lib/src/trace/trace_cpu.cpp, bit for bit). Bindings: the builder's ten result
// buffers at 0..9 (no copies; the header reads 0, 4..9), then rays, hits and optional costs.
layout(local_size_x = 64) in;
#include "brickvox_layout.h"
#define BVX_TRACE_SET 0
#define BVX_TRACE_BINDING 0
#include "brickvox_trace.glsl"

layout(scalar, binding = 10) readonly buffer Rays { Ray rays[]; };
layout(scalar, binding = 11) writeonly buffer Hits { Hit hits[]; };
layout(scalar, binding = 12) writeonly buffer Costs { uvec4 costs[]; };  // cells, sub-cells, tests, 0

const uint TRACE_ANY_HIT = 1u;
const uint TRACE_WRITE_COSTS = 2u;

// lib/src/trace/trace_vulkan.cpp TracePush
layout(push_constant, scalar) uniform Trace {
    vec3 origin;     // GridDesc
    float cellSize;
    uvec3 dims;
    uint rayCount;
    uint flags;      // TRACE_*
    uint maxSteps;   // 0 = no cap
    uint bricks;     // valid brick ids are < bricks
    uint triangles;  // valid triangle ids are < triangles
    float invSub;    // 4.0f / cellSize, computed on the host as the CPU tracer does
    uint nodes;      // valid tree node ids are < nodes
} pc;

void main() {
    uint id = (gl_WorkGroupID.x + gl_WorkGroupID.y * gl_NumWorkGroups.x) * gl_WorkGroupSize.x + gl_LocalInvocationID.x;
    if (id >= pc.rayCount) return;
    BvxTraceGrid g;
    g.origin = pc.origin;
    g.cellSize = pc.cellSize;
    g.dims = pc.dims;
    g.bricks = pc.bricks;
    g.triangles = pc.triangles;
    g.invSub = pc.invSub;
    g.nodes = pc.nodes;
    // One inlined walk for both kinds (bvxTraceClosest / bvxTraceAny are this call with a constant).
    hits[id] = bvxTraceRay(g, rays[id], pc.maxSteps, (pc.flags & TRACE_ANY_HIT) != 0u);
    if ((pc.flags & TRACE_WRITE_COSTS) != 0u) costs[id] = uvec4(bvxTraceCost, 0u);
}
