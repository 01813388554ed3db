// The sparse top level on a "teapot in a stadium": CesiumMan at the centre of a 200 m square, eight
// Suzanne heads at its corners and edge midpoints, at sub-cells of 2^-7 m (25,600 along the
// square). Both backends build it, equal buffer for buffer; it passes the OpenVDB sandwich; its
// brickmap takes at most twice the bytes of its parts voxelized one by one at the same sub-cells;
// rays across the square hit what brute force hits.
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "assets.h"
#include "brickmap_compare.h"
#include "brickvox/builder.h"
#include "brickvox/io.h"
#include "brickvox/trace.h"
#include "brickvox/trace_vulkan.h"
#include "brickvox/vdb.h"
#include "vk_test.h"

namespace {

using namespace bvx;

constexpr float kCell = 0.03125f;  // 2^-5 m coarse cells: 2^-7 m sub-cells, an exact snap at the origin

struct Stadium {
    Scene scene;
    std::vector<Scene> parts;  // the same meshes, one part each, where the stadium places them
};

Stadium loadStadium() {
    Stadium s;
    auto man = loadScene(bvxtest::asset("gltf/CesiumMan/CesiumMan.glb"));
    auto head = loadScene(bvxtest::asset("gltf/Suzanne/Suzanne.gltf"));
    EXPECT_TRUE(man.isOk() && head.isOk());
    if (!man || !head) return s;
    s.scene = stadiumScene(*man, *head);
    // stadiumScene appends the centre's meshes, then each head's: split it back into its nine parts.
    const std::size_t perMan = man->meshes.size(), perHead = head->meshes.size();
    for (std::size_t first = 0; first < s.scene.meshes.size();) {
        const std::size_t n = first == 0 ? perMan : perHead;
        Scene part;
        part.meshes.assign(s.scene.meshes.begin() + long(first), s.scene.meshes.begin() + long(first + n));
        s.parts.push_back(std::move(part));
        first += n;
    }
    return s;
}

Brickmap buildOn(Builder& b, const Scene& s) {
    const auto views = s.views();
    Status st = b.build(views, GridSpec::anchoredAt(kCell));
    EXPECT_TRUE(st.isOk()) << st.message();
    return b.result();
}

TEST(Stadium, SparseBrickmapOfASmallObjectInALargeSquare) {
    BVX_REQUIRE_ASSET(bvxtest::asset("gltf/CesiumMan/CesiumMan.glb"));
    BVX_REQUIRE_ASSET(bvxtest::asset("gltf/Suzanne/Suzanne.gltf"));
    const Stadium s = loadStadium();
    ASSERT_EQ(s.parts.size(), 9u);
    auto cpu = Builder::create({});
    ASSERT_TRUE(cpu.isOk());
    const Brickmap map = buildOn(**cpu, s.scene);
    const std::uint64_t bytes = (*cpu)->stats().bytes;
    EXPECT_EQ(bytes, map.byteSize());
    EXPECT_GE(map.grid.dims.x * 4u, 25600u);  // sub-cells along the square
    EXPECT_GE(map.grid.dims.z * 4u, 25600u);
    ASSERT_TRUE(checkTopLevel(map).isOk()) << checkTopLevel(map).message();

    std::uint64_t partBytes = 0, partBricks = 0;
    for (const Scene& p : s.parts) {
        const Brickmap m = buildOn(**cpu, p);
        partBytes += m.byteSize();
        partBricks += m.brickCount();
    }
    std::printf("stadium: %u x %u x %u cells, %zu bricks, %zu tree nodes, %llu bytes; parts one by one: %llu bricks, %llu bytes (ratio %.3f)\n",
                map.grid.dims.x, map.grid.dims.y, map.grid.dims.z, map.brickCount(), map.nodes.size(),
                (unsigned long long)bytes, (unsigned long long)partBricks, (unsigned long long)partBytes,
                double(bytes) / double(partBytes));
    EXPECT_EQ(map.brickCount(), partBricks);  // the parts are far apart: no cell is shared
    EXPECT_LE(bytes, 2 * partBytes);

    auto v = validateOccupancy(map);
    ASSERT_TRUE(v.isOk()) << v.status().message();
    EXPECT_EQ(v->missed, 0u);
    EXPECT_EQ(v->spurious, 0u);
    EXPECT_GT(v->checked, 100000u);

    // Rays from the square's edges at every object: the tracer's closest hits are brute force's.
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::vector<Ray> rays;
    for (int i = 0; i < 4000; ++i) {
        const glm::vec3 target(float(i % 3 - 1) * 100.0f + u(rng), 0.8f + 0.7f * u(rng), float(i / 3 % 3 - 1) * 100.0f + u(rng));
        const glm::vec3 origin(110.0f * u(rng), 1.0f + 2.0f * u(rng), 110.0f * u(rng));
        rays.push_back(Ray{origin, 0.0f, target - origin, 2.0f});
    }
    std::vector<Hit> hits(rays.size()), ref(rays.size());
    EXPECT_TRUE(traceRays(map, rays, hits, {}).isOk());
    EXPECT_TRUE(traceRaysBruteForce(map, rays, ref, {}).isOk());
    std::size_t hit = 0, mismatches = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        hit += (ref[i].flags & kHit) ? 1 : 0;
        if ((hits[i].flags & kHit) != (ref[i].flags & kHit) || ((ref[i].flags & kHit) && hits[i].tri != ref[i].tri)) ++mismatches;
    }
    EXPECT_GT(hit, rays.size() / 4);
    EXPECT_EQ(mismatches, 0u);
}

