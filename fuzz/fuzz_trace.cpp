// The CPU tracer on arbitrary rays (NaN/Inf/huge origins and directions, zero directions, any
// tmin/tmax, step caps, any-hit) against a small fixed scene, checked against the brute-force
// oracle, and against a scene the fuzzer builds itself (the build target's frames).
// The first byte picks the scene; the rest describes it (fuzz-built) and the rays.
#include <cmath>
#include <cstdio>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "brickvox/builder.h"
#include "brickvox/trace.h"
#include "fuzz_frame.h"

namespace {

// A unit cube's 12 triangles, a large slanted triangle through it and a sliver: axis-aligned
// faces, shared edges and a triangle much thinner than a sub-cell, in a fitted 64^3 grid.
const bvx::Brickmap& fixedScene() {
    static const bvx::Brickmap map = [] {
        bvx::Mesh m;
        m.positions = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1}, {-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1},
                       {-3, -2, 0.5f}, {3, 0, -2.5f}, {0, 3, 1.5f}, {-2, 2, -2}, {2, -2, 2}, {2.001f, -2, 2}};
        m.indices = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4, 3, 7, 6, 3, 6, 2, 0, 4, 7, 0, 7, 3, 1, 2, 6,
                     1, 6, 5, 8, 9, 10, 11, 12, 13};
        bvx::BuilderDesc desc;
        desc.threads = 1;
        auto b = bvx::Builder::create(desc);
        if (!b) bvxfuzz::fail(b.status().message());
        const bvx::MeshView v = m.view();
        bvx::Status s = (*b)->build({&v, 1}, bvx::GridSpec::fit(64));
        if (!s) bvxfuzz::fail(s.message());
        return (*b)->result();
    }();
    return map;
}

// The ray and both answers, exactly (hex floats), for a failure message.
std::string describe(const bvx::Ray& r, const bvx::Hit& h, const bvx::Hit& o) {
    char buf[512];
    std::snprintf(buf, sizeof buf, "origin (%a, %a, %a) dir (%a, %a, %a) t [%a, %a]: tracer flags %u tri %u t %a, oracle flags %u tri %u t %a",
                  r.origin.x, r.origin.y, r.origin.z, r.dir.x, r.dir.y, r.dir.z, r.tmin, r.tmax, h.flags, h.tri, h.t,
                  o.flags, o.tri, o.t);
    return buf;
}

