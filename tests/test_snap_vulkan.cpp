// The GPU halves of the exact snap, run as small compute shaders on whatever Vulkan device is
// present (lavapipe in CI) with the validation layer on, and compared bit for bit with the CPU:
// fdivRn (shaders/fdiv.glsl) against C++ float division.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "vulkan/context.h"
// glslangValidator output; it does not include <cstdint> itself.
#include "test_fdiv_spv.h"

namespace {

using bvx::vk::Context;

struct MessageLog {
    std::mutex mutex;
    std::string all;
    void add(const char* m) {
        std::lock_guard<std::mutex> lock(mutex);
        all += std::string(m) + "\n";
    }
};

// One validated device per test; runs a shader with binding 0 = input, binding 1 = output and a
// push constant `count`, one invocation per item (64 per workgroup).
class SnapVulkan : public ::testing::Test {
protected:
    void SetUp() override {
        bvx::VulkanDeviceDesc d;
        d.validation = true;
        auto log = mLog;
        d.onMessage = [log](bvx::VulkanMessageSeverity, const char* m) { log->add(m); };
        auto ctx = Context::create(d);
        ASSERT_TRUE(ctx.isOk()) << ctx.status().message();
        mCtx = *ctx;
    }
    void TearDown() override {
        if (mCtx) EXPECT_EQ(mCtx->validationMessages(), 0u) << mLog->all;
    }

    // Dispatches `spirv` over `count` items; `out` must be sized by the caller.
    void run(std::span<const std::uint32_t> spirv, const char* name, const void* in, size_t inBytes, void* out,
             size_t outBytes, std::uint32_t count) {
        using namespace bvx::vk;
        const Context& c = *mCtx;
        auto pipe = createPipeline(c, spirv, 2, sizeof(std::uint32_t), name);
        ASSERT_TRUE(pipe.isOk()) << pipe.status().message();
        auto inBuf = createBuffer(c, inBytes, MemoryKind::HostVisible);
        auto outBuf = createBuffer(c, outBytes, MemoryKind::HostVisible);
        ASSERT_TRUE(inBuf.isOk() && outBuf.isOk());
        std::memcpy(inBuf->mapped, in, inBytes);
        std::memset(outBuf->mapped, 0xCD, outBytes);

        VkDevice dev = c.device();
        VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2};
        VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
        dpci.maxSets = 1;
        dpci.poolSizeCount = 1;
        dpci.pPoolSizes = &ps;
        VkDescriptorPool pool = VK_NULL_HANDLE;
        ASSERT_EQ(vkCreateDescriptorPool(dev, &dpci, nullptr, &pool), VK_SUCCESS);
        VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
        dsai.descriptorPool = pool;
        dsai.descriptorSetCount = 1;
        dsai.pSetLayouts = &pipe->setLayout;
        VkDescriptorSet set = VK_NULL_HANDLE;
        ASSERT_EQ(vkAllocateDescriptorSets(dev, &dsai, &set), VK_SUCCESS);
        VkDescriptorBufferInfo infos[2] = {{inBuf->buffer, 0, VK_WHOLE_SIZE}, {outBuf->buffer, 0, VK_WHOLE_SIZE}};
        VkWriteDescriptorSet writes[2] = {};
        for (std::uint32_t i = 0; i < 2; ++i) {
            writes[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
            writes[i].dstSet = set;
            writes[i].dstBinding = i;
            writes[i].descriptorCount = 1;
            writes[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
            writes[i].pBufferInfo = &infos[i];
        }
        vkUpdateDescriptorSets(dev, 2, writes, 0, nullptr);

        auto sub = Submitter::create(mCtx);
        ASSERT_TRUE(sub.isOk()) << sub.status().message();
        VkCommandBuffer cmd = (*sub)->begin();
        ASSERT_NE(cmd, VK_NULL_HANDLE);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipe->pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipe->layout, 0, 1, &set, 0, nullptr);
        vkCmdPushConstants(cmd, pipe->layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(count), &count);
        const std::uint32_t groups = (count + 63) / 64, gx = std::min<std::uint32_t>(groups, 32768);
        vkCmdDispatch(cmd, gx, (groups + gx - 1) / gx, 1);
        memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                      VK_ACCESS_HOST_READ_BIT);
        bvx::Status s = (*sub)->submitAndWait();
        ASSERT_TRUE(s.isOk()) << s.message();
        std::memcpy(out, outBuf->mapped, outBytes);

        sub->reset();
        vkDestroyDescriptorPool(dev, pool, nullptr);
        destroyBuffer(c, *inBuf);
        destroyBuffer(c, *outBuf);
        destroyPipeline(c, *pipe);
    }

    std::shared_ptr<MessageLog> mLog = std::make_shared<MessageLog>();
    std::shared_ptr<Context> mCtx;
};

float fromBits(std::uint32_t u) { return std::bit_cast<float>(u); }
std::uint32_t bitsOf(float f) { return std::bit_cast<std::uint32_t>(f); }

