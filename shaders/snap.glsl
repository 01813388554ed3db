// GLSL twin of lib/src/core/snap.cpp (snapTriangle): lattice snapping, and the clip of triangles
// that reach past the clip box, with the same fp32 operations in the same order as the CPU (every
// one `precise`, so nothing is contracted to an FMA). No double precision: the clip runs in
// float-float built from correctly rounded add/sub/mul and fdivRn (fdiv.glsl); see snap.cpp for
// the arithmetic, its denormal discipline and its error bound. Needs raster.glsl (SnappedTri) and
// BVX_LATTICE (brickvox_layout.h) first.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_control_flow_attributes : require
#include "fdiv.glsl"

#include "snap_flags.glsl"

// A vertex p snaps to roundEven(fl(fl(p - anchor) * scale)) - offset (grid lattice coordinates);
// the clip box is [clipLo, clipHi] per axis in grid lattice coordinates.
struct SnapParams {
    vec3 anchor;       // world point at grid lattice coordinate -offset (the grid origin unless anchored)
    float scale;       // lattice units per world unit, float(4 * BVX_LATTICE / double(cellSize))
    i64vec3 offset;    // 4 * BVX_LATTICE * (whole cells from the anchor to the grid origin)
    int64_t clipLo;    // -BVX_LATTICE
    i64vec3 clipHi;    // 4 * dims * BVX_LATTICE + BVX_LATTICE
};

// World-anchored snap (the twin of detail::snapParamsAnchored): the grid origin is
// anchor + cellsFromAnchor * cellSize; a static vertex snaps to the same lattice point every frame
// up to the whole-cell shift, whatever the frame's grid. Keep the grid within 1024 coarse cells of
// the anchor (snap.h: the float snap's precision).
SnapParams snapParamsAnchored(vec3 anchor, ivec3 cellsFromAnchor, float cellSize, uvec3 dims, float scale) {
    SnapParams sp;
    sp.anchor = anchor;
    sp.scale = scale;  // float(4 * BVX_LATTICE / double(cellSize)), computed by the host or grid.comp
    sp.offset = i64vec3(cellsFromAnchor) * int64_t(4 * BVX_LATTICE);
    sp.clipLo = -int64_t(BVX_LATTICE);
    sp.clipHi = i64vec3(dims) * int64_t(4 * BVX_LATTICE) + int64_t(BVX_LATTICE);
    return sp;
}

// Grid-relative snap: anchored at the grid origin.
SnapParams snapParams(vec3 origin, float cellSize, uvec3 dims, float scale) {
    return snapParamsAnchored(origin, ivec3(0), cellSize, dims, scale);
}

// ---- Float-float arithmetic (snap.cpp): every float is 0 or a multiple of 2^-123 -------------
const float BVX_FF_FLUSH = 7.888609052210118e-31;           // 2^-100
const float BVX_FF_EXACT_PRODUCT = 1.3234889800848443e-23;  // 2^-76
const float BVX_FF_WORLD = 1.52587890625e-05;               // 2^-16
const float BVX_FF_SCALE = 3.552713678800501e-15;           // 2^-48
const float BVX_FF_TO_Y = 5.421010862427522e-20;            // 2^-64
const float BVX_FF_FROM_Y = 18446744073709551616.0;         // 2^64

struct FF {
    float hi, lo;
};

float ffFtz(float x) { return abs(x) < BVX_FF_FLUSH ? 0.0 : x; }
float ffDivF(float a, float b) { return ffFtz(fdivRn(a, b)); }

