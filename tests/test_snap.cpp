// The lattice snap (core/snap.cpp) on the CPU: its float-float clip against an exact rational
// clip, conservativeness with vertices out to the float range, results that do not depend on
// whether denormals are flushed, and the world-anchored parameters. The GPU twin is compared bit
// for bit in test_snap_vulkan.cpp.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include <xmmintrin.h>

#include <boost/multiprecision/cpp_int.hpp>
#include <gtest/gtest.h>

#include "core/raster.h"
#include "core/snap.h"
#include "oracle.h"
#include "snap_cases.h"

namespace {

using namespace bvx::detail;
using bvx::GridDesc;
using Q = boost::multiprecision::cpp_rational;  // exact: a float converts to it without rounding
using QV = std::array<Q, 3>;
constexpr i64 L = bvx::layout::BVX_LATTICE;

// The float triangle in grid lattice units, exactly: (p - anchor) * scale - offset, with the
// snap's own float scale, or (p - origin) * 4L / cellSize (the grid the tracer sees) when `exactScale`.
std::vector<QV> exactTriangle(const SnapParams& sp, const glm::vec3 p[3], const GridDesc* exactScale = nullptr) {
    std::vector<QV> t(3);
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i) {
            if (exactScale)
                t[k][i] = (Q(p[k][i]) - Q(exactScale->origin[i])) * Q(4 * L) / Q(exactScale->cellSize);
            else
                t[k][i] = (Q(p[k][i]) - Q(sp.anchor[i])) * Q(sp.scale) - Q(sp.offset[i]);
        }
    return t;
}

// Sutherland-Hodgman in exact arithmetic, the planes in the snap's order.
std::vector<QV> clipExact(std::vector<QV> poly, const Q lo[3], const Q hi[3]) {
    for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2 && !poly.empty(); ++side) {
            const Q& plane = side ? hi[axis] : lo[axis];
            std::vector<QV> out;
            const size_t n = poly.size();
            for (size_t i = 0; i < n; ++i) {
                const QV& a = poly[i];
                const QV& b = poly[(i + 1) % n];
                const Q da = side ? a[axis] - plane : plane - a[axis];
                const Q db = side ? b[axis] - plane : plane - b[axis];
                if (da <= 0) out.push_back(a);
                if ((da <= 0) != (db <= 0)) {
                    const Q t = da / (da - db);
                    QV x;
                    for (int j = 0; j < 3; ++j) x[j] = a[j] + t * (b[j] - a[j]);
                    x[axis] = plane;
                    out.push_back(x);
                }
            }
            poly.swap(out);
        }
    return poly;
}

std::array<double, 3> toDouble(const QV& v) {
    return {v[0].convert_to<double>(), v[1].convert_to<double>(), v[2].convert_to<double>()};
}

double area2(const std::vector<std::array<double, 3>>& poly) {  // twice the area of a planar polygon
    double s[3] = {0, 0, 0};
    for (size_t k = 1; k + 1 < poly.size(); ++k) {
        double e1[3], e2[3];
        for (int i = 0; i < 3; ++i) {
            e1[i] = poly[k][i] - poly[0][i];
            e2[i] = poly[k + 1][i] - poly[0][i];
        }
        s[0] += e1[1] * e2[2] - e1[2] * e2[1];
        s[1] += e1[2] * e2[0] - e1[0] * e2[2];
        s[2] += e1[0] * e2[1] - e1[1] * e2[0];
    }
    return std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
}

using P3 = std::array<double, 3>;
using L3 = std::array<long double, 3>;  // the distances in 64-bit precision: slivers are ill-conditioned
L3 sub3(const L3& a, const L3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
long double dot3(const L3& a, const L3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
L3 toL3(const P3& v) { return {v[0], v[1], v[2]}; }

// Euclidean distance from p to triangle abc (Ericson, Real-Time Collision Detection, 5.1.5).
long double pointTriangleDistance(const L3& p, const L3& a, const L3& b, const L3& c) {
    auto at = [&](const L3& base, const L3& d, long double t) { return L3{base[0] + t * d[0], base[1] + t * d[1], base[2] + t * d[2]}; };
    const L3 ab = sub3(b, a), ac = sub3(c, a), ap = sub3(p, a);
    L3 q;
    const long double d1 = dot3(ab, ap), d2 = dot3(ac, ap);
    const L3 bp = sub3(p, b), cp = sub3(p, c);
    const long double d3 = dot3(ab, bp), d4 = dot3(ac, bp), d5 = dot3(ab, cp), d6 = dot3(ac, cp);
    const long double va = d3 * d6 - d5 * d4, vb = d5 * d2 - d1 * d6, vc = d1 * d4 - d3 * d2;
    if (d1 <= 0 && d2 <= 0) q = a;
    else if (d3 >= 0 && d4 <= d3) q = b;
    else if (vc <= 0 && d1 >= 0 && d3 <= 0) q = at(a, ab, d1 / (d1 - d3));
    else if (d6 >= 0 && d5 <= d6) q = c;
    else if (vb <= 0 && d2 >= 0 && d6 <= 0) q = at(a, ac, d2 / (d2 - d6));
    else if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) q = at(b, sub3(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6)));
    else {
        const long double den = 1 / (va + vb + vc), v = vb * den, w = vc * den;
        q = {a[0] + ab[0] * v + ac[0] * w, a[1] + ab[1] * v + ac[1] * w, a[2] + ab[2] * v + ac[2] * w};
    }
    const L3 d = sub3(p, q);
    return std::sqrt(dot3(d, d));
}

