// Bindings and push constants shared by the frame's stage shaders (one descriptor set per ring
// slot). The binding numbers, FrameInfo and FramePush are declared once in brickvox_frame.h.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#define BVX_KEYS64 1
#include "brickvox_layout.h"
#include "brickvox_frame.h"

// The frame's input triangle: three float vertices + ids (48 bytes, like TriRecord).
struct InTri {
    vec3 p0;
    uint meshId;
    vec3 p1;
    uint primId;
    vec3 p2;
    uint instanceId;
};
// Lattice vertices of a triangle that lies in the clip box; flag = SNAP_* of snap.glsl.
struct SnapRec {
    int v[9];
    uint flag;
    uint pad0, pad1;
};

// The lattice vertices of one piece of a clipped triangle (within the clip box: int32 suffices).
struct ClipPiece {
    int v[9];
};

layout(scalar, binding = BVX_B_IN_TRIS) readonly buffer InTris { InTri inTris[]; };
layout(scalar, binding = BVX_B_SNAPPED) buffer Snapped { SnapRec snapped[]; };
layout(scalar, binding = BVX_B_TRIANGLES) writeonly buffer Triangles { TriRecord triangles[]; };
layout(scalar, binding = BVX_B_INFO) buffer Info {
    FrameInfo info;
    uint edgeShortest[BVX_EDGE_BINS];  // the automatic grid's edge histograms (brickvox_frame.h)
    uint edgeLongest[BVX_EDGE_BINS];
};
layout(scalar, binding = BVX_B_BIG_LIST) buffer BigList { uint bigList[]; };
layout(scalar, binding = BVX_B_CELL_TRI_BEGIN) buffer CellTriBegin { uint cellTriBegin[]; };
layout(scalar, binding = BVX_B_TRI_ENTRIES) buffer TriEntries { uint triEntries[]; };
layout(scalar, binding = BVX_B_CELL_TRIS) buffer CellTris { uint cellTris[]; };
layout(scalar, binding = BVX_B_ENTRY_KEY) buffer EntryKey { uint entryKey[]; };
layout(scalar, binding = BVX_B_RUN_SCAN) buffer RunScan { uint runScan[]; };
layout(scalar, binding = BVX_B_TREE) buffer Tree {
    TreeNode topNodes[BVX_TOP_MAX];
    TreeNode nodes[];
};
layout(scalar, binding = BVX_B_BRICK_CELL) buffer BrickCell { uint64_t brickCell[]; };
layout(scalar, binding = BVX_B_BRICK_MASK) buffer BrickMask { uvec2 brickMask[]; };
layout(scalar, binding = BVX_B_ENTRY_MASK) buffer EntryMask { uvec2 entryMask[]; };
layout(scalar, binding = BVX_B_BRICK_SUBS) buffer BrickSubs { uint brickSubs[]; };
layout(scalar, binding = BVX_B_BRICK_ENTRY_BEGIN) buffer BrickEntryBegin { uint brickEntryBegin[]; };
layout(scalar, binding = BVX_B_BRICK_TRIS) buffer BrickTris { uint brickTris[]; };
layout(scalar, binding = BVX_B_PAIR_KEYS) buffer PairKeys { uint pairKeys[]; };
layout(scalar, binding = BVX_B_PAIR_VALUES) buffer PairValues { uint pairValues[]; };
layout(scalar, binding = BVX_B_TRI_ENTRY_BEGIN) buffer TriEntryBegin { uint triEntryBegin[]; };
layout(scalar, binding = BVX_B_TREE_FLAGS) buffer TreeFlags { uint treeFlags[]; };
layout(scalar, binding = BVX_B_TREE_SCAN) buffer TreeScan { uint treeScan[]; };
layout(scalar, binding = BVX_B_TRI_CELLS) buffer TriCells { uint triCells[]; };
layout(scalar, binding = BVX_B_CLIP_LIST) buffer ClipList { uint clipList[]; };
layout(scalar, binding = BVX_B_CLIP_PIECES) buffer ClipPieces { ClipPiece clipPieces[]; };
layout(scalar, binding = BVX_B_BRICK_SUB_BEGIN) buffer BrickSubBegin { uint brickSubBegin[]; };
layout(scalar, binding = BVX_B_SUB_TRI_BEGIN) buffer SubTriBegin { uint subTriBegin[]; };

layout(push_constant, scalar) uniform Push { FramePush pc; };

// Linear invocation / workgroup index of a dispatch split over x and y (65535 groups per axis).
uint linearGroup() { return gl_WorkGroupID.x + gl_WorkGroupID.y * gl_NumWorkGroups.x; }
// Include this file after the layout(local_size_x = ...) declaration: gl_WorkGroupSize is 1 before it.
uint linearThread() { return linearGroup() * gl_WorkGroupSize.x + gl_LocalInvocationID.x; }

// Grows an indirect dispatch (set to 0, 1, 1 by the host each frame) to cover `groups` workgroups,
// split over x and y past 65535, by atomics from the invocations that append work: the pass that
// lists the work sizes the pass that does it, with no bookkeeping pass and no barrier between.
// The consumer skips the surplus groups of the split.
#define BVX_GROW_DISPATCH(args, groups) \
    {                                   \
        uint g_ = (groups);             \
        atomicMax(args.x, min(g_, 65535u)); \
        atomicMax(args.y, (g_ + 65534u) / 65535u); \
    }

// Coarse entries of this frame that fit their buffers.
uint entryCount() { return min(info.cellEntries, pc.cellCap); }
// Bricks of this frame that fit their buffers.
uint brickCount() { return min(info.bricks, pc.brickCap); }
// Occupied sub-cells subTriBegin holds (its last entry, the total, at this index at most): one
// sub-cell has at least one entry, a brick at most 64 sub-cells.
uint subCellCap() { return min(pc.brickCap * BVX_BRICK_CELLS, pc.subCap); }
// Levels of this frame's tree (brickvox_layout.h).
uint treeLevels() { return bvxTreeLevels(info.grid.dims); }
// Cell keys are info.keyWords uints each (two: low word first) in entryKey and pairKeys.
uint64_t entryKeyAt(uint e) {
    return info.keyWords == 2u ? packUint2x32(uvec2(entryKey[2u * e], entryKey[2u * e + 1u])) : uint64_t(entryKey[e]);
}
void storePairKey(uint slot, uint64_t key) {
    if (info.keyWords == 2u) {
        uvec2 w = unpackUint2x32(key);
        pairKeys[2u * slot] = w.x;
        pairKeys[2u * slot + 1u] = w.y;
    } else {
        pairKeys[slot] = uint(key);
    }
}
// Whether sorted coarse entry e starts a run of equal keys (a brick), and its brick: the scan of
// the run starts (scan_runs) before it, plus its own start, minus one.
bool entryStarts(uint e) { return e == 0u || entryKeyAt(e) != entryKeyAt(e - 1u); }
uint entryBrick(uint e) { return runScan[e] + (entryStarts(e) ? 1u : 0u) - 1u; }
