#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require
// Stage `trace`: one thread per ray. The same walk as lib/src/trace/trace_cpu.cpp, formula for
// formula and in the same operation order, with `precise` (no contraction), so the CPU and GPU
// take the same decisions: 3D-DDA over coarse cells, skip cells without a brick, DDA over the
// brick's 4x4x4 sub-cells, skip unset mask bits, Möller–Trumbore on the listed triangles, accept
// a closest hit only inside the sub-cell's t-range +- eps (any hit: anywhere in [tmin, tmax]).
// Bindings: the builder's result buffers (no copies), then rays, hits and optional costs.
layout(local_size_x = 64) in;
#include "brickvox_layout.h"

layout(scalar, binding = 0) readonly buffer CellBrick { uint cellBrick[]; };
layout(scalar, binding = 1) readonly buffer CellTriBegin { uint cellTriBegin[]; };  // bound, unused by the walk
layout(scalar, binding = 2) readonly buffer CellTris { uint cellTris[]; };          // bound, unused by the walk
layout(scalar, binding = 3) readonly buffer BrickCell { uint brickCell[]; };        // bound, unused by the walk
layout(scalar, binding = 4) readonly buffer BrickMask { uvec2 brickMask[]; };
layout(scalar, binding = 5) readonly buffer BrickTriBegin { uint brickTriBegin[]; };
layout(scalar, binding = 6) readonly buffer BrickTris { uint brickTris[]; };
layout(scalar, binding = 7) readonly buffer Triangles { TriRecord triangles[]; };
layout(scalar, binding = 8) readonly buffer Rays { Ray rays[]; };
layout(scalar, binding = 9) writeonly buffer Hits { Hit hits[]; };
layout(scalar, binding = 10) writeonly buffer Costs { uvec4 costs[]; };  // cells, sub-cells, tests, 0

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
} pc;

const float INF = 1.0 / 0.0;  // +infinity (glslang folds it)

// Walk state (one ray per invocation).
vec3 wo, wd, winv;
ivec3 wstep, fineDims;
float wh, t0, t1, weps;
uvec3 cost;
uint steps;

float crossT(int a, int j) {
    precise float r = (float(j) * wh - wo[a]) * winv[a];
    return r;
}
float exitT(int a, int g) { return wstep[a] == 0 ? INF : crossT(a, g + (wstep[a] > 0 ? 1 : 0)); }
float entryT(int a, int g) { return wstep[a] == 0 ? -INF : crossT(a, g + (wstep[a] > 0 ? 0 : 1)); }

int fineAt(int a, float t, int lo, int hi) {
    precise float p = wstep[a] == 0 ? wo[a] : wo[a] + t * wd[a];
    precise float f = floor(p * pc.invSub);
    int g = f < float(lo) ? lo : f > float(hi) ? hi : int(f);
    if (wstep[a] == 0) return g;
    if (entryT(a, g) > t && g - wstep[a] >= lo && g - wstep[a] <= hi) g -= wstep[a];
    else if (exitT(a, g) < t && g + wstep[a] >= lo && g + wstep[a] <= hi) g += wstep[a];
    return g;
}

int argMin3(vec3 t) {
    if (t.x <= t.y && t.x <= t.z) return 0;
    return t.y <= t.z ? 1 : 2;
}
float min3(vec3 t) { return min(t.x, min(t.y, t.z)); }

bool finite3(vec3 v) { return !any(isnan(v)) && !any(isinf(v)); }

