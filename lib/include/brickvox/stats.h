// What a build did.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace bvx {

struct StageTime {
    std::string stage;  // setup, coarse, bricks, fine
    double ms = 0.0;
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
    double totalMs = 0.0;           // sum of `stages`
    double hostMs = 0.0;            // wall time of the whole build() call
    std::uint32_t capacityRebuilds = 0;  // frames built again after growing a buffer
    std::string capacityNote;            // what grew, e.g. "cellEntries 1024 -> 7936"
};

}  // namespace bvx
