// Stage `trace` (CPU) against an oracle that shares no code with it: Embree 3 in robust mode, on the
// same triangles and rays. The brute-force oracle of test_trace uses the tracer's own triangle
// test, so a wrong triangle test would pass there; here the intersection and the traversal are
// Embree's. Every model, the built-in scene, a fitted and a binary grid, the eight ray kinds of
// trace_rays.h and camera rays.
//
// What must hold, per ray: both miss, or both hit at the same t (the same triangle, or two
// triangles tied at that t). The two watertight tests differ in rounding, so they may disagree
// where a ray grazes: it crosses a triangle within 1e-4 (barycentric) of an edge of the mesh's
// silhouette or a vertex, runs in the triangle's plane, or starts (or ends) on the surface, where
// t = tmin up to rounding. Such rays are counted and must stay rare; any other disagreement is a
// failure.
#include <gtest/gtest.h>

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "assets.h"
#include "brickvox/builder.h"
#include "brickvox/io.h"
#include "brickvox/trace.h"
#include "trace_rays.h"

using namespace bvx;

namespace {

// One Embree scene of a brickmap's triangle records (the triangles as given, in the tracer's
// numbering, so triangle ids compare directly).
class EmbreeScene {
public:
    explicit EmbreeScene(const Brickmap& map) {
        mDevice = rtcNewDevice("threads=1");
        mScene = rtcNewScene(mDevice);
        rtcSetSceneFlags(mScene, RTC_SCENE_FLAG_ROBUST);
        rtcSetSceneBuildQuality(mScene, RTC_BUILD_QUALITY_HIGH);
        const std::size_t n = map.triangles.size();
        RTCGeometry g = rtcNewGeometry(mDevice, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* vb = static_cast<float*>(
            rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * n));
        auto* ib = static_cast<unsigned*>(
            rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), n));
        for (std::size_t i = 0; i < n; ++i) {
            const auto& t = map.triangles[i];
            const glm::vec3 v[3] = {{t.v0.x, t.v0.y, t.v0.z}, {t.v1.x, t.v1.y, t.v1.z}, {t.v2.x, t.v2.y, t.v2.z}};
            for (int k = 0; k < 3; ++k) {
                for (int a = 0; a < 3; ++a) vb[9 * i + 3 * k + a] = v[k][a];
                ib[3 * i + k] = unsigned(3 * i + k);
            }
        }
        rtcCommitGeometry(g);
        rtcAttachGeometry(mScene, g);
        rtcReleaseGeometry(g);
        rtcCommitScene(mScene);
    }
    ~EmbreeScene() {
        rtcReleaseScene(mScene);
        rtcReleaseDevice(mDevice);
    }
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    bool ok() const { return rtcGetDeviceError(mDevice) == RTC_ERROR_NONE; }

    // Closest hit: t (inf for a miss), triangle, barycentrics.
    struct Result {
        float t = INFINITY, u = 0, v = 0;
        std::uint32_t tri = kNoTriangle;
    };
    Result intersect(const Ray& r) const {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRayHit rh{};
        setRay(rh.ray, r);
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(mScene, &ctx, &rh);
        Result out;
        if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) out = {rh.ray.tfar, rh.hit.u, rh.hit.v, rh.hit.primID};
        return out;
    }
    bool occluded(const Ray& r) const {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRay ray{};
        setRay(ray, r);
        rtcOccluded1(mScene, &ctx, &ray);
        return ray.tfar == -INFINITY;
    }

private:
    static void setRay(RTCRay& out, const Ray& r) {
        out.org_x = r.origin.x, out.org_y = r.origin.y, out.org_z = r.origin.z;
        out.dir_x = r.dir.x, out.dir_y = r.dir.y, out.dir_z = r.dir.z;
        out.tnear = r.tmin;
        out.tfar = r.tmax;
        out.mask = 0xFFFFFFFFu;
        out.flags = 0;
        out.time = 0.0f;
    }
    RTCDevice mDevice = nullptr;
    RTCScene mScene = nullptr;
};

