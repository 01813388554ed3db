#version 450
#extension GL_GOOGLE_include_directive : require
// Stage bookkeeping at the end of the frame (one thread, mode 4, after the fine fill and the tree's
// nodes): the three fine-stage scans' totals (at the ends of their outputs) into FrameInfo, the
// sub-cell and node counts checked against their capacities, subTriBegin's and cellTriBegin's last
// entries. (The bookkeeping after the entry and run scans is their last workgroup's,
// frame_args.glsl; the clip's and the big and many-cell triangles' dispatches are grown by the
// passes that list them: BVX_GROW_DISPATCH.)
layout(local_size_x = 1) in;
#include "frame.glsl"

void main() {
    info.subCellEntries = brickEntryBegin[brickCount()];
    info.occupiedSubCells = brickSubBegin[brickCount()];
    info.nodes = treeScan[info.treeFlags];
    if (info.bricks <= pc.brickCap) cellTriBegin[info.bricks] = entryCount();  // (also for an empty frame)
    if (info.subCellEntries > pc.subCap) info.status |= BVX_STATUS_SUB_ENTRIES;
    // occupiedSubCells <= subCellEntries: an overflow here means the entries overflowed too.
    if (info.occupiedSubCells > subCellCap()) info.status |= BVX_STATUS_SUB_ENTRIES;
    else subTriBegin[info.occupiedSubCells] = info.subCellEntries;
    if (info.nodes > pc.nodeCap) info.status |= BVX_STATUS_NODES;
    info.subEntriesValid = (info.status & (BVX_STATUS_CELLS | BVX_STATUS_CELL_ENTRIES | BVX_STATUS_BRICKS | BVX_STATUS_CLIPPED)) == 0u ? 1u : 0u;
}
