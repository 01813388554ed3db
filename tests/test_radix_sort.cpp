// GPU radix sort (lib/src/vulkan/radix_sort.*): stable sort of (key, value) pairs whose count is written on the
// GPU, compared exactly with std::stable_sort by key; validation layer on, no message allowed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <numeric>
#include <ostream>
#include <random>
#include <vector>

#include "vk_test.h"
#include "vulkan/context.h"
#include "vulkan/radix_sort.h"

using namespace bvx;
using namespace bvx::vk;

namespace bvx::vk {
void PrintTo(RadixScatter k, std::ostream* os) { *os << (k == RadixScatter::Reordered ? "Reordered" : "Direct"); }
}  // namespace bvx::vk

namespace {

constexpr std::uint32_t kTile = RadixSorter::kTileSize;
constexpr std::uint32_t kSentinel = 0xA5A5A5A5u;
constexpr VkDeviceSize kCountOffset = 5 * 4;  // not a multiple of minStorageBufferOffsetAlignment

struct Pairs {
    std::vector<std::uint32_t> keys, values;
};

// Random keys < 2^bits; values random too (unless `indexValues`), so only a stable sort matches.
Pairs randomPairs(std::size_t n, std::uint32_t bits, std::uint32_t seed, bool indexValues = false) {
    std::mt19937 rng(seed);
    Pairs p;
    p.keys.resize(n);
    p.values.resize(n);
    const std::uint32_t mask = bits >= 32 ? 0xFFFFFFFFu : (1u << bits) - 1u;
    for (std::size_t i = 0; i < n; ++i) {
        p.keys[i] = rng() & mask;
        p.values[i] = indexValues ? std::uint32_t(i) : rng();
    }
    return p;
}

Pairs stableReference(const Pairs& in, std::size_t n) {
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return in.keys[a] < in.keys[b]; });
    Pairs r;
    for (std::size_t i : order) {
        r.keys.push_back(in.keys[i]);
        r.values.push_back(in.values[i]);
    }
    return r;
}

// One shared device (validation on) and pipelines for the whole suite; every test runs with both scatter
// variants (the parameter).
class RadixSort : public ::testing::TestWithParam<RadixScatter> {
protected:
    static void SetUpTestSuite() {
        auto c = Context::create(bvxtest::vulkanDesc().vulkan);
        ASSERT_TRUE(c.isOk()) << c.status().message();
        sCtx = *c;
        for (RadixScatter k : {RadixScatter::Direct, RadixScatter::Reordered}) {
            Status s = sPipelines[k == RadixScatter::Reordered].create(*sCtx, k);
            ASSERT_TRUE(s.isOk()) << s.message();
        }
        auto sub = Submitter::create(sCtx);
        ASSERT_TRUE(sub.isOk()) << sub.status().message();
        sSubmitter = std::move(*sub);
    }
    static void TearDownTestSuite() {
        sSubmitter.reset();
        if (sCtx)
            for (RadixSortPipelines& p : sPipelines) p.destroy(*sCtx);
        sCtx.reset();
    }
    void SetUp() override { ASSERT_TRUE(sCtx) << "no Vulkan device"; }
    void TearDown() override {
        if (sCtx) {
            EXPECT_EQ(sCtx->validationMessages(), 0u) << "validation messages (see stderr)";
        }
    }

    static const RadixSortPipelines& pipelines() { return sPipelines[GetParam() == RadixScatter::Reordered]; }

    static std::shared_ptr<Context> sCtx;
    static RadixSortPipelines sPipelines[2];  // Direct, Reordered
    static std::unique_ptr<Submitter> sSubmitter;
};
std::shared_ptr<Context> RadixSort::sCtx;
RadixSortPipelines RadixSort::sPipelines[2];
std::unique_ptr<Submitter> RadixSort::sSubmitter;

// The caller's buffers of one sort site: host-visible so the test can fill and read them directly.
struct Site {
    const Context* ctx = nullptr;
    Buffer keysIn, valuesIn, keysOut, valuesOut, count;
    std::size_t capacity = 0;

