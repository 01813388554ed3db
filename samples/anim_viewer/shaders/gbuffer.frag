#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require
// Stage `gbuffer` (fragment): position, geometric normal, albedo (a palette colour per mesh and
// instance), triangle id + 1.
#include "brickvox_layout.h"
#include "viewer_layout.h"

layout(scalar, set = 0, binding = 0) readonly buffer Triangles { TriRecord triangles[]; };

layout(location = 0) in vec3 inPos;
layout(location = 1) flat in vec3 inNormal;
layout(location = 2) flat in uint inTri;

layout(location = 0) out vec4 outPos;
layout(location = 1) out vec4 outNormal;
layout(location = 2) out vec4 outAlbedo;
layout(location = 3) out uint outTri;

void main() {
    TriRecord t = triangles[inTri];
    outPos = vec4(inPos, 1.0);
    outNormal = vec4(inNormal, 0.0);
    outAlbedo = vec4(viewerAlbedo(t.meshId, t.instanceId), 1.0);
    outTri = inTri + 1u;
}
