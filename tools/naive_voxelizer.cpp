// The naive exact voxelizer (see naive_voxelizer.h). Built with -ffp-contract=off so the snap's
// subtraction and multiplication round separately, as the documented rule says.
#include "naive_voxelizer.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <thread>

namespace bvxtool {

namespace {

using i64 = std::int64_t;
constexpr i64 kLattice = bvx::layout::BVX_LATTICE;
constexpr i64 kMargin = bvx::layout::BVX_MARGIN;
constexpr i64 kFar = i64(1) << 24;  // keeps every product below 2^63 (edges 2^25, coordinates 2^25)

struct V3 {
    i64 x, y, z;
};
V3 sub(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
i64 iabs(i64 v) { return v < 0 ? -v : v; }

// True when the closed triangle v0 v1 v2 (relative to the box centre) and the closed box
// [-h, h]^3 do not overlap along the axis `a`: the triangle's projection misses [-r, r].
bool separated(V3 a, V3 v0, V3 v1, V3 v2, i64 h) {
    const i64 p0 = a.x * v0.x + a.y * v0.y + a.z * v0.z, p1 = a.x * v1.x + a.y * v1.y + a.z * v1.z,
              p2 = a.x * v2.x + a.y * v2.y + a.z * v2.z;
    const i64 r = h * (iabs(a.x) + iabs(a.y) + iabs(a.z));
    return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
}

// Akenine-Möller's separating-axis test for a box centred at the origin with half size h. The
// three box axes are left out: the caller only visits boxes that overlap the triangle's bounds.
bool overlaps(V3 v0, V3 v1, V3 v2, V3 e0, V3 e1, V3 e2, V3 n, i64 h) {
    // The triangle's plane: |n . v0| <= h (|nx| + |ny| + |nz|), in 128 bits (n is ~2^51).
    const __int128 d = __int128(n.x) * v0.x + __int128(n.y) * v0.y + __int128(n.z) * v0.z;
    const __int128 r = __int128(h) * (iabs(n.x) + iabs(n.y) + iabs(n.z));
    if (d > r || d < -r) return false;
    // Edge x box axis: 9 axes. A zero axis (degenerate edge) never separates.
    for (const V3& e : {e0, e1, e2}) {
        if (separated({0, -e.z, e.y}, v0, v1, v2, h)) return false;
        if (separated({e.z, 0, -e.x}, v0, v1, v2, h)) return false;
        if (separated({-e.y, e.x, 0}, v0, v1, v2, h)) return false;
    }
    return true;
}

i64 floorDiv(i64 a, i64 b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

}  // namespace

std::uint64_t BitGrid::count() const {
    std::uint64_t n = 0;
    for (std::uint64_t w : words) n += std::uint64_t(std::popcount(w));
    return n;
}

BitGrid naiveVoxelize(const bvx::layout::GridDesc& grid, std::span<const glm::vec3> verts, unsigned threads, NaiveStats* stats) {
    BitGrid out;
    out.nx = grid.dims.x * 4, out.ny = grid.dims.y * 4, out.nz = grid.dims.z * 4;
    const std::uint64_t cells = std::uint64_t(out.nx) * out.ny * out.nz;
    out.words.assign((cells + 63) / 64, 0);
    const float scale = float(double(4 * kLattice) / double(grid.cellSize));
    const i64 n[3] = {out.nx, out.ny, out.nz};
    const std::size_t tris = verts.size() / 3;
    std::atomic<std::size_t> next{0};
    std::atomic<std::uint64_t> tests{0}, skipped{0};

    auto work = [&] {
        std::uint64_t myTests = 0, mySkipped = 0;
        constexpr std::size_t kBlock = 256;
        for (std::size_t b; (b = next.fetch_add(kBlock)) < tris;)
            for (std::size_t t = b; t < std::min(tris, b + kBlock); ++t) {
                V3 q[3];
                bool ok = true;
                for (int k = 0; k < 3; ++k) {
                    const glm::vec3 p = verts[3 * t + k];
                    i64 c[3];
                    for (int a = 0; a < 3; ++a) {
                        const float x = (p[a] - grid.origin[a]) * scale;  // two roundings, no fma
                        if (!std::isfinite(x) || std::fabs(x) > float(kFar)) ok = false;
                        c[a] = ok ? i64(std::nearbyint(x)) : 0;  // round half to even (default mode)
                    }
                    q[k] = {c[0], c[1], c[2]};
                }
                if (!ok) {
                    ++mySkipped;
                    continue;
                }
                // Sub-cells i whose grown box [256 i - 1, 256 (i + 1) + 1] meets the bounds.
                i64 lo[3], hi[3];
                const i64 mn[3] = {std::min({q[0].x, q[1].x, q[2].x}), std::min({q[0].y, q[1].y, q[2].y}), std::min({q[0].z, q[1].z, q[2].z})};
                const i64 mx[3] = {std::max({q[0].x, q[1].x, q[2].x}), std::max({q[0].y, q[1].y, q[2].y}), std::max({q[0].z, q[1].z, q[2].z})};
                bool inside = true;
                for (int a = 0; a < 3; ++a) {
                    lo[a] = std::max<i64>(0, floorDiv(mn[a] - kMargin - 1, kLattice));  // ceil((mn - 1 - 256) / 256)
                    hi[a] = std::min<i64>(n[a] - 1, floorDiv(mx[a] + kMargin, kLattice));
                    inside = inside && lo[a] <= hi[a];
                }
                if (!inside) continue;
                const V3 e0 = sub(q[1], q[0]), e1 = sub(q[2], q[1]), e2 = sub(q[0], q[2]);
                const V3 nrm = cross(e0, sub(q[2], q[0]));
                // The box centre and half size in doubled units keep everything integral.
                const i64 h = kLattice + 2 * kMargin;
                for (i64 z = lo[2]; z <= hi[2]; ++z)
                    for (i64 y = lo[1]; y <= hi[1]; ++y)
                        for (i64 x = lo[0]; x <= hi[0]; ++x) {
                            ++myTests;
                            const V3 c = {2 * kLattice * x + kLattice, 2 * kLattice * y + kLattice, 2 * kLattice * z + kLattice};
                            const V3 v0 = sub({2 * q[0].x, 2 * q[0].y, 2 * q[0].z}, c), v1 = sub({2 * q[1].x, 2 * q[1].y, 2 * q[1].z}, c),
                                     v2 = sub({2 * q[2].x, 2 * q[2].y, 2 * q[2].z}, c);
                            if (!overlaps(v0, v1, v2, e0, e1, e2, nrm, h)) continue;
                            const std::uint64_t i = out.index(std::uint32_t(x), std::uint32_t(y), std::uint32_t(z));
                            std::atomic_ref<std::uint64_t>(out.words[i >> 6]).fetch_or(std::uint64_t(1) << (i & 63), std::memory_order_relaxed);
                        }
            }
        tests += myTests;
        skipped += mySkipped;
    };
    const unsigned nt = threads ? threads : std::max(1u, std::thread::hardware_concurrency());
    std::vector<std::thread> pool;
    for (unsigned i = 1; i < nt; ++i) pool.emplace_back(work);
    work();
    for (auto& th : pool) th.join();
    if (stats) stats->boxTests = tests, stats->skipped = skipped;
    return out;
}

}  // namespace bvxtool
