// The GPU frame for engines (vulkan_frame.h): builds recorded into the test's own command buffers
// with frames in flight equal the CPU reference; device mesh views; overflow in a recorded frame
// (marked incomplete, guard bands intact, later frames complete and equal); a dense cell; the
// world-anchored grid keeping a static mesh's voxels still; automatic grids recorded (recordBuild
// and DynamicScene::record), their statistics arriving lagged. Validation (with synchronization
// validation in the frames-in-flight and automatic-grid tests) must stay silent.
#include <bit>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <set>
#include <tuple>

#include <glm/gtc/matrix_transform.hpp>

#include "soup.h"
#include "assets.h"
#include "brickmap_compare.h"
#include "brickvox/animation.h"
#include "brickvox/builder.h"
#include "brickvox/dynamic_scene.h"
#include "brickvox/io.h"
#include "brickvox/vulkan_frame.h"
#include "vk_test.h"
#include "vulkan/builder_device.h"

using namespace bvx;

namespace {

using bvxtest::firstDifference;

// The engine side: a command pool on brickvox's queue family, a command buffer and fence per frame.
struct Frames {
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    VkCommandPool pool = VK_NULL_HANDLE;
    std::vector<VkCommandBuffer> cmds;
    std::vector<VkFence> fences;

    explicit Frames(const Builder& b, std::uint32_t n) : device(builderDevice(b)), queue(builderQueue(b)) {
        VkCommandPoolCreateInfo pi{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
        pi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
        pi.queueFamilyIndex = builderQueueFamily(b);
        EXPECT_EQ(vkCreateCommandPool(device, &pi, nullptr, &pool), VK_SUCCESS);
        cmds.resize(n);
        VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        ai.commandPool = pool;
        ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        ai.commandBufferCount = n;
        EXPECT_EQ(vkAllocateCommandBuffers(device, &ai, cmds.data()), VK_SUCCESS);
        fences.resize(n);
        for (auto& f : fences) {
            VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
            fi.flags = VK_FENCE_CREATE_SIGNALED_BIT;
            EXPECT_EQ(vkCreateFence(device, &fi, nullptr, &f), VK_SUCCESS);
        }
    }
    ~Frames() {
        vkWaitForFences(device, std::uint32_t(fences.size()), fences.data(), VK_TRUE, UINT64_MAX);
        for (VkFence f : fences) vkDestroyFence(device, f, nullptr);
        vkDestroyCommandPool(device, pool, nullptr);
    }
    VkCommandBuffer begin(std::uint32_t slot) {
        vkWaitForFences(device, 1, &fences[slot], VK_TRUE, UINT64_MAX);
        vkResetCommandBuffer(cmds[slot], 0);
        VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
        vkBeginCommandBuffer(cmds[slot], &bi);
        return cmds[slot];
    }
    void submit(std::uint32_t slot) {
        vkEndCommandBuffer(cmds[slot]);
        vkResetFences(device, 1, &fences[slot]);
        VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
        si.commandBufferCount = 1;
        si.pCommandBuffers = &cmds[slot];
        EXPECT_EQ(vkQueueSubmit(queue, 1, &si, fences[slot]), VK_SUCCESS);
    }
    void wait(std::uint32_t slot) { vkWaitForFences(device, 1, &fences[slot], VK_TRUE, UINT64_MAX); }
};

using bvxtest::Soup;

class VulkanRecord : public ::testing::Test {
protected:
    void TearDown() override { EXPECT_EQ(bvxtest::validationMessages().load(), 0) << "validation messages"; }
};

glm::mat4 walk(int i, float t) {
    const float a = 6.2831853f * float(i) / 3.0f + 0.4f * t;
    return glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(2.0f * std::cos(a), 0.0f, 2.0f * std::sin(a))), -a, glm::vec3(0, 1, 0));
}

