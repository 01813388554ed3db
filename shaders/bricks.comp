#version 450
#extension GL_GOOGLE_include_directive : require
// Stage `bricks`: one brick per occupied coarse cell, numbered in cell order (compaction by scan).
// One thread per cell of this frame (indirect over FrameInfo::cellArgs).
// mode 0 `clear`: cellCount = 0 (before the coarse count; only this frame's cells);
// mode 1 `flags`: cellFlags = occupied (scanned into brickScan);
// mode 2 `ids`: cellBrick / brickCell from the scanned flags, and the brick's mask and sub-cell
// counts cleared for the fine stage (only the bricks of this frame).
// The workgroup size comes first: frame.glsl reads gl_WorkGroupSize.
layout(local_size_x = 64) in;
#include "frame.glsl"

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
