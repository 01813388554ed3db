// brickvox_trace.glsl — the brickmap's 3D-DDA ray traversal for an engine's GLSL shaders (and the
// library's own shaders/trace.comp). The twin of the CPU tracer (lib/src/trace/trace_cpu.cpp):
// every formula in the same operation order, with `precise` (no contraction), so hits are bit for
// bit the CPU's. Walk: 3D-DDA over coarse cells, looked up in the sparse tree (brickvox_layout.h:
// TreeNode); an empty tree node is skipped whole (the walk leaves its box through the nearest exit
// face); DDA over an occupied cell's brick's 4x4x4 sub-cells, skip unset mask bits, the watertight triangle test on the sub-cell's triangles; a closest hit
// is accepted only inside the current sub-cell's t-range +- eps, so the first accepted hit is the
// closest (any hit: anywhere in [tmin, tmax]).
//
// Include order (GLSL 450, Vulkan):
//   #extension GL_GOOGLE_include_directive : require
//   #extension GL_EXT_scalar_block_layout : require
//   #include "brickvox_layout.h"   // (this header also includes it and enables scalar layout)
//   #include "brickvox_frame.h"    // optional, before this header: enables bvxTraceGridFromFrame
//   #define BVX_TRACE_SET 0        // optional, default 0: descriptor set of the buffers
//   #define BVX_TRACE_BINDING 0    // optional, default 0: first binding of the buffers
//   #include "brickvox_trace.glsl"
// (glslangValidator -I<dir holding these headers>; installed under <prefix>/include.)
//
// Bindings: the ten result buffers of VulkanBrickmapBuffers (lib/include/brickvox/vulkan.h) at
// ten consecutive bindings of set BVX_TRACE_SET, in that struct's order: b = BVX_TRACE_BINDING,
//   b+0 topNodes    b+1 cellTriBegin   b+2 cellTris   b+3 brickCell
//   b+4 brickMask   b+5 brickSubBegin  b+6 brickTris  b+7 triangleRecords (TriRecord)
//   b+8 subTriBegin b+9 nodes (TreeNode)
// This header declares (readonly, scalar) only the seven the walk reads: b+0, b+4 .. b+9.
// b+1..b+3 may be left out of the engine's descriptor set layout, or bound and left unused.
// Sub-cell s (bvxSubIndex) of brick b, when bit s of its mask is set, is occupied sub-cell
// i = brickSubBegin[b] + (set mask bits below s); its triangles are brickTris[subTriBegin[i] ..
// subTriBegin[i + 1]).
// Names: every global, block and function here starts with bvx / Bvx / BVX_ (with brickvox_frame.h,
// fdiv.glsl adds fdivRn and bvxFdivUnpack).
//
// API:
//   struct BvxTraceGrid { vec3 origin; float cellSize; uvec3 dims; uint bricks; uint triangles; float invSub; uint nodes; };
//     the map's GridDesc, its brick, triangle and tree node counts, and invSub = 4 / cellSize correctly
//     rounded (the host's `4.0f / cellSize`; on the GPU bvxTraceGridFromFrame computes it).
//   BvxTraceGrid bvxTraceGridFromFrame(FrameInfo info)   (only after brickvox_frame.h: record path;
//     pulls in fdiv.glsl's fdivRn, which needs GL_EXT_shader_explicit_arithmetic_types_int64)
//   Hit bvxTraceClosest(BvxTraceGrid g, Ray r, uint maxSteps)   closest hit in [r.tmin, r.tmax]
//   Hit bvxTraceAny(BvxTraceGrid g, Ray r, uint maxSteps)       any hit in [r.tmin, r.tmax] (shadows)
//     maxSteps: cap on cell + sub-cell steps + triangle tests, 0 = none; a capped ray returns
//     flags BVX_CAPPED.
//     Rays with a non-finite origin/direction/tmin/tmax or a zero direction give BVX_INVALID.
//   uint bvxLookupBrick(BvxTraceGrid g, ivec3 cell)   the brick of a coarse cell inside the grid,
//     or BVX_EMPTY (a walk down the tree; brickMask[brick] then gives its sub-cells)
//   uvec3 bvxTraceCost   cells, sub-cells and triangle tests of the last traced ray (heat maps).
//   Both entry points are bvxTraceRay(g, r, maxSteps, anyHit); a shader choosing per ray at run
//   time calls that once rather than both (one inlined copy of the walk instead of two).
//
// Preconditions: the buffers hold a complete build (record path: FrameInfo.status == 0, and the
// build's writes made visible to this shader). Otherwise results are partial but every read stays
// in bounds: brick ids are checked against `bricks`, node ids against `nodes`, triangle ids
// against `triangles`, cells against `dims` (which must describe the bound topNodes buffer).
// Lean on purpose (lavapipe slows every invocation for large private arrays): no arrays, no
// barrier(), no shared memory; per-ray state lives in a few private globals.
#ifndef BRICKVOX_TRACE_GLSL
#define BRICKVOX_TRACE_GLSL