    bool create(const Context& c, std::size_t cap) {
        ctx = &c;
        capacity = cap;
        const VkDeviceSize bytes = std::max<std::size_t>(cap, 1) * 4;
        for (Buffer* b : {&keysIn, &valuesIn, &keysOut, &valuesOut}) {
            auto r = createBuffer(c, bytes, MemoryKind::HostVisible);
            if (!r) {
                ADD_FAILURE() << r.status().message();
                return false;
            }
            *b = *r;
        }
        auto r = createBuffer(c, 64, MemoryKind::Device);
        if (!r) {
            ADD_FAILURE() << r.status().message();
            return false;
        }
        count = *r;
        return true;
    }
    void destroy() {
        for (Buffer* b : {&keysIn, &valuesIn, &keysOut, &valuesOut, &count}) destroyBuffer(*ctx, *b);
    }
    static std::uint32_t* words(const Buffer& b) { return static_cast<std::uint32_t*>(b.mapped); }
    // Inputs from `in` (in.keys.size() <= capacity; the rest is garbage the sort must not read), outputs to
    // the sentinel.
    void fill(const Pairs& in, std::uint32_t garbage = 0xFFFFFFFFu) {
        for (std::size_t i = 0; i < std::max<std::size_t>(capacity, 1); ++i) {
            words(keysIn)[i] = i < in.keys.size() ? in.keys[i] : garbage;
            words(valuesIn)[i] = i < in.values.size() ? in.values[i] : garbage;
            words(keysOut)[i] = kSentinel;
            words(valuesOut)[i] = kSentinel;
        }
    }
    Status bind(RadixSorter& sorter, const RadixSortPipelines& p) const {
        return sorter.bind(*ctx, p, keysIn.buffer, valuesIn.buffer, keysOut.buffer, valuesOut.buffer, count.buffer,
                           kCountOffset, capacity);
    }
    // The count written by "an earlier pass" (a transfer here), then made visible to compute.
    void recordCount(VkCommandBuffer cmd, std::uint32_t n) const {
        vkCmdUpdateBuffer(cmd, count.buffer, kCountOffset, 4, &n);
        memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                      VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
    }
};

void toHost(VkCommandBuffer cmd) {
    memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                  VK_ACCESS_HOST_READ_BIT);
}

// Output [0, n) equals the stable reference of in [0, n); [n, capacity) still holds the sentinel.
::testing::AssertionResult matches(const Site& site, const Pairs& in, std::size_t n) {
    Pairs ref = stableReference(in, n);
    const std::uint32_t* k = Site::words(site.keysOut);
    const std::uint32_t* v = Site::words(site.valuesOut);
    for (std::size_t i = 0; i < n; ++i)
        if (k[i] != ref.keys[i] || v[i] != ref.values[i])
            return ::testing::AssertionFailure() << "pair " << i << " of " << n << ": (" << k[i] << ", " << v[i]
                                                 << "), expected (" << ref.keys[i] << ", " << ref.values[i] << ")";
    for (std::size_t i = n; i < site.capacity; ++i)
        if (k[i] != kSentinel || v[i] != kSentinel)
            return ::testing::AssertionFailure() << "output " << i << " beyond the count " << n << " was written";
    return ::testing::AssertionSuccess();
}

}  // namespace

// Sorts `in` (capacity = in.size() unless given) with the count `n` on the GPU; checks the result.
#define SORT_AND_CHECK(in, n, cap, bits)                                                                  \
    do {                                                                                                 \
        Site site;                                                                                       \
        ASSERT_TRUE(site.create(*sCtx, cap));                                                            \
        site.fill(in);                                                                                   \
        RadixSorter sorter;                                                                              \
        Status st = site.bind(sorter, pipelines());                                                       \
        ASSERT_TRUE(st.isOk()) << st.message();                                                          \
        VkCommandBuffer cmd = sSubmitter->begin();                                                       \
        ASSERT_NE(cmd, VK_NULL_HANDLE);                                                                  \
        site.recordCount(cmd, std::uint32_t(n));                                                         \
        sorter.record(cmd, bits);                                                                        \
        toHost(cmd);                                                                                     \
        st = sSubmitter->submitAndWait();                                                                \
        ASSERT_TRUE(st.isOk()) << st.message();                                                          \
        EXPECT_TRUE(matches(site, in, std::min<std::size_t>(n, cap))) << "keyBits " << (bits);            \
        sorter.destroy(*sCtx);                                                                           \
        site.destroy();                                                                                  \
    } while (0)

