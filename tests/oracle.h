// Independent reference geometry for tests: triangle/box overlap by clipping the triangle
// polygon to the box in double precision. It differs from the library's integer SAT in method,
// so agreement is evidence; callers grow or shrink the box by a small slack to stay off ties.
#pragma once
#include <algorithm>
#include <array>
#include <random>
#include <vector>

#include "core/raster.h"

namespace bvxtest {

using D3 = std::array<double, 3>;

// Fixed storage, no allocation: the suites call this per triangle and cell, tens of millions of
// times, which under ASan's allocator dominated the whole suite. Each plane at most doubles the
// vertex count (one kept vertex and one crossing per edge), so 3 * 2^6 always suffices.
inline bool clipOverlaps(const D3 tri[3], const D3& lo, const D3& hi) {
    constexpr std::size_t kMaxVertices = 3 << 6;
    std::array<D3, kMaxVertices> bufA, bufB;
    D3* poly = bufA.data();
    D3* out = bufB.data();
    std::size_t n = 3;
    std::copy(tri, tri + 3, poly);
    for (int axis = 0; axis < 3; ++axis) {
        for (int side = 0; side < 2; ++side) {
            const double plane = side ? hi[axis] : lo[axis];
            const double sign = side ? 1.0 : -1.0;
            std::size_t m = 0;
            for (std::size_t i = 0; i < n; ++i) {
                const D3& a = poly[i];
                const D3& b = poly[(i + 1) % n];
                double da = sign * (a[axis] - plane), db = sign * (b[axis] - plane);
                if (da <= 0) out[m++] = a;
                if ((da <= 0) != (db <= 0)) {
                    double t = da / (da - db);
                    D3 x;
                    for (int j = 0; j < 3; ++j) x[j] = a[j] + t * (b[j] - a[j]);
                    out[m++] = x;
                }
            }
            std::swap(poly, out);
            n = m;
            if (n == 0) return false;
        }
    }
    return true;
}

inline void toD3(const bvx::detail::SnappedTri& t, D3 out[3]) {
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i) out[k][i] = double(t.v[k][i]);
}

// Box of lattice cell c (cell size C, BVX_MARGIN grown) plus `slack` on each side, as doubles.
inline void cellBoxD(const bvx::detail::IVec3& c, bvx::detail::i64 C, double slack, D3& lo, D3& hi) {
    auto b = bvx::detail::cellBox(c, C);
    for (int i = 0; i < 3; ++i) {
        lo[i] = double(b.lo[i]) - slack;
        hi[i] = double(b.hi[i]) + slack;
    }
}

// Random lattice triangles of assorted shapes inside [0, extent)^3.
class TriangleGen {
public:
    explicit TriangleGen(unsigned seed, bvx::detail::i64 extent) : mRng(seed), mExtent(extent) {}
    bvx::detail::SnappedTri next() {
        using bvx::detail::i64;
        std::uniform_int_distribution<i64> any(0, mExtent - 1);
        std::uniform_int_distribution<int> kind(0, 7);
        bvx::detail::SnappedTri t;
        const int k = kind(mRng);
        const i64 size = k < 3 ? 64 : k < 5 ? 2048 : mExtent;  // small, medium, huge
        for (int i = 0; i < 3; ++i) t.v[0][i] = any(mRng);
        std::uniform_int_distribution<i64> d(-size, size);
        for (int v = 1; v < 3; ++v)
            for (int i = 0; i < 3; ++i) t.v[v][i] = std::clamp<i64>(t.v[0][i] + d(mRng), 0, mExtent - 1);
        if (k == 5) t.v[2] = t.v[1];                                  // degenerate: a segment
        if (k == 6) {                                                  // axis-aligned, on a lattice plane
            const int ax = int(any(mRng) % 3);
            const i64 plane = (any(mRng) / 256) * 256;
            for (auto& p : t.v) p[ax] = plane;
        }
        if (k == 7) {                                                  // sliver: nearly collinear
            for (int i = 0; i < 3; ++i) t.v[2][i] = (t.v[0][i] + t.v[1][i]) / 2 + (i == 0 ? 1 : 0);
        }
        return t;
    }
    std::mt19937& rng() { return mRng; }

private:
    std::mt19937 mRng;
    bvx::detail::i64 mExtent;
};

}  // namespace bvxtest