// A crowd of skinned CesiumMan on a static floor, the same on every backend it is built for.
struct Crowd {
    AnimatedModel model;
    std::vector<InstanceHandle> people;
    void populate(DynamicScene& s) {
        const AnimatedPrimitive& body = model.primitives.at(0);
        Pose pose;
        evaluatePose(model, 0, 0.0, TimeMode::Loop, pose);
        std::vector<glm::mat4> joints;
        jointMatrices(model, body, pose, joints);
        auto h = s.addSkinnedMesh(body.positions, body.joints, body.weights, std::uint32_t(joints.size()), body.indices, "man");
        ASSERT_TRUE(h.isOk()) << h.status().message();
        const std::vector<glm::vec3> floor = {{-4, 0, -4}, {4, 0, -4}, {4, 0, 4}, {-4, 0, 4}};
        const std::vector<std::uint32_t> quad = {0, 1, 2, 0, 2, 3};
        auto f = s.addMesh(floor, quad, "floor");
        ASSERT_TRUE(f.isOk());
        ASSERT_TRUE(s.addInstance(*f, glm::mat4(1.0f)).isOk());
        for (int i = 0; i < 3; ++i) people.push_back(*s.addInstance(*h, walk(i, 0)));
    }
    void animate(DynamicScene& s, float t) {
        Pose pose;
        std::vector<glm::mat4> joints;
        for (int i = 0; i < int(people.size()); ++i) {
            evaluatePose(model, 0, t + 0.3 * i, TimeMode::Loop, pose);
            jointMatrices(model, model.primitives[0], pose, joints);
            ASSERT_TRUE(s.setJointMatrices(people[i], joints).isOk());
            ASSERT_TRUE(s.setTransform(people[i], walk(i, t)).isOk());
        }
    }
};

// Frames recorded with N in flight (synchronization validation on) and checked one by one: after
// frame k's fence, its result equals the CPU scene's frame k; the statistics arrive N frames late.
TEST_F(VulkanRecord, FramesInFlightEqualCpu) {
    const std::string path = bvxtest::asset("gltf/CesiumMan/CesiumMan.glb");
    BVX_REQUIRE_ASSET(path);
    for (std::uint32_t n : {2u, 3u}) {
        Crowd crowd;
        auto m = loadAnimatedGltf(path);
        ASSERT_TRUE(m.isOk());
        crowd.model = std::move(*m);
        BuilderDesc vd = bvxtest::vulkanDesc();
        vd.vulkan.synchronizationValidation = n == 2;  // hazards between passes and frames (slow: once)
        vd.framesInFlight = n;
        auto gpu = DynamicScene::create(vd);
        auto cpu = DynamicScene::create({});
        ASSERT_TRUE(gpu.isOk()) << gpu.status().message();
        crowd.populate(**gpu);
        crowd.populate(**cpu);
        Frames frames((*gpu)->builder(), n);
        const GridSpec spec = GridSpec::fit(96);
        for (int k = 0; k < 7; ++k) {
            const std::uint32_t slot = std::uint32_t(k) % n;
            VkCommandBuffer cmd = frames.begin(slot);  // waits for frame k - n only
            crowd.animate(**gpu, 0.2f * float(k));
            auto rec = (*gpu)->record(cmd, spec);
            ASSERT_TRUE(rec.isOk()) << rec.status().message();
            EXPECT_EQ(rec->frameIndex, std::uint64_t(k));
            frames.submit(slot);
            const BuildStats& lagged = (*gpu)->builder().stats();
            if (k >= int(n)) {  // frame k - n was harvested when frame k was recorded
                EXPECT_GE(lagged.frameIndex, std::uint64_t(k) - n);
                EXPECT_TRUE(lagged.complete) << lagged.capacityNote;
            }
            if (k % 3 == 2) {  // every third frame: wait and compare
                frames.wait(slot);
                crowd.animate(**cpu, 0.2f * float(k));
                ASSERT_TRUE((*cpu)->build(spec).isOk());
                EXPECT_EQ(firstDifference((*cpu)->builder().result(), (*gpu)->builder().result()), "") << "n " << n << " frame " << k;
            }
        }
    }
}

