// Stage `trace` (CPU): the 3D-DDA tracer's closest and any hits equal a brute-force watertight-test
// loop over all triangles, on every model, two grids (fitted; explicit non-cubic on an exact binary
// lattice) and random rays: outside and inside the grid, axis-parallel, parallel to faces, along
// lattice lines through cell edges and corners, starting on cell faces, with tmin/tmax windows.
// Bad input (zero/NaN/Inf rays, empty maps, rays that never enter), the step cap, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <thread>

#include "assets.h"
#include "brickvox/builder.h"
#include "brickvox/io.h"
#include "brickvox/trace.h"
#include "trace/intersect.h"
#include "trace_rays.h"

using namespace bvx;
using bvxtest::compareHits;
using bvxtest::testRays;

namespace {

Brickmap buildCpu(std::span<const MeshView> views, const GridSpec& spec) {
    auto b = Builder::create({});
    EXPECT_TRUE(b.isOk());
    Status s = (*b)->build(views, spec);
    EXPECT_TRUE(s.isOk()) << s.message();
    return (*b)->result();
}

// Traces `rays` (closest and any) and compares with the oracle; returns the number of rays compared.
std::size_t expectAgree(const Brickmap& map, const std::vector<Ray>& rays, const std::string& what) {
    std::vector<Hit> bf(rays.size()), hit(rays.size()), any(rays.size());
    EXPECT_TRUE(traceRaysBruteForce(map, rays, bf, {}).isOk());
    TraceStats st;
    EXPECT_TRUE(traceRays(map, rays, hit, {}, &st).isOk());
    TraceOptions anyOpt;
    anyOpt.anyHit = true;
    EXPECT_TRUE(traceRays(map, rays, any, anyOpt).isOk());
    const auto closest = compareHits(map.grid, rays, hit, bf, false);
    const auto anyHit = compareHits(map.grid, rays, any, bf, true);
    EXPECT_EQ(closest.mismatches, 0u) << what << " closest: " << closest.first;
    EXPECT_EQ(anyHit.mismatches, 0u) << what << " any: " << anyHit.first;
    EXPECT_EQ(st.rays, rays.size());
    EXPECT_EQ(st.capped, 0u);
    EXPECT_EQ(st.invalid, 0u);
    EXPECT_GT(closest.hits, rays.size() / 20) << what << ": too few hits to mean anything";
    return rays.size();
}


class TraceAssets : public ::testing::TestWithParam<const char*> {};

TEST_P(TraceAssets, EqualsBruteForce) {
    const std::string path = bvxtest::asset(GetParam());
    BVX_REQUIRE_ASSET(path);
    auto scene = loadScene(path);
    ASSERT_TRUE(scene.isOk()) << scene.status().message();
    const auto views = scene->views();
    const Bounds b = computeBounds(views);

    const Brickmap fitted = buildCpu(views, GridSpec::fit(64));
    expectAgree(fitted, testRays(fitted.grid, b, 3300, 1), std::string(GetParam()) + " @64");

    const GridDesc g = bvxtest::binaryGrid(b);
    const Brickmap exact = buildCpu(views, GridSpec::fixed(g));
    ASSERT_GT(exact.brickCount(), 0u);
    expectAgree(exact, testRays(exact.grid, b, 3300, 2), std::string(GetParam()) + " binary grid");
}

INSTANTIATE_TEST_SUITE_P(Assets, TraceAssets, ::testing::ValuesIn(kAllModels), bvxtest::modelParamName);

// Loads an asset; skips the test (fails under CI=true) when it is missing.
#define LOAD_ASSET(scene, rel)                                            \
    const std::string scene##Path = bvxtest::asset(rel);                  \
    BVX_REQUIRE_ASSET(scene##Path);                                       \
    auto scene##Loaded = loadScene(scene##Path);                          \
    ASSERT_TRUE(scene##Loaded.isOk()) << scene##Loaded.status().message(); \
    const Scene& scene = scene##Loaded.value()

// A unit quad in the plane z = 0.5 (two triangles), for tests that need known geometry.
Scene quadScene() {
    Scene s;
    s.source = "quad";
    Mesh m;
    m.positions = {{-0.5f, -0.5f, 0.5f}, {0.5f, -0.5f, 0.5f}, {0.5f, 0.5f, 0.5f}, {-0.5f, 0.5f, 0.5f}};
    m.indices = {0, 1, 2, 0, 2, 3};
    s.meshes.push_back(m);
    return s;
}

TEST(Trace, CameraRaysEqualBruteForce) {
    LOAD_ASSET(scene, "gltf/CesiumMan/CesiumMan.glb");
    const auto views = scene.views();
    const Brickmap map = buildCpu(views, GridSpec::fit(128));
    const auto rays = generatePrimaryRays(defaultCamera(computeBounds(views)), 96, 96);
    expectAgree(map, rays, "camera");
}

TEST(Trace, BuiltinSceneFineGrid) {
    const Scene scene = builtinScene();
    const auto views = scene.views();
    const Brickmap map = buildCpu(views, GridSpec::fit(256));
    expectAgree(map, testRays(map.grid, computeBounds(views), 4000, 3), "builtin @256");
}

TEST(Trace, InvalidRays) {
    const Scene scene = quadScene();
    const auto views = scene.views();
    const Brickmap map = buildCpu(views, GridSpec::fit(32));
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = INFINITY;
    std::vector<Ray> rays = {
        {{0, 0, 5}, 0, {0, 0, 0}, inf},            // zero direction
        {{0, 0, 5}, 0, {nan, 0, -1}, inf},         // NaN direction
        {{nan, 0, 5}, 0, {0, 0, -1}, inf},         // NaN origin
        {{0, inf, 5}, 0, {0, 0, -1}, inf},         // infinite origin
        {{0, 0, 5}, 0, {0, 0, -inf}, inf},         // infinite direction
        {{0, 0, 5}, nan, {0, 0, -1}, inf},         // NaN tmin
        {{0, 0, 5}, 0, {0, 0, -1}, nan},           // NaN tmax
        {{0, 0, 5}, 0, {1e-45f, 0, 0}, inf},       // 1/d overflows: as zero
        {{0, 0, 5}, 0, {0, 0, -1}, inf},           // a good ray: hits the box
    };
    std::vector<Hit> hits(rays.size()), bf(rays.size());
    TraceStats st;
    EXPECT_TRUE(traceRays(map, rays, hits, {}, &st).isOk());
    EXPECT_TRUE(traceRaysBruteForce(map, rays, bf, {}).isOk());
    for (std::size_t i = 0; i + 1 < rays.size(); ++i) {
        EXPECT_EQ(hits[i].flags, kInvalid) << "ray " << i;
        EXPECT_EQ(bf[i].flags, kInvalid) << "ray " << i;
        EXPECT_EQ(hits[i].tri, kNoTriangle);
    }
    EXPECT_EQ(hits.back().flags, kHit);
    EXPECT_NEAR(hits.back().t, 4.5f, 1e-5f);
    EXPECT_EQ(st.invalid, rays.size() - 1);
    EXPECT_EQ(st.hits, 1u);
    EXPECT_EQ(st.rays, rays.size());
}

// Found by fuzz/fuzz_trace.cpp: a direction of -FLT_MAX overflowed Möller–Trumbore's det to
// infinity, 1/det was 0 and the oracle accepted t = 0 on a triangle the ray misses (its origin is
// beside the triangle). A test that overflows float is a miss, for tracer and oracle alike;
// huge directions whose products stay finite still hit.
TEST(Trace, OverflowingTriangleTestsAreMisses) {
    Mesh m;
    m.positions = {{1, -1, -1}, {1, 1, -1}, {1, 1, 1}};
    m.indices = {0, 1, 2};
    const MeshView view = m.view();
    const Brickmap map = buildCpu({&view, 1}, GridSpec::fit(16));
    const float big = std::numeric_limits<float>::max();
    std::vector<Ray> rays = {
        {{0x1.e30eb8p+1f, 0x1.76ffb8p+0f, -0x1.bp-1f}, 0, {-big, -0x1.d03e0cp-2f, 0x1.c8p-2f}, 0x1p-38f},  // the fuzz case
        {{3, 0.5f, -0.5f}, 0, {-1e30f, 0, 0}, INFINITY},  // det 4e30: a hit at t = 2e-30
    };
    std::vector<Hit> hits(rays.size()), bf(rays.size());
    EXPECT_TRUE(traceRays(map, rays, hits, {}).isOk());
    EXPECT_TRUE(traceRaysBruteForce(map, rays, bf, {}).isOk());
    EXPECT_EQ(bf[0].flags, 0u) << "oracle t " << bf[0].t;
    EXPECT_EQ(hits[0].flags, 0u) << "tracer t " << hits[0].t;
    for (const Hit* h : {&hits[1], &bf[1]}) {
        EXPECT_EQ(h->flags, kHit);
        EXPECT_NEAR(h->t, 2e-30f, 1e-36f);
    }

    // The same triangle test directly: vertices whose offset from the origin overflows (inf) make
    // the edge functions NaN, which must not pass the sign checks.
    TriRecord tr{};
    tr.v0 = {-big, 0, 0};
    tr.v1 = {-big, 1, 0};
    tr.v2 = {-big, 0, 1};
    const float o[3] = {big, 0.25f, 0.25f}, d[3] = {-1, 0, 0};
    float t = 0, u = 0, v = 0;
    EXPECT_FALSE(detail::intersectTriangle(tr, detail::shearRay(o, d), t, u, v)) << "t " << t << " u " << u << " v " << v;
}

TEST(Trace, EmptyMapsAndRaysThatNeverEnter) {
    // Empty frame on an explicit grid, and a default (never built) brickmap.
    const Brickmap empty = buildCpu({}, GridSpec::fixed(GridDesc{{0, 0, 0}, 1.0f, {3, 4, 5}, 0}));
    const Brickmap none;
    std::vector<Ray> rays = bvxtest::testRays(empty.grid, Bounds{{0, 0, 0}, {3, 4, 5}}, 500, 7);
    std::vector<Hit> hits(rays.size());
    for (const Brickmap* m : {&empty, &none}) {
        TraceStats st;
        EXPECT_TRUE(traceRays(*m, rays, hits, {}, &st).isOk());
        EXPECT_EQ(st.hits, 0u);
        EXPECT_EQ(st.capped, 0u);
        for (const Hit& h : hits) EXPECT_EQ(h.flags, 0u);
    }

    const Scene scene = quadScene();
    const auto views = scene.views();
    const Brickmap map = buildCpu(views, GridSpec::fit(32));
    const glm::vec3 lo = map.grid.origin, hi = lo + map.grid.cellSize * glm::vec3(map.grid.dims);
    const float inf = INFINITY;
    std::vector<Ray> away = {
        {hi + 1.0f, 0, {1, 1, 1}, inf},                                     // pointing away
        {{hi.x + 0.5f, 0, 0}, 0, {0, 1, 0}, inf},                           // parallel, beside the box
        {{0, 0, hi.z + 0.01f}, 0, {1, 0, 0}, inf},                          // parallel, just above a face
        {{lo.x - 1, 0, 0}, 0, {1, 0, 0}, 0.5f},                             // stops short (tmax)
        {{lo.x - 1, 0, 0}, 5.0f, {1, 0, 0}, 4.0f},                          // tmin > tmax
        {{lo.x - 1, hi.y + 1, 0}, 0, {1, 0.001f, 0}, inf},                  // passes over the box
    };
    std::vector<Hit> ah(away.size());
    std::vector<RayCost> cost(away.size());
    EXPECT_TRUE(traceRays(map, away, ah, {}, nullptr, cost).isOk());
    for (std::size_t i = 0; i < away.size(); ++i) {
        EXPECT_EQ(ah[i].flags, 0u) << "ray " << i;
        EXPECT_EQ(cost[i].cells, 0u) << "ray " << i << " entered the grid";
    }
}

TEST(Trace, OriginsInsideBricksAndOnFaces) {
    LOAD_ASSET(scene, "opensubdiv/catmark_torus.obj");
    const auto views = scene.views();
    const Bounds b = computeBounds(views);
    const Brickmap map = buildCpu(views, GridSpec::fixed(bvxtest::binaryGrid(b)));
    const GridDesc& g = map.grid;
    const float h = subCellSize(g);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::vector<Ray> rays;
    // From the centre of every occupied sub-cell, and from each of its faces, in random directions.
    for (std::uint32_t z = 0; z < 4 * g.dims.z; ++z)
        for (std::uint32_t y = 0; y < 4 * g.dims.y; ++y)
            for (std::uint32_t x = 0; x < 4 * g.dims.x; ++x) {
                if (!map.subCellOccupied(x, y, z)) continue;
                const glm::vec3 c = g.origin + h * (glm::vec3(x, y, z) + 0.5f);
                for (int f = 0; f < 4; ++f) {
                    glm::vec3 o = c;
                    if (f > 0) o[f - 1] -= 0.5f * h;  // exactly on the sub-cell face (binary lattice)
                    rays.push_back({o, 0, {u(rng), u(rng), u(rng)}, INFINITY});
                }
            }
    ASSERT_GT(rays.size(), 500u);
    expectAgree(map, rays, "inside bricks");
}

// Coincident triangles: every one in the same sub-cell lists, so only counting triangle tests
// toward the step cap bounds a ray's work (a 12 MB OBJ of 10^6 of them took over a minute a frame).
Mesh coincident(std::uint32_t n) {
    Mesh m;
    m.name = "coincident";
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    for (std::uint32_t k = 0; k < n; ++k) m.indices.insert(m.indices.end(), {0u, 1u, 2u});
    return m;
}

std::vector<Ray> downOnto(int n) {
    std::vector<Ray> rays;
    for (int i = 0; i < n; ++i) rays.push_back({{0.1f + 0.005f * float(i), 0.2f, 1.0f}, 0.0f, {0, 0, -1}, INFINITY});
    return rays;
}

TEST(Trace, StepCapCountsTriangleTests) {
    const Mesh m = coincident(20000);
    const MeshView v = m.view();
    const Brickmap map = buildCpu({&v, 1}, GridSpec::fit(16));
    const std::vector<Ray> rays = downOnto(64);
    std::vector<Hit> hits(rays.size());
    std::vector<RayCost> cost(rays.size());
    ASSERT_TRUE(traceRays(map, rays, hits, {}, nullptr, cost).isOk());
    for (std::size_t i = 0; i < rays.size(); ++i) {
        EXPECT_EQ(hits[i].flags, kHit) << i;
        EXPECT_GE(cost[i].triangleTests, 20000u) << i;
    }
    for (bool any : {false, true}) {
        TraceOptions cap;
        cap.maxSteps = 100;
        cap.anyHit = any;
        TraceStats st;
        ASSERT_TRUE(traceRays(map, rays, hits, cap, &st, cost).isOk());
        for (std::size_t i = 0; i < rays.size(); ++i) {
            EXPECT_LE(cost[i].cells + cost[i].subCells + cost[i].triangleTests, 100u) << i;
            // Closest hit must test the whole list: capped. Any hit stops at the first: a hit.
            EXPECT_EQ(hits[i].flags, any ? kHit : kCapped) << i;
        }
        EXPECT_LE(st.triangleTests, 100u * rays.size());
    }
}

TEST(Trace, StepCapIsCountedNotAMiss) {
    LOAD_ASSET(scene, "gltf/Suzanne/Suzanne.gltf");
    const auto views = scene.views();
    const Brickmap map = buildCpu(views, GridSpec::fit(64));
    const auto rays = testRays(map.grid, computeBounds(views), 2000, 5);
    std::vector<Hit> full(rays.size()), capped(rays.size());
    TraceStats fs, cs;
    EXPECT_TRUE(traceRays(map, rays, full, {}, &fs).isOk());
    TraceOptions one;
    one.maxSteps = 1;
    EXPECT_TRUE(traceRays(map, rays, capped, one, &cs).isOk());
    std::uint64_t n = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        n += capped[i].flags == kCapped;
        EXPECT_NE(capped[i].flags, kHit) << "one step cannot reach a triangle";
        if (full[i].flags == kHit) {
            EXPECT_EQ(capped[i].flags, kCapped) << "a hit became a silent miss";
        }
    }
    EXPECT_GT(n, rays.size() / 4);
    EXPECT_EQ(cs.capped, n);
    EXPECT_LE(cs.cellsVisited + cs.subCellsVisited + cs.triangleTests, rays.size());
    // A cap above every ray's cost changes nothing.
    TraceOptions big;
    big.maxSteps = 100000;
    std::vector<Hit> again(rays.size());
    TraceStats bs;
    EXPECT_TRUE(traceRays(map, rays, again, big, &bs).isOk());
    EXPECT_EQ(0, std::memcmp(again.data(), full.data(), full.size() * sizeof(Hit)));
    EXPECT_EQ(bs.capped, 0u);
    // A moderate cap: capped rays are exactly those whose uncapped walk is longer.
    TraceOptions mid;
    mid.maxSteps = 20;
    std::vector<Hit> mh(rays.size());
    std::vector<RayCost> fc(rays.size());
    EXPECT_TRUE(traceRays(map, rays, full, {}, nullptr, fc).isOk());
    EXPECT_TRUE(traceRays(map, rays, mh, mid).isOk());
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const std::uint32_t cost = fc[i].cells + fc[i].subCells + fc[i].triangleTests;
        if (cost <= 20) {
            EXPECT_EQ(0, std::memcmp(&mh[i], &full[i], sizeof(Hit))) << i;
        } else {
            EXPECT_EQ(mh[i].flags, kCapped) << i;
        }
    }
}

TEST(Trace, DeterministicAcrossThreadCounts) {
    const Scene scene = builtinScene();
    const auto views = scene.views();
    const Brickmap map = buildCpu(views, GridSpec::fit(128));
    const auto rays = testRays(map.grid, computeBounds(views), 5000, 9);
    std::vector<Hit> a(rays.size()), b(rays.size());
    TraceStats sa, sb;
    TraceOptions o1, o4;
    o1.threads = 1;
    o4.threads = 4;
    EXPECT_TRUE(traceRays(map, rays, a, o1, &sa).isOk());
    EXPECT_TRUE(traceRays(map, rays, b, o4, &sb).isOk());
    EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(Hit)));
    EXPECT_EQ(sa.cellsVisited, sb.cellsVisited);
    EXPECT_EQ(sa.subCellsVisited, sb.subCellsVisited);
    EXPECT_EQ(sa.triangleTests, sb.triangleTests);
    EXPECT_EQ(sa.hits, sb.hits);
}