bool sameHit(const bvx::Hit& a, const bvx::Hit& b) {
    auto same = [](float x, float y) { return x == y || (std::isnan(x) && std::isnan(y)); };
    return a.flags == b.flags && a.tri == b.tri && same(a.t, b.t) && same(a.u, b.u) && same(a.v, b.v);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    FuzzedDataProvider in(data, size);
    const bool fuzzBuilt = in.ConsumeIntegral<std::uint8_t>() >= 192;
    const bvx::Brickmap* map = &fixedScene();
    std::unique_ptr<bvx::Builder> builder;
    if (fuzzBuilt) {
        bvxfuzz::FuzzFrame f = bvxfuzz::makeFrame(in, 24);
        bvx::Result<bvx::FrameGrid> grid = bvx::resolveFrameGrid(f.spec, f.views);
        if (!grid) return 0;
        const auto& d = grid->grid.dims;
        if (std::max({d.x, d.y, d.z}) * std::uint64_t(bvx::kBrickDim) > 256) return 0;  // see fuzz_build.cpp
        bvx::BuilderDesc desc;
        desc.threads = f.threads;
        auto b = bvx::Builder::create(desc);
        BVX_FUZZ_CHECK(b.isOk(), b.status().message());
        builder = std::move(*b);
        if (!builder->build(f.views, f.spec)) return 0;
        map = &builder->result();
    }

    const float range = fuzzBuilt ? 64.0f : 4.0f;
    std::vector<bvx::Ray> rays(in.ConsumeIntegralInRange<std::size_t>(1, 32));
    for (bvx::Ray& r : rays) {
        r.origin = {bvxfuzz::fuzzFloat(in, range), bvxfuzz::fuzzFloat(in, range), bvxfuzz::fuzzFloat(in, range)};
        r.dir = {bvxfuzz::fuzzFloat(in, 1.0f), bvxfuzz::fuzzFloat(in, 1.0f), bvxfuzz::fuzzFloat(in, 1.0f)};
        const std::uint8_t t = in.ConsumeIntegral<std::uint8_t>();
        r.tmin = t < 128 ? 0.0f : bvxfuzz::fuzzFloat(in, range);
        r.tmax = t % 2 ? INFINITY : bvxfuzz::fuzzFloat(in, 4 * range);
    }
    bvx::TraceOptions opt;
    opt.anyHit = in.ConsumeBool();
    opt.maxSteps = in.ConsumeBool() ? 0 : in.ConsumeIntegralInRange<std::uint32_t>(1, 300);
    opt.threads = 1;

    std::vector<bvx::Hit> hits(rays.size()), again(rays.size());
    std::vector<bvx::RayCost> costs(rays.size());
    bvx::TraceStats stats;
    BVX_FUZZ_CHECK(bvx::traceRays(*map, rays, hits, opt, &stats, costs).isOk(), "traceRays failed on buffers of the right size");
    opt.threads = 2;
    BVX_FUZZ_CHECK(bvx::traceRays(*map, rays, again, opt).isOk(), "traceRays failed on buffers of the right size");
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const bvx::Ray& r = rays[i];
        const bvx::Hit& h = hits[i];
        BVX_FUZZ_CHECK(sameHit(h, again[i]), "hits depend on the thread count");
        const bool finiteRay = std::isfinite(r.origin.x) && std::isfinite(r.origin.y) && std::isfinite(r.origin.z) &&
                               std::isfinite(r.dir.x) && std::isfinite(r.dir.y) && std::isfinite(r.dir.z);
        if (!finiteRay || std::isnan(r.tmin) || std::isnan(r.tmax) || (r.dir.x == 0 && r.dir.y == 0 && r.dir.z == 0))
            BVX_FUZZ_CHECK(h.flags == bvx::kInvalid, "a non-finite or zero ray must be kInvalid");
        if (h.flags & bvx::kHit) {
            BVX_FUZZ_CHECK(h.flags == bvx::kHit, "hit flags");
            BVX_FUZZ_CHECK(h.tri < map->triangles.size(), "hit triangle index");
            BVX_FUZZ_CHECK(h.t >= r.tmin && h.t <= r.tmax, "hit outside [tmin, tmax]");
        } else {
            BVX_FUZZ_CHECK(h.tri == bvx::kNoTriangle && std::isinf(h.t) && h.t > 0, "a miss has tri = none, t = +inf");
            BVX_FUZZ_CHECK(h.flags == 0 || h.flags == bvx::kCapped || h.flags == bvx::kInvalid, "miss flags");
        }
        if (!opt.maxSteps) BVX_FUZZ_CHECK(!(h.flags & bvx::kCapped), "capped without a cap");
    }
    // Against the oracle (same triangle test, every triangle): a tracer hit is one of the oracle's
    // candidates, so the oracle hits too, at the same t or closer. The converse holds where the
    // tracer promises it: the fixed scene lies inside its grid, so a closest hit the oracle finds
    // in the grid must be the tracer's within 2 eps, for rays from near the scene. From far away
    // (2^24 in the first finding) float cancellation moves the computed t off the triangle, out of
    // the sub-cells that list it: not a fault of the traversal.
    if (!opt.maxSteps) {
        std::vector<bvx::Hit> oracle(rays.size());
        BVX_FUZZ_CHECK(bvx::traceRaysBruteForce(*map, rays, oracle, opt).isOk(), "the oracle failed on buffers of the right size");
        const bvx::GridDesc& g = map->grid;
        for (std::size_t i = 0; i < rays.size(); ++i) {
            const bvx::Ray& r = rays[i];
            const bvx::Hit &h = hits[i], &o = oracle[i];
            if (h.flags & bvx::kHit) {
                BVX_FUZZ_CHECK(o.flags & bvx::kHit, "a tracer hit the oracle does not have: " + describe(r, h, o));
                if (!opt.anyHit) BVX_FUZZ_CHECK(o.t <= h.t, "the oracle's closest hit is farther: " + describe(r, h, o));
            }
            if (fuzzBuilt || opt.anyHit || !(o.flags & bvx::kHit)) continue;
            bool near = true, inGrid = true;
            for (int a = 0; a < 3; ++a) {
                near = near && std::fabs(r.origin[a]) <= 64.0f;
                const double p = double(r.origin[a]) + double(o.t) * double(r.dir[a]);
                inGrid = inGrid && p >= g.origin[a] && p <= g.origin[a] + double(g.dims[a]) * g.cellSize;
            }
            if (!near || !inGrid) continue;
            BVX_FUZZ_CHECK(h.flags & bvx::kHit, "the tracer misses the oracle's hit in the grid: " + describe(r, h, o));
            const float eps = bvx::traceEpsilon(g, r);
            BVX_FUZZ_CHECK(std::fabs(h.t - o.t) <= 2 * eps, "closest hit not the oracle's: " + describe(r, h, o));
        }
    }
    return 0;
}
