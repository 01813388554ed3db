// The build result: the brickmap buffers of the layout table, on the host.
#pragma once
#include <cstdint>
#include <vector>

#include "brickvox/layout.h"

namespace bvx {

// All lists are sorted by triangle index, so a build is deterministic.
struct Brickmap {
    GridDesc grid{};
    std::vector<std::uint32_t> cellBrick;     // per coarse cell: brick id or kEmpty
    std::vector<std::uint32_t> cellTriBegin;  // CSR offsets, cellCount + 1
    std::vector<std::uint32_t> cellTris;      // triangle indices (into `triangles`)
    std::vector<std::uint32_t> brickCell;     // per brick: linear coarse cell index
    std::vector<std::uint64_t> brickMask;     // per brick: bit bvxSubIndex(s) set if occupied
    std::vector<std::uint32_t> brickTriBegin; // CSR offsets over brick sub-cells, bricks*64 + 1
    std::vector<std::uint32_t> brickTris;     // triangle indices per sub-cell
    std::vector<TriRecord> triangles;         // every input triangle, in input order; a rejected
                                              // (non-finite) one has NaN coordinates and no cell

    std::size_t brickCount() const { return brickCell.size(); }
    std::uint64_t occupiedSubCells() const;
    std::uint64_t byteSize() const;
    // True when sub-cell (x,y,z) of the whole grid (x in 0..4*dims.x-1) is occupied.
    bool subCellOccupied(std::uint32_t x, std::uint32_t y, std::uint32_t z) const;
};

}  // namespace bvx
