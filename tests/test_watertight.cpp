// Stage `trace`, watertightness (Embree's verify suite has the same check): rays from inside closed
// meshes — a cube on the lattice, a rotated cube, an icosphere and five subdivided cages — in random
// directions and aimed exactly at every vertex and at points on every edge, all hit: 0 leaks, on
// the CPU tracer, the brute-force oracle and the Vulkan tracer, over more than a million rays.
// Independent of the tracer: the meshes are checked closed (every edge in exactly two triangles,
// once each way) and each origin inside by its generalized winding number, in double.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <numbers>
#include <random>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "assets.h"
#include "edge_cases.h"
#include "brickvox/builder.h"
#include "brickvox/subdivision.h"
#include "brickvox/trace.h"
#include "brickvox/trace_vulkan.h"
#include "trace/intersect.h"
#include "trace_rays.h"
#include "vk_test.h"

using namespace bvx;

namespace {

Mesh cube(const glm::mat3& rot, glm::vec3 centre) {
    Mesh m;
    m.name = "cube";
    for (int i = 0; i < 8; ++i) m.positions.push_back(centre + rot * glm::vec3(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1));
    // Two triangles per face, outward winding.
    const std::uint32_t q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : q) m.indices.insert(m.indices.end(), {f[0], f[1], f[2], f[0], f[2], f[3]});
    return m;
}

// An icosahedron subdivided `levels` times, vertices projected to the sphere (shared, indexed).
Mesh icosphere(int levels, glm::vec3 centre, float radius) {
    const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
    std::vector<glm::vec3> p = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    for (auto& v : p) v = glm::normalize(v);
    std::vector<std::uint32_t> f = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7, 1, 8,
                                    3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
    for (int l = 0; l < levels; ++l) {
        std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
        auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
            const auto key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            p.push_back(glm::normalize(p[a] + p[b]));
            return mid[key] = std::uint32_t(p.size() - 1);
        };
        std::vector<std::uint32_t> g;
        for (std::size_t i = 0; i < f.size(); i += 3) {
            const std::uint32_t a = f[i], b = f[i + 1], c = f[i + 2], ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
            g.insert(g.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
        }
        f.swap(g);
    }
    Mesh m;
    m.name = "icosphere";
    for (const auto& v : p) m.positions.push_back(centre + radius * v);
    m.indices = f;
    return m;
}

// Every undirected edge in exactly two triangles, once in each direction.
bool closedAndOriented(const Mesh& m) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
    for (std::size_t i = 0; i < m.indices.size(); i += 3)
        for (int k = 0; k < 3; ++k) ++directed[{m.indices[i + k], m.indices[i + (k + 1) % 3]}];
    for (const auto& [e, n] : directed) {
        if (n != 1) return false;
        auto back = directed.find({e.second, e.first});
        if (back == directed.end() || back->second != 1) return false;
    }
    return !directed.empty();
}

// Generalized winding number of point o (van Oosterom–Strackee solid angles), in double: ±1
// inside a closed mesh, 0 outside.
double windingNumber(const Mesh& m, glm::dvec3 o) {
    double sum = 0.0;
    for (std::size_t i = 0; i < m.indices.size(); i += 3) {
        const glm::dvec3 a = glm::dvec3(m.positions[m.indices[i]]) - o, b = glm::dvec3(m.positions[m.indices[i + 1]]) - o,
                         c = glm::dvec3(m.positions[m.indices[i + 2]]) - o;
        const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
        const double num = glm::dot(a, glm::cross(b, c));
        const double den = la * lb * lc + glm::dot(a, b) * lc + glm::dot(b, c) * la + glm::dot(c, a) * lb;
        sum += 2.0 * std::atan2(num, den);
    }
    return sum / (4.0 * std::numbers::pi);
}

