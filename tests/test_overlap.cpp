// The exact triangle/box test (overlapsExact): ties on faces, edges and corners, slivers, huge
// triangles, and agreement with an independent clipping oracle.
#include <gtest/gtest.h>

#include "brickvox/layout.h"
#include "core/raster.h"
#include "oracle.h"

using namespace bvx::detail;
constexpr i64 L = bvx::layout::BVX_LATTICE;
constexpr i64 m = bvx::layout::BVX_MARGIN;

namespace {
LatticeBox box(i64 x0, i64 y0, i64 z0, i64 x1, i64 y1, i64 z1) { return {{x0, y0, z0}, {x1, y1, z1}}; }
SnappedTri tri(IVec3 a, IVec3 b, IVec3 c) { return {{a, b, c}}; }
}  // namespace

TEST(Overlap, FaceOnCellBoundaryTouchesBothSides) {
    // A quad half in the plane x = 4L, the shared face of cells 3 and 4.
    SnappedTri t = tri({4 * L, 0, 0}, {4 * L, 8 * L, 0}, {4 * L, 0, 8 * L});
    EXPECT_TRUE(overlapsExact(t, cellBox({3, 1, 1}, L)));
    EXPECT_TRUE(overlapsExact(t, cellBox({4, 1, 1}, L)));
    EXPECT_FALSE(overlapsExact(t, cellBox({2, 1, 1}, L)));
    EXPECT_FALSE(overlapsExact(t, cellBox({5, 1, 1}, L)));
    // Without the margin the closed boxes still share the face.
    EXPECT_TRUE(overlapsExact(t, box(3 * L, L, L, 4 * L, 2 * L, 2 * L)));
    EXPECT_FALSE(overlapsExact(t, box(3 * L, L, L, 4 * L - 1, 2 * L, 2 * L)));
}

TEST(Overlap, VertexOnCornerTouchesAllEightCells) {
    SnappedTri t = tri({2 * L, 2 * L, 2 * L}, {2 * L + 3, 2 * L + 1, 2 * L}, {2 * L, 2 * L + 2, 2 * L + 5});
    int touched = 0;
    for (i64 x = 0; x < 4; ++x)
        for (i64 y = 0; y < 4; ++y)
            for (i64 z = 0; z < 4; ++z) touched += overlapsExact(t, cellBox({x, y, z}, L));
    // The triangle pokes into cells 2 only on the + side, but the corner touches cells 1 too.
    EXPECT_EQ(touched, 8);
}

TEST(Overlap, EdgeOnCellEdge) {
    // A triangle whose edge runs along the cell edge x = L, y = L (parallel to z) and leans away.
    SnappedTri t = tri({L, L, 0}, {L, L, 4 * L}, {-3 * L, 5 * L, 2 * L});
    EXPECT_TRUE(overlapsExact(t, cellBox({1, 1, 1}, L)));   // touches the edge only
    EXPECT_TRUE(overlapsExact(t, cellBox({0, 1, 1}, L)));
    EXPECT_TRUE(overlapsExact(t, cellBox({1, 0, 1}, L)));   // corner edge of the margin box
    EXPECT_FALSE(overlapsExact(t, cellBox({2, 2, 1}, L)));
    EXPECT_FALSE(overlapsExact(t, box(L + 1, L + 1, 0, 2 * L, 2 * L, 4 * L)));
}

TEST(Overlap, PlaneSeparatesBoxNearDiagonal) {
    // Box inside the triangle's bounding box but off its plane: only the normal axis separates.
    SnappedTri t = tri({0, 0, 0}, {8 * L, 0, 8 * L}, {0, 8 * L, 8 * L});  // plane z = x + y
    EXPECT_FALSE(overlapsExact(t, box(6 * L, 0, 0, 7 * L, L, L)));       // below the plane
    EXPECT_TRUE(overlapsExact(t, box(4 * L - 1, 0, 4 * L - 1, 4 * L + 1, 1, 4 * L + 1)));
}

TEST(Overlap, SliverAndDegenerate) {
    // Zero-area segment crossing a box, and a point inside one.
    SnappedTri seg = tri({0, 0, 0}, {10 * L, 10 * L, 10 * L}, {10 * L, 10 * L, 10 * L});
    EXPECT_TRUE(overlapsExact(seg, box(5 * L, 5 * L, 5 * L, 6 * L, 6 * L, 6 * L)));
    EXPECT_FALSE(overlapsExact(seg, box(5 * L, 6 * L + 1, 5 * L, 6 * L, 7 * L, 6 * L)));
    SnappedTri pt = tri({3, 4, 5}, {3, 4, 5}, {3, 4, 5});
    EXPECT_TRUE(overlapsExact(pt, box(0, 0, 0, 3, 4, 5)));
    EXPECT_FALSE(overlapsExact(pt, box(0, 0, 0, 3, 4, 4)));
    // A sliver one lattice unit thick at its widest.
    SnappedTri sl = tri({0, 0, 0}, {100 * L, 0, 0}, {50 * L, 1, 0});
    EXPECT_TRUE(overlapsExact(sl, box(49 * L, 0, -1, 50 * L, 0, 1)));
    EXPECT_FALSE(overlapsExact(sl, box(49 * L, 2, -1, 50 * L, 5, 1)));
}

TEST(Overlap, HugeTriangleSpanningTheGrid) {
    const i64 E = 4 * 512 * L;  // the largest grid, in lattice units
    SnappedTri t = tri({-L, -L, E / 2}, {E + L, -L, E / 2 + 7}, {-L, E + L, E / 2 - 3});
    EXPECT_TRUE(overlapsExact(t, box(E - L, E - 3 * L, E / 2 - L, E, E - 2 * L, E / 2 + L)) ==
                bvxtest::clipOverlaps(
                    std::array<bvxtest::D3, 3>{{{-1.0 * L, -1.0 * L, E / 2.0}, {double(E + L), -1.0 * L, E / 2.0 + 7}, {-1.0 * L, double(E + L), E / 2.0 - 3}}}.data(),
                    {double(E - L), double(E - 3 * L), double(E / 2 - L)}, {double(E), double(E - 2 * L), double(E / 2 + L)}));
    EXPECT_TRUE(overlapsExact(t, box(0, 0, E / 2 - 1, L, L, E / 2 + 1)));
    EXPECT_FALSE(overlapsExact(t, box(0, 0, E / 2 + 2 * L, L, L, E / 2 + 3 * L)));
}

TEST(Overlap, AgreesWithClippingOracleOnRandomBoxes) {
    bvxtest::TriangleGen gen(7, 16 * L);
    std::uniform_int_distribution<i64> cell(0, 15);
    int decided = 0;
    for (int n = 0; n < 20000; ++n) {
        SnappedTri t = gen.next();
        bvxtest::D3 d[3];
        bvxtest::toD3(t, d);
        const IVec3 c{cell(gen.rng()), cell(gen.rng()), cell(gen.rng())};
        bvxtest::D3 lo, hi, lo2, hi2;
        bvxtest::cellBoxD(c, L, -1e-6, lo, hi);  // shrunk: overlap here implies overlap
        bvxtest::cellBoxD(c, L, 1e-6, lo2, hi2);  // grown: no overlap here implies none
        const bool exact = overlapsExact(t, cellBox(c, L));
        if (bvxtest::clipOverlaps(d, lo, hi)) {
            ASSERT_TRUE(exact) << "n=" << n;
            ++decided;
        } else if (!bvxtest::clipOverlaps(d, lo2, hi2)) {
            ASSERT_FALSE(exact) << "n=" << n;
            ++decided;
        }
    }
    EXPECT_GT(decided, 19000);
}