// traceRays only reads the map: several threads may trace one map at once, each with its own
// worker threads, and get what one thread gets (run under TSan too).
TEST(Trace, ConcurrentCallersShareOneMap) {
    const Scene scene = builtinScene();
    const auto views = scene.views();
    const Brickmap map = buildCpu(views, GridSpec::fit(96));
    const auto rays = testRays(map.grid, computeBounds(views), 3000, 11);
    // Callers 0 and 1 trace closest hits, caller 2 any hits; each against one thread alone.
    constexpr int kCallers = 3;
    auto options = [](int c, unsigned threads) {
        TraceOptions o;
        o.threads = threads;
        o.anyHit = c == 2;
        return o;
    };
    std::vector<std::vector<Hit>> expected(kCallers, std::vector<Hit>(rays.size()));
    for (int c = 0; c < kCallers; ++c) EXPECT_TRUE(traceRays(map, rays, expected[c], options(c, 1)).isOk());
    std::vector<std::vector<Hit>> got(kCallers, std::vector<Hit>(rays.size()));
    std::vector<TraceStats> stats(kCallers);
    std::vector<std::thread> pool;
    for (int c = 0; c < kCallers; ++c) pool.emplace_back([&, c] { EXPECT_TRUE(traceRays(map, rays, got[c], options(c, 2), &stats[c]).isOk()); });
    for (auto& th : pool) th.join();
    for (int c = 0; c < kCallers; ++c) {
        EXPECT_EQ(0, std::memcmp(expected[c].data(), got[c].data(), rays.size() * sizeof(Hit))) << c;
        EXPECT_EQ(stats[c].rays, rays.size());
    }
    EXPECT_GT(stats[0].hits, rays.size() / 20);
}

