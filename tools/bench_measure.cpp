#include "bench_measure.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>

#include <glm/geometric.hpp>

#include "bench_rays.h"
#include "naive_voxelizer.h"

namespace bvxtool {

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }
double medianOr(const std::vector<double>& v) { return v.empty() ? -1.0 : median(v); }
}  // namespace

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

bvx::Status measureBuilds(BenchScene& scene, const bvx::GridSpec& spec, const FrameLoop& loop, Progress& progress, BuildMedians& out,
                          LastFrame& last) {
    std::vector<double> build, deform, low, refit, sah, vdb, naive;
    std::map<std::string, std::vector<double>> stages;
    std::vector<glm::vec3> soup;
    const unsigned frames = loop.warmup + loop.repeat;
    for (unsigned f = 0; f < frames; ++f) {
        const bool timed = f >= loop.warmup;
        progress.update("%sframe %u/%u%s: brickvox", loop.label, f + 1, frames, timed ? "" : " (warm-up)");
        double total = 0;
        if (bvx::Status st = scene.buildFrame(0.1 * f, spec, total); !st) return st;
        const bvx::BuildStats& bs = scene.builder().stats();
        if (timed) {
            build.push_back(bs.hostMs);
            deform.push_back(std::max(0.0, total - bs.hostMs));
            for (const auto& s : bs.stages) stages[s.stage].push_back(s.ms);
        }
        scene.triangles(soup);
        // The Embree scenes share `last.vertices`: its size is fixed at the first frame.
        if (f == 0) {
            last.vertices.assign(soup.size() + 1, glm::vec3(0.0f));
            out.triangles = soup.size() / 3;
        }
        if (soup.size() + 1 != last.vertices.size()) return bvx::Status(bvx::ErrorCode::InvalidArgument, "the triangle count changed between frames");
        std::copy(soup.begin(), soup.end(), last.vertices.begin());
        const std::span<const glm::vec3> verts(last.vertices.data(), soup.size());
        if (f == 0 && loop.peers.embree && EmbreePeer::available()) {
            last.low = EmbreePeer::create(EmbreePeer::Kind::Low, verts, loop.threads, out.embreeError);
            if (loop.peers.embreeRefit && last.low) {
                last.refit = EmbreePeer::create(EmbreePeer::Kind::Refit, verts, loop.threads, out.embreeError);
                last.sah = EmbreePeer::create(EmbreePeer::Kind::Sah, verts, loop.threads, out.embreeError);
            }
        } else if (f == 0 && loop.peers.embree) {
            EmbreePeer::create(EmbreePeer::Kind::Low, verts, loop.threads, out.embreeError);
        }
        progress.update("%sframe %u/%u%s: embree", loop.label, f + 1, frames, timed ? "" : " (warm-up)");
        if (last.low) {
            const double ms = last.low->commit();
            if (timed) low.push_back(ms);
        }
        if (last.refit) {
            const double ms = last.refit->commit();  // frame 0 builds; later frames refit
            if (timed) refit.push_back(ms);
        }
        if (last.sah) {
            const double ms = last.sah->commit();
            if (timed) sah.push_back(ms);
        }
        const bvx::GridDesc grid = scene.builder().result().grid;
        if (loop.peers.naive) {
            progress.update("%sframe %u/%u%s: naive voxelizer", loop.label, f + 1, frames, timed ? "" : " (warm-up)");
            const auto t0 = Clock::now();
            const BitGrid bits = naiveVoxelize(grid, soup, loop.threads);
            if (timed) naive.push_back(msSince(t0));
            if (f + 1 == frames) {  // the last frame: does the naive occupancy match brickvox's?
                // Naive bits brickvox lacks, plus brickvox's occupied sub-cells the naive grid lacks
                // (its count minus the shared ones): the symmetric difference, in O(occupied).
                const bvx::Brickmap& map = scene.builder().result();
                std::uint64_t naiveOnly = 0;
                for (std::uint64_t w = 0; w < bits.words.size(); ++w)
                    for (std::uint64_t m = bits.words[w]; m; m &= m - 1) {
                        const std::uint64_t i = 64 * w + std::uint64_t(std::countr_zero(m));
                        const auto x = std::uint32_t(i % bits.nx), y = std::uint32_t(i / bits.nx % bits.ny), z = std::uint32_t(i / bits.nx / bits.ny);
                        naiveOnly += !map.subCellOccupied(x, y, z);
                    }
                out.naiveOccupied = bits.count();
                out.naiveDiffers = naiveOnly + (scene.builder().stats().occupiedSubCells - (out.naiveOccupied - naiveOnly));
            }
        }
        if (loop.peers.openvdb && out.openvdbError.empty()) {
            progress.update("%sframe %u/%u%s: openvdb", loop.label, f + 1, frames, timed ? "" : " (warm-up)");
            const VdbResult r = openvdbUdf(grid, soup, loop.vdbBand, loop.threads);
            if (!r.error.empty()) out.openvdbError = r.error;
            else if (timed) vdb.push_back(r.ms);
            out.vdbActiveVoxels = r.activeVoxels;
        }
    }
    out.grid = scene.builder().result().grid;
    out.occupiedSubCells = scene.builder().stats().occupiedSubCells;
    out.brickvox = medianOr(build);
    out.deform = scene.animated() ? medianOr(deform) : 0.0;
    for (auto& [k, v] : stages) out.stages[k] = median(v);
    out.embreeLow = medianOr(low), out.embreeRefit = medianOr(refit), out.embreeSah = medianOr(sah);
    out.openvdb = medianOr(vdb), out.naive = medianOr(naive);
    return bvx::Status::ok();
}

