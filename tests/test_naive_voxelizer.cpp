// The bench's naive exact voxelizer (tools/naive_voxelizer.cpp) against the library's CPU build:
// the same occupancy bit for bit, read through the public API only (Brickmap::subCellOccupied).
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <brickvox/builder.h>
#include <brickvox/io.h>

#include "assets.h"
#include "naive_voxelizer.h"

namespace {

std::vector<glm::vec3> soupOf(const bvx::Scene& s) {
    std::vector<glm::vec3> v;
    for (const auto& m : s.meshes)
        for (std::uint32_t i : m.indices) v.push_back(m.positions[i]);
    return v;
}

// Every sub-cell of the grid: the naive bits equal the library's.
void expectEqual(const std::vector<glm::vec3>& soup, const bvx::GridSpec& spec, const std::string& what) {
    bvx::Mesh m;
    m.positions = soup;
    for (std::uint32_t i = 0; i < soup.size(); ++i) m.indices.push_back(i);
    const bvx::MeshView view = m.view();
    auto b = bvx::Builder::create({});
    ASSERT_TRUE(b) << b.status().message();
    ASSERT_TRUE((*b)->build({&view, 1}, spec));
    const bvx::Brickmap& map = (*b)->result();
    for (unsigned threads : {1u, 2u}) {
        const bvxtool::BitGrid bits = bvxtool::naiveVoxelize(map.grid, soup, threads);
        ASSERT_EQ(bits.nx, map.grid.dims.x * 4);
        std::uint64_t missing = 0, extra = 0, occupied = 0;
        for (std::uint32_t z = 0; z < bits.nz; ++z)
            for (std::uint32_t y = 0; y < bits.ny; ++y)
                for (std::uint32_t x = 0; x < bits.nx; ++x) {
                    const bool lib = map.subCellOccupied(x, y, z), naive = bits.test(x, y, z);
                    occupied += lib;
                    missing += lib && !naive;
                    extra += naive && !lib;
                }
        EXPECT_GT(occupied, 0u) << what;
        EXPECT_EQ(missing, 0u) << what << ": occupied in the library, empty in the naive voxelizer (" << threads << " threads)";
        EXPECT_EQ(extra, 0u) << what << ": occupied in the naive voxelizer only (" << threads << " threads)";
        EXPECT_EQ(bits.count(), occupied) << what;
    }
}

TEST(NaiveVoxelizer, EqualsCpuBuildOnBuiltinScene) {
    expectEqual(soupOf(bvx::builtinScene()), bvx::GridSpec::fit(64), "builtin at 64");
}

TEST(NaiveVoxelizer, EqualsCpuBuildOnCesiumMan) {
    const std::string path = bvxtest::asset("gltf/CesiumMan/CesiumMan.glb");
    BVX_REQUIRE_ASSET(path);
    auto s = bvx::loadScene(path);
    ASSERT_TRUE(s) << s.status().message();
    for (unsigned res : {64u, 160u}) expectEqual(soupOf(*s), bvx::GridSpec::fit(res), "CesiumMan at " + std::to_string(res));
}

// Triangles whose cell bounds hold more than 512 cells take the CPU coarse stage's cell-by-cell
// path (coarse raster, then each cell's sub-cells) instead of its per-triangle mask table.
TEST(NaiveVoxelizer, EqualsCpuBuildOnLargeTriangles) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<glm::vec3> soup = {{0, 0, 0}, {1, 1, 1}, {1, 0, 0.5f}};  // spans the whole grid
    for (int i = 0; i < 10; ++i)
        for (int k = 0; k < 3; ++k) soup.push_back({u(rng), u(rng), u(rng)});
    for (int i = 0; i < 40; ++i) {  // small ones beside them: the table path in the same build
        const glm::vec3 a(u(rng), u(rng), u(rng));
        soup.insert(soup.end(), {a, a + glm::vec3(0.01f, 0.0f, 0.005f), a + glm::vec3(0.0f, 0.012f, 0.003f)});
    }
    expectEqual(soup, bvx::GridSpec::fit(96), "large triangles at 96 (24^3 cells)");
}

// Random triangles of all sizes, slivers and degenerate ones (segments, points) included.
TEST(NaiveVoxelizer, EqualsCpuBuildOnRandomSoup) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<glm::vec3> soup;
    for (int i = 0; i < 3000; ++i) {
        const glm::vec3 a(u(rng), u(rng), u(rng));
        const float size = i % 3 == 0 ? 0.3f : 0.02f;
        glm::vec3 b = a + size * glm::vec3(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f);
        glm::vec3 c = a + size * glm::vec3(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f);
        if (i % 50 == 1) c = b;                 // a segment
        if (i % 50 == 2) b = c = a;             // a point
        if (i % 50 == 3) c = a + 0.5f * (b - a);  // collinear
        soup.insert(soup.end(), {a, b, c});
    }
    expectEqual(soup, bvx::GridSpec::fit(48), "random soup at 48");
    expectEqual(soup, bvx::GridSpec::fit(128), "random soup at 128");
}

}  // namespace
