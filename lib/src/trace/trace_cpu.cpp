// Stage `trace` on the CPU: Amanatides–Woo 3D-DDA over the coarse cells, then over the 4x4x4
// sub-cells of an occupied cell's brick; triangle tests only in occupied sub-cells.
// Compiled with -ffp-contract=off: shaders/brickvox_trace.glsl repeats every formula in the same order.
//
// Robustness: every plane-crossing t is computed from an integer fine-lattice index by one formula,
// crossT(a, j) = (j * h - o_a) * inv_a, so coarse and fine walks agree on each crossing and the
// crossings along an axis are monotone; each step moves one index one cell in its direction, so
// a walk ends after at most 4 * (dims.x + dims.y + dims.z) sub-cell steps. Where rounding puts a
// ray a hair into the wrong cell, the build's margin (every sub-cell lists triangles up to ~0.15%
// of a sub-cell outside it) and the acceptance epsilon cover it.
#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <thread>
#include <vector>

#include "brickvox/trace.h"
#include "core/parallel.h"
#include "trace/intersect.h"

namespace bvx {

namespace {

using detail::intersectTriangle;

constexpr float kInf = INFINITY;

// Per-ray walk state shared by the coarse and fine levels.
struct Walk {
    float o[3];    // ray origin relative to the grid origin
    float d[3];    // direction
    float inv[3];  // 1 / d, 0 on an axis the ray does not move along
    int step[3];   // +1, -1 or 0
    float h;       // sub-cell edge
    float invH;    // 4 / cellSize (the shader gets this value from the host: no division there)
    int fineDims[3];
    float t0, t1;  // the part of [tmin, tmax] inside the grid box
    float eps;

    // t at which the ray crosses fine lattice plane j (0..4*dims) of axis a.
    float crossT(int a, int j) const { return (float(j) * h - o[a]) * inv[a]; }
    // t of the next crossing of axis a out of fine cell g (in the step direction).
    float exitT(int a, int g) const { return step[a] == 0 ? kInf : crossT(a, g + (step[a] > 0 ? 1 : 0)); }
    float entryT(int a, int g) const { return step[a] == 0 ? -kInf : crossT(a, g + (step[a] > 0 ? 0 : 1)); }

    // Fine cell index along a at t, clamped to [lo, hi] and made consistent with crossT: the cell
    // whose [entryT, exitT] holds t (at most one correction each way).
    int fineAt(int a, float t, int lo, int hi) const {
        const float p = step[a] == 0 ? o[a] : o[a] + t * d[a];
        float f = std::floor(p * invH);
        int g = f < float(lo) ? lo : f > float(hi) ? hi : int(f);
        if (step[a] == 0) return g;
        if (entryT(a, g) > t && g - step[a] >= lo && g - step[a] <= hi) g -= step[a];
        else if (exitT(a, g) < t && g + step[a] >= lo && g + step[a] <= hi) g += step[a];
        return g;
    }
};

// Axis of the smallest of three t values; ties go to the lower axis (same rule in the shader).
inline int argMin3(const float t[3]) {
    if (t[0] <= t[1] && t[0] <= t[2]) return 0;
    return t[1] <= t[2] ? 1 : 2;
}
inline float min3(const float t[3]) { return std::min(t[0], std::min(t[1], t[2])); }

// Sets up the walk; false when the ray misses the grid box within [tmin, tmax].
bool setupWalk(const GridDesc& g, const Ray& r, Walk& w) {
    w.h = g.cellSize * 0.25f;
    w.invH = 4.0f / g.cellSize;
    w.t0 = r.tmin;
    w.t1 = r.tmax;
    for (int a = 0; a < 3; ++a) {
        w.o[a] = r.origin[a] - g.origin[a];
        w.d[a] = r.dir[a];
        w.fineDims[a] = int(g.dims[a] * 4u);
        const float inv = 1.0f / r.dir[a];
        if (r.dir[a] != 0.0f && std::isfinite(inv)) {
            w.inv[a] = inv;
            w.step[a] = r.dir[a] > 0.0f ? 1 : -1;
            float lo = w.crossT(a, 0), hi = w.crossT(a, w.fineDims[a]);
            if (w.step[a] < 0) std::swap(lo, hi);
            w.t0 = std::max(w.t0, lo);
            w.t1 = std::min(w.t1, hi);
        } else {
            w.inv[a] = 0.0f;
            w.step[a] = 0;
            if (w.o[a] < 0.0f || w.o[a] > float(w.fineDims[a]) * w.h) return false;
        }
    }
    w.eps = traceEpsilon(g, r);
    return w.t0 <= w.t1;
}

// Cell lookups along one ray: a walk down the tree from the top, or, while the ray stays in one
// block (level-1 node), that block's mask alone (the shader does the same).
class TreeWalk {
public:
    explicit TreeWalk(const Brickmap& m)
        : mMap(m), mLevels(int(layout::bvxTreeLevels(m.grid.dims))), mTop(layout::bvxTopDims(m.grid.dims, std::uint32_t(mLevels))) {}

