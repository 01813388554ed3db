// The exact triangle/box separating-axis test: the oracle the rasterizer must equal.
#include "core/raster.h"

#include <algorithm>

#include "brickvox/layout.h"

namespace bvx::detail {

namespace {
bool separatedOn(const SnappedTri& t, const i64 a[3], const LatticeBox& b) {
    Span tri = projectTri(t, a);
    i64 lo = 0, hi = 0;
    for (int i = 0; i < 3; ++i) {
        i64 x = a[i] * b.lo[i], y = a[i] * b.hi[i];
        lo += std::min(x, y);
        hi += std::max(x, y);
    }
    return tri.hi < lo || tri.lo > hi;
}
}  // namespace

bool overlapsExact(const SnappedTri& tri, const LatticeBox& box) {
    for (int i = 0; i < 3; ++i) {
        i64 a[3] = {0, 0, 0};
        a[i] = 1;
        if (separatedOn(tri, a, box)) return false;
    }
    // The boxes overlap: relative to the first vertex, the products below depend on the
    // triangle's and the box's extent only, not on where they lie in a large grid.
    SnappedTri t = tri;
    LatticeBox b = box;
    for (int i = 0; i < 3; ++i) {
        const i64 o = tri.v[0][i];
        for (auto& v : t.v) v[i] -= o;
        b.lo[i] -= o;
        b.hi[i] -= o;
    }
    i64 e[3][3];
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i) e[k][i] = t.v[(k + 1) % 3][i] - t.v[k][i];
    i64 n[3] = {e[0][1] * e[1][2] - e[0][2] * e[1][1], e[0][2] * e[1][0] - e[0][0] * e[1][2],
                e[0][0] * e[1][1] - e[0][1] * e[1][0]};
    if (separatedOn(t, n, b)) return false;
    for (int k = 0; k < 3; ++k) {
        for (int j = 0; j < 3; ++j) {
            // a = e_k x unit_j
            i64 a[3] = {0, 0, 0};
            a[(j + 1) % 3] = e[k][(j + 2) % 3];
            a[(j + 2) % 3] = -e[k][(j + 1) % 3];
            if (separatedOn(t, a, b)) return false;
        }
    }
    return true;
}

LatticeBox cellBox(const IVec3& c, i64 C) {
    constexpr i64 m = layout::BVX_MARGIN;
    LatticeBox b;
    for (int i = 0; i < 3; ++i) {
        b.lo[i] = c[i] * C - m;
        b.hi[i] = (c[i] + 1) * C + m;
    }
    return b;
}

}  // namespace bvx::detail