// A ring shorter than two frames, or absurdly long, is a clear error.
TEST_F(VulkanRecord, FramesInFlightOutOfRange) {
    for (std::uint32_t n : {0u, 1u, 17u}) {
        BuilderDesc d = bvxtest::vulkanDesc();
        d.framesInFlight = n;
        auto b = Builder::create(d);
        ASSERT_FALSE(b.isOk()) << n;
        EXPECT_NE(b.status().message().find("framesInFlight"), std::string::npos) << b.status().message();
    }
    auto cpu = bvxtest::makeBuilder({});  // the record path is Vulkan-only
    auto r = recordBuild(*cpu, VK_NULL_HANDLE, std::span<const VulkanMeshView>{}, GridSpec::fit(64));
    EXPECT_FALSE(r.isOk());
    EXPECT_NE(r.status().message().find("Vulkan"), std::string::npos);
}

// An engine's own device buffers (interleaved vertices, uint16 and uint32 indices, non-indexed)
// voxelized through recordBuild on an external device: equal to the CPU build of the same meshes.
TEST_F(VulkanRecord, DeviceMeshViewsEqualCpu) {
    bvxtest::ExternalDevice ext;
    ASSERT_TRUE(ext.create());
    {
        BuilderDesc d = ext.desc();
        auto vk = bvxtest::makeBuilder(d);
        ASSERT_NE(vk, nullptr);
        auto cpu = bvxtest::makeBuilder({});
        const Scene scene = builtinScene();
        // One device buffer: each mesh's interleaved vertices (position + 3 floats padding), then indices.
        std::vector<std::uint32_t> words;
        std::vector<VulkanMeshView> views;
        std::vector<MeshView> host;
        std::vector<std::vector<glm::vec3>> soups;
        for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
            const Mesh& m = scene.meshes[i];
            VulkanMeshView v;
            v.vertexOffset = words.size() * 4;
            v.vertexStride = 24;
            v.vertexCount = std::uint32_t(m.positions.size());
            for (const glm::vec3& p : m.positions) {
                const float f[6] = {p.x, p.y, p.z, 1.0f, 2.0f, 3.0f};
                for (float x : f) words.push_back(std::bit_cast<std::uint32_t>(x));
            }
            v.triangleCount = std::uint32_t(m.indices.size() / 3);
            v.indexOffset = words.size() * 4;
            v.indexType = i % 2 && m.positions.size() < 65536 ? VK_INDEX_TYPE_UINT16 : VK_INDEX_TYPE_UINT32;
            if (v.indexType == VK_INDEX_TYPE_UINT16) {
                for (std::size_t k = 0; k < m.indices.size(); k += 2)
                    words.push_back(m.indices[k] | (k + 1 < m.indices.size() ? m.indices[k + 1] << 16 : 0u));
            } else {
                words.insert(words.end(), m.indices.begin(), m.indices.end());
            }
            v.meshId = std::uint32_t(i);
            views.push_back(v);
            MeshView h;
            h.positions = m.positions.data();
            h.vertexCount = m.positions.size();
            h.indices = m.indices.data();
            h.indexType = IndexType::U32;
            h.triangleCount = m.indices.size() / 3;
            h.meshId = std::uint32_t(i);
            host.push_back(h);
        }
        {  // a non-indexed soup (with one NaN triangle, rejected on both sides)
            soups.push_back({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.5f, 0.5f, 0.5f}, {std::nanf(""), 0, 0}, {1, 1, 1}});
            VulkanMeshView v;
            v.vertexOffset = words.size() * 4;
            v.vertexCount = 6;
            v.triangleCount = 2;
            v.meshId = 99;
            for (const glm::vec3& p : soups.back())
                for (int c = 0; c < 3; ++c) words.push_back(std::bit_cast<std::uint32_t>(p[c]));
            views.push_back(v);
            MeshView h;
            h.positions = soups.back().data();
            h.vertexCount = 6;
            h.triangleCount = 2;
            h.meshId = 99;
            host.push_back(h);
        }
        // The buffer, host-visible for the test's upload (an engine's would be device-local).
        VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
        bi.size = words.size() * 4;
        bi.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
        VkBuffer buf, alias;  // two buffers over the same memory: views in runs of different buffers
        ASSERT_EQ(vkCreateBuffer(ext.device, &bi, nullptr, &buf), VK_SUCCESS);
        ASSERT_EQ(vkCreateBuffer(ext.device, &bi, nullptr, &alias), VK_SUCCESS);
        VkMemoryRequirements req;
        vkGetBufferMemoryRequirements(ext.device, buf, &req);
        VkPhysicalDeviceMemoryProperties mp;
        vkGetPhysicalDeviceMemoryProperties(ext.physical, &mp);
        std::uint32_t type = 0;
        const VkMemoryPropertyFlags want = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
        while (type < mp.memoryTypeCount && !((req.memoryTypeBits >> type & 1) && (mp.memoryTypes[type].propertyFlags & want) == want)) ++type;
        ASSERT_LT(type, mp.memoryTypeCount);
        VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
        ai.allocationSize = req.size;
        ai.memoryTypeIndex = type;
        VkDeviceMemory mem;
        ASSERT_EQ(vkAllocateMemory(ext.device, &ai, nullptr, &mem), VK_SUCCESS);
        vkBindBufferMemory(ext.device, buf, mem, 0);
        vkBindBufferMemory(ext.device, alias, mem, 0);
        void* p = nullptr;
        vkMapMemory(ext.device, mem, 0, VK_WHOLE_SIZE, 0, &p);
        std::memcpy(p, words.data(), words.size() * 4);
        vkUnmapMemory(ext.device, mem);
        for (auto& v : views) {
            v.vertexBuffer = buf;
            if (v.meshId != 99) v.indexBuffer = buf;
        }
        {
            Frames frames(*vk, 2);
            for (const GridSpec& spec : {GridSpec::fit(128), GridSpec::anchoredAt(0.25f)}) {
                VkCommandBuffer cmd = frames.begin(0);
                auto rec = recordBuild(*vk, cmd, views, spec);
                ASSERT_TRUE(rec.isOk()) << rec.status().message();
                frames.submit(0);
                frames.wait(0);
                Status cs = cpu->build(host, spec);
                ASSERT_TRUE(cs.isOk()) << cs.message();
                EXPECT_EQ(firstDifference(cpu->result(), vk->result()), "");
                EXPECT_EQ(vk->stats().rejectedTriangles, 1u);
            }
            {  // Views over two buffers, alternating: one gather dispatch per run of shared buffers.
                std::vector<VulkanMeshView> mixed = views;
                for (std::size_t i = 0; i < mixed.size(); i += 2) {
                    mixed[i].vertexBuffer = alias;
                    if (mixed[i].indexBuffer) mixed[i].indexBuffer = alias;
                }
                mixed[1].indexBuffer = mixed[1].indexBuffer ? alias : VK_NULL_HANDLE;  // vertices and indices apart
                VkCommandBuffer cmd = frames.begin(0);
                auto rec = recordBuild(*vk, cmd, mixed, GridSpec::fit(128));
                ASSERT_TRUE(rec.isOk()) << rec.status().message();
                frames.submit(0);
                frames.wait(0);
                ASSERT_TRUE(cpu->build(host, GridSpec::fit(128)).isOk());
                EXPECT_EQ(firstDifference(cpu->result(), vk->result()), "");
            }
            // Bad views are errors that record nothing.
            std::vector<VulkanMeshView> bad = views;
            bad[0].vertexStride = 6;
            VkCommandBuffer cmd = frames.begin(0);
            auto r = recordBuild(*vk, cmd, bad, GridSpec::fit(64));
            EXPECT_FALSE(r.isOk());
            EXPECT_NE(r.status().message().find("mesh 0"), std::string::npos) << r.status().message();
            frames.submit(0);
        }
        vk.reset();
        vkDestroyBuffer(ext.device, buf, nullptr);
        vkDestroyBuffer(ext.device, alias, nullptr);
        vkFreeMemory(ext.device, mem, nullptr);
    }
    ext.destroy();
}