// The closest barycentric distance to an edge of the hit triangle, and whether the ray runs (nearly)
// in the triangle's plane: the two ways two correct watertight tests may disagree.
bool grazes(const Brickmap& map, const Ray& r, std::uint32_t tri, float u, float v) {
    if (tri >= map.triangles.size()) return false;
    const auto& t = map.triangles[tri];
    const glm::dvec3 a(t.v0.x, t.v0.y, t.v0.z), b(t.v1.x, t.v1.y, t.v1.z), c(t.v2.x, t.v2.y, t.v2.z);
    const glm::dvec3 n = glm::cross(b - a, c - a), d(r.dir);
    const double nl = glm::length(n), dl = glm::length(d);
    if (nl == 0.0 || dl == 0.0) return true;
    if (std::fabs(glm::dot(n, d)) <= 1e-4 * nl * dl) return true;
    return std::min({double(u), double(v), 1.0 - double(u) - double(v)}) <= 1e-4;
}

struct Tally {
    std::size_t rays = 0, hits = 0, grazing = 0, bad = 0;
    std::string first;
};

// Traces `rays` (tmin clamped to 0: Embree's tnear is never negative) through `map` and through
// Embree on `embreeMap`'s triangles (`map`'s unless given) and compares.
Tally compareWithEmbree(const Brickmap& map, std::vector<Ray> rays, const Brickmap* embreeMap = nullptr) {
    for (Ray& r : rays) r.tmin = std::max(r.tmin, 0.0f);
    std::vector<Hit> ours(rays.size()), ourAny(rays.size());
    EXPECT_TRUE(traceRays(map, rays, ours, {}).isOk());
    TraceOptions any;
    any.anyHit = true;
    EXPECT_TRUE(traceRays(map, rays, ourAny, any).isOk());
    const EmbreeScene embree(embreeMap ? *embreeMap : map);
    EXPECT_TRUE(embree.ok());
    const Bounds gb{map.grid.origin, map.grid.origin + map.grid.cellSize * glm::vec3(map.grid.dims)};
    const double extent = glm::length(gb.hi - gb.lo);

    Tally tally;
    std::ostringstream os;
    os.precision(9);
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const Ray& r = rays[i];
        const Hit& h = ours[i];
        const EmbreeScene::Result e = embree.intersect(r);
        const bool ourHit = (h.flags & kHit) != 0, theirHit = e.tri != kNoTriangle;
        ++tally.rays;
        tally.hits += theirHit;
        const double dl = glm::length(glm::dvec3(r.dir));
        // Float rounding of the coordinates involved: relative 1e-5 of the scene, in units of t.
        const double tol = 1e-5 * (std::fabs(double(theirHit ? e.t : h.t)) + (extent + glm::length(glm::dvec3(r.origin))) / dl);
        // A hit either side may take or leave: it grazes, or lies at the ends of the ray's window.
        auto ambiguous = [&](float t, std::uint32_t tri, float u, float v) {
            return grazes(map, r, tri, u, v) || std::fabs(double(t) - double(r.tmin)) <= tol ||
                   (std::isfinite(r.tmax) && std::fabs(double(t) - double(r.tmax)) <= tol);
        };
        std::string why;
        if (ourHit != theirHit) {
            if (ourHit ? ambiguous(h.t, h.tri, h.u, h.v) : ambiguous(e.t, e.tri, e.u, e.v)) ++tally.grazing;
            else why = ourHit ? "brickvox hits, Embree misses" : "Embree hits, brickvox misses";
        } else if (ourHit && std::fabs(double(h.t) - double(e.t)) > tol) {
            // The nearer of the two hits was one the other side could leave.
            if (h.t < e.t ? ambiguous(h.t, h.tri, h.u, h.v) : ambiguous(e.t, e.tri, e.u, e.v)) ++tally.grazing;
            else why = h.tri == e.tri ? "same triangle, different t" : "different triangles at different t";
        }
        // Any hit: each implementation agrees with its own closest hit (a hit exists or not).
        if (why.empty() && bool(ourAny[i].flags & kHit) != ourHit) why = "brickvox any-hit disagrees with its closest hit";
        if (why.empty() && embree.occluded(r) != theirHit) why = "Embree occluded disagrees with its closest hit";
        if (why.empty()) continue;
        if (++tally.bad <= 5)
            os << "\n  ray " << i << " o=(" << r.origin.x << "," << r.origin.y << "," << r.origin.z << ") d=(" << r.dir.x << ","
               << r.dir.y << "," << r.dir.z << ") [" << r.tmin << "," << r.tmax << "]: " << why << ": brickvox tri " << h.tri
               << " t " << h.t << ", Embree tri " << e.tri << " t " << e.t;
    }
    tally.first = os.str();
    return tally;
}