    // The brick of cell c, or kEmpty with emptyLog = log4 of the edge (in cells) of the aligned
    // empty box around c the walk found (0: only the cell is known to be empty).
    std::uint32_t find(const int c[3], int& emptyLog) {
        emptyLog = 0;
        if (!(mBlock[0] == c[0] >> 2 && mBlock[1] == c[1] >> 2 && mBlock[2] == c[2] >> 2)) {
            mBlock[0] = -1;
            const int s = 2 * mLevels;
            std::uint32_t n = mMap.topNodes[layout::bvxCellIndex(layout::uvec3(c[0] >> s, c[1] >> s, c[2] >> s), mTop)];
            if (n == kEmpty) {
                emptyLog = mLevels;
                return kEmpty;
            }
            for (int k = mLevels; k > 1; --k) {
                const int sh = 2 * (k - 1);
                n = child(n, layout::bvxSubIndex(layout::uvec3(c[0] >> sh & 3, c[1] >> sh & 3, c[2] >> sh & 3)));
                if (n == kEmpty) {
                    emptyLog = k - 1;
                    return kEmpty;
                }
            }
            mNode = n;
            for (int a = 0; a < 3; ++a) mBlock[a] = c[a] >> 2;
        }
        return child(mNode, layout::bvxSubIndex(layout::uvec3(c[0] & 3, c[1] & 3, c[2] & 3)));
    }

private:
    std::uint32_t child(std::uint32_t n, std::uint32_t digit) const {
        const TreeNode& node = mMap.nodes[n];
        const std::uint64_t mask = std::uint64_t(node.maskLo) | std::uint64_t(node.maskHi) << 32;
        if (!(mask >> digit & 1)) return kEmpty;
        return node.child + std::uint32_t(std::popcount(mask & ((std::uint64_t(1) << digit) - 1)));
    }

    const Brickmap& mMap;
    int mLevels;
    layout::uvec3 mTop;
    int mBlock[3] = {-1, -1, -1};
    std::uint32_t mNode = 0;
};

struct RayResult {
    Hit hit;
    RayCost cost;
};

class Tracer {
public:
    Tracer(const Brickmap& m, const TraceOptions& o) : mMap(m), mOpt(o) {}

    RayResult trace(const Ray& r) const {
        RayResult res{detail::missHit(0), {}};
        if (detail::rayInvalid(r)) {
            res.hit.flags = kInvalid;
            return res;
        }
        Walk w;
        if (mMap.topNodes.empty() || !setupWalk(mMap.grid, r, w)) return res;
        const GridDesc& g = mMap.grid;
        int c[3], fine[3];
        float tMaxC[3];
        for (int a = 0; a < 3; ++a) {
            fine[a] = w.fineAt(a, w.t0, 0, w.fineDims[a] - 1);
            c[a] = fine[a] >> 2;
            tMaxC[a] = w.exitT(a, 4 * c[a] + (w.step[a] < 0 ? 0 : 3));
        }
        float tCur = w.t0;
        std::uint32_t steps = 0;
        TreeWalk tree(mMap);
        const int maxIter = int(g.dims.x + g.dims.y + g.dims.z) + 3;  // cells on any axis-monotone path
        for (int it = 0; it < maxIter; ++it) {
            if (mOpt.maxSteps && steps >= mOpt.maxSteps) {
                res.hit.flags = kCapped;
                return res;
            }
            ++steps;
            ++res.cost.cells;
            int emptyLog = 0;
            const std::uint32_t b = tree.find(c, emptyLog);
            if (b != kEmpty) {
                const Outcome out = walkBrick(r, w, b, c, tCur, steps, res);
                if (out != Outcome::Continue) return res;
            }
            if (emptyLog == 0) {  // one cell ahead
                const float tCellExit = min3(tMaxC);
                if (tCellExit >= w.t1) return res;
                const int a = argMin3(tMaxC);
                c[a] += w.step[a];
                if (c[a] < 0 || c[a] >= int(g.dims[a])) return res;
                tCur = std::max(tCur, tCellExit);
                tMaxC[a] = w.exitT(a, 4 * c[a] + (w.step[a] < 0 ? 0 : 3));
                continue;
            }
            // Past the empty box of 4^emptyLog cells around c: out through its nearest exit face,
            // the other axes' cells at that t (within the box, never behind the current ones).
            const int sh = 2 * emptyLog;
            int lo[3], hi[3];
            float tBox[3];
            for (int a = 0; a < 3; ++a) {
                lo[a] = c[a] >> sh << sh;
                hi[a] = std::min(lo[a] + (1 << sh) - 1, int(g.dims[a]) - 1);
                tBox[a] = w.exitT(a, 4 * (w.step[a] < 0 ? lo[a] : hi[a]) + (w.step[a] < 0 ? 0 : 3));
            }
            const float tExit = min3(tBox);
            if (tExit >= w.t1) return res;
            const int x = argMin3(tBox);
            for (int a = 0; a < 3; ++a) {
                if (a == x || w.step[a] == 0) continue;
                const int v = w.fineAt(a, tExit, 4 * lo[a], 4 * hi[a] + 3) >> 2;
                c[a] = w.step[a] > 0 ? std::max(c[a], v) : std::min(c[a], v);
            }
            c[x] = w.step[x] > 0 ? hi[x] + 1 : lo[x] - 1;
            if (c[x] < 0 || c[x] >= int(g.dims[x])) return res;
            tCur = std::max(tCur, tExit);
            for (int a = 0; a < 3; ++a) tMaxC[a] = w.exitT(a, 4 * c[a] + (w.step[a] < 0 ? 0 : 3));
        }
        return res;
    }

private:
    enum class Outcome { Continue, Done };