FF twoSum(float a, float b) {
    precise float s = a + b;
    precise float bb = s - a;
    precise float ea = a - (s - bb);
    precise float eb = b - bb;
    precise float e = ea + eb;
    return FF(s, e);
}
FF fastTwoSum(float a, float b) {
    precise float s = a + b;
    precise float e = b - (s - a);
    return FF(s, e);
}
void ffSplit(float a, out float h, out float l) {
    precise float c = 4097.0 * a;
    precise float d = c - a;
    precise float hh = c - d;
    precise float ll = a - hh;
    h = hh;
    l = ll;
}
FF twoProd(float a, float b) {
    precise float p = a * b;
    if (abs(p) < BVX_FF_EXACT_PRODUCT) return FF(ffFtz(p), 0.0);
    float ah, al, bh, bl;
    ffSplit(a, ah, al);
    ffSplit(b, bh, bl);
    precise float e1 = ah * bh - p;
    precise float e2 = e1 + ah * bl;
    precise float e3 = e2 + al * bh;
    precise float e = e3 + al * bl;
    return FF(p, ffFtz(e));
}
FF ffAdd(FF a, FF b) {
    FF s = twoSum(a.hi, b.hi);
    FF t = twoSum(a.lo, b.lo);
    precise float e = s.lo + t.hi;
    FF u = fastTwoSum(s.hi, e);
    precise float e2 = u.lo + t.lo;
    return fastTwoSum(u.hi, e2);
}
FF ffNeg(FF a) { return FF(-a.hi, -a.lo); }
FF ffSub(FF a, FF b) { return ffAdd(a, ffNeg(b)); }
FF ffMul(FF a, FF b) {
    FF p = twoProd(a.hi, b.hi);
    precise float m1 = a.hi * b.lo;
    precise float m2 = a.lo * b.hi;
    precise float c = ffFtz(m1) + ffFtz(m2);
    precise float e = p.lo + c;
    return fastTwoSum(p.hi, e);
}
FF ffMulF(FF a, float b) {
    FF p = twoProd(a.hi, b);
    precise float m = a.lo * b;
    precise float e = p.lo + ffFtz(m);
    return fastTwoSum(p.hi, e);
}
FF ffDiv(FF a, FF b) {  // b > 0
    float q1 = ffDivF(a.hi, b.hi);
    FF r = ffSub(a, ffMulF(b, q1));
    float q2 = ffDivF(r.hi, b.hi);
    return twoSum(q1, q2);
}
bool ffLess(FF a, FF b) { return a.hi < b.hi || (a.hi == b.hi && a.lo < b.lo); }

// ---- The clip, in Y = lattice * 2^-64 units (snap.cpp) -----------------------------------------
const int BVX_MAX_POLY = 9;
struct FV {
    FF x[3];
};

float ffMulPow2(float x, int k) {  // snap.cpp mulPow2: x * 2^k by its exponent bits, 0 below 2^-100
    uint u = floatBitsToUint(x);
    int e = int((u >> 23u) & 0xFFu) + k;
    if ((u & 0x7FFFFFFFu) == 0u || e < 27) return 0.0;
    return uintBitsToFloat((u & 0x807FFFFFu) | (uint(e) << 23u));
}
int ffBiasedExponent(float x) { return int((floatBitsToUint(x) >> 23u) & 0xFFu); }

// The crossing of edge k -> f (dk <= 0 < df), interpolated from the end nearer to the plane with
// t = t' * 2^-s (snap.cpp, cut).
FV clipCut(FV k, FV f, FF dk, FF df, int axis, float plane) {
    FF nk = ffNeg(dk);
    bool fromK = !ffLess(df, nk);
    FV a = fromK ? k : f;
    FV b = fromK ? f : k;
    FF num = fromK ? nk : df;
    FF den = ffSub(df, dk);
    FV x = a;
    x.x[axis] = FF(plane, 0.0);
    if (num.hi == 0.0) return x;
    int s = ffBiasedExponent(den.hi) - ffBiasedExponent(num.hi);
    FF t = ffDiv(FF(ffMulPow2(num.hi, s), ffMulPow2(num.lo, s)), den);
    [[dont_unroll]] for (int j = 0; j < 3; ++j) {
        if (j == axis) continue;
        FF dj = ffSub(b.x[j], a.x[j]);
        FF p = ffMul(t, dj);
        x.x[j] = ffAdd(a.x[j], FF(ffMulPow2(p.hi, -s), ffMulPow2(p.lo, -s)));
    }
    return x;
}