// Largest distance from a vertex of polygon `a` to the convex polygon `b` (its fan, or its nearest
// vertex when that is closer). For convex polygons, the max over both directions is their
// Hausdorff distance.
double polygonDistance(const std::vector<P3>& a, const std::vector<P3>& b) {
    double worst = 0;
    for (const auto& v : a) {
        const L3 p = toL3(v);
        long double best = INFINITY;
        for (const auto& w : b) {
            const L3 d = sub3(p, toL3(w));
            best = std::min(best, std::sqrt(dot3(d, d)));
        }
        for (size_t k = 1; k + 1 < b.size(); ++k) best = std::min(best, pointTriangleDistance(p, toL3(b[0]), toL3(b[k]), toL3(b[k + 1])));
        worst = std::max(worst, double(best));
    }
    return worst;
}

// The snap's clipped polygon (float-float hi + lo, exact in Q) and the exact clip of the float
// triangle are within 2^-20 lattice units of each other (Hausdorff distance), for every kind of triangle the error bound of snap.h
// covers: far vertices out to the float range, extreme scales, anchored parameters, vertices on
// the planes, tiny and subnormal coordinates, huge axis-aligned triangles.
TEST(Snap, ClipMatchesExactRationalClip) {
    bvxtest::SnapCaseGen gen(5);
    int compared = 0, degenerate = 0;
    double worst = 0;
    for (int n = 0; n < 12000; ++n) {
        const bvxtest::SnapCase c = gen.next(/*wellConditioned=*/true);
        const SnapParams sp = c.params();
        std::vector<SnappedTri> pieces;
        if (snapTriangle(sp, c.p, pieces) != SnapOutcome::Clipped) continue;
        float hi[9][3], lo[9][3];
        const int m = clipTriangleToLattice(sp, c.p, hi, lo);
        std::vector<std::array<double, 3>> got(m);
        for (int k = 0; k < m; ++k)
            for (int i = 0; i < 3; ++i) got[k][i] = (Q(hi[k][i]) + Q(lo[k][i])).convert_to<double>();
        Q qlo[3], qhi[3];
        for (int i = 0; i < 3; ++i) {
            qlo[i] = Q(sp.clipLo);
            qhi[i] = Q(sp.clipHi[i]);
        }
        std::vector<std::array<double, 3>> want;
        for (const QV& v : clipExact(exactTriangle(sp, c.p), qlo, qhi)) want.push_back(toDouble(v));
        if (want.size() < 3 || area2(want) < 1e-9) {  // the exact clip has no area: the snap's has none either
            ++degenerate;
            EXPECT_LT(m < 3 ? 0.0 : area2(got), 1e-3) << "triangle " << n;
            continue;
        }
        ASSERT_GE(m, 3) << "triangle " << n;
        const double err = std::max(polygonDistance(got, want), polygonDistance(want, got));
        ASSERT_LT(err, 0x1p-20) << "triangle " << n << ": " << c.p[0].x << " " << c.p[0].y << " " << c.p[0].z << " / " << c.p[1].x
                                 << " " << c.p[1].y << " " << c.p[1].z << " / " << c.p[2].x << " " << c.p[2].y << " " << c.p[2].z;
        worst = std::max(worst, err);
        ++compared;
    }
    EXPECT_GT(compared, 5000);
    std::printf("%d clipped polygons within %.3g lattice units of the exact clip (%d degenerate ones skipped)\n", compared, worst,
                degenerate);
}