// Wide keys (uint64 as two words, low first: the coarse sort of world-sized grids) at widths past 32
// bits, over whole and partial tiles, odd and even pass counts; stable, as std::stable_sort.
TEST_P(RadixSort, WideKeys) {
    for (std::uint32_t bits : {33u, 36u, 44u, 48u, 64u}) {
        const std::size_t n = 3 * kTile + 17, cap = n + 5;
        std::mt19937_64 rng(7 + bits);
        std::vector<std::uint64_t> keys(n);
        std::vector<std::uint32_t> values(n);
        for (std::size_t i = 0; i < n; ++i) {
            keys[i] = bits == 64 ? rng() : rng() & ((std::uint64_t(1) << bits) - 1);
            if (i % 3 == 0) keys[i] &= ~std::uint64_t(0xFFFF);  // ties in the low word, not the high one
            values[i] = std::uint32_t(rng());
        }
        Buffer kin, vin, kout, vout, count;
        for (auto [b, bytes] : {std::pair{&kin, cap * 8}, {&vin, cap * 4}, {&kout, cap * 8}, {&vout, cap * 4}, {&count, std::size_t(64)}}) {
            auto r = createBuffer(*sCtx, bytes, MemoryKind::HostVisible);
            ASSERT_TRUE(r) << r.status().message();
            *b = *r;
        }
        std::memcpy(kin.mapped, keys.data(), n * 8);
        std::memcpy(vin.mapped, values.data(), n * 4);
        std::memset(kout.mapped, 0xA5, cap * 8);
        RadixSorter sorter;
        Status st = sorter.bind(*sCtx, pipelines(), kin.buffer, vin.buffer, kout.buffer, vout.buffer, count.buffer, kCountOffset, cap, true);
        ASSERT_TRUE(st.isOk()) << st.message();
        EXPECT_TRUE(sorter.wideKeys());
        VkCommandBuffer cmd = sSubmitter->begin();
        ASSERT_NE(cmd, VK_NULL_HANDLE);
        const std::uint32_t n32 = std::uint32_t(n);
        vkCmdUpdateBuffer(cmd, count.buffer, kCountOffset, 4, &n32);
        memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                      VK_ACCESS_SHADER_READ_BIT);
        sorter.record(cmd, bits);
        toHost(cmd);
        ASSERT_TRUE(sSubmitter->submitAndWait().isOk());
        std::vector<std::size_t> order(n);
        std::iota(order.begin(), order.end(), std::size_t(0));
        std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
        const auto* k = static_cast<const std::uint64_t*>(kout.mapped);
        const auto* v = static_cast<const std::uint32_t*>(vout.mapped);
        for (std::size_t i = 0; i < n; ++i) {
            ASSERT_EQ(k[i], keys[order[i]]) << "keyBits " << bits << " pair " << i;
            ASSERT_EQ(v[i], values[order[i]]) << "keyBits " << bits << " pair " << i;
        }
        EXPECT_EQ(k[n], 0xA5A5A5A5A5A5A5A5ull) << "written past the count";
        sorter.destroy(*sCtx);
        for (Buffer* b : {&kin, &vin, &kout, &vout, &count}) destroyBuffer(*sCtx, *b);
    }
}

TEST_P(RadixSort, RandomKeysAllWidths) {
    for (std::uint32_t bits : {1u, 4u, 7u, 8u, 17u, 27u, 32u}) {
        Pairs in = randomPairs(5000, bits, 100 + bits);
        SORT_AND_CHECK(in, in.keys.size(), in.keys.size(), bits);
    }
}

TEST_P(RadixSort, TileEdges) {
    for (std::size_t n : {std::size_t(0), std::size_t(1), std::size_t(2), std::size_t(kTile - 1), std::size_t(kTile),
                          std::size_t(kTile + 1), std::size_t(3 * kTile + 5)}) {
        for (std::uint32_t bits : {8u, 9u}) {  // even and odd pass counts
            SCOPED_TRACE(n);
            Pairs in = randomPairs(n, bits, std::uint32_t(n * 31 + bits));
            SORT_AND_CHECK(in, n, n, bits);
        }
    }
}

TEST_P(RadixSort, Large) {
    for (std::uint32_t bits : {20u, 27u}) {
        Pairs in = randomPairs(300007, bits, bits, /*indexValues=*/true);
        SORT_AND_CHECK(in, in.keys.size(), in.keys.size(), bits);
    }
}

TEST_P(RadixSort, CountBelowCapacity) {
    // Pairs beyond the GPU count are garbage (keys too wide for keyBits): never read, outputs beyond untouched.
    const std::size_t capacity = 20000;
    for (std::uint32_t bits : {16u, 17u}) {
        for (std::size_t n : {std::size_t(12345), std::size_t(kTile * 3), std::size_t(0)}) {
            SCOPED_TRACE(n);
            Pairs in = randomPairs(n, bits, std::uint32_t(7 * n + bits));
            SORT_AND_CHECK(in, n, capacity, bits);
        }
    }
}

