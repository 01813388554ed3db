// The build result: the brickmap buffers of the layout table, on the host.
#pragma once
#include <bit>
#include <cstdint>
#include <vector>

#include "brickvox/layout.h"
#include "brickvox/status.h"

namespace bvx {

// All lists are sorted by triangle index, so a build is deterministic. Memory follows the occupied
// cells, not the grid's box: the top level is a sparse tree over the coarse cells (brickvox_layout.h:
// TreeNode, bvxTreeLevels, bvxCellKey), and every per-cell array exists for occupied cells only.
// Thread safety: plain data whose const members only read: any number of threads may read (and
// trace) one Brickmap while none modifies it.
struct Brickmap {
    GridDesc grid{};
    std::vector<TreeNode> topNodes;           // per top cell (bvxTopDims): its level-L node (mask 0: empty)
    std::vector<TreeNode> nodes;              // the tree's levels 1 .. L - 1, level 1 first
    std::vector<std::uint64_t> brickCell;     // per brick: linear coarse cell index (cellIndex64; bricks in key order)
    std::vector<std::uint32_t> cellTriBegin;  // per brick: CSR offsets of its coarse cell's list, bricks + 1
    std::vector<std::uint32_t> cellTris;      // triangle indices (into `triangles`)
    std::vector<std::uint64_t> brickMask;     // per brick: bit bvxSubIndex(s) set if occupied
    // Occupied sub-cells only, numbered brick by brick in sub-cell index order: brick b's are
    // brickSubBegin[b] .. brickSubBegin[b + 1] - 1 (bricks + 1 entries: prefixes of the masks'
    // popcounts); occupied sub-cell i lists brickTris[subTriBegin[i] .. subTriBegin[i + 1])
    // (occupiedSubCells + 1 entries). One offset per brick and popcount ranks inside it, instead
    // of 65 offsets per brick.
    std::vector<std::uint32_t> brickSubBegin;
    std::vector<std::uint32_t> subTriBegin;
    std::vector<std::uint32_t> brickTris;     // triangle indices per occupied sub-cell
    std::vector<TriRecord> triangles;         // every input triangle, in input order; a rejected
                                              // (non-finite) one has NaN coordinates and no cell

    std::size_t brickCount() const { return brickCell.size(); }
    std::uint64_t occupiedSubCells() const;
    std::uint64_t byteSize() const;
    // The list of sub-cell `sub` (bvxSubIndex, 0..63) of brick `brick`: brickTris[first, last);
    // empty when the sub-cell is not occupied. The rank of the sub-cell among the brick's occupied
    // ones is the popcount of the mask's lower bits.
    struct ListRange {
        std::uint32_t first = 0, last = 0;
    };
    ListRange subCellList(std::size_t brick, std::uint32_t sub) const {
        const std::uint64_t mask = brickMask[brick];
        if (!(mask >> sub & 1)) return {};
        const std::uint32_t i = brickSubBegin[brick] + std::uint32_t(std::popcount(mask & ((std::uint64_t(1) << sub) - 1)));
        return {subTriBegin[i], subTriBegin[i + 1]};
    }
    // The brick of coarse cell (x,y,z), or kEmpty (also outside the grid): a walk down the tree.
    std::uint32_t findBrick(std::uint32_t x, std::uint32_t y, std::uint32_t z) const;
    // The coarse list of brick `brick`: cellTris[first, last).
    ListRange cellList(std::size_t brick) const { return {cellTriBegin[brick], cellTriBegin[brick + 1]}; }
    // True when sub-cell (x,y,z) of the whole grid (x in 0..4*dims.x-1) is occupied.
    bool subCellOccupied(std::uint32_t x, std::uint32_t y, std::uint32_t z) const;
};

// Rebuilds map.topNodes and map.nodes from map.brickCell, for maps assembled by hand.
// Precondition: brickCell holds valid cells of map.grid in key order (bvxCellKey strictly
// increasing); InvalidArgument otherwise (the map is then left unchanged).
Status buildTopLevel(Brickmap& map);

// Checks the top level against the grid and the bricks: sizes, every node and child index in
// range, and findBrick(brickCell[b]) == b for every brick. InvalidArgument naming the first fault.
Status checkTopLevel(const Brickmap& map);

}  // namespace bvx
