#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
// Test shader for test_snap_vulkan: snapTriangle (and the clipped polygon before the integer
// rounding) of snap.glsl for one triangle and snap parameters per invocation.
#include "brickvox_layout.h"
#include "raster.glsl"
#include "snap.glsl"
void emitCell(i64vec3 c) {}  // raster.glsl declares it; nothing here rasterizes

layout(local_size_x = 64) in;
struct SnapCase {
    vec3 p[3];
    vec3 anchor;
    float scale;
    ivec3 cells;  // whole cells from the anchor to the grid origin
    uvec3 dims;
    uint pad;
};
struct SnapResult {
    uint flag;
    int count;   // pieces
    int polyN;   // clipped polygon size (clipFF), 0 for inside / outside triangles
    uint pad;
    int64_t v[MAX_PIECES * 9];
    uint polyHi[27];  // bits of hi and lo (lattice units) of each polygon coordinate
    uint polyLo[27];
};
layout(scalar, set = 0, binding = 0) readonly buffer In { SnapCase cases[]; };
layout(scalar, set = 0, binding = 1) writeonly buffer Out { SnapResult results[]; };
layout(push_constant) uniform Push { uint count; } pc;

void main() {
    uint i = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * 64u;
    if (i >= pc.count) return;
    SnapCase c = cases[i];
    SnapParams sp = snapParamsAnchored(c.anchor, c.cells, 0.0, c.dims, c.scale);
    SnappedTri pieces[MAX_PIECES];
    int count;
    uint flag = snapTriangle(sp, c.p, pieces, count);
    results[i].flag = flag;
    results[i].count = count;
    for (int k = 0; k < MAX_PIECES * 9; ++k) results[i].v[k] = 0l;
    for (int k = 0; k < count; ++k)
        for (int j = 0; j < 3; ++j)
            for (int a = 0; a < 3; ++a) results[i].v[9 * k + 3 * j + a] = pieces[k].v[j][a];
    int n = 0;
    for (int k = 0; k < 27; ++k) {
        results[i].polyHi[k] = 0u;
        results[i].polyLo[k] = 0u;
    }
    if (flag == SNAP_CLIPPED || flag == SNAP_OUTSIDE) {
        FV poly[BVX_MAX_POLY];
        n = clipFF(sp, c.p, poly);
        for (int k = 0; k < n; ++k)
            for (int a = 0; a < 3; ++a) {
                precise float h = poly[k].x[a].hi * BVX_FF_FROM_Y;
                precise float l = poly[k].x[a].lo * BVX_FF_FROM_Y;
                results[i].polyHi[3 * k + a] = floatBitsToUint(h);
                results[i].polyLo[3 * k + a] = floatBitsToUint(l);
            }
    }
    results[i].polyN = n;
}