#extension GL_EXT_scalar_block_layout : require  // the buffers below (normally enabled by the includer already)
#include "brickvox_layout.h"

#ifndef BVX_TRACE_SET
#define BVX_TRACE_SET 0
#endif
#ifndef BVX_TRACE_BINDING
#define BVX_TRACE_BINDING 0
#endif

layout(scalar, set = BVX_TRACE_SET, binding = BVX_TRACE_BINDING + 0) readonly buffer BvxTraceTopNodes { TreeNode bvxTopNodes[]; };
layout(scalar, set = BVX_TRACE_SET, binding = BVX_TRACE_BINDING + 4) readonly buffer BvxTraceBrickMask { uvec2 bvxBrickMask[]; };
layout(scalar, set = BVX_TRACE_SET, binding = BVX_TRACE_BINDING + 5) readonly buffer BvxTraceBrickSubBegin { uint bvxBrickSubBegin[]; };
layout(scalar, set = BVX_TRACE_SET, binding = BVX_TRACE_BINDING + 6) readonly buffer BvxTraceBrickTris { uint bvxBrickTris[]; };
layout(scalar, set = BVX_TRACE_SET, binding = BVX_TRACE_BINDING + 7) readonly buffer BvxTraceTriangles { TriRecord bvxTriangles[]; };
layout(scalar, set = BVX_TRACE_SET, binding = BVX_TRACE_BINDING + 8) readonly buffer BvxTraceSubTriBegin { uint bvxSubTriBegin[]; };
layout(scalar, set = BVX_TRACE_SET, binding = BVX_TRACE_BINDING + 9) readonly buffer BvxTraceNodes { TreeNode bvxNodes[]; };

struct BvxTraceGrid {
    vec3 origin;     // GridDesc
    float cellSize;
    uvec3 dims;
    uint bricks;     // valid brick ids are < bricks
    uint triangles;  // valid triangle ids are < triangles
    float invSub;    // 4.0f / cellSize, correctly rounded (as the CPU tracer computes it)
    uint nodes;      // valid node ids are < nodes
};

#ifdef BRICKVOX_FRAME_H
#include "fdiv.glsl"
// The grid of a frame recorded on the GPU (recordBuild): FrameInfo's grid and counts, invSub
// with the correctly rounded division, so it equals the host's 4.0f / cellSize.
BvxTraceGrid bvxTraceGridFromFrame(FrameInfo info) {
    BvxTraceGrid g;
    g.origin = info.grid.origin;
    g.cellSize = info.grid.cellSize;
    g.dims = info.grid.dims;
    g.bricks = info.bricks;
    g.triangles = info.triangles;
    g.invSub = fdivRn(4.0, info.grid.cellSize);
    g.nodes = info.nodes;
    return g;
}
#endif

// Cells, sub-cells and triangle tests of the last ray traced by this invocation.
uvec3 bvxTraceCost;

const float BVX_TRACE_INF = 1.0 / 0.0;  // +infinity (glslang folds it)

