// The CPU reference backend's pipeline stages. Each has the name of its shader (shaders/) and of
// its test: setup -> coarse -> bricks -> fine.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "brickvox/brickmap.h"
#include "brickvox/grid.h"
#include "brickvox/mesh.h"
#include "brickvox/status.h"
#include "core/raster.h"

namespace bvx::cpu {

// The frame's triangles (all of them, in input order) with their lattice pieces (CSR: pieces of
// triangle t are pieces[pieceBegin[t] .. pieceBegin[t+1])). A triangle with no piece misses the
// grid or is rejected (rejectedFlag[t]: a non-finite coordinate).
struct FrameTriangles {
    std::vector<TriRecord> records;
    std::vector<detail::SnappedTri> pieces;
    std::vector<std::uint32_t> pieceBegin{0};
    std::vector<std::uint8_t> rejectedFlag;
    std::uint64_t input = 0;
    std::uint64_t rejected = 0;  // a NaN/Inf coordinate
    std::uint64_t clipped = 0;
};

// setup: reads the caller's meshes, rejects non-finite triangles, snaps the rest onto the grid's
// lattice. Fails (naming mesh, triangle and index) on an index >= vertexCount or a bad view.
Status stageSetup(std::span<const MeshView> meshes, const bvx::FrameGrid& grid, unsigned threads, FrameTriangles& out);

// The coarse stage's (cell, triangle) entries sorted by cell key (bvxCellKey), then by triangle.
struct CoarseEntries {
    std::vector<std::uint32_t> keys;
    std::vector<std::uint32_t> tris;
    std::uint64_t outside = 0;  // accepted triangles in no cell
};

// coarse: rasterizes every triangle into coarse cells: (key, triangle) pairs in triangle order,
// then a stable radix sort by key. Fails when the entries exceed 2^32-1.
Status stageCoarse(const FrameTriangles& tris, const GridDesc& grid, unsigned threads, CoarseEntries& out);

// bricks: one brick per run of equal keys (bricks in key order): brickCell, cellTriBegin /
// cellTris, and the tree over them (topNodes, nodes). Consumes the entries.
void stageBricks(CoarseEntries& entries, Brickmap& out);

// fine: rasterizes each (cell, triangle) pair into the cell's 4x4x4 sub-cells: brickMask and
// brickSubBegin / subTriBegin / brickTris sorted by triangle.
Status stageFine(const FrameTriangles& tris, unsigned threads, Brickmap& out);

}  // namespace bvx::cpu
