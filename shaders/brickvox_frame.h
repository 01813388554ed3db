// brickvox_frame.h — what the Vulkan build's C++ and its stage shaders share: the descriptor
// bindings of the frame set, the FrameInfo buffer (the frame's grid, counts, status and indirect
// dispatch arguments, written on the GPU) and the push constants. Declared once, like the
// brickmap layout (brickvox_layout.h), so the host and the shaders cannot disagree.
// C++: #include "brickvox_frame.h" (namespace bvx::layout). GLSL: after brickvox_layout.h.
#ifndef BRICKVOX_FRAME_H
#define BRICKVOX_FRAME_H

#include "brickvox_layout.h"

#ifdef __cplusplus
namespace bvx::layout {
#define BVX_CONST inline constexpr
#else
#define BVX_CONST const
#endif

// Bindings of the frame descriptor set (one per ring slot).
BVX_CONST uint BVX_B_IN_TRIS = 0u;          // InTri per input triangle (the builder's upload, or the caller's buffer)
BVX_CONST uint BVX_B_SNAPPED = 1u;          // SnapRec per triangle
BVX_CONST uint BVX_B_TRIANGLES = 2u;        // TriRecord per triangle (result)
BVX_CONST uint BVX_B_INFO = 3u;             // FrameInfo
BVX_CONST uint BVX_B_BIG_LIST = 4u;         // big triangles from the front, many-cell triangles from the back
BVX_CONST uint BVX_B_SPARE5 = 5u;           // unused (16 bytes): free for a later pass
BVX_CONST uint BVX_B_CELL_TRI_BEGIN = 6u;   // CSR offsets of the bricks' coarse lists, bricks + 1 (result)
BVX_CONST uint BVX_B_TRI_ENTRIES = 7u;      // coarse entries per triangle
BVX_CONST uint BVX_B_CELL_TRIS = 8u;        // sorted coarse lists (result)
BVX_CONST uint BVX_B_ENTRY_KEY = 9u;        // cell key (bvxCellKey) of each sorted coarse entry (FrameInfo::keyWords uints each)
BVX_CONST uint BVX_B_RUN_SCAN = 10u;        // exclusive scan of the sorted entries' run starts (brick ids)
BVX_CONST uint BVX_B_TREE = 11u;            // topNodes (BVX_TOP_MAX TreeNodes), then the lower levels' (result)
BVX_CONST uint BVX_B_BRICK_CELL = 12u;      // result
BVX_CONST uint BVX_B_BRICK_MASK = 13u;      // result
BVX_CONST uint BVX_B_ENTRY_MASK = 14u;      // sub-cell mask of each coarse entry
BVX_CONST uint BVX_B_BRICK_SUBS = 15u;      // sub-cell list entries per brick (the popcounts of its entries' masks)
BVX_CONST uint BVX_B_BRICK_ENTRY_BEGIN = 16u; // exclusive scan of brickSubs: each brick's first sub-cell list entry, bricks + 1
BVX_CONST uint BVX_B_BRICK_TRIS = 17u;      // sorted sub-cell lists (result)
BVX_CONST uint BVX_B_PAIR_KEYS = 18u;       // coarse (cell, triangle) pairs in triangle order, before the sort (keyWords uints per key)
BVX_CONST uint BVX_B_PAIR_VALUES = 19u;
BVX_CONST uint BVX_B_TRI_ENTRY_BEGIN = 20u; // exclusive scan of triEntries
BVX_CONST uint BVX_B_TREE_FLAGS = 21u;      // node-start flags of every tree level below the top, level-major (tree.comp)
BVX_CONST uint BVX_B_TREE_SCAN = 22u;       // exclusive scan of treeFlags (node ids)
BVX_CONST uint BVX_B_SPARE23 = 23u;         // unused (16 bytes), as are the next two
BVX_CONST uint BVX_B_SPARE24 = 24u;
BVX_CONST uint BVX_B_SPARE25 = 25u;
BVX_CONST uint BVX_B_SPARE26 = 26u;         // unused (16 bytes)
BVX_CONST uint BVX_B_TRI_CELLS = 27u;       // BVX_TRI_CELL_CACHE cells per triangle, kept by the coarse count
BVX_CONST uint BVX_B_CLIP_LIST = 28u;       // triangles reaching past the clip box (setup -> setup_clip)
BVX_CONST uint BVX_B_CLIP_PIECES = 29u;     // MAX_PIECES pieces (9 int32) per clipped triangle
BVX_CONST uint BVX_B_BRICK_SUB_BEGIN = 30u; // first occupied sub-cell of each brick: scan of the masks' popcounts, bricks + 1 (result)
BVX_CONST uint BVX_B_SUB_TRI_BEGIN = 31u;   // CSR offsets over the occupied sub-cells, occupiedSubCells + 1 (result)
// 32 storage buffers: lavapipe's maxPerStageDescriptorStorageBuffers. A further buffer must share a binding.
BVX_CONST uint BVX_FRAME_BINDINGS = 32u;
// The FrameInfo buffer (BVX_B_INFO) holds, after FrameInfo, the automatic grid's edge histograms
// (bvx::EdgeHistogram): BVX_EDGE_BINS uints of the shortest, then BVX_EDGE_BINS of the longest
// squared edges, one bin per biased float exponent; zeroed every frame, counted by the bounds
// pass, read by the grid pass. (Not a binding of their own: lavapipe allows 32 storage buffers
// per stage.)
BVX_CONST uint BVX_EDGE_BINS = 256u;
// The scans' partials buffer starts with BVX_DONE_WORDS counters, zeroed every frame, each counting
// the finished workgroups of one scan's reduce pass, whose last workgroup finishes the scan: a step
// that needs no barrier and no workgroup waiting on another (kept out of FrameInfo, so that scans
// that share a step write nothing another one reads).
BVX_CONST uint BVX_DONE_WORDS = 64u;
BVX_CONST uint BVX_MAX_PIECES = 7u;         // pieces of a clipped triangle (snap_flags.glsl MAX_PIECES)

// The coarse count keeps each triangle's first cells for the fill (BVX_TRI_CELL_CACHE words: as many
// keys of one word, or half as many of two, high word first); a first word of BVX_TRI_CELLS_BIG
// marks a workgroup-rasterized triangle, BVX_TRI_CELLS_MANY one with more cells. (A key of one word
// is below 2^32 - 64, as the key space of a grid whose keys need 32 bits ends at a multiple of
// 2^18 below 2^32, so no key is a marker; the high word of a wide key is below 2^16.)
BVX_CONST uint BVX_TRI_CELL_CACHE = 4u;
BVX_CONST uint BVX_TRI_CELLS_BIG = 0xFFFFFFFEu;
BVX_CONST uint BVX_TRI_CELLS_MANY = 0xFFFFFFFFu;

// FrameInfo::status bits. A frame is complete when status == 0. An incomplete frame is safe to
// read (nothing was written out of bounds) but its lists or bricks are partial.
BVX_CONST uint BVX_STATUS_CELLS = 1u;         // the grid's cell keys need more bits (bvxKeySpace) than the sort is recorded for (grid replaced by 1x1x1)
BVX_CONST uint BVX_STATUS_CELL_ENTRIES = 2u;  // coarse list entries exceed their capacity
BVX_CONST uint BVX_STATUS_BRICKS = 4u;        // occupied cells exceed the brick capacity
BVX_CONST uint BVX_STATUS_SUB_ENTRIES = 8u;   // sub-cell list entries exceed their capacity (or the occupied sub-cells,
                                              // never more than the entries, exceed subTriBegin's: min(brickCap * 64, subCap))
BVX_CONST uint BVX_STATUS_GRID = 16u;         // the fitted / anchored grid is invalid (e.g. too many sub-cells per axis),
                                              // or no automatic cell size up to 2^62 fits the memory budget
BVX_CONST uint BVX_STATUS_CLIPPED = 32u;      // triangles to clip exceed the clip capacity
BVX_CONST uint BVX_STATUS_NODES = 64u;        // tree nodes exceed their capacity
BVX_CONST uint BVX_STATUS_EXTENT = 128u;      // a triangle piece spans more than BVX_MAX_PIECE_EXTENT lattice units
                                              // (not rasterized: an error of the frame, as on the CPU)
// Largest extent of a triangle piece along an axis, in lattice units (4096 sub-cells): the raster's
// plane test, a triple product of coordinates relative to the piece's corner cell, then fits int64.
BVX_CONST int BVX_MAX_PIECE_EXTENT = 1048576;

// Bits the coarse sort orders for a key space of `keys` (bvxKeySpace): 33 and more mean keys of two
// words; one-word keys (up to 32 bits) need a key space of at most 2^32 - 64, so that no key is a
// BVX_TRI_CELLS_* marker. bvxKeyCapacity(bits) is the largest key space sorted with `bits`.
#if defined(__cplusplus) || defined(BVX_KEYS64)
#ifdef __cplusplus
inline
#endif
uint bvxKeyBits(uint64_t keys) {
    uint bits = 1u;
    while (bits < 63u && (uint64_t(1u) << bits) < keys) ++bits;
    return keys > uint64_t(0xFFFFFFC0u) && bits < 33u ? 33u : bits;
}
#ifdef __cplusplus
inline
#endif
uint64_t bvxKeyCapacity(uint bits) {
    return bits == 32u ? uint64_t(0xFFFFFFC0u) : (uint64_t(1u) << (bits < 63u ? bits : 63u));
}
#endif

// Indirect dispatch arguments (VkDispatchIndirectCommand: x, y, z).
struct DispatchArgs {
    uint x;
    uint y;
    uint z;
};

// Grid modes of the frame (FramePush::gridMode).
BVX_CONST uint BVX_GRID_FIXED = 0u;     // FrameInfo::grid written by the host
BVX_CONST uint BVX_GRID_FITTED = 1u;    // fitted to the frame's bounds (resolution sub-cells on the longest axis)
BVX_CONST uint BVX_GRID_ANCHORED = 2u;  // fixed cell size, origin on anchor + k * cellSize
BVX_CONST uint BVX_GRID_AUTO = 3u;      // automatic (bvx::autoGrid): cell size from the edge histogram and the
                                        // memory budget (FramePush::budgetLo/Hi), anchored at the origin

// The frame's description on the device, written by the GPU (the grid pass, counts, scans).
// An engine's shaders may read it (binding it as a storage buffer) and take the indirect
// arguments for work over cells, entries or bricks from it.
struct FrameInfo {
    GridDesc grid;           // 0: this frame's grid
    float scale;             // 32: lattice units per world unit = 4 * BVX_LATTICE / cellSize, correctly rounded
    uint cells;              // 36: dims.x * dims.y * dims.z, at most 2^32 - 1 (a world grid has more)
    uint status;             // 40: BVX_STATUS_* bits
    uint triangles;          // 44: input triangles
    vec3 anchor;             // 48: snap anchor (the grid origin, or the anchored grid's anchor)
    uint frameIndex;         // 60: the builder's frame counter when it was recorded
    ivec3 anchorCells;       // 64: origin = anchor + anchorCells * cellSize (anchored grids; else 0)
    uint keyBits;            // 76: bits of the cell keys the grid asked for (bvxKeySpace; > FramePush::keyBits: BVX_STATUS_CELLS)
    uint cellEntries;        // 80: coarse list entries (the total, also when over capacity)
    uint bricks;             // 84: occupied cells = bricks
    uint subCellEntries;     // 88: sub-cell list entries
    uint occupiedSubCells;   // 92: set sub-cell mask bits of the bricks that fit (= brickSubBegin[bricks])
    uint rejected;           // 96: triangles with a non-finite coordinate
    uint clipped;            // 100: triangles clipped to the grid
    uint outside;            // 104: triangles wholly outside the grid
    uint bigTriangles;       // 108: triangles rasterized by a workgroup each
    uint boundsKeys[6];      // 112: order-preserving keys of the finite bounds: min xyz, max xyz
    uint subEntriesValid;    // 136: 1 when subCellEntries counted every entry (cells and bricks fitted)
    uint manyTriangles;      // 140: triangles with more cells than the count keeps (filled by rasterizing again)
    DispatchArgs bigArgs;    // 144: one workgroup per big triangle
    DispatchArgs treeScanArgs;   // 156: 1024 per group over treeFlags (at least one group)
    DispatchArgs brickScanArgs;  // 168: 1024 elements per group over bricks
    DispatchArgs entryArgs;      // 180: 64 threads per group over coarse entries
    DispatchArgs entryScanArgs;  // 192: 1024 per group over coarse entries
    DispatchArgs brickGroupArgs; // 204: one workgroup per brick (at least one)
    DispatchArgs brickArgs;      // 216: 64 threads per group over bricks
    DispatchArgs manyArgs;       // 228: 64 threads per group over manyTriangles
    uint clipCount;              // 240: triangles reaching past the clip box (to clip)
    DispatchArgs clipArgs;       // 244: 64 threads per group over clipCount
    // Automatic grids (BVX_GRID_AUTO; other modes: -1 and 0): why the grid pass chose its cell
    // size (bvx::AutoGrid): grid.cellSize = 2 * medianEdge * 2^autoDoublings.
    int autoMedianBin;           // 256: the median bin of the shortest edges (-1: no finite triangle)
    uint autoDoublings;          // 260: doublings of the coarse cell size from 2 * medianEdge
    uint autoEstimateLo;         // 264: uint64(estimateGridBytes) of the chosen grid, low and high words
    uint autoEstimateHi;         // 268
    uint nodes;                  // 272: tree nodes (the total of the tree's flag scan)
    uint treeFlags;              // 276: bricks * (tree levels - 1): the node-start flags of every level below the top
    uint keyWords;               // 280: uints per cell key in entryKey, pairKeys (1; 2 where FramePush::keyBits > 32)
};

// Push constants of the frame's stage shaders.
struct FramePush {
    uint triCount;   // input triangles
    uint mode;       // pass-specific
    uint cellCap;    // capacity of the coarse entry buffers
    uint brickCap;   // capacity of the brick buffers (brickCap * 64 sub-cells)
    uint subCap;     // capacity of the sub-cell entry buffers
    uint keyBits;    // bits of the cell keys the coarse sort is recorded for (> 32: keys of two words)
    uint gridMode;   // BVX_GRID_*
    uint resolution; // fitted: sub-cells along the longest axis; anchored: unused
    uint clipCap;    // clipped triangles clipPieces holds
    uint budgetLo;   // automatic: the memory budget in bytes, low and high words; else 0
    uint budgetHi;
    uint nodeCap;    // capacity of the tree's nodes
};

// Push constants of scan.comp: exclusive scan of up to n uints (a count produced on the GPU, at
// FrameInfo word countSlot times countScale, when countSlot != ~0u); totalSlot: FrameInfo word
// that receives the total (~0u: none); partialsBase: its chunk totals' first word in the partials
// buffer; doneSlot: the partials buffer word that counts its finished reduce workgroups (one of the
// BVX_DONE_WORDS done words, zero at the start of the frame, one per scan of the frame).
struct ScanPush {
    uint n;
    uint mode;
    uint countSlot;
    uint countScale;
    uint totalSlot;
    uint partialsBase;
    uint doneSlot;
    uint cap;  // scan_entries: cellCap; scan_runs: brickCap (their bookkeeping, frame_args.glsl); else 0
};

// One VulkanMeshView for gather.comp (into InTri records): the views that share their vertex and
// index buffers are one dispatch over a table of these, each thread finding its view by `first`.
struct GatherJob {
    uint vertexWord, strideWords, vertexCount, indexWord;
    uint indexType;  // 0 none, 1 uint16, 2 uint32
    uint triCount, firstTri, meshId, instanceId;
    uint first;      // its first thread: the triangles of the dispatch's views before it
    uint pad0, pad1;
};
// Push constants of gather.comp: its views are jobs[jobBase .. jobBase + jobCount), `threads` triangles.
struct GatherPush {
    uint jobBase, jobCount, threads;
};

#ifdef __cplusplus
static_assert(sizeof(DispatchArgs) == 12);
static_assert(sizeof(ScanPush) == 32 && sizeof(GatherJob) == 48 && sizeof(GatherPush) == 12);
static_assert(offsetof(FrameInfo, scale) == 32 && offsetof(FrameInfo, anchor) == 48 && offsetof(FrameInfo, anchorCells) == 64);
static_assert(offsetof(FrameInfo, cellEntries) == 80 && offsetof(FrameInfo, boundsKeys) == 112 && offsetof(FrameInfo, bigArgs) == 144);
static_assert(offsetof(FrameInfo, brickArgs) == 216 && offsetof(FrameInfo, clipArgs) == 244);
static_assert(offsetof(FrameInfo, autoMedianBin) == 256 && offsetof(FrameInfo, autoEstimateHi) == 268 && sizeof(FrameInfo) == 284);
static_assert(sizeof(FramePush) == 48);
// Word index of a FrameInfo field, for passes that address FrameInfo as uint[] (the scan).
#define BVX_INFO_SLOT(field) std::uint32_t(offsetof(::bvx::layout::FrameInfo, field) / 4)
}  // namespace bvx::layout
#endif
#undef BVX_CONST
#endif
