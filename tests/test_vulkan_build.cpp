// The Vulkan backend equals the CPU reference: occupancy bits, per-cell and per-sub-cell lists
// (sorted, so compared exactly) and triangle records, on every asset and on random triangles, with
// zero validation messages. Also automatic grids (GridSpec::autoSized: the grid and AutoGridStats
// equal too), capacity growth, external devices and repeated builds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>

#include <malloc.h>

#include "sanitized.h"
#include "soup.h"
#include "assets.h"
#include "brickvox/builder.h"
#include "brickvox/grid.h"
#include "brickvox/io.h"
#include "brickmap_compare.h"
#include "vk_test.h"

using namespace bvx;

namespace {

using bvxtest::firstDifference;

class VulkanBuild : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        sVk = bvxtest::makeBuilder(bvxtest::vulkanDesc()).release();
        sCpu = bvxtest::makeBuilder({}).release();
    }
    static void TearDownTestSuite() {
        delete sVk;
        delete sCpu;
        EXPECT_EQ(bvxtest::validationMessages().load(), 0);
    }
    void TearDown() override { EXPECT_EQ(bvxtest::validationMessages().load(), 0) << "validation messages"; }

    // Builds on both backends and expects identical results and stats.
    void expectEqual(std::span<const MeshView> meshes, const GridSpec& spec, const std::string& what, bool expectEmpty = false) {
        ASSERT_NE(sVk, nullptr);
        Status c = sCpu->build(meshes, spec);
        Status v = sVk->build(meshes, spec);
        ASSERT_TRUE(c.isOk()) << what << ": " << c.message();
        ASSERT_TRUE(v.isOk()) << what << ": " << v.message();
        const Brickmap& a = sCpu->result();
        const Brickmap& b = sVk->result();
        EXPECT_EQ(firstDifference(a, b), "") << what;
        const BuildStats& sa = sCpu->stats();
        const BuildStats& sb = sVk->stats();
        EXPECT_EQ(sa.acceptedTriangles, sb.acceptedTriangles) << what;
        EXPECT_EQ(sa.rejectedTriangles, sb.rejectedTriangles) << what;
        EXPECT_EQ(sa.outsideTriangles, sb.outsideTriangles) << what;
        EXPECT_EQ(sa.clippedTriangles, sb.clippedTriangles) << what;
        EXPECT_EQ(sa.occupiedSubCells, sb.occupiedSubCells) << what;
        EXPECT_EQ(sa.cellEntries, sb.cellEntries) << what;
        EXPECT_EQ(sa.subCellEntries, sb.subCellEntries) << what;
        EXPECT_EQ(a.brickCount() == 0, expectEmpty) << what << ": unexpectedly (non-)empty";
    }

    static Builder* sVk;
    static Builder* sCpu;
};
Builder* VulkanBuild::sVk = nullptr;
Builder* VulkanBuild::sCpu = nullptr;

using bvxtest::Soup;

// Random triangles of mixed sizes, plus huge, degenerate, axis-aligned and non-finite ones.
Soup randomSoup(unsigned seed, int n) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> p(0.0f, 10.0f), d(-1.0f, 1.0f);
    Soup s;
    for (int i = 0; i < n; ++i) {
        glm::vec3 a(p(rng), p(rng), p(rng));
        const float scale = i % 97 == 0 ? 30.0f : i % 13 == 0 ? 3.0f : 0.4f;
        glm::vec3 b = a + scale * glm::vec3(d(rng), d(rng), d(rng)), c = a + scale * glm::vec3(d(rng), d(rng), d(rng));
        if (i % 31 == 0) c = b;                       // segment
        if (i % 37 == 0) b.z = c.z = a.z = 5.0f;      // on a lattice plane
        if (i % 211 == 0) b.x = std::numeric_limits<float>::quiet_NaN();
        s.pos.insert(s.pos.end(), {a, b, c});
    }
    return s;
}

}  // namespace

TEST_F(VulkanBuild, RandomTrianglesEqualCpu) {
    Soup s = randomSoup(9, 10500);
    MeshView v = s.view();
    expectEqual({&v, 1}, GridSpec::fit(96), "random, fitted 96");
    // Explicit, non-cubic grid covering part of the soup: many triangles clipped or outside.
    GridDesc g{{1.0f, 2.0f, 0.5f}, 0.3f, {20, 9, 14}, 0};
    expectEqual({&v, 1}, GridSpec::fixed(g), "random, explicit 20x9x14");
    EXPECT_GT(sVk->stats().clippedTriangles, 100u);
    EXPECT_GT(sVk->stats().outsideTriangles, 100u);
}

