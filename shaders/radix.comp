#version 450
// Stable LSD radix sort of (uint key, uint value) pairs (RADIX_WIDE=1: uint64 keys stored as uvec2, low word
// first, for the direct scatter), RADIX_DIGIT_BITS per pass, reduce-then-scan: no
// workgroup waits for another (no look-back, no spin), so it needs no forward-progress guarantee. The pair
// count n lives on the GPU; every dispatch but scanTop is sized by an indirect dispatch from it, and every
// pass costs O(n) whatever the keys are. One source, three variants (RADIX_MODE; the scatter in two kinds):
//   0 args      one invocation: n = min(count, capacity), tiles, the tiles' indirect dispatch size, the done counters.
//   1 hist      per tile (RADIX_TILE pairs): digit histogram, stored digit-major hist[d * tiles + tile].
//               With RADIX_FLAG_COPY it also copies the tile's pairs src -> dst (an even pass count then
//               starts from dst and still ends in the caller's output). The last tile to finish (a done
//               counter per pass in the state buffer) then scans the whole histogram in place: no
//               workgroup waits for another, and the scan costs no dependent step of its own.
//   4 scatter   each pair goes to the scanned hist of its (digit, tile) plus its stable rank
//               among the tile's pairs of that digit: rank = pairs of the digit in earlier invocations
//               (a shared-memory scan of 16-bit counters packed in pairs) + earlier ones in its own run.
//               RADIX_REORDER=1 first reorders the tile by digit in shared memory so that neighbouring
//               invocations write neighbouring addresses (coalesced: for GPUs); RADIX_REORDER=0 writes each
//               pair straight from its rank (fewest memory operations: for CPU devices such as lavapipe).
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#include "radix_layout.h"

#ifndef RADIX_MODE
#error "RADIX_MODE must be defined"
#endif
#ifndef RADIX_REORDER
#define RADIX_REORDER 0
#endif
#ifndef RADIX_WIDE
#define RADIX_WIDE 0
#endif
#if RADIX_WIDE && RADIX_REORDER
#error "the wide keys have the direct scatter only"
#endif

// Must come before anything that depends on the workgroup size.
#if RADIX_MODE == 0
layout(local_size_x = 1) in;
#else
layout(local_size_x = RADIX_THREADS) in;
#endif

const uint THREADS = uint(RADIX_THREADS);
const uint K = uint(RADIX_PER_THREAD);
const uint TILE = uint(RADIX_TILE);
const uint SCAN_K = uint(RADIX_SCAN_PER_THREAD);
const uint SCAN_BLOCK = uint(RADIX_SCAN_BLOCK);
const uint MAX_BINS = uint(RADIX_MAX_BINS);

// Whole tiles are read four pairs at a time through the uvec4 views (same bindings); the last, partial
// tile element by element, so nothing past the bound range is touched.
// A wide key is a uvec2 (low word first): a uvec4 holds two.
#if RADIX_WIDE
#define KEY uvec2
const uint KEYS_PER_VEC4 = 2u;
#else
#define KEY uint
const uint KEYS_PER_VEC4 = 4u;
#endif
layout(std430, binding = RADIX_BIND_KEYS_SRC) readonly buffer KeysSrc { KEY keysSrc[]; };
layout(std430, binding = RADIX_BIND_KEYS_SRC) readonly buffer KeysSrc4 { uvec4 keysSrc4[]; };
layout(std430, binding = RADIX_BIND_VALUES_SRC) readonly buffer ValuesSrc { uint valuesSrc[]; };
layout(std430, binding = RADIX_BIND_VALUES_SRC) readonly buffer ValuesSrc4 { uvec4 valuesSrc4[]; };
layout(std430, binding = RADIX_BIND_KEYS_DST) writeonly buffer KeysDst { KEY keysDst[]; };
layout(std430, binding = RADIX_BIND_KEYS_DST) writeonly buffer KeysDst4 { uvec4 keysDst4[]; };
layout(std430, binding = RADIX_BIND_VALUES_DST) writeonly buffer ValuesDst { uint valuesDst[]; };
layout(std430, binding = RADIX_BIND_VALUES_DST) writeonly buffer ValuesDst4 { uvec4 valuesDst4[]; };
layout(std430, binding = RADIX_BIND_HIST) coherent buffer Hist { uint hist[]; };
layout(std430, binding = RADIX_BIND_STATE) buffer State { uint state[]; };
layout(std430, binding = RADIX_BIND_COUNT) readonly buffer Count { uint countBuf[]; };

