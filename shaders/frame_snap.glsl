// The snap of this frame (snap.glsl with FrameInfo's grid), for the setup shaders.
#include "raster.glsl"
#include "snap.glsl"

// Anchored to FrameInfo::anchor (the grid origin, or the anchored grid's fixed anchor), so a
// static vertex snaps the same whatever the frame's origin.
SnapParams frameSnapParams() {
    return snapParamsAnchored(info.anchor, info.anchorCells, info.grid.cellSize, info.grid.dims, info.scale);
}

// False (and the frame marked BVX_STATUS_EXTENT) when piece p spans more than
// BVX_MAX_PIECE_EXTENT lattice units along an axis: such a piece is not rasterized.
bool extentFits(SnappedTri p) {
    for (int i = 0; i < 3; ++i) {
        int64_t lo = min(p.v[0][i], min(p.v[1][i], p.v[2][i])), hi = max(p.v[0][i], max(p.v[1][i], p.v[2][i]));
        if (hi - lo > int64_t(BVX_MAX_PIECE_EXTENT)) {
            atomicOr(info.status, BVX_STATUS_EXTENT);
            return false;
        }
    }
    return true;
}
