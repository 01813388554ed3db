// Garbage in (Embree's verify suite has these checks): builds of random vertex data with NaN, Inf,
// huge and subnormal values on random grids, and rays with NaN, Inf and huge components. A build
// either succeeds, with exactly the non-finite triangles counted as rejected, or fails with a
// message and leaves the previous result as it was; the Vulkan build equals the CPU build buffer
// for buffer (or both fail). A garbage ray never crashes, the non-finite ones are kInvalid, and
// none costs more than twice the costliest ordinary ray through the same map (both backends).
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>

#include "brickmap_compare.h"
#include "brickvox/builder.h"
#include "brickvox/io.h"
#include "brickvox/trace.h"
#include "brickvox/trace_vulkan.h"
#include "soup.h"
#include "trace_rays.h"
#include "vk_test.h"

using namespace bvx;

namespace {

const float kNan = std::numeric_limits<float>::quiet_NaN();

// A coordinate: mostly ordinary, sometimes NaN, +-Inf, huge, +-FLT_MAX or subnormal.
float garbage(std::mt19937& rng, float spread) {
    std::uniform_int_distribution<int> kind(0, 15);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    switch (kind(rng)) {
        case 0: return kNan;
        case 1: return INFINITY;
        case 2: return -INFINITY;
        case 3: return u(rng) * 1e30f;
        case 4: return u(rng) < 0 ? -FLT_MAX : FLT_MAX;
        case 5: return u(rng) * 1e-40f;  // subnormal
        case 6: return u(rng) * 1e12f;
        default: return u(rng) * spread;
    }
}

struct Garbage {
    bvxtest::Soup soup;
    std::uint64_t nonFinite = 0;  // triangles with a NaN or Inf coordinate
    GridSpec spec;
};

// n triangles, a share of them garbage (some degenerate: repeated vertices), on a random grid.
Garbage makeGarbage(std::mt19937& rng) {
    Garbage g;
    std::uniform_int_distribution<int> count(0, 120), pick(0, 9);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    const int n = count(rng);
    const float spread = std::pow(10.0f, 3.0f * u(rng));
    for (int t = 0; t < n; ++t) {
        const bool bad = pick(rng) < 3;
        glm::vec3 v[3];
        for (auto& p : v) p = bad ? glm::vec3(garbage(rng, spread), garbage(rng, spread), garbage(rng, spread))
                                  : glm::vec3(u(rng), u(rng), u(rng)) * spread;
        if (pick(rng) == 0) v[2] = v[pick(rng) % 2];  // degenerate
        bool finite = true;
        for (const auto& p : v) finite = finite && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
        g.nonFinite += finite ? 0 : 1;
        g.soup.pos.insert(g.soup.pos.end(), v, v + 3);
    }
    switch (pick(rng) % 4) {
        case 0: g.spec = GridSpec::fit(4 * std::uniform_int_distribution<std::uint32_t>(1, 40)(rng)); break;
        case 1: g.spec = GridSpec::autoSized(std::uniform_int_distribution<std::uint64_t>(1, 64ull << 20)(rng)); break;
        case 2: g.spec = GridSpec::anchoredAt(std::pow(10.0f, 4.0f * u(rng)) * spread, glm::vec3(u(rng), u(rng), u(rng))); break;
        default: {
            GridDesc d;
            d.origin = glm::vec3(u(rng), u(rng), u(rng)) * spread;
            d.cellSize = std::pow(10.0f, 2.0f * u(rng)) * spread / 8.0f;
            d.dims = glm::uvec3(std::uniform_int_distribution<std::uint32_t>(1, 40)(rng), std::uniform_int_distribution<std::uint32_t>(1, 40)(rng),
                                std::uniform_int_distribution<std::uint32_t>(1, 40)(rng));
            g.spec = GridSpec::fixed(d);
        }
    }
    return g;
}

// Builds `count` garbage inputs on `b`; checks the contract of each build. Returns the builds that succeeded.
int garbageBuilds(Builder& b, Builder* cpuTwin, int count, unsigned seed) {
    std::mt19937 rng(seed);
    int ok = 0;
    // A good result first: a failed build must leave it as it was.
    bvxtest::Soup good;
    good.pos = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    const MeshView gv = good.view();
    EXPECT_TRUE(b.build({&gv, 1}, GridSpec::fit(16)).isOk());
    for (int i = 0; i < count; ++i) {
        const Garbage g = makeGarbage(rng);
        const MeshView v = g.soup.view();
        const Brickmap before = b.result();
        const Status s = b.build({&v, 1}, g.spec);
        if (!s) {
            EXPECT_FALSE(s.message().empty()) << "build " << i;
            if (std::getenv("BVX_GARBAGE_VERBOSE")) std::printf("build %d: %s\n", i, s.message().c_str());
            EXPECT_EQ(bvxtest::firstDifference(before, b.result()), "") << "build " << i << " failed (" << s.message()
                                                                         << ") and changed the previous result";
        } else {
            ++ok;
            EXPECT_EQ(b.stats().rejectedTriangles, g.nonFinite) << "build " << i;
            EXPECT_EQ(b.stats().acceptedTriangles, v.triangleCount - g.nonFinite) << "build " << i;
        }
        if (cpuTwin) {  // the same input on the CPU: the same outcome, the same buffers
            const Status c = cpuTwin->build({&v, 1}, g.spec);
            EXPECT_EQ(c.isOk(), s.isOk()) << "build " << i << ": Vulkan '" << s.message() << "', CPU '" << c.message() << "'";
            if (c && s) {
                EXPECT_EQ(bvxtest::firstDifference(cpuTwin->result(), b.result()), "") << "build " << i;
            }
        }
        if (::testing::Test::HasFailure()) break;  // the first failing input is the useful one
    }
    std::printf("%d of %d garbage builds succeeded\n", ok, count);
    return ok;
}

TEST(Garbage, ThousandCpuBuilds) {
    auto b = Builder::create({});
    ASSERT_TRUE(b.isOk());
    const int ok = garbageBuilds(**b, nullptr, 1000, 1);
    // Both outcomes happen (else the inputs are not garbage enough, or too much).
    EXPECT_GT(ok, 100);
    EXPECT_LT(ok, 1000);
}

TEST(Garbage, VulkanBuildsEqualCpu) {
    auto vk = bvxtest::makeBuilder(bvxtest::vulkanDesc());
    if (!vk) GTEST_SKIP() << "no Vulkan device";
    auto cpu = Builder::create({});
    ASSERT_TRUE(cpu.isOk());
    const int ok = garbageBuilds(*vk, cpu->get(), 150, 2);
    EXPECT_GT(ok, 15);
    vk.reset();
    EXPECT_EQ(bvxtest::validationMessages().load(), 0) << "validation messages";
}

// Rays with garbage components, and ordinary rays through the same map.
struct RaySets {
    std::vector<Ray> garbage, ordinary;
    std::size_t nonFinite = 0;
};

RaySets garbageRays(const Brickmap& map, const Bounds& bounds, unsigned seed) {
    RaySets r;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    const float spread = 2.0f * glm::length(bounds.hi - bounds.lo);
    for (int i = 0; i < 20000; ++i) {
        Ray ray;
        ray.origin = glm::vec3(garbage(rng, spread), garbage(rng, spread), garbage(rng, spread));
        ray.dir = glm::vec3(garbage(rng, 1.0f), garbage(rng, 1.0f), garbage(rng, 1.0f));
        ray.tmin = i % 3 == 0 ? garbage(rng, spread) : 0.0f;
        ray.tmax = i % 3 == 1 ? garbage(rng, spread) : INFINITY;
        const bool finite = std::isfinite(ray.origin.x) && std::isfinite(ray.origin.y) && std::isfinite(ray.origin.z) &&
                            std::isfinite(ray.dir.x) && std::isfinite(ray.dir.y) && std::isfinite(ray.dir.z) && !std::isnan(ray.tmin) &&
                            !std::isnan(ray.tmax);
        r.nonFinite += finite ? 0 : 1;
        r.garbage.push_back(ray);
    }
    r.ordinary = bvxtest::testRays(map.grid, bounds, 20000, seed + 1);
    return r;
}

std::uint64_t cost(const RayCost& c) { return std::uint64_t(c.cells) + c.subCells + c.triangleTests; }

TEST(Garbage, RaysCpuAndVulkan) {
    const Scene scene = builtinScene();
    const auto views = scene.views();
    auto cpu = Builder::create({});
    ASSERT_TRUE(cpu.isOk());
    ASSERT_TRUE((*cpu)->build(views, GridSpec::fit(64)).isOk());
    const Brickmap& map = (*cpu)->result();
    const RaySets rays = garbageRays(map, computeBounds(views), 5);
    std::vector<Hit> hits(rays.garbage.size()), ordHits(rays.ordinary.size());
    std::vector<RayCost> costs(rays.garbage.size()), ordCosts(rays.ordinary.size());
    TraceStats st;
    ASSERT_TRUE(traceRays(map, rays.garbage, hits, {}, &st, costs).isOk());
    ASSERT_TRUE(traceRays(map, rays.ordinary, ordHits, {}, nullptr, ordCosts).isOk());
    std::uint64_t maxOrdinary = 0, maxGarbage = 0;
    for (const RayCost& c : ordCosts) maxOrdinary = std::max(maxOrdinary, cost(c));
    for (std::size_t i = 0; i < hits.size(); ++i) {
        maxGarbage = std::max(maxGarbage, cost(costs[i]));
        const Ray& r = rays.garbage[i];
        const bool finite = std::isfinite(r.origin.x) && std::isfinite(r.origin.y) && std::isfinite(r.origin.z) && std::isfinite(r.dir.x) &&
                            std::isfinite(r.dir.y) && std::isfinite(r.dir.z) && !std::isnan(r.tmin) && !std::isnan(r.tmax);
        if (!finite) {
            EXPECT_EQ(hits[i].flags, kInvalid) << "ray " << i;
            EXPECT_EQ(cost(costs[i]), 0u) << "ray " << i;
        }
        if (hits[i].flags & kHit) {
            EXPECT_TRUE(hits[i].t >= r.tmin && hits[i].t <= r.tmax) << "ray " << i;
        }
    }
    EXPECT_GE(st.invalid, rays.nonFinite);
    EXPECT_GT(st.hits, 0u);
    EXPECT_GT(maxOrdinary, 0u);
    EXPECT_LE(maxGarbage, 2 * maxOrdinary) << "a garbage ray costs more than twice the costliest ordinary ray";
    std::printf("%zu garbage rays: %llu invalid, %llu hits; costliest %llu (ordinary rays: %llu)\n", hits.size(),
                (unsigned long long)st.invalid, (unsigned long long)st.hits, (unsigned long long)maxGarbage, (unsigned long long)maxOrdinary);

    // The brute-force oracle agrees on which rays are invalid.
    std::vector<Hit> bf(rays.garbage.size());
    ASSERT_TRUE(traceRaysBruteForce(map, rays.garbage, bf, {}).isOk());
    for (std::size_t i = 0; i < bf.size(); ++i) EXPECT_EQ(bf[i].flags & kInvalid, hits[i].flags & kInvalid) << "ray " << i;

    // Vulkan: the same flags, triangles and costs.
    auto vk = bvxtest::makeBuilder(bvxtest::vulkanDesc());
    if (!vk) GTEST_SKIP() << "no Vulkan device";
    ASSERT_TRUE(vk->build(views, GridSpec::fit(64)).isOk());
    auto tracer = VulkanTracer::create(*vk);
    ASSERT_TRUE(tracer.isOk()) << tracer.status().message();
    std::vector<Hit> gpu(rays.garbage.size());
    std::vector<RayCost> gpuCosts(rays.garbage.size());
    ASSERT_TRUE((*tracer)->trace(rays.garbage, gpu, {}, nullptr, gpuCosts).isOk());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < gpu.size(); ++i)
        differ += gpu[i].flags != hits[i].flags || gpu[i].tri != hits[i].tri || cost(gpuCosts[i]) != cost(costs[i]);
    EXPECT_EQ(differ, 0u) << "garbage rays traced differently on Vulkan";
    tracer->reset();
    vk.reset();
    EXPECT_EQ(bvxtest::validationMessages().load(), 0) << "validation messages";
}

