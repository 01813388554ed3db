#version 450
#extension GL_GOOGLE_include_directive : require
// Stage `bricks`: one brick per occupied coarse cell, numbered in cell order (compaction by scan).
// One thread per cell of this frame (indirect over FrameInfo::cellArgs).
// mode 0 `clear`: cellCount = 0 (before the coarse count; only this frame's cells);
// mode 1 `flags`: cellFlags = occupied (scanned into brickScan);
// mode 2 `ids`: cellBrick / brickCell from the scanned flags, and the brick's mask and sub-cell
// counts cleared for the fine stage (only the bricks of this frame);
// BVX_COMPACT (the variant bricks_compact, a shader of its own: the cell passes carry none of it, and
// it touches only its own buffers, so it runs beside the fine fill): one thread per brick,
// indirect over FrameInfo::brickArgs, after the fine count and the sub-cell and mask scans:
// subTriBegin[brickSubBegin[b] + rank] = brickTriBegin[b * 64 + s] (the per-sub-cell scan) for
// each occupied sub-cell s of brick b, rank = the set mask bits below s, so the occupied
// sub-cells' list offsets are numbered in (brick, sub-cell) order. Entries at or past
// subCellCap() are dropped (the args pass marks such a frame).
// The workgroup size comes first: frame.glsl reads gl_WorkGroupSize.
layout(local_size_x = 64) in;
#include "frame.glsl"

#ifdef BVX_COMPACT
void main() {
    uint b = linearThread();
    if (b >= brickCount()) return;
    uvec2 mask = brickMask[b];
    uint i = brickSubBegin[b];
    const uint cap = subCellCap();
    for (uint w = 0u; w < 2u; ++w) {
        uint bits = w == 0u ? mask.x : mask.y;
        while (bits != 0u) {
            uint s = uint(findLSB(bits)) + 32u * w;
            bits &= bits - 1u;
            if (i < cap) subTriBegin[i] = brickTriBegin[b * 64u + s];
            ++i;
        }
    }
}
#else
void main() {
    uint c = linearThread();
    if (c >= info.cells) return;
    if (pc.mode == 0u) {
        cellCount[c] = 0u;
        return;
    }
    bool occupied = cellCount[c] > 0u;
    if (pc.mode == 1u) {
        cellFlags[c] = occupied ? 1u : 0u;
        return;
    }
    uint b = brickScan[c];
    bool fits = occupied && b < pc.brickCap;
    cellBrick[c] = fits ? b : BVX_EMPTY;
    if (!fits) return;
    brickCell[b] = c;
    brickMask[b] = uvec2(0u);
    for (uint s = 0u; s < 64u; ++s) subCount[b * 64u + s] = 0u;
}
#endif
