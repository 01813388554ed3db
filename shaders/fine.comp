#version 450
#extension GL_GOOGLE_include_directive : require
// Stage `fine`: each sorted (cell, triangle) entry rasterized into its cell's 4x4x4 sub-cells, then
// each brick's sub-cell lists written from its coarse list, which is already sorted by triangle:
// no sort of (sub-cell, triangle) pairs (the leaf level comes from the one coarse sort, as in
// Kalojanov et al.'s two-level grids).
// BVX_FILL=0 `count`, one thread per entry: entryMask, brickMask (atomic OR), the brick's sub-cell
//   entries (brickSubs[b], atomic add of the mask's popcount); it writes nothing in FrameInfo, so it
//   shares its step with the tree's flags. (occupiedSubCells: the total of the masks' scan.)
// BVX_FILL=1 `fill`, one workgroup per brick (FrameInfo::brickGroupArgs), thread s = sub-cell s:
//   the scans gave the brick's first list entry (brickEntryBegin) and first occupied sub-cell
//   (brickSubBegin); sub-cell s's list starts after the entries of the brick's sub-cells below s,
//   the sum over the brick's entries of popcount(mask & bits below s), which each thread counts
//   itself (no shared memory, no barrier), then copies the triangles of the entries with bit s.
//   It writes nothing in FrameInfo, so it shares its step with the tree's nodes (args 4 checks the
//   totals after both and writes subTriBegin's last entry).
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

#if BVX_FILL
uint popBelow(uvec2 m, uvec2 below) { return bitCount(m.x & below.x) + bitCount(m.y & below.y); }

void main() {
    uint b = linearGroup(), s = gl_LocalInvocationID.x;
    if (b >= brickCount()) return;
    uvec2 mask = brickMask[b];
    uvec2 bit = s < 32u ? uvec2(1u << s, 0u) : uvec2(0u, 1u << (s - 32u));
    if ((mask & bit) == uvec2(0u)) return;
    uvec2 below = s < 32u ? uvec2(bit.x - 1u, 0u) : uvec2(0xFFFFFFFFu, bit.y - 1u);
    uint first = cellTriBegin[b], last = cellTriBegin[b + 1u];  // (written for b + 1 = brickCap too)
    uint slot = brickEntryBegin[b];
    for (uint e = first; e < last; ++e) slot += popBelow(entryMask[e], below);
    uint sub = brickSubBegin[b] + popBelow(mask, below);
    if (sub < subCellCap()) subTriBegin[sub] = slot;
    for (uint e = first; e < last; ++e) {
        if ((entryMask[e] & bit) == uvec2(0u)) continue;
        if (slot < pc.subCap) brickTris[slot] = cellTris[e];
        ++slot;
    }
}
#else
void main() {
    uint e = linearThread();
    if (e >= entryCount()) return;
    uint b = entryBrick(e);
    if (b >= pc.brickCap) return;  // the brick did not fit: the frame is incomplete, this entry adds nothing
    SnappedTri pieces[MAX_PIECES];
    int n = loadPieces(cellTris[e], pieces);
    gBase = keyCell(entryKeyAt(e)) * 4;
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
    if (mask.x != 0u) atomicOr(brickMask[b].x, mask.x);
    if (mask.y != 0u) atomicOr(brickMask[b].y, mask.y);
    uint subs = bitCount(mask.x) + bitCount(mask.y);
    if (subs != 0u) atomicAdd(brickSubs[b], subs);
}
#endif
