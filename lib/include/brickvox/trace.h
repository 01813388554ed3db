// The 3D-DDA tracer over a brickmap: closest-hit and any-hit queries (CPU reference), a pinhole
// camera, and the brute-force oracle the tests and `brickvox trace --check` compare against.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "brickvox/brickmap.h"
#include "brickvox/grid.h"
#include "brickvox/layout.h"

namespace bvx {

using layout::Hit;
using layout::Ray;
inline constexpr std::uint32_t kHit = layout::BVX_HIT;
inline constexpr std::uint32_t kCapped = layout::BVX_CAPPED;
inline constexpr std::uint32_t kInvalid = layout::BVX_INVALID;
// Hit::tri of a ray without a hit (miss, capped or invalid); Hit::t is then +infinity.
inline constexpr std::uint32_t kNoTriangle = 0xFFFFFFFFu;

struct TraceOptions {
    bool anyHit = false;         // stop at the first accepted hit (shadow / occlusion rays)
    // Cap on the work of one ray: coarse cells + sub-cells visited + triangles tested (RayCost's
    // cells + subCells + triangleTests); 0 = no cap. Triangle tests count so that a list of many
    // coincident triangles is bounded too, not only the walk.
    std::uint32_t maxSteps = 0;
    unsigned threads = 0;        // CPU worker threads; 0 = hardware concurrency (results do not depend on it)
};

// Totals over a batch of rays.
struct TraceStats {
    std::uint64_t rays = 0, hits = 0, capped = 0, invalid = 0;
    std::uint64_t cellsVisited = 0, subCellsVisited = 0, triangleTests = 0;
};

// Traversal cost of one ray (the heat map): coarse cells and brick sub-cells entered, triangle
// tests run. Same 16-byte record on the GPU (uvec4, last word 0).
struct RayCost {
    std::uint32_t cells = 0, subCells = 0, triangleTests = 0, pad = 0;
};

// Traces `rays` through `map`, writing out[i] for rays[i].
// Closest hit (default): the DDA walks the coarse cells the ray crosses inside the grid box,
// skips cells without a brick, walks the brick's sub-cells, skips unset mask bits, tests the
// triangles listed in an occupied sub-cell and accepts a hit only if tmin <= t <= tmax and t lies in
// that sub-cell's t-range widened by traceEpsilon(); the closest accepted hit in the first
// sub-cell that has one is the answer (exact, because the brickmap is conservative).
// anyHit: the first hit with tmin <= t <= tmax ends the ray (not necessarily the closest).
// A ray whose origin or direction is non-finite, whose direction is zero (or so small that 1/d
// overflows on every axis), or whose tmin/tmax is NaN gets flags = kInvalid (a miss). A triangle
// whose test overflows float for a ray (a huge direction or origin: an infinite determinant or
// distance) is not hit by it, in the tracer and the oracle alike. A ray that
// reaches options.maxSteps (cells + sub-cells + triangle tests) gets kCapped, never a silent miss. Hits beyond the grid are not found:
// triangles are listed only where they lie inside the grid.
// Preconditions, checked (InvalidArgument, nothing written): out.size() >= rays.size(); `costs`
// empty or costs.size() >= rays.size(). Not checked: `map` is a complete build result.
// Deterministic: hits and stats do not depend on options.threads. `costs`, when not empty,
// receives the per-ray cost.
// Thread safety: reads `map` and `rays` only and keeps no state: several threads may trace one map
// at once, each call with its own worker threads (options.threads); likewise traceRaysBruteForce.
Status traceRays(const Brickmap& map, std::span<const Ray> rays, std::span<Hit> out, const TraceOptions& options,
               TraceStats* stats = nullptr, std::span<RayCost> costs = {});

// The acceptance epsilon, in units of t, for `ray` on `grid`: a hit is accepted in a sub-cell whose
// t-range is [t0, t1] when t0 - eps <= t <= t1 + eps, with
//   eps = (subCellSize / 1024 + 2^-20 * scale) / max|dir_i|,
//   scale = max(max|origin_i|, max|grid.origin_i| + max(dims) * cellSize)
// (a thousandth of a sub-cell, plus float rounding of the coordinates involved). Two triangles hit
// within eps of each other may swap: a closest hit is exact to within 2 * eps in t.
float traceEpsilon(const GridDesc& grid, const Ray& ray);

// The oracle: the watertight triangle test against every triangle of map.triangles (the tracer's own
// intersection routine, so both agree bit for bit on each triangle), closest in [tmin, tmax], or
// any with options.anyHit. Lowest triangle index wins exact ties. Same kInvalid rule as traceRays;
// options.maxSteps is ignored. Multi-threaded, deterministic. Same checked preconditions as traceRays.
Status traceRaysBruteForce(const Brickmap& map, std::span<const Ray> rays, std::span<Hit> out, const TraceOptions& options);

// Sums the per-ray flags of `hits` (rays, hits, capped, invalid) and `costs` (if not empty) into `stats`.
void accumulateTraceStats(std::span<const Hit> hits, std::span<const RayCost> costs, TraceStats& stats);

// A pinhole camera. `up` need not be orthogonal to the view direction but must not be parallel to it.
struct Camera {
    glm::vec3 eye{0.0f, 0.0f, 5.0f};
    glm::vec3 target{0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float fovYDegrees = 45.0f;  // vertical field of view
};

// One ray per pixel through the pixel centre, row-major from the top-left pixel; directions are
// normalized (t is distance), tmin = 0, tmax = +inf. Degenerate cameras (eye == target, up parallel
// to the view direction, fov outside (0, 180)) give rays with a zero direction, which trace as kInvalid.
std::vector<Ray> generatePrimaryRays(const Camera& camera, std::uint32_t width, std::uint32_t height);

// A camera that frames `bounds` (its bounding sphere fits the narrower field of view for
// `aspect` = width / height), looking at the centre from the front-right-above, y up.
// Empty bounds give the default Camera.
Camera defaultCamera(const Bounds& bounds, float aspect = 1.0f);

}  // namespace bvx
