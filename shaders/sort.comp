#version 450
#extension GL_GOOGLE_include_directive : require
// Sorts each CSR list by triangle index (insertion sort, one thread per list), so that the GPU's
// lists equal the CPU reference exactly, whatever order the atomics filled them in.
// mode 0: cellTris over coarse cells; mode 1: brickTris over brickCap * 64 sub-cells.
// The workgroup size comes first: frame.glsl reads gl_WorkGroupSize.
layout(local_size_x = 64) in;
#include "frame.glsl"

void main() {
    uint i = linearThread();
    if (pc.mode == 0u) {
        if (i >= pc.cells) return;
        uint lo = min(cellTriBegin[i], pc.cellCap), hi = min(cellTriBegin[i + 1u], pc.cellCap);
        for (uint a = lo + 1u; a < hi; ++a) {
            uint x = cellTris[a];
            uint j = a;
            for (; j > lo && cellTris[j - 1u] > x; --j) cellTris[j] = cellTris[j - 1u];
            cellTris[j] = x;
        }
    } else {
        if (i >= min(brickScan[pc.cells], pc.brickCap) * 64u) return;
        uint lo = min(brickTriBegin[i], pc.subCap), hi = min(brickTriBegin[i + 1u], pc.subCap);
        for (uint a = lo + 1u; a < hi; ++a) {
            uint x = brickTris[a];
            uint j = a;
            for (; j > lo && brickTris[j - 1u] > x; --j) brickTris[j] = brickTris[j - 1u];
            brickTris[j] = x;
        }
    }
}