// Cells of the lattice pieces of triangle p, rasterized over the grid's sub-cells.
std::set<std::tuple<i64, i64, i64>> markedSubcells(const SnapParams& sp, const GridDesc& g, const glm::vec3 p[3], SnapOutcome* outcome) {
    std::vector<SnappedTri> pieces;
    *outcome = snapTriangle(sp, p, pieces);
    std::set<std::tuple<i64, i64, i64>> marked;
    const IVec3 lo{0, 0, 0}, hi{4 * i64(g.dims.x) - 1, 4 * i64(g.dims.y) - 1, 4 * i64(g.dims.z) - 1};
    for (const auto& t : pieces) rasterize(t, L, lo, hi, [&](i64 x, i64 y, i64 z) { marked.insert({x, y, z}); });
    return marked;
}

// Triangles with vertices out to 1e30 and 1e38 world units (the float range) stay conservative for
// the float triangle and over-fill by less than 1% of a sub-cell. The oracle is the exact clip of
// the float triangle (rational arithmetic, the grid as the tracer sees it: exact 4L / cellSize),
// fan-triangulated and tested against each sub-cell box in double.
TEST(Snap, FarVerticesStayConservative) {
    std::mt19937 rng(23);
    std::uniform_real_distribution<float> u(0, 1), sgn(-1, 1);
    int clipped = 0;
    std::uint64_t marked = 0;
    for (int n = 0; n < 600; ++n) {
        GridDesc g{};
        const int gk = n % 3;
        g.dims = {4, 3, 5};
        g.origin = gk == 0 ? glm::vec3(0) : gk == 1 ? glm::vec3(-1.3f, 0.2f, 5.0f) : glm::vec3(2.0f, -0.75f, 0.5f);
        g.cellSize = gk == 0 ? 1.0f : gk == 1 ? 0.37f : 0.25f;
        // Grid-relative, or anchored (exactly: a power-of-two cell and an anchor on its lattice).
        const glm::ivec3 cells = gk == 2 ? glm::ivec3(-7, 3, 12) : glm::ivec3(0);
        const glm::vec3 anchor = g.origin - glm::vec3(cells) * g.cellSize;
        const SnapParams sp = snapParamsAnchored(g, anchor, cells);
        const glm::vec3 ext = glm::vec3(g.dims) * g.cellSize;
        glm::vec3 p[3];
        for (int i = 0; i < 3; ++i) p[0][i] = g.origin[i] + u(rng) * ext[i];
        const float mags[] = {1e3f, 1e6f, 1e12f, 1e20f, 1e30f, 1e38f};
        for (int k = 1; k < 3; ++k) {
            const float m = mags[(n / 3 + k) % 6];
            for (int i = 0; i < 3; ++i) p[k][i] = (k == 2 && i == 1) ? g.origin[i] + u(rng) * ext[i] : sgn(rng) * m;
        }
        SnapOutcome outcome;
        const auto cellsMarked = markedSubcells(sp, g, p, &outcome);
        clipped += outcome == SnapOutcome::Clipped;
        marked += cellsMarked.size();
        // The exact float triangle clipped to the grid grown by 4 lattice units, in double.
        Q qlo[3], qhi[3];
        for (int i = 0; i < 3; ++i) {
            qlo[i] = Q(-4);
            qhi[i] = Q(4 * L * i64(g.dims[i]) + 4);
        }
        const auto poly = clipExact(exactTriangle(sp, p, &g), qlo, qhi);
        std::vector<std::array<double, 3>> d;
        for (const QV& v : poly) d.push_back(toDouble(v));
        bvxtest::D3 plo{INFINITY, INFINITY, INFINITY}, phi{-INFINITY, -INFINITY, -INFINITY};
        for (const auto& v : d)
            for (int i = 0; i < 3; ++i) {
                plo[i] = std::min(plo[i], v[i]);
                phi[i] = std::max(phi[i], v[i]);
            }
        auto overlaps = [&](const bvxtest::D3& blo, const bvxtest::D3& bhi) {
            for (int i = 0; i < 3; ++i)
                if (bhi[i] < plo[i] || blo[i] > phi[i]) return false;
            for (size_t k = 1; k + 1 < d.size(); ++k) {
                const bvxtest::D3 t[3] = {d[0], d[k], d[k + 1]};
                if (bvxtest::clipOverlaps(t, blo, bhi)) return true;
            }
            return false;
        };
        for (i64 x = 0; x < 4 * i64(g.dims.x); ++x)
            for (i64 y = 0; y < 4 * i64(g.dims.y); ++y)
                for (i64 z = 0; z < 4 * i64(g.dims.z); ++z) {
                    const double e = 1e-3, o = 0.01 * L;
                    const bvxtest::D3 slo{x * L + e, y * L + e, z * L + e}, shi{(x + 1) * L - e, (y + 1) * L - e, (z + 1) * L - e};
                    const bvxtest::D3 glo{x * L - o, y * L - o, z * L - o}, ghi{(x + 1) * L + o, (y + 1) * L + o, (z + 1) * L + o};
                    const bool m = cellsMarked.count({x, y, z}) > 0;
                    if (!m) { ASSERT_FALSE(overlaps(slo, shi)) << "missed sub-cell, triangle " << n; }
                    if (m) { ASSERT_TRUE(overlaps(glo, ghi)) << "over-filled sub-cell, triangle " << n; }
                }
    }
    EXPECT_GT(clipped, 500);
    EXPECT_GT(marked, 5000u);
}

