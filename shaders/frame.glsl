// Bindings and push constants shared by the frame's stage shaders (one descriptor set).
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_explicit_arithmetic_types_float64 : require
#include "brickvox_layout.h"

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

// counters[] slots
const uint CNT_BIG_GROUPS = 0u;  // indirect dispatch args (x, y, z) of the big-triangle passes
const uint CNT_CLIPPED = 3u;
const uint CNT_OUTSIDE = 4u;
const uint CNT_CELL_ENTRIES = 5u;  // copied from cellTriBegin[cells] for the host
const uint CNT_BRICKS = 6u;
const uint CNT_SUB_ENTRIES = 7u;
const uint CNT_SUBCELLS = 8u;  // occupied sub-cells (bits newly set in brickMask)
const uint CNT_FINE_GROUPS = 9u;   // indirect args (x, y, z): one thread per (cell, triangle) entry
const uint CNT_SORT_GROUPS = 12u;  // indirect args (x, y, z): one thread per sub-cell list entry
const uint CNT_REJECTED = 15u;     // triangles with a non-finite coordinate
const uint CNT_BOUNDS = 16u;       // 6 ordered-uint keys: min xyz, max xyz (bounds.comp)

layout(scalar, binding = 0) readonly buffer InTris { InTri inTris[]; };
layout(scalar, binding = 1) buffer Snapped { SnapRec snapped[]; };
layout(scalar, binding = 2) writeonly buffer Triangles { TriRecord triangles[]; };
layout(scalar, binding = 3) buffer Counters { uint counters[]; };
layout(scalar, binding = 4) buffer BigList { uint bigList[]; };
layout(scalar, binding = 5) buffer CellCount { uint cellCount[]; };
layout(scalar, binding = 6) buffer CellTriBegin { uint cellTriBegin[]; };
layout(scalar, binding = 7) buffer CellCursor { uint cellCursor[]; };
layout(scalar, binding = 8) buffer CellTris { uint cellTris[]; };
layout(scalar, binding = 9) buffer EntryCell { uint entryCell[]; };
layout(scalar, binding = 10) buffer BrickScan { uint brickScan[]; };
layout(scalar, binding = 11) buffer CellBrick { uint cellBrick[]; };
layout(scalar, binding = 12) buffer BrickCell { uint brickCell[]; };
layout(scalar, binding = 13) buffer BrickMask { uvec2 brickMask[]; };
layout(scalar, binding = 14) buffer EntryMask { uvec2 entryMask[]; };
layout(scalar, binding = 15) buffer SubCount { uint subCount[]; };
layout(scalar, binding = 16) buffer BrickTriBegin { uint brickTriBegin[]; };
layout(scalar, binding = 17) buffer BrickTris { uint brickTris[]; };
// The fills write in atomic (arbitrary) order; sort.comp ranks each list into cellTris / brickTris.
layout(scalar, binding = 18) buffer CellTrisUnsorted { uint cellTrisUnsorted[]; };
layout(scalar, binding = 19) buffer BrickTrisUnsorted { uint brickTrisUnsorted[]; };
layout(scalar, binding = 20) buffer EntrySub { uint entrySub[]; };  // brick * 64 + sub-cell of each fine entry

layout(push_constant, scalar) uniform Frame {
    vec3 origin;
    float cellSize;
    uvec3 dims;
    float scale;     // lattice units per world unit, float(4 * BVX_LATTICE / double(cellSize))
    uint triCount;
    uint mode;       // 0: one thread per item; 1: one workgroup per big triangle (indirect)
    uint cellCap;    // capacity of cellTris / entryCell / entryMask
    uint brickCap;   // capacity of brickCell / brickMask, and brickCap * 64 sub-cells
    uint subCap;     // capacity of brickTris
    uint cells;      // dims.x * dims.y * dims.z
} pc;

// Linear invocation / workgroup index of a dispatch split over x and y (65535 groups per axis).
uint linearGroup() { return gl_WorkGroupID.x + gl_WorkGroupID.y * gl_NumWorkGroups.x; }
// Include this file after the layout(local_size_x = ...) declaration: gl_WorkGroupSize is 1 before it.
uint linearThread() { return linearGroup() * gl_WorkGroupSize.x + gl_LocalInvocationID.x; }