layout(push_constant) uniform Push { RadixPush pc; };

uint groupIndex() { return gl_WorkGroupID.x + gl_WorkGroupID.y * gl_NumWorkGroups.x; }

#if RADIX_MODE == 0
// ---- args

uvec3 dispatchSize(uint groups) {
    if (groups <= pc.maxGroupsX) return uvec3(groups, 1u, 1u);
    uint y = (groups + pc.maxGroupsX - 1u) / pc.maxGroupsX;
    return uvec3((groups + y - 1u) / y, y, 1u);
}

void main() {
    uint n = min(countBuf[pc.countIndex], pc.capacity);
    uint tiles = n / TILE + (n % TILE != 0u ? 1u : 0u);
    uvec3 t = dispatchSize(tiles);
    state[RADIX_STATE_TILE_ARGS + 0] = t.x;
    state[RADIX_STATE_TILE_ARGS + 1] = t.y;
    state[RADIX_STATE_TILE_ARGS + 2] = t.z;
    state[RADIX_STATE_N] = n;
    state[RADIX_STATE_TILES] = tiles;
    for (uint p = 0u; p < RADIX_MAX_PASSES; ++p) state[RADIX_STATE_DONE + p] = 0u;
}

#else
// ---- workgroup scan by raking: rows of one uint per invocation, 8 invocations per segment.

const uint SEG = 8u;
const uint SEGS = THREADS / SEG;
const uint ROW = THREADS + SEGS;  // one pad word per segment: raking reads are bank-conflict free
const uint ROWS = MAX_BINS / 2u;  // 16 bins as 16-bit counters packed in pairs
shared uint sScan[ROWS * ROW];
shared uint sRake[ROWS * (SEGS + 1u)];
shared uint sTotal[ROWS];

uint sIdx(uint row, uint t) { return row * ROW + t + t / SEG; }

// Scans rows [0, rows) of sScan (one value per invocation, written by the caller before the call) over the
// invocations: with `exclusive`, sScan[sIdx(r, t)] becomes the sum over invocations < t; sTotal[r] the row
// total either way. rows <= ROWS; call from uniform control flow.
void rakeScan(uint rows, bool exclusive) {
    uint t = gl_LocalInvocationID.x;
    barrier();
    if (t < rows * SEGS) {
        uint row = t / SEGS, seg = t % SEGS;
        uint sum = 0u;
        for (uint k = 0u; k < SEG; ++k) {
            uint i = sIdx(row, seg * SEG + k);
            uint v = sScan[i];
            if (exclusive) sScan[i] = sum;
            sum += v;
        }
        sRake[row * (SEGS + 1u) + seg] = sum;
    }
    barrier();
    if (t < rows) {
        uint sum = 0u;
        for (uint s = 0u; s < SEGS; ++s) {
            uint i = t * (SEGS + 1u) + s;
            uint v = sRake[i];
            sRake[i] = sum;
            sum += v;
        }
        sTotal[t] = sum;
    }
    barrier();
    if (exclusive && t < rows * SEGS) {
        uint row = t / SEGS, seg = t % SEGS;
        uint add = sRake[row * (SEGS + 1u) + seg];
        for (uint k = 0u; k < SEG; ++k) sScan[sIdx(row, seg * SEG + k)] += add;
    }
    barrier();
}

#if RADIX_MODE == 1 || RADIX_MODE == 4
// Histogram half `h` (passes alternate between the two halves of the hist buffer): entry (digit d,
// tile) of the digit-major layout.
uint histAt(uint h, uint d, uint tiles, uint tile) { return h * pc.histStride + d * tiles + tile; }

shared bool sLast;

// Called by every workgroup of a pass once its histogram work is written: the last one to arrive
// (done counter `done`, zeroed by `args`) scans half h's first `entries` entries in place. Nobody
// waits: the others leave. Call from uniform control flow.
void lastTileScans(uint done, uint tiles, uint h, uint entries) {
    uint t = gl_LocalInvocationID.x;
    memoryBarrierBuffer();
    barrier();
    if (t == 0u) sLast = atomicAdd(state[RADIX_STATE_DONE + done], 1u) == tiles - 1u;
    barrier();
    if (!sLast) return;
    memoryBarrierBuffer();
    uint base0 = h * pc.histStride;
    uint carry = 0u;
    for (uint base = 0u; base < entries; base += SCAN_BLOCK) {
        uint first = base + t * SCAN_K;
        uint v[SCAN_K];
        uint sum = 0u;
        for (uint j = 0u; j < SCAN_K; ++j) {
            uint i = first + j;
            uint x = i < entries ? hist[base0 + i] : 0u;
            v[j] = sum;
            sum += x;
        }
        sScan[sIdx(0u, t)] = sum;
        rakeScan(1u, true);
        uint off = carry + sScan[sIdx(0u, t)];
        for (uint j = 0u; j < SCAN_K; ++j) {
            uint i = first + j;
            if (i < entries) hist[base0 + i] = off + v[j];
        }
        carry += sTotal[0];
    }
}

