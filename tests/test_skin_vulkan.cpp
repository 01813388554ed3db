// GPU skinning (bvx::vk::Skinner, shaders/skin.comp) = CPU skinning (bvx::skinCpu) within 1e-5
// of the model's extent, for every skinned asset at several times, with the validation layer on
// and no message; rigid meshes, instancing, recording into the caller's command buffer, bad input.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "anim/skin_vulkan.h"
#include "assets.h"
#include "brickvox/animation.h"
#include "brickvox/grid.h"

using bvx::vk::Context;
using bvx::vk::Skinner;

namespace {

const char* const kSkinned[] = {"gltf/SimpleSkin/SimpleSkin.gltf", "gltf/RiggedSimple/RiggedSimple.glb",
                                "gltf/RiggedFigure/RiggedFigure.glb", "gltf/CesiumMan/CesiumMan.glb"};
const double kTimes[] = {0.0, 0.3, 0.77, 1.2, 1.65, 2.9};

// One validation-enabled context for the whole suite; every message is counted and printed.
std::atomic<int> gMessages{0};
std::shared_ptr<Context> context() {
    static std::shared_ptr<Context> ctx = [] {
        bvx::VulkanDeviceDesc d;
        d.validation = true;
        d.onMessage = [](bvx::VulkanMessageSeverity, const char* msg) {
            ++gMessages;
            std::fprintf(stderr, "[validation] %s\n", msg);
        };
        auto c = Context::create(d);
        if (!c) ADD_FAILURE() << c.status().message();
        return c ? *c : nullptr;
    }();
    return ctx;
}

class SkinVulkan : public ::testing::Test {
protected:
    void SetUp() override {
        ctx = context();
        ASSERT_TRUE(ctx) << "no Vulkan device";
        before = gMessages.load();
    }
    void TearDown() override { EXPECT_EQ(gMessages.load(), before) << "validation messages"; }
    std::shared_ptr<Context> ctx;
    int before = 0;
};

bvx::AnimatedModel load(const std::string& path) {
    auto m = bvx::loadAnimatedGltf(path);
    EXPECT_TRUE(m.isOk()) << m.status().message();
    return m ? std::move(m.value()) : bvx::AnimatedModel{};
}

double extentOf(const std::vector<glm::vec3>& p) {
    bvx::Bounds b;
    for (const glm::vec3& v : p) b.extend(v);
    return b.empty() ? 0.0 : double(glm::length(b.hi - b.lo));
}

// Largest |gpu - cpu| over the vertices, relative to the CPU positions' bounding-box diagonal.
double relativeError(const std::vector<glm::vec3>& gpu, const std::vector<glm::vec3>& cpu) {
    double e = 0;
    for (std::size_t v = 0; v < cpu.size(); ++v) e = std::max(e, double(glm::length(gpu[v] - cpu[v])));
    return e / std::max(extentOf(cpu), 1e-30);
}

std::vector<glm::vec3> cpuSkin(const bvx::AnimatedPrimitive& p, const std::vector<glm::mat4>& mats) {
    std::vector<glm::vec3> out(p.positions.size());
    bvx::skinCpu(p.positions, p.joints, p.weights, mats, out);
    return out;
}

}  // namespace

TEST_F(SkinVulkan, EqualsCpuOnEverySkinnedAsset) {
    std::printf("device: %s\n", ctx->deviceName().c_str());
    for (const char* rel : kSkinned) {
        const std::string path = bvxtest::asset(rel);
        BVX_REQUIRE_ASSET(path);
        bvx::AnimatedModel m = load(path);
        for (const bvx::AnimatedPrimitive& p : m.primitives) {
            std::vector<glm::mat4> mats;
            bvx::Pose pose;
            bvx::evaluatePose(m, 0, 0.0, bvx::TimeMode::Loop, pose);
            bvx::jointMatrices(m, p, pose, mats);
            auto sk = Skinner::create(ctx, p.positions, p.joints, p.weights, std::uint32_t(mats.size()));
            ASSERT_TRUE(sk.isOk()) << sk.status().message();
            double worst = 0;
            for (double t : kTimes) {
                bvx::evaluatePose(m, 0, t, bvx::TimeMode::Loop, pose);
                bvx::jointMatrices(m, p, pose, mats);
                auto gpu = (*sk)->run(mats);
                ASSERT_TRUE(gpu.isOk()) << gpu.status().message();
                const std::vector<glm::vec3> cpu = cpuSkin(p, mats);
                ASSERT_EQ(gpu->size(), cpu.size());
                const double e = relativeError(*gpu, cpu);
                EXPECT_LE(e, 1e-5) << rel << " " << p.name << " t=" << t;
                worst = std::max(worst, e);
            }
            std::printf("  %s %s: %zu vertices, %zu joint matrices, max |gpu-cpu| / extent = %.3g\n", rel,
                        p.name.c_str(), p.positions.size(), mats.size(), worst);
        }
    }
}

