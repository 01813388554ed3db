// Stage `trace` (Vulkan): the GPU tracer returns the CPU tracer's hits (same flags, same triangle,
// t within 1e-5 relative, same traversal costs) on every model (8k rays each) and camera rays, closest and any
// hit, with a step cap; the device path (engine buffers, engine command buffer) equals the host
// path; bad arguments fail cleanly; the validation layer reports nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "assets.h"
#include "brickvox/builder.h"
#include "brickvox/io.h"
#include "brickvox/trace.h"
#include "brickvox/trace_vulkan.h"
#include "soup.h"
#include "trace_rays.h"
#include "vk_test.h"
#include "vulkan/builder_context.h"
#include "vulkan/context.h"

using namespace bvx;
using bvxtest::Soup;

namespace {

class VulkanTrace : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        sVk = bvxtest::makeBuilder(bvxtest::vulkanDesc()).release();
        if (!sVk) return;
        auto t = VulkanTracer::create(*sVk);
        if (!t) ADD_FAILURE() << t.status().message();
        else sTracer = t.value().release();
    }
    static void TearDownTestSuite() {
        delete sTracer;
        delete sVk;
        EXPECT_EQ(bvxtest::validationMessages().load(), 0);
    }
    void SetUp() override {
        if (!sTracer) GTEST_SKIP() << "no Vulkan tracer";
    }
    void TearDown() override { EXPECT_EQ(bvxtest::validationMessages().load(), 0) << "validation messages"; }

    // Builds `views` on the GPU and compares GPU and CPU traces of `rays` under `o`.
    void expectSame(std::span<const MeshView> views, const GridSpec& spec, const std::vector<Ray>& rays, const TraceOptions& o,
                    const std::string& what) {
        ASSERT_TRUE(sVk->build(views, spec).isOk()) << what;
        const Brickmap& map = sVk->result();
        std::vector<Hit> gpu(rays.size()), cpu(rays.size());
        std::vector<RayCost> gc(rays.size()), cc(rays.size());
        TraceStats gs, cs;
        Status s = sTracer->trace(rays, gpu, o, &gs, gc);
        ASSERT_TRUE(s.isOk()) << what << ": " << s.message();
        EXPECT_TRUE(traceRays(map, rays, cpu, o, &cs, cc).isOk());
        std::size_t bad = 0, costDiff = 0;
        for (std::size_t i = 0; i < rays.size(); ++i) {
            const Hit &g = gpu[i], &c = cpu[i];
            bool same = g.flags == c.flags && g.tri == c.tri;
            if (same && (c.flags & kHit)) {
                same = std::fabs(g.t - c.t) <= 1e-5f * std::fabs(c.t) && std::fabs(g.u - c.u) <= 1e-5f && std::fabs(g.v - c.v) <= 1e-5f &&
                       std::fabs(g.normal.x - c.normal.x) <= 1e-5f && std::fabs(g.normal.y - c.normal.y) <= 1e-5f &&
                       std::fabs(g.normal.z - c.normal.z) <= 1e-5f;
            }
            costDiff += std::memcmp(&gc[i], &cc[i], sizeof(RayCost)) != 0;
            if (!same && ++bad <= 5) {
                const Ray& r = rays[i];
                ADD_FAILURE() << what << " ray " << i << " o=(" << r.origin.x << "," << r.origin.y << "," << r.origin.z << ") d=("
                              << r.dir.x << "," << r.dir.y << "," << r.dir.z << "): gpu flags " << g.flags << " tri " << g.tri
                              << " t " << g.t << ", cpu flags " << c.flags << " tri " << c.tri << " t " << c.t;
            }
        }
        EXPECT_EQ(bad, 0u) << what;
        // Same decisions, so the same walk: identical cell, sub-cell and test counts.
        EXPECT_EQ(costDiff, 0u) << what;
        EXPECT_EQ(gs.hits, cs.hits) << what;
        EXPECT_EQ(gs.capped, cs.capped) << what;
        EXPECT_EQ(gs.invalid, cs.invalid) << what;
        EXPECT_EQ(gs.triangleTests, cs.triangleTests) << what;
        EXPECT_GT(cs.hits, rays.size() / 20) << what;
    }

    static Builder* sVk;
    static VulkanTracer* sTracer;
};
Builder* VulkanTrace::sVk = nullptr;
VulkanTracer* VulkanTrace::sTracer = nullptr;

class VulkanTraceAssets : public VulkanTrace, public ::testing::WithParamInterface<const char*> {};

