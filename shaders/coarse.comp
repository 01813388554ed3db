#version 450
#extension GL_GOOGLE_include_directive : require
// Stage `coarse`: dominant-axis conservative rasterization of triangles into coarse cells.
// Compiled twice: BVX_FILL=0 counts cells per cell (cellCount), BVX_FILL=1 fills the CSR lists
// (cellTris, entryCell) through cellCursor. mode 0: one thread per triangle, triangles with many
// footprint columns are deferred to bigList; mode 1 (indirect): one workgroup per big triangle,
// its columns spread over the workgroup's threads.
// The workgroup size comes first: frame.glsl reads gl_WorkGroupSize.
layout(local_size_x = 64) in;
#include "frame.glsl"
#include "pieces.glsl"

const int64_t BIG_COLUMNS = 16;

uint gTri;
int gPiece;
uint gEmitted;
SnappedTri gPieces[MAX_PIECES];

void emitCell(i64vec3 c) {
    // Pieces of a clipped triangle may share a cell: only the first piece that touches it emits.
    i64vec3 blo, bhi;
    cellBoxOf(c, int64_t(4 * BVX_LATTICE), blo, bhi);
    for (int j = 0; j < gPiece; ++j)
        if (overlapsExact(gPieces[j], blo, bhi)) return;
    uint cell = uint(c.x) + pc.dims.x * (uint(c.y) + pc.dims.y * uint(c.z));
    ++gEmitted;
#if BVX_FILL
    uint slot = atomicAdd(cellCursor[cell], 1u);
    if (slot < pc.cellCap) {
        cellTrisUnsorted[slot] = gTri;
        entryCell[slot] = cell;
    }
#else
    atomicAdd(cellCount[cell], 1u);
#endif
}

shared uint sEmitted;

void main() {
    const int64_t C = int64_t(4 * BVX_LATTICE);
    const i64vec3 rlo = i64vec3(0), rhi = i64vec3(pc.dims) - 1;
    gEmitted = 0u;
    if (pc.mode == 0u) {
        uint t = linearThread();
        if (t >= pc.triCount) return;
        int n = loadPieces(t, gPieces);
        gTri = t;
        int64_t columns = 0;
        Raster r[MAX_PIECES];
        bool live[MAX_PIECES];
        for (int k = 0; k < n; ++k) {
            live[k] = rasterSetup(gPieces[k], C, rlo, rhi, r[k]);
            if (live[k]) columns += rasterColumns(r[k]);
        }
        if (columns > BIG_COLUMNS) {
#if !BVX_FILL
            uint i = atomicAdd(counters[CNT_BIG_GROUPS], 1u);
            bigList[i] = t;
#endif
            return;
        }
        for (int k = 0; k < n; ++k) {
            gPiece = k;
            if (!live[k]) continue;
            for (int64_t cu = r[k].lo[r[k].u]; cu <= r[k].hi[r[k].u]; ++cu)
                for (int64_t cv = r[k].lo[r[k].v]; cv <= r[k].hi[r[k].v]; ++cv) rasterColumn(r[k], cu, cv);
        }
#if !BVX_FILL
        if (gEmitted == 0u && snapped[t].flag != SNAP_REJECTED) atomicAdd(counters[CNT_OUTSIDE], 1u);
#endif
        return;
    }
    // mode 1: this workgroup rasterizes one big triangle.
    uint t = bigList[linearGroup()];
    if (gl_LocalInvocationID.x == 0u) sEmitted = 0u;
    barrier();
    int n = loadPieces(t, gPieces);
    gTri = t;
    for (int k = 0; k < n; ++k) {
        gPiece = k;
        Raster r;
        if (!rasterSetup(gPieces[k], C, rlo, rhi, r)) continue;
        int64_t nv = r.hi[r.v] - r.lo[r.v] + 1;
        int64_t columns = rasterColumns(r);
        for (int64_t i = int64_t(gl_LocalInvocationID.x); i < columns; i += int64_t(gl_WorkGroupSize.x))
            rasterColumn(r, r.lo[r.u] + i / nv, r.lo[r.v] + i % nv);
    }
    atomicAdd(sEmitted, gEmitted);
    barrier();
#if !BVX_FILL
    if (gl_LocalInvocationID.x == 0u && sEmitted == 0u) atomicAdd(counters[CNT_OUTSIDE], 1u);
#endif
}