TEST_P(RadixSort, CountAboveCapacityIsClamped) {
    Pairs in = randomPairs(7000, 12, 5);
    SORT_AND_CHECK(in, 1000000, in.keys.size(), 12u);
}

TEST_P(RadixSort, AllEqualKeysKeepInputOrder) {
    for (std::uint32_t key : {0u, 0x5A5u, 0x7FFFFFFu}) {
        Pairs in = randomPairs(50000, 1, key);
        std::fill(in.keys.begin(), in.keys.end(), key);
        SORT_AND_CHECK(in, in.keys.size(), in.keys.size(), 27u);
    }
}

TEST_P(RadixSort, FewDistinctKeys) {
    // Long runs of one digit in a tile (16-bit counters near their tile maximum).
    Pairs in = randomPairs(40000, 2, 9);
    for (std::size_t i = 0; i < 10000; ++i) in.keys[i] = 3;
    SORT_AND_CHECK(in, in.keys.size(), in.keys.size(), 2u);
    SORT_AND_CHECK(in, in.keys.size(), in.keys.size(), 13u);
}

// Rebinding grows scratch only when needed; two sorters chained in one command buffer (the second sorts the
// first's output again, which a stable sort leaves as it is).
TEST_P(RadixSort, RebindAndChain) {
    Pairs in = randomPairs(9000, 14, 77);
    Site small, big, chained;
    ASSERT_TRUE(small.create(*sCtx, 1000));
    ASSERT_TRUE(big.create(*sCtx, in.keys.size()));
    RadixSorter a, b;
    ASSERT_TRUE(small.bind(a, pipelines()).isOk());
    const VkDeviceSize smallScratch = a.scratchBytes();
    ASSERT_TRUE(big.bind(a, pipelines()).isOk());
    const VkDeviceSize bigScratch = a.scratchBytes();
    EXPECT_GT(bigScratch, smallScratch);
    ASSERT_TRUE(small.bind(a, pipelines()).isOk());
    EXPECT_EQ(a.scratchBytes(), bigScratch);  // only grows
    ASSERT_TRUE(big.bind(a, pipelines()).isOk());
    ASSERT_TRUE(big.bind(a, pipelines()).isOk());  // unchanged: nothing to do

    // b reads a's outputs and writes `chained`'s output buffers; a's outputs are clobbered by b.
    ASSERT_TRUE(chained.create(*sCtx, in.keys.size()));
    Status st = b.bind(*sCtx, pipelines(), big.keysOut.buffer, big.valuesOut.buffer, chained.keysOut.buffer,
                       chained.valuesOut.buffer, big.count.buffer, kCountOffset, in.keys.size());
    ASSERT_TRUE(st.isOk()) << st.message();
    big.fill(in);
    chained.fill(Pairs{});
    VkCommandBuffer cmd = sSubmitter->begin();
    ASSERT_NE(cmd, VK_NULL_HANDLE);
    big.recordCount(cmd, std::uint32_t(in.keys.size()));
    a.record(cmd, 14);
    b.record(cmd, 14);
    toHost(cmd);
    st = sSubmitter->submitAndWait();
    ASSERT_TRUE(st.isOk()) << st.message();
    EXPECT_TRUE(matches(chained, in, in.keys.size()));

    // Bad bindings are refused.
    EXPECT_FALSE(b.bind(*sCtx, pipelines(), big.keysIn.buffer, big.valuesIn.buffer, big.keysIn.buffer,
                        big.valuesOut.buffer, big.count.buffer, 0, 10)
                     .isOk());
    EXPECT_FALSE(b.bind(*sCtx, pipelines(), big.keysIn.buffer, big.valuesIn.buffer, big.keysOut.buffer,
                        big.valuesOut.buffer, big.count.buffer, 2, 10)
                     .isOk());
    EXPECT_FALSE(b.bound());
    a.destroy(*sCtx);
    b.destroy(*sCtx);
    small.destroy();
    big.destroy();
    chained.destroy();
}