// Keeps the deepest run of vertices with sign * (x[axis] - plane) <= 0 (snap.cpp, clipPlane).
int clipPlane(FV inp[BVX_MAX_POLY], int n, out FV outp[BVX_MAX_POLY], int axis, float plane, bool upper) {
    FF d[BVX_MAX_POLY];
    bool inside[BVX_MAX_POLY];
    int nin = 0;
    for (int i = 0; i < n; ++i) {
        FF v = ffAdd(inp[i].x[axis], FF(-plane, 0.0));
        d[i] = upper ? v : ffNeg(v);
        inside[i] = d[i].hi <= 0.0;
        nin += inside[i] ? 1 : 0;
    }
    if (nin == n) {
        for (int i = 0; i < n; ++i) outp[i] = inp[i];
        return n;
    }
    if (nin == 0) return 0;
    int best = -1;
    FF bestDepth = FF(0.0, 0.0);
    for (int i = 0; i < n; ++i) {
        if (!inside[i] || inside[(i + n - 1) % n]) continue;
        FF depth = d[i];
        for (int j = (i + 1) % n; inside[j]; j = (j + 1) % n)
            if (ffLess(d[j], depth)) depth = d[j];
        if (best < 0 || ffLess(depth, bestDepth)) {
            best = i;
            bestDepth = depth;
        }
    }
    int last = best;
    while (inside[(last + 1) % n]) last = (last + 1) % n;
    // The entry cut (before the run) and the exit cut (after it), from one call site: the clip is
    // the rare path, keep its code small.
    FV cuts[2];
    bool has[2];
    [[dont_unroll]] for (int c = 0; c < 2; ++c) {
        int v = c == 0 ? best : last;
        int w = c == 0 ? (best + n - 1) % n : (last + 1) % n;
        has[c] = d[v].hi < 0.0;
        if (has[c]) cuts[c] = clipCut(inp[v], inp[w], d[v], d[w], axis, plane);
    }
    int o = 0;
    if (has[0]) outp[o++] = cuts[0];
    for (int j = best;; j = (j + 1) % n) {
        outp[o++] = inp[j];
        if (j == last) break;
    }
    if (has[1]) outp[o++] = cuts[1];
    return o;
}

int clipFF(SnapParams sp, vec3 p[3], out FV poly[BVX_MAX_POLY]) {
    precise float sigma = ffFtz(sp.scale * BVX_FF_SCALE);
    FF off[3];
    for (int i = 0; i < 3; ++i) {
        float h = float(sp.offset[i]);
        float l = float(sp.offset[i] - int64_t(h));
        precise float hy = h * BVX_FF_TO_Y;
        precise float ly = l * BVX_FF_TO_Y;
        off[i] = FF(hy, ly);
    }
    [[dont_unroll]] for (int k = 0; k < 3; ++k)
        [[dont_unroll]] for (int i = 0; i < 3; ++i) {
            precise float pa = p[k][i] * BVX_FF_WORLD;
            precise float pb = sp.anchor[i] * BVX_FF_WORLD;
            float a = ffFtz(pa);
            float b = ffFtz(pb);
            FF d = twoSum(a, -b);
            poly[k].x[i] = ffSub(ffMulF(d, sigma), off[i]);
        }
    FV tmp[BVX_MAX_POLY];
    int n = 3;
    [[dont_unroll]] for (int q = 0; q < 6 && n >= 3; ++q) {  // x lo, x hi, y lo, y hi, z lo, z hi
        int axis = q >> 1;
        bool upper = (q & 1) != 0;
        precise float plane = float(upper ? sp.clipHi[axis] : sp.clipLo) * BVX_FF_TO_Y;
        n = clipPlane(poly, n, tmp, axis, plane, upper);
        for (int k = 0; k < n; ++k) poly[k] = tmp[k];
    }
    return n >= 3 ? n : 0;
}

