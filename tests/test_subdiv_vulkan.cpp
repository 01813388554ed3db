// Subdivision on the GPU: SubdivEvaluator's stencil pass against OpenSubdiv's PrimvarRefiner on
// every shape, animated cages against the CPU oracle, recording into the caller's command buffer,
// and a changed cage point count. Validation layer on; any message fails the test.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <brickvox/subdivision.h>

#include "vk_context_test.h"
#include "assets.h"
#include "subdiv/subdiv_vulkan.h"
#include "subdiv_reference.h"
#include "vulkan/context.h"

namespace {

using bvx::SubdivCage;
using bvx::SubdivSurface;
using bvx::vk::Context;
using bvx::vk::SubdivEvaluator;


// One validated device per test.
class SubdivVulkan : public bvxtest::ValidatedContextTest {
protected:
    std::unique_ptr<SubdivEvaluator> evaluator(const SubdivSurface& s) {
        auto ev = SubdivEvaluator::create(mCtx, s);
        EXPECT_TRUE(ev.isOk()) << ev.status().message();
        return ev ? std::move(ev.value()) : nullptr;
    }
};

std::string shapePath(const std::string& name) { return bvxtest::asset("opensubdiv/" + name + ".obj"); }

SubdivCage loadShape(const std::string& name) {
    const std::string path = shapePath(name);
    auto cage = bvx::loadSubdivObj(path, bvx::subdivSchemeFromFileName(path).value_or(bvx::SubdivScheme::CatmullClark));
    EXPECT_TRUE(cage.isOk()) << cage.status().message();
    return cage ? *cage : SubdivCage{};
}

TEST_F(SubdivVulkan, EveryShapeMatchesPrimvarRefiner) {
    for (const char* name : bvxtest::kSubdivShapes) {
        BVX_REQUIRE_ASSET(shapePath(name));
        const SubdivCage cage = loadShape(name);
        const float tol = 1e-5f * bvxtest::extentOf(cage.points);
        for (int level = 1; level <= 3; ++level) {
            auto s = SubdivSurface::create(cage, level);
            ASSERT_TRUE(s.isOk()) << s.status().message();
            auto ev = evaluator(*s);
            ASSERT_TRUE(ev);
            std::vector<glm::vec3> gpu;
            bvx::Status st = ev->evaluate(cage.points, gpu);
            ASSERT_TRUE(st.isOk()) << st.message();
            const auto ref = bvxtest::referenceRefine(cage, level);
            ASSERT_EQ(gpu.size(), ref.size()) << name;
            EXPECT_LE(bvxtest::maxDifference(gpu, ref), tol) << name << " level " << level;
            EXPECT_EQ(ev->refinedPointCount(), s->refinedPointCount());
            EXPECT_EQ(ev->triangleCount(), s->triangleCount());
        }
    }
}

// Per frame only the cage points change; GPU = CPU oracle at every time.
TEST_F(SubdivVulkan, AnimatedCageMatchesCpu) {
    for (const char* name : {"catmark_pawn", "catmark_torus", "loop_icosahedron"}) {
        BVX_REQUIRE_ASSET(shapePath(name));
        const SubdivCage cage = loadShape(name);
        auto s = SubdivSurface::create(cage, 3);
        ASSERT_TRUE(s.isOk()) << s.status().message();
        auto ev = evaluator(*s);
        ASSERT_TRUE(ev);
        const float tol = 1e-5f * bvxtest::extentOf(cage.points);
        double gpuMs = 0;
        for (float t : {0.0f, 0.4f, 1.1f, 2.3f, 3.7f}) {
            const auto pts = bvxtest::waveCage(cage.points, t);
            std::vector<glm::vec3> gpu, cpu;
            const auto t0 = std::chrono::steady_clock::now();
            ASSERT_TRUE(ev->evaluate(pts, gpu).isOk());
            gpuMs += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
            ASSERT_TRUE(s->refineCpu(pts, cpu).isOk());
            EXPECT_LE(bvxtest::maxDifference(gpu, cpu), tol) << name << " t=" << t;
        }
        std::printf("%s level 3: %zu points, evaluate (upload + dispatch + download) %.2f ms/frame on %s\n", name,
                    s->refinedPointCount(), gpuMs / 5, mCtx->deviceName().c_str());
    }
}

// The builder's use: record into its own command buffer, read the device buffers after.
TEST_F(SubdivVulkan, RecordIntoCallersCommandBuffer) {
    BVX_REQUIRE_ASSET(shapePath("catmark_helmet"));
    const SubdivCage cage = loadShape("catmark_helmet");
    auto s = SubdivSurface::create(cage, 2);
    ASSERT_TRUE(s.isOk()) << s.status().message();
    auto ev = evaluator(*s);
    ASSERT_TRUE(ev);
    auto sub = bvx::vk::Submitter::create(mCtx);
    ASSERT_TRUE(sub.isOk()) << sub.status().message();
    const VkDeviceSize pointBytes = ev->refinedPointCount() * sizeof(glm::vec3);
    const VkDeviceSize triBytes = ev->triangleCount() * 3 * sizeof(std::uint32_t);
    auto points = bvx::vk::createBuffer(*mCtx, pointBytes, bvx::vk::MemoryKind::HostVisible);
    auto tris = bvx::vk::createBuffer(*mCtx, triBytes, bvx::vk::MemoryKind::HostVisible);
    ASSERT_TRUE(points.isOk() && tris.isOk());
    for (float t : {0.5f, 1.5f}) {
        const auto pts = bvxtest::waveCage(cage.points, t);
        ASSERT_TRUE(ev->setCagePoints(pts).isOk());
        VkCommandBuffer cmd = (*sub)->begin();
        ASSERT_NE(cmd, VK_NULL_HANDLE);
        ev->record(cmd);  // ends with refined points visible to transfers and compute
        VkBufferCopy a{0, 0, pointBytes}, b{0, 0, triBytes};
        vkCmdCopyBuffer(cmd, ev->refinedPoints().buffer, points->buffer, 1, &a);
        vkCmdCopyBuffer(cmd, ev->triangleIndices().buffer, tris->buffer, 1, &b);
        VkMemoryBarrier mb{};
        mb.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
        mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
        mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0, nullptr);
        ASSERT_TRUE((*sub)->submitAndWait().isOk());
        std::vector<glm::vec3> gpu(ev->refinedPointCount()), cpu;
        std::memcpy(gpu.data(), points->mapped, pointBytes);
        ASSERT_TRUE(s->refineCpu(pts, cpu).isOk());
        EXPECT_LE(bvxtest::maxDifference(gpu, cpu), 1e-5f * bvxtest::extentOf(cage.points)) << "t=" << t;
        EXPECT_EQ(std::memcmp(tris->mapped, s->triangles().data(), triBytes), 0);
    }
    bvx::vk::destroyBuffer(*mCtx, *points);
    bvx::vk::destroyBuffer(*mCtx, *tris);
}