TEST_F(SkinVulkan, RigidMeshUsesMatrixZero) {
    const std::string path = bvxtest::asset("gltf/BoxAnimated/BoxAnimated.glb");
    BVX_REQUIRE_ASSET(path);
    bvx::AnimatedModel m = load(path);
    for (const bvx::AnimatedPrimitive& p : m.primitives) {
        auto sk = Skinner::create(ctx, p.positions, {}, {}, 1);
        ASSERT_TRUE(sk.isOk()) << sk.status().message();
        bvx::Pose pose;
        std::vector<glm::mat4> mats;
        for (double t : {0.5, 1.6, 2.2, 3.0, 3.5}) {
            bvx::evaluatePose(m, 0, t, bvx::TimeMode::Loop, pose);
            bvx::jointMatrices(m, p, pose, mats);
            ASSERT_EQ(mats.size(), 1u);
            auto gpu = (*sk)->run(mats);
            ASSERT_TRUE(gpu.isOk()) << gpu.status().message();
            EXPECT_LE(relativeError(*gpu, cpuSkin(p, mats)), 1e-5) << p.name << " t=" << t;
        }
    }
}

// Three instances of CesiumMan at different times in one dispatch; instance i's positions follow
// instance i's matrices.
TEST_F(SkinVulkan, InstancesInOneDispatch) {
    const std::string path = bvxtest::asset("gltf/CesiumMan/CesiumMan.glb");
    BVX_REQUIRE_ASSET(path);
    bvx::AnimatedModel m = load(path);
    const bvx::AnimatedPrimitive& p = m.primitives[0];
    const std::uint32_t joints = std::uint32_t(m.skins[0].joints.size() + 1);
    auto sk = Skinner::create(ctx, p.positions, p.joints, p.weights, joints, 4);
    ASSERT_TRUE(sk.isOk()) << sk.status().message();
    std::vector<glm::mat4> all, mats;
    std::vector<std::vector<glm::vec3>> cpu;
    bvx::Pose pose;
    for (double t : {0.2, 0.9, 1.5}) {
        bvx::evaluatePose(m, 0, t, bvx::TimeMode::Loop, pose);
        bvx::jointMatrices(m, p, pose, mats);
        all.insert(all.end(), mats.begin(), mats.end());
        cpu.push_back(cpuSkin(p, mats));
    }
    auto gpu = (*sk)->run(all);
    ASSERT_TRUE(gpu.isOk()) << gpu.status().message();
    EXPECT_EQ((*sk)->instances(), 3u);
    ASSERT_EQ(gpu->size(), 3 * p.positions.size());
    for (std::size_t i = 0; i < 3; ++i) {
        std::vector<glm::vec3> one(gpu->begin() + std::ptrdiff_t(i * p.positions.size()),
                                   gpu->begin() + std::ptrdiff_t((i + 1) * p.positions.size()));
        EXPECT_LE(relativeError(one, cpu[i]), 1e-5) << "instance " << i;
    }
    // Too many instances, or a count that is not a multiple of the joint count.
    std::vector<glm::mat4> five(5 * joints, glm::mat4(1.0f));
    EXPECT_EQ((*sk)->setJointMatrices(five).code(), bvx::ErrorCode::InvalidArgument);
    EXPECT_EQ((*sk)->setJointMatrices(std::span(all).first(joints + 1)).code(), bvx::ErrorCode::InvalidArgument);
    EXPECT_EQ((*sk)->setJointMatrices({}).code(), bvx::ErrorCode::InvalidArgument);
}