// lib/src/trace/intersect.h intersectTriangle
bool intersectTriangle(TriRecord tr, vec3 o, vec3 d, out float t, out float u, out float v) {
    precise float px = d.y * tr.e2.z - d.z * tr.e2.y;
    precise float py = d.z * tr.e2.x - d.x * tr.e2.z;
    precise float pz = d.x * tr.e2.y - d.y * tr.e2.x;
    precise float det = tr.e1.x * px + tr.e1.y * py + tr.e1.z * pz;
    t = 0.0;
    u = 0.0;
    v = 0.0;
    if (det == 0.0 || isnan(det)) return false;
    precise float sx = o.x - tr.v0.x, sy = o.y - tr.v0.y, sz = o.z - tr.v0.z;
    precise float uu = sx * px + sy * py + sz * pz;
    precise float qx = sy * tr.e1.z - sz * tr.e1.y;
    precise float qy = sz * tr.e1.x - sx * tr.e1.z;
    precise float qz = sx * tr.e1.y - sy * tr.e1.x;
    precise float vv = d.x * qx + d.y * qy + d.z * qz;
    precise float uv = uu + vv;
    if (det > 0.0) {
        if (uu < 0.0 || vv < 0.0 || uv > det) return false;
    } else {
        if (uu > 0.0 || vv > 0.0 || uv < det) return false;
    }
    precise float inv = 1.0 / det;
    precise float tt = tr.e2.x * qx + tr.e2.y * qy + tr.e2.z * qz;
    t = tt * inv;
    u = uu * inv;
    v = vv * inv;
    return true;
}

float traceEpsilon(Ray r) {
    vec3 ao = abs(r.origin), ag = abs(pc.origin), ad = abs(r.dir);
    precise float extent = float(max(pc.dims.x, max(pc.dims.y, pc.dims.z))) * pc.cellSize;
    precise float scale = max(max(ao.x, max(ao.y, ao.z)), max(ag.x, max(ag.y, ag.z)) + extent);
    precise float pos = pc.cellSize * (0.25 / 1024.0) + scale * (1.0 / 1048576.0);
    precise float e = pos / max(ad.x, max(ad.y, ad.z));
    return e;
}

Hit missHit(uint flags) {
    Hit h;
    h.t = INF;
    h.tri = 0xFFFFFFFFu;
    h.u = 0.0;
    h.v = 0.0;
    h.normal = vec3(0.0);
    h.flags = flags;
    return h;
}

bool capped() { return pc.maxSteps != 0u && steps >= pc.maxSteps; }

// Tests the triangles of sub-cell `sub`; true when a hit was accepted (written to hit).
bool testSubCell(Ray r, uint sub, float lo, float hi, inout Hit hit) {
    uint begin = brickTriBegin[sub], end = brickTriBegin[sub + 1u];
    float bestT = INF, bestU = 0.0, bestV = 0.0;
    uint best = 0xFFFFFFFFu;
    for (uint i = begin; i < end; ++i) {
        uint tri = brickTris[i];
        if (tri >= pc.triangles) continue;
        cost.z++;
        float t, u, v;
        if (!intersectTriangle(triangles[tri], r.origin, r.dir, t, u, v)) continue;
        if (!(t >= r.tmin && t <= r.tmax)) continue;
        if ((pc.flags & TRACE_ANY_HIT) != 0u) {
            best = tri, bestT = t, bestU = u, bestV = v;
            break;
        }
        if (t < lo || t > hi || !(t < bestT)) continue;
        best = tri, bestT = t, bestU = u, bestV = v;
    }
    if (best == 0xFFFFFFFFu) return false;
    TriRecord tr = triangles[best];
    hit.t = bestT;
    hit.tri = best;
    hit.u = bestU;
    hit.v = bestV;
    vec3 n = cross(tr.e1, tr.e2);
    hit.normal = dot(n, n) > 0.0 ? normalize(n) : vec3(0.0);
    hit.flags = BVX_HIT;
    return true;
}