TEST_P(VulkanTraceAssets, GpuEqualsCpu) {
    const std::string path = bvxtest::asset(GetParam());
    BVX_REQUIRE_ASSET(path);
    auto scene = loadScene(path);
    ASSERT_TRUE(scene.isOk()) << scene.status().message();
    const auto views = scene->views();
    const Bounds b = computeBounds(views);
    ASSERT_TRUE(sVk->build(views, GridSpec::fit(64)).isOk());
    const GridDesc fitted = sVk->result().grid;
    const auto rays = bvxtest::testRays(fitted, b, 6000, 21);
    expectSame(views, GridSpec::fit(64), rays, {}, std::string(GetParam()) + " closest @64");
    TraceOptions any;
    any.anyHit = true;
    expectSame(views, GridSpec::fit(64), rays, any, std::string(GetParam()) + " any @64");
    const GridDesc g = bvxtest::binaryGrid(b);
    expectSame(views, GridSpec::fixed(g), bvxtest::testRays(g, b, 2000, 22), {}, std::string(GetParam()) + " binary grid");
}

// Every model (16), 8,000 rays each: with any-hit, > 100k GPU rays compared with the CPU tracer,
// which test_trace compares with brute force.
INSTANTIATE_TEST_SUITE_P(Assets, VulkanTraceAssets, ::testing::ValuesIn(kAllModels), bvxtest::modelParamName);

TEST_F(VulkanTrace, CapInvalidAndCameraRays) {
    const Scene scene = builtinScene();
    const auto views = scene.views();
    auto rays = generatePrimaryRays(defaultCamera(computeBounds(views)), 48, 48);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    rays.push_back({{0, 0, 0}, 0, {0, 0, 0}, INFINITY});
    rays.push_back({{nan, 0, 0}, 0, {0, 0, 1}, INFINITY});
    rays.push_back({{0, 0, 0}, 0, {1e-45f, 0, 0}, INFINITY});
    expectSame(views, GridSpec::fit(128), rays, {}, "camera");
    TraceOptions cap;
    cap.maxSteps = 24;
    expectSame(views, GridSpec::fit(128), rays, cap, "capped at 24");
    // Triangle tests count toward the cap on the GPU as on the CPU: 5,000 coincident triangles.
    Mesh same;
    same.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    for (int k = 0; k < 5000; ++k) same.indices.insert(same.indices.end(), {0u, 1u, 2u});
    Mesh single;  // beside it, so that capped closest-hit rays leave some hits to compare
    single.positions = {{2, 0, 0}, {3, 0, 0}, {2, 1, 0}};
    single.indices = {0, 1, 2};
    const MeshView sv[2] = {same.view(0), single.view(1)};
    std::vector<Ray> down;
    for (int i = 0; i < 32; ++i) down.push_back({{0.1f + 0.01f * float(i) + (i % 2 ? 2.0f : 0.0f), 0.2f, 1.0f}, 0.0f, {0, 0, -1}, INFINITY});
    for (std::uint32_t steps : {0u, 50u, 4000u}) {
        for (bool any : {false, true}) {
            TraceOptions o;
            o.maxSteps = steps;
            o.anyHit = any;
            expectSame(sv, GridSpec::fit(16), down, o, "coincident, cap " + std::to_string(steps) + (any ? " any" : ""));
        }
    }
}

TEST_F(VulkanTrace, EmptyBrickmap) {
    ASSERT_TRUE(sVk->build({}, GridSpec::fixed(GridDesc{{0, 0, 0}, 1.0f, {3, 4, 5}, 0})).isOk());
    const auto rays = bvxtest::testRays(sVk->result().grid, Bounds{{0, 0, 0}, {3, 4, 5}}, 300, 3);
    std::vector<Hit> hits(rays.size());
    TraceStats st;
    ASSERT_TRUE(sTracer->trace(rays, hits, {}, &st).isOk());
    EXPECT_EQ(st.hits, 0u);
    EXPECT_EQ(st.rays, rays.size());
}

