// A naive exact voxelizer, written independently of the library for `brickvox bench` to compare
// against: every sub-cell of each triangle's bounding box is tested with a separating-axis
// triangle/box test (Akenine-Möller's 13 axes) into a bit grid. No coarse cells, no lists, no
// rasterization: only the occupancy bits, which is the least a voxelizer can produce.
//
// It evaluates the same rule as the library's documented occupancy (README, Correctness): each
// vertex snaps to the lattice of 256 units per sub-cell as roundEven(fl(fl(p - origin) * scale))
// with scale = fl(1024 / cellSize), and a sub-cell is occupied iff the snapped closed triangle
// intersects the closed sub-cell box grown by one lattice unit. The test runs in exact integer
// arithmetic (int64, __int128 for the plane), so on a fitted grid its bits must equal the
// library's CPU build (test_naive_voxelizer). Triangles the library would clip (reaching more
// than a sub-cell past the grid) are tested unclipped, inside the grid only.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include <brickvox/layout.h>

namespace bvxtool {

// Occupancy bits of the grid's sub-cells, x fastest, then y, then z.
struct BitGrid {
    std::uint32_t nx = 0, ny = 0, nz = 0;
    std::vector<std::uint64_t> words;
    std::uint64_t index(std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
        return (std::uint64_t(z) * ny + y) * nx + x;
    }
    bool test(std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
        const std::uint64_t i = index(x, y, z);
        return words[i >> 6] >> (i & 63) & 1;
    }
    std::uint64_t count() const;
};

struct NaiveStats {
    std::uint64_t boxTests = 0;   // sub-cells tested (the bounding boxes' volume)
    std::uint64_t skipped = 0;    // non-finite or far outside the grid (more than 2^24 lattice units)
};

// Voxelizes triangles given as vertex triples (3 per triangle, world space) into the sub-cells of
// `grid` on `threads` threads (0 = hardware concurrency). Deterministic.
BitGrid naiveVoxelize(const bvx::layout::GridDesc& grid, std::span<const glm::vec3> triangleVertices, unsigned threads,
                      NaiveStats* stats = nullptr);

}  // namespace bvxtool
