#version 450
#extension GL_GOOGLE_include_directive : require
// Stage `grid` (one thread): the frame's grid on the GPU, from the bounds pass, with no readback.
// The twin of bvx::fitGridExact / anchorGrid / autoGrid (lib/src/core/grid.cpp): the same fp32
// operations (correctly rounded add/sub/mul, `precise`) and a correctly rounded division (fdivRn),
// so the GPU grid equals the CPU's bit for bit. Then checks it against the cell capacity.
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

// 2^e for e in -126..127 (exact, from the bits).
float pow2(int e) { return uintBitsToFloat(uint(e + 127) << 23u); }

// v as float, rounded to nearest even, as C++'s conversion (Vulkan leaves the rounding of
// integer-to-float conversions to the implementation).
float toFloatRn(uint64_t v) {
    if (v < (1ul << 24u)) return float(uint(v));  // exact
    const uint hi = uint(v >> 32u);
    const int msb = hi != 0u ? 32 + findMSB(hi) : findMSB(uint(v));
    const int shift = msb - 23;  // 1..40
    uint64_t mant = v >> uint(shift);
    const uint64_t rest = v - (mant << uint(shift)), half_ = 1ul << uint(shift - 1);
    if (rest > half_ || (rest == half_ && (mant & 1ul) != 0ul)) mant += 1ul;  // up to 2^24: still exact
    precise float r = float(uint(mant)) * pow2(shift);  // a power-of-two scale: exact
    return r;
}

// bvx::layout::bvxKeySpace: top cells * 64^L.
uint64_t keySpace(uvec3 dims) {
    uint levels = bvxTreeLevels(dims);
    uvec3 top = bvxTopDims(dims, levels);
    return (uint64_t(top.x) * uint64_t(top.y) * uint64_t(top.z)) << (6u * levels);
}

// bvx::estimateGridBytes(cells, edges, cellExp): the same fp32 operations in the same order.
float estimateBytes(uint64_t cells, uint64_t total, int cellExp) {
    precise float coarse = 0.0, fine = 0.0;
    for (int b = 0; b < int(BVX_EDGE_BINS); ++b) {
        const uint count = edgeLongest[b];
        if (count == 0u) continue;
        const int j = (b - 126 + 1) >> 1;  // >> on int: floor
        const float x = pow2(clamp(j - cellExp, -60, 60));
        const float n = toFloatRn(uint64_t(count));
        precise float c = x + 1.0;
        precise float f = x * 4.0 + 1.0;
        precise float cc = c * c, ff = f * f;
        precise float nc = n * cc, nf = n * ff;
        coarse = coarse + nc;
        fine = fine + nf;
    }
    const float fcells = toFloatRn(cells);
    precise float subCap = fcells * 64.0;
    const float bricks = min(fcells, coarse), subs = min(subCap, fine);
    precise float tris = toFloatRn(total) * 176.0;
    precise float lists = coarse * 40.0 + fine * 16.0, perBrick = bricks * 548.0, perSub = subs * 4.0;
    precise float est = ((tris + lists) + perBrick) + perSub;
    return est;
}

// bvx::autoGrid's cell size: from the median bin of the shortest edges, L = 2^k with
// k = floor((bin - 127) / 2), H = 2L, doubled while an axis of the origin-anchored grid would exceed
// 16384 cells or the estimate the budget. Powers of two only: every step is
// exact. Writes the FrameInfo auto fields; returns 0 when no H up to 2^62 fits.
float autoCellSize(bool empty, vec3 lo, vec3 hi) {
    const int64_t maxDim = int64_t(BVX_MAX_SUBCELLS_PER_AXIS / 4u);
    uint64_t total = 0ul;
    for (uint i = 0u; i < BVX_EDGE_BINS; ++i) total += uint64_t(edgeShortest[i]);
    int bin = -1;
    if (total > 0ul) {  // the smallest bin holding at least half of the triangles
        uint64_t sum = 0ul;
        bin = 255;
        for (int i = 0; i < int(BVX_EDGE_BINS); ++i) {
            sum += uint64_t(edgeShortest[i]);
            if (sum * 2ul >= total) {
                bin = i;
                break;
            }
        }
    }
    const int k = max(bin < 0 ? 0 : (bin - 127) >> 1, -39);
    const float budget = toFloatRn((uint64_t(pc.budgetHi) << 32u) | uint64_t(pc.budgetLo));
    info.autoMedianBin = bin;
    uint doublings = 0u;
    float H = 0.0;
    for (int h = k + 1;; ++h, ++doublings) {  // H = 2^h
        if (h > 62) {
            H = 0.0;
            break;
        }
        H = pow2(h);
        uint64_t cells = 1ul;
        uvec3 dims = uvec3(1u);
        bool fits = true;
        if (!empty) {
            precise float pad = H * 0.125;
            for (int i = 0; i < 3 && fits; ++i) {
                precise float a = lo[i] - pad;
                precise float c = hi[i] + pad;
                const float qa = floor(sdiv(a, H)), qc = floor(sdiv(c, H));
                fits = abs(qa) < 1073741824.0 && abs(qc) < 1073741824.0;
                const int64_t d = fits ? int64_t(qc) - int64_t(qa) + 1l : maxDim + 1l;
                fits = fits && d <= maxDim;
                dims[i] = fits ? uint(d) : 1u;
                cells *= uint64_t(max(d, 1l));
            }
        }
        if (!fits || h < -38) continue;
        const float est = estimateBytes(cells, total, h);
        if (est <= budget) {
            const uint64_t bytes = uint64_t(est);  // truncation, as C++'s conversion
            info.autoEstimateLo = uint(bytes & 0xFFFFFFFFul);
            info.autoEstimateHi = uint(bytes >> 32u);
            break;
        }
    }
    info.autoDoublings = doublings;
    return H;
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
    } else if (pc.gridMode == BVX_GRID_ANCHORED || pc.gridMode == BVX_GRID_AUTO) {
        if (pc.gridMode == BVX_GRID_AUTO) {  // anchored at the origin, cell size chosen here
            info.anchor = vec3(0.0);
            g.cellSize = autoCellSize(empty, lo, hi);
            if (g.cellSize == 0.0) {  // nothing fits the budget: an error of the frame
                valid = false;
                g.cellSize = 1.0;
            }
        }
        const float H = g.cellSize;  // anchored: the host wrote cellSize and the anchor
        // bvx::checkSnapRange: beyond 512 cells per axis only with an exact snap (bvx::exactSnap).
        const bool exact = (floatBitsToUint(H) & 0x7FFFFFu) == 0u && info.anchor == vec3(0.0);
        const int64_t maxDim = int64_t((exact ? BVX_MAX_SUBCELLS_PER_AXIS : BVX_MAX_SUBCELLS_INEXACT) / 4u);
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
            if (d > maxDim) valid = false;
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
    // The bits of the cell keys the coarse sort must order (bvxKeySpace, bvxKeyBits).
    uint bits = bvxKeyBits(keySpace(g.dims));
    info.keyBits = bits;
    info.keyWords = pc.keyBits > 32u ? 2u : 1u;
    if (bits > pc.keyBits) {  // grow for a later frame; this one is a 1x1x1 grid
        info.status |= BVX_STATUS_CELLS;
        g.dims = uvec3(1u);
        info.anchor = g.origin;
        info.anchorCells = ivec3(0);
        cells = 1ul;
    }
    g.pad = 0u;
    info.grid = g;
    info.cells = uint(min(cells, uint64_t(0xFFFFFFFFu)));
    info.scale = fdivRn(float(4 * BVX_LATTICE), g.cellSize);
    info.triangles = pc.triCount;
}
