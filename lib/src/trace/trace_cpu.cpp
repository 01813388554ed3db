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
#include <cstring>
#include <mutex>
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
    mutable detail::RayShear shear;  // of the triangle test, set at the first one (a ray that meets no
    mutable bool sheared = false;    // occupied sub-cell never pays for it)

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

inline float maxAbs(const glm::vec3& v) { return std::max(std::fabs(v.x), std::max(std::fabs(v.y), std::fabs(v.z))); }

// traceEpsilon's terms that depend on the grid only, computed once per map (the same floats as
// computed per ray: the result is bit-identical).
struct EpsilonTerms {
    float gridScale;  // max|grid.origin_i| + max(dims) * cellSize
    float subTerm;    // subCellSize / 1024
    explicit EpsilonTerms(const GridDesc& g)
        : gridScale(maxAbs(g.origin) + float(std::max(g.dims.x, std::max(g.dims.y, g.dims.z))) * g.cellSize),
          subTerm(g.cellSize * (0.25f / 1024.0f)) {}
    float of(const Ray& r) const { return (subTerm + std::max(maxAbs(r.origin), gridScale) * (1.0f / 1048576.0f)) / maxAbs(r.dir); }
};

// Sets up the walk; false when the ray misses the grid box within [tmin, tmax].
// `rinv` = 1 / r.dir per axis.
[[gnu::always_inline]] inline bool setupWalk(const GridDesc& g, const EpsilonTerms& e, const Ray& r, const float rinv[3], Walk& w) {
    w.h = g.cellSize * 0.25f;
    w.invH = 4.0f / g.cellSize;
    w.t0 = r.tmin;
    w.t1 = r.tmax;
    for (int a = 0; a < 3; ++a) {
        w.o[a] = r.origin[a] - g.origin[a];
        w.d[a] = r.dir[a];
        w.fineDims[a] = int(g.dims[a] * 4u);
        const float inv = rinv[a];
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
    w.eps = e.of(r);
    w.sheared = false;
    return w.t0 <= w.t1;
}

// A node's 64-bit child mask: maskLo and maskHi are adjacent words, low first (one load on a
// little-endian host; assembled from the two words elsewhere).
inline std::uint64_t nodeMask(const TreeNode& n) {
    if constexpr (std::endian::native == std::endian::little) {
        std::uint64_t m;
        std::memcpy(&m, &n.maskLo, sizeof m);
        return m;
    }
    return std::uint64_t(n.maskLo) | std::uint64_t(n.maskHi) << 32;
}
static_assert(offsetof(TreeNode, maskHi) == offsetof(TreeNode, maskLo) + 4);

// The block (level-1 node) of a cell, as the walk caches it: its mask and first brick (mask 0:
// no block there), or, when the cell lies in an empty box of at least 4^BVX_JUMP_MIN_LOG cells
// (an empty tree node or top cell), emptyLog = log4 of that box's edge in cells (the walk jumps it).
struct BlockLookup {
    std::uint64_t mask = 0;
    std::uint32_t child = 0;
    int emptyLog = 0;
};

// The walk down the tree to the block of cell (cx, cy, cz), by value (no pointer into the walk's
// state, which then stays in registers).
[[gnu::always_inline]] inline BlockLookup lookupBlock(const Brickmap& m, int levels, layout::uvec3 topDims, int cx, int cy, int cz) {
    BlockLookup r;
    const int c[3] = {cx, cy, cz};
    const int s = 2 * levels;
    const TreeNode& top = m.topNodes[layout::bvxCellIndex(layout::uvec3(c[0] >> s, c[1] >> s, c[2] >> s), topDims)];
    std::uint64_t mask = nodeMask(top);
    std::uint32_t first = top.child;
    int k = levels;
    constexpr int kJump = int(layout::BVX_JUMP_MIN_LOG);
    if (mask == 0 && k >= kJump) {  // a whole empty top cell: a box of 4^L cells
        r.emptyLog = k;
        return r;
    }
    for (; k > 1; --k) {  // down to the block: the level-(k-1) child
        const int sh = 2 * (k - 1);
        const std::uint32_t digit = layout::bvxSubIndex(layout::uvec3(c[0] >> sh & 3, c[1] >> sh & 3, c[2] >> sh & 3));
        if (!(mask >> digit & 1)) {  // no node at level k - 1: an empty box of 4^(k-1) cells
            if (k - 1 >= kJump) r.emptyLog = k - 1;
            return r;  // (a smaller empty box: mask 0, stepped through cell by cell)
        }
        const TreeNode& n = m.nodes[first + std::uint32_t(std::popcount(mask & ((std::uint64_t(1) << digit) - 1)))];
        mask = nodeMask(n);
        first = n.child;
    }
    r.mask = mask;
    r.child = first;
    return r;
}

struct RayResult {
    Hit hit;
    RayCost cost;
};

class Tracer {
public:
    Tracer(const Brickmap& m, const TraceOptions& o)
        : mMap(m),
          mOpt(o),
          mLevels(int(layout::bvxTreeLevels(m.grid.dims))),
          mTopDims(layout::bvxTopDims(m.grid.dims, std::uint32_t(mLevels))),
          mEps(m.grid),
          mCap(o.maxSteps ? o.maxSteps : ~std::uint32_t(0)) {}

    [[gnu::always_inline]] RayResult trace(const Ray& r) const { return mLevels == 1 ? walk<false>(r) : walk<true>(r); }

private:
    // The walk, compiled twice: Deep = false for one tree level (the top cells are the blocks:
    // one load per cell, as a dense grid's), Deep = true for the cached block and the jumps.
    template <bool Deep>
    [[gnu::always_inline]] RayResult walk(const Ray& r) const {
        RayResult res{detail::missHit(0), {}};
        const float inv[3] = {1.0f / r.dir.x, 1.0f / r.dir.y, 1.0f / r.dir.z};  // once, for the check and the walk
        if (detail::rayInvalid(r, inv)) {
            res.hit.flags = kInvalid;
            return res;
        }
        Walk w;
        if (mMap.topNodes.empty() || !setupWalk(mMap.grid, mEps, r, inv, w)) return res;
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
        // Cell lookups: the cached block's mask and first brick while the ray stays in it (the
        // shader does the same).
        const int levels = mLevels;
        const layout::uvec3 topDims = mTopDims;
        // Deeper trees: the cell's digit in its block is kept up to date step by step, and the
        // block is looked up again only when a step leaves it.
        bool inBlock = false;
        std::uint64_t blockMask = 0;
        std::uint32_t blockChild = 0, digit = 0, digitStep[3];
        int blockEdge[3];  // c & 3 just past a block boundary in the step direction
        for (int a = 0; a < 3; ++a) {
            digitStep[a] = w.step[a] > 0 ? 1u << 2 * a : 0u - (1u << 2 * a);
            blockEdge[a] = w.step[a] > 0 ? 0 : 3;
        }
        const int maxIter = int(g.dims.x + g.dims.y + g.dims.z) + 3;  // cells on any axis-monotone path
        for (int it = 0; it < maxIter; ++it) {
            if (steps >= mCap) {
                res.hit.flags = kCapped;
                return res;
            }
            ++steps;
            ++res.cost.cells;
            int emptyLog = 0;
            if constexpr (!Deep) {  // the top cells are the blocks: one load, as a dense grid's (no branch on block changes)
                const TreeNode& n = mMap.topNodes[layout::bvxCellIndex(layout::uvec3(c[0] >> 2, c[1] >> 2, c[2] >> 2), topDims)];
                blockMask = nodeMask(n);
                blockChild = n.child;
                digit = layout::bvxSubIndex(layout::uvec3(c[0] & 3, c[1] & 3, c[2] & 3));
                if (layout::BVX_JUMP_MIN_LOG <= 1 && blockMask == 0) emptyLog = 1;  // an empty block
            } else if (!inBlock) {
                const BlockLookup l = lookupBlock(mMap, levels, topDims, c[0], c[1], c[2]);
                emptyLog = l.emptyLog;
                blockMask = l.mask;
                blockChild = l.child;
                digit = layout::bvxSubIndex(layout::uvec3(c[0] & 3, c[1] & 3, c[2] & 3));
                inBlock = emptyLog == 0;
            }
            if (blockMask >> digit & 1) {
                const std::uint32_t b = blockChild + std::uint32_t(std::popcount(blockMask & ((std::uint64_t(1) << digit) - 1)));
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
                // Branch-free (block changes are frequent and unpredictable): the digit moves with
                // the cell, and a step out of the block calls for a lookup.
                if constexpr (Deep) {
                    digit += digitStep[a];
                    inBlock = inBlock && (c[a] & 3) != blockEdge[a];
                }
                continue;
            }
            const Jump j = jumpBox(w, emptyLog, c[0], c[1], c[2], tCur);
            if (!j.ok) return res;
            for (int a = 0; a < 3; ++a) {
                c[a] = j.c[a];
                tMaxC[a] = j.tMaxC[a];
            }
            tCur = j.tCur;
        }
        return res;
    }

private:
    enum class Outcome { Continue, Done };

    // Past the empty box of 4^emptyLog cells around c (emptyLog >= BVX_JUMP_MIN_LOG): out through its nearest exit face,
    // the other axes' cells at that t (within the box, never behind the current ones); not ok when
    // the ray leaves the grid or ends first. The state goes in and out by value (kept in registers).
    struct Jump {
        int c[3];
        float tMaxC[3];
        float tCur;
        bool ok;
    };
    [[gnu::always_inline]] Jump jumpBox(const Walk& w, int emptyLog, int cx, int cy, int cz, float tCur) const {
        const GridDesc& g = mMap.grid;
        Jump j{{cx, cy, cz}, {}, tCur, false};
        int* c = j.c;
        const int sh = 2 * emptyLog;
        int lo[3], hi[3];
        float tBox[3];
        for (int a = 0; a < 3; ++a) {
            lo[a] = c[a] >> sh << sh;
            hi[a] = std::min(lo[a] + (1 << sh) - 1, int(g.dims[a]) - 1);
            tBox[a] = w.exitT(a, 4 * (w.step[a] < 0 ? lo[a] : hi[a]) + (w.step[a] < 0 ? 0 : 3));
        }
        const float tExit = min3(tBox);
        if (tExit >= w.t1) return j;
        const int x = argMin3(tBox);
        for (int a = 0; a < 3; ++a) {
            if (a == x || w.step[a] == 0) continue;
            const int v = w.fineAt(a, tExit, 4 * lo[a], 4 * hi[a] + 3) >> 2;
            c[a] = w.step[a] > 0 ? std::max(c[a], v) : std::min(c[a], v);
        }
        c[x] = w.step[x] > 0 ? hi[x] + 1 : lo[x] - 1;
        if (c[x] < 0 || c[x] >= int(g.dims[x])) return j;
        j.tCur = std::max(tCur, tExit);
        for (int a = 0; a < 3; ++a) j.tMaxC[a] = w.exitT(a, 4 * c[a] + (w.step[a] < 0 ? 0 : 3));
        j.ok = true;
        return j;
    }

    // Walks the sub-cells of brick b (coarse cell c) from tCur. Done: hit, capped or the ray ended.
    [[gnu::always_inline]] Outcome walkBrick(const Ray& r, const Walk& w, std::uint32_t b, const int c[3], float tCur, std::uint32_t& steps,
                      RayResult& res) const {
        const std::uint64_t mask = mMap.brickMask[b];
        const std::uint32_t first = mMap.brickSubBegin[b];
        int f[3];
        float tMaxF[3];
        for (int a = 0; a < 3; ++a) {
            f[a] = w.fineAt(a, tCur, 4 * c[a], 4 * c[a] + 3);
            tMaxF[a] = w.exitT(a, f[a]);
        }
        float tSub = tCur;
        for (int it = 0; it < 12; ++it) {  // at most 4 + 3 + 3 sub-cells on a monotone path
            if (steps >= mCap) {
                res.hit.flags = kCapped;
                return Outcome::Done;
            }
            ++steps;
            ++res.cost.subCells;
            const float tSubExit = min3(tMaxF);
            const std::uint32_t s = layout::bvxSubIndex(layout::uvec3(f[0] - 4 * c[0], f[1] - 4 * c[1], f[2] - 4 * c[2]));
            if (mask >> s & 1u) {
                // Occupied sub-cell `first + rank`: the rank of s among the brick's set mask bits.
                const std::uint32_t i = first + std::uint32_t(std::popcount(mask & ((std::uint64_t(1) << s) - 1)));
                if (testSubCell(r, w, i, tSub - w.eps, tSubExit + w.eps, steps, res)) return Outcome::Done;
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

    // Tests the triangles of occupied sub-cell `i` (brickSubBegin numbering); true when a hit was
    // accepted (written to res) or the step cap was reached (kCapped): each test is a step, so a
    // list of 10^6 coincident triangles costs no more than the cap.
    bool testSubCell(const Ray& r, const Walk& w, std::uint32_t i, float lo, float hi, std::uint32_t& steps, RayResult& res) const {
        const std::uint32_t begin = mMap.subTriBegin[i], end = mMap.subTriBegin[i + 1];
        if (!w.sheared) {
            const float o[3] = {r.origin.x, r.origin.y, r.origin.z};
            w.shear = detail::shearRay(o, w.d, w.inv);  // w.inv[kz] = 1 / d[kz]: the largest |d| is finite to invert
            w.sheared = true;
        }
        const detail::RayShear& sh = w.shear;
        float bestT = kInf, bestU = 0, bestV = 0;
        std::uint32_t best = kNoTriangle;
        for (std::uint32_t i = begin; i < end; ++i) {
            const std::uint32_t tri = mMap.brickTris[i];
            if (steps >= mCap) {
                res.hit.flags = kCapped;
                return true;
            }
            ++steps;
            ++res.cost.triangleTests;
            float t, u, v;
            if (!intersectTriangle(mMap.triangles[tri], sh, t, u, v)) continue;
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
    int mLevels;              // of the map's tree (per map, not per ray)
    layout::uvec3 mTopDims;
    EpsilonTerms mEps;
    std::uint32_t mCap;  // maxSteps, or no cap (a walk takes far fewer than 2^32 steps)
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

inline void countHit(const Hit& h, TraceStats& s) {
    s.hits += (h.flags & kHit) ? 1 : 0;
    s.capped += (h.flags & kCapped) ? 1 : 0;
    s.invalid += (h.flags & kInvalid) ? 1 : 0;
}
inline void countCost(const RayCost& c, TraceStats& s) {
    s.cellsVisited += c.cells;
    s.subCellsVisited += c.subCells;
    s.triangleTests += c.triangleTests;
}
inline void countRay(const Hit& h, const RayCost& c, TraceStats& s) {
    ++s.rays;
    countHit(h, s);
    countCost(c, s);
}
void addStats(const TraceStats& a, TraceStats& s) {
    s.rays += a.rays;
    s.hits += a.hits;
    s.capped += a.capped;
    s.invalid += a.invalid;
    s.cellsVisited += a.cellsVisited;
    s.subCellsVisited += a.subCellsVisited;
    s.triangleTests += a.triangleTests;
}

Status checkRayBuffers(const char* fn, std::size_t rays, std::size_t out, std::size_t costs) {
    if (out < rays)
        return Status(ErrorCode::InvalidArgument, std::string(fn) + ": out holds " + std::to_string(out) + " hits for " + std::to_string(rays) + " rays");
    if (costs != 0 && costs < rays)
        return Status(ErrorCode::InvalidArgument,
                      std::string(fn) + ": costs holds " + std::to_string(costs) + " records for " + std::to_string(rays) + " rays");
    return Status::ok();
}

}  // namespace

float traceEpsilon(const GridDesc& g, const Ray& r) { return EpsilonTerms(g).of(r); }

Status traceRays(const Brickmap& map, std::span<const Ray> rays, std::span<Hit> out, const TraceOptions& options,
                 TraceStats* stats, std::span<RayCost> costs) {
    if (Status s = checkRayBuffers("traceRays", rays.size(), out.size(), costs.size()); !s) return s;
    const std::size_t n = rays.size();
    const Tracer tracer(map, options);
    // The stats are counted as the rays are traced (per block, then merged): a second pass over
    // the hits and costs read them back from memory (44 bytes a ray).
    TraceStats total;
    std::mutex merge;
    forRayBlocks(n, options.threads, [&](std::size_t lo, std::size_t hi) {
        TraceStats part;
        for (std::size_t i = lo; i < hi; ++i) {
            const RayResult r = tracer.trace(rays[i]);
            out[i] = r.hit;
            if (!costs.empty()) costs[i] = r.cost;
            if (stats) countRay(r.hit, r.cost, part);
        }
        if (!stats) return;
        const std::lock_guard<std::mutex> lock(merge);
        addStats(part, total);
    });
    if (stats) addStats(total, *stats);
    return Status::ok();
}

void accumulateTraceStats(std::span<const Hit> hits, std::span<const RayCost> costs, TraceStats& s) {
    s.rays += hits.size();
    for (const Hit& h : hits) countHit(h, s);
    for (const RayCost& c : costs) countCost(c, s);
}

Status traceRaysBruteForce(const Brickmap& map, std::span<const Ray> rays, std::span<Hit> out, const TraceOptions& options) {
    if (Status s = checkRayBuffers("traceRaysBruteForce", rays.size(), out.size(), 0); !s) return s;
    const std::size_t n = rays.size();
    forRayBlocks(n, options.threads, [&](std::size_t lo, std::size_t hi) {
        for (std::size_t i = lo; i < hi; ++i) {
            const Ray& r = rays[i];
            Hit h = detail::missHit(detail::rayInvalid(r) ? kInvalid : 0);
            if (h.flags == 0) {
                const float o[3] = {r.origin.x, r.origin.y, r.origin.z}, d[3] = {r.dir.x, r.dir.y, r.dir.z};
                const detail::RayShear sh = detail::shearRay(o, d);
                for (std::uint32_t k = 0; k < map.triangles.size(); ++k) {
                    float t, u, v;
                    if (!detail::intersectTriangle(map.triangles[k], sh, t, u, v)) continue;
                    if (!(t >= r.tmin && t <= r.tmax) || !(t < h.t)) continue;
                    h.t = t, h.tri = k, h.u = u, h.v = v, h.flags = kHit;
                    if (options.anyHit) break;
                }
                if (h.flags & kHit) h.normal = detail::triangleNormal(map.triangles[h.tri]);
            }
            out[i] = h;
        }
    });
    return Status::ok();
}

}  // namespace bvx