// The next pass's tile histogram, counted while scattering (so that pass needs no hist pass of its
// own): a pair of digit d goes to output tile dst / TILE, and this tile's pairs of one digit fill a
// contiguous run of at most TILE outputs, so at most two output tiles per digit: sNext counts
// (digit, which of its two tiles, next digit) in shared memory, flushed with one atomic per
// nonzero count into the other half of hist (zeroed by the tiles that read it in the pass before).
shared uint sNext[MAX_BINS * 2u * MAX_BINS];
shared uint sFirstTile[MAX_BINS];

void clearNext() {
    for (uint i = gl_LocalInvocationID.x; i < MAX_BINS * 2u * MAX_BINS; i += THREADS) sNext[i] = 0u;
}
// Bits [shift, shift + bits) of a key (a digit never straddles the words of a wide key: 32 % 4 == 0).
#if RADIX_WIDE
uint keyBitsAt(uvec2 key, uint shift, uint bits) { return ((shift < 32u ? key.x : key.y) >> (shift & 31u)) & ((1u << bits) - 1u); }
#else
uint keyBitsAt(uint key, uint shift, uint bits) { return (key >> shift) & ((1u << bits) - 1u); }
#endif

void countNext(KEY key, uint d, uint dst) {
    if (pc.nextBits == 0u) return;
    uint nd = keyBitsAt(key, pc.shift + pc.bits, pc.nextBits);
    uint slot = dst / TILE - sFirstTile[d];
    atomicAdd(sNext[(d * 2u + slot) * MAX_BINS + nd], 1u);
}
// After every pair was counted (call from uniform control flow): the counts into half h, then the
// last tile scans it.
void flushNext(uint tiles, uint h) {
    if (pc.nextBits == 0u) return;
    barrier();
    for (uint i = gl_LocalInvocationID.x; i < MAX_BINS * 2u * MAX_BINS; i += THREADS) {
        uint c = sNext[i];
        if (c == 0u) continue;
        uint d = i / (2u * MAX_BINS), slot = (i / MAX_BINS) & 1u, nd = i % MAX_BINS;
        atomicAdd(hist[histAt(h, nd, tiles, sFirstTile[d] + slot)], c);
    }
    lastTileScans(pc.shift / RADIX_DIGIT_BITS + 1u, tiles, h, (1u << pc.nextBits) * tiles);
}

// ---- per-tile digit counting, shared by hist and scatter. Invocation t owns the run of K consecutive pairs
// at tile * TILE + t * K; a whole tile is read as uvec4s, the last one pair by pair up to n.

uint digitOf(KEY key) { return keyBitsAt(key, pc.shift, pc.bits); }

// Loads the run's keys; returns how many of them are below n (keys past it read as 0 and are never used).
uint loadRun(uint tile, uint n, out KEY keys[K]) {
    uint first = tile * TILE + gl_LocalInvocationID.x * K;
    if (n - tile * TILE >= TILE) {
        for (uint q = 0u; q < K / KEYS_PER_VEC4; ++q) {
            uvec4 k = keysSrc4[first / KEYS_PER_VEC4 + q];
#if RADIX_WIDE
            keys[2u * q] = k.xy;
            keys[2u * q + 1u] = k.zw;
#else
            for (uint c = 0u; c < 4u; ++c) keys[4u * q + c] = k[c];
#endif
        }
        return K;
    }
    for (uint j = 0u; j < K; ++j) keys[j] = first + j < n ? keysSrc[first + j] : KEY(0u);
    return first < n ? min(n - first, K) : 0u;
}