int64_t roundFF(FF y, int64_t lo, int64_t hi) {
    precise float h = y.hi * BVX_FF_FROM_Y;
    precise float l = y.lo * BVX_FF_FROM_Y;
    if (!(abs(h) < 1073741824.0)) return lo;
    precise float n = roundEven(h);
    precise float r = (h - n) + l;
    int64_t k = int64_t(n);
    if (r > 0.5) k += 1;
    if (r < -0.5) k -= 1;
    return clamp(k, lo, hi);
}

i64vec3 snapFV(FV x, SnapParams sp) {
    i64vec3 r;
    for (int i = 0; i < 3; ++i) r[i] = roundFF(x.x[i], sp.clipLo, sp.clipHi[i]);
    return r;
}

// The common case of snapTriangle without its clip: SNAP_INSIDE (the piece in `t`), SNAP_OUTSIDE
// (far outside on some axis), or SNAP_CLIPPED when the triangle needs snapTriangle's clip. The
// setup stage runs only this and clips the few others in a pass of their own (setup_clip.comp).
uint snapFast(SnapParams sp, vec3 p[3], out SnappedTri t) {
    float f[3][3];
    bool inside = true;
    vec3 fmin = vec3(1e38), fmax = vec3(-1e38);
    vec3 boxLo, boxHi, farLo, farHi;
    const int64_t halfCell = int64_t(BVX_LATTICE / 2);
    for (int i = 0; i < 3; ++i) {
        boxLo[i] = float(sp.clipLo + sp.offset[i]);
        boxHi[i] = float(sp.clipHi[i] + sp.offset[i]);
        farLo[i] = float(sp.offset[i] - halfCell);
        farHi[i] = float(sp.clipHi[i] - int64_t(BVX_LATTICE) + halfCell + sp.offset[i]);
    }
    for (int k = 0; k < 3; ++k) {
        for (int i = 0; i < 3; ++i) {
            precise float d = p[k][i] - sp.anchor[i];
            precise float fi = d * sp.scale;
            f[k][i] = fi;
            inside = inside && fi >= boxLo[i] && fi <= boxHi[i];
            fmin[i] = min(fmin[i], fi);
            fmax[i] = max(fmax[i], fi);
        }
    }
    if (inside) {
        for (int k = 0; k < 3; ++k)
            for (int i = 0; i < 3; ++i) t.v[k][i] = int64_t(roundEven(f[k][i])) - sp.offset[i];
        return SNAP_INSIDE;
    }
    for (int i = 0; i < 3; ++i)
        if (fmax[i] < farLo[i] || fmin[i] > farHi[i]) return SNAP_OUTSIDE;
    return SNAP_CLIPPED;
}

// Fills pieces[0..count-1]; returns SNAP_INSIDE / SNAP_CLIPPED / SNAP_OUTSIDE.
uint snapTriangle(SnapParams sp, vec3 p[3], out SnappedTri pieces[MAX_PIECES], out int count) {
    count = 0;
    const uint fast = snapFast(sp, p, pieces[0]);
    if (fast == SNAP_INSIDE) count = 1;
    if (fast != SNAP_CLIPPED) return fast;
    FV poly[BVX_MAX_POLY];
    int n = clipFF(sp, p, poly);
    if (n < 3) return SNAP_OUTSIDE;
    i64vec3 a = snapFV(poly[0], sp);
    i64vec3 b = snapFV(poly[1], sp);
    for (int k = 2; k < n; ++k) {
        i64vec3 c = snapFV(poly[k], sp);
        pieces[count].v[0] = a;
        pieces[count].v[1] = b;
        pieces[count].v[2] = c;
        b = c;
        ++count;
    }
    return SNAP_CLIPPED;
}