bool sameAuto(const AutoGridStats& a, const AutoGridStats& b) {
    return a.used == b.used && a.medianBin == b.medianBin && std::memcmp(&a.medianEdge, &b.medianEdge, 4) == 0 &&
           std::memcmp(&a.subCellSize, &b.subCellSize, 4) == 0 && a.doublings == b.doublings && a.estimateBytes == b.estimateBytes &&
           a.budgetBytes == b.budgetBytes;
}
std::string autoText(const AutoGridStats& a) {
    return "used " + std::to_string(a.used) + " bin " + std::to_string(a.medianBin) + " L " + std::to_string(a.medianEdge) + " h " +
           std::to_string(a.subCellSize) + " doublings " + std::to_string(a.doublings) + " estimate " + std::to_string(a.estimateBytes) +
           " budget " + std::to_string(a.budgetBytes);
}

// Automatic grids on the record path: recordBuild computes the grid on the GPU with no readback;
// each frame's AutoGridStats arrive with its lagged statistics (N frames later) and equal the
// CPU's (also in the first frames, which overflow the first guesses of the capacities: the grid
// pass comes first), and the results equal the CPU's once the buffers have grown. Frames
// alternate budgets, so a stale value shows.
TEST_F(VulkanRecord, AutomaticGridStatsArriveLagged) {
    const Scene scene = builtinScene();
    const auto views = scene.views();
    auto cpu = bvxtest::makeBuilder({});
    ASSERT_TRUE(cpu->build(views, GridSpec::autoSized()).isOk());
    const AutoGridStats wide = cpu->stats().autoGrid;
    const std::uint64_t tightBudget = wide.estimateBytes / 2;  // forces more doublings
    ASSERT_TRUE(cpu->build(views, GridSpec::autoSized(tightBudget)).isOk());
    const Brickmap tightMap = cpu->result();
    const AutoGridStats tight = cpu->stats().autoGrid;
    ASSERT_GT(tight.doublings, wide.doublings);
    ASSERT_TRUE(cpu->build(views, GridSpec::autoSized()).isOk());
    const Brickmap wideMap = cpu->result();
    for (std::uint32_t n : {2u, 3u}) {
        SCOPED_TRACE("frames in flight " + std::to_string(n));
        BuilderDesc d = bvxtest::vulkanDesc();
        d.framesInFlight = n;
        d.vulkan.synchronizationValidation = n == 2;  // the histogram's clear, atomics and reads (slow: once)
        auto vk = bvxtest::makeBuilder(d);
        ASSERT_NE(vk, nullptr);
        Frames frames(*vk, n);
        auto specOf = [&](int k) { return k % 2 ? GridSpec::autoSized(tightBudget) : GridSpec::autoSized(); };
        const int kFrames = 16;
        for (int k = 0; k < kFrames; ++k) {
            const std::uint32_t slot = std::uint32_t(k) % n;
            VkCommandBuffer cmd = frames.begin(slot);
            auto rec = recordBuild(*vk, cmd, std::span<const MeshView>(views), specOf(k));
            ASSERT_TRUE(rec.isOk()) << rec.status().message();
            frames.submit(slot);
            if (k >= int(n)) {  // frame k - n's statistics, harvested when frame k was recorded
                const BuildStats& st = vk->stats();
                ASSERT_EQ(st.frameIndex, std::uint64_t(k) - n);
                if (k >= kFrames - 2) {
                    EXPECT_TRUE(st.complete) << st.capacityNote;  // grown by then
                }
                const AutoGridStats& want = (k - n) % 2 ? tight : wide;
                EXPECT_TRUE(sameAuto(st.autoGrid, want)) << "frame " << k - n << ": " << autoText(st.autoGrid) << " vs " << autoText(want);
            }
        }
        // The last frame, waited for: its result and (harvested for the download) its statistics.
        for (std::uint32_t i = 0; i < n; ++i) frames.wait(i);
        const Brickmap& last = vk->result();
        EXPECT_TRUE(vk->stats().complete) << vk->stats().capacityNote;
        EXPECT_EQ(firstDifference(tightMap, last), "");
        EXPECT_EQ(std::memcmp(&tightMap.grid, &last.grid, sizeof last.grid), 0);
        EXPECT_EQ(vk->stats().frameIndex, std::uint64_t(kFrames - 1));
        EXPECT_TRUE(sameAuto(vk->stats().autoGrid, tight)) << autoText(vk->stats().autoGrid);
        // build() reports its own frame's, then a fixed grid reports none.
        ASSERT_TRUE(vk->build(views, GridSpec::autoSized()).isOk());
        EXPECT_TRUE(sameAuto(vk->stats().autoGrid, wide)) << autoText(vk->stats().autoGrid);
        EXPECT_EQ(firstDifference(wideMap, vk->result()), "");
        ASSERT_TRUE(vk->build(views, GridSpec::fit(64)).isOk());
        EXPECT_FALSE(vk->stats().autoGrid.used);
    }
}

