// The dominant-axis rasterizer equals the exact test voxel by voxel, and snapped triangles stay
// conservative for the float triangle they came from.
#include <gtest/gtest.h>

#include <random>
#include <set>
#include <tuple>

#include "brickvox/layout.h"
#include "core/raster.h"
#include "core/snap.h"
#include "oracle.h"

using namespace bvx::detail;
constexpr i64 L = bvx::layout::BVX_LATTICE;
using Cell = std::tuple<i64, i64, i64>;

namespace {
std::set<Cell> rasterCells(const SnappedTri& t, i64 C, const IVec3& lo, const IVec3& hi) {
    std::set<Cell> s;
    size_t emitted = 0;
    rasterize(t, C, lo, hi, [&](i64 x, i64 y, i64 z) {
        s.insert({x, y, z});
        ++emitted;
    });
    EXPECT_EQ(emitted, s.size()) << "a cell was emitted twice";
    return s;
}

std::set<Cell> exactCells(const SnappedTri& t, i64 C, const IVec3& lo, const IVec3& hi) {
    std::set<Cell> s;
    for (i64 x = lo[0]; x <= hi[0]; ++x)
        for (i64 y = lo[1]; y <= hi[1]; ++y)
            for (i64 z = lo[2]; z <= hi[2]; ++z)
                if (overlapsExact(t, cellBox({x, y, z}, C))) s.insert({x, y, z});
    return s;
}
}  // namespace

// >= 10k random triangles (small, medium, huge, segments, axis-aligned on lattice planes, slivers),
// at the coarse cell size (4L) over a 16^3 grid and at the sub-cell size over 4^3 bricks.
TEST(Rasterize, EqualsExactTestVoxelByVoxel) {
    bvxtest::TriangleGen gen(42, 64 * L);
    const IVec3 lo{0, 0, 0}, hi{15, 15, 15};
    std::uniform_int_distribution<i64> brick(0, 15);
    std::uint64_t cells = 0;
    for (int n = 0; n < 12000; ++n) {
        const SnappedTri t = gen.next();
        auto r = rasterCells(t, 4 * L, lo, hi);
        ASSERT_EQ(r, exactCells(t, 4 * L, lo, hi)) << "coarse, triangle " << n;
        cells += r.size();
        // Fine level: one brick's sub-cells.
        const IVec3 b{4 * brick(gen.rng()), 4 * brick(gen.rng()), 4 * brick(gen.rng())};
        const IVec3 bhi{b[0] + 3, b[1] + 3, b[2] + 3};
        ASSERT_EQ(rasterCells(t, L, b, bhi), exactCells(t, L, b, bhi)) << "fine, triangle " << n;
    }
    EXPECT_GT(cells, 100000u);  // the sample is not trivially empty
}

// Large grids: the same triangles moved by whole cells to 16,000 coarse cells (2^24 lattice units)
// from the origin give the same cells, moved; triangles up to kMaxPieceExtent across (whose plane
// test would overflow int64 in absolute coordinates there) equal the exact test on a window.
TEST(Rasterize, FarFromTheOriginEqualsNearIt) {
    for (i64 extent : {i64(64) * L, kMaxPieceExtent}) {
        bvxtest::TriangleGen gen(7, extent);
        const i64 k = 16000;  // cells
        for (int n = 0; n < 2000; ++n) {
            const SnappedTri t = gen.next();
            SnappedTri far = t;
            for (auto& v : far.v)
                for (auto& c : v) c += k * 4 * L;
            // A 16^3 window of cells near the triangle's first vertex.
            IVec3 lo, hi, flo, fhi;
            for (int i = 0; i < 3; ++i) {
                lo[i] = floorDiv(t.v[0][i], 4 * L) - 8;
                hi[i] = lo[i] + 15;
                flo[i] = lo[i] + k;
                fhi[i] = hi[i] + k;
            }
            std::set<Cell> near = rasterCells(t, 4 * L, lo, hi), moved;
            for (auto [x, y, z] : near) moved.insert({x + k, y + k, z + k});
            ASSERT_EQ(rasterCells(far, 4 * L, flo, fhi), moved) << "extent " << extent << ", triangle " << n;
            ASSERT_EQ(exactCells(far, 4 * L, flo, fhi), moved) << "extent " << extent << ", triangle " << n;
        }
    }
}