// An engine's path: its own buffers and command buffer on the builder's device.
TEST_F(VulkanTrace, DevicePathEqualsHostPath) {
    auto loaded = loadScene(bvxtest::asset("gltf/CesiumMan/CesiumMan.glb"));
    const Scene scene = loaded ? std::move(loaded.value()) : builtinScene();  // any scene will do
    const auto views = scene.views();
    ASSERT_TRUE(sVk->build(views, GridSpec::fit(96)).isOk());
    const auto rays = generatePrimaryRays(defaultCamera(computeBounds(views)), 64, 64);
    const std::uint32_t n = std::uint32_t(rays.size());
    std::vector<Hit> host(n);
    ASSERT_TRUE(sTracer->trace(rays, host, {}).isOk());

    auto ctx = vk::builderContext(*sVk);
    ASSERT_NE(ctx, nullptr);
    auto rayBuf = vk::createBuffer(*ctx, 256 + n * sizeof(Ray), vk::MemoryKind::HostVisible);
    auto hitBuf = vk::createBuffer(*ctx, n * sizeof(Hit), vk::MemoryKind::HostVisible);
    auto sub = vk::Submitter::create(ctx);
    ASSERT_TRUE(rayBuf.isOk() && hitBuf.isOk() && sub.isOk());
    // Rays at an aligned offset, to check offsets are honoured.
    const VkDeviceSize off = std::max<VkDeviceSize>(ctx->limits().minStorageBufferOffsetAlignment, 16);
    ASSERT_LE(off, 256u);
    std::memcpy(static_cast<char*>(rayBuf->mapped) + off, rays.data(), n * sizeof(Ray));
    std::memset(hitBuf->mapped, 0xAB, n * sizeof(Hit));
    VkCommandBuffer cmd = (*sub)->begin();
    ASSERT_NE(cmd, VK_NULL_HANDLE);
    VkMemoryBarrier before{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    before.srcAccessMask = VK_ACCESS_HOST_WRITE_BIT;
    before.dstAccessMask = VK_ACCESS_SHADER_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_HOST_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1, &before, 0, nullptr, 0, nullptr);
    Status rs = sTracer->record(cmd, *sVk->vulkanBuffers(), VulkanBufferRange{rayBuf->buffer, off, n * sizeof(Ray)},
                                VulkanBufferRange{hitBuf->buffer, 0, VK_WHOLE_SIZE}, n, {});
    EXPECT_TRUE(rs.isOk()) << rs.message();
    VkMemoryBarrier after{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    after.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    after.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &after, 0, nullptr, 0, nullptr);
    ASSERT_TRUE((*sub)->submitAndWait().isOk());
    EXPECT_EQ(0, std::memcmp(hitBuf->mapped, host.data(), n * sizeof(Hit)));

    // Bad arguments fail without recording.
    EXPECT_FALSE(sTracer->record(VK_NULL_HANDLE, *sVk->vulkanBuffers(), {rayBuf->buffer, 0, VK_WHOLE_SIZE},
                                 {hitBuf->buffer, 0, VK_WHOLE_SIZE}, n, {}).isOk());
    cmd = (*sub)->begin();
    EXPECT_FALSE(sTracer->record(cmd, *sVk->vulkanBuffers(), {rayBuf->buffer, 0, 64}, {hitBuf->buffer, 0, VK_WHOLE_SIZE}, n, {}).isOk());
    EXPECT_FALSE(sTracer->record(cmd, *sVk->vulkanBuffers(), {rayBuf->buffer, 0, VK_WHOLE_SIZE}, {VK_NULL_HANDLE, 0, 0}, n, {}).isOk());
    EXPECT_FALSE(sTracer->record(cmd, *sVk->vulkanBuffers(), {rayBuf->buffer, 1, VK_WHOLE_SIZE}, {hitBuf->buffer, 0, VK_WHOLE_SIZE}, n, {}).isOk());
    ASSERT_TRUE((*sub)->submitAndWait().isOk());
    vk::destroyBuffer(*ctx, *rayBuf);
    vk::destroyBuffer(*ctx, *hitBuf);
}

TEST_F(VulkanTrace, BadArguments) {
    auto cpu = Builder::create({});
    ASSERT_TRUE(cpu.isOk());
    auto t = VulkanTracer::create(**cpu);
    EXPECT_FALSE(t.isOk());
    EXPECT_EQ(t.status().code(), ErrorCode::InvalidArgument);
    ASSERT_TRUE(sVk->build({}, GridSpec::fixed(GridDesc{{0, 0, 0}, 1.0f, {2, 2, 2}, 0})).isOk());
    std::vector<Ray> rays(10);
    std::vector<Hit> few(5);
    EXPECT_FALSE(sTracer->trace(rays, few, {}).isOk());
    std::vector<Hit> none;
    EXPECT_TRUE(sTracer->trace({}, none, {}).isOk());
}

}  // namespace