// DynamicScene::record and build with an automatic grid (the scene's deformation on the GPU, the
// grid from its world triangles): equal to the CPU scene, statistics included (the results once
// the first frames have grown the buffers).
TEST_F(VulkanRecord, DynamicSceneAutomaticGridEqualsCpu) {
    const std::string path = bvxtest::asset("gltf/CesiumMan/CesiumMan.glb");
    BVX_REQUIRE_ASSET(path);
    Crowd crowd;
    auto m = loadAnimatedGltf(path);
    ASSERT_TRUE(m.isOk());
    crowd.model = std::move(*m);
    auto gpu = DynamicScene::create(bvxtest::vulkanDesc());
    auto cpu = DynamicScene::create({});
    ASSERT_TRUE(gpu.isOk()) << gpu.status().message();
    crowd.populate(**gpu);
    crowd.populate(**cpu);
    const GridSpec spec = GridSpec::autoSized();
    Frames frames((*gpu)->builder(), 2);
    int complete = 0;
    for (int k = 0; k < 8; ++k) {
        const std::uint32_t slot = std::uint32_t(k) % 2;
        VkCommandBuffer cmd = frames.begin(slot);
        crowd.animate(**gpu, 0.3f * float(k));
        auto rec = (*gpu)->record(cmd, spec);
        ASSERT_TRUE(rec.isOk()) << rec.status().message();
        frames.submit(slot);
        frames.wait(slot);
        crowd.animate(**cpu, 0.3f * float(k));
        ASSERT_TRUE((*cpu)->build(spec).isOk());
        const Brickmap& g = (*gpu)->builder().result();  // harvests this frame's statistics
        const Brickmap& c = (*cpu)->builder().result();
        ASSERT_EQ((*gpu)->builder().stats().frameIndex, std::uint64_t(k));
        if ((*gpu)->builder().stats().complete) {
            ++complete;
            EXPECT_EQ(firstDifference(c, g), "") << "frame " << k;
            EXPECT_EQ(std::memcmp(&c.grid, &g.grid, sizeof g.grid), 0) << "frame " << k;
        } else {
            EXPECT_LT(k, 5) << "frame " << k << ": " << (*gpu)->builder().stats().capacityNote;
        }
        const AutoGridStats& ga = (*gpu)->builder().stats().autoGrid;
        const AutoGridStats& ca = (*cpu)->builder().stats().autoGrid;
        EXPECT_TRUE(ga.used);
        EXPECT_TRUE(sameAuto(ga, ca)) << "frame " << k << ": " << autoText(ga) << " vs " << autoText(ca);
    }
    EXPECT_GE(complete, 3);
    // build() on the same scene.
    crowd.animate(**gpu, 2.0f);
    crowd.animate(**cpu, 2.0f);
    ASSERT_TRUE((*gpu)->build(spec).isOk());
    ASSERT_TRUE((*cpu)->build(spec).isOk());
    EXPECT_EQ(firstDifference((*cpu)->builder().result(), (*gpu)->builder().result()), "");
    EXPECT_TRUE(sameAuto((*gpu)->builder().stats().autoGrid, (*cpu)->builder().stats().autoGrid));
}

