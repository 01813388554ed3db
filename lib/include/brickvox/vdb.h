// OpenVDB export and independent validation (library brickvox::vdb, links OpenVDB).
#pragma once
#include <cstdint>
#include <span>
#include <string>

#include "brickvox/brickmap.h"
#include "brickvox/status.h"

namespace bvx {

// Thread safety: exportVdb and validateOccupancy may run on several threads at once (they only read
// `map`; OpenVDB's initialize() is thread-safe, its tools use TBB's shared pool).
struct VdbExportOptions {
    bool coarseCells = false;  // also write a BoolGrid "cells" at coarse resolution
};

// Writes a BoolGrid "occupancy" at sub-cell resolution whose voxel centers are the sub-cell
// centers of `map.grid` (world transform included). Writes to a temporary file first and renames
// it, so a failed export leaves no half-written file.
Status exportVdb(const Brickmap& map, const std::string& path, const VdbExportOptions& opts = {});

struct ValidationCounts {
    std::uint64_t missed = 0;    // voxels with d < h/2 that are not occupied
    std::uint64_t spurious = 0;  // occupied voxels with d > sqrt(3)/2 h
    std::uint64_t checked = 0;   // voxels examined (near-surface band plus occupied)
};

// Tolerances of the sandwich test, in units of the voxel edge h. The build over-fills by at most
// 1.6/256 h (lattice snapping); OpenVDB's distances are float.
inline constexpr double kMissTolerance = 1e-3;
inline constexpr double kSpuriousTolerance = 1e-2;

// Compares the occupancy of `map` with OpenVDB's unsigned distance field of map.triangles.
Result<ValidationCounts> validateOccupancy(const Brickmap& map);

}  // namespace bvx
