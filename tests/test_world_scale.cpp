// World-scale addressing: a grid whose box needs more than 2^32 cell keys (64-bit keys: the CPU's
// packed entries, the GPU's two-word keys and wide radix sort) builds on both backends, the same
// bit for bit, passes the OpenVDB sandwich, and costs bytes by its content, not by its box.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ostream>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "brickmap_compare.h"
#include "brickvox/builder.h"
#include "brickvox/grid.h"
#include "brickvox/trace.h"
#include "brickvox/trace_vulkan.h"
#include "brickvox/vdb.h"
#include "soup.h"
#include "vk_test.h"

using namespace bvx;
using bvxtest::Soup;

namespace {

// A closed sphere of radius r at c: an octahedron subdivided `levels` times (8 * 4^levels triangles).
Soup sphere(glm::vec3 c, float r, int levels) {
    std::vector<glm::vec3> tris = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 1, 0}, {-1, 0, 0}, {0, 0, 1},
                                   {-1, 0, 0}, {0, -1, 0}, {0, 0, 1}, {0, -1, 0}, {1, 0, 0}, {0, 0, 1},
                                   {0, 1, 0}, {1, 0, 0}, {0, 0, -1}, {-1, 0, 0}, {0, 1, 0}, {0, 0, -1},
                                   {0, -1, 0}, {-1, 0, 0}, {0, 0, -1}, {1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
    for (int l = 0; l < levels; ++l) {
        std::vector<glm::vec3> next;
        for (std::size_t t = 0; t < tris.size(); t += 3) {
            const glm::vec3 a = tris[t], b = tris[t + 1], d = tris[t + 2];
            const glm::vec3 ab = glm::normalize(a + b), bd = glm::normalize(b + d), da = glm::normalize(d + a);
            next.insert(next.end(), {a, ab, da, ab, b, bd, da, bd, d, ab, bd, da});
        }
        tris.swap(next);
    }
    Soup s;
    for (const glm::vec3& p : tris) s.pos.push_back(c + r * p);
    return s;
}

// Nine spheres on a side x side square, their heights spread so that the scene's box is exactly
// side x height x side: corners, edge midpoints and the centre, one of them at the top.
std::vector<Soup> nineOnASquare(float side, float height, float r) {
    std::vector<Soup> parts;
    for (int i = 0; i < 9; ++i) {
        const float x = r + (side - 2 * r) * float(i % 3) / 2, z = r + (side - 2 * r) * float(i / 3) / 2;
        const float y = r + (height - 2 * r) * float((i * 5) % 9) / 8;
        parts.push_back(sphere({x, y, z}, r, 3));
    }
    return parts;
}

std::vector<MeshView> views(const std::vector<Soup>& parts) {
    std::vector<MeshView> v;
    for (const Soup& s : parts) v.push_back(s.view());
    return v;
}

struct WorldCase {
    const char* name;
    float side, height, radius, cellSize;  // sub-cells of cellSize / 4
};
// 200 m x 20 m x 200 m at sub-cells of 2^-7 m, and 1 km x 50 m x 1 km at 2^-5 m.
const WorldCase kCases[] = {{"square200m", 200.0f, 20.0f, 0.4f, 0x1p-5f}, {"square1km", 1000.0f, 50.0f, 1.0f, 0x1p-3f}};

void PrintTo(const WorldCase& w, std::ostream* os) { *os << w.name; }

class WorldScale : public ::testing::TestWithParam<WorldCase> {};

// The CPU build: more than 2^32 keys, sandwich 0 / 0, bytes within 2x those of the parts built one
// by one on the same lattice.
TEST_P(WorldScale, CpuBuildValidatesAndCostsItsContent) {
    const WorldCase& w = GetParam();
    const std::vector<Soup> parts = nineOnASquare(w.side, w.height, w.radius);
    const std::vector<MeshView> v = views(parts);
    const GridSpec spec = GridSpec::anchoredAt(w.cellSize);
    auto b = Builder::create(BuilderDesc{});
    ASSERT_TRUE(b) << b.status().message();
    ASSERT_TRUE((*b)->build(v, spec).isOk());
    const Brickmap world = (*b)->result();
    EXPECT_GT(layout::bvxKeySpace(world.grid.dims), std::uint64_t(1) << 32) << w.name;
    EXPECT_GE(float(world.grid.dims.x) * world.grid.cellSize, w.side);
    auto counts = validateOccupancy(world);
    ASSERT_TRUE(counts) << counts.status().message();
    EXPECT_EQ(counts->missed, 0u) << w.name;
    EXPECT_EQ(counts->spurious, 0u) << w.name;
    EXPECT_GT(counts->checked, 0u);
    std::uint64_t partBytes = 0;
    for (const MeshView& p : v) {
        ASSERT_TRUE((*b)->build({&p, 1}, spec).isOk());
        partBytes += (*b)->result().byteSize();
    }
    std::printf("%s: %ux%ux%u cells, 2^%.1f keys, %zu bricks, %llu bytes; parts one by one %llu bytes (%.2fx)\n", w.name,
                world.grid.dims.x, world.grid.dims.y, world.grid.dims.z, std::log2(double(layout::bvxKeySpace(world.grid.dims))),
                world.brickCount(), (unsigned long long)world.byteSize(), (unsigned long long)partBytes,
                double(world.byteSize()) / double(partBytes));
    EXPECT_LE(world.byteSize(), 2 * partBytes) << w.name;
}

// The Vulkan build (two-word keys, the wide sort) equals the CPU's buffer for buffer.
TEST_P(WorldScale, VulkanEqualsCpu) {
    const WorldCase& w = GetParam();
    const std::vector<Soup> parts = nineOnASquare(w.side, w.height, w.radius);
    const std::vector<MeshView> v = views(parts);
    const GridSpec spec = GridSpec::anchoredAt(w.cellSize);
    auto cpu = Builder::create(BuilderDesc{});
    ASSERT_TRUE(cpu && (*cpu)->build(v, spec).isOk());
    const int before = bvxtest::validationMessages();
    auto vk = bvxtest::makeBuilder(bvxtest::vulkanDesc());
    ASSERT_TRUE(vk);
    for (int frame = 0; frame < 2; ++frame) {  // the first grows the key capacity and rebuilds
        Status st = vk->build(v, spec);
        ASSERT_TRUE(st.isOk()) << st.message();
        EXPECT_EQ(bvxtest::firstDifference((*cpu)->result(), vk->result()), "") << w.name << " frame " << frame;
    }
    EXPECT_EQ(bvxtest::validationMessages(), before);
}

// Rays at the spheres from up to 20 m away: the CPU tracer equals the brute-force oracle, and the
// Vulkan tracer (on the Vulkan build) the CPU tracer.
TEST_P(WorldScale, TracesEqualTheOracleOnBothBackends) {
    const WorldCase& w = GetParam();
    const std::vector<Soup> parts = nineOnASquare(w.side, w.height, w.radius);
    const std::vector<MeshView> v = views(parts);
    const GridSpec spec = GridSpec::anchoredAt(w.cellSize);
    auto cpu = Builder::create(BuilderDesc{});
    ASSERT_TRUE(cpu && (*cpu)->build(v, spec).isOk());
    const Brickmap& map = (*cpu)->result();
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::vector<Ray> rays;
    for (const Soup& s : parts) {
        const glm::vec3 c = s.pos[0] - glm::vec3(w.radius, 0, 0);  // the first vertex is (r, 0, 0) from the centre
        for (int i = 0; i < 300; ++i) {
            const glm::vec3 from = c + 20.0f * glm::vec3(u(rng), u(rng), u(rng));
            const glm::vec3 at = c + 1.2f * w.radius * glm::vec3(u(rng), u(rng), u(rng));
            rays.push_back(Ray{from, 0.0f, at - from, 1e30f});
        }
    }
    std::vector<Hit> hits(rays.size()), oracle(rays.size()), gpu(rays.size());
    TraceStats st;
    ASSERT_TRUE(traceRays(map, rays, hits, TraceOptions{}, &st).isOk());
    ASSERT_TRUE(traceRaysBruteForce(map, rays, oracle, TraceOptions{}).isOk());
    EXPECT_GT(st.hits, rays.size() / 4) << w.name;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        ASSERT_EQ(hits[i].flags, oracle[i].flags) << w.name << " ray " << i;
        ASSERT_EQ(hits[i].tri, oracle[i].tri) << w.name << " ray " << i;
    }
    auto vk = bvxtest::makeBuilder(bvxtest::vulkanDesc());
    ASSERT_TRUE(vk);
    ASSERT_TRUE(vk->build(v, spec).isOk());
    auto tracer = VulkanTracer::create(*vk);
    ASSERT_TRUE(tracer) << tracer.status().message();
    ASSERT_TRUE((*tracer)->trace(rays, gpu, TraceOptions{}).isOk());
    for (std::size_t i = 0; i < rays.size(); ++i) {
        ASSERT_EQ(gpu[i].flags, hits[i].flags) << w.name << " ray " << i;
        ASSERT_EQ(gpu[i].tri, hits[i].tri) << w.name << " ray " << i;
        ASSERT_EQ(gpu[i].t, hits[i].t) << w.name << " ray " << i;
    }
}

INSTANTIATE_TEST_SUITE_P(Worlds, WorldScale, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<WorldCase>& i) { return std::string(i.param.name); });

// A box beyond the exact snap's range (65536 sub-cells a side) is refused, naming the range.
TEST(WorldScaleLimits, BeyondTheSnapsRangeNamesIt) {
    const std::vector<Soup> parts = nineOnASquare(10000.0f, 50.0f, 1.0f);  // 10 km at 2^-5 m sub-cells: 320000
    const std::vector<MeshView> v = views(parts);
    for (bool vulkan : {false, true}) {
        auto b = bvxtest::makeBuilder(vulkan ? bvxtest::vulkanDesc() : BuilderDesc{});
        ASSERT_TRUE(b);
        Status st = b->build(v, GridSpec::anchoredAt(0x1p-3f));
        ASSERT_FALSE(st.isOk()) << (vulkan ? "vulkan" : "cpu");
        EXPECT_NE(st.message().find("the snap's range: at most 16384 cells, 65536 sub-cells, 2048 units at cell size 0.125"), std::string::npos)
            << st.message();
    }
}

}  // namespace