// Random triangles in a box, some large.
Soup box(unsigned seed, int n, float size) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, size), d(-0.3f, 0.3f);
    Soup s;
    for (int i = 0; i < n; ++i) {
        glm::vec3 a(u(rng), u(rng), u(rng));
        s.pos.push_back(a);
        s.pos.push_back(a + glm::vec3(d(rng), d(rng), d(rng)));
        s.pos.push_back(a + glm::vec3(d(rng), d(rng), d(rng)) * (i % 50 == 0 ? 10.0f : 1.0f));
    }
    return s;
}

// Each capacity overflowed on purpose in a recorded frame: the frame is marked incomplete, no pass
// writes past a buffer's capacity (guard bands intact), and the frames after the growth are
// complete and equal to the CPU.
TEST_F(VulkanRecord, OverflowMarksFrameIncompleteThenGrows) {
    const Soup s = box(7, 3000, 10.0f), dense = box(13, 12000, 10.0f);
    auto cpu = bvxtest::makeBuilder({});
    struct Case {
        const char* what;
        std::uint32_t entries, bricks, subs;
        GridSpec spec;
        const char* note;
    };
    const Case cases[] = {
        {"cell entries", 64, 100000, 1000000, GridSpec::fit(128), "cell entries"},
        {"bricks", 1000000, 8, 1000000, GridSpec::fit(128), "bricks"},
        {"sub-cell entries", 1000000, 100000, 64, GridSpec::fit(128), "sub-cell entries"},
        {"grid cells", 1000000, 100000, 1000000, GridSpec::anchoredAt(0.25f), "grid cells"},  // 44^3 cells > the first guess
        // a thin slab of a denser box: more triangles to clip than the first guess
        {"clipped triangles", 1000000, 100000, 1000000, GridSpec::fixed(GridDesc{{0.0f, 0.0f, 2.5f}, 0.25f, {40, 40, 2}, 0}), "clipped triangles"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.what);
        const bool clip = std::string(c.what) == "clipped triangles";
        const MeshView v = clip ? dense.view() : s.view();
        BuilderDesc d = bvxtest::vulkanDesc();
        d.initialCellEntries = c.entries;
        d.initialBricks = c.bricks;
        d.initialSubCellEntries = c.subs;
        auto vk = bvxtest::makeBuilder(d);
        ASSERT_NE(vk, nullptr);
        ASSERT_TRUE(cpu->build({&v, 1}, c.spec).isOk());
        if (clip) {  // more than the first guess of the clip capacity, max(256, 12000 / 64)
            ASSERT_GT(cpu->stats().clippedTriangles, 256u);
        }
        Frames frames(*vk, 2);
        bool sawIncomplete = false;
        for (int k = 0; k < 6; ++k) {
            const std::uint32_t slot = std::uint32_t(k) % 2;
            VkCommandBuffer cmd = frames.begin(slot);
            auto rec = recordBuild(*vk, cmd, std::span<const MeshView>(&v, 1), c.spec);
            ASSERT_TRUE(rec.isOk()) << rec.status().message();
            frames.submit(slot);
            const BuildStats& st = vk->stats();
            if (k == 2) {  // frame 0's statistics
                EXPECT_EQ(st.frameIndex, 0u);
                EXPECT_FALSE(st.complete);
                EXPECT_NE(st.capacityNote.find(c.note), std::string::npos) << st.capacityNote;
                sawIncomplete = !st.complete;
            }
        }
        frames.wait(0);
        frames.wait(1);
        EXPECT_TRUE(sawIncomplete);
        auto guards = vk::guardViolations(*vk);
        ASSERT_TRUE(guards.isOk()) << guards.status().message();
        EXPECT_EQ(*guards, "") << "written past capacity";
        EXPECT_EQ(firstDifference(cpu->result(), vk->result()), "");  // frame 5, after growth
        EXPECT_TRUE(vk->stats().complete) << vk->stats().capacityNote;
    }
}

