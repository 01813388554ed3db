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
    std::uint64_t acceptedTriangles = 0;  // stored in Brickmap::triangles
    std::uint64_t rejectedTriangles = 0;  // NaN/Inf coordinates
    std::uint64_t outsideTriangles = 0;   // accepted, but touching no cell of the grid
    std::uint64_t clippedTriangles = 0;   // extended past the grid and were clipped
    std::uint64_t occupiedCells = 0;
    std::uint64_t bricks = 0;
    std::uint64_t occupiedSubCells = 0;
    std::uint64_t cellEntries = 0;
    std::uint64_t subCellEntries = 0;
    std::uint64_t bytes = 0;
    std::vector<StageTime> stages;
    double totalMs = 0.0;
};

}  // namespace bvx