// Counts the run's digits into 16 4-bit fields: the first min(K, 15) valid pairs (so no field overflows);
// a 16th valid pair's digit is returned in `last` (MAX_BINS when there is none) for scanCounts to add.
// before[j / 8] field j % 8: pairs of the run before pair j with its digit (its stable rank in the run).
uint64_t countRun(KEY keys[K], uint valid, out uint before[(K + 7u) / 8u], out uint last) {
    uint64_t counts = 0ul;
    last = MAX_BINS;
    for (uint w = 0u; w < (K + 7u) / 8u; ++w) before[w] = 0u;
    for (uint j = 0u; j < K; ++j) {
        if (j < valid) {
            uint d = digitOf(keys[j]);
            uint sh = 4u * d;
            before[j / 8u] |= (uint(counts >> sh) & 0xFu) << (4u * (j % 8u));
            if (j < 15u) counts += uint64_t(1u) << sh;
            else last = d;
        }
    }
    return counts;
}

// Writes the invocation's 16 digit counts as 8 words of two 16-bit counters into sScan rows 0..7 and scans
// (exclusive) or reduces them over the workgroup.
void scanCounts(uint64_t counts, uint last, bool exclusive) {
    uint t = gl_LocalInvocationID.x;
    for (uint r = 0u; r < ROWS; ++r) {
        uint b = uint(counts >> (8u * r));
        uint w = (b & 0xFu) | ((b & 0xF0u) << 12u);
        if ((last >> 1u) == r) w += 1u << ((last & 1u) * 16u);
        sScan[sIdx(r, t)] = w;
    }
    rakeScan(ROWS, exclusive);
}

uint packedCount(uint word, uint d) { return (word >> ((d & 1u) * 16u)) & 0xFFFFu; }
#endif

#if RADIX_MODE == 1
// ---- hist (the first pass only: later passes' histograms are counted by the scatter before them)

void main() {
    uint n = state[RADIX_STATE_N], tiles = state[RADIX_STATE_TILES];
    uint tile = groupIndex();
    if (tile >= tiles) return;  // whole workgroup
    uint t = gl_LocalInvocationID.x;
    KEY keys[K];
    uint valid = loadRun(tile, n, keys);
    uint before[(K + 7u) / 8u], last;
    uint64_t counts = countRun(keys, valid, before, last);
    if ((pc.flags & RADIX_FLAG_COPY) != 0u) {
        uint first = tile * TILE + t * K;
        if (valid == K) {
            for (uint q = 0u; q < K / KEYS_PER_VEC4; ++q)
#if RADIX_WIDE
                keysDst4[first / 2u + q] = uvec4(keys[2u * q], keys[2u * q + 1u]);
#else
                keysDst4[first / 4u + q] = uvec4(keys[4u * q], keys[4u * q + 1u], keys[4u * q + 2u], keys[4u * q + 3u]);
#endif
            for (uint q = 0u; q < K / 4u; ++q) {
                uint i4 = first / 4u + q;
                valuesDst4[i4] = valuesSrc4[i4];
            }
        } else {
            for (uint j = 0u; j < valid; ++j) {
                keysDst[first + j] = keys[j];
                valuesDst[first + j] = valuesSrc[first + j];
            }
        }
    }
    scanCounts(counts, last, false);
    if (t < (1u << pc.bits)) hist[histAt(0u, t, tiles, tile)] = packedCount(sTotal[t >> 1u], t);
    if (t < MAX_BINS) hist[histAt(1u, t, tiles, tile)] = 0u;  // the first scatter counts into half 1
    lastTileScans(0u, tiles, 0u, (1u << pc.bits) * tiles);
}

#elif RADIX_MODE == 4 && !RADIX_REORDER
// ---- scatter, direct: each pair straight to its place (fewest memory operations: the choice on CPU devices).

shared uint sDigitBase[MAX_BINS];

