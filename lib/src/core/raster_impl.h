// Template body of bvx::detail::rasterize (see raster.h).
#pragma once
#include <algorithm>
#include <cstdlib>

#include "brickvox/layout.h"

namespace bvx::detail {

// Interval [lo, hi] of a triangle projected on one axis.
struct Span {
    i64 lo, hi;
};

// A 2D separating axis in the plane normal to `j`: a = e x unit_j, which has a[j] == 0.
struct EdgeAxis {
    i64 a[3];
    Span tri;
};

inline Span projectTri(const SnappedTri& t, const i64 a[3]) {
    i64 p0 = a[0] * t.v[0][0] + a[1] * t.v[0][1] + a[2] * t.v[0][2];
    i64 p1 = a[0] * t.v[1][0] + a[1] * t.v[1][1] + a[2] * t.v[1][2];
    i64 p2 = a[0] * t.v[2][0] + a[1] * t.v[2][1] + a[2] * t.v[2][2];
    return {std::min({p0, p1, p2}), std::max({p0, p1, p2})};
}

// Projection of the box on axis a, restricted to the axes listed in `axes` (others have a == 0).
inline bool axisSeparates(const EdgeAxis& e, const LatticeBox& b, int i0, int i1) {
    i64 lo = 0, hi = 0;
    for (int i : {i0, i1}) {
        i64 x = e.a[i] * b.lo[i], y = e.a[i] * b.hi[i];
        lo += std::min(x, y);
        hi += std::max(x, y);
    }
    return e.tri.hi < lo || e.tri.lo > hi;
}

// The three edge axes of the projection along axis j.
inline void edgeAxes(const SnappedTri& t, int j, EdgeAxis out[3]) {
    for (int k = 0; k < 3; ++k) {
        const IVec3& p = t.v[k];
        const IVec3& q = t.v[(k + 1) % 3];
        i64 e[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
        // a = e x unit_j
        int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
        out[k].a[j] = 0;
        out[k].a[j1] = e[j2];
        out[k].a[j2] = -e[j1];
        out[k].tri = projectTri(t, out[k].a);
    }
}

template <typename Emit>
void rasterizeLocal(const SnappedTri& t, i64 C, const IVec3& rangeLo, const IVec3& rangeHi, Emit&& emit) {
    constexpr i64 m = layout::BVX_MARGIN;
    IVec3 lo, hi;  // cell range of the triangle's bounding box, clamped to the given range
    i64 tmin[3], tmax[3];
    for (int i = 0; i < 3; ++i) {
        tmin[i] = std::min({t.v[0][i], t.v[1][i], t.v[2][i]});
        tmax[i] = std::max({t.v[0][i], t.v[1][i], t.v[2][i]});
        lo[i] = std::max(rangeLo[i], ceilDiv(tmin[i] - m - C, C));
        hi[i] = std::min(rangeHi[i], floorDiv(tmax[i] + m, C));
        if (lo[i] > hi[i]) return;
    }
    i64 e1[3], e2[3], n[3];
    for (int i = 0; i < 3; ++i) {
        e1[i] = t.v[1][i] - t.v[0][i];
        e2[i] = t.v[2][i] - t.v[0][i];
    }
    n[0] = e1[1] * e2[2] - e1[2] * e2[1];
    n[1] = e1[2] * e2[0] - e1[0] * e2[2];
    n[2] = e1[0] * e2[1] - e1[1] * e2[0];
    // Dominant axis w (first of the largest |n_i|); u, v span the footprint plane.
    int w = 0;
    for (int i = 1; i < 3; ++i)
        if (std::llabs(n[i]) > std::llabs(n[w])) w = i;
    const int u = (w + 1) % 3, v = (w + 2) % 3;
    // Plane oriented so that n[w] > 0 (when the triangle is not degenerate).
    const i64 s = n[w] < 0 ? -1 : 1;
    const i64 nu = s * n[u], nv = s * n[v], nw = s * n[w];
    const i64 d = nu * t.v[0][u] + nv * t.v[0][v] + nw * t.v[0][w];

    EdgeAxis axW[3], axU[3], axV[3];  // footprint (normal w), and the planes normal to u and v
    edgeAxes(t, w, axW);
    edgeAxes(t, u, axU);
    edgeAxes(t, v, axV);

    LatticeBox box;
    for (i64 cu = lo[u]; cu <= hi[u]; ++cu) {
        box.lo[u] = cu * C - m;
        box.hi[u] = (cu + 1) * C + m;
        for (i64 cv = lo[v]; cv <= hi[v]; ++cv) {
            box.lo[v] = cv * C - m;
            box.hi[v] = (cv + 1) * C + m;
            if (axisSeparates(axW[0], box, u, v) || axisSeparates(axW[1], box, u, v) ||
                axisSeparates(axW[2], box, u, v))
                continue;
            i64 k0 = lo[w], k1 = hi[w];
            if (nw != 0) {
                // Range of nu*u + nv*v over the column's corners.
                i64 aMin = std::min(nu * box.lo[u], nu * box.hi[u]) + std::min(nv * box.lo[v], nv * box.hi[v]);
                i64 aMax = std::max(nu * box.lo[u], nu * box.hi[u]) + std::max(nv * box.lo[v], nv * box.hi[v]);
                // Cell k passes the plane test iff nw*(kC - m) <= d - aMin and nw*((k+1)C + m) >= d - aMax.
                k1 = std::min(k1, floorDiv(floorDiv(d - aMin, nw) + m, C));
                k0 = std::max(k0, ceilDiv(ceilDiv(d - aMax, nw) - m - C, C));
            }
            for (i64 cw = k0; cw <= k1; ++cw) {
                box.lo[w] = cw * C - m;
                box.hi[w] = (cw + 1) * C + m;
                if (axisSeparates(axU[0], box, v, w) || axisSeparates(axU[1], box, v, w) ||
                    axisSeparates(axU[2], box, v, w) || axisSeparates(axV[0], box, w, u) ||
                    axisSeparates(axV[1], box, w, u) || axisSeparates(axV[2], box, w, u))
                    continue;
                IVec3 c;
                c[u] = cu;
                c[v] = cv;
                c[w] = cw;
                emit(c[0], c[1], c[2]);
            }
        }
    }
}

// The rasterizer on coordinates relative to the cell of the triangle's lower corner: every test
// is linear in the coordinates, so the cells are the same, and the products (the plane test is a
// triple product) depend on the triangle's extent only (kMaxPieceExtent), not on the grid's size.
template <typename Emit>
void rasterize(const SnappedTri& t, i64 C, const IVec3& rangeLo, const IVec3& rangeHi, Emit&& emit) {
    IVec3 base, lo, hi;
    SnappedTri local;
    for (int i = 0; i < 3; ++i) {
        base[i] = floorDiv(std::min({t.v[0][i], t.v[1][i], t.v[2][i]}), C);
        for (int k = 0; k < 3; ++k) local.v[k][i] = t.v[k][i] - base[i] * C;
        lo[i] = rangeLo[i] - base[i];
        hi[i] = rangeHi[i] - base[i];
    }
    rasterizeLocal(local, C, lo, hi, [&](i64 x, i64 y, i64 z) { emit(x + base[0], y + base[1], z + base[2]); });
}

}  // namespace bvx::detail