TEST_F(SubdivVulkan, CagePointCountChanged) {
    const SubdivCage cage = loadShape("loop_cube");
    auto s = SubdivSurface::create(cage, 1);
    ASSERT_TRUE(s.isOk()) << s.status().message();
    auto ev = evaluator(*s);
    ASSERT_TRUE(ev);
    std::vector<glm::vec3> pts(cage.points.begin(), cage.points.end() - 1), out;
    bvx::Status st = ev->evaluate(pts, out);
    ASSERT_FALSE(st.isOk());
    EXPECT_EQ(st.code(), bvx::ErrorCode::InvalidArgument);
    EXPECT_NE(st.message().find(std::to_string(pts.size()) + " cage points given, the surface was created with " +
                                std::to_string(cage.points.size())),
              std::string::npos)
        << st.message();
    EXPECT_TRUE(out.empty());
    EXPECT_FALSE(ev->setCagePoints({}).isOk());
    ASSERT_TRUE(ev->evaluate(cage.points, out).isOk());  // still usable
    EXPECT_EQ(out.size(), s->refinedPointCount());
}

// Level 4 of the largest shape (the most stencils): still = PrimvarRefiner.
TEST_F(SubdivVulkan, Level4Pawn) {
    BVX_REQUIRE_ASSET(shapePath("catmark_pawn"));
    const SubdivCage cage = loadShape("catmark_pawn");
    auto s = SubdivSurface::create(cage, 4);
    ASSERT_TRUE(s.isOk()) << s.status().message();
    auto ev = evaluator(*s);
    ASSERT_TRUE(ev);
    std::vector<glm::vec3> gpu;
    ASSERT_TRUE(ev->evaluate(cage.points, gpu).isOk());
    EXPECT_LE(bvxtest::maxDifference(gpu, bvxtest::referenceRefine(cage, 4)), 1e-5f * bvxtest::extentOf(cage.points));
}

}  // namespace