// Rays from `origins` (all inside): per origin, one at each vertex, one at each edge's midpoint and
// one at a random point of each edge (directions p - o, so the ray is aimed exactly there up to
// the rounding of the direction), plus `randomPerOrigin` uniformly random directions.
std::vector<Ray> insideRays(const Mesh& m, const std::vector<glm::vec3>& origins, std::size_t randomPerOrigin, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f), n11(-1.0f, 1.0f);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
    for (std::size_t i = 0; i < m.indices.size(); i += 3)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = m.indices[i + k], b = m.indices[i + (k + 1) % 3];
            if (a < b) edges.emplace_back(a, b);
        }
    std::vector<Ray> rays;
    auto add = [&](glm::vec3 o, glm::vec3 d) {
        Ray r{};
        r.origin = o;
        r.dir = d;
        r.tmin = 0.0f;
        r.tmax = INFINITY;
        rays.push_back(r);
    };
    for (const glm::vec3& o : origins) {
        for (const glm::vec3& v : m.positions) add(o, v - o);
        for (const auto& [a, b] : edges) {
            const glm::vec3 pa = m.positions[a], pb = m.positions[b];
            add(o, 0.5f * (pa + pb) - o);
            add(o, pa + u01(rng) * (pb - pa) - o);
        }
        for (std::size_t i = 0; i < randomPerOrigin; ++i) {
            glm::vec3 d;
            do d = glm::vec3(n11(rng), n11(rng), n11(rng));
            while (glm::dot(d, d) > 1.0f || glm::dot(d, d) < 1e-4f);
            add(o, d);
        }
    }
    return rays;
}

// `count` points of m's bounding box (shrunk a little) whose winding number is 1 (clearly inside).
std::vector<glm::vec3> insidePoints(const Mesh& m, std::size_t count, unsigned seed) {
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (const auto& p : m.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.05f, 0.95f);
    std::vector<glm::vec3> out;
    for (int tries = 0; out.size() < count && tries < 10000; ++tries) {
        const glm::vec3 o = lo + glm::vec3(u(rng), u(rng), u(rng)) * (hi - lo);
        if (std::fabs(std::fabs(windingNumber(m, glm::dvec3(o))) - 1.0) < 1e-6) out.push_back(o);
    }
    return out;
}

struct Case {
    std::string name;
    Mesh mesh;
    std::vector<Ray> rays;
};

// The closed meshes and their rays (over a million in all). Fails if a cage is missing under CI.
std::vector<Case> cases() {
    std::vector<Case> out;
    auto add = [&](Mesh m, std::size_t origins, std::size_t randomPerOrigin) {
        EXPECT_TRUE(closedAndOriented(m)) << m.name << " is not a closed, consistently wound mesh";
        const std::vector<glm::vec3> o = insidePoints(m, origins, 7);
        EXPECT_EQ(o.size(), origins) << m.name << ": not enough interior points";
        std::vector<Ray> rays = insideRays(m, o, randomPerOrigin, 11);
        out.push_back({m.name, std::move(m), std::move(rays)});
    };
    // On the binary lattice: faces, edges and corners on sub-cell planes.
    add(cube(glm::mat3(1.0f), glm::vec3(0.0f)), 3000, 40);
    const glm::vec3 ax(0.36f, 0.48f, 0.8f), ay(0.8f, -0.6f, 0.0f);  // orthonormal
    add(cube(glm::mat3(ax, ay, glm::cross(ax, ay)) * 1.7f, glm::vec3(0.3f, -0.2f, 0.1f)), 3000, 40);
    add(icosphere(4, glm::vec3(0.1f, 0.2f, -0.3f), 1.3f), 20, 2000);
    const std::pair<const char*, int> cages[] = {{"opensubdiv/catmark_cube.obj", 3},
                                                 {"opensubdiv/catmark_torus.obj", 2},
                                                 {"opensubdiv/catmark_pyramid.obj", 3},
                                                 {"opensubdiv/loop_cube.obj", 3},
                                                 {"opensubdiv/loop_icosahedron.obj", 3}};
    for (const auto& [rel, level] : cages) {
        const std::string path = bvxtest::asset(rel);
        if (!std::filesystem::exists(path)) {
            if (bvxtest::inCI()) ADD_FAILURE() << "missing test asset (CI=true): " << path;
            continue;
        }
        auto scheme = subdivSchemeFromFileName(path);
        auto cage = loadSubdivObj(path, scheme.value_or(SubdivScheme::CatmullClark));
        EXPECT_TRUE(cage.isOk()) << cage.status().message();
        if (!cage) continue;
        auto surf = SubdivSurface::create(*cage, level);
        EXPECT_TRUE(surf.isOk()) << surf.status().message();
        if (!surf) continue;
        Mesh m;
        m.name = rel;
        EXPECT_TRUE(surf->refineCpu(cage->points, m.positions).isOk());
        m.indices.assign(surf->triangles().begin(), surf->triangles().end());
        add(std::move(m), 6, 2000);
    }
    return out;
}

