#include "core/snap.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

// Compiled with -ffp-contract=off: every float operation below is one correctly rounded IEEE
// operation, in the order written, as in shaders/snap.glsl (all `precise`).

namespace bvx::detail {

SnapParams snapParams(const GridDesc& g) { return snapParamsAnchored(g, g.origin, glm::ivec3(0)); }

SnapParams snapParamsAnchored(const GridDesc& g, glm::vec3 anchor, glm::ivec3 cellsFromAnchor) {
    SnapParams sp;
    sp.anchor = anchor;
    sp.scale = float(double(4 * layout::BVX_LATTICE) / double(g.cellSize));
    sp.clipLo = -layout::BVX_LATTICE;
    for (int i = 0; i < 3; ++i) {
        sp.offset[i] = i64(4 * layout::BVX_LATTICE) * cellsFromAnchor[i];
        sp.clipHi[i] = i64(4) * g.dims[i] * layout::BVX_LATTICE + layout::BVX_LATTICE;
    }
    const i64 half = layout::BVX_LATTICE / 2;
    for (int i = 0; i < 3; ++i) {
        sp.boxLo[i] = float(sp.clipLo + sp.offset[i]);
        sp.boxHi[i] = float(sp.clipHi[i] + sp.offset[i]);
        sp.farLo[i] = float(sp.offset[i] - half);
        sp.farHi[i] = float(sp.clipHi[i] - layout::BVX_LATTICE + half + sp.offset[i]);
    }
    return sp;
}

namespace {

// ---- Float-float arithmetic that the GPU reproduces bit for bit ------------------------------
// A value is hi + lo (|lo| <= ulp(hi) / 2 after normalisation). Only correctly rounded fp32 add,
// sub and mul (Vulkan guarantees those) and the correctly rounded division fdivRn are used.
//
// Denormals: a GPU may flush them, the CPU does not. So no value here is ever subnormal: every
// float is 0 or a multiple of 2^-123 (the "grid" G; its nonzero members are >= 2^-123, normal).
// Sums and differences of members of G are exact multiples of 2^-123 and round onto G again, so
// add/sub need nothing; a product or quotient can leave G and is flushed with ftz() (|x| < 2^-100
// becomes 0; every float >= 2^-100 lies on G). Whether the device flushed a tiny intermediate or
// not, ftz() gives 0 for it on both sides. twoProd() keeps its error term only for products
// >= 2^-76, where all of Dekker's partial products are >= 2^-124 (normal) and exact.
//
// Units: the clip works on Y = lattice * 2^-64, computed as
//     (p * 2^-16 - anchor * 2^-16) * (scale * 2^-48) - offset * 2^-64
// (the difference exact by twoSum). The pre-scaling keeps p - anchor below 2^113 for any finite
// input, so with scale <= 2^48 every Y is below 2^114 and every difference below 2^115: Dekker's
// splitter (x 4097) never overflows. Near the grid |Y| <= 2^-44, and the flush threshold 2^-100 is
// 2^-36 lattice units, far below anything that matters. Interpolation parameters, which are
// dimensionless and can be tiny, are carried with a separate power-of-two exponent (cut()).
constexpr float kFlush = 0x1p-100f;
constexpr float kExactProduct = 0x1p-76f;
constexpr float kWorld = 0x1p-16f;    // world coordinates are pre-scaled by this (no overflow)
constexpr float kScale = 0x1p-48f;    // ... and the lattice scale by this: Y = X * 2^-64
constexpr float kToY = 0x1p-64f;      // lattice -> Y units
constexpr float kFromY = 0x1p64f;     // Y -> lattice units

float ftz(float x) { return std::fabs(x) < kFlush ? 0.0f : x; }
// fdivRn of shaders/fdiv.glsl is IEEE division.
float fdiv(float a, float b) { return ftz(a / b); }

struct FF {
    float hi, lo;
};
FF twoSum(float a, float b) {  // exact: a + b = s + e
    const float s = a + b;
    const float bb = s - a;
    const float ea = a - (s - bb);
    const float eb = b - bb;
    return {s, ea + eb};
}
FF fastTwoSum(float a, float b) {  // exact when |a| >= |b| or a == 0
    const float s = a + b;
    const float e = b - (s - a);
    return {s, e};
}
void split(float a, float& h, float& l) {  // Dekker/Veltkamp: a = h + l, 12 significant bits each
    const float c = 4097.0f * a;
    const float d = c - a;
    h = c - d;
    l = a - h;
}
FF twoProd(float a, float b) {  // a * b = p + e (exact for |p| >= 2^-76; else e = 0)
    const float p = a * b;
    if (std::fabs(p) < kExactProduct) return {ftz(p), 0.0f};
    float ah, al, bh, bl;
    split(a, ah, al);
    split(b, bh, bl);
    const float e1 = ah * bh - p;
    const float e2 = e1 + ah * bl;
    const float e3 = e2 + al * bh;
    const float e = e3 + al * bl;
    return {p, ftz(e)};
}
FF ffAdd(FF a, FF b) {  // the accurate float-float sum (Shewchuk / QD's ieee_add)
    const FF s = twoSum(a.hi, b.hi);
    const FF t = twoSum(a.lo, b.lo);
    const float e = s.lo + t.hi;
    const FF u = fastTwoSum(s.hi, e);
    const float e2 = u.lo + t.lo;
    return fastTwoSum(u.hi, e2);
}
FF ffNeg(FF a) { return {-a.hi, -a.lo}; }
FF ffSub(FF a, FF b) { return ffAdd(a, ffNeg(b)); }
FF ffMul(FF a, FF b) {
    const FF p = twoProd(a.hi, b.hi);
    const float c1 = ftz(a.hi * b.lo);
    const float c2 = ftz(a.lo * b.hi);
    const float c = c1 + c2;
    const float e = p.lo + c;
    return fastTwoSum(p.hi, e);
}
FF ffMulF(FF a, float b) {
    const FF p = twoProd(a.hi, b);
    const float c = ftz(a.lo * b);
    const float e = p.lo + c;
    return fastTwoSum(p.hi, e);
}
FF ffDiv(FF a, FF b) {  // b > 0
    const float q1 = fdiv(a.hi, b.hi);
    const FF r = ffSub(a, ffMulF(b, q1));
    const float q2 = fdiv(r.hi, b.hi);
    return twoSum(q1, q2);
}
bool ffLess(FF a, FF b) { return a.hi < b.hi || (a.hi == b.hi && a.lo < b.lo); }

// ---- The clip, in Y = lattice * 2^-64 units --------------------------------------------------
constexpr int kMaxPoly = 9;  // a triangle clipped by 6 planes; clipPlane() never adds more than 1
struct FV {
    FF x[3];
};

// x * 2^k by its exponent bits, for x on G: exact, or 0 when |x * 2^k| < 2^-100 (as ftz()). The
// callers keep the result below the overflow threshold.
float mulPow2(float x, int k) {
    const std::uint32_t u = std::bit_cast<std::uint32_t>(x);
    const int e = int((u >> 23) & 0xFFu) + k;  // biased exponent; 27 is 2^-100
    if ((u & 0x7FFFFFFFu) == 0 || e < 27) return 0.0f;
    return std::bit_cast<float>((u & 0x807FFFFFu) | (std::uint32_t(e) << 23));
}
int biasedExponent(float x) { return int((std::bit_cast<std::uint32_t>(x) >> 23) & 0xFFu); }

// The point where edge k -> f crosses the plane (signed distances dk <= 0 < df), interpolated
// from the end a nearer to the plane (k on a tie): x = a + (b - a) * t, t = |da| / (|da| + |db|)
// in [0, 1/2]. Its error is then about 2^-46 times the distance from a, so a far-away vertex costs
// no precision at a cut near the grid. t can be far below the float range (a near end at 2^-40
// from the plane, a far one at 2^110), so it is carried as t' * 2^-s, t' in (1/2, 2): the
// numerator is scaled up by 2^s before the division and the product (b - a) * t' down after.
FV cut(const FV& k, const FV& f, FF dk, FF df, int axis, float plane) {
    const FF nk = ffNeg(dk);
    const bool fromK = !ffLess(df, nk);  // |dk| <= |df|
    const FV& a = fromK ? k : f;
    const FV& b = fromK ? f : k;
    const FF num = fromK ? nk : df;  // >= 0
    const FF den = ffSub(df, dk);     // > 0, >= 2 num
    FV x = a;
    x.x[axis] = {plane, 0.0f};
    if (num.hi == 0.0f) return x;
    const int s = biasedExponent(den.hi) - biasedExponent(num.hi);  // >= 0
    const FF t = ffDiv(FF{mulPow2(num.hi, s), mulPow2(num.lo, s)}, den);
    for (int j = 0; j < 3; ++j) {
        if (j == axis) continue;
        const FF dj = ffSub(b.x[j], a.x[j]);
        const FF p = ffMul(t, dj);
        x.x[j] = ffAdd(a.x[j], FF{mulPow2(p.hi, -s), mulPow2(p.lo, -s)});
    }
    return x;
}

// Keeps the part of polygon in[0..n) with sign * (x[axis] - plane) <= 0 (upper: sign = +1).
// Sutherland-Hodgman for a convex polygon, made robust for one that rounding left slightly
// non-convex: only the deepest run of inside vertices is kept (in exact arithmetic there is just
// one run), so the result has at most n + 1 vertices. No intersection is added next to a vertex
// that lies on the plane. Returns the new size (< 3: nothing left of area).
int clipPlane(const FV* in, int n, FV* out, int axis, float plane, bool upper) {
    FF d[kMaxPoly];
    bool inside[kMaxPoly];
    int nin = 0;
    for (int i = 0; i < n; ++i) {
        const FF v = ffAdd(in[i].x[axis], FF{-plane, 0.0f});
        d[i] = upper ? v : ffNeg(v);
        inside[i] = d[i].hi <= 0.0f;
        nin += inside[i] ? 1 : 0;
    }
    if (nin == n) {
        for (int i = 0; i < n; ++i) out[i] = in[i];
        return n;
    }
    if (nin == 0) return 0;
    int best = -1;
    FF bestDepth{0.0f, 0.0f};
    for (int i = 0; i < n; ++i) {
        if (!inside[i] || inside[(i + n - 1) % n]) continue;  // runs start at i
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
    int o = 0;
    const int prev = (best + n - 1) % n, next = (last + 1) % n;
    if (d[best].hi < 0.0f) out[o++] = cut(in[best], in[prev], d[best], d[prev], axis, plane);
    for (int j = best;; j = (j + 1) % n) {
        out[o++] = in[j];
        if (j == last) break;
    }
    if (d[last].hi < 0.0f) out[o++] = cut(in[last], in[next], d[last], d[next], axis, plane);
    return o;
}

// The triangle in Y units (float-float), clipped to the clip box; returns the polygon size.
int clipFF(const SnapParams& sp, const glm::vec3 p[3], FV poly[kMaxPoly]) {
    const float sigma = ftz(sp.scale * kScale);
    FF off[3];
    for (int i = 0; i < 3; ++i) {  // offset * 2^-64 as float-float (exact for |offset| < 2^48)
        const float h = float(sp.offset[i]);
        const float l = float(sp.offset[i] - i64(h));
        off[i] = {h * kToY, l * kToY};
    }
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i) {
            const float a = ftz(p[k][i] * kWorld);
            const float b = ftz(sp.anchor[i] * kWorld);
            const FF d = twoSum(a, -b);  // exact (p - anchor) * 2^-16
            poly[k].x[i] = ffSub(ffMulF(d, sigma), off[i]);
        }
    FV tmp[kMaxPoly];
    int n = 3;
    for (int q = 0; q < 6 && n >= 3; ++q) {  // x lo, x hi, y lo, y hi, z lo, z hi
        const int axis = q >> 1;
        const bool upper = (q & 1) != 0;
        const float plane = float(upper ? sp.clipHi[axis] : sp.clipLo) * kToY;
        n = clipPlane(poly, n, tmp, axis, plane, upper);
        for (int k = 0; k < n; ++k) poly[k] = tmp[k];
    }
    return n >= 3 ? n : 0;
}

// Nearest lattice point (ties to even on hi, then corrected by lo), clamped to the clip box.
i64 roundFF(FF y, i64 lo, i64 hi) {
    const float h = y.hi * kFromY;
    const float l = y.lo * kFromY;
    if (!(std::fabs(h) < 0x1p30f)) return lo;  // never for a clipped vertex; keeps NaN out of int64
    const float n = std::nearbyint(h);
    const float r = (h - n) + l;
    i64 k = i64(n);
    if (r > 0.5f) k += 1;
    if (r < -0.5f) k -= 1;
    return std::clamp(k, lo, hi);
}

}  // namespace

SnapOutcome snapTriangle(const SnapParams& sp, const glm::vec3 p[3], std::vector<SnappedTri>& pieces) {
    float f[3][3];
    bool inside = true;
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i) {
            float d = p[k][i] - sp.anchor[i];
            f[k][i] = d * sp.scale;
            inside &= (f[k][i] >= sp.boxLo[i]) & (f[k][i] <= sp.boxHi[i]);
        }
    if (inside) {
        SnappedTri& t = pieces.emplace_back();
        for (int k = 0; k < 3; ++k)
            for (int i = 0; i < 3; ++i) t.v[k][i] = i64(std::nearbyint(f[k][i])) - sp.offset[i];
        return SnapOutcome::Inside;
    }
    // Far outside the grid on some axis (the bound has half a sub-cell of slack for float error).
    for (int i = 0; i < 3; ++i) {
        const float lo = std::min({f[0][i], f[1][i], f[2][i]}), hi = std::max({f[0][i], f[1][i], f[2][i]});
        if (hi < sp.farLo[i] || lo > sp.farHi[i]) return SnapOutcome::Outside;
    }

    FV poly[kMaxPoly];
    const int n = clipFF(sp, p, poly);
    if (n < 3) return SnapOutcome::Outside;
    auto snap = [&](const FV& x) {
        IVec3 r;
        for (int i = 0; i < 3; ++i) r[i] = roundFF(x.x[i], sp.clipLo, sp.clipHi[i]);
        return r;
    };
    const IVec3 a = snap(poly[0]);
    IVec3 b = snap(poly[1]);
    for (int k = 2; k < n; ++k) {
        const IVec3 c = snap(poly[k]);
        pieces.push_back({{a, b, c}});
        b = c;
    }
    return SnapOutcome::Clipped;
}

int clipTriangleToLattice(const SnapParams& sp, const glm::vec3 p[3], float hi[9][3], float lo[9][3]) {
    FV poly[kMaxPoly];
    const int n = clipFF(sp, p, poly);
    for (int k = 0; k < n; ++k)
        for (int i = 0; i < 3; ++i) {
            hi[k][i] = poly[k].x[i].hi * kFromY;
            lo[k][i] = poly[k].x[i].lo * kFromY;
        }
    return n;
}

}  // namespace bvx::detail
