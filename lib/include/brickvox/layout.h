// The brickmap buffer layout shared with the shaders (see shaders/brickvox_layout.h).
#pragma once
#include "brickvox_layout.h"

namespace bvx {
using layout::GridDesc;
using layout::TriRecord;
using layout::TreeNode;
inline constexpr std::uint32_t kEmpty = layout::BVX_EMPTY;
inline constexpr std::uint32_t kBrickDim = layout::BVX_BRICK_DIM;
inline constexpr std::uint32_t kBrickCells = layout::BVX_BRICK_CELLS;

// Number of coarse cells of a grid, 64-bit.
inline std::uint64_t cellCount(const GridDesc& g) {
    return std::uint64_t(g.dims.x) * g.dims.y * g.dims.z;
}
// Linear index of coarse cell (x,y,z), x fastest, 64-bit.
inline std::uint64_t cellIndex64(const GridDesc& g, std::uint32_t x, std::uint32_t y, std::uint32_t z) {
    return x + std::uint64_t(g.dims.x) * (y + std::uint64_t(g.dims.y) * z);
}
// Coarse cell (x,y,z) of linear index c (the inverse of cellIndex64).
inline layout::uvec3 cellCoord(const GridDesc& g, std::uint64_t c) {
    return layout::uvec3(std::uint32_t(c % g.dims.x), std::uint32_t(c / g.dims.x % g.dims.y),
                         std::uint32_t(c / (std::uint64_t(g.dims.x) * g.dims.y)));
}
inline float subCellSize(const GridDesc& g) { return g.cellSize / float(kBrickDim); }
}  // namespace bvx