TEST(Trace, ClippedGridFindsWhatIsInside) {
    // A grid that cuts the model: hits inside the grid box are found, the others are not.
    LOAD_ASSET(scene, "gltf/Suzanne/Suzanne.gltf");
    const auto views = scene.views();
    const Bounds b = computeBounds(views);
    const glm::vec3 ext = b.hi - b.lo;
    const float cell = std::max({ext.x, ext.y, ext.z}) / 10.0f;
    const GridDesc g{b.lo - 0.05f * ext, cell, {7, 11, 12}, 0};
    const Brickmap map = buildCpu(views, GridSpec::fixed(g));
    auto rays = testRays(g, b, 4000, 13);
    // Restrict the oracle to the grid box: clip each ray's [tmin, tmax] to it (slab test, double).
    const glm::dvec3 lo(g.origin), hi = lo + double(g.cellSize) * glm::dvec3(g.dims);
    std::vector<Ray> clipped;
    std::vector<Ray> kept;
    for (const Ray& r : rays) {
        double t0 = r.tmin, t1 = r.tmax;
        for (int a = 0; a < 3; ++a) {
            if (r.dir[a] == 0.0f) {
                if (r.origin[a] < lo[a] || r.origin[a] > hi[a]) t0 = 1, t1 = 0;
                continue;
            }
            double ta = (lo[a] - r.origin[a]) / r.dir[a], tb = (hi[a] - r.origin[a]) / r.dir[a];
            t0 = std::max(t0, std::min(ta, tb));
            t1 = std::min(t1, std::max(ta, tb));
        }
        if (!(t0 < t1)) continue;
        const double eps = 4.0 * traceEpsilon(g, r);
        // Rays whose clipped hit lies within eps of the box are ambiguous: both answers are right.
        Ray in = r, wide = r, narrow = r;
        in.tmin = float(t0), in.tmax = float(t1);
        wide.tmin = float(t0 - eps), wide.tmax = float(t1 + eps);
        narrow.tmin = float(t0 + eps), narrow.tmax = float(t1 - eps);
        std::vector<Hit> hw(1), hn(1);
        EXPECT_TRUE(traceRaysBruteForce(map, std::span(&wide, 1), hw, {}).isOk());
        EXPECT_TRUE(traceRaysBruteForce(map, std::span(&narrow, 1), hn, {}).isOk());
        if ((hw[0].flags & kHit) != (hn[0].flags & kHit) || (hw[0].flags & hn[0].flags & kHit && hw[0].tri != hn[0].tri)) continue;
        clipped.push_back(in);
        kept.push_back(r);
    }
    ASSERT_GT(kept.size(), 2000u);
    std::vector<Hit> hit(kept.size()), bf(kept.size());
    EXPECT_TRUE(traceRays(map, kept, hit, {}).isOk());
    EXPECT_TRUE(traceRaysBruteForce(map, clipped, bf, {}).isOk());
    const auto c = compareHits(g, kept, hit, bf, false);
    EXPECT_EQ(c.mismatches, 0u) << c.first;
    EXPECT_GT(c.hits, 200u);
}

}  // namespace