// Whether the device flushes denormals or not does not change the snap: the same triangles with
// the CPU's flush-to-zero and denormals-are-zero modes on give the same pieces and the same clipped
// polygons, bit for bit.
TEST(Snap, SameResultWhenDenormalsAreFlushed) {
    bvxtest::SnapCaseGen gen(99);
    const unsigned saved = _mm_getcsr();
    int tiny = 0;
    for (int n = 0; n < 20000; ++n) {
        const bvxtest::SnapCase c = gen.next();
        const SnapParams sp = c.params();
        for (const auto& v : c.p)
            for (int i = 0; i < 3; ++i) tiny += v[i] != 0 && std::fabs(v[i]) < 1e-30f;
        std::vector<SnappedTri> a, b;
        float ahi[9][3], alo[9][3], bhi[9][3], blo[9][3];
        const SnapOutcome oa = snapTriangle(sp, c.p, a);
        const int na = clipTriangleToLattice(sp, c.p, ahi, alo);
        _mm_setcsr(saved | 0x8040);  // FTZ | DAZ
        const SnapOutcome ob = snapTriangle(sp, c.p, b);
        const int nb = clipTriangleToLattice(sp, c.p, bhi, blo);
        _mm_setcsr(saved);
        ASSERT_EQ(oa, ob) << "triangle " << n;
        ASSERT_EQ(a.size(), b.size()) << "triangle " << n;
        for (size_t k = 0; k < a.size(); ++k)
            for (int j = 0; j < 3; ++j) ASSERT_EQ(a[k].v[j], b[k].v[j]) << "triangle " << n;
        ASSERT_EQ(na, nb) << "triangle " << n;
        for (int k = 0; k < na; ++k)
            for (int i = 0; i < 3; ++i) {
                ASSERT_EQ(std::bit_cast<std::uint32_t>(ahi[k][i]), std::bit_cast<std::uint32_t>(bhi[k][i])) << "triangle " << n;
                ASSERT_EQ(std::bit_cast<std::uint32_t>(alo[k][i]), std::bit_cast<std::uint32_t>(blo[k][i])) << "triangle " << n;
            }
    }
    EXPECT_GT(tiny, 1000);
}

// The inside path is the plain float snap: roundEven(fl(fl(p - origin) * scale)), unchanged.
TEST(Snap, InsideIsThePlainFloatSnap) {
    bvxtest::SnapCaseGen gen(3);
    int inside = 0;
    for (int n = 0; n < 20000; ++n) {
        bvxtest::SnapCase c = gen.next();
        c.anchor = c.grid.origin;
        c.cells = glm::ivec3(0);
        const SnapParams sp = snapParams(c.grid);
        std::vector<SnappedTri> pieces;
        if (snapTriangle(sp, c.p, pieces) != SnapOutcome::Inside) continue;
        ++inside;
        ASSERT_EQ(pieces.size(), 1u);
        for (int k = 0; k < 3; ++k)
            for (int i = 0; i < 3; ++i) {
                const float d = c.p[k][i] - c.grid.origin[i];
                const float f = d * sp.scale;
                ASSERT_EQ(pieces[0].v[k][i], i64(std::nearbyint(f)));
            }
    }
    EXPECT_GT(inside, 2000);
}