const std::vector<Case>& sharedCases() {
    static const std::vector<Case> c = cases();
    return c;
}

std::vector<GridSpec> gridsFor(const Mesh& m) {
    Bounds b;
    for (const auto& p : m.positions) b.extend(p);
    return {GridSpec::fit(64), GridSpec::fixed(bvxtest::binaryGrid(b))};
}

// Rays of `hits` that missed, with the first few named.
std::size_t leaks(const std::vector<Ray>& rays, const std::vector<Hit>& hits, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        if ((hits[i].flags & kHit) && hits[i].t > 0.0f) continue;
        if (++n <= 3) {
            const Ray& r = rays[i];
            ADD_FAILURE() << what << ": ray " << i << " leaks (flags " << hits[i].flags << "): o=(" << r.origin.x << ", " << r.origin.y
                          << ", " << r.origin.z << ") d=(" << r.dir.x << ", " << r.dir.y << ", " << r.dir.z << ")";
        }
    }
    return n;
}

TEST(Watertight, MeshesAreClosedAndEnoughRays) {
    std::size_t rays = 0;
    for (const Case& c : sharedCases()) rays += c.rays.size();
    EXPECT_GE(rays, 1000000u);
    EXPECT_GE(sharedCases().size(), bvxtest::inCI() ? 8u : 3u);
}

TEST(Watertight, CpuTracerNoLeaks) {
    auto b = Builder::create({});
    ASSERT_TRUE(b.isOk());
    std::size_t total = 0, traced = 0;
    for (const Case& c : sharedCases()) {
        const MeshView v = c.mesh.view();
        for (const GridSpec& spec : gridsFor(c.mesh)) {
            ASSERT_TRUE((*b)->build({&v, 1}, spec).isOk()) << c.name;
            std::vector<Hit> hits(c.rays.size());
            EXPECT_TRUE(traceRays((*b)->result(), c.rays, hits, {}).isOk());
            total += leaks(c.rays, hits, c.name + " (CPU tracer, " + (spec.fitted ? "fitted" : "binary") + " grid)");
            TraceOptions any;
            any.anyHit = true;
            EXPECT_TRUE(traceRays((*b)->result(), c.rays, hits, any).isOk());
            total += leaks(c.rays, hits, c.name + " (CPU tracer, any hit)");
            traced += 2 * c.rays.size();
        }
    }
    EXPECT_EQ(total, 0u) << "leaking rays of " << traced;
}

// The triangle test alone, without the walk: every ray of the small meshes, a sample of the rest.
TEST(Watertight, BruteForceNoLeaks) {
    auto b = Builder::create({});
    ASSERT_TRUE(b.isOk());
    std::size_t total = 0;
    for (const Case& c : sharedCases()) {
        const MeshView v = c.mesh.view();
        ASSERT_TRUE((*b)->build({&v, 1}, GridSpec::fit(16)).isOk()) << c.name;
        const std::size_t stride = c.mesh.triangleCount() > 100 ? c.mesh.triangleCount() / 40 : 1;
        std::vector<Ray> sample;
        for (std::size_t i = 0; i < c.rays.size(); i += stride) sample.push_back(c.rays[i]);
        std::vector<Hit> hits(sample.size());
        EXPECT_TRUE(traceRaysBruteForce((*b)->result(), sample, hits, {}).isOk());
        total += leaks(sample, hits, c.name + " (brute force)");
    }
    EXPECT_EQ(total, 0u);
}