TEST_F(VulkanBuild, EmptyAndDegenerateFrames) {
    expectEqual({}, GridSpec::fixed(GridDesc{{0, 0, 0}, 1.0f, {3, 4, 5}, 0}), "empty", true);
    Soup pts;
    pts.pos = {{0.5f, 0.5f, 0.5f}, {0.5f, 0.5f, 0.5f}, {0.5f, 0.5f, 0.5f}, {0, 0, 0}, {2, 2, 2}, {2, 2, 2}};
    MeshView v = pts.view();
    expectEqual({&v, 1}, GridSpec::fixed(GridDesc{{0, 0, 0}, 1.0f, {3, 3, 3}, 0}), "point and segment");
}

class VulkanBuildAssets : public VulkanBuild, public ::testing::WithParamInterface<const char*> {};

TEST_P(VulkanBuildAssets, EqualsCpu) {
    const std::string path = bvxtest::asset(GetParam());
    BVX_REQUIRE_ASSET(path);
    auto scene = loadScene(path);
    ASSERT_TRUE(scene.isOk()) << scene.status().message();
    const auto views = scene->views();
    expectEqual(views, GridSpec::fit(64), std::string(GetParam()) + " @64");
    expectEqual(views, GridSpec::fit(160), std::string(GetParam()) + " @160");
    // Non-cubic explicit grid that cuts the model short on x: clipped triangles included.
    const Bounds b = computeBounds(views);
    const glm::vec3 ext = b.hi - b.lo;
    const float cell = std::max({ext.x, ext.y, ext.z}) / 10.0f;
    GridDesc g{b.lo - 0.05f * ext, cell, {7, 11, 12}, 0};
    expectEqual(views, GridSpec::fixed(g), std::string(GetParam()) + " explicit 7x11x12");
}

INSTANTIATE_TEST_SUITE_P(Assets, VulkanBuildAssets, ::testing::ValuesIn(kAllModels), bvxtest::modelParamName);

// Each capacity alone too small: the rebuilt frame equals the CPU.
TEST_F(VulkanBuild, EachOverflowRebuildsToTheCpuResult) {
    Soup s = randomSoup(9, 2000);
    MeshView v = s.view();
    ASSERT_TRUE(sCpu->build({&v, 1}, GridSpec::fit(96)).isOk());
    for (int which = 0; which < 3; ++which) {
        BuilderDesc d = bvxtest::vulkanDesc();
        d.initialCellEntries = which == 0 ? 16 : 1000000;
        d.initialBricks = which == 1 ? 4 : 100000;
        d.initialSubCellEntries = which == 2 ? 16 : 1000000;
        auto b = bvxtest::makeBuilder(d);
        ASSERT_NE(b, nullptr);
        ASSERT_TRUE(b->build({&v, 1}, GridSpec::fit(96)).isOk());
        EXPECT_EQ(b->stats().capacityRebuilds, 1u) << which << ": " << b->stats().capacityNote;
        EXPECT_EQ(firstDifference(sCpu->result(), b->result()), "") << which << ": " << b->stats().capacityNote;
    }
}

