// Building the coarse grid description.
#pragma once
#include <array>
#include <cstdint>
#include <limits>
#include <span>

#include <glm/vec3.hpp>
#include <glm/ext/vector_int3.hpp>

#include "brickvox/layout.h"
#include "brickvox/mesh.h"
#include "brickvox/status.h"

namespace bvx {

struct Bounds {
    // Float's extremes, not 1e30: a vertex beyond 1e30 must not leave lo at the sentinel.
    glm::vec3 lo{std::numeric_limits<float>::max()};
    glm::vec3 hi{-std::numeric_limits<float>::max()};
    bool empty() const { return !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z); }
    void extend(const glm::vec3& p);
};

// World bounds of the finite vertices referenced by the meshes' triangles.
Bounds computeBounds(std::span<const MeshView> meshes);

// How the builder gets its grid each frame:
// - fixed: an explicit GridDesc;
// - fitted: fitted to the frame's bounds with `resolution` sub-cells along the longest axis
//   (rounded up to whole bricks, with half a sub-cell of padding so that surfaces on the bounds
//   stay inside); origin and cell size follow the frame, so voxels move as the bounds change;
// - anchored (world-anchored): coarse cells of the fixed size `cellSize` on a lattice through
//   `anchor` (origin = anchor + k * cellSize, k integer), dims following the frame's bounds (with
//   an eighth of a cell of padding). Static geometry keeps exactly the same voxels from frame to
//   frame while other meshes move, because vertices are snapped relative to the anchor. Keep the
//   anchor within about 4000 sub-cells of the scene (the float snap's precision).
// On Vulkan the fitted and anchored grids are computed on the GPU from the frame's bounds.
// - automatic: the sub-cell size follows the frame's triangles under a memory budget (autoGrid
//   below), on a world-anchored lattice through the origin. On Vulkan the budget is at most twice
//   the device's maxStorageBufferRange (so the largest per-brick buffer fits that limit).
struct GridSpec {
    bool fitted = true;
    std::uint32_t resolution = 256;
    GridDesc explicitGrid{};
    float cellSize = 0;  // > 0: anchored
    glm::vec3 anchor{0.0f};
    std::uint64_t memoryBudget = 0;  // > 0: automatic, with this budget in bytes
    bool anchored() const { return cellSize > 0; }
    bool automatic() const { return memoryBudget > 0; }
    static GridSpec fit(std::uint32_t resolution) { return GridSpec{true, resolution, {}, 0, {}, 0}; }
    static GridSpec fixed(const GridDesc& g) { return GridSpec{false, 0, g, 0, {}, 0}; }
    static GridSpec anchoredAt(float cellSize, glm::vec3 anchor = glm::vec3(0.0f)) {
        return GridSpec{false, 0, {}, cellSize, anchor, 0};
    }
    static constexpr std::uint64_t kDefaultMemoryBudget = std::uint64_t(256) << 20;
    static GridSpec autoSized(std::uint64_t memoryBudget = kDefaultMemoryBudget) {
        return GridSpec{false, 0, {}, 0, {}, memoryBudget > 0 ? memoryBudget : 1};
    }
};

// Checks a grid: finite origin, cell size in 2^-38..2^62 (the snap's range), dims in 1..16384 per
// axis (BVX_MAX_SUBCELLS_PER_AXIS sub-cells). The cell keys (bvxKeySpace) are 64-bit: any such
// grid has them, however large its box.
Status validateGrid(const GridDesc& grid);
// Checks that a grid snapped against `anchor` keeps the snap's error within BVX_MARGIN: at most
// BVX_MAX_SUBCELLS_INEXACT sub-cells per axis unless the snap is exact (exactSnap).
Status checkSnapRange(const GridDesc& grid, const glm::vec3& anchor);
// True when vertices snap exactly (up to the final rounding): a power-of-two cell size on a lattice
// anchored at the world origin (automatic grids; GridSpec::anchoredAt(2^k)).
bool exactSnap(float cellSize, const glm::vec3& anchor);

// Fits a grid to `bounds`. Empty bounds give a 1x1x1 grid at the origin. Computed in fp32 with
// correctly rounded operations only, so the GPU's grid pass (shaders/grid.comp) gets the same grid.
Result<GridDesc> fitGrid(const Bounds& bounds, std::uint32_t resolution);