// The engine path: the dispatch recorded into the caller's command buffer, writing into the
// caller's buffer at an offset, followed by the caller's own pass (here a copy) without a host
// round trip in between.
TEST_F(SkinVulkan, RecordsIntoCallerCommandBufferAndBuffer) {
    const std::string path = bvxtest::asset("gltf/RiggedFigure/RiggedFigure.glb");
    BVX_REQUIRE_ASSET(path);
    bvx::AnimatedModel m = load(path);
    const bvx::AnimatedPrimitive& p = m.primitives[0];
    bvx::Pose pose;
    std::vector<glm::mat4> mats;
    bvx::evaluatePose(m, 0, 0.6, bvx::TimeMode::Loop, pose);
    bvx::jointMatrices(m, p, pose, mats);
    auto sk = Skinner::create(ctx, p.positions, p.joints, p.weights, std::uint32_t(mats.size()));
    ASSERT_TRUE(sk.isOk()) << sk.status().message();

    const VkDeviceSize align = std::max<VkDeviceSize>(ctx->limits().minStorageBufferOffsetAlignment, 4);
    const VkDeviceSize offset = align * 3, bytes = p.positions.size() * sizeof(glm::vec3);
    auto big = bvx::vk::createBuffer(*ctx, offset + bytes + 64, bvx::vk::MemoryKind::Device);
    auto host = bvx::vk::createBuffer(*ctx, bytes, bvx::vk::MemoryKind::HostVisible);
    ASSERT_TRUE(big.isOk() && host.isOk());
    EXPECT_EQ((*sk)->setOutput({big->buffer, offset + 1, bytes}).code(), bvx::ErrorCode::InvalidArgument);  // misaligned
    EXPECT_EQ((*sk)->setOutput({big->buffer, offset, bytes - 12}).code(), bvx::ErrorCode::InvalidArgument);  // small
    ASSERT_TRUE((*sk)->setOutput({big->buffer, offset, bytes}).isOk());
    EXPECT_EQ((*sk)->output().offset, offset);
    ASSERT_TRUE((*sk)->setJointMatrices(mats).isOk());

    auto sub = bvx::vk::Submitter::create(ctx);
    ASSERT_TRUE(sub.isOk());
    for (int frame = 0; frame < 2; ++frame) {  // twice: the second frame reuses everything
        VkCommandBuffer cmd = (*sub)->begin();
        ASSERT_NE(cmd, VK_NULL_HANDLE);
        (*sk)->record(cmd);
        VkBufferCopy region{offset, 0, bytes};
        vkCmdCopyBuffer(cmd, big->buffer, host->buffer, 1, &region);
        VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
        mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
        mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0,
                             nullptr);
        ASSERT_TRUE((*sub)->submitAndWait().isOk());
        std::vector<glm::vec3> gpu(p.positions.size());
        std::memcpy(gpu.data(), host->mapped, bytes);
        EXPECT_LE(relativeError(gpu, cpuSkin(p, mats)), 1e-5) << "frame " << frame;
        bvx::evaluatePose(m, 0, 1.1, bvx::TimeMode::Loop, pose);
        bvx::jointMatrices(m, p, pose, mats);
        ASSERT_TRUE((*sk)->setJointMatrices(mats).isOk());
    }
    sub->reset();
    bvx::vk::destroyBuffer(*ctx, *big);
    bvx::vk::destroyBuffer(*ctx, *host);
}

TEST_F(SkinVulkan, BadInputAndEmptyMesh) {
    std::vector<glm::vec3> pos = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    std::vector<glm::uvec4> j = {{0, 0, 0, 0}, {1, 0, 0, 0}, {2, 0, 0, 0}};
    std::vector<glm::vec4> w(3, glm::vec4(1, 0, 0, 0));
    auto r = Skinner::create(ctx, pos, j, w, 2);  // index 2 >= 2 matrices
    ASSERT_FALSE(r.isOk());
    EXPECT_EQ(r.status().code(), bvx::ErrorCode::InvalidArgument);
    EXPECT_NE(r.status().message().find("vertex 2: joint index 2 >= jointCount 2"), std::string::npos)
        << r.status().message();
    EXPECT_EQ(Skinner::create(ctx, pos, std::span(j).first(2), w, 3).status().code(), bvx::ErrorCode::InvalidArgument);
    EXPECT_EQ(Skinner::create(ctx, pos, j, w, 0).status().code(), bvx::ErrorCode::InvalidArgument);
    EXPECT_EQ(Skinner::create(nullptr, pos, j, w, 3).status().code(), bvx::ErrorCode::InvalidArgument);

    auto empty = Skinner::create(ctx, {}, {}, {}, 1);
    ASSERT_TRUE(empty.isOk()) << empty.status().message();
    glm::mat4 id(1.0f);
    auto out = (*empty)->run(std::span(&id, 1));
    ASSERT_TRUE(out.isOk()) << out.status().message();
    EXPECT_TRUE(out->empty());
}
