#version 450
#extension GL_GOOGLE_include_directive : require
// Stage bookkeeping between passes (one thread): checks the counts the GPU just made against the
// capacities, sets FrameInfo::status, and writes the indirect dispatch arguments of the passes
// that follow, so every pass costs what the frame holds, not what the buffers can hold.
// mode 2: after the triangle scan (entries); 3: after the run scan (bricks, sub-cells; cellTriBegin's
// last entry; the tree's flag count); 4: after the fine fill (the sub-cell and node counts checked,
// subTriBegin's last entry). (The clip's and the big and many-cell triangles' dispatches are grown
// by the passes that list them: BVX_GROW_DISPATCH.)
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
    if (pc.mode == 2u) {
        if (info.cellEntries > pc.cellCap) info.status |= BVX_STATUS_CELL_ENTRIES;
        info.entryArgs = argsFor(entryCount(), 64u);
        info.entryScanArgs = scanArgsFor(entryCount());
    } else if (pc.mode == 3u) {
        if (info.bricks > pc.brickCap) info.status |= BVX_STATUS_BRICKS;
        info.brickArgs = argsFor(brickCount(), 64u);
        info.brickScanArgs = scanArgsFor(brickCount());
        info.brickGroupArgs = argsFor(max(brickCount(), 1u), 1u);
        info.treeFlags = brickCount() * (treeLevels() - 1u);
        info.treeScanArgs = scanArgsFor(info.treeFlags);
        if (info.bricks <= pc.brickCap) cellTriBegin[info.bricks] = entryCount();
    } else if (pc.mode == 4u) {  // after the fine fill and the tree's nodes: the three scans' totals
        info.subCellEntries = brickEntryBegin[brickCount()];
        info.occupiedSubCells = brickSubBegin[brickCount()];
        info.nodes = treeScan[info.treeFlags];
        if (info.subCellEntries > pc.subCap) info.status |= BVX_STATUS_SUB_ENTRIES;
        // occupiedSubCells <= subCellEntries: an overflow here means the entries overflowed too.
        if (info.occupiedSubCells > subCellCap()) info.status |= BVX_STATUS_SUB_ENTRIES;
        else subTriBegin[info.occupiedSubCells] = info.subCellEntries;
        if (info.nodes > pc.nodeCap) info.status |= BVX_STATUS_NODES;
        info.subEntriesValid = (info.status & (BVX_STATUS_CELLS | BVX_STATUS_CELL_ENTRIES | BVX_STATUS_BRICKS | BVX_STATUS_CLIPPED)) == 0u ? 1u : 0u;
    }
}
