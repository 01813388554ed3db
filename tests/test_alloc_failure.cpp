// Allocation failure injected at every point of a build (Embree's verify suite does the same):
// host allocations (this binary replaces the global operator new) on both backends, and Vulkan
// allocations (vkCreateBuffer, vkAllocateMemory, vkMapMemory, interposed here) on Vulkan. Each
// failing build returns one clear error (OutOfMemory; on Vulkan with the injected VkResult), the
// previous result stays intact, the next build succeeds and is right, and once the builder is
// gone nothing is left allocated (host blocks, Vulkan buffers and memory).
#include <gtest/gtest.h>

#include <dlfcn.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <new>
#include <vector>

#include <vulkan/vulkan.h>

#include "brickmap_compare.h"
#include "brickvox/builder.h"
#include "brickvox/io.h"
#include "sanitized.h"
#include "vk_test.h"

// The injection points are the allocations made by this executable's code (the library is
// linked in statically): the return address lies in its text. Allocations of the Vulkan loader,
// driver and validation layer (shared objects) are neither counted nor failed.
extern "C" char __executable_start, etext;

namespace {

std::atomic<long long> gLive{0};       // counted blocks allocated and not freed
std::atomic<long long> gCountdown{0};  // > 0: armed; the allocation that brings it to 0 fails
std::atomic<long long> gSeen{0};       // counted allocations since arming

constexpr std::size_t kHeader = 16;  // keeps the block max_align_t-aligned; holds the counted flag

void* allocate(std::size_t n, bool nothrow, const void* caller) {
    const bool ours = caller >= static_cast<const void*>(&__executable_start) && caller < static_cast<const void*>(&etext);
    if (ours) {
        ++gSeen;
        if (gCountdown.load() > 0 && --gCountdown == 0) {
            if (nothrow) return nullptr;
            throw std::bad_alloc();
        }
    }
    auto* p = static_cast<unsigned char*>(std::malloc(n + kHeader));
    if (!p) {
        if (nothrow) return nullptr;
        throw std::bad_alloc();
    }
    p[0] = ours ? 1 : 0;
    if (ours) ++gLive;
    return p + kHeader;
}
void release(void* q) {
    if (!q) return;
    auto* p = static_cast<unsigned char*>(q) - kHeader;
    if (p[0]) --gLive;
    std::free(p);
}

}  // namespace

void* operator new(std::size_t n) { return allocate(n, false, __builtin_return_address(0)); }
void* operator new[](std::size_t n) { return allocate(n, false, __builtin_return_address(0)); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return allocate(n, true, __builtin_return_address(0)); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return allocate(n, true, __builtin_return_address(0)); }
void operator delete(void* p) noexcept { release(p); }
void operator delete[](void* p) noexcept { release(p); }
void operator delete(void* p, std::size_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t) noexcept { release(p); }

// Vulkan: the library calls the loader's exported entry points; these definitions interpose them.
namespace {
std::atomic<long long> gVkBuffers{0}, gVkMemory{0};
std::atomic<long long> gVkCountdown{0}, gVkSeen{0};
std::atomic<int> gVkInjected{0};  // the VkResult last injected

template <typename Fn>
Fn next(const char* name) {
    static_assert(sizeof(Fn) == sizeof(void*));
    void* p = dlsym(RTLD_NEXT, name);
    if (!p) std::abort();
    Fn f;
    std::memcpy(&f, &p, sizeof p);
    return f;
}
bool injectVk(VkResult r) {
    ++gVkSeen;
    if (gVkCountdown.load() > 0 && --gVkCountdown == 0) {
        gVkInjected = r;
        return true;
    }
    return false;
}
}  // namespace

