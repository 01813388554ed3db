#version 450
#extension GL_GOOGLE_include_directive : require
// Stage `coarse`: dominant-axis conservative rasterization of triangles into coarse cells.
// Compiled twice: BVX_FILL=0 counts entries per triangle (triEntries); BVX_FILL=1 writes each
// triangle's (cell key, triangle) pairs at triEntryBegin[t], so the pairs are in triangle order and
// a stable sort by key makes the bricks' lists (sorted by triangle, as on the CPU). mode 0: one thread per triangle, triangles with many footprint columns are deferred to
// bigList; BVX_BIG=1 (indirect): one workgroup per big triangle, its columns spread over the threads
// (compiled apart: a shader with barrier() runs far slower per invocation on some drivers, lavapipe).
// The count keeps up to BVX_TRI_CELL_CACHE cells of each triangle (triCells): coarse_copy.comp
// copies those, and the fill here rasterizes again only the triangles with more cells.
// The workgroup size comes first: frame.glsl reads gl_WorkGroupSize.
layout(local_size_x = 64) in;
#include "frame.glsl"
#include "pieces.glsl"

const int64_t BIG_COLUMNS = 16;

uint gTri;
int gPiece;
uint gEmitted;
uint gLevels;
SnappedTri gPieces[MAX_PIECES];
#if BVX_BIG
shared uint sEmitted, sCursor;
#endif

void emitCell(i64vec3 c) {
    // Pieces of a clipped triangle may share a cell: only the first piece that touches it emits.
    i64vec3 blo, bhi;
    cellBoxOf(c, int64_t(4 * BVX_LATTICE), blo, bhi);
    for (int j = 0; j < gPiece; ++j)
        if (overlapsExact(gPieces[j], blo, bhi)) return;
    uint64_t key = bvxCellKey(uvec3(c), info.grid.dims, gLevels);
#if BVX_FILL
    // one thread per triangle emits from slot 0 on; BVX_BIG takes slots from the workgroup's cursor.
#if BVX_BIG
    uint slot = triEntryBegin[gTri] + atomicAdd(sCursor, 1u);
#else
    uint slot = triEntryBegin[gTri] + gEmitted;
#endif
    if (slot < pc.cellCap) {
        storePairKey(slot, key);
        pairValues[slot] = gTri;
    }
    ++gEmitted;
#else
#if !BVX_BIG
    // The cache's words: one-word keys, or two-word keys high word first (brickvox_frame.h).
    if (info.keyWords == 1u) {
        if (gEmitted < BVX_TRI_CELL_CACHE) triCells[BVX_TRI_CELL_CACHE * gTri + gEmitted] = uint(key);
    } else if (gEmitted < BVX_TRI_CELL_CACHE / 2u) {
        triCells[BVX_TRI_CELL_CACHE * gTri + 2u * gEmitted] = uint(key >> 32u);
        triCells[BVX_TRI_CELL_CACHE * gTri + 2u * gEmitted + 1u] = uint(key);
    }
#endif
    ++gEmitted;
#endif
}


void main() {
    const int64_t C = int64_t(4 * BVX_LATTICE);
    const i64vec3 rlo = i64vec3(0), rhi = i64vec3(info.grid.dims) - 1;
    gEmitted = 0u;
    gLevels = treeLevels();
#if !BVX_BIG
    {
#if BVX_FILL
        // The triangles whose cells the count did not keep (coarse_copy.comp copies the others).
        const uint i = linearThread();
        if (i >= info.manyTriangles) return;
        const uint t = bigList[pc.triCount - 1u - i];
#else
        const uint t = linearThread();
        if (t >= pc.triCount) return;
#endif
        int n = loadPieces(t, gPieces);
        gTri = t;
        // Work estimate first (a raster set up per piece and dropped: no per-piece raster array,
        // which costs much private memory per invocation), then the cells.
        int64_t columns = 0;
        for (int k = 0; k < n; ++k) {
            i64vec3 c;
            Raster r;
            if (!singleCandidate(gPieces[k], C, c) && rasterSetup(gPieces[k], C, rlo, rhi, r)) columns += rasterColumns(r);
        }
        if (columns > BIG_COLUMNS) {
#if !BVX_FILL
            uint i = atomicAdd(info.bigTriangles, 1u);
            bigList[i] = t;
            BVX_GROW_DISPATCH(info.bigArgs, i + 1u);  // one workgroup per big triangle
            triCells[BVX_TRI_CELL_CACHE * t] = BVX_TRI_CELLS_BIG;
#endif
            return;
        }
        for (int k = 0; k < n; ++k) {
            gPiece = k;
            i64vec3 c;
            Raster r;
            if (singleCandidate(gPieces[k], C, c)) {
                if (inRange(c, rlo, rhi)) emitCell(c);
            } else if (rasterSetup(gPieces[k], C, rlo, rhi, r)) {
                for (int64_t cu = r.lo[r.u]; cu <= r.hi[r.u]; ++cu)
                    for (int64_t cv = r.lo[r.v]; cv <= r.hi[r.v]; ++cv) rasterColumn(r, cu, cv);
            }
        }
#if !BVX_FILL
        triEntries[t] = gEmitted;
        if (gEmitted == 0u) triCells[BVX_TRI_CELL_CACHE * t] = 0u;  // no sentinel: nothing to copy
        if (gEmitted > BVX_TRI_CELL_CACHE / info.keyWords) {
            triCells[BVX_TRI_CELL_CACHE * t] = BVX_TRI_CELLS_MANY;
            uint i = atomicAdd(info.manyTriangles, 1u);
            bigList[pc.triCount - 1u - i] = t;
            BVX_GROW_DISPATCH(info.manyArgs, i / 64u + 1u);  // the fill's 64 threads per group
        }
        if (gEmitted == 0u && snapped[t].flag != SNAP_REJECTED) atomicAdd(info.outside, 1u);
#endif
        return;
    }
#else
    // BVX_BIG: this workgroup rasterizes one big triangle (surplus groups of the x/y split leave).
    if (linearGroup() >= info.bigTriangles) return;
    uint t = bigList[linearGroup()];
    if (gl_LocalInvocationID.x == 0u) {
        sEmitted = 0u;
        sCursor = 0u;
    }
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
    if (gl_LocalInvocationID.x == 0u) {
        triEntries[t] = sEmitted;
        if (sEmitted == 0u) atomicAdd(info.outside, 1u);
    }
#endif
#endif
}