TEST_F(VulkanBuild, OverflowGrowsAndRebuilds) {
    Soup s = randomSoup(5, 3000);
    MeshView v = s.view();
    BuilderDesc tiny = bvxtest::vulkanDesc();
    tiny.initialCellEntries = 16;
    tiny.initialBricks = 4;
    tiny.initialSubCellEntries = 16;
    auto small = bvxtest::makeBuilder(tiny);
    ASSERT_NE(small, nullptr);
    ASSERT_TRUE(small->build({&v, 1}, GridSpec::fit(128)).isOk());
    EXPECT_GE(small->stats().capacityRebuilds, 1u);
    EXPECT_NE(small->stats().capacityNote.find("cellEntries 16 ->"), std::string::npos) << small->stats().capacityNote;
    ASSERT_TRUE(sCpu->build({&v, 1}, GridSpec::fit(128)).isOk());
    EXPECT_EQ(firstDifference(sCpu->result(), small->result()), "") << small->stats().capacityNote;
    // The grown buffers serve the next frame without a rebuild.
    ASSERT_TRUE(small->build({&v, 1}, GridSpec::fit(128)).isOk());
    EXPECT_EQ(small->stats().capacityRebuilds, 0u);

    // Without rebuilds: the overflowing frame fails, the previous result stays, the next one fits.
    tiny.rebuildOnOverflow = false;
    tiny.initialCellEntries = 64;
    tiny.initialBricks = 16;
    tiny.initialSubCellEntries = 512;
    auto strict = bvxtest::makeBuilder(tiny);
    Soup one;
    one.pos = {{0, 0, 0}, {0.1f, 0, 0}, {0, 0.1f, 0}};
    MeshView ov = one.view();
    ASSERT_TRUE(strict->build({&ov, 1}, GridSpec::fit(8)).isOk()) << strict->stats().capacityNote;
    const Brickmap before = strict->result();
    Status st = strict->build({&v, 1}, GridSpec::fit(128));
    ASSERT_FALSE(st.isOk());
    EXPECT_NE(st.message().find("capacity exceeded"), std::string::npos) << st.message();
    EXPECT_EQ(firstDifference(before, strict->result()), "");
    // Each failed frame grows what it could count; the frames after it fit.
    int failures = 1;
    while (!strict->build({&v, 1}, GridSpec::fit(128)).isOk() && failures < 3) ++failures;
    ASSERT_LT(failures, 3) << strict->stats().capacityNote;
    EXPECT_EQ(firstDifference(strict->result(), sCpu->result()), "");
}

// The GPU's twin of Build.APieceOfMoreThan4096SubCellsIsAnError: BVX_STATUS_EXTENT, an error.
TEST_F(VulkanBuild, APieceOfMoreThan4096SubCellsIsAnError) {
    const float h = 0.0078125f;
    Soup fits, tooLong;
    fits.pos = {{0, 0, 0}, {4000 * h, 0, 0}, {0, 8 * h, 0}};
    tooLong.pos = {{0, 0, 0}, {5000 * h, 0, 0}, {0, 8 * h, 0}};
    MeshView vf = fits.view(), vt = tooLong.view();
    ASSERT_TRUE(sVk->build({&vf, 1}, GridSpec::anchoredAt(4 * h)).isOk()) << sVk->stats().capacityNote;
    ASSERT_TRUE(sCpu->build({&vf, 1}, GridSpec::anchoredAt(4 * h)).isOk());
    EXPECT_EQ(firstDifference(sCpu->result(), sVk->result()), "");
    Status st = sVk->build({&vt, 1}, GridSpec::anchoredAt(4 * h));
    ASSERT_FALSE(st.isOk());
    EXPECT_NE(st.message().find("spans more than 4096 sub-cells"), std::string::npos) << st.message();
}

TEST_F(VulkanBuild, BadInputKeepsThePreviousResult) {
    Soup s = randomSoup(6, 200);
    MeshView v = s.view();
    ASSERT_TRUE(sVk->build({&v, 1}, GridSpec::fit(32)).isOk());
    const Brickmap before = sVk->result();
    std::vector<std::uint32_t> idx = {0, 1, 600};
    MeshView bad = v;
    bad.indices = idx.data();
    bad.indexType = IndexType::U32;
    bad.triangleCount = 1;
    Status st = sVk->build({&bad, 1}, GridSpec::fit(32));
    ASSERT_FALSE(st.isOk());
    EXPECT_NE(st.message().find("index 600"), std::string::npos);
    EXPECT_EQ(firstDifference(before, sVk->result()), "");
    EXPECT_FALSE(sVk->build({&v, 1}, GridSpec::fit(0)).isOk());
}