// Walk state of the ray being traced (one ray at a time per invocation).
vec3 bvxWo, bvxWd, bvxWinv;
ivec3 bvxWstep, bvxFineDims;
float bvxWh, bvxT0, bvxT1, bvxWeps;
uint bvxSteps;

// t at which the ray crosses fine lattice plane j of axis a.
float bvxCrossT(int a, int j) {
    precise float r = (float(j) * bvxWh - bvxWo[a]) * bvxWinv[a];
    return r;
}
float bvxExitT(int a, int g) { return bvxWstep[a] == 0 ? BVX_TRACE_INF : bvxCrossT(a, g + (bvxWstep[a] > 0 ? 1 : 0)); }
float bvxEntryT(int a, int g) { return bvxWstep[a] == 0 ? -BVX_TRACE_INF : bvxCrossT(a, g + (bvxWstep[a] > 0 ? 0 : 1)); }

// Fine cell index along a at t, clamped to [lo, hi] and made consistent with bvxCrossT.
int bvxFineAt(BvxTraceGrid g, int a, float t, int lo, int hi) {
    precise float p = bvxWstep[a] == 0 ? bvxWo[a] : bvxWo[a] + t * bvxWd[a];
    precise float f = floor(p * g.invSub);
    int i = f < float(lo) ? lo : f > float(hi) ? hi : int(f);
    if (bvxWstep[a] == 0) return i;
    if (bvxEntryT(a, i) > t && i - bvxWstep[a] >= lo && i - bvxWstep[a] <= hi) i -= bvxWstep[a];
    else if (bvxExitT(a, i) < t && i + bvxWstep[a] >= lo && i + bvxWstep[a] <= hi) i += bvxWstep[a];
    return i;
}

// Axis of the smallest of three t values; ties go to the lower axis (as on the CPU).
int bvxArgMin3(vec3 t) {
    if (t.x <= t.y && t.x <= t.z) return 0;
    return t.y <= t.z ? 1 : 2;
}
float bvxMin3(vec3 t) { return min(t.x, min(t.y, t.z)); }

bool bvxFinite3(vec3 v) { return !any(isnan(v)) && !any(isinf(v)); }

// The watertight ray/triangle test (Woop, Benthin and Wald), lib/src/trace/intersect.h's
// shearRay and intersectTriangle operation for operation. Per-ray shear, set by bvxShearRay.
ivec3 bvxShearK;  // kx, ky, kz
vec3 bvxShearO, bvxShearS;  // origin permuted (kx, ky, kz); (sx, sy, sz)

void bvxShearRay(vec3 o, vec3 d) {
    vec3 ad = abs(d);
    int kz = ad.x >= ad.y && ad.x >= ad.z ? 0 : ad.y >= ad.z ? 1 : 2;
    int kx = kz == 2 ? 0 : kz + 1;
    int ky = kx == 2 ? 0 : kx + 1;
    if (d[kz] < 0.0) {
        int k = kx;
        kx = ky;
        ky = k;
    }
    bvxShearK = ivec3(kx, ky, kz);
    bvxShearO = vec3(o[kx], o[ky], o[kz]);
    precise float sz = 1.0 / d[kz];
    precise float sx = d[kx] * sz;
    precise float sy = d[ky] * sz;
    bvxShearS = vec3(sx, sy, sz);
}

// intersect.h's productError and edgeFunction: the exact sign of a*b - c*d (Dekker's product
// when the rounded products are equal).
float bvxProductError(float a, float b, float p) {
    precise float ta = 4097.0 * a;
    precise float ah = ta - (ta - a);
    precise float al = a - ah;
    precise float tb = 4097.0 * b;
    precise float bh = tb - (tb - b);
    precise float bl = b - bh;
    precise float e = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
    return e;
}

float bvxEdgeFunction(float a, float b, float c, float d) {
    precise float p = a * b;
    precise float q = c * d;
    precise float e = p - q;
    if (e != 0.0) return e;
    precise float f = bvxProductError(a, b, p) - bvxProductError(c, d, q);
    return f;
}

