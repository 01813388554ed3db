#version 450
#extension GL_GOOGLE_include_directive : require
// Stage `bricks`: one brick per occupied coarse cell, numbered in cell order (compaction by scan).
// mode 0: cellCursor[c] = occupied flag (scanned into brickScan by the host's scan passes);
// mode 1: cellBrick / brickCell from the scanned flags. Modes 2 and 3 (one thread) size indirect
// dispatches from counts the GPU just made: 2 = one thread per cell entry (after the coarse scan),
// 3 = one thread per sub-cell entry (after the fine scan).
// The workgroup size comes first: frame.glsl reads gl_WorkGroupSize.
layout(local_size_x = 64) in;
#include "frame.glsl"

void writeArgs(uint slot, uint threads) {
    uint groups = (threads + 63u) / 64u;
    uint x = min(groups, 65535u);
    counters[slot] = x;
    counters[slot + 1u] = x == 0u ? 0u : (groups + x - 1u) / x;
    counters[slot + 2u] = 1u;
}

void main() {
    uint c = linearThread();
    if (pc.mode == 2u) {
        if (c == 0u) writeArgs(CNT_FINE_GROUPS, min(cellTriBegin[pc.cells], pc.cellCap));
        return;
    }
    if (pc.mode == 3u) {
        if (c == 0u) writeArgs(CNT_SORT_GROUPS, min(counters[CNT_SUB_ENTRIES], pc.subCap));
        return;
    }
    if (c >= pc.cells) return;
    bool occupied = cellCount[c] > 0u;
    if (pc.mode == 0u) {
        cellCursor[c] = occupied ? 1u : 0u;
        return;
    }
    uint b = brickScan[c];
    cellBrick[c] = occupied && b < pc.brickCap ? b : BVX_EMPTY;
    if (occupied && b < pc.brickCap) brickCell[b] = c;
}