TEST_F(VulkanBuild, ExternalDeviceStaysUsable) {
    bvxtest::ExternalDevice dev;
    ASSERT_TRUE(dev.create());
    Soup s = randomSoup(7, 500);
    MeshView v = s.view();
    {
        BuilderDesc d = dev.desc();
        auto b = bvxtest::makeBuilder(d);
        ASSERT_NE(b, nullptr);
        ASSERT_TRUE(b->build({&v, 1}, GridSpec::fit(64)).isOk());
        ASSERT_TRUE(sVk->build({&v, 1}, GridSpec::fit(64)).isOk());
        EXPECT_EQ(firstDifference(b->result(), sVk->result()), "");
        // Two builders on one device.
        auto b2 = bvxtest::makeBuilder(d);
        ASSERT_TRUE(b2->build({&v, 1}, GridSpec::fit(64)).isOk());
        EXPECT_EQ(firstDifference(b2->result(), sVk->result()), "");
    }
    // The device is still ours and works: a buffer, a fill, a wait.
    VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bi.size = 256;
    bi.usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    VkBuffer buf = VK_NULL_HANDLE;
    EXPECT_EQ(vkCreateBuffer(dev.device, &bi, nullptr, &buf), VK_SUCCESS);
    vkDestroyBuffer(dev.device, buf, nullptr);
    EXPECT_EQ(vkDeviceWaitIdle(dev.device), VK_SUCCESS);
    EXPECT_EQ(vkQueueWaitIdle(dev.queue), VK_SUCCESS);
    dev.destroy();
}

namespace {
// Resident memory after returning the heap's free pages (freed memory of earlier tests would
// otherwise show up as growth when this test's allocations first touch it).
long residentKiB() {
    malloc_trim(0);
    std::ifstream f("/proc/self/statm");
    long pages = 0, resident = 0;
    f >> pages >> resident;
    return resident * 4;
}
}  // namespace

// 1,000 consecutive builds: neither host memory nor the builder's device buffers grow.
TEST_F(VulkanBuild, RepeatedBuildsDoNotGrowMemory) {
    Soup s = randomSoup(8, 300);
    MeshView v = s.view();
    auto b = bvxtest::makeBuilder(bvxtest::vulkanDesc());
    ASSERT_NE(b, nullptr);
    for (int i = 0; i < 100; ++i) ASSERT_TRUE(b->build({&v, 1}, GridSpec::fit(48)).isOk());  // every ring slot warm
    (void)b->result();
    const long rss0 = residentKiB();
    const VulkanBrickmapBuffers first = *b->vulkanBuffers();
    for (int i = 0; i < 1000; ++i) {
        ASSERT_TRUE(b->build({&v, 1}, GridSpec::fit(48)).isOk());
        if (i % 100 == 0) (void)b->result();
    }
    const long rss1 = residentKiB();
    // Under ASan its quarantine of freed blocks (256 MB) is still filling here: the resident set grows
    // by design (2.5 MB once in a sanitized run), and LeakSanitizer checks for leaks in that build.
    const long limitKiB = bvxtest::kSanitized ? 16384 : 2048;
    EXPECT_LT(rss1 - rss0, limitKiB) << "resident memory grew from " << rss0 << " KiB to " << rss1 << " KiB";
    // Same two buffer sets alternate: no reallocation.
    const VulkanBrickmapBuffers* now = b->vulkanBuffers();
    EXPECT_EQ(now->cellTris.buffer, first.cellTris.buffer);
    EXPECT_EQ(b->stats().capacityRebuilds, 0u);
    ASSERT_TRUE(sCpu->build({&v, 1}, GridSpec::fit(48)).isOk());
    EXPECT_EQ(firstDifference(sCpu->result(), b->result()), "");
}

// ---- Automatic grids (GridSpec::autoSized): the GPU's bounds pass histograms the edges and its
// grid pass runs autoGrid; grid, brickmap and AutoGridStats equal the CPU's.
namespace {
std::string autoDifference(const AutoGridStats& a, const AutoGridStats& b) {
    std::string d;
    auto cmp = [&](bool eq, const char* name, const std::string& x, const std::string& y) {
        if (!eq) d += std::string(d.empty() ? "" : ", ") + name + " " + x + " vs " + y;
    };
    cmp(a.used == b.used, "used", std::to_string(a.used), std::to_string(b.used));
    cmp(a.medianBin == b.medianBin, "medianBin", std::to_string(a.medianBin), std::to_string(b.medianBin));
    cmp(std::memcmp(&a.medianEdge, &b.medianEdge, 4) == 0, "medianEdge", std::to_string(a.medianEdge), std::to_string(b.medianEdge));
    cmp(std::memcmp(&a.subCellSize, &b.subCellSize, 4) == 0, "subCellSize", std::to_string(a.subCellSize), std::to_string(b.subCellSize));
    cmp(a.doublings == b.doublings, "doublings", std::to_string(a.doublings), std::to_string(b.doublings));
    cmp(a.estimateBytes == b.estimateBytes, "estimateBytes", std::to_string(a.estimateBytes), std::to_string(b.estimateBytes));
    cmp(a.budgetBytes == b.budgetBytes, "budgetBytes", std::to_string(a.budgetBytes), std::to_string(b.budgetBytes));
    return d;
}
}  // namespace