bool bvxIntersectTriangle(TriRecord tr, out float t, out float u, out float v) {
    int kx = bvxShearK.x, ky = bvxShearK.y, kz = bvxShearK.z;
    precise float az = tr.v0[kz] - bvxShearO.z, bz = tr.v1[kz] - bvxShearO.z, cz = tr.v2[kz] - bvxShearO.z;
    precise float ax = (tr.v0[kx] - bvxShearO.x) - bvxShearS.x * az, ay = (tr.v0[ky] - bvxShearO.y) - bvxShearS.y * az;
    precise float bx = (tr.v1[kx] - bvxShearO.x) - bvxShearS.x * bz, by = (tr.v1[ky] - bvxShearO.y) - bvxShearS.y * bz;
    precise float cx = (tr.v2[kx] - bvxShearO.x) - bvxShearS.x * cz, cy = (tr.v2[ky] - bvxShearO.y) - bvxShearS.y * cz;
    precise float eu = bvxEdgeFunction(cx, by, cy, bx);
    precise float ev = bvxEdgeFunction(ax, cy, ay, cx);
    precise float ew = bvxEdgeFunction(bx, ay, by, ax);
    t = 0.0;
    u = 0.0;
    v = 0.0;
    if ((eu < 0.0 || ev < 0.0 || ew < 0.0) && (eu > 0.0 || ev > 0.0 || ew > 0.0)) return false;
    precise float det = eu + ev + ew;
    if (det == 0.0 || isnan(det) || isinf(det)) return false;  // overflow: no decision in float
    precise float tt = eu * (bvxShearS.z * az) + ev * (bvxShearS.z * bz) + ew * (bvxShearS.z * cz);
    precise float inv = 1.0 / det;
    t = tt * inv;
    u = ev * inv;
    v = ew * inv;
    return !isnan(t) && !isinf(t);
}

// Acceptance epsilon of the ray (in t): the CPU tracer's traceEpsilon.
float bvxTraceEpsilon(BvxTraceGrid g, Ray r) {
    vec3 ao = abs(r.origin), ag = abs(g.origin), ad = abs(r.dir);
    precise float extent = float(max(g.dims.x, max(g.dims.y, g.dims.z))) * g.cellSize;
    precise float scale = max(max(ao.x, max(ao.y, ao.z)), max(ag.x, max(ag.y, ag.z)) + extent);
    precise float pos = g.cellSize * (0.25 / 1024.0) + scale * (1.0 / 1048576.0);
    precise float e = pos / max(ad.x, max(ad.y, ad.z));
    return e;
}

Hit bvxMissHit(uint flags) {
    Hit h;
    h.t = BVX_TRACE_INF;
    h.tri = 0xFFFFFFFFu;
    h.u = 0.0;
    h.v = 0.0;
    h.normal = vec3(0.0);
    h.flags = flags;
    return h;
}

bool bvxCapped(uint maxSteps) { return maxSteps != 0u && bvxSteps >= maxSteps; }

// Tests the triangles of occupied sub-cell `sub` (its index in subTriBegin); true when a hit was
// accepted (written to hit) or the step cap was reached (BVX_CAPPED): each test is a step.
bool bvxTestSubCell(BvxTraceGrid g, Ray r, bool anyHit, uint maxSteps, uint sub, float lo, float hi, inout Hit hit) {
    uint begin = bvxSubTriBegin[sub], end = bvxSubTriBegin[sub + 1u];
    float bestT = BVX_TRACE_INF, bestU = 0.0, bestV = 0.0;
    uint best = 0xFFFFFFFFu;
    for (uint i = begin; i < end; ++i) {
        uint tri = bvxBrickTris[i];
        if (tri >= g.triangles) continue;
        if (bvxCapped(maxSteps)) {
            hit.flags = BVX_CAPPED;
            return true;
        }
        bvxSteps++;
        bvxTraceCost.z++;
        float t, u, v;
        if (!bvxIntersectTriangle(bvxTriangles[tri], t, u, v)) continue;
        if (!(t >= r.tmin && t <= r.tmax)) continue;
        if (anyHit) {
            best = tri, bestT = t, bestU = u, bestV = v;
            break;
        }
        if (t < lo || t > hi || !(t < bestT)) continue;
        best = tri, bestT = t, bestU = u, bestV = v;
    }
    if (best == 0xFFFFFFFFu) return false;
    TriRecord tr = bvxTriangles[best];
    hit.t = bestT;
    hit.tri = best;
    hit.u = bestU;
    hit.v = bestV;
    vec3 n = cross(tr.v1 - tr.v0, tr.v2 - tr.v0);
    hit.normal = dot(n, n) > 0.0 ? normalize(n) : vec3(0.0);
    hit.flags = BVX_HIT;
    return true;
}

