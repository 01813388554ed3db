#version 450
#extension GL_GOOGLE_include_directive : require
// Stage `grid` (one thread): the frame's grid on the GPU, from the bounds pass, with no readback.
// The twin of bvx::fitGridExact / anchorGrid (lib/src/core/grid.cpp): the same fp32 operations
// (correctly rounded add/sub/mul, `precise`) and a correctly rounded division (fdivRn), so the
// GPU grid equals the CPU's bit for bit. Then checks it against the cell capacity.
layout(local_size_x = 1) in;
#include "frame.glsl"
#include "fdiv.glsl"

float decodeKey(uint k) {  // inverse of the ordered-uint key of bounds.comp
    return uintBitsToFloat((k & 0x80000000u) != 0u ? (k & 0x7FFFFFFFu) : ~k);
}

// a / b for finite a and positive normal b: tiny |a| gives 0 (as on the CPU).
float sdiv(float a, float b) {
    if (abs(a) < 1e-30) return 0.0;
    float q = fdivRn(abs(a), b);
    return a < 0.0 ? -q : q;
}

void main() {
    const bool empty = info.boundsKeys[0] == 0xFFFFFFFFu;
    vec3 lo = vec3(decodeKey(info.boundsKeys[0]), decodeKey(info.boundsKeys[1]), decodeKey(info.boundsKeys[2]));
    vec3 hi = vec3(decodeKey(info.boundsKeys[3]), decodeKey(info.boundsKeys[4]), decodeKey(info.boundsKeys[5]));
    GridDesc g = info.grid;
    bool valid = true;
    if (pc.gridMode == BVX_GRID_FITTED) {
        if (empty) {
            g.origin = vec3(0.0);
            g.cellSize = 1.0;
            g.dims = uvec3(1u);
        } else {
            uint res = (pc.resolution + 3u) / 4u * 4u;
            precise vec3 ext = hi - lo;
            precise float e = max(ext.x, max(ext.y, ext.z));
            if (!(e > 1e-30)) {
                precise float m = max(1e-3, max(abs(lo.x), max(abs(lo.y), abs(lo.z))));
                e = m * 1e-3;
            }
            precise float h = fdivRn(e, float(res - 1u));
            precise float cell = h * 4.0;
            for (int i = 0; i < 3; ++i) {
                precise float span = ext[i] + h;
                float q = isinf(span) ? 1e30 : fdivRn(span, cell);
                if (!(q < 1e6)) valid = false;
                g.dims[i] = valid ? max(1u, uint(ceil(q))) : 1u;
                precise float center = (lo[i] + hi[i]) * 0.5;
                precise float half_ = 0.5 * float(g.dims[i]);
                precise float off = half_ * cell;
                g.origin[i] = center - off;
            }
            g.cellSize = cell;
        }
        info.anchor = g.origin;
        info.anchorCells = ivec3(0);
    } else if (pc.gridMode == BVX_GRID_ANCHORED) {
        const float H = g.cellSize;  // the host wrote cellSize and the anchor
        ivec3 k = ivec3(0), khi = ivec3(0);
        if (!empty) {
            precise float pad = H * 0.125;
            for (int i = 0; i < 3; ++i) {
                precise float a = lo[i] - pad;
                precise float da = a - info.anchor[i];
                precise float b = hi[i] + pad;
                precise float db = b - info.anchor[i];
                float qa = floor(sdiv(da, H)), qb = floor(sdiv(db, H));
                if (!(abs(qa) < 1073741824.0 && abs(qb) < 1073741824.0)) valid = false;
                k[i] = valid ? int(qa) : 0;
                khi[i] = valid ? int(qb) : 0;
            }
        }
        for (int i = 0; i < 3; ++i) {
            int64_t d = int64_t(khi[i]) - int64_t(k[i]) + 1;
            if (d > int64_t(BVX_MAX_SUBCELLS_PER_AXIS / 4u)) valid = false;
            g.dims[i] = valid ? uint(d) : 1u;
            precise float off = float(k[i]) * H;
            g.origin[i] = info.anchor[i] + off;
        }
        info.anchorCells = valid ? k : ivec3(0);
    } else {
        info.anchor = g.origin;
        info.anchorCells = ivec3(0);
    }
    // validateGrid's limits; an invalid fitted / anchored grid is an error of the frame.
    for (int i = 0; i < 3; ++i)
        if (g.dims[i] < 1u || g.dims[i] > BVX_MAX_SUBCELLS_PER_AXIS / 4u) valid = false;
    // validateGrid's cell size range: lattice scales 2^-52..2^48 (cell sizes 2^-38..2^62).
    if (!(g.cellSize >= 3.637978807091713e-12) || !(g.cellSize <= 4.611686018427388e18)) valid = false;
    uint64_t cells = valid ? uint64_t(g.dims.x) * uint64_t(g.dims.y) * uint64_t(g.dims.z) : 1ul;
    if (!valid) {
        info.status |= BVX_STATUS_GRID;
        g.dims = uvec3(1u);
        if (!(g.cellSize >= 3.637978807091713e-12) || !(g.cellSize <= 4.611686018427388e18)) g.cellSize = 1.0;
        info.anchor = g.origin;
        info.anchorCells = ivec3(0);
    }
    info.cellsNeeded = uint(min(cells, uint64_t(0xFFFFFFFFu)));
    if (cells > uint64_t(pc.cellsCap)) {  // grow for a later frame; this one is a 1x1x1 grid
        info.status |= BVX_STATUS_CELLS;
        g.dims = uvec3(1u);
        info.anchor = g.origin;
        info.anchorCells = ivec3(0);
        cells = 1ul;
    }
    g.pad = 0u;
    info.grid = g;
    info.cells = uint(cells);
    info.scale = fdivRn(float(4 * BVX_LATTICE), g.cellSize);
    info.triangles = pc.triCount;
}
