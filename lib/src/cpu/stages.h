// The CPU reference backend's pipeline stages. Each has the name of its shader (shaders/) and of
// its test: setup -> coarse -> bricks -> fine.
#pragma once
#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "brickvox/brickmap.h"
#include "brickvox/grid.h"
#include "brickvox/mesh.h"
#include "brickvox/status.h"
#include "core/raster.h"

namespace bvx::cpu {

// The frame's triangles (all of them, in input order) with their lattice pieces. Triangle t has
// pieceCount[t] pieces (0: it misses the grid or is rejected, rejectedFlag[t]: a non-finite
// coordinate); its first is pieces[t] (one slot per triangle, written in place by the setup blocks:
// no gather pass), the others (a clipped triangle's, up to 6) extra[extraBegin[t] ..]. Kept from
// frame to frame by the builder, so the vectors' capacity is reused.
struct FrameTriangles {
    std::vector<TriRecord> records;
    std::vector<detail::SnappedTri> pieces;
    std::vector<std::uint8_t> pieceCount;
    std::vector<std::uint8_t> rejectedFlag;
    std::vector<detail::SnappedTri> extra;
    std::vector<std::uint32_t> extraBegin;                     // valid where pieceCount[t] > 1
    std::vector<std::vector<detail::SnappedTri>> blockExtra;   // scratch: per triangle block
    std::vector<std::vector<std::uint32_t>> blockClipped;      // scratch: triangles with extra pieces, per block
    std::uint64_t input = 0;
    std::uint64_t rejected = 0;  // a NaN/Inf coordinate
    std::uint64_t clipped = 0;

    // The pieces of triangle t; `scratch` (7 pieces) holds them when there are several.
    std::span<const detail::SnappedTri> piecesOf(std::size_t t, detail::SnappedTri* scratch) const {
        const std::uint32_t k = pieceCount[t];
        if (k <= 1) return {pieces.data() + t, k};
        scratch[0] = pieces[t];
        std::copy_n(extra.begin() + extraBegin[t], k - 1, scratch + 1);
        return {scratch, k};
    }
};

// setup: reads the caller's meshes, rejects non-finite triangles, snaps the rest onto the grid's
// lattice. Fails (naming mesh, triangle and index) on an index >= vertexCount or a bad view.
Status stageSetup(std::span<const MeshView> meshes, const bvx::FrameGrid& grid, unsigned threads, FrameTriangles& out);

// One (cell, triangle) pair of the coarse stage, with the triangle's sub-cells in that cell.
struct CoarseEntry {
    std::uint64_t keyTri;  // cell key (bvxCellKey) << CoarseEntries::triBits | triangle
    std::uint64_t mask;    // bit bvxSubIndex(s) for each sub-cell s of the cell the triangle overlaps (never 0)
};

// The coarse stage's entries sorted by cell key, then by triangle. The vectors are kept from frame
// to frame (their capacity is reused).
struct CoarseEntries {
    std::vector<CoarseEntry> sorted;
    std::vector<std::vector<CoarseEntry>> blocks;  // scratch: per triangle block, in triangle order
    std::vector<CoarseEntry> scratch;              // scratch of the sort
    std::vector<std::uint32_t> counts;             // scratch of the sort
    std::uint64_t outside = 0;                     // accepted triangles in no cell
    // Bits of keyTri below the key: 32 where the grid's keys fit 32 bits; else the bits of the
    // largest triangle index, so that the key and the triangle share one 64-bit word (a 16-byte
    // entry, sorted as one integer) up to world-sized grids.
    std::uint32_t triBits = 32;
    std::uint64_t key(const CoarseEntry& e) const { return e.keyTri >> triBits; }
    std::uint32_t tri(const CoarseEntry& e) const { return std::uint32_t(e.keyTri & ((std::uint64_t(1) << triBits) - 1)); }
};

// coarse: rasterizes every triangle at sub-cell size (the fine raster) and groups its sub-cells by
// coarse cell: (key, triangle, mask) entries in triangle order, then a stable radix sort by key.
// The cells with a nonzero mask are exactly the coarse raster's cells (a cell's grown box is the
// union of its sub-cells'), so this is coarse.comp's output and fine.comp's masks at once.
// Fails when the entries exceed 2^32-1, or when the key and triangle bits exceed 64 (grids of more
// than 2^32 keys, with as many triangles as 2^64 / keys).
// A part of a frame (the static layer's meshes, or the dynamic ones): `frameIndex` gives each of
// `tris`' triangles its index in the whole frame of `frameTriangles` (which sets triBits), so that
// the parts' sorted entries merge into the frame's (mergeEntries).
Status stageCoarse(const FrameTriangles& tris, const GridDesc& grid, unsigned threads, CoarseEntries& out,
                   const std::uint32_t* frameIndex = nullptr, std::uint64_t frameTriangles = 0);

// bricks: one brick per run of equal keys (bricks in key order): brickCell, cellTriBegin /
// cellTris, and the tree over them (topNodes, nodes).
// `keys`, when given, receives each brick's cell key.
void stageBricks(const CoarseEntries& entries, Brickmap& out, std::vector<std::uint64_t>* keys = nullptr);

// fine: the sub-cell lists from the entries' masks: brickMask and brickSubBegin / subTriBegin /
// brickTris, each sub-cell's list sorted by triangle. Precondition: stageBricks ran on `entries`.
Status stageFine(const CoarseEntries& entries, unsigned threads, Brickmap& out);

}  // namespace bvx::cpu