// Walks brick b of coarse cell c from tCur; true when the ray is done (hit, capped or ended).
bool bvxWalkBrick(BvxTraceGrid g, Ray r, bool anyHit, uint maxSteps, uint b, ivec3 c, float tCur, inout Hit hit) {
    uvec2 mask = bvxBrickMask[b];
    ivec3 f;
    vec3 tMaxF;
    for (int a = 0; a < 3; ++a) {
        f[a] = bvxFineAt(g, a, tCur, 4 * c[a], 4 * c[a] + 3);
        tMaxF[a] = bvxExitT(a, f[a]);
    }
    float tSub = tCur;
    for (int it = 0; it < 12; ++it) {
        if (bvxCapped(maxSteps)) {
            hit.flags = BVX_CAPPED;
            return true;
        }
        bvxSteps++;
        bvxTraceCost.y++;
        float tSubExit = bvxMin3(tMaxF);
        uint s = bvxSubIndex(uvec3(f - 4 * c));
        uint bit = s < 32u ? (mask.x >> s) & 1u : (mask.y >> (s - 32u)) & 1u;
        if (bit != 0u) {
            precise float lo = tSub - bvxWeps;
            precise float hi = tSubExit + bvxWeps;
            // Rank of s among the brick's occupied sub-cells: the set mask bits below it.
            int below = s < 32u ? bitCount(mask.x & ((1u << s) - 1u)) : bitCount(mask.x) + bitCount(mask.y & ((1u << (s - 32u)) - 1u));
            if (bvxTestSubCell(g, r, anyHit, maxSteps, bvxBrickSubBegin[b] + uint(below), lo, hi, hit)) return true;
        }
        if (tSubExit >= bvxT1) return true;
        int a = bvxArgMin3(tMaxF);
        f[a] += bvxWstep[a];
        if (f[a] < 4 * c[a] || f[a] > 4 * c[a] + 3) return false;
        tSub = max(tSub, tSubExit);
        tMaxF[a] = bvxExitT(a, f[a]);
    }
    return false;
}

// Cell lookups of the ray being traced: the cached block (level-1 node: its mask and first brick)
// and the tree's levels, as the CPU tracer keeps them (trace_cpu.cpp).
ivec3 bvxBlock;
uvec2 bvxBlockMask;
uint bvxBlockChild, bvxLevels;
uvec3 bvxTop;

// Rank of bit `digit` among the set bits of mask (the bits below it).
uint bvxRank(uvec2 mask, uint digit) {
    return uint(digit < 32u ? bitCount(mask.x & ((1u << digit) - 1u)) : bitCount(mask.x) + bitCount(mask.y & ((1u << (digit - 32u)) - 1u)));
}
bool bvxBit(uvec2 mask, uint digit) { return ((digit < 32u ? mask.x >> digit : mask.y >> (digit - 32u)) & 1u) != 0u; }

