// Soak: 10,000 frames of an animated scene (the built-in skinned character and the waving flag)
// through DynamicScene on the CPU, in scenes of 1 to 4 characters made anew every 500 frames,
// with the grid changing every frame (fitted, automatic, anchored); 600 frames on Vulkan with a CPU
// twin. Host memory (resident set) and, on Vulkan, live device memory (vkAllocateMemory minus
// vkFreeMemory, interposed here) stay flat after the first scenes, within a stated margin; sampled
// frames still validate (tracer = brute force on random rays; Vulkan = CPU buffer for buffer), and
// every scene's device memory is freed with it.
// And 10,000 create / build / destroy cycles of a Builder: flat heap (bytes in use).
#include <gtest/gtest.h>

#include <dlfcn.h>
#include <malloc.h>
#include <unistd.h>
#if defined(__SANITIZE_ADDRESS__)
extern "C" std::size_t __sanitizer_get_current_allocated_bytes();  // the ASan runtime (no header with g++ 12)
#endif

#include <atomic>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <unordered_map>

#include <glm/gtc/matrix_transform.hpp>
#include <vulkan/vulkan.h>

#include "brickmap_compare.h"
#include "brickvox/builtin_animated.h"
#include "brickvox/dynamic_scene.h"
#include "brickvox/trace.h"
#include "soup.h"
#include "trace_rays.h"
#include "sanitized.h"
#include "vk_test.h"

namespace {
std::mutex gDeviceMutex;
std::unordered_map<VkDeviceMemory, VkDeviceSize> gDeviceLive;  // allocation -> bytes
long long gDeviceBytes = 0, gDevicePeak = 0;                    // live now, highest since reset

long long deviceBytes() {
    std::lock_guard<std::mutex> lock(gDeviceMutex);
    return gDeviceBytes;
}
long long resetDevicePeak() {
    std::lock_guard<std::mutex> lock(gDeviceMutex);
    return gDevicePeak = gDeviceBytes;
}
long long devicePeak() {
    std::lock_guard<std::mutex> lock(gDeviceMutex);
    return gDevicePeak;
}
}  // namespace

// Live device memory, counted at the loader's entry points the library calls.
extern "C" {
VKAPI_ATTR VkResult VKAPI_CALL vkAllocateMemory(VkDevice d, const VkMemoryAllocateInfo* ai, const VkAllocationCallbacks* a, VkDeviceMemory* m) {
    static const auto real = reinterpret_cast<PFN_vkAllocateMemory>(dlsym(RTLD_NEXT, "vkAllocateMemory"));
    const VkResult r = real(d, ai, a, m);
    if (r == VK_SUCCESS) {
        std::lock_guard<std::mutex> lock(gDeviceMutex);
        gDeviceLive[*m] = ai->allocationSize;
        gDeviceBytes += (long long)ai->allocationSize;
        gDevicePeak = std::max(gDevicePeak, gDeviceBytes);
    }
    return r;
}
VKAPI_ATTR void VKAPI_CALL vkFreeMemory(VkDevice d, VkDeviceMemory m, const VkAllocationCallbacks* a) {
    static const auto real = reinterpret_cast<PFN_vkFreeMemory>(dlsym(RTLD_NEXT, "vkFreeMemory"));
    {
        std::lock_guard<std::mutex> lock(gDeviceMutex);
        auto it = gDeviceLive.find(m);
        if (it != gDeviceLive.end()) gDeviceBytes -= (long long)it->second, gDeviceLive.erase(it);
    }
    real(d, m, a);
}
}

using namespace bvx;