// fdivRn equals IEEE float division bit for bit: ~1M random pairs (any bits, normal ranges that
// keep the quotient normal, subnormals), quotients within 2^-30 of a rounding tie, all-ones
// significands, powers of two, overflow to inf, gradual underflow, zeros, infinities, NaN.
TEST_F(SnapVulkan, FdivRnEqualsIeeeDivision) {
    std::vector<std::uint32_t> pairs;  // a, b bits
    auto add = [&](float a, float b) {
        pairs.push_back(bitsOf(a));
        pairs.push_back(bitsOf(b));
    };
    std::mt19937_64 rng(20261215);
    std::uniform_int_distribution<std::uint32_t> any;
    std::uniform_int_distribution<int> expo(-30, 30);
    auto near1 = [&](std::uint32_t bits) {  // random significand and sign, exponent in 2^[-30, 30]
        return fromBits((bits & 0x807FFFFFu) | (std::uint32_t(127 + expo(rng)) << 23));
    };
    for (int i = 0; i < 300000; ++i) add(fromBits(any(rng)), fromBits(any(rng)));  // everything
    for (int i = 0; i < 400000; ++i) add(near1(any(rng)), near1(any(rng)));        // the common range
    for (int i = 0; i < 50000; ++i) add(fromBits(any(rng) & 0x80FFFFFFu), near1(any(rng)));  // tiny / subnormal a
    for (int i = 0; i < 50000; ++i) add(near1(any(rng)), fromBits(any(rng) & 0x80FFFFFFu));  // tiny / subnormal b
    // Near ties: a = round(m * b) for m the midpoint of two adjacent floats, so a / b lies within
    // about 2^-24 ulp of that midpoint (division has no exact ties); and its float neighbours.
    for (int i = 0; i < 100000; ++i) {
        const float b = near1(any(rng) & 0x7FFFFFFFu);
        const float q = near1(any(rng) & 0x7FFFFFFFu);
        const double mid = (double(q) + double(std::nextafter(q, 2.0f * q))) / 2;
        const float a = float(mid * double(b));
        add(a, b);
        add(std::nextafter(a, 0.0f), b);
        add(std::nextafter(a, 4.0f * a), b);
    }
    // All-ones significands, powers of two, the largest and smallest magnitudes.
    const float ones = fromBits(0x3FFFFFFFu), big = std::numeric_limits<float>::max(), tiny = std::numeric_limits<float>::min(),
                sub = std::numeric_limits<float>::denorm_min();
    const float specials[] = {ones, 2.0f * ones, 1.0f, 2.0f, 0.5f, 3.0f, 1024.0f, 0.37f, 1e-30f, 1e30f, big, tiny, sub,
                              tiny / 2, tiny - sub, 1.0f + 1.1920929e-7f, 1.0f - 5.9604645e-8f, 0.0f,
                              std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN()};
    for (float a : specials)
        for (float b : specials)
            for (float sa : {1.0f, -1.0f})
                for (float sb : {1.0f, -1.0f}) add(sa * a, sb * b);
    for (int ea = -149; ea <= 127; ea += 3)
        for (int eb = -149; eb <= 127; eb += 5) {
            add(std::ldexp(1.0f, ea), std::ldexp(1.0f, eb));
            add(std::ldexp(ones, ea), std::ldexp(1.0f, eb));
            add(std::ldexp(1.0f, ea), std::ldexp(ones, eb));
        }
    for (int i = 0; i < 20000; ++i) {  // quotients around the overflow and underflow thresholds
        const float a = near1(any(rng) & 0x7FFFFFFFu);
        add(std::ldexp(a, 100), std::ldexp(near1(any(rng) & 0x7FFFFFFFu), -28 + int(any(rng) % 8)));
        add(std::ldexp(a, -100), std::ldexp(near1(any(rng) & 0x7FFFFFFFu), 20 + int(any(rng) % 12)));
    }
    const std::uint32_t n = std::uint32_t(pairs.size() / 2);
    std::vector<std::uint32_t> gpu(n);
    run(std::span<const std::uint32_t>(test_fdiv_spv, sizeof(test_fdiv_spv) / 4), "test_fdiv", pairs.data(),
        pairs.size() * 4, gpu.data(), gpu.size() * 4, n);
    std::uint64_t mismatches = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
        const float a = fromBits(pairs[2 * i]), b = fromBits(pairs[2 * i + 1]);
        const float want = a / b, got = fromBits(gpu[i]);
        const bool same = std::isnan(want) ? std::isnan(got) : bitsOf(want) == gpu[i];
        if (!same && ++mismatches <= 10)
            ADD_FAILURE() << std::hexfloat << a << " / " << b << ": GPU " << got << ", C++ " << want;
    }
    EXPECT_EQ(mismatches, 0u) << "of " << n;
    std::printf("fdivRn: %u quotients equal C++ on %s\n", n, mCtx->deviceName().c_str());
}

}  // namespace
