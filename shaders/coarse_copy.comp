#version 450
#extension GL_GOOGLE_include_directive : require
// Stage `coarse`, fill of the triangles whose cells the count kept (triCells): their (cell,
// triangle) pairs copied to triEntryBegin[t], one thread per triangle. A small shader of its own:
// on some drivers (lavapipe) every invocation of a shader pays for the private memory and code of
// the rasterizer, even where it does not run.
// The workgroup size comes first: frame.glsl reads gl_WorkGroupSize.
layout(local_size_x = 64) in;
#include "frame.glsl"

void main() {
    const uint t = linearThread();
    if (t >= pc.triCount) return;
    const uint first = triCells[BVX_TRI_CELL_CACHE * t];
    if (first == BVX_TRI_CELLS_BIG || first == BVX_TRI_CELLS_MANY) return;  // coarse_fill(_big) rasterizes those
    const uint base = triEntryBegin[t], n = triEntries[t];
    const uint c = BVX_TRI_CELL_CACHE * t;
    for (uint i = 0u; i < n; ++i)
        if (base + i < pc.cellCap) {
            if (info.keyWords == 1u) storePairKey(base + i, uint64_t(triCells[c + i]));
            else storePairKey(base + i, packUint2x32(uvec2(triCells[c + 2u * i + 1u], triCells[c + 2u * i])));
            pairValues[base + i] = t;
        }
}