extern "C" {
VKAPI_ATTR VkResult VKAPI_CALL vkCreateBuffer(VkDevice d, const VkBufferCreateInfo* ci, const VkAllocationCallbacks* a, VkBuffer* b) {
    static const auto real = next<PFN_vkCreateBuffer>("vkCreateBuffer");
    if (injectVk(VK_ERROR_OUT_OF_DEVICE_MEMORY)) return VK_ERROR_OUT_OF_DEVICE_MEMORY;
    const VkResult r = real(d, ci, a, b);
    if (r == VK_SUCCESS) ++gVkBuffers;
    return r;
}
VKAPI_ATTR void VKAPI_CALL vkDestroyBuffer(VkDevice d, VkBuffer b, const VkAllocationCallbacks* a) {
    static const auto real = next<PFN_vkDestroyBuffer>("vkDestroyBuffer");
    if (b != VK_NULL_HANDLE) --gVkBuffers;
    real(d, b, a);
}
VKAPI_ATTR VkResult VKAPI_CALL vkAllocateMemory(VkDevice d, const VkMemoryAllocateInfo* ai, const VkAllocationCallbacks* a, VkDeviceMemory* m) {
    static const auto real = next<PFN_vkAllocateMemory>("vkAllocateMemory");
    if (injectVk(VK_ERROR_OUT_OF_DEVICE_MEMORY)) return VK_ERROR_OUT_OF_DEVICE_MEMORY;
    const VkResult r = real(d, ai, a, m);
    if (r == VK_SUCCESS) ++gVkMemory;
    return r;
}
VKAPI_ATTR void VKAPI_CALL vkFreeMemory(VkDevice d, VkDeviceMemory m, const VkAllocationCallbacks* a) {
    static const auto real = next<PFN_vkFreeMemory>("vkFreeMemory");
    if (m != VK_NULL_HANDLE) --gVkMemory;
    real(d, m, a);
}
VKAPI_ATTR VkResult VKAPI_CALL vkMapMemory(VkDevice d, VkDeviceMemory m, VkDeviceSize o, VkDeviceSize s, VkMemoryMapFlags f, void** p) {
    static const auto real = next<PFN_vkMapMemory>("vkMapMemory");
    if (injectVk(VK_ERROR_MEMORY_MAP_FAILED)) return VK_ERROR_MEMORY_MAP_FAILED;
    return real(d, m, o, s, f, p);
}
}

using namespace bvx;