// Walks brick b of coarse cell c from tCur; true when the ray is done (hit, capped or ended).
bool walkBrick(Ray r, uint b, ivec3 c, float tCur, inout Hit hit) {
    uvec2 mask = brickMask[b];
    ivec3 f;
    vec3 tMaxF;
    for (int a = 0; a < 3; ++a) {
        f[a] = fineAt(a, tCur, 4 * c[a], 4 * c[a] + 3);
        tMaxF[a] = exitT(a, f[a]);
    }
    float tSub = tCur;
    for (int it = 0; it < 12; ++it) {
        if (capped()) {
            hit.flags = BVX_CAPPED;
            return true;
        }
        steps++;
        cost.y++;
        float tSubExit = min3(tMaxF);
        uint s = bvxSubIndex(uvec3(f - 4 * c));
        uint bit = s < 32u ? (mask.x >> s) & 1u : (mask.y >> (s - 32u)) & 1u;
        if (bit != 0u) {
            precise float lo = tSub - weps;
            precise float hi = tSubExit + weps;
            if (testSubCell(r, b * BVX_BRICK_CELLS + s, lo, hi, hit)) return true;
        }
        if (tSubExit >= t1) return true;
        int a = argMin3(tMaxF);
        f[a] += wstep[a];
        if (f[a] < 4 * c[a] || f[a] > 4 * c[a] + 3) return false;
        tSub = max(tSub, tSubExit);
        tMaxF[a] = exitT(a, f[a]);
    }
    return false;
}

Hit traceRay(Ray r) {
    if (!finite3(r.origin) || !finite3(r.dir) || isnan(r.tmin) || isnan(r.tmax)) return missHit(BVX_INVALID);
    // Setup: relative origin, reciprocal direction, clip to the grid box.
    wh = pc.cellSize * 0.25;
    t0 = r.tmin;
    t1 = r.tmax;
    bool moves = false, outside = false;
    for (int a = 0; a < 3; ++a) {
        precise float o = r.origin[a] - pc.origin[a];
        wo[a] = o;
        wd[a] = r.dir[a];
        fineDims[a] = int(pc.dims[a] * 4u);
        precise float inv = 1.0 / r.dir[a];
        if (r.dir[a] != 0.0 && !isinf(inv)) {
            moves = true;
            winv[a] = inv;
            wstep[a] = r.dir[a] > 0.0 ? 1 : -1;
            float lo = crossT(a, 0), hi = crossT(a, fineDims[a]);
            if (wstep[a] < 0) {
                float x = lo;
                lo = hi;
                hi = x;
            }
            t0 = max(t0, lo);
            t1 = min(t1, hi);
        } else {
            winv[a] = 0.0;
            wstep[a] = 0;
            precise float size = float(fineDims[a]) * wh;
            if (o < 0.0 || o > size) outside = true;
        }
    }
    if (!moves) return missHit(BVX_INVALID);
    Hit hit = missHit(0u);
    if (outside || !(t0 <= t1)) return hit;
    weps = traceEpsilon(r);

    ivec3 c;
    vec3 tMaxC;
    for (int a = 0; a < 3; ++a) {
        c[a] = fineAt(a, t0, 0, fineDims[a] - 1) >> 2;
        tMaxC[a] = exitT(a, 4 * c[a] + (wstep[a] < 0 ? 0 : 3));
    }
    float tCur = t0;
    int maxIter = int(pc.dims.x + pc.dims.y + pc.dims.z) + 3;
    for (int it = 0; it < maxIter; ++it) {
        if (capped()) {
            hit.flags = BVX_CAPPED;
            return hit;
        }
        steps++;
        cost.x++;
        float tCellExit = min3(tMaxC);
        uint b = cellBrick[bvxCellIndex(uvec3(c), pc.dims)];
        if (b != BVX_EMPTY && b < pc.bricks) {
            if (walkBrick(r, b, c, tCur, hit)) return hit;
        }
        if (tCellExit >= t1) return hit;
        int a = argMin3(tMaxC);
        c[a] += wstep[a];
        if (c[a] < 0 || c[a] >= int(pc.dims[a])) return hit;
        tCur = max(tCur, tCellExit);
        tMaxC[a] = exitT(a, 4 * c[a] + (wstep[a] < 0 ? 0 : 3));
    }
    return hit;
}

void main() {
    uint id = (gl_WorkGroupID.x + gl_WorkGroupID.y * gl_NumWorkGroups.x) * gl_WorkGroupSize.x + gl_LocalInvocationID.x;
    if (id >= pc.rayCount) return;
    cost = uvec3(0u);
    steps = 0u;
    hits[id] = traceRay(rays[id]);
    if ((pc.flags & TRACE_WRITE_COSTS) != 0u) costs[id] = uvec4(cost, 0u);
}