// An engine binds the ten result ranges as the header documents them, as they are: every range is
// non-empty (a count of 0 still spans kMinRangeBytes), for a one-level map (no nodeRecords), a
// multi-level one and an empty frame, on the record path too; the validation layer judges the writes.
TEST_F(VulkanTrace, ResultRangesBindAsTheyAre) {
    auto ctx = vk::builderContext(*sVk);
    ASSERT_NE(ctx, nullptr);
    VkDevice dev = ctx->device();
    VkDescriptorSetLayoutBinding bindings[10];
    for (std::uint32_t i = 0; i < 10; ++i) bindings[i] = {i, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
    VkDescriptorSetLayoutCreateInfo li{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    li.bindingCount = 10;
    li.pBindings = bindings;
    VkDescriptorSetLayout layout = VK_NULL_HANDLE;
    ASSERT_EQ(vkCreateDescriptorSetLayout(dev, &li, nullptr, &layout), VK_SUCCESS);
    VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 10};
    VkDescriptorPoolCreateInfo pi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pi.maxSets = 1;
    pi.poolSizeCount = 1;
    pi.pPoolSizes = &ps;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    ASSERT_EQ(vkCreateDescriptorPool(dev, &pi, nullptr, &pool), VK_SUCCESS);
    VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    ai.descriptorPool = pool;
    ai.descriptorSetCount = 1;
    ai.pSetLayouts = &layout;
    VkDescriptorSet set = VK_NULL_HANDLE;
    ASSERT_EQ(vkAllocateDescriptorSets(dev, &ai, &set), VK_SUCCESS);

    Soup one;  // one triangle: a one-level tree, no nodeRecords
    one.pos = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    const Scene builtin = builtinScene();
    const auto views = builtin.views();
    Soup outside = one;  // all outside a fixed grid: no entries, no bricks
    for (auto& p : outside.pos) p += glm::vec3(100.0f);
    const MeshView ov = outside.view(), oneView = one.view();
    struct Case {
        const char* what;
        std::vector<MeshView> meshes;
        GridSpec spec;
        std::uint32_t minLevels;
    } cases[] = {{"one level", {oneView}, GridSpec::fit(16), 1},
                 {"several levels", views, GridSpec::fit(2048), 2},
                 {"empty", {ov}, GridSpec::fixed(GridDesc{{0, 0, 0}, 1.0f, {4, 4, 4}, 0}), 1}};
    for (const Case& c : cases) {
        ASSERT_TRUE(sVk->build(c.meshes, c.spec).isOk()) << c.what;
        const VulkanBrickmapBuffers& b = *sVk->vulkanBuffers();
        EXPECT_GE(layout::bvxTreeLevels(b.grid.dims), c.minLevels) << c.what;
        if (c.minLevels == 1 && std::string(c.what) == "one level") EXPECT_EQ(b.nodes, 0u) << c.what;
        const VulkanBufferRange* r[10] = {&b.topNodes, &b.cellTriBegin, &b.cellTris,        &b.brickCell,   &b.brickMask,
                                          &b.brickSubBegin, &b.brickTris, &b.triangleRecords, &b.subTriBegin, &b.nodeRecords};
        VkDescriptorBufferInfo info[10];
        VkWriteDescriptorSet w[10];
        for (std::uint32_t i = 0; i < 10; ++i) {
            EXPECT_GT(r[i]->size, 0u) << c.what << ": range " << i << " is empty";
            info[i] = {r[i]->buffer, r[i]->offset, r[i]->size};  // as handed out: no VK_WHOLE_SIZE
            w[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
            w[i].dstSet = set;
            w[i].dstBinding = i;
            w[i].descriptorCount = 1;
            w[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
            w[i].pBufferInfo = &info[i];
        }
        vkUpdateDescriptorSets(dev, 10, w, 0, nullptr);
        EXPECT_EQ(bvxtest::validationMessages().load(), 0) << c.what;
        // The host copy still has the exact sizes.
        const Brickmap& m = sVk->result();
        EXPECT_EQ(m.nodes.size(), b.nodes) << c.what;
        EXPECT_EQ(m.cellTris.size(), b.cellEntries) << c.what;
        EXPECT_EQ(m.brickCell.size(), b.bricks) << c.what;
        EXPECT_EQ(m.topNodes.size(), std::size_t(layout::bvxTopDims(m.grid.dims, layout::bvxTreeLevels(m.grid.dims)).x) *
                                         layout::bvxTopDims(m.grid.dims, layout::bvxTreeLevels(m.grid.dims)).y *
                                         layout::bvxTopDims(m.grid.dims, layout::bvxTreeLevels(m.grid.dims)).z)
            << c.what;
    }
    vkDestroyDescriptorPool(dev, pool, nullptr);
    vkDestroyDescriptorSetLayout(dev, layout, nullptr);
}