TEST(Rasterize, TiesOnAxisAlignedGeometry) {
    // The two triangles of a box face lying on the lattice plane z = 8L: cells 1 and 2 (size 4L)
    // on both sides of it are touched, and only those.
    const SnappedTri a{{{0, 0, 8 * L}, {16 * L, 0, 8 * L}, {16 * L, 16 * L, 8 * L}}};
    const SnappedTri b{{{0, 0, 8 * L}, {16 * L, 16 * L, 8 * L}, {0, 16 * L, 8 * L}}};
    const IVec3 lo{0, 0, 0}, hi{7, 7, 7};
    for (const auto& t : {a, b}) {
        auto r = rasterCells(t, 4 * L, lo, hi);
        EXPECT_EQ(r, exactCells(t, 4 * L, lo, hi));
        for (auto [x, y, z] : r) EXPECT_TRUE(z == 1 || z == 2);
        EXPECT_TRUE(r.count({2, 2, 1}) && r.count({2, 2, 2}));
    }
}

TEST(Rasterize, ClampsToRange) {
    const SnappedTri t{{{-100 * L, -100 * L, 5 * L}, {100 * L, -100 * L, 5 * L}, {0, 100 * L, 5 * L}}};
    const IVec3 lo{2, 2, 0}, hi{5, 6, 3};
    auto r = rasterCells(t, 4 * L, lo, hi);
    EXPECT_EQ(r, exactCells(t, 4 * L, lo, hi));
    EXPECT_EQ(r.size(), 4u * 5u * 1u);  // z = 5L lies inside cell 1 only
}

// Snapping error bound: every cell the float triangle touches is marked, and every marked cell is
// within 1% of a sub-cell of the float triangle.
TEST(Rasterize, ConservativeForTheFloatTriangle) {
    bvx::GridDesc g{};
    g.origin = {-1.3f, 0.2f, 5.0f};
    g.cellSize = 0.37f;
    g.dims = {8, 8, 8};
    const SnapParams sp = snapParams(g);
    const double sub = double(g.cellSize) / 4;  // world units per sub-cell
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> pos(-0.3f, 3.3f), off(-0.4f, 0.4f);
    const IVec3 lo{0, 0, 0}, hi{31, 31, 31};  // sub-cells
    std::uint64_t checked = 0;
    for (int n = 0; n < 1500; ++n) {
        glm::vec3 p[3];
        p[0] = g.origin + glm::vec3(pos(rng), pos(rng), pos(rng));
        for (int k = 1; k < 3; ++k) p[k] = p[0] + glm::vec3(off(rng), off(rng), off(rng)) * (n % 3 == 0 ? 4.0f : 1.0f);
        std::vector<SnappedTri> pieces;
        snapTriangle(sp, p, pieces);
        std::set<Cell> marked;
        for (const auto& t : pieces)
            for (const auto& c : rasterCells(t, L, lo, hi)) marked.insert(c);
        // Float triangle in lattice units (double), tested against exact cell boxes (no margin).
        bvxtest::D3 d[3];
        for (int k = 0; k < 3; ++k)
            for (int i = 0; i < 3; ++i) d[k][i] = (double(p[k][i]) - double(g.origin[i])) / sub * L;
        for (i64 x = 0; x <= 31; ++x)
            for (i64 y = 0; y <= 31; ++y)
                for (i64 z = 0; z <= 31; ++z) {
                    const bvxtest::D3 blo{double(x * L), double(y * L), double(z * L)};
                    const bvxtest::D3 bhi{double((x + 1) * L), double((y + 1) * L), double((z + 1) * L)};
                    const double tiny = 1e-6, onePercent = 0.01 * L;
                    const bvxtest::D3 slo{blo[0] + tiny, blo[1] + tiny, blo[2] + tiny}, shi{bhi[0] - tiny, bhi[1] - tiny, bhi[2] - tiny};
                    const bvxtest::D3 glo{blo[0] - onePercent, blo[1] - onePercent, blo[2] - onePercent},
                        ghi{bhi[0] + onePercent, bhi[1] + onePercent, bhi[2] + onePercent};
                    const bool m = marked.count({x, y, z}) > 0;
                    if (bvxtest::clipOverlaps(d, slo, shi)) { ASSERT_TRUE(m) << "missed cell, triangle " << n; }
                    if (m) { ASSERT_TRUE(bvxtest::clipOverlaps(d, glo, ghi)) << "over-filled cell, triangle " << n; }
                    checked += m;
                }
    }
    EXPECT_GT(checked, 10000u);
}

