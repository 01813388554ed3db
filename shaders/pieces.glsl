// The lattice pieces of triangle t, as setup stored them: in its SnapRec for a triangle inside the
// clip box, in clipPieces for a clipped one (setup_clip.comp). No clip code here: the coarse and
// fine shaders stay small (on some drivers every invocation pays for a shader's private memory).
#include "raster.glsl"
#include "snap_flags.glsl"

int loadPieces(uint t, out SnappedTri pieces[MAX_PIECES]) {
    SnapRec s = snapped[t];
    if (s.flag == SNAP_INSIDE) {
        for (int k = 0; k < 3; ++k) pieces[0].v[k] = i64vec3(s.v[3 * k], s.v[3 * k + 1], s.v[3 * k + 2]);
        return 1;
    }
    if (s.flag != SNAP_CLIPPED) return 0;
    const uint base = uint(s.v[0]) * uint(MAX_PIECES);
    const int count = s.v[1];
    for (int k = 0; k < count; ++k) {
        const ClipPiece c = clipPieces[base + uint(k)];
        for (int j = 0; j < 3; ++j) pieces[k].v[j] = i64vec3(c.v[3 * j], c.v[3 * j + 1], c.v[3 * j + 2]);
    }
    return count;
}

// The one cell (edge C lattice units) a piece can touch, when its bounding box grown by the margin
// reaches a single cell: the piece then lies inside that cell's grown box, so the rasterizer would
// emit exactly it (if it is in range). Skips the raster setup for the many small triangles.
bool singleCandidate(SnappedTri t, int64_t C, out i64vec3 c) {
    const int64_t m = int64_t(BVX_MARGIN);
    for (int i = 0; i < 3; ++i) {
        int64_t tmin = min(t.v[0][i], min(t.v[1][i], t.v[2][i]));
        int64_t tmax = max(t.v[0][i], max(t.v[1][i], t.v[2][i]));
        int64_t lo = ceilDiv(tmin - m - C, C), hi = floorDiv(tmax + m, C);
        if (lo != hi) return false;
        c[i] = lo;
    }
    return true;
}
bool inRange(i64vec3 c, i64vec3 lo, i64vec3 hi) { return all(greaterThanEqual(c, lo)) && all(lessThanEqual(c, hi)); }

// Coarse cell coordinate of cell key k (bvxCellKey).
i64vec3 keyCell(uint64_t k) { return i64vec3(bvxKeyCell(k, info.grid.dims, treeLevels())); }