// The walk down to c's block, cached (mask 0 when there is none); false, with emptyLog, when the
// empty box around c is larger than a block (the CPU tracer's lookupBlock).
bool bvxEnterBlock(BvxTraceGrid g, ivec3 c, out int emptyLog) {
    emptyLog = 0;
    int s = 2 * int(bvxLevels);
    TreeNode top = bvxTopNodes[bvxCellIndex(uvec3(c >> s), bvxTop)];
    uvec2 mask = uvec2(top.maskLo, top.maskHi);
    uint first = top.child;
    int k = int(bvxLevels);
    if (mask == uvec2(0u) && k >= int(BVX_JUMP_MIN_LOG)) {
        bvxBlock = ivec3(-1);
        emptyLog = k;
        return false;
    }
    for (; k > 1; --k) {
        int sh = 2 * (k - 1);
        uint digit = bvxSubIndex(uvec3((c >> sh) & 3));
        if (!bvxBit(mask, digit)) {
            if (k - 1 >= int(BVX_JUMP_MIN_LOG)) {
                bvxBlock = ivec3(-1);
                emptyLog = k - 1;
                return false;
            }
            mask = uvec2(0u);
            break;
        }
        uint n = first + bvxRank(mask, digit);
        if (n >= g.nodes) {  // an incomplete tree: treat as empty
            mask = uvec2(0u);
            break;
        }
        TreeNode node = bvxNodes[n];
        mask = uvec2(node.maskLo, node.maskHi);
        first = node.child;
    }
    bvxBlockMask = mask;
    bvxBlockChild = first;
    bvxBlock = c >> 2;
    return true;
}

// The brick of cell c, or BVX_EMPTY with emptyLog = log4 of the edge (in cells) of the aligned
// empty box around c to jump over (0: step to the next cell).
uint bvxFindBrick(BvxTraceGrid g, ivec3 c, out int emptyLog) {
    emptyLog = 0;
    if (bvxBlock != (c >> 2) && !bvxEnterBlock(g, c, emptyLog)) return BVX_EMPTY;
    uint digit = bvxSubIndex(uvec3(c & 3));
    if (!bvxBit(bvxBlockMask, digit)) return BVX_EMPTY;
    return bvxBlockChild + bvxRank(bvxBlockMask, digit);
}

// The brick of coarse cell `cell` (inside the grid), or BVX_EMPTY: one walk down the tree.
uint bvxLookupBrick(BvxTraceGrid g, ivec3 cell) {
    bvxLevels = bvxTreeLevels(g.dims);
    bvxTop = bvxTopDims(g.dims, bvxLevels);
    bvxBlock = ivec3(-1);
    int emptyLog;
    return bvxFindBrick(g, cell, emptyLog);
}