namespace {

// Arms host failure at the k-th allocation from now (0: disarmed).
void armHost(long long k) {
    gSeen = 0;
    gCountdown = k;
}
void armVk(long long k) {
    gVkSeen = 0;
    gVkCountdown = k;
}

// Two frames: the good previous one (the built-in scene's last mesh), and the whole scene, which
// must allocate to be built.
struct Frames {
    Scene small, large = builtinScene();
    Frames() { small.meshes = {large.meshes.back()}; }
};

// Break points 1..n (a Vulkan builder takes ~1 s to create on lavapipe: fewer there; fewer again under a
// sanitizer, tests/sanitized.h): all of them up to `most`, else `most` spread evenly.
std::vector<long long> breakPoints(long long n, long long most) {
    std::vector<long long> k;
    const long long count = std::min<long long>(n, most);
    for (long long i = 0; i < count; ++i) k.push_back(1 + i * n / count);
    return k;
}

// Runs the sweep on builders made by `make`, injecting with `arm`, counting with `seen`;
// vkFailures: a failing build must carry the injected VkResult.
template <typename Make, typename Arm>
void sweep(Make make, Arm arm, const std::atomic<long long>& seen, const char* what, bool vkFailures, long long most) {
    const Frames f;
    const auto small = f.small.views(), large = f.large.views();
    const GridSpec spec = GridSpec::fit(64);
    // The reference, and how many injectable calls the large frame makes after the small one.
    Brickmap reference;
    long long n = 0;
    {
        auto b = make();
        ASSERT_TRUE(b);
        ASSERT_TRUE(b->build(small, spec).isOk());
        arm(0);
        ASSERT_TRUE(b->build(large, spec).isOk());
        n = seen.load();
        reference = b->result();
    }
    ASSERT_GT(n, 0) << what << ": the large frame made no allocation to break";
    int failed = 0;
    for (long long k : breakPoints(n, most)) {
        const long long liveHost = gLive.load(), liveBuffers = gVkBuffers.load(), liveMemory = gVkMemory.load();
        {
            auto b = make();
            ASSERT_TRUE(b);
            ASSERT_TRUE(b->build(small, spec).isOk());
            const Brickmap before = b->result();
            arm(k);
            const Status s = b->build(large, spec);
            arm(0);
            if (std::getenv("BVX_ALLOC_VERBOSE")) std::printf("%s break %lld: %s\n", what, k, s ? "ok" : s.message().c_str());
            if (!s) {
                ++failed;
                // Out of memory, or (a failed map) a device error.
                const bool oom = !vkFailures || gVkInjected.load() == VK_ERROR_OUT_OF_DEVICE_MEMORY;
                EXPECT_EQ(s.code(), oom ? ErrorCode::OutOfMemory : ErrorCode::DeviceError) << what << " break " << k << ": " << s.message();
                EXPECT_FALSE(s.message().empty());
                if (vkFailures) {
                    EXPECT_EQ(s.vkResult(), gVkInjected.load()) << what << " break " << k << ": " << s.message();
                }
                EXPECT_EQ(bvxtest::firstDifference(before, b->result()), "") << what << " break " << k << ": previous result changed";
            }
            const Status again = b->build(large, spec);
            ASSERT_TRUE(again.isOk()) << what << " break " << k << ": the next build failed: " << again.message();
            EXPECT_EQ(bvxtest::firstDifference(reference, b->result()), "") << what << " break " << k;
        }
        EXPECT_EQ(gLive.load(), liveHost) << what << " break " << k << ": host blocks leaked";
        EXPECT_EQ(gVkBuffers.load(), liveBuffers) << what << " break " << k << ": Vulkan buffers leaked";
        EXPECT_EQ(gVkMemory.load(), liveMemory) << what << " break " << k << ": Vulkan memory leaked";
        if (::testing::Test::HasFailure()) return;
    }
    // Each injected failure reached a build (the count is deterministic enough that most do).
    EXPECT_GT(failed, int(breakPoints(n, most).size()) / 2) << what;
    std::printf("%s: %lld injectable calls in the frame, %zu break points, %d builds failed cleanly\n", what, n, breakPoints(n, most).size(), failed);
}

TEST(AllocFailure, CpuHostAllocations) {
    BuilderDesc d;
    d.threads = 2;
    sweep([&] { auto b = Builder::create(d); return b ? std::move(b.value()) : nullptr; }, armHost, gSeen, "CPU, host", false, bvxtest::sweepCount(200, 60));
}

TEST(AllocFailure, VulkanHostAllocations) {
    if (!bvxtest::makeBuilder(bvxtest::vulkanDesc())) GTEST_SKIP() << "no Vulkan device";
    sweep([] { return bvxtest::makeBuilder(bvxtest::vulkanDesc()); }, armHost, gSeen, "Vulkan, host", false, bvxtest::sweepCount(30, 10));
    EXPECT_EQ(bvxtest::validationMessages().load(), 0) << "validation messages";
}

TEST(AllocFailure, VulkanDeviceAllocations) {
    if (!bvxtest::makeBuilder(bvxtest::vulkanDesc())) GTEST_SKIP() << "no Vulkan device";
    sweep([] { return bvxtest::makeBuilder(bvxtest::vulkanDesc()); }, armVk, gVkSeen, "Vulkan, device", true, bvxtest::sweepCount(40, 12));
    EXPECT_EQ(bvxtest::validationMessages().load(), 0) << "validation messages";
}

// Creating a builder under host allocation failure: an error Status, never an exception.
TEST(AllocFailure, CreateReturnsAnError) {
    for (long long k = 1; k <= 40; ++k) {
        const long long live = gLive.load();
        {
            armHost(k);
            auto b = Builder::create({});
            armHost(0);
            if (!b) {
                EXPECT_EQ(b.status().code(), ErrorCode::OutOfMemory) << "break " << k << ": " << b.status().message();
            }
        }
        EXPECT_EQ(gLive.load(), live) << "break " << k;
    }
}

}  // namespace