    // Walks the sub-cells of brick b (coarse cell c) from tCur. Done: hit, capped or the ray ended.
    Outcome walkBrick(const Ray& r, const Walk& w, std::uint32_t b, const int c[3], float tCur, std::uint32_t& steps,
                      RayResult& res) const {
        const std::uint64_t mask = mMap.brickMask[b];
        int f[3];
        float tMaxF[3];
        for (int a = 0; a < 3; ++a) {
            f[a] = w.fineAt(a, tCur, 4 * c[a], 4 * c[a] + 3);
            tMaxF[a] = w.exitT(a, f[a]);
        }
        float tSub = tCur;
        for (int it = 0; it < 12; ++it) {  // at most 4 + 3 + 3 sub-cells on a monotone path
            if (mOpt.maxSteps && steps >= mOpt.maxSteps) {
                res.hit.flags = kCapped;
                return Outcome::Done;
            }
            ++steps;
            ++res.cost.subCells;
            const float tSubExit = min3(tMaxF);
            const std::uint32_t s = layout::bvxSubIndex(layout::uvec3(f[0] - 4 * c[0], f[1] - 4 * c[1], f[2] - 4 * c[2]));
            if (mask >> s & 1u) {
                if (testSubCell(r, b * kBrickCells + s, tSub - w.eps, tSubExit + w.eps, res)) return Outcome::Done;
            }
            if (tSubExit >= w.t1) return Outcome::Done;
            const int a = argMin3(tMaxF);
            f[a] += w.step[a];
            if (f[a] < 4 * c[a] || f[a] > 4 * c[a] + 3) return Outcome::Continue;
            tSub = std::max(tSub, tSubExit);
            tMaxF[a] = w.exitT(a, f[a]);
        }
        return Outcome::Continue;
    }

    // Tests the triangles of sub-cell `sub`; true when a hit was accepted (written to res).
    bool testSubCell(const Ray& r, std::uint64_t sub, float lo, float hi, RayResult& res) const {
        const Brickmap::ListRange list = mMap.subCellList(std::size_t(sub / layout::BVX_BRICK_CELLS), std::uint32_t(sub % layout::BVX_BRICK_CELLS));
        const std::uint32_t begin = list.first, end = list.last;
        const float o[3] = {r.origin.x, r.origin.y, r.origin.z}, d[3] = {r.dir.x, r.dir.y, r.dir.z};
        float bestT = kInf, bestU = 0, bestV = 0;
        std::uint32_t best = kNoTriangle;
        for (std::uint32_t i = begin; i < end; ++i) {
            const std::uint32_t tri = mMap.brickTris[i];
            ++res.cost.triangleTests;
            float t, u, v;
            if (!intersectTriangle(mMap.triangles[tri], o, d, t, u, v)) continue;
            if (!(t >= r.tmin && t <= r.tmax)) continue;
            if (mOpt.anyHit) {
                best = tri, bestT = t, bestU = u, bestV = v;
                break;
            }
            if (t < lo || t > hi || !(t < bestT)) continue;
            best = tri, bestT = t, bestU = u, bestV = v;
        }
        if (best == kNoTriangle) return false;
        res.hit.t = bestT;
        res.hit.tri = best;
        res.hit.u = bestU;
        res.hit.v = bestV;
        res.hit.normal = detail::triangleNormal(mMap.triangles[best]);
        res.hit.flags = kHit;
        return true;
    }

