// The lattice pieces of triangle t: the stored snap for a triangle inside the clip box, else the
// clip recomputed from the float input (rare: triangles reaching past the grid).
#include "raster.glsl"
#include "snap.glsl"

int loadPieces(uint t, out SnappedTri pieces[MAX_PIECES]) {
    SnapRec s = snapped[t];
    if (s.flag == SNAP_INSIDE) {
        for (int k = 0; k < 3; ++k) pieces[0].v[k] = i64vec3(s.v[3 * k], s.v[3 * k + 1], s.v[3 * k + 2]);
        return 1;
    }
    if (s.flag == SNAP_OUTSIDE || s.flag == SNAP_REJECTED) return 0;
    InTri it = inTris[t];
    vec3 p[3] = vec3[3](it.p0, it.p1, it.p2);
    int count;
    snapTriangle(snapParams(pc.origin, pc.cellSize, pc.dims, pc.scale), p, pieces, count);
    return count;
}

// Coarse cell coordinate of linear cell index c.
i64vec3 cellCoord(uint c) {
    return i64vec3(c % pc.dims.x, (c / pc.dims.x) % pc.dims.y, c / (pc.dims.x * pc.dims.y));
}