// One ray: closest hit, or any hit when anyHit. Resets bvxTraceCost.
Hit bvxTraceRay(BvxTraceGrid g, Ray r, uint maxSteps, bool anyHit) {
    bvxTraceCost = uvec3(0u);
    bvxSteps = 0u;
    if (!bvxFinite3(r.origin) || !bvxFinite3(r.dir) || isnan(r.tmin) || isnan(r.tmax)) return bvxMissHit(BVX_INVALID);
    // Setup: relative origin, reciprocal direction, clip to the grid box.
    bvxWh = g.cellSize * 0.25;
    bvxT0 = r.tmin;
    bvxT1 = r.tmax;
    bool moves = false, outside = false;
    for (int a = 0; a < 3; ++a) {
        precise float o = r.origin[a] - g.origin[a];
        bvxWo[a] = o;
        bvxWd[a] = r.dir[a];
        bvxFineDims[a] = int(g.dims[a] * 4u);
        precise float inv = 1.0 / r.dir[a];
        if (r.dir[a] != 0.0 && !isinf(inv)) {
            moves = true;
            bvxWinv[a] = inv;
            bvxWstep[a] = r.dir[a] > 0.0 ? 1 : -1;
            float lo = bvxCrossT(a, 0), hi = bvxCrossT(a, bvxFineDims[a]);
            if (bvxWstep[a] < 0) {
                float x = lo;
                lo = hi;
                hi = x;
            }
            bvxT0 = max(bvxT0, lo);
            bvxT1 = min(bvxT1, hi);
        } else {
            bvxWinv[a] = 0.0;
            bvxWstep[a] = 0;
            precise float size = float(bvxFineDims[a]) * bvxWh;
            if (o < 0.0 || o > size) outside = true;
        }
    }
    if (!moves) return bvxMissHit(BVX_INVALID);
    Hit hit = bvxMissHit(0u);
    if (outside || !(bvxT0 <= bvxT1)) return hit;
    bvxWeps = bvxTraceEpsilon(g, r);
    bvxShearRay(r.origin, r.dir);

    ivec3 c;
    vec3 tMaxC;
    for (int a = 0; a < 3; ++a) {
        c[a] = bvxFineAt(g, a, bvxT0, 0, bvxFineDims[a] - 1) >> 2;
        tMaxC[a] = bvxExitT(a, 4 * c[a] + (bvxWstep[a] < 0 ? 0 : 3));
    }
    float tCur = bvxT0;
    bvxLevels = bvxTreeLevels(g.dims);
    bvxTop = bvxTopDims(g.dims, bvxLevels);
    bvxBlock = ivec3(-1);
    int maxIter = int(g.dims.x + g.dims.y + g.dims.z) + 3;
    for (int it = 0; it < maxIter; ++it) {
        if (bvxCapped(maxSteps)) {
            hit.flags = BVX_CAPPED;
            return hit;
        }
        bvxSteps++;
        bvxTraceCost.x++;
        int emptyLog;
        uint b = bvxFindBrick(g, c, emptyLog);
        if (b != BVX_EMPTY && b < g.bricks) {
            if (bvxWalkBrick(g, r, anyHit, maxSteps, b, c, tCur, hit)) return hit;
        }
        if (emptyLog == 0) {
            float tCellExit = bvxMin3(tMaxC);
            if (tCellExit >= bvxT1) return hit;
            int a = bvxArgMin3(tMaxC);
            c[a] += bvxWstep[a];
            if (c[a] < 0 || c[a] >= int(g.dims[a])) return hit;
            tCur = max(tCur, tCellExit);
            tMaxC[a] = bvxExitT(a, 4 * c[a] + (bvxWstep[a] < 0 ? 0 : 3));
            continue;
        }
        // Past the empty box of 4^emptyLog cells around c (the CPU tracer's jump).
        int sh = 2 * emptyLog;
        ivec3 lo = (c >> sh) << sh;
        ivec3 hi = min(lo + ((1 << sh) - 1), ivec3(g.dims) - 1);
        vec3 tBox;
        for (int a = 0; a < 3; ++a) tBox[a] = bvxExitT(a, 4 * (bvxWstep[a] < 0 ? lo[a] : hi[a]) + (bvxWstep[a] < 0 ? 0 : 3));
        float tExit = bvxMin3(tBox);
        if (tExit >= bvxT1) return hit;
        int x = bvxArgMin3(tBox);
        for (int a = 0; a < 3; ++a) {
            if (a == x || bvxWstep[a] == 0) continue;
            int v = bvxFineAt(g, a, tExit, 4 * lo[a], 4 * hi[a] + 3) >> 2;
            c[a] = bvxWstep[a] > 0 ? max(c[a], v) : min(c[a], v);
        }
        c[x] = bvxWstep[x] > 0 ? hi[x] + 1 : lo[x] - 1;
        if (c[x] < 0 || c[x] >= int(g.dims[x])) return hit;
        tCur = max(tCur, tExit);
        for (int a = 0; a < 3; ++a) tMaxC[a] = bvxExitT(a, 4 * c[a] + (bvxWstep[a] < 0 ? 0 : 3));
    }
    return hit;
}

// The closest hit of r in [r.tmin, r.tmax]; maxSteps 0 = no cap (else BVX_CAPPED when reached).
Hit bvxTraceClosest(BvxTraceGrid g, Ray r, uint maxSteps) { return bvxTraceRay(g, r, maxSteps, false); }
// Any hit of r in [r.tmin, r.tmax] (not necessarily the closest): occlusion / shadow rays.
Hit bvxTraceAny(BvxTraceGrid g, Ray r, uint maxSteps) { return bvxTraceRay(g, r, maxSteps, true); }

#endif
