#version 450
#extension GL_GOOGLE_include_directive : require
// Stage `bricks`: one brick per run of equal keys among the sorted coarse entries (bricks in key
// order, compaction by scan). One thread per entry (indirect over FrameInfo::entryArgs):
// mode 1 `flags`: runFlags = 1 where a run starts (scanned into runScan);
// mode 2 `ids`: at each run start, brick b = runScan[e]: brickCell (the linear cell of the key),
// cellTriBegin[b] = e (the last entry, cellTriBegin[bricks], by the args pass), and the brick's mask
// and sub-cell counts cleared for the fine stage (only the bricks that fit).
// BVX_COMPACT (the variant bricks_compact, a shader of its own: the entry passes carry none of it, and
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
    uint e = linearThread();
    if (e >= entryCount()) return;
    bool start = e == 0u || entryKey[e] != entryKey[e - 1u];
    if (pc.mode == 1u) {
        runFlags[e] = start ? 1u : 0u;
        return;
    }
    uint b = runScan[e];
    if (!start || b >= pc.brickCap) return;
    uvec3 c = bvxKeyCell(entryKey[e], info.grid.dims, treeLevels());
    brickCell[b] = bvxCellIndex(c, info.grid.dims);
    cellTriBegin[b] = e;
    brickMask[b] = uvec2(0u);
    for (uint s = 0u; s < 64u; ++s) subCount[b * 64u + s] = 0u;
}
#endif