class VulkanBuildAuto : public VulkanBuild {
protected:
    // expectEqual, plus the grid itself and the automatic grid's statistics; returns the GPU's.
    AutoGridStats expectAutoEqual(std::span<const MeshView> meshes, const GridSpec& spec, const std::string& what, bool empty = false) {
        expectEqual(meshes, spec, what, empty);
        const GridDesc a = sCpu->result().grid, b = sVk->result().grid;
        EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << what << ": grid " << a.cellSize << " " << a.dims.x << "x" << a.dims.y << "x"
                                                     << a.dims.z << " vs " << b.cellSize << " " << b.dims.x << "x" << b.dims.y << "x"
                                                     << b.dims.z;
        const AutoGridStats& ca = sCpu->stats().autoGrid;
        const AutoGridStats& va = sVk->stats().autoGrid;
        EXPECT_TRUE(va.used) << what;
        EXPECT_EQ(autoDifference(ca, va), "") << what;
        // The statistics describe the grid built.
        EXPECT_EQ(va.subCellSize, b.cellSize * 0.25f) << what;
        EXPECT_EQ(va.budgetBytes, spec.memoryBudget) << what;
        EXPECT_EQ(va.estimateBytes, std::uint64_t(estimateGridBytes(cellCount(b), edgeHistogram(meshes), std::ilogb(b.cellSize)))) << what;
        EXPECT_EQ(b.origin.x, float(std::lround(b.origin.x / b.cellSize)) * b.cellSize) << what << ": not on the origin's lattice";
        std::printf("[auto] %s: %u triangles, bin %d, L %g, h %g, %u doublings, grid %ux%ux%u, estimate %llu of %llu bytes\n",
                    what.c_str(), unsigned(sVk->stats().acceptedTriangles), va.medianBin, va.medianEdge, va.subCellSize, va.doublings,
                    b.dims.x, b.dims.y, b.dims.z, (unsigned long long)va.estimateBytes, (unsigned long long)va.budgetBytes);
        return va;
    }
    // A budget below `a`'s estimate that the CPU accepts with more doublings (0 when none found).
    std::uint64_t tighterBudget(std::span<const MeshView> meshes, const AutoGridStats& a) {
        for (double f : {0.9, 0.75, 0.5, 0.3}) {
            const std::uint64_t budget = std::uint64_t(double(a.estimateBytes) * f);
            if (sCpu->build(meshes, GridSpec::autoSized(budget)).isOk() && sCpu->stats().autoGrid.doublings > a.doublings) return budget;
        }
        return 0;
    }
};

TEST_F(VulkanBuildAuto, BuiltinSceneEqualsCpu) {
    const Scene scene = builtinScene();
    const auto views = scene.views();
    const AutoGridStats a = expectAutoEqual(views, GridSpec::autoSized(), "builtin, default budget");
    EXPECT_GE(a.medianBin, 0);
    // A budget that the first cell size exceeds: the cell size doubles, on both sides alike.
    const std::uint64_t tight = tighterBudget(views, a);
    ASSERT_GT(tight, 0u);
    const AutoGridStats t = expectAutoEqual(views, GridSpec::autoSized(tight), "builtin, tight budget");
    EXPECT_GT(t.doublings, a.doublings);
    EXPECT_EQ(t.subCellSize, a.subCellSize * float(1u << (t.doublings - a.doublings)));
    EXPECT_EQ(t.medianBin, a.medianBin);
    EXPECT_EQ(t.medianEdge, a.medianEdge);
}

// Small fixed budgets: many doublings (the built-in scene's 37,484 triangle records alone take
// 1.8 MB, so it gets 4 MiB; CesiumMan 1 MiB).
TEST_F(VulkanBuildAuto, SmallBudgetsDouble) {
    const Scene scene = builtinScene();
    const AutoGridStats a = expectAutoEqual(scene.views(), GridSpec::autoSized(16u << 20), "builtin, 16 MiB");
    EXPECT_GT(a.doublings, 1u);
    const std::string path = bvxtest::asset("gltf/CesiumMan/CesiumMan.glb");
    BVX_REQUIRE_ASSET(path);
    auto man = loadScene(path);
    ASSERT_TRUE(man.isOk()) << man.status().message();
    const AutoGridStats m = expectAutoEqual(man->views(), GridSpec::autoSized(2u << 20), "CesiumMan, 2 MiB");
    EXPECT_GT(m.doublings, 1u);
}