namespace {

// Heap bytes in use: the sanitizer allocator's count under ASan (whose quarantine of freed blocks
// makes the resident set grow by design), else glibc's (mallinfo2: in-use chunks plus mmapped ones).
long long heapBytes() {
#if defined(__SANITIZE_ADDRESS__)
    return (long long)__sanitizer_get_current_allocated_bytes();
#else
    const struct mallinfo2 m = mallinfo2();
    return (long long)(m.uordblks + m.hblkhd);
#endif
}

// Resident set size in bytes (/proc/self/statm).
long long residentBytes() {
    std::ifstream f("/proc/self/statm");
    long long size = 0, resident = 0;
    f >> size >> resident;
    return resident * (long long)sysconf(_SC_PAGESIZE);
}

struct Content {
    AnimatedModel character = builtinCharacter();
    SubdivCage flag = builtinFlagCage();
};

const Content& content() {
    static const Content c;
    return c;
}

// One scene: `characters` skinned characters in a row and the flag, animated frame by frame.
class Animated {
public:
    Animated(DynamicScene& s, int characters) : mScene(s) {
        const Content& c = content();
        const AnimatedPrimitive& p = c.character.primitives[0];
        evaluatePose(c.character, 0, 0.0, TimeMode::Loop, mPose);
        jointMatrices(c.character, p, mPose, mMats);
        auto m = s.addSkinnedMesh(p.positions, p.joints, p.weights, std::uint32_t(mMats.size()), p.indices, "character");
        EXPECT_TRUE(m.isOk()) << m.status().message();
        for (int i = 0; i < characters && m; ++i) {
            auto h = s.addInstance(*m, glm::translate(glm::mat4(1.0f), glm::vec3(1.1f * float(i), 0.0f, 0.0f)));
            EXPECT_TRUE(h.isOk());
            if (h) mInstances.push_back(*h);
        }
        auto surf = SubdivSurface::create(c.flag, 2);
        EXPECT_TRUE(surf.isOk());
        mSurface = std::make_unique<SubdivSurface>(std::move(*surf));
        auto f = s.addSubdivMesh(*mSurface, c.flag.points, "flag");
        EXPECT_TRUE(f.isOk()) << f.status().message();
        mFlag = f ? *f : 0;
        if (f) {
            EXPECT_TRUE(s.addInstance(mFlag, glm::translate(glm::mat4(1.0f), glm::vec3(-1.5f, 0.0f, 0.0f))).isOk());
        }
    }
    // The pose and cage at time t.
    void animate(double t) {
        const Content& c = content();
        for (std::size_t i = 0; i < mInstances.size(); ++i) {
            evaluatePose(c.character, int(i % c.character.animations.size()), t + 0.3 * double(i), TimeMode::Loop, mPose);
            jointMatrices(c.character, c.character.primitives[0], mPose, mMats);
            EXPECT_TRUE(mScene.setJointMatrices(mInstances[i], mMats).isOk());
        }
        builtinFlagPoints(c.flag, t, mCage);
        EXPECT_TRUE(mScene.setCagePoints(mFlag, mCage).isOk());
    }

private:
    DynamicScene& mScene;
    std::vector<InstanceHandle> mInstances;
    std::unique_ptr<SubdivSurface> mSurface;
    MeshHandle mFlag = 0;
    Pose mPose;
    std::vector<glm::mat4> mMats;
    std::vector<glm::vec3> mCage;
};

// The grid of frame f: it changes every frame.
GridSpec gridOf(int f) {
    switch (f % 4) {
        case 0: return GridSpec::fit(32);
        case 1: return GridSpec::fit(40 + 4 * (f % 9));
        case 2: return GridSpec::autoSized(16ull << 20);
        default: return GridSpec::anchoredAt(0.125f);
    }
}

// The brickmap agrees with its own triangles: the tracer equals brute force on random rays.
void expectValid(const Brickmap& map, int frame) {
    Bounds b;
    for (const TriRecord& t : map.triangles) b.extend(t.v0), b.extend(t.v1), b.extend(t.v2);
    const std::vector<Ray> rays = bvxtest::testRays(map.grid, b, 2000, unsigned(frame));
    std::vector<Hit> hit(rays.size()), bf(rays.size());
    ASSERT_TRUE(traceRays(map, rays, hit, {}).isOk());
    ASSERT_TRUE(traceRaysBruteForce(map, rays, bf, {}).isOk());
    const auto c = bvxtest::compareHits(map.grid, rays, hit, bf, false);
    EXPECT_EQ(c.mismatches, 0u) << "frame " << frame << ": " << c.first;
    EXPECT_GT(c.hits, 50u) << "frame " << frame;
}

TEST(Soak, TenThousandCpuFrames) {
    // Sanitized builds: 1,200 frames (six scenes of 200: the four that reach every instance count,
    // then two that may not grow); the 10,000 run in the normal build.
    constexpr int kPerScene = bvxtest::sweepCount(500, 200), kFrames = bvxtest::sweepCount(10000, 6 * kPerScene);
    long long rssAfterFirst = 0, rssMax = 0;
    for (int start = 0; start < kFrames; start += kPerScene) {
        BuilderDesc desc;
        desc.threads = 1;  // ctest runs two suites at once; frames this small gain nothing from a second thread
        auto scene = DynamicScene::create(desc);
        ASSERT_TRUE(scene.isOk());
        Animated anim(**scene, 1 + (start / kPerScene) % 4);
        for (int f = start; f < start + kPerScene; ++f) {
            anim.animate(f / 60.0);
            const Status s = (*scene)->build(gridOf(f));
            ASSERT_TRUE(s.isOk()) << "frame " << f << ": " << s.message();
            ASSERT_TRUE((*scene)->builder().stats().complete) << "frame " << f;
            if (f % 1000 == 999) expectValid((*scene)->builder().result(), f);
        }
        const long long rss = residentBytes();
        // The first four scenes reach every instance count (1..4); after them nothing may grow.
        if (start / kPerScene == 3) rssAfterFirst = rss;
        if (start / kPerScene > 3) rssMax = std::max(rssMax, rss);
    }
    std::printf("resident set: %.1f MB after the first four scenes, at most %.1f MB after the rest\n", rssAfterFirst / 1048576.0,
                rssMax / 1048576.0);
    // Margin: 16 MB or 15% (allocator fragmentation), far below a leak of one frame per frame.
    EXPECT_LE(rssMax, rssAfterFirst + std::max(16ll << 20, rssAfterFirst * 15 / 100));
}

TEST(Soak, VulkanFramesEqualCpuDeviceMemoryFlat) {
    auto probe = bvxtest::makeBuilder(bvxtest::vulkanDesc());
    if (!probe) GTEST_SKIP() << "no Vulkan device";
    probe.reset();
    // Not sampled under ASan: 150 frames fill its quarantine within the first scene, the baseline
    // (fewer left the resident set growing after it, by design, in a sanitized run).
    // glibc raises its mmap threshold each time a large block is freed, after which large buffers
    // come from the heap and fragment it: the resident set then grew 26-34 MB over the four
    // scenes (bound 32 MB; the test failed about one run in two), and 2-4 MB with the threshold
    // fixed at 128 KB (which turns that adjustment off). The bound is for what the library keeps.
#ifdef __GLIBC__
    mallopt(M_MMAP_THRESHOLD, 128 << 10);
#endif
    constexpr int kFrames = 600, kPerScene = 150;
    long long peakFirst = -1, peakMax = 0, rssAfterFirst = 0, rssMax = 0;
    const long long deviceBaseline = deviceBytes();
    for (int start = 0; start < kFrames; start += kPerScene) {
        resetDevicePeak();
        {
            auto gpu = DynamicScene::create(bvxtest::vulkanDesc());
            auto cpu = DynamicScene::create({});
            ASSERT_TRUE(gpu.isOk()) << gpu.status().message();
            ASSERT_TRUE(cpu.isOk());
            // Instance counts 4, 1, 3, 2: the largest first, so later scenes need no more memory.
            const int characters = 1 + (3 * (start / kPerScene + 1)) % 4;
            Animated ga(**gpu, characters), ca(**cpu, characters);
            for (int f = start; f < start + kPerScene; ++f) {
                ga.animate(f / 60.0);
                const GridSpec spec = gridOf(f);
                const Status s = (*gpu)->build(spec);
                ASSERT_TRUE(s.isOk()) << "frame " << f << ": " << s.message();
                if (f % 50 == 49) {  // sampled: the CPU twin builds the same frame
                    ca.animate(f / 60.0);
                    ASSERT_TRUE((*cpu)->build(spec).isOk());
                    EXPECT_EQ(bvxtest::firstDifference((*cpu)->builder().result(), (*gpu)->builder().result()), "") << "frame " << f;
                }
            }
            const long long peak = devicePeak() - deviceBaseline;  // the scene's highest live device memory
            if (peakFirst < 0) peakFirst = peak;
            peakMax = std::max(peakMax, peak);
        }
        EXPECT_EQ(deviceBytes(), deviceBaseline) << "device memory left allocated after the scene of frame " << start;
        const long long rss = residentBytes();
        if (start == 0) rssAfterFirst = rss;
        rssMax = std::max(rssMax, rss);
    }
    std::printf("live device memory: peak %.1f MB in the first scene, at most %.1f MB in any; resident set %.1f -> %.1f MB\n",
                peakFirst / 1048576.0, peakMax / 1048576.0, rssAfterFirst / 1048576.0, rssMax / 1048576.0);
    // The first scene is the largest: no later one needs more device memory.
    EXPECT_LE(peakMax, peakFirst);
    EXPECT_LE(rssMax, rssAfterFirst + std::max(32ll << 20, rssAfterFirst * 15 / 100));
    EXPECT_EQ(bvxtest::validationMessages().load(), 0);
}

TEST(Soak, TenThousandBuilderCycles) {
    bvxtest::Soup soup;
    for (int i = 0; i < 200; ++i) {
        const float x = float(i % 20) * 0.1f, z = float(i / 20) * 0.1f;
        soup.pos.insert(soup.pos.end(), {{x, 0.0f, z}, {x + 0.1f, 0.05f, z}, {x, 0.1f, z + 0.1f}});
    }
    const MeshView v = soup.view();
    long long heapAt1000 = 0, rssAt1000 = 0;
    for (int i = 0; i < 10000; ++i) {
        auto b = Builder::create({});
        ASSERT_TRUE(b.isOk());
        ASSERT_TRUE((*b)->build({&v, 1}, GridSpec::fit(16 + 4 * (i % 8))).isOk()) << "cycle " << i;
        if (i == 999) heapAt1000 = heapBytes(), rssAt1000 = residentBytes();
    }
    const long long heap = heapBytes(), rss = residentBytes();
    std::printf("heap in use after 1,000 cycles %.2f MB, after 10,000 %.2f MB (resident set %.1f -> %.1f MB)\n", heapAt1000 / 1048576.0,
                heap / 1048576.0, rssAt1000 / 1048576.0, rss / 1048576.0);
    // A cycle that leaked even 100 bytes would add ~0.9 MB over the 9,000 cycles.
    EXPECT_LE(heap, heapAt1000 + (256ll << 10));
}

}  // namespace
