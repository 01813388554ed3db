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

// Coarse cell value of an unoccupied cell in `cellBrick`.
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
// Largest grid, in sub-cells per axis: keeps lattice coordinates of clipped triangles
// below 2^20, so the plane test (a triple product) fits in int64.
BVX_CONST uint BVX_MAX_SUBCELLS_PER_AXIS = 2048u;

// Coarse grid: cell (i,j,k) spans origin + cellSize * [i,i+1) x [j,j+1) x [k,k+1).
struct GridDesc {
    vec3 origin;
    float cellSize;
    uvec3 dims;
    uint pad;
};

// World-space triangle of this frame: v0, v1 = v0 + e1, v2 = v0 + e2.
struct TriRecord {
    vec3 v0;
    uint meshId;
    vec3 e1;
    uint primId;  // triangle index within its mesh
    vec3 e2;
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
// (u, v) are barycentrics of v1 and v2; normal = normalize(e1 x e2), not flipped to face the ray.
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

#ifdef __cplusplus
static_assert(sizeof(GridDesc) == 32 && offsetof(GridDesc, cellSize) == 12 && offsetof(GridDesc, dims) == 16);
static_assert(sizeof(TriRecord) == 48 && offsetof(TriRecord, e1) == 16 && offsetof(TriRecord, e2) == 32);
static_assert(offsetof(TriRecord, meshId) == 12 && offsetof(TriRecord, primId) == 28 && offsetof(TriRecord, instanceId) == 44);
static_assert(sizeof(Ray) == 32 && offsetof(Ray, dir) == 16 && offsetof(Ray, tmax) == 28);
static_assert(sizeof(Hit) == 32 && offsetof(Hit, normal) == 16 && offsetof(Hit, flags) == 28);
static_assert(BVX_LATTICE == (1 << BVX_LATTICE_BITS) && BVX_BRICK_CELLS == BVX_BRICK_DIM * BVX_BRICK_DIM * BVX_BRICK_DIM);
}  // namespace bvx::layout
#undef BVX_CONST
#undef BVX_INL
#endif
#endif
