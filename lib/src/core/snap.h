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

// Per-grid constants. A vertex p snaps to the lattice coordinate
//     roundEven(fl(fl(p - anchor) * scale)) - offset
// (one float subtraction, one float multiplication, both correctly rounded, no contraction: this
// file is compiled with -ffp-contract=off), the twin of snap.glsl.
//
// The anchor is a fixed world point; `offset` = 4 * BVX_LATTICE * k is the grid origin's coordinate
// on the anchor's lattice, origin = anchor + k * cellSize (k whole coarse cells). The clip box keeps
// its meaning in grid lattice coordinates: [clipLo, clipHi] = [-L, 4 * L * dims + L] per axis. With
// anchor = origin and offset = 0 (snapParams) this is the plain grid-relative snap. With a fixed
// anchor (snapParamsAnchored) a static vertex gets the same lattice coordinates every frame up to
// the whole-cell shift offset, whatever the frame's origin, so a static mesh keeps its voxels.
//
// Precision of the anchored snap, in lattice units, for a vertex with X = (p - anchor) * scale:
// the subtraction and the multiplication round by at most 2^-24 * |X| each, and the float scale
// differs from 4 * L / cellSize by at most 2^-24 relative, another 2^-24 * |X|; the integer rounding
// adds 0.5. BVX_MARGIN = 1 covers this while |X| <= 2^20 for the geometry inside the grid, i.e. the
// grid lies within 4096 sub-cells (1024 coarse cells) of the anchor on each axis: then the snap
// error is <= 0.5 + 3 * 2^-4 = 0.6875. Move the anchor by whole cells when the scene travels
// farther (that changes only k). One more term when GridDesc::origin (which the tracer uses) is a
// float-rounded anchor + k * cellSize: the lattice sits at the exact anchor + k * cellSize, so the
// rounding of the origin (<= ulp(origin) / 2 world units, times scale) adds to the error; it is 0
// when that sum is exact in float, e.g. a power-of-two cellSize and an anchor on the cell lattice.
struct SnapParams {
    glm::vec3 anchor;  // world point at grid lattice coordinate -offset (the grid origin unless anchored)
    float scale;       // lattice units per world unit = 4 * BVX_LATTICE / cellSize, rounded to float
    IVec3 offset;      // 4 * BVX_LATTICE * (whole cells from the anchor to the grid origin)
    i64 clipLo;        // -BVX_LATTICE
    IVec3 clipHi;      // 4 * dims * BVX_LATTICE + BVX_LATTICE
    // Derived (set by snapParams*): the clip box and the far-outside bounds (half a sub-cell of
    // slack) in anchor-relative lattice units, as floats, for snapTriangle's per-vertex tests.
    float boxLo[3], boxHi[3], farLo[3], farHi[3];
};
// Grid-relative snap: anchor = g.origin, offset = 0.
SnapParams snapParams(const GridDesc& g);
// World-anchored snap for a grid whose origin is anchor + cellsFromAnchor * g.cellSize (g.origin is
// not read: the lattice follows the anchor, the clip box follows g.dims).
SnapParams snapParamsAnchored(const GridDesc& g, glm::vec3 anchor, glm::ivec3 cellsFromAnchor);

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
