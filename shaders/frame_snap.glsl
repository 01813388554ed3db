// The snap of this frame (snap.glsl with FrameInfo's grid), for the setup shaders.
#include "raster.glsl"
#include "snap.glsl"

// Anchored to FrameInfo::anchor (the grid origin, or the anchored grid's fixed anchor), so a
// static vertex snaps the same whatever the frame's origin.
SnapParams frameSnapParams() {
    return snapParamsAnchored(info.anchor, info.anchorCells, info.grid.cellSize, info.grid.dims, info.scale);
}