// A grid together with the anchor its vertices are snapped against: the grid origin itself for
// fixed and fitted grids (anchorCells = 0); for anchored grids the spec's anchor, with
// origin = anchor + anchorCells * cellSize.
struct FrameGrid {
    GridDesc grid{};
    glm::vec3 anchor{0.0f};
    glm::ivec3 anchorCells{0};
};
// The anchored grid of `spec` over `bounds` (the twin of shaders/grid.comp). Empty bounds give a
// 1x1x1 grid at the anchor.
Result<FrameGrid> anchorGrid(const Bounds& bounds, float cellSize, const glm::vec3& anchor);
// The statistics automatic grids follow: over the accepted (finite) triangles, the squared edge
// lengths (dx*dx + dy*dy) + dz*dz in fp32 without contraction, binned by their binary exponent
// (the float's biased exponent, 0..255): each triangle's shortest edge in `shortest` (the size
// rule) and its longest in `longest` (the memory estimate). The GPU's bounds pass makes the same.
// Thread safety: plain data (add() writes); the grid functions of this header keep no state.
struct EdgeHistogram {
    std::array<std::uint32_t, 256> shortest{}, longest{};
    std::uint64_t total = 0;
    void add(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c);
    int medianBin() const;  // the smallest `shortest` bin holding at least half of the triangles; -1 when empty
};
EdgeHistogram edgeHistogram(std::span<const MeshView> meshes);

// The bytes an automatic grid with coarse cells of 2^cellExp is assumed to need: the Vulkan build's
// device buffers at the grid's counts (the CPU build and the brickmap itself need less), in fp32
// with a fixed order, as grid.comp. Per triangle 176; per triangle whose longest edge is below 2^j
// (its `longest` bin), with x = 2^j / H, (x + 1)^2 coarse entries of 40 bytes and (4x + 1)^2
// sub-cell entries of 16, plus a sub-cell offset (4) per sub-cell entry, capped at 64 per cell;
// bricks = min(cells, coarse entries) of 548 bytes (most of it the per-sub-cell counts and offsets
// the fine stage had before its lists came without a sort; kept, so that the grids chosen stay the
// same: the estimate is now further above the real size). No term per cell: the top level is
// sparse. An over-estimate on the shared models.
float estimateGridBytes(std::uint64_t cells, const EdgeHistogram& edges, int cellExp);

// The automatic grid and why it was chosen. With e the unbiased exponent of the median bin of the
// shortest squared edges and k = floor(e / 2), L = 2^k is the power of two at or below the median
// shortest edge (which lies in [L, 2L)); the sub-cell size is L / 2, so such an edge spans 2..4
// sub-cells (longer ones more), and the coarse cell H = 2L, anchored at the origin (anchorGrid).
// H then doubles (`doublings`) while an axis would exceed 16384 cells or estimateGridBytes the
// budget. No triangles: H = 2. Power-of-two sizes keep every step exact, so
// shaders/grid.comp finds the same grid.
struct AutoGrid {
    FrameGrid frame;
    int medianBin = -1;
    float medianEdge = 0;  // L
    float subCellSize = 0;
    std::uint32_t doublings = 0;
    std::uint64_t estimateBytes = 0;
};
Result<AutoGrid> autoGrid(const Bounds& bounds, const EdgeHistogram& edges, std::uint64_t memoryBudget);
// The same for the frame's meshes: bounds and histograms in one pass over their triangles.
Result<AutoGrid> autoGrid(std::span<const MeshView> meshes, std::uint64_t memoryBudget);
// The error of an automatic grid that no cell size fits (OutOfMemory, naming the budget); the
// same on both backends.
Status autoGridBudgetError(std::uint64_t memoryBudget, std::uint64_t triangles);
// The error of an automatic grid that no cell size fits: autoGridBudgetError when some cell size
// 2^-38..2^62 places `bounds` (so only the budget is short); else an InvalidArgument saying no
// grid can hold the scene, with the coordinate range a grid holds (e.g. vertices near 1e38).
// Both backends report through it.
Status autoGridError(const Bounds& bounds, std::uint64_t memoryBudget, std::uint64_t triangles);

// Resolves any GridSpec against bounds / meshes.
Result<FrameGrid> resolveFrameGrid(const GridSpec& spec, const Bounds& bounds);
Result<FrameGrid> resolveFrameGrid(const GridSpec& spec, std::span<const MeshView> meshes);

}  // namespace bvx