TEST(Garbage, RayBufferPreconditions) {
    const Scene scene = builtinScene();
    const auto views = scene.views();
    auto cpu = Builder::create({});
    ASSERT_TRUE(cpu.isOk());
    ASSERT_TRUE((*cpu)->build(views, GridSpec::fit(16)).isOk());
    const std::vector<Ray> rays = bvxtest::testRays((*cpu)->result().grid, computeBounds(views), 10, 3);
    std::vector<Hit> shortOut(9);
    for (Hit& h : shortOut) h.tri = 1234;
    const Status s = traceRays((*cpu)->result(), rays, shortOut, {});
    EXPECT_EQ(s.code(), ErrorCode::InvalidArgument);
    EXPECT_NE(s.message().find("9 hits for 10 rays"), std::string::npos) << s.message();
    for (const Hit& h : shortOut) EXPECT_EQ(h.tri, 1234u) << "written despite the error";
    std::vector<Hit> out(10);
    std::vector<RayCost> shortCosts(3);
    EXPECT_EQ(traceRays((*cpu)->result(), rays, out, {}, nullptr, shortCosts).code(), ErrorCode::InvalidArgument);
    EXPECT_EQ(traceRaysBruteForce((*cpu)->result(), rays, shortOut, {}).code(), ErrorCode::InvalidArgument);
    EXPECT_TRUE(traceRays((*cpu)->result(), rays, out, {}).isOk());
}

}  // namespace