Brickmap buildCpu(std::span<const MeshView> views, const GridSpec& spec) {
    auto b = Builder::create({});
    EXPECT_TRUE(b.isOk());
    const Status s = (*b)->build(views, spec);
    EXPECT_TRUE(s.isOk()) << s.message();
    return (*b)->result();
}

void expectAgreesWithEmbree(const Scene& scene, const std::string& what) {
    const auto views = scene.views();
    const Bounds b = computeBounds(views);
    std::size_t rays = 0, grazing = 0;
    for (int g = 0; g < 2; ++g) {
        const Brickmap map = g == 0 ? buildCpu(views, GridSpec::fit(64)) : buildCpu(views, GridSpec::fixed(bvxtest::binaryGrid(b)));
        ASSERT_GT(map.triangles.size(), 0u) << what;
        std::vector<Ray> all = bvxtest::testRays(map.grid, b, 8000, 11 + unsigned(g));
        const auto camera = generatePrimaryRays(defaultCamera(b), 64, 64);
        all.insert(all.end(), camera.begin(), camera.end());
        const Tally t = compareWithEmbree(map, all);
        const std::string where = what + (g == 0 ? " @64" : " binary grid");
        EXPECT_EQ(t.bad, 0u) << where << ":" << t.first;
        EXPECT_GT(t.hits, t.rays / 20) << where << ": too few hits to mean anything";
        rays += t.rays;
        grazing += t.grazing;
    }
    // Grazing disagreements are legitimate but must be rare (a few per thousand rays at most).
    std::printf("%s: %zu rays, %zu grazing or at the window's ends\n", what.c_str(), rays, grazing);
    EXPECT_LE(grazing, rays / 200) << what << ": " << grazing << " grazing disagreements in " << rays << " rays";
}

class TraceEmbreeAssets : public ::testing::TestWithParam<const char*> {};

TEST_P(TraceEmbreeAssets, AgreesWithEmbree) {
    const std::string path = bvxtest::asset(GetParam());
    BVX_REQUIRE_ASSET(path);
    auto scene = loadScene(path);
    ASSERT_TRUE(scene.isOk()) << scene.status().message();
    expectAgreesWithEmbree(*scene, GetParam());
}

INSTANTIATE_TEST_SUITE_P(Assets, TraceEmbreeAssets, ::testing::ValuesIn(kAllModels), bvxtest::modelParamName);

TEST(TraceEmbree, BuiltinScene) { expectAgreesWithEmbree(builtinScene(), "built-in scene"); }

// The comparison can fail: Embree given the quad with one vertex moved by 0.01 along z (brickvox
// keeps the original) disagrees on the t of the rays that hit the tilted triangle.
TEST(TraceEmbree, DetectsADifferentTriangle) {
    Scene s;
    Mesh m;
    m.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    m.indices = {0, 1, 2, 0, 2, 3};
    s.meshes.push_back(m);
    const Brickmap map = buildCpu(s.views(), GridSpec::fit(16));
    std::vector<Ray> rays;
    for (int i = 0; i < 100; ++i) rays.push_back(Ray{{-0.99f + 0.0198f * float(i), 0.5f, 2.0f}, 0.0f, {0.0f, 0.0f, -1.0f}, INFINITY});
    const Tally same = compareWithEmbree(map, rays);
    EXPECT_EQ(same.bad, 0u) << same.first;
    EXPECT_EQ(same.hits, rays.size());
    Brickmap moved = map;
    ASSERT_EQ(moved.triangles.size(), 2u);
    moved.triangles[1].v2.z += 0.01f;  // (-1, 1, 0) of the triangle (0, 2, 3)
    const Tally differ = compareWithEmbree(map, rays, &moved);
    EXPECT_GT(differ.bad, 10u) << "a moved vertex went unnoticed";
}

}  // namespace
