#version 450
#extension GL_GOOGLE_include_directive : require
// Stage `fine`: each (cell, triangle) entry rasterized into the cell's 4x4x4 sub-cells.
// BVX_FILL=0: entryMask, brickMask (atomic OR) and per-sub-cell counts; BVX_FILL=1: fills
// brickTris from the stored entry masks, counting subCount back down to zero for the slots.
// The workgroup size comes first: frame.glsl reads gl_WorkGroupSize.
layout(local_size_x = 64) in;
#include "frame.glsl"
#include "pieces.glsl"

uvec2 gMask;
i64vec3 gBase;

void emitCell(i64vec3 c) {
    uint s = bvxSubIndex(uvec3(c - gBase));
    if (s < 32u) gMask.x |= 1u << s;
    else gMask.y |= 1u << (s - 32u);
}

void main() {
    uint e = linearThread();
    uint entries = min(cellTriBegin[pc.cells], pc.cellCap);
    if (e >= entries) return;
    uint cell = entryCell[e];
    uint b = cellBrick[cell];
    if (b >= pc.brickCap) return;
#if BVX_FILL
    uvec2 mask = entryMask[e];
#else
    SnappedTri pieces[MAX_PIECES];
    int n = loadPieces(cellTris[e], pieces);
    gBase = cellCoord(cell) * 4;
    gMask = uvec2(0u);
    for (int k = 0; k < n; ++k) rasterize(pieces[k], int64_t(BVX_LATTICE), gBase, gBase + 3);
    uvec2 mask = gMask;
    entryMask[e] = mask;
    uint fresh = 0u;
    if (mask.x != 0u) fresh += bitCount(mask.x & ~atomicOr(brickMask[b].x, mask.x));
    if (mask.y != 0u) fresh += bitCount(mask.y & ~atomicOr(brickMask[b].y, mask.y));
    if (fresh != 0u) atomicAdd(counters[CNT_SUBCELLS], fresh);
#endif
    for (uint s = 0u; s < 64u; ++s) {
        bool set = s < 32u ? ((mask.x >> s) & 1u) != 0u : ((mask.y >> (s - 32u)) & 1u) != 0u;
        if (!set) continue;
#if BVX_FILL
        uint left = atomicAdd(subCount[b * 64u + s], 0xFFFFFFFFu);  // returns the count before -1
        uint slot = brickTriBegin[b * 64u + s] + left - 1u;
        if (slot < pc.subCap) {
            brickTrisUnsorted[slot] = cellTris[e];
            entrySub[slot] = b * 64u + s;
        }
#else
        atomicAdd(subCount[b * 64u + s], 1u);
#endif
    }
}
