// Template body of bvx::detail::rasterize (see raster.h).
#pragma once
#include <algorithm>
#include <bit>
#include <cassert>
#include <cstdlib>

#include "brickvox/layout.h"

namespace bvx::detail {

// Interval [lo, hi] of a triangle projected on one axis.
struct Span {
    i64 lo, hi;
};

inline Span projectTri(const SnappedTri& t, const i64 a[3]) {
    i64 p0 = a[0] * t.v[0][0] + a[1] * t.v[0][1] + a[2] * t.v[0][2];
    i64 p1 = a[0] * t.v[1][0] + a[1] * t.v[1][1] + a[2] * t.v[1][2];
    i64 p2 = a[0] * t.v[2][0] + a[1] * t.v[2][1] + a[2] * t.v[2][2];
    return {std::min({p0, p1, p2}), std::max({p0, p1, p2})};
}

// An edge axis of a 2D projection as a linear test of the cell (a, b): the axis does not separate
// the grown cell box from the triangle iff lo <= ga * a + gb * b <= hi.
struct EdgeTest {
    i64 ga, gb, lo, hi;
};

// The axis of edge p -> q in the projection onto coordinates (a, b), normal to the third axis j
// (the frame (a, b, j) cyclic): x = (q_b - p_b, p_a - q_a). The triangle spans [min, max] of
// x.p and x.p - n_j (the third vertex's value: n = (v1 - v0) x (v2 - v0)). The box [cC - m,
// (c+1)C + m] projects to [P + kLo, P + kHi], P = C (x_a a + x_b b), kLo = -m|x| + C sum min(x_i, 0),
// kHi = m|x| + C sum max(x_i, 0).
inline EdgeTest edgeTest(i64 pa, i64 pb, i64 qa, i64 qb, i64 nj, i64 C, i64 m) {
    const i64 xa = qb - pb, xb = pa - qa;
    const i64 xp = xa * pa + xb * pb;
    const i64 abs = std::llabs(xa) + std::llabs(xb);
    const i64 neg = std::min<i64>(xa, 0) + std::min<i64>(xb, 0), pos = std::max<i64>(xa, 0) + std::max<i64>(xb, 0);
    return {xa * C, xb * C, std::min(xp, xp - nj) - (m * abs + C * pos), std::max(xp, xp - nj) + m * abs - C * neg};
}

// Dominant-axis rasterization: the triangle goes to the frame (u, v, w), w the largest normal
// component, relative to the cell of its lower corner (every test is linear in the coordinates,
// so the cells are the same, and the products depend on the triangle's extent only:
// kMaxPieceExtent). The footprint's columns (u, v) pass the three edge tests of the projection
// along w; each column's cells pass the plane test (a range per column, by division, when the
// column is long) and the six edge tests of the projections along u and v.
template <typename Emit>
void rasterize(const SnappedTri& t, i64 C, const IVec3& rangeLo, const IVec3& rangeHi, Emit&& emit) {
    constexpr i64 m = layout::BVX_MARGIN;
    // C is a power of two: floor and ceiling divisions by it are shifts (C++20: >> of a negative
    // value is arithmetic, i.e. floor), not 64-bit divisions (callgrind: -10% instructions in the
    // crowd's coarse raster).
    assert(C > 0 && std::has_single_bit(std::uint64_t(C)));
    const int cs = std::countr_zero(std::uint64_t(C));
    const auto floorC = [cs](i64 a) { return a >> cs; };
    const auto ceilC = [cs](i64 a) { return -((-a) >> cs); };
    // Candidate cells per axis: those whose grown box meets the triangle's bounds. One candidate
    // along an axis (before the range clamp): every candidate box then holds the triangle's whole
    // extent on that axis, so it overlaps the triangle iff their projections along it do (the three
    // edge tests of that projection); with one candidate along two axes, every candidate overlaps
    // and the normal is not needed (most triangles of a fine grid: callgrind, the crowd at 256).
    i64 tmin[3], tmax[3], clo[3], chi[3];
    int single = -1, singles = 0;
    for (int a = 0; a < 3; ++a) {
        tmin[a] = std::min({t.v[0][a], t.v[1][a], t.v[2][a]});
        tmax[a] = std::max({t.v[0][a], t.v[1][a], t.v[2][a]});
        const i64 c0 = ceilC(tmin[a] - m - C), c1 = floorC(tmax[a] + m);
        if (c0 == c1) {
            single = a;
            ++singles;
        }
        clo[a] = std::max(rangeLo[a], c0);
        chi[a] = std::min(rangeHi[a], c1);
        if (clo[a] > chi[a]) return;
    }
    if (singles >= 2) {
        for (i64 z = clo[2]; z <= chi[2]; ++z)
            for (i64 y = clo[1]; y <= chi[1]; ++y)
                for (i64 x = clo[0]; x <= chi[0]; ++x) emit(x, y, z);
        return;
    }
    i64 e1[3], e2[3], n[3];
    for (int i = 0; i < 3; ++i) {
        e1[i] = t.v[1][i] - t.v[0][i];
        e2[i] = t.v[2][i] - t.v[0][i];
    }
    n[0] = e1[1] * e2[2] - e1[2] * e2[1];
    n[1] = e1[2] * e2[0] - e1[0] * e2[2];
    n[2] = e1[0] * e2[1] - e1[1] * e2[0];
    int w = 0;  // the first of the largest |n_i|
    for (int i = 1; i < 3; ++i)
        if (std::llabs(n[i]) > std::llabs(n[w])) w = i;
    const int axis[3] = {(w + 1) % 3, (w + 2) % 3, w};  // u, v, w: a cyclic permutation of x, y, z
    i64 P[3][3], base[3], lo[3], hi[3];
    for (int i = 0; i < 3; ++i) {
        const int a = axis[i];
        base[i] = floorC(tmin[a]);
        for (int k = 0; k < 3; ++k) P[k][i] = t.v[k][a] - base[i] * C;
        lo[i] = clo[a] - base[i];
        hi[i] = chi[a] - base[i];
    }
    const i64 N[3] = {n[axis[0]], n[axis[1]], n[axis[2]]};
    if (singles == 1) {
        single = (single - w + 2) % 3;  // as a frame index: axis[single] is the axis
        // The projection along axis `single` (frame index): coordinates (a, b) = the next two, cyclic.
        const int a = (single + 1) % 3, b = (single + 2) % 3;
        EdgeTest e[3];
        for (int k = 0; k < 3; ++k) {
            const i64* p = P[k];
            const i64* q = P[(k + 1) % 3];
            e[k] = edgeTest(p[a], p[b], q[a], q[b], N[single], C, m);
        }
        for (i64 ca = lo[a]; ca <= hi[a]; ++ca)
            for (i64 cb = lo[b]; cb <= hi[b]; ++cb) {
                bool in = true;
                for (const EdgeTest& x : e) {
                    const i64 val = x.ga * ca + x.gb * cb;
                    in = in && val >= x.lo && val <= x.hi;
                }
                if (!in) continue;
                for (i64 cs = lo[single]; cs <= hi[single]; ++cs) {
                    i64 f[3];
                    f[a] = ca;
                    f[b] = cb;
                    f[single] = cs;
                    IVec3 c;
                    c[axis[0]] = f[0] + base[0];
                    c[axis[1]] = f[1] + base[1];
                    c[axis[2]] = f[2] + base[2];
                    emit(c[0], c[1], c[2]);
                }
            }
        return;
    }
    // Edge tests of the projections along w (coordinates u, v), u (v, w) and v (w, u).
    EdgeTest foot[3], alongU[3], alongV[3];
    for (int k = 0; k < 3; ++k) {
        const i64* p = P[k];
        const i64* q = P[(k + 1) % 3];
        foot[k] = edgeTest(p[0], p[1], q[0], q[1], N[2], C, m);
        alongU[k] = edgeTest(p[1], p[2], q[1], q[2], N[0], C, m);
        alongV[k] = edgeTest(p[2], p[0], q[2], q[0], N[1], C, m);
    }
    // The plane, oriented so that nw >= 0: n.x = d. A cell passes iff its box's projection
    // [Q + kLo, Q + kHi], Q = C (nu u + nv v + nw w), contains d.
    const i64 s = N[2] < 0 ? -1 : 1;
    const i64 nu = s * N[0], nv = s * N[1], nw = s * N[2];
    const i64 d = nu * P[0][0] + nv * P[0][1] + nw * P[0][2];
    const i64 nAbs = std::llabs(nu) + std::llabs(nv) + nw;
    const i64 nNeg = std::min<i64>(nu, 0) + std::min<i64>(nv, 0), nPos = std::max<i64>(nu, 0) + std::max<i64>(nv, 0) + nw;
    const i64 planeLo = d - (m * nAbs + C * nPos), planeHi = d + m * nAbs - C * nNeg;
    // A column of few cells tests the plane per cell; a longer one gets its range by division.
    const bool planePerCell = nw == 0 || hi[2] - lo[2] < 4;

    for (i64 cu = lo[0]; cu <= hi[0]; ++cu) {
        for (i64 cv = lo[1]; cv <= hi[1]; ++cv) {
            bool in = true;
            for (const EdgeTest& e : foot) {
                const i64 x = e.ga * cu + e.gb * cv;
                in = in && x >= e.lo && x <= e.hi;
            }
            if (!in) continue;
            i64 k0 = lo[2], k1 = hi[2];
            if (!planePerCell) {
                // Range of nu*u + nv*v over the column's corners; cell k passes the plane test iff
                // nw*(kC - m) <= d - aMin and nw*((k+1)C + m) >= d - aMax.
                const i64 lu = cu * C - m, hu = (cu + 1) * C + m, lv = cv * C - m, hv = (cv + 1) * C + m;
                const i64 aMin = std::min(nu * lu, nu * hu) + std::min(nv * lv, nv * hv);
                const i64 aMax = std::max(nu * lu, nu * hu) + std::max(nv * lv, nv * hv);
                k1 = std::min(k1, floorC(floorDiv(d - aMin, nw) + m));
                k0 = std::max(k0, ceilC(ceilDiv(d - aMax, nw) - m - C));
            }
            i64 atU[3], atV[3];  // the tests' values at w = 0
            for (int k = 0; k < 3; ++k) {
                atU[k] = alongU[k].ga * cv;
                atV[k] = alongV[k].gb * cu;
            }
            const i64 atPlane = C * (nu * cu + nv * cv);
            for (i64 cw = k0; cw <= k1; ++cw) {
                const i64 q = atPlane + C * nw * cw;
                bool ok = !planePerCell || (q >= planeLo && q <= planeHi);
                for (int k = 0; k < 3; ++k) {
                    const i64 a = atU[k] + alongU[k].gb * cw, b = atV[k] + alongV[k].ga * cw;
                    ok = ok && a >= alongU[k].lo && a <= alongU[k].hi && b >= alongV[k].lo && b <= alongV[k].hi;
                }
                if (!ok) continue;
                IVec3 c;
                c[axis[0]] = cu + base[0];
                c[axis[1]] = cv + base[1];
                c[axis[2]] = cw + base[2];
                emit(c[0], c[1], c[2]);
            }
        }
    }
}

}  // namespace bvx::detail
