// Exact integer overlap of snapped triangles with lattice boxes, and the dominant-axis
// conservative rasterizer built on it. Internal to the library (used by the CPU backend, the
// oracle in tests, and mirrored by the shaders).
#pragma once
#include <array>
#include <cstdint>

namespace bvx::detail {

using i64 = std::int64_t;
using IVec3 = std::array<i64, 3>;

// A triangle with vertices on the lattice (BVX_LATTICE units per sub-cell, grid origin at 0).
// Coordinates lie in [-BVX_LATTICE, 4*dims*BVX_LATTICE + BVX_LATTICE] (the clip box), and its
// extent along each axis is at most kMaxPieceExtent (the setup stage rejects the frame otherwise).
struct SnappedTri {
    IVec3 v[3];
};

// Largest extent of a triangle piece, in lattice units (2^20: 4096 sub-cells): the plane test's
// triple product of coordinates relative to the piece's corner cell then fits int64.
inline constexpr i64 kMaxPieceExtent = i64(1) << 20;

// Closed lattice box [lo, hi] per axis.
struct LatticeBox {
    IVec3 lo, hi;
};

inline i64 floorDiv(i64 a, i64 b) {  // b > 0
    i64 q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}
inline i64 ceilDiv(i64 a, i64 b) { return -floorDiv(-a, b); }  // b > 0

// The exact separating-axis test: true iff the closed triangle and the closed box intersect.
// Axes: 3 box normals, the triangle normal, the 9 edge x box-axis cross products.
bool overlapsExact(const SnappedTri& t, const LatticeBox& box);

// Box of cell `c` of a lattice grid with cells of `cellSize` units, grown by BVX_MARGIN.
LatticeBox cellBox(const IVec3& c, i64 cellSize);

// Calls emit(x, y, z) once for every cell c in [rangeLo, rangeHi] (inclusive) whose grown box
// cellBox(c, cellSize) overlaps t: exactly the set overlapsExact() accepts, found by
// dominant-axis rasterization (2D footprint on the plane of the largest normal component,
// depth range per column from the plane, two remaining 2D projection tests per cell), or, when
// the triangle's bounds meet one cell along an axis, the one 2D projection test that can fail.
// Precondition: cellSize is a power of two (BVX_LATTICE or a multiple by 4^k).
template <typename Emit>
void rasterize(const SnappedTri& t, i64 cellSize, const IVec3& rangeLo, const IVec3& rangeHi, Emit&& emit);

}  // namespace bvx::detail

#include "raster_impl.h"