// The same on Vulkan (lavapipe in CI): the GPU's buffers equal the CPU's, and so do its hits.
TEST(Stadium, VulkanEqualsCpu) {
    BVX_REQUIRE_ASSET(bvxtest::asset("gltf/CesiumMan/CesiumMan.glb"));
    BVX_REQUIRE_ASSET(bvxtest::asset("gltf/Suzanne/Suzanne.gltf"));
    const Stadium s = loadStadium();
    auto cpu = Builder::create({});
    ASSERT_TRUE(cpu.isOk());
    auto vk = bvxtest::makeBuilder(bvxtest::vulkanDesc());
    ASSERT_NE(vk, nullptr);
    const Brickmap ref = buildOn(**cpu, s.scene);
    const Brickmap gpu = buildOn(*vk, s.scene);
    EXPECT_EQ(bvxtest::firstDifference(ref, gpu), "") << vk->stats().capacityNote;
    EXPECT_EQ(vk->stats().bytes, ref.byteSize());
    auto tracer = VulkanTracer::create(*vk);
    ASSERT_TRUE(tracer.isOk()) << tracer.status().message();
    std::vector<Ray> rays;
    for (int i = 0; i < 512; ++i) {
        const float a = float(i) * 0.0123f;
        rays.push_back(Ray{glm::vec3(105.0f * std::cos(a), 1.0f, 105.0f * std::sin(a)), 0.0f,
                           glm::vec3(float(i % 3 - 1) * 100.0f, 0.9f, float(i / 3 % 3 - 1) * 100.0f) -
                               glm::vec3(105.0f * std::cos(a), 1.0f, 105.0f * std::sin(a)),
                           10.0f});
    }
    std::vector<Hit> hg(rays.size()), hc(rays.size());
    ASSERT_TRUE((*tracer)->trace(rays, hg, {}).isOk());
    EXPECT_TRUE(traceRays(ref, rays, hc, {}).isOk());
    for (std::size_t i = 0; i < rays.size(); ++i) {
        EXPECT_EQ(hg[i].flags, hc[i].flags) << i;
        EXPECT_EQ(hg[i].tri, hc[i].tri) << i;
        EXPECT_EQ(hg[i].t, hc[i].t) << i;
    }
    EXPECT_EQ(bvxtest::validationMessages().load(), 0);
}

}  // namespace
