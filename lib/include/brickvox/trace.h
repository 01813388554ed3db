// The 3D-DDA tracer over a brickmap: closest-hit and any-hit queries (CPU reference).
#pragma once
#include <cstdint>
#include <span>

#include <glm/vec3.hpp>

#include "brickvox/brickmap.h"
#include "brickvox/layout.h"

namespace bvx {

using layout::Hit;
using layout::Ray;
inline constexpr std::uint32_t kHit = layout::BVX_HIT;
inline constexpr std::uint32_t kCapped = layout::BVX_CAPPED;
inline constexpr std::uint32_t kInvalid = layout::BVX_INVALID;

struct TraceOptions {
    bool anyHit = false;         // stop at the first accepted hit (shadow / occlusion rays)
    std::uint32_t maxSteps = 0;  // cap on coarse cells + sub-cells visited per ray; 0 = no cap
};

// Totals over a batch of rays.
struct TraceStats {
    std::uint64_t rays = 0, hits = 0, capped = 0, invalid = 0;
    std::uint64_t cellsVisited = 0, subCellsVisited = 0, triangleTests = 0;
};
