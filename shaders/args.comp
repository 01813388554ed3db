#version 450
#extension GL_GOOGLE_include_directive : require
// Stage bookkeeping between passes (one thread): checks the counts the GPU just made against the
// capacities, sets FrameInfo::status, and writes the indirect dispatch arguments of the passes
// that follow, so every pass costs what the frame holds, not what the buffers can hold.
// mode 1: after the coarse count (big and many-cell
// triangles); 2: after the triangle scan (entries); 3: after the run scan (bricks, sub-cells; cellTriBegin's
// last entry); 4: after the fine scans;
// 5: after setup (triangles to clip); 6: after the mask scan (brickSubBegin): checks the occupied
// sub-cells against subTriBegin's capacity and writes its last entry, the sub-cell entries' total.
layout(local_size_x = 1) in;
#include "frame.glsl"

DispatchArgs argsFor(uint items, uint perGroup) {
    uint groups = (items + perGroup - 1u) / perGroup;
    DispatchArgs a;
    a.x = min(groups, 65535u);
    a.y = a.x == 0u ? 0u : (groups + a.x - 1u) / a.x;
    a.z = 1u;
    return a;
}

// A scan's dispatch: at least one workgroup (its reduce pass's last workgroup writes the total).
DispatchArgs scanArgsFor(uint items) { return argsFor(max(items, 1u), 1024u); }

void main() {
    if (pc.mode == 1u) {
        info.bigArgs = argsFor(info.bigTriangles, 1u);
        info.manyArgs = argsFor(info.manyTriangles, 64u);
    } else if (pc.mode == 2u) {
        if (info.cellEntries > pc.cellCap) info.status |= BVX_STATUS_CELL_ENTRIES;
        info.entryArgs = argsFor(entryCount(), 64u);
        info.entryScanArgs = scanArgsFor(entryCount());
    } else if (pc.mode == 3u) {
        if (info.bricks > pc.brickCap) info.status |= BVX_STATUS_BRICKS;
        info.subScanArgs = scanArgsFor(brickCount() * 64u);
        info.brickArgs = argsFor(brickCount(), 64u);
        info.brickScanArgs = scanArgsFor(brickCount());
        info.treeFlags = brickCount() * (treeLevels() - 1u);
        info.treeScanArgs = scanArgsFor(info.treeFlags);
        if (info.bricks <= pc.brickCap) cellTriBegin[info.bricks] = entryCount();
    } else if (pc.mode == 5u) {
        info.clipArgs = argsFor(info.clipCount, 64u);
    } else if (pc.mode == 6u) {
        // occupiedSubCells <= subCellEntries: an overflow here means the entries overflowed too.
        if (info.occupiedSubCells > subCellCap()) info.status |= BVX_STATUS_SUB_ENTRIES;
        else subTriBegin[info.occupiedSubCells] = brickTriBegin[brickCount() * 64u];
    } else {
        if (info.subCellEntries > pc.subCap) info.status |= BVX_STATUS_SUB_ENTRIES;
        info.subEntriesValid = (info.status & (BVX_STATUS_CELLS | BVX_STATUS_CELL_ENTRIES | BVX_STATUS_BRICKS | BVX_STATUS_CLIPPED)) == 0u ? 1u : 0u;
    }
}
