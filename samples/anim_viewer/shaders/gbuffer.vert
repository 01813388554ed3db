#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require
// Stage `gbuffer` (vertex): pulls the frame's world-space triangles straight from the brickmap's
// TriRecord buffer, so the rasterized surface is exactly the one the rays trace. No vertex
// buffers: vertex i is corner i % 3 of triangle i / 3.
#include "brickvox_layout.h"
#include "viewer_layout.h"

layout(scalar, set = 0, binding = 0) readonly buffer Triangles { TriRecord triangles[]; };
layout(push_constant, scalar) uniform Push { RasterPush pc; };

layout(location = 0) out vec3 outPos;
layout(location = 1) flat out vec3 outNormal;
layout(location = 2) flat out uint outTri;

void main() {
    uint tri = uint(gl_VertexIndex) / 3u, corner = uint(gl_VertexIndex) % 3u;
    TriRecord t = triangles[tri];
    vec3 p = corner == 1u ? t.v1 : corner == 2u ? t.v2 : t.v0;
    vec3 n = cross(t.v1 - t.v0, t.v2 - t.v0);
    bool bad = any(isnan(p)) || any(isinf(p)) || !(dot(n, n) > 0.0);
    outPos = p;
    outNormal = bad ? vec3(0.0, 1.0, 0.0) : normalize(n);
    outTri = tri;
    // A rejected (non-finite) triangle is put outside the clip volume.
    gl_Position = bad ? vec4(2.0, 2.0, 2.0, 1.0) : pc.viewProj * vec4(p, 1.0);
}