TEST(Watertight, VulkanTracerNoLeaks) {
    auto vk = bvxtest::makeBuilder(bvxtest::vulkanDesc());
    if (!vk) GTEST_SKIP() << "no Vulkan device";
    auto tracer = VulkanTracer::create(*vk);
    ASSERT_TRUE(tracer.isOk()) << tracer.status().message();
    std::size_t total = 0;
    for (const Case& c : sharedCases()) {
        const MeshView v = c.mesh.view();
        for (const GridSpec& spec : gridsFor(c.mesh)) {
            ASSERT_TRUE(vk->build({&v, 1}, spec).isOk()) << c.name;
            std::vector<Hit> hits(c.rays.size());
            ASSERT_TRUE((*tracer)->trace(c.rays, hits, {}).isOk());
            total += leaks(c.rays, hits, c.name + " (Vulkan tracer, " + (spec.fitted ? "fitted" : "binary") + " grid)");
        }
    }
    EXPECT_EQ(total, 0u);
    tracer->reset();
    vk.reset();
    EXPECT_EQ(bvxtest::validationMessages().load(), 0) << "validation messages";
}

// The edge function's sign is exact where the rounded products cancel (the float difference alone
// gives 0 for many of these cases, and a zero counts as inside).
TEST(Watertight, EdgeFunctionSignIsExact) {
    std::size_t wrong = 0, cancelled = 0;
    const auto cases = bvxtest::edgeFunctionCases(200000, 20261216);
    for (const auto& [a, b, c, d] : cases) {
        const float e = detail::edgeFunction(a, b, c, d);
        const int sign = e > 0 ? 1 : e < 0 ? -1 : 0, exact = bvxtest::exactEdgeSign(a, b, c, d);
        cancelled += a * b == c * d && exact != 0;
        if (sign != exact && ++wrong <= 5) ADD_FAILURE() << std::hexfloat << a << " * " << b << " - " << c << " * " << d << ": " << e;
    }
    EXPECT_EQ(wrong, 0u) << "of " << cases.size();
    EXPECT_GT(cancelled, cases.size() / 10) << "the cases must exercise the cancellation";
}

// Found by `brickvox trace stadium --check`: a 2 cm Suzanne triangle 185 m from the camera, seen
// nearly edge-on, its three edges almost pointing at a ray passing 140 m away. Each float edge
// function was one ulp of its products or zero, so the float test accepted it (t = 341.4);
// the ray does not come near it.
TEST(Watertight, FarEdgeOnSliverIsNotHit) {
    auto f = [](const char* hex) { return std::strtof(hex, nullptr); };
    Mesh m;
    m.positions = {{f("-0x1.8fb8p+6"), f("0x1.17ffap-3"), f("0x1.4f9ffcp-1")},
                   {f("-0x1.8fce2p+6"), f("0x1.cb7f6p-4"), f("0x1.57dff4p-1")},
                   {f("-0x1.8fb58p+6"), f("0x1.0afff8p-3"), f("0x1.5be004p-1")}};
    m.indices = {0, 1, 2};
    const Ray ray{{f("0x1.5a8ec4p+7"), f("0x1.fbeefap+6"), f("0x1.3b0d6cp+8")}, 0.0f,
                  {f("-0x1.8f1a04p-2"), f("-0x1.c5bf92p-7"), f("-0x1.d77566p-1")}, INFINITY};
    auto b = Builder::create({});
    ASSERT_TRUE(b.isOk());
    const MeshView v = m.view();
    ASSERT_TRUE((*b)->build({&v, 1}, GridSpec::fit(16)).isOk());
    std::vector<Hit> hit(1);
    ASSERT_TRUE(traceRaysBruteForce((*b)->result(), {&ray, 1}, hit, {}).isOk());
    EXPECT_EQ(hit[0].flags, 0u) << "t " << hit[0].t;
    // The triangle itself is hit: a ray along its normal through its centroid.
    const glm::vec3 centre = (m.positions[0] + m.positions[1] + m.positions[2]) / 3.0f;
    const glm::vec3 normal = glm::normalize(glm::cross(m.positions[1] - m.positions[0], m.positions[2] - m.positions[0]));
    const Ray toward{centre + normal, 0.0f, -normal, INFINITY};
    ASSERT_TRUE(traceRaysBruteForce((*b)->result(), {&toward, 1}, hit, {}).isOk());
    EXPECT_EQ(hit[0].flags, kHit);
}

}  // namespace
