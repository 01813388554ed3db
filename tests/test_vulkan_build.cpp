// The Vulkan backend equals the CPU reference: occupancy bits, per-cell and per-sub-cell lists
// (sorted, so compared exactly) and triangle records, on every asset and on random triangles, with
// zero validation messages. Also capacity growth, external devices and repeated builds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>

#include <malloc.h>

#include "soup.h"
#include "assets.h"
#include "brickvox/builder.h"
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

INSTANTIATE_TEST_SUITE_P(Assets, VulkanBuildAssets, ::testing::ValuesIn(kAllModels), [](const auto& info) {
    std::string n = info.param;
    for (char& c : n)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return n;
});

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
    EXPECT_LT(rss1 - rss0, 2048) << "resident memory grew from " << rss0 << " KiB to " << rss1 << " KiB";
    // Same two buffer sets alternate: no reallocation.
    const VulkanBrickmapBuffers* now = b->vulkanBuffers();
    EXPECT_EQ(now->cellTris.buffer, first.cellTris.buffer);
    EXPECT_EQ(b->stats().capacityRebuilds, 0u);
    ASSERT_TRUE(sCpu->build({&v, 1}, GridSpec::fit(48)).isOk());
    EXPECT_EQ(firstDifference(sCpu->result(), b->result()), "");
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