RaySets makeRays(const bvx::Brickmap& map, const std::vector<glm::vec3>& vertices, std::uint32_t width, std::uint32_t height,
                 unsigned ao, unsigned threads) {
    RaySets r;
    r.width = width, r.height = height;
    bvx::Bounds bounds;
    for (std::size_t i = 0; i + 1 < vertices.size(); ++i) bounds.extend(vertices[i]);  // the spare vertex is not geometry
    r.primary = bvx::generatePrimaryRays(bvx::defaultCamera(bounds, float(width) / float(height)), width, height);
    std::vector<bvx::Hit> hits(r.primary.size());
    bvx::TraceOptions o;
    o.threads = threads;
    (void)bvx::traceRays(map, r.primary, hits, o);  // hits sized to the rays: cannot fail
    const glm::vec3 ext = map.grid.cellSize * glm::vec3(map.grid.dims);
    secondaryRays(r.primary, hits, 1e-4f * glm::length(ext), 0.1f * glm::length(bounds.hi - bounds.lo), ao, r.shadow, r.ao);
    return r;
}

TraceTimes measureTrace(const bvx::Brickmap& map, const LastFrame& last, const std::vector<bvx::Ray>& rays, bool anyHit,
                        std::uint32_t packetWidth, std::uint32_t packetHeight, unsigned repeat, unsigned threads) {
    TraceTimes t;
    t.rays = rays.size();
    std::vector<bvx::Hit> bvxHits(rays.size()), emb(rays.size()), scratch(rays.size());
    bvx::TraceOptions o;
    o.anyHit = anyHit;
    o.threads = threads;
    auto timeIt = [&](auto&& fn) {  // one warm-up, then the median of `repeat` runs
        fn();
        std::vector<double> ms;
        for (unsigned r = 0; r < repeat; ++r) {
            const auto t0 = Clock::now();
            fn();
            ms.push_back(msSince(t0));
        }
        return median(ms);
    };
    t.brickvox = timeIt([&] { (void)bvx::traceRays(map, rays, bvxHits, o); });  // sized to the rays: cannot fail
    if (last.low) {
        t.embree = timeIt([&] { last.low->trace(rays, emb, anyHit, threads); });
        if (packetWidth) {
            t.embreePacket8 = timeIt([&] { last.low->tracePackets(rays, packetWidth, packetHeight, 8, scratch, threads); });
            t.embreePacket16 = timeIt([&] { last.low->tracePackets(rays, packetWidth, packetHeight, 16, scratch, threads); });
        }
        std::size_t agree = 0;
        for (std::size_t i = 0; i < rays.size(); ++i) {
            const bvx::Hit &a = bvxHits[i], &b = emb[i];
            bool ok = (a.flags & bvx::kHit) == (b.flags & bvx::kHit);
            if (ok && !anyHit && (a.flags & bvx::kHit) && a.tri != b.tri) ok = std::fabs(a.t - b.t) <= 1e-4f * std::max(1.0f, std::fabs(a.t));
            agree += ok;
        }
        t.agreement = rays.empty() ? 1.0 : double(agree) / double(rays.size());
    }
    if (last.sah) t.embreeSah = timeIt([&] { last.sah->trace(rays, scratch, anyHit, threads); });
    return t;
}

}  // namespace bvxtool