    const Brickmap& mMap;
    const TraceOptions& mOpt;
};

constexpr std::size_t kBlock = 256;  // rays per work item

template <typename Fn>
void forRayBlocks(std::size_t n, unsigned threads, Fn&& fn) {
    const std::size_t blocks = (n + kBlock - 1) / kBlock;
    const unsigned nt = unsigned(std::min<std::size_t>(detail::resolveThreads(threads), blocks));
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
        for (std::size_t b; (b = next.fetch_add(1)) < blocks;) fn(b * kBlock, std::min(n, (b + 1) * kBlock));
    };
    if (nt <= 1) {
        worker();
        return;
    }
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < nt; ++t) pool.emplace_back(worker);
    for (auto& th : pool) th.join();
}

}  // namespace

float traceEpsilon(const GridDesc& g, const Ray& r) {
    auto maxAbs = [](const glm::vec3& v) { return std::max(std::fabs(v.x), std::max(std::fabs(v.y), std::fabs(v.z))); };
    const float extent = float(std::max(g.dims.x, std::max(g.dims.y, g.dims.z))) * g.cellSize;
    const float scale = std::max(maxAbs(r.origin), maxAbs(g.origin) + extent);
    const float pos = g.cellSize * (0.25f / 1024.0f) + scale * (1.0f / 1048576.0f);
    return pos / maxAbs(r.dir);
}

void traceRays(const Brickmap& map, std::span<const Ray> rays, std::span<Hit> out, const TraceOptions& options,
               TraceStats* stats, std::span<RayCost> costs) {
    const std::size_t n = std::min(rays.size(), out.size());
    const bool keepCosts = costs.size() >= n;
    std::vector<RayCost> local;
    if (!keepCosts && stats) local.resize(n);
    std::span<RayCost> cost = keepCosts ? costs : std::span<RayCost>(local);
    const Tracer tracer(map, options);
    forRayBlocks(n, options.threads, [&](std::size_t lo, std::size_t hi) {
        for (std::size_t i = lo; i < hi; ++i) {
            RayResult r = tracer.trace(rays[i]);
            out[i] = r.hit;
            if (!cost.empty()) cost[i] = r.cost;
        }
    });
    if (stats) accumulateTraceStats(out.first(n), cost, *stats);
}

void accumulateTraceStats(std::span<const Hit> hits, std::span<const RayCost> costs, TraceStats& s) {
    s.rays += hits.size();
    for (const Hit& h : hits) {
        s.hits += (h.flags & kHit) ? 1 : 0;
        s.capped += (h.flags & kCapped) ? 1 : 0;
        s.invalid += (h.flags & kInvalid) ? 1 : 0;
    }
    for (const RayCost& c : costs) {
        s.cellsVisited += c.cells;
        s.subCellsVisited += c.subCells;
        s.triangleTests += c.triangleTests;
    }
}

void traceRaysBruteForce(const Brickmap& map, std::span<const Ray> rays, std::span<Hit> out, const TraceOptions& options) {
    const std::size_t n = std::min(rays.size(), out.size());
    forRayBlocks(n, options.threads, [&](std::size_t lo, std::size_t hi) {
        for (std::size_t i = lo; i < hi; ++i) {
            const Ray& r = rays[i];
            Hit h = detail::missHit(detail::rayInvalid(r) ? kInvalid : 0);
            if (h.flags == 0) {
                const float o[3] = {r.origin.x, r.origin.y, r.origin.z}, d[3] = {r.dir.x, r.dir.y, r.dir.z};
                for (std::uint32_t k = 0; k < map.triangles.size(); ++k) {
                    float t, u, v;
                    if (!detail::intersectTriangle(map.triangles[k], o, d, t, u, v)) continue;
                    if (!(t >= r.tmin && t <= r.tmax) || !(t < h.t)) continue;
                    h.t = t, h.tri = k, h.u = u, h.v = v, h.flags = kHit;
                    if (options.anyHit) break;
                }
                if (h.flags & kHit) h.normal = detail::triangleNormal(map.triangles[h.tri]);
            }
            out[i] = h;
        }
    });
}

}  // namespace bvx