// Triangles reaching far outside the grid are clipped (float-float, snap.cpp) and stay conservative
// (far vertices out to the float range: Snap.FarVerticesStayConservative in test_snap.cpp).
TEST(Rasterize, ClippedTrianglesStayConservative) {
    bvx::GridDesc g{};
    g.origin = {0, 0, 0};
    g.cellSize = 1.0f;
    g.dims = {4, 4, 4};
    const SnapParams sp = snapParams(g);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> inside(0.0f, 4.0f), far(-1e6f, 1e6f);
    const IVec3 lo{0, 0, 0}, hi{15, 15, 15};
    int clipped = 0;
    for (int n = 0; n < 300; ++n) {
        glm::vec3 p[3] = {{inside(rng), inside(rng), inside(rng)}, {far(rng), far(rng), far(rng)}, {far(rng), inside(rng), far(rng)}};
        std::vector<SnappedTri> pieces;
        clipped += snapTriangle(sp, p, pieces) == SnapOutcome::Clipped;
        std::set<Cell> marked;
        for (const auto& t : pieces)
            for (const auto& c : rasterCells(t, L, lo, hi)) marked.insert(c);
        bvxtest::D3 d[3];
        for (int k = 0; k < 3; ++k)
            for (int i = 0; i < 3; ++i) d[k][i] = double(p[k][i]) * 4 * L;
        for (i64 x = 0; x <= 15; ++x)
            for (i64 y = 0; y <= 15; ++y)
                for (i64 z = 0; z <= 15; ++z) {
                    const double e = 1e-3;
                    const bvxtest::D3 slo{x * L + e, y * L + e, z * L + e}, shi{(x + 1) * L - e, (y + 1) * L - e, (z + 1) * L - e};
                    const double o = 0.01 * L;
                    const bvxtest::D3 glo{x * L - o, y * L - o, z * L - o}, ghi{(x + 1) * L + o, (y + 1) * L + o, (z + 1) * L + o};
                    const bool m = marked.count({x, y, z}) > 0;
                    if (bvxtest::clipOverlaps(d, slo, shi)) { ASSERT_TRUE(m) << "missed, triangle " << n; }
                    if (m) { ASSERT_TRUE(bvxtest::clipOverlaps(d, glo, ghi)) << "over-filled, triangle " << n; }
                }
    }
    EXPECT_EQ(clipped, 300);
}

TEST(Rasterize, WhollyOutsideIsOutside) {
    bvx::GridDesc g{};
    g.cellSize = 1.0f;
    g.dims = {4, 4, 4};
    std::vector<SnappedTri> pieces;
    glm::vec3 p[3] = {{10, 10, 10}, {11, 10, 10}, {10, 11, 10}};
    EXPECT_EQ(snapTriangle(snapParams(g), p, pieces), SnapOutcome::Outside);
    EXPECT_TRUE(pieces.empty());
}