TEST_F(VulkanBuildAuto, CesiumManEqualsCpu) {
    const std::string path = bvxtest::asset("gltf/CesiumMan/CesiumMan.glb");
    BVX_REQUIRE_ASSET(path);
    auto scene = loadScene(path);
    ASSERT_TRUE(scene.isOk()) << scene.status().message();
    const auto views = scene->views();
    const AutoGridStats a = expectAutoEqual(views, GridSpec::autoSized(), "CesiumMan");
    const std::uint64_t tight = tighterBudget(views, a);
    ASSERT_GT(tight, 0u);
    const AutoGridStats t = expectAutoEqual(views, GridSpec::autoSized(tight), "CesiumMan, tight budget");
    EXPECT_GT(t.doublings, a.doublings);
}

TEST_F(VulkanBuildAuto, SoupsEqualCpu) {
    // Mixed sizes with NaN triangles (rejected, not histogrammed on either side).
    Soup s = randomSoup(21, 4000);
    MeshView v = s.view();
    const AutoGridStats a = expectAutoEqual({&v, 1}, GridSpec::autoSized(), "random soup with NaN");
    EXPECT_GT(sVk->stats().rejectedTriangles, 0u);
    EXPECT_GE(a.medianBin, 0);
    // Infinite vertices too, and a soup far from the origin with small triangles: 4800 cells a side
    // (2^37 cell keys: two-word keys on the GPU) at the median's cell size, which a small budget
    // doubles.
    Soup far;
    std::mt19937 rng(4);
    std::uniform_real_distribution<float> u(0.0f, 300.0f), d(-0.05f, 0.05f);
    for (int i = 0; i < 3000; ++i) {
        glm::vec3 p(1e5f + u(rng), -2e4f + u(rng), 7.0f + 0.1f * u(rng));
        far.pos.insert(far.pos.end(), {p, p + glm::vec3(d(rng), d(rng), d(rng)), p + glm::vec3(d(rng), d(rng), d(rng))});
    }
    far.pos[4].y = std::numeric_limits<float>::infinity();
    far.pos[9].z = -std::numeric_limits<float>::infinity();
    far.pos[13].x = std::numeric_limits<float>::quiet_NaN();
    MeshView fv = far.view();
    const AutoGridStats f = expectAutoEqual({&fv, 1}, GridSpec::autoSized(), "far soup");
    EXPECT_EQ(sVk->stats().rejectedTriangles, 3u);
    EXPECT_EQ(f.doublings, 0u);
    EXPECT_GT(layout::bvxKeySpace(sVk->result().grid.dims), std::uint64_t(1) << 32);
    const AutoGridStats fs = expectAutoEqual({&fv, 1}, GridSpec::autoSized(std::uint64_t(2) << 20), "far soup, 2 MiB");
    EXPECT_GT(fs.doublings, 0u);
    // Two meshes of very different scales, one of them indexed (uint16).
    Soup big = randomSoup(22, 300);
    for (auto& p : big.pos) p *= 1000.0f;
    std::vector<std::uint16_t> idx;
    for (std::uint16_t i = 0; i + 2 < std::uint16_t(big.pos.size()); i += 3) idx.insert(idx.end(), {i, std::uint16_t(i + 2), std::uint16_t(i + 1)});
    MeshView meshes[2] = {v, big.view()};
    meshes[1].indices = idx.data();
    meshes[1].indexType = IndexType::U16;
    meshes[1].triangleCount = idx.size() / 3;
    meshes[1].meshId = 1;
    expectAutoEqual(meshes, GridSpec::autoSized(64u << 20), "two scales");
    // Long thin triangles: the shortest edges set the size, the longest the estimate.
    Soup thin;
    for (int i = 0; i < 2000; ++i) {
        const glm::vec3 p(0.01f * float(i % 50), 0.37f * float(i / 50), 0.0f);
        thin.pos.insert(thin.pos.end(), {p, p + glm::vec3(0.004f, 0.0f, 0.001f), p + glm::vec3(0.002f, 3.0f + 0.01f * float(i % 7), 0.5f)});
    }
    MeshView tv = thin.view();
    expectAutoEqual({&tv, 1}, GridSpec::autoSized(), "thin triangles");
    // Degenerate triangles only (zero-length edges: bin 0, the smallest cell size doubled up).
    Soup points;
    for (int i = 0; i < 50; ++i) points.pos.insert(points.pos.end(), 3, glm::vec3(0.25f * float(i), 1.0f, -2.0f));
    MeshView pv = points.view();
    const AutoGridStats z = expectAutoEqual({&pv, 1}, GridSpec::autoSized(), "points");
    EXPECT_EQ(z.medianBin, 0);
    // Points at one place.
    Soup one;
    one.pos.assign(3, glm::vec3(-3.0f, 5.0f, 1e-3f));
    MeshView ov = one.view();
    expectAutoEqual({&ov, 1}, GridSpec::autoSized(), "one point");
}

