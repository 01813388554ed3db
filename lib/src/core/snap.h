// Snapping world-space triangles onto the integer lattice of a grid (the `setup` stage's core).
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
// the clip box (the grid grown by one sub-cell); otherwise the triangle clipped to that box in
// double precision and fan-triangulated (up to 7 pieces), or none when it misses the grid.
// Each piece is within 0.625 lattice units of the float triangle (BVX_MARGIN covers it).
// Precondition: all coordinates finite.
SnapOutcome snapTriangle(const SnapParams& sp, const glm::vec3 p[3], std::vector<SnappedTri>& pieces);

}  // namespace bvx::detail