// 20,000 triangles in one coarse cell: the sorted lists equal the CPU's.
TEST_F(VulkanRecord, DenseCellEqualsCpu) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(1.05f, 1.95f), d(-0.04f, 0.04f);
    Soup s;
    for (int i = 0; i < 20000; ++i) {
        glm::vec3 a(u(rng), u(rng), u(rng));
        s.pos.insert(s.pos.end(), {a, a + glm::vec3(d(rng), d(rng), d(rng)), a + glm::vec3(d(rng), d(rng), d(rng))});
    }
    const MeshView v = s.view();
    const GridDesc g{{0, 0, 0}, 1.0f, {3, 3, 3}, 0};
    auto vk = bvxtest::makeBuilder(bvxtest::vulkanDesc());
    auto cpu = bvxtest::makeBuilder({});
    ASSERT_NE(vk, nullptr);
    ASSERT_TRUE(cpu->build({&v, 1}, GridSpec::fixed(g)).isOk());
    ASSERT_TRUE(vk->build({&v, 1}, GridSpec::fixed(g)).isOk()) << vk->stats().capacityNote;
    EXPECT_EQ(firstDifference(cpu->result(), vk->result()), "");
    const Brickmap& r = cpu->result();
    const std::uint32_t center = r.findBrick(1, 1, 1);
    ASSERT_NE(center, bvx::kEmpty);
    EXPECT_GE(r.cellList(center).last - r.cellList(center).first, 20000u);  // cell (1,1,1) holds all
}