TEST_F(VulkanBuildAuto, EmptyAndOverBudgetFrames) {
    // No triangles (and only non-finite ones): a 1x1x1 grid at the origin.
    const AutoGridStats e = expectAutoEqual({}, GridSpec::autoSized(), "empty", true);
    EXPECT_EQ(e.medianBin, -1);
    Soup nan;
    nan.pos = {{std::nanf(""), 0, 0}, {1, 0, 0}, {0, 1, 0}};
    MeshView nv = nan.view();
    expectAutoEqual({&nv, 1}, GridSpec::autoSized(), "NaN only", true);
    // A budget nothing fits (below the triangle records alone): both backends fail, the previous
    // result stays.
    Soup s = randomSoup(23, 500);
    MeshView v = s.view();
    ASSERT_TRUE(sVk->build({&v, 1}, GridSpec::fit(32)).isOk());
    const Brickmap before = sVk->result();
    for (std::uint64_t budget : {std::uint64_t(1), std::uint64_t(48 * 100)}) {
        Status c = sCpu->build({&v, 1}, GridSpec::autoSized(budget));
        Status g = sVk->build({&v, 1}, GridSpec::autoSized(budget));
        EXPECT_FALSE(c.isOk()) << budget;
        ASSERT_FALSE(g.isOk()) << budget;
        EXPECT_EQ(g.code(), c.code());
        EXPECT_EQ(g.message(), c.message());
        EXPECT_EQ(firstDifference(before, sVk->result()), "");
    }
    // A scene no grid can hold (near 1e38): the same error naming that, automatic or fitted.
    Soup far;
    far.pos = {glm::vec3(1e38f), glm::vec3(1e38f, 1.1e38f, 1e38f), glm::vec3(1e38f, 1e38f, 1.1e38f)};
    MeshView fv = far.view();
    for (const GridSpec& spec : {GridSpec::autoSized(), GridSpec::fit(64)}) {
        Status c = sCpu->build({&fv, 1}, spec);
        Status g = sVk->build({&fv, 1}, spec);
        ASSERT_FALSE(c.isOk());
        ASSERT_FALSE(g.isOk());
        EXPECT_EQ(g.code(), ErrorCode::InvalidArgument);
        EXPECT_EQ(g.message(), c.message());
        EXPECT_EQ(c.message().find("budget"), std::string::npos) << c.message();
    }
    // And the builder goes on.
    expectAutoEqual({&v, 1}, GridSpec::autoSized(), "after a failure");
}

TEST(VulkanBuildNoDevice, ClearErrorAndCpuStillWorks) {
    const char* old = std::getenv("VK_ICD_FILENAMES");
    const std::string saved = old ? old : "";
    setenv("VK_ICD_FILENAMES", "/nonexistent/brickvox_no_driver.json", 1);
    BuilderDesc d;
    d.backend = Backend::Vulkan;
    auto b = Builder::create(d);
    if (old) setenv("VK_ICD_FILENAMES", saved.c_str(), 1);
    else unsetenv("VK_ICD_FILENAMES");
    ASSERT_FALSE(b.isOk());
    EXPECT_EQ(b.status().code(), ErrorCode::DeviceError);
    EXPECT_NE(b.status().message().find("Vulkan"), std::string::npos) << b.status().message();
    auto cpu = Builder::create({});
    ASSERT_TRUE(cpu.isOk());
    EXPECT_TRUE((*cpu)->build({}, GridSpec::fit(16)).isOk());
}