void main() {
    uint n = state[RADIX_STATE_N], tiles = state[RADIX_STATE_TILES];
    uint tile = groupIndex();
    if (tile >= tiles) return;  // whole workgroup
    uint t = gl_LocalInvocationID.x;
    uint h = (pc.shift / RADIX_DIGIT_BITS) & 1u;
    if (t < MAX_BINS) {
        uint e = histAt(h, t, tiles, tile);
        uint base = t < (1u << pc.bits) ? hist[e] : 0u;
        sDigitBase[t] = base;
        sFirstTile[t] = base / TILE;
        hist[e] = 0u;  // this tile's column, read: zero for the pass after next to count into
    }
    clearNext();
    KEY keys[K];
    uint valid = loadRun(tile, n, keys);
    uint before[(K + 7u) / 8u], last;
    uint64_t counts = countRun(keys, valid, before, last);
    scanCounts(counts, last, true);  // its barriers also publish sDigitBase, sFirstTile and sNext
    uint dst[K];
    for (uint j = 0u; j < K; ++j) {
        uint d = digitOf(keys[j]);
        dst[j] = sDigitBase[d] + packedCount(sScan[sIdx(d >> 1u, t)], d) + ((before[j / 8u] >> (4u * (j % 8u))) & 0xFu);
        if (j < valid) countNext(keys[j], d, dst[j]);
    }
    uint first = tile * TILE + t * K;
    if (valid == K) {
        for (uint q = 0u; q < K / 4u; ++q) {
            uvec4 v = valuesSrc4[first / 4u + q];
            for (uint c = 0u; c < 4u; ++c) {
                uint j = 4u * q + c;
                keysDst[dst[j]] = keys[j];
                valuesDst[dst[j]] = v[c];
            }
        }
    } else {
        for (uint j = 0u; j < valid; ++j) {
            keysDst[dst[j]] = keys[j];
            valuesDst[dst[j]] = valuesSrc[first + j];
        }
    }
    flushNext(tiles, h ^ 1u);
}

#elif RADIX_MODE == 4
// ---- scatter: ranks the tile's pairs by digit (stable), reorders them through shared memory and writes
// them out in that order, so neighbouring invocations write neighbouring addresses (one run per digit).

shared uint sDigitBase[MAX_BINS];  // global position of the tile's first pair of each digit, minus its tile rank
shared uint sTileStart[MAX_BINS];  // tile rank of the first pair of each digit
shared uint sReorder[TILE];        // the tile's keys, then its values, in (digit, run order)

void main() {
    uint n = state[RADIX_STATE_N], tiles = state[RADIX_STATE_TILES];
    uint tile = groupIndex();
    if (tile >= tiles) return;  // whole workgroup
    uint t = gl_LocalInvocationID.x;
    uint bins = 1u << pc.bits;
    uint h = (pc.shift / RADIX_DIGIT_BITS) & 1u;
    if (t < MAX_BINS) {
        uint e = histAt(h, t, tiles, tile);
        sDigitBase[t] = t < bins ? hist[e] : 0u;
        hist[e] = 0u;  // this tile's column, read: zero for the pass after next to count into
    }
    clearNext();
    uint keys[K];
    uint valid = loadRun(tile, n, keys);
    uint first = tile * TILE + t * K;
    uint values[K];
    if (valid == K) {
        for (uint q = 0u; q < K / 4u; ++q) {
            uvec4 v = valuesSrc4[first / 4u + q];
            for (uint c = 0u; c < 4u; ++c) values[4u * q + c] = v[c];
        }
    } else {
        for (uint j = 0u; j < K; ++j) values[j] = j < valid ? valuesSrc[first + j] : 0u;
    }
    uint before[(K + 7u) / 8u], last;
    uint64_t counts = countRun(keys, valid, before, last);
    scanCounts(counts, last, true);  // its barriers also publish sDigitBase
    if (t < bins) {
        uint start = 0u;
        for (uint d = 0u; d < t; ++d) start += packedCount(sTotal[d >> 1u], d);
        sTileStart[t] = start;
        sFirstTile[t] = sDigitBase[t] / TILE;  // the digit's first output
        sDigitBase[t] -= start;
    }
    barrier();
    uint rank[K];
    for (uint j = 0u; j < K; ++j) {
        uint d = digitOf(keys[j]);
        rank[j] = sTileStart[d] + packedCount(sScan[sIdx(d >> 1u, t)], d) + ((before[j / 8u] >> (4u * (j % 8u))) & 0xFu);
        if (j < valid) sReorder[rank[j]] = keys[j];
    }
    barrier();
    uint inTile = min(n - tile * TILE, TILE);
    uint dst[K];
    for (uint j = 0u; j < K; ++j) {
        uint p = j * THREADS + t;
        if (p < inTile) {
            uint key = sReorder[p];
            uint d = digitOf(key);
            dst[j] = sDigitBase[d] + p;
            keysDst[dst[j]] = key;
            countNext(key, d, dst[j]);
        }
    }
    barrier();
    for (uint j = 0u; j < K; ++j)
        if (j < valid) sReorder[rank[j]] = values[j];
    barrier();
    for (uint j = 0u; j < K; ++j) {
        uint p = j * THREADS + t;
        if (p < inTile) valuesDst[dst[j]] = sReorder[p];
    }
    flushNext(tiles, h ^ 1u);
}
#endif
#endif
