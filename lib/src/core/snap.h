// Snapping world-space triangles onto the integer lattice of a grid (the `setup` stage's core).
// shaders/snap.glsl is the GLSL twin: same operations in the same order, fp32 only (no double on
// the GPU), so the CPU and the GPU give the same lattice pieces bit for bit.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "brickvox/layout.h"
#include "core/raster.h"

namespace bvx::detail {

// Per-grid constants. The float path below is what a shader reproduces bit for bit: one
// subtraction and one multiplication per coordinate, both correctly rounded, no contraction
// (this file is compiled with -ffp-contract=off), then round-half-even.
struct SnapParams {
    glm::vec3 origin;
    float scale;      // lattice units per world unit = 4 * BVX_LATTICE / cellSize
    i64 clipLo;       // -BVX_LATTICE
    IVec3 clipHi;     // 4 * dims * BVX_LATTICE + BVX_LATTICE
};
SnapParams snapParams(const GridDesc& grid);

enum class SnapOutcome { Inside, Clipped, Outside };

// Appends the lattice pieces of triangle p[0..2] to `pieces`: one piece when the triangle lies in
// the clip box (the grid grown by one sub-cell); otherwise the triangle clipped to that box and
// fan-triangulated (up to 7 pieces), or none when it misses the grid.
//
// The clip runs in float-float (a value is hi + lo, two floats: a 48-bit significand) built only
// from correctly rounded fp32 add/sub/mul and a correctly rounded division (fdivRn on the GPU), in
// units of 2^-64 lattice units so that nothing overflows out to the float range. Sutherland-Hodgman,
// with each crossing interpolated from the end of its edge nearer to the plane (a far vertex costs
// no precision near the grid) and only the deepest run of inside vertices kept (so at most 9
// vertices and 7 pieces even when rounding leaves the polygon slightly non-convex).
// Error before the integer rounding: a crossing is off by about 2^-46 times its distance from the
// nearer end of its edge, so the clipped polygon lies within 2^-24 lattice units (Hausdorff) of the
// exact clip of the float triangle under the float scale whenever every polygon edge that crosses
// the grid has an end within 2^20 lattice units of its crossing; measured: below 1e-7 on 7,000
// clipped triangles with vertices out to 3e38 (tests/test_snap.cpp). An edge with both ends far
// away that still passes through the grid (a triangle edge whose two vertices lie far on either
// side of the grid, or the chord across a clip plane of a huge triangle tilted against the axes)
// loses about 2^-46 of its length at the crossing, the limit of 48-bit arithmetic (fp64: 2^-53);
// that is at most 2^-6 lattice units for edges up to 2^40 units (2^32 sub-cells) long. So clipped
// pieces keep the inside path's snap error (<= 0.5 + 2^-3), within BVX_MARGIN.
// Supported scales: 2^-52 <= scale <= 2^48 (cellSize between 2^-38 and 2^62 world units).
// Precondition: all coordinates finite.
SnapOutcome snapTriangle(const SnapParams& sp, const glm::vec3 p[3], std::vector<SnappedTri>& pieces);

// For tests: the clipped polygon of triangle p (at most 9 vertices) before the integer rounding,
// in grid lattice units, each coordinate the float-float hi[k][i] + lo[k][i] (exactly the values
// snap.glsl's clipFF gives, times 2^64); returns its size, 0 when nothing of area is left. For a
// triangle inside the clip box this is the triangle itself.
int clipTriangleToLattice(const SnapParams& sp, const glm::vec3 p[3], float hi[9][3], float lo[9][3]);

}  // namespace bvx::detail
