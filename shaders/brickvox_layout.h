// brickvox_layout.h — the one buffer layout of the brickmap, shared by C++ and GLSL.
// C++ includes it through <brickvox/layout.h>; GLSL through
//   #extension GL_GOOGLE_include_directive : require
//   #extension GL_EXT_scalar_block_layout : require
//   #include "brickvox_layout.h"
// Buffers use scalar layout (vec3 = 12 bytes, 4-byte aligned) on both sides.
#ifndef BRICKVOX_LAYOUT_H
#define BRICKVOX_LAYOUT_H

#ifdef __cplusplus
#include <cstdint>
#include <cstddef>
#include <glm/vec3.hpp>
namespace bvx::layout {
using uint = std::uint32_t;
using vec3 = glm::vec3;
using uvec3 = glm::uvec3;
using ivec3 = glm::ivec3;
#define BVX_CONST inline constexpr
#else
#define BVX_CONST const
#endif

// No brick (an empty cell: Brickmap::findBrick, bvxLookupBrick).
BVX_CONST uint BVX_EMPTY = 0xFFFFFFFFu;
// A brick is BVX_BRICK_DIM^3 sub-cells; a sub-cell has edge cellSize / BVX_BRICK_DIM.
BVX_CONST uint BVX_BRICK_DIM = 4u;
BVX_CONST uint BVX_BRICK_CELLS = 64u;
// Vertices are snapped to a lattice of 2^BVX_LATTICE_BITS units per sub-cell edge; all
// overlap tests then run in exact integer arithmetic (identical on CPU and GPU).
BVX_CONST uint BVX_LATTICE_BITS = 8u;
BVX_CONST int BVX_LATTICE = 256;  // 1 << BVX_LATTICE_BITS
// Every test box is grown by this many lattice units on each side, which covers the
// snapping error (<= 0.625 units), so no cell that the float triangle touches is missed.
BVX_CONST int BVX_MARGIN = 1;
// Largest grid, in sub-cells per axis (16384 coarse cells). The raster works relative to each triangle piece's corner cell, so its int64
// products depend on the piece's extent (at most 4096 sub-cells), not on the grid's size.
BVX_CONST uint BVX_MAX_SUBCELLS_PER_AXIS = 65536u;
// Largest grid whose snap is not exact (a cell size that is not a power of two, or a snap anchor
// other than the world origin), in sub-cells per axis: the float snap's error stays within
// BVX_MARGIN for geometry within 2^20 lattice units (4096 sub-cells) of the anchor. With a
// power-of-two cell size anchored at the origin, p * scale is exact and any size up to the above works.
BVX_CONST uint BVX_MAX_SUBCELLS_INEXACT = 2048u;

// The sparse top level: a tree of 4x4x4 fan-out over the coarse cells. A level-k node covers 4^k
// cells per axis (level 1: a block of 4^3 cells); its 64-bit mask has bit bvxSubIndex(child) set
// for each child that holds geometry, and `child` is the index of its first child (level 1: the
// first brick; level k > 1: a node of level k - 1): child i of the mask, in bit order, is
// child + (set bits below i). The top is a dense grid of the level-L nodes themselves (topNodes,
// mask 0 where nothing is: one load per top cell, no index to follow), topDims = ceil(dims / 4^L),
// L = bvxTreeLevels(dims): the smallest L >= 1 with at most BVX_TOP_MAX top cells. `nodes` holds
// levels 1 .. L - 1 (none when L = 1), level 1 first, each level in key order.
// A cell's key orders cells as the tree does: top index, then one 6-bit digit per level (most
// significant first); bricks are numbered in key order.
BVX_CONST uint BVX_TOP_MAX = 16384u;
BVX_CONST uint BVX_MAX_TREE_LEVELS = 8u;
// The tracers jump over an empty box of 4^k cells (a tree node or an empty top cell) at once for
// k >= BVX_JUMP_MIN_LOG, and step through smaller ones cell by cell. 2 (16^3 cells): jumping empty
// 4^3 blocks as well was measured slower (the stadium at 256 and 2048: 0.87x and 0.90x; other
// models unchanged), a jump costing more than the few cell steps it saves.
BVX_CONST uint BVX_JUMP_MIN_LOG = 2u;
struct TreeNode {
    uint maskLo;  // children 0..31
    uint maskHi;  // children 32..63
    uint child;
};

// Coarse grid: cell (i,j,k) spans origin + cellSize * [i,i+1) x [j,j+1) x [k,k+1).
struct GridDesc {
    vec3 origin;
    float cellSize;
    uvec3 dims;
    uint pad;
};

// World-space triangle of this frame: its three vertices as given (not v0 and edges: a vertex
// shared by two triangles is then the same bits in both, which the watertight ray test needs).
struct TriRecord {
    vec3 v0;
    uint meshId;
    vec3 v1;
    uint primId;  // triangle index within its mesh
    vec3 v2;
    uint instanceId;
};

// A ray for the tracer: hits are accepted for t in [tmin, tmax].
struct Ray {
    vec3 origin;
    float tmin;
    vec3 dir;
    float tmax;
};

// Hit flags.
BVX_CONST uint BVX_HIT = 1u;      // a triangle was hit; t, tri, u, v, normal are valid
BVX_CONST uint BVX_CAPPED = 2u;   // traversal stopped at the step cap: neither hit nor miss
BVX_CONST uint BVX_INVALID = 4u;  // zero or non-finite direction / origin: reported as a miss

// Result of one ray. tri indexes Brickmap::triangles (mesh / primitive / instance ids there);
// (u, v) are barycentrics of v1 and v2; normal = normalize((v1 - v0) x (v2 - v0)), not flipped to face the ray.
struct Hit {
    float t;
    uint tri;
    float u;
    float v;
    vec3 normal;
    uint flags;
};

#ifdef __cplusplus
#define BVX_INL inline
#else
#define BVX_INL
#endif

// Linear index of coarse cell c: x fastest, then y, then z. (C++ callers that may exceed
// 2^32 cells use bvx::cellIndex64.)
BVX_INL uint bvxCellIndex(uvec3 c, uvec3 dims) { return c.x + dims.x * (c.y + dims.y * c.z); }
// Linear index of sub-cell s (each component 0..3) inside a brick: x fastest.
BVX_INL uint bvxSubIndex(uvec3 s) { return s.x + BVX_BRICK_DIM * (s.y + BVX_BRICK_DIM * s.z); }
BVX_INL uvec3 bvxSubCoord(uint i) { return uvec3(i & 3u, (i >> 2u) & 3u, (i >> 4u) & 3u); }

// Levels of the tree over a grid of `dims` cells, and its top grid.
BVX_INL uvec3 bvxTopDims(uvec3 dims, uint levels) {
    uint s = 2u * levels;
    return uvec3((dims.x + (1u << s) - 1u) >> s, (dims.y + (1u << s) - 1u) >> s, (dims.z + (1u << s) - 1u) >> s);
}
BVX_INL uint bvxTreeLevels(uvec3 dims) {
    uint levels = 1u;
    while (levels < BVX_MAX_TREE_LEVELS) {
        uvec3 t = bvxTopDims(dims, levels);
        if (t.x <= BVX_TOP_MAX && t.y <= BVX_TOP_MAX && t.z <= BVX_TOP_MAX && t.x * t.y <= BVX_TOP_MAX && t.x * t.y * t.z <= BVX_TOP_MAX) break;  // no overflow
        ++levels;
    }
    return levels;
}
// Cell keys are 64-bit: a grid's key space (top cells * 64^L, bvxKeySpace) follows its box, and a
// world-sized box at character-sized cells needs more than 32 bits (a 200 m x 20 m x 200 m box at
// 2^-5 m cells: 2^35). Every key is below 2^BVX_MAX_KEY_BITS (a grid of 16384^3 cells, the largest, needs 2^42).
// In GLSL the key functions need GL_EXT_shader_explicit_arithmetic_types_int64: define BVX_KEYS64
// before including this header to get them (the frame's shaders do; the tracer needs no keys).
BVX_CONST uint BVX_MAX_KEY_BITS = 48u;
#if defined(__cplusplus) || defined(BVX_KEYS64)
#ifdef __cplusplus
using uint64_t = std::uint64_t;
#endif
// Key of cell c: its top cell's index, then the child digit at each level (level L first).
BVX_INL uint64_t bvxCellKey(uvec3 c, uvec3 dims, uint levels) {
    uvec3 t = bvxTopDims(dims, levels);
    uint s = 2u * levels;
    uint64_t key = uint64_t(bvxCellIndex(uvec3(c.x >> s, c.y >> s, c.z >> s), t));
    for (uint k = levels; k > 0u; --k) {
        uint sh = 2u * (k - 1u);
        key = (key << 6u) | uint64_t(bvxSubIndex(uvec3((c.x >> sh) & 3u, (c.y >> sh) & 3u, (c.z >> sh) & 3u)));
    }
    return key;
}
// Cell of key `key` (the inverse of bvxCellKey).
BVX_INL uvec3 bvxKeyCell(uint64_t key, uvec3 dims, uint levels) {
    uvec3 c = uvec3(0u, 0u, 0u);
    for (uint k = 1u; k <= levels; ++k) {
        uvec3 d = bvxSubCoord(uint(key & 63u));
        uint sh = 2u * (k - 1u);
        c = uvec3(c.x | (d.x << sh), c.y | (d.y << sh), c.z | (d.z << sh));
        key >>= 6u;
    }
    uvec3 t = bvxTopDims(dims, levels);
    uint s = 2u * levels;
    uint top = uint(key);  // below BVX_TOP_MAX
    uvec3 tc = uvec3(top % t.x, (top / t.x) % t.y, top / (t.x * t.y));
    return uvec3(c.x | (tc.x << s), c.y | (tc.y << s), c.z | (tc.z << s));
}
#endif

#ifdef __cplusplus
// Keys a grid needs: top cells * 64^L (< 2^BVX_MAX_KEY_BITS for a valid grid).
inline std::uint64_t bvxKeySpace(uvec3 dims) {
    const uint levels = bvxTreeLevels(dims);
    const uvec3 t = bvxTopDims(dims, levels);
    return (std::uint64_t(t.x) * t.y * t.z) << (6u * levels);
}
inline bool operator==(const TreeNode& a, const TreeNode& b) { return a.maskLo == b.maskLo && a.maskHi == b.maskHi && a.child == b.child; }
static_assert(sizeof(TreeNode) == 12);
static_assert(sizeof(GridDesc) == 32 && offsetof(GridDesc, cellSize) == 12 && offsetof(GridDesc, dims) == 16);
static_assert(sizeof(TriRecord) == 48 && offsetof(TriRecord, v1) == 16 && offsetof(TriRecord, v2) == 32);
static_assert(offsetof(TriRecord, meshId) == 12 && offsetof(TriRecord, primId) == 28 && offsetof(TriRecord, instanceId) == 44);
static_assert(sizeof(Ray) == 32 && offsetof(Ray, dir) == 16 && offsetof(Ray, tmax) == 28);
static_assert(sizeof(Hit) == 32 && offsetof(Hit, normal) == 16 && offsetof(Hit, flags) == 28);
static_assert(BVX_LATTICE == (1 << BVX_LATTICE_BITS) && BVX_BRICK_CELLS == BVX_BRICK_DIM * BVX_BRICK_DIM * BVX_BRICK_DIM);
}  // namespace bvx::layout
#undef BVX_CONST
#undef BVX_INL
#endif
#endif
