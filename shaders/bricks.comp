#version 450
#extension GL_GOOGLE_include_directive : require
// Stage `bricks`: one brick per run of equal keys among the sorted coarse entries (bricks in key
// order). The run starts are counted by the scan before this pass (scan_runs reads the keys
// themselves), whose last workgroup sized the passes over bricks. One thread per entry (indirect
// over FrameInfo::entryArgs): at each run start, brick b = runScan[e]: brickCell (the linear cell
// of the key), cellTriBegin[b] = e (also for b = brickCap, the first brick that does not fit, so
// the last brick that fits knows where its entries end; the last entry, cellTriBegin[bricks], by
// the last entry's thread), and the brick's mask and sub-cell entry count cleared for the fine
// stage (only the bricks that fit).
// The workgroup size comes first: frame.glsl reads gl_WorkGroupSize.
layout(local_size_x = 64) in;
#include "frame.glsl"

void main() {
    uint e = linearThread();
    uint n = entryCount();
    if (e >= n) return;
    if (e == n - 1u && info.bricks <= pc.brickCap) cellTriBegin[info.bricks] = n;
    if (!entryStarts(e)) return;
    uint b = runScan[e];
    if (b > pc.brickCap) return;
    cellTriBegin[b] = e;
    if (b == pc.brickCap) return;
    uvec3 c = bvxKeyCell(entryKeyAt(e), info.grid.dims, treeLevels());
    uvec3 d = info.grid.dims;
    brickCell[b] = uint64_t(c.x) + uint64_t(d.x) * (uint64_t(c.y) + uint64_t(d.y) * uint64_t(c.z));  // cellIndex64
    brickMask[b] = uvec2(0u);
    brickSubs[b] = 0u;
}
