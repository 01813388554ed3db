// What a build did.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace bvx {

struct StageTime {
    std::string stage;  // setup, coarse, bricks, fine (with static meshes, CPU: static, setup, coarse, bricks, fine, merge, records)
    double ms = 0.0;
};

// How an automatic grid (GridSpec::autoSized) was chosen: see bvx::autoGrid.
struct AutoGridStats {
    bool used = false;
    int medianBin = -1;        // the edge histogram's median bin (biased exponent of the squared shortest edge)
    float medianEdge = 0;      // L: the power of two at or below the median shortest edge
    float subCellSize = 0;     // the chosen sub-cell size (L / 2, doubled `doublings` times)
    std::uint32_t doublings = 0;  // doublings for the axis limit, the cell limit or the memory budget
    std::uint64_t estimateBytes = 0;
    std::uint64_t budgetBytes = 0;
};

struct BuildStats {
    std::uint64_t inputTriangles = 0;
    std::uint64_t acceptedTriangles = 0;  // inputTriangles - rejectedTriangles
    std::uint64_t rejectedTriangles = 0;  // NaN/Inf coordinates
    std::uint64_t outsideTriangles = 0;   // accepted, but touching no cell of the grid
    std::uint64_t clippedTriangles = 0;   // extended past the grid and were clipped
    std::uint64_t occupiedCells = 0;
    std::uint64_t bricks = 0;
    std::uint64_t occupiedSubCells = 0;
    std::uint64_t cellEntries = 0;
    std::uint64_t subCellEntries = 0;
    std::uint64_t bytes = 0;
    std::vector<StageTime> stages;  // CPU: wall time per stage; Vulkan: GPU timestamps per stage
    std::vector<StageTime> passes;  // Vulkan: GPU time of each pass (grid, setup, coarse.count, ..., fine.fill)
    double totalMs = 0.0;           // sum of `stages`
    double hostMs = 0.0;            // wall time of the whole build() call
    std::uint32_t capacityRebuilds = 0;  // frames built again after growing a buffer
    std::string capacityNote;            // what grew, e.g. "cellEntries 1024 -> 7936"
    // Vulkan: the builder frame these statistics are of. On the record path they arrive a ring's
    // length later (the frame k statistics are read when frame k + framesInFlight is recorded).
    std::uint64_t frameIndex = 0;
    // false when the frame overflowed a capacity (see capacityNote): its result is safe to read
    // but partial; the buffers grow for a later frame.
    bool complete = true;
    AutoGridStats autoGrid;
    // CPU, with static meshes (MeshView::staticRevision): the frame's static triangles and whether
    // their layer was voxelized again this frame (else kept: the frame voxelized the others only).
    std::uint64_t staticTriangles = 0;
    bool staticLayerBuilt = false;
};

}  // namespace bvx