// World-anchored grid: a static mesh keeps exactly the same voxels (as world lattice positions)
// in every frame while another mesh moves and stretches the bounds; both backends, equal.
TEST_F(VulkanRecord, AnchoredGridKeepsStaticVoxels) {
    const Scene scene = builtinScene();
    const Mesh& stat = scene.meshes.at(0);
    auto vk = bvxtest::makeBuilder(bvxtest::vulkanDesc());
    auto cpu = bvxtest::makeBuilder({});
    ASSERT_NE(vk, nullptr);
    const float H = 0.37f;  // not a power of two: the snap itself must be anchored
    const GridSpec spec = GridSpec::anchoredAt(H, glm::vec3(0.1f, -0.2f, 0.3f));
    std::set<std::tuple<long, long, long>> first;
    glm::vec3 firstOrigin(0.0f);
    bool originMoved = false;  // else the test would not show anything
    for (int f = 0; f < 6; ++f) {
        Soup mover = box(11, 50, 1.0f);
        for (auto& p : mover.pos) p += glm::vec3(-3.0f - 1.7f * f, 0.5f * f, 2.0f + 1.3f * f);
        MeshView views[2];
        views[0].positions = stat.positions.data();
        views[0].vertexCount = stat.positions.size();
        views[0].indices = stat.indices.data();
        views[0].indexType = IndexType::U32;
        views[0].triangleCount = stat.indices.size() / 3;
        views[1] = mover.view();
        views[1].meshId = 1;
        Status cs = cpu->build(views, spec), vs = vk->build(views, spec);
        ASSERT_TRUE(cs.isOk()) << cs.message();
        ASSERT_TRUE(vs.isOk()) << vs.message();
        const Brickmap& m = cpu->result();
        EXPECT_EQ(firstDifference(m, vk->result()), "") << "frame " << f;
        // Sub-cells listing a static triangle, as lattice positions from the anchor.
        std::set<std::tuple<long, long, long>> voxels;
        long k[3];
        for (int i = 0; i < 3; ++i) k[i] = std::lround((m.grid.origin[i] - spec.anchor[i]) / H);
        for (std::uint32_t b = 0; b < m.brickCount(); ++b) {
            const std::uint64_t c = m.brickCell[b];
            const long cx = c % m.grid.dims.x, cy = (c / m.grid.dims.x) % m.grid.dims.y, cz = c / (m.grid.dims.x * m.grid.dims.y);
            for (std::uint32_t s = 0; s < 64; ++s) {
                if (!(m.brickMask[b] >> s & 1)) continue;
                const std::uint32_t i = m.brickSubBegin[b] + std::uint32_t(std::popcount(m.brickMask[b] & ((std::uint64_t(1) << s) - 1)));
                bool staticTri = false;
                for (std::uint32_t e = m.subTriBegin[i]; e < m.subTriBegin[i + 1]; ++e)
                    staticTri = staticTri || m.triangles[m.brickTris[e]].meshId == 0;
                if (staticTri)
                    voxels.insert({(k[0] + cx) * 4 + (s & 3), (k[1] + cy) * 4 + ((s >> 2) & 3), (k[2] + cz) * 4 + (s >> 4)});
            }
        }
        ASSERT_FALSE(voxels.empty());
        if (f == 0) first = voxels;
        else EXPECT_TRUE(voxels == first) << "frame " << f << ": " << voxels.size() << " static voxels vs " << first.size();
        if (f == 0) firstOrigin = m.grid.origin;
        originMoved = originMoved || m.grid.origin != firstOrigin;
    }
    EXPECT_TRUE(originMoved) << "the mover never moved the grid's origin";
}

}  // namespace
