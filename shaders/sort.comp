#version 450
#extension GL_GOOGLE_include_directive : require
// Orders each CSR list by triangle index, so the GPU's lists equal the CPU reference exactly,
// whatever order the fill's atomics produced: one thread per entry writes its value at
// begin + (number of smaller values in its list). Triangle ids are unique within a list.
// mode 0: cellTrisUnsorted -> cellTris; mode 1: brickTrisUnsorted -> brickTris.
// The workgroup size comes first: frame.glsl reads gl_WorkGroupSize.
layout(local_size_x = 64) in;
#include "frame.glsl"

void main() {
    uint e = linearThread();
    if (pc.mode == 0u) {
        if (e >= min(cellTriBegin[pc.cells], pc.cellCap)) return;
        uint c = entryCell[e];
        uint lo = cellTriBegin[c], hi = min(cellTriBegin[c + 1u], pc.cellCap);
        uint v = cellTrisUnsorted[e], rank = 0u;
        for (uint k = lo; k < hi; ++k) rank += cellTrisUnsorted[k] < v ? 1u : 0u;
        cellTris[lo + rank] = v;
    } else {
        if (e >= min(counters[CNT_SUB_ENTRIES], pc.subCap)) return;
        uint i = entrySub[e];
        uint lo = brickTriBegin[i], hi = min(brickTriBegin[i + 1u], pc.subCap);
        uint v = brickTrisUnsorted[e], rank = 0u;
        for (uint k = lo; k < hi; ++k) rank += brickTrisUnsorted[k] < v ? 1u : 0u;
        brickTris[lo + rank] = v;
    }
}