// World-anchored snap: the same static triangles snapped for grids at several whole-cell shifts k
// from a fixed anchor (origin = anchor + k * cellSize) give lattice coordinates that differ exactly
// by the offsets 4 * L * k, so they occupy exactly the same world sub-cells whatever the grid.
TEST(Snap, AnchoredLatticeMovesByWholeCells) {
    std::mt19937 rng(41);
    std::uniform_real_distribution<float> u(0, 1);
    const glm::vec3 anchor(0.3f, -2.1f, 7.6f);
    const float cell = 0.37f;
    std::vector<std::array<glm::vec3, 3>> tris;  // static triangles 8..56 cells from the anchor
    for (int n = 0; n < 400; ++n) {
        std::array<glm::vec3, 3> t;
        for (int i = 0; i < 3; ++i) t[0][i] = anchor[i] + (8 + 48 * u(rng)) * cell;
        for (int k = 1; k < 3; ++k)
            for (int i = 0; i < 3; ++i) t[k][i] = t[0][i] + (u(rng) - 0.5f) * (n % 4 == 0 ? 6.0f : 0.8f) * cell;
        tris.push_back(t);
    }
    GridDesc g{};
    g.cellSize = cell;
    g.dims = {128, 128, 128};
    const IVec3 lo{0, 0, 0}, hi{4 * 128 - 1, 4 * 128 - 1, 4 * 128 - 1};
    std::vector<SnappedTri> ref;                  // k = 0: the anchor's own lattice
    std::vector<std::set<std::tuple<i64, i64, i64>>> refCells(tris.size());  // world sub-cells from the anchor
    const glm::ivec3 shifts[] = {{0, 0, 0}, {1, 2, 3}, {-5, 7, 0}, {-20, -20, -20}, {-70, 5, -33}};
    for (const glm::ivec3& k : shifts) {
        g.origin = anchor + glm::vec3(k) * cell;  // not read by the snap: the lattice follows the anchor
        const SnapParams sp = snapParamsAnchored(g, anchor, k);
        for (int i = 0; i < 3; ++i) ASSERT_EQ(sp.offset[i], 4 * L * k[i]);
        for (size_t n = 0; n < tris.size(); ++n) {
            std::vector<SnappedTri> pieces;
            ASSERT_EQ(snapTriangle(sp, tris[n].data(), pieces), SnapOutcome::Inside);
            std::set<std::tuple<i64, i64, i64>> cells;
            rasterize(pieces[0], L, lo, hi, [&](i64 x, i64 y, i64 z) { cells.insert({x + 4 * k.x, y + 4 * k.y, z + 4 * k.z}); });
            if (k == glm::ivec3(0)) {
                ref.push_back(pieces[0]);
                refCells[n] = cells;
                continue;
            }
            for (int v = 0; v < 3; ++v)
                for (int i = 0; i < 3; ++i)
                    ASSERT_EQ(pieces[0].v[v][i] + sp.offset[i], ref[n].v[v][i]) << "triangle " << n << ", k " << k.x << " " << k.y << " " << k.z;
            ASSERT_EQ(cells, refCells[n]) << "triangle " << n;
        }
    }
}

// Anchored at the grid origin (k = 0), the anchored snap is the grid-relative one: the same
// outcome, pieces and occupied cells for every kind of triangle.
TEST(Snap, AnchoredAtTheOriginIsGridRelative) {
    bvxtest::SnapCaseGen gen(8);
    int clipped = 0;
    for (int n = 0; n < 4000; ++n) {
        const bvxtest::SnapCase c = gen.next();
        const SnapParams a = snapParams(c.grid), b = snapParamsAnchored(c.grid, c.grid.origin, glm::ivec3(0));
        std::vector<SnappedTri> pa, pb;
        const SnapOutcome oa = snapTriangle(a, c.p, pa), ob = snapTriangle(b, c.p, pb);
        ASSERT_EQ(oa, ob);
        clipped += oa == SnapOutcome::Clipped;
        ASSERT_EQ(pa.size(), pb.size());
        for (size_t k = 0; k < pa.size(); ++k)
            for (int j = 0; j < 3; ++j) ASSERT_EQ(pa[k].v[j], pb[k].v[j]);
        if (c.grid.dims.x * c.grid.dims.y * c.grid.dims.z > 4096) continue;  // overlap sets on the small grids
        std::set<std::tuple<i64, i64, i64>> ca, cb;
        const IVec3 lo{0, 0, 0}, hi{i64(c.grid.dims.x) - 1, i64(c.grid.dims.y) - 1, i64(c.grid.dims.z) - 1};
        for (const auto& t : pa) rasterize(t, 4 * L, lo, hi, [&](i64 x, i64 y, i64 z) { ca.insert({x, y, z}); });
        for (const auto& t : pb) rasterize(t, 4 * L, lo, hi, [&](i64 x, i64 y, i64 z) { cb.insert({x, y, z}); });
        ASSERT_EQ(ca, cb);
    }
    EXPECT_GT(clipped, 500);
}

}  // namespace
