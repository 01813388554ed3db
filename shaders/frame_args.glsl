// The frame's bookkeeping after a count, shared by args.comp and the scans that finish it in their
// last workgroup (scan.comp's scan_entries and scan_runs): capacity checks and the indirect sizes
// of the passes that follow. Needs `info` (a FrameInfo in a buffer block) in scope.

DispatchArgs bvxArgsFor(uint items, uint perGroup) {
    uint groups = (items + perGroup - 1u) / perGroup;
    DispatchArgs a;
    a.x = min(groups, 65535u);
    a.y = a.x == 0u ? 0u : (groups + a.x - 1u) / a.x;
    a.z = 1u;
    return a;
}
// A scan's dispatch: at least one workgroup (its reduce pass's last workgroup writes the total).
DispatchArgs bvxScanArgsFor(uint items) { return bvxArgsFor(max(items, 1u), 1024u); }

// After the scan of the triangles' entry counts: `entries` of them (cellCap fit).
void afterEntries(uint entries, uint cellCap) {
    info.cellEntries = entries;
    if (entries > cellCap) info.status |= BVX_STATUS_CELL_ENTRIES;
    uint n = min(entries, cellCap);
    info.entryArgs = bvxArgsFor(n, 64u);
    info.entryScanArgs = bvxScanArgsFor(n);
}

// After the scan of the sorted entries' run starts: `bricks` of them (brickCap fit).
void afterBricks(uint bricks, uint brickCap) {
    info.bricks = bricks;
    if (bricks > brickCap) info.status |= BVX_STATUS_BRICKS;
    uint b = min(bricks, brickCap);
    info.brickArgs = bvxArgsFor(b, 64u);
    info.brickScanArgs = bvxScanArgsFor(b);
    info.brickGroupArgs = bvxArgsFor(max(b, 1u), 1u);
    info.treeFlags = b * (bvxTreeLevels(info.grid.dims) - 1u);
    info.treeScanArgs = bvxScanArgsFor(info.treeFlags);
}
