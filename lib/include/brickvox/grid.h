// Building the coarse grid description.
#pragma once
#include <cstdint>
#include <span>

#include <glm/vec3.hpp>

#include "brickvox/layout.h"
#include "brickvox/mesh.h"
#include "brickvox/status.h"

namespace bvx {

struct Bounds {
    glm::vec3 lo{1e30f};
    glm::vec3 hi{-1e30f};
    bool empty() const { return !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z); }
    void extend(const glm::vec3& p);
};

// World bounds of the finite vertices referenced by the meshes' triangles.
Bounds computeBounds(std::span<const MeshView> meshes);

// How the builder gets its grid each frame: an explicit GridDesc, or one fitted to the frame's
// bounds with `resolution` sub-cells along the longest axis (rounded up to whole bricks, with
// half a sub-cell of padding so that surfaces on the bounds stay inside).
struct GridSpec {
    bool fitted = true;
    std::uint32_t resolution = 256;
    GridDesc explicitGrid{};
    static GridSpec fit(std::uint32_t resolution) { return GridSpec{true, resolution, {}}; }
    static GridSpec fixed(const GridDesc& g) { return GridSpec{false, 0, g}; }
};

// Checks a grid: finite origin, positive finite cell size, dims in 1..512 per axis
// (BVX_MAX_SUBCELLS_PER_AXIS sub-cells) and at most kMaxCells coarse cells in all.
Status validateGrid(const GridDesc& grid);
inline constexpr std::uint64_t kMaxCells = std::uint64_t(1) << 27;

// Fits a grid to `bounds`. Empty bounds give a 1x1x1 grid at the origin.
Result<GridDesc> fitGrid(const Bounds& bounds, std::uint32_t resolution);

// Resolves a GridSpec against the frame's meshes.
Result<GridDesc> resolveGrid(const GridSpec& spec, std::span<const MeshView> meshes);

}  // namespace bvx