// One million pairs at 20 and 27 key bits, timed with GPU timestamps (printed); also all-equal keys, which
// must cost the same as distinct ones.
TEST_P(RadixSort, OneMillionTimed) {
    const std::size_t n = 1 << 20;
    std::uint32_t validBits = 0;
    {
        std::uint32_t nq = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(sCtx->physicalDevice(), &nq, nullptr);
        std::vector<VkQueueFamilyProperties> q(nq);
        vkGetPhysicalDeviceQueueFamilyProperties(sCtx->physicalDevice(), &nq, q.data());
        validBits = q[sCtx->queueFamily()].timestampValidBits;
    }
    VkQueryPoolCreateInfo qpci{};
    qpci.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
    qpci.queryType = VK_QUERY_TYPE_TIMESTAMP;
    qpci.queryCount = 2;
    VkQueryPool pool = VK_NULL_HANDLE;
    ASSERT_EQ(vkCreateQueryPool(sCtx->device(), &qpci, nullptr, &pool), VK_SUCCESS);
    Site site;
    ASSERT_TRUE(site.create(*sCtx, n));
    RadixSorter sorter;
    ASSERT_TRUE(site.bind(sorter, pipelines()).isOk());
    struct Case {
        std::uint32_t bits;
        bool equal;
    };
    for (Case c : {Case{20, false}, Case{27, false}, Case{27, true}}) {
        Pairs in = randomPairs(n, c.bits, c.bits, /*indexValues=*/true);
        if (c.equal) std::fill(in.keys.begin(), in.keys.end(), 12345u);
        site.fill(in);
        VkCommandBuffer cmd = sSubmitter->begin();
        ASSERT_NE(cmd, VK_NULL_HANDLE);
        vkCmdResetQueryPool(cmd, pool, 0, 2);
        site.recordCount(cmd, std::uint32_t(n));
        vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, pool, 0);
        sorter.record(cmd, c.bits);
        vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, pool, 1);
        toHost(cmd);
        Status st = sSubmitter->submitAndWait();
        ASSERT_TRUE(st.isOk()) << st.message();
        std::uint64_t ts[2] = {};
        if (validBits > 0 &&
            vkGetQueryPoolResults(sCtx->device(), pool, 0, 2, sizeof(ts), ts, sizeof(std::uint64_t),
                                  VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT) == VK_SUCCESS) {
            const double ms = double(ts[1] - ts[0]) * sCtx->limits().timestampPeriod * 1e-6;
            std::printf("[radix] %zu pairs, %u key bits%s, %s scatter: %.1f ms on %s\n", n, c.bits,
                        c.equal ? " (all keys equal)" : "", pipelines().reordered ? "reordered" : "direct", ms,
                        sCtx->deviceName().c_str());
        }
        EXPECT_TRUE(matches(site, in, n)) << "keyBits " << c.bits;
    }
    sorter.destroy(*sCtx);
    site.destroy();
    vkDestroyQueryPool(sCtx->device(), pool, nullptr);
}

// Dispatches split over x and y (a cap of 1 group along x): 269 tiles, 2 scan blocks; a 4-bit then a 1-bit pass.
TEST_P(RadixSort, DispatchSplitOverY) {
    Pairs in = randomPairs(269 * kTile - 100, 5, 3);
    Site site;
    ASSERT_TRUE(site.create(*sCtx, in.keys.size()));
    site.fill(in);
    RadixSorter sorter;
    ASSERT_TRUE(site.bind(sorter, pipelines()).isOk());
    sorter.capGroupsX(1);
    VkCommandBuffer cmd = sSubmitter->begin();
    ASSERT_NE(cmd, VK_NULL_HANDLE);
    site.recordCount(cmd, std::uint32_t(in.keys.size()));
    sorter.record(cmd, 5);
    toHost(cmd);
    Status st = sSubmitter->submitAndWait();
    ASSERT_TRUE(st.isOk()) << st.message();
    EXPECT_TRUE(matches(site, in, in.keys.size()));
    sorter.destroy(*sCtx);
    site.destroy();
}

TEST_P(RadixSort, AutoPicksDirectOnCpuDevices) {
    RadixSortPipelines p;
    ASSERT_TRUE(p.create(*sCtx).isOk());
    EXPECT_EQ(p.reordered, sCtx->properties().deviceType != VK_PHYSICAL_DEVICE_TYPE_CPU);
    EXPECT_EQ(pipelines().reordered, GetParam() == RadixScatter::Reordered);
    p.destroy(*sCtx);
}

INSTANTIATE_TEST_SUITE_P(Scatter, RadixSort, ::testing::Values(RadixScatter::Direct, RadixScatter::Reordered),
                         [](const ::testing::TestParamInfo<RadixScatter>& i) {
                             return i.param == RadixScatter::Reordered ? "Reordered" : "Direct";
                         });
