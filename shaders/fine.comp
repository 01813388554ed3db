#version 450
#extension GL_GOOGLE_include_directive : require
// Stage `fine`: each sorted (cell, triangle) entry rasterized into the cell's 4x4x4 sub-cells.
// BVX_FILL=0: entryMask, brickMask (atomic OR), per-sub-cell counts and per-entry sub-cell counts;
// BVX_FILL=1: writes each entry's (sub-cell, triangle) pairs at entrySubBegin[e], in entry order
// (cell, then triangle), so a stable sort by sub-cell gives lists sorted by triangle.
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
    if (e >= entryCount()) return;
    uint b = entryBrick(e);
#if BVX_FILL
    if (b >= pc.brickCap) return;
    uvec2 mask = entryMask[e];
    uint slot = entrySubBegin[e], tri = cellTris[e];
    for (uint s = 0u; s < 64u; ++s) {
        bool set = s < 32u ? ((mask.x >> s) & 1u) != 0u : ((mask.y >> (s - 32u)) & 1u) != 0u;
        if (!set) continue;
        if (slot < pc.subCap) {
            fineKeys[slot] = b * 64u + s;
            fineValues[slot] = tri;
        }
        ++slot;
    }
#else
    if (b >= pc.brickCap) {  // the brick did not fit: the frame is incomplete, this entry adds nothing
        entrySubs[e] = 0u;
        return;
    }
    SnappedTri pieces[MAX_PIECES];
    int n = loadPieces(cellTris[e], pieces);
    gBase = keyCell(entryKey[e]) * 4;
    gMask = uvec2(0u);
    for (int k = 0; k < n; ++k) {
        i64vec3 c;
        if (singleCandidate(pieces[k], int64_t(BVX_LATTICE), c)) {
            if (inRange(c, gBase, gBase + 3)) emitCell(c);
        } else {
            rasterize(pieces[k], int64_t(BVX_LATTICE), gBase, gBase + 3);
        }
    }
    uvec2 mask = gMask;
    entryMask[e] = mask;
    entrySubs[e] = bitCount(mask.x) + bitCount(mask.y);
    uint fresh = 0u;
    if (mask.x != 0u) fresh += bitCount(mask.x & ~atomicOr(brickMask[b].x, mask.x));
    if (mask.y != 0u) fresh += bitCount(mask.y & ~atomicOr(brickMask[b].y, mask.y));
    if (fresh != 0u) atomicAdd(info.occupiedSubCells, fresh);
    for (uint s = 0u; s < 64u; ++s) {
        bool set = s < 32u ? ((mask.x >> s) & 1u) != 0u : ((mask.y >> (s - 32u)) & 1u) != 0u;
        if (set) atomicAdd(subCount[b * 64u + s], 1u);
    }
#endif
}
