// The GPU halves of the exact float arithmetic, run as small compute shaders on whatever Vulkan
// device is present (lavapipe in CI) with the validation layer on, and compared bit for bit with
// the CPU: fdivRn (shaders/fdiv.glsl) against C++ float division; snapTriangle (shaders/snap.glsl,
// its float-float clip included) against detail::snapTriangle; the watertight test's exact-sign
// edge function (brickvox_trace.glsl) against detail::edgeFunction; and no shader needs
// shaderFloat64.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>
#include <gtest/gtest.h>

#include "vk_context_test.h"
#include "core/snap.h"
#include "edge_cases.h"
#include "snap_cases.h"
#include "trace/intersect.h"
#include "vulkan/context.h"
// glslangValidator output; it does not include <cstdint> itself.
#include "coarse_count_spv.h"
#include "coarse_fill_spv.h"
#include "fine_count_spv.h"
#include "fine_fill_spv.h"
#include "setup_spv.h"
#include "test_edge_spv.h"
#include "test_fdiv_spv.h"
#include "test_snap_spv.h"

namespace {

using bvx::vk::Context;

// One validated device per test; runs a shader with binding 0 = input, binding 1 = output and a
// push constant `count`, one invocation per item (64 per workgroup).
class SnapVulkan : public bvxtest::ValidatedContextTest {
protected:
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

// The scalar-layout records of tests/shaders/test_snap.comp.
struct GpuSnapCase {
    glm::vec3 p[3];
    glm::vec3 anchor;
    float scale;
    glm::ivec3 cells;
    glm::uvec3 dims;
    std::uint32_t pad;
};
static_assert(sizeof(GpuSnapCase) == 80);
struct GpuSnapResult {
    std::uint32_t flag;
    std::int32_t count, polyN;
    std::uint32_t pad;
    std::int64_t v[7 * 9];
    std::uint32_t polyHi[27], polyLo[27];
};
static_assert(sizeof(GpuSnapResult) == 736);

// snap.glsl = snap.cpp bit for bit on 20000 triangles of every kind (tests/snap_cases.h): the
// outcome, every lattice piece, and the float-float clipped polygon (hi and lo bits) before the
// integer rounding, grid-relative and anchored, at the ends of the supported scale range.
TEST_F(SnapVulkan, SnapTriangleEqualsCpu) {
    using namespace bvx::detail;
    bvxtest::SnapCaseGen gen(77);
    const std::uint32_t n = 20000;  // ~7 s on lavapipe (2 cores): clipped triangles are its slow path
    std::vector<bvxtest::SnapCase> cases(n);
    std::vector<GpuSnapCase> in(n);
    for (std::uint32_t i = 0; i < n; ++i) {
        cases[i] = gen.next();
        const SnapParams sp = cases[i].params();
        GpuSnapCase& g = in[i];
        for (int k = 0; k < 3; ++k) g.p[k] = cases[i].p[k];
        g.anchor = cases[i].anchor;
        g.scale = sp.scale;
        g.cells = cases[i].cells;
        g.dims = cases[i].grid.dims;
        g.pad = 0;
    }
    std::vector<GpuSnapResult> out(n);
    run(std::span<const std::uint32_t>(test_snap_spv, sizeof(test_snap_spv) / 4), "test_snap", in.data(),
        in.size() * sizeof(GpuSnapCase), out.data(), out.size() * sizeof(GpuSnapResult), n);
    std::uint64_t outcomes[3] = {0, 0, 0}, pieces = 0, mismatches = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
        const SnapParams sp = cases[i].params();
        std::vector<SnappedTri> cpu;
        const SnapOutcome o = snapTriangle(sp, cases[i].p, cpu);
        ++outcomes[int(o)];
        pieces += cpu.size();
        const GpuSnapResult& r = out[i];
        bool same = r.flag == std::uint32_t(o) && r.count == int(cpu.size());
        for (size_t k = 0; same && k < cpu.size(); ++k)
            for (int j = 0; j < 3; ++j)
                for (int a = 0; a < 3; ++a) same = same && r.v[9 * k + 3 * j + a] == cpu[k].v[j][a];
        if (o != SnapOutcome::Inside) {
            float hi[9][3], lo[9][3];
            const int m = clipTriangleToLattice(sp, cases[i].p, hi, lo);
            same = same && r.polyN == m;
            for (int k = 0; same && k < m; ++k)
                for (int a = 0; a < 3; ++a)
                    same = same && r.polyHi[3 * k + a] == bitsOf(hi[k][a]) && r.polyLo[3 * k + a] == bitsOf(lo[k][a]);
        }
        if (!same && ++mismatches <= 5) {
            std::string msg = "case " + std::to_string(i) + ": CPU outcome " + std::to_string(int(o)) + " with " +
                              std::to_string(cpu.size()) + " pieces, GPU " + std::to_string(r.flag) + " with " +
                              std::to_string(r.count) + "; vertices";
            for (const auto& v : cases[i].p)
                for (int a = 0; a < 3; ++a) msg += " " + std::to_string(v[a]);
            ADD_FAILURE() << msg;
        }
    }
    EXPECT_EQ(mismatches, 0u) << "of " << n;
    EXPECT_GT(outcomes[int(SnapOutcome::Clipped)], 8000u);
    EXPECT_GT(outcomes[int(SnapOutcome::Inside)], 3000u);
    std::printf("snapTriangle: %u triangles (%llu inside, %llu clipped, %llu outside; %llu pieces) equal the CPU on %s\n", n,
                (unsigned long long)outcomes[0], (unsigned long long)outcomes[1], (unsigned long long)outcomes[2],
                (unsigned long long)pieces, mCtx->deviceName().c_str());
}

// No shader that snaps or clips declares the Float64 capability (the device need not have
// shaderFloat64): scan the embedded SPIR-V for OpCapability Float64.
bool declaresFloat64(std::span<const std::uint32_t> words) {
    constexpr std::uint32_t kOpCapability = 17, kFloat64 = 10;
    for (size_t i = 5; i < words.size();) {
        const std::uint32_t count = words[i] >> 16, op = words[i] & 0xFFFFu;
        if (count == 0) return true;  // malformed: fail loudly
        if (op == kOpCapability && i + 1 < words.size() && words[i + 1] == kFloat64) return true;
        i += count;
    }
    return false;
}
// bvxEdgeFunction equals detail::edgeFunction bit for bit, and both have the exact sign, on
// operands whose rounded products cancel.
TEST_F(SnapVulkan, EdgeFunctionEqualsCpu) {
    const auto cases = bvxtest::edgeFunctionCases(100000, 20261217);
    std::vector<std::uint32_t> in;
    for (const auto& c : cases)
        for (float x : c) in.push_back(bitsOf(x));
    const std::uint32_t n = std::uint32_t(cases.size());
    std::vector<std::uint32_t> gpu(n);
    run(std::span<const std::uint32_t>(test_edge_spv, sizeof(test_edge_spv) / 4), "test_edge", in.data(), in.size() * 4, gpu.data(),
        gpu.size() * 4, n);
    std::uint64_t mismatches = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
        const auto& [a, b, c, d] = cases[i];
        const float want = bvx::detail::edgeFunction(a, b, c, d), got = fromBits(gpu[i]);
        const int sign = got > 0 ? 1 : got < 0 ? -1 : 0;
        if ((bitsOf(want) != gpu[i] || sign != bvxtest::exactEdgeSign(a, b, c, d)) && ++mismatches <= 10)
            ADD_FAILURE() << std::hexfloat << a << " * " << b << " - " << c << " * " << d << ": GPU " << got << ", C++ " << want;
    }
    EXPECT_EQ(mismatches, 0u) << "of " << n;
}

TEST(SnapSpirv, NoShaderNeedsFloat64) {
#define BVX_SPV(name) std::pair<const char*, std::span<const std::uint32_t>>(#name, std::span<const std::uint32_t>(name, sizeof(name) / 4))
    for (const auto& [name, words] : {BVX_SPV(setup_spv), BVX_SPV(coarse_count_spv), BVX_SPV(coarse_fill_spv), BVX_SPV(fine_count_spv),
                                      BVX_SPV(fine_fill_spv), BVX_SPV(test_snap_spv), BVX_SPV(test_fdiv_spv), BVX_SPV(test_edge_spv)}) {
        ASSERT_GT(words.size(), 5u) << name;
        EXPECT_EQ(words[0], 0x07230203u) << name;
        EXPECT_FALSE(declaresFloat64(words)) << name << " declares OpCapability Float64";
    }
#undef BVX_SPV
}

}  // namespace
