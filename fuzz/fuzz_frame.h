// A frame (meshes + GridSpec + thread count) derived from fuzz bytes, for the build and trace
// targets, and the invariants of a build result.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <vector>

#include <fuzzer/FuzzedDataProvider.h>

#include "brickvox/brickmap.h"
#include "brickvox/grid.h"
#include "brickvox/mesh.h"
#include "fuzz_util.h"

namespace bvxfuzz {

// Mostly ordinary coordinates (so that builds get past validation), sometimes the values that
// break arithmetic: NaN, infinities, huge, tiny, denormal, raw bits.
inline float fuzzFloat(FuzzedDataProvider& in, float range = 64.0f) {
    constexpr float kInf = std::numeric_limits<float>::infinity();
    static const float kSpecial[] = {0.0f, -0.0f, std::numeric_limits<float>::quiet_NaN(), kInf, -kInf,
                                     std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(),
                                     1e30f, -1e30f, 1e-30f, std::numeric_limits<float>::denorm_min(),
                                     16777216.0f, 1.0f, 0.5f, 0x1p-38f, 0x1p62f};
    const std::uint8_t sel = in.ConsumeIntegral<std::uint8_t>();
    if (sel < 16) return kSpecial[sel];
    if (sel < 24) {
        const std::uint32_t bits = in.ConsumeIntegral<std::uint32_t>();
        float f;
        std::memcpy(&f, &bits, 4);
        return f;
    }
    // A lattice of small values: shared vertices, axis-aligned faces and exact ties.
    if (sel < 128) return float(int(in.ConsumeIntegral<std::uint8_t>()) - 128) * (range / 128.0f);
    return in.ConsumeFloatingPointInRange(-range, range);
}

inline std::uint32_t fuzzCount(FuzzedDataProvider& in) {
    static const std::uint32_t kCounts[] = {0, 1, 2, 3, 4, 5, 7, 8, 16, 63, 64, 100, 256, 1024, 4096, 4097,
                                            16383, 16384, 16385, 65536, 0x7fffffffu, 0xffffffffu};
    const std::uint8_t sel = in.ConsumeIntegral<std::uint8_t>();
    if (sel < std::size(kCounts)) return kCounts[sel];
    if (sel < 64) return in.ConsumeIntegral<std::uint32_t>();
    return in.ConsumeIntegralInRange<std::uint32_t>(1, 128);
}

struct FuzzMesh {
    std::vector<std::uint8_t> positions, indices;  // raw, so strides need not be aligned
    bvx::MeshView view;
};

struct FuzzFrame {
    std::vector<FuzzMesh> meshes;
    std::vector<bvx::MeshView> views;
    bvx::GridSpec spec;
    unsigned threads = 1;
    std::uint64_t triangles = 0;
};

// Views that keep MeshView's preconditions (the buffers hold what the counts say); everything
// else (index values, vertexCount, strides, coordinates, the grid) is the fuzzer's.
inline FuzzFrame makeFrame(FuzzedDataProvider& in, std::size_t maxTriangles = 48) {
    FuzzFrame f;
    f.threads = in.ConsumeBool() ? 2 : 1;
    const int meshCount = in.ConsumeIntegralInRange(0, 3);
    f.meshes.resize(meshCount);
    for (int k = 0; k < meshCount; ++k) {
        FuzzMesh& m = f.meshes[k];
        static const std::size_t kStrides[] = {12, 12, 16, 13, 24};
        const std::size_t stride = kStrides[in.ConsumeIntegralInRange<int>(0, 4)];
        const std::size_t held = in.ConsumeIntegralInRange<std::size_t>(0, 3 * maxTriangles / 2);
        m.positions.assign(held * stride, 0);
        for (std::size_t v = 0; v < held; ++v)
            for (int c = 0; c < 3; ++c) {
                const float x = fuzzFloat(in);
                std::memcpy(m.positions.data() + v * stride + 4 * c, &x, 4);
            }
        bvx::MeshView& mv = m.view;
        mv.positions = m.positions.empty() ? nullptr : m.positions.data();
        mv.positionStride = stride;
        // vertexCount at most what is held; less makes some indices out of range (a build error).
        mv.vertexCount = in.ConsumeBool() ? held : in.ConsumeIntegralInRange<std::size_t>(0, held);
        mv.meshId = std::uint32_t(k);
        mv.instanceId = in.ConsumeIntegral<std::uint8_t>();
        const int type = in.ConsumeIntegralInRange(0, 2);
        if (type == 0) {
            mv.indexType = bvx::IndexType::None;
            mv.triangleCount = in.ConsumeIntegralInRange<std::size_t>(0, std::min(held / 3, maxTriangles));
        } else {
            mv.indexType = type == 1 ? bvx::IndexType::U16 : bvx::IndexType::U32;
            const std::size_t size = type == 1 ? 2 : 4;
            const std::size_t istride = in.ConsumeBool() ? 0 : 3 * size + in.ConsumeIntegralInRange<std::size_t>(0, 5);
            mv.indexStride = istride;
            mv.triangleCount = in.ConsumeIntegralInRange<std::size_t>(0, maxTriangles);
            const std::size_t step = istride ? istride : 3 * size;
            m.indices.assign(mv.triangleCount * step + 8, 0);
            for (std::size_t t = 0; t < mv.triangleCount; ++t)
                for (int c = 0; c < 3; ++c) {
                    // Mostly in range of the held vertices; sometimes anything.
                    std::uint32_t i = in.ConsumeIntegral<std::uint8_t>() < 8
                                          ? in.ConsumeIntegral<std::uint32_t>()
                                          : (held ? in.ConsumeIntegralInRange<std::uint32_t>(0, std::uint32_t(held - 1)) : 0);
                    if (size == 2) {
                        const std::uint16_t s = std::uint16_t(i);
                        std::memcpy(m.indices.data() + t * step + c * size, &s, 2);
                    } else {
                        std::memcpy(m.indices.data() + t * step + c * size, &i, 4);
                    }
                }
            mv.indices = m.indices.data();
        }
        f.triangles += mv.triangleCount;
    }
    for (const FuzzMesh& m : f.meshes) f.views.push_back(m.view);

    switch (in.ConsumeIntegralInRange(0, 3)) {
        case 0: f.spec = bvx::GridSpec::fit(fuzzCount(in)); break;
        case 1: {
            bvx::GridDesc g{};
            g.origin = {fuzzFloat(in), fuzzFloat(in), fuzzFloat(in)};
            g.cellSize = fuzzFloat(in, 8.0f);
            g.dims = {fuzzCount(in), fuzzCount(in), fuzzCount(in)};
            f.spec = bvx::GridSpec::fixed(g);
            break;
        }
        case 2: {
            const float cell = fuzzFloat(in, 8.0f);
            const glm::vec3 anchor(fuzzFloat(in), fuzzFloat(in), fuzzFloat(in));
            f.spec = bvx::GridSpec::anchoredAt(cell, anchor);
            break;
        }
        default: {
            static const std::uint64_t kBudgets[] = {1, 1000, 1 << 20, 16 << 20, std::uint64_t(256) << 20,
                                                     std::uint64_t(1) << 40, ~std::uint64_t(0)};
            const std::uint8_t sel = in.ConsumeIntegral<std::uint8_t>();
            f.spec = bvx::GridSpec::autoSized(sel < std::size(kBudgets) ? kBudgets[sel]
                                                                        : in.ConsumeIntegral<std::uint64_t>());
        }
    }
    return f;
}

// One line about the frame, for reproducing a finding (the targets print it under BVX_FUZZ_VERBOSE).
inline void printFrame(const FuzzFrame& f) {
    if (!std::getenv("BVX_FUZZ_VERBOSE")) return;
    const bvx::GridSpec& s = f.spec;
    std::fprintf(stderr, "frame: %zu meshes, %llu triangles, %u threads; spec fitted %d resolution %u cellSize %a anchor (%a %a %a) budget %llu grid (%a %a %a) %a [%u %u %u]\n",
                 f.meshes.size(), (unsigned long long)f.triangles, f.threads, int(s.fitted), s.resolution, s.cellSize,
                 s.anchor.x, s.anchor.y, s.anchor.z, (unsigned long long)s.memoryBudget, s.explicitGrid.origin.x,
                 s.explicitGrid.origin.y, s.explicitGrid.origin.z, s.explicitGrid.cellSize, s.explicitGrid.dims.x,
                 s.explicitGrid.dims.y, s.explicitGrid.dims.z);
    for (const FuzzMesh& m : f.meshes) {
        const bvx::MeshView& v = m.view;
        std::fprintf(stderr, "  mesh: %zu vertices (stride %zu), %zu triangles, index type %d stride %zu\n", v.vertexCount,
                     v.positionStride, v.triangleCount, int(v.indexType), v.indexStride);
        for (std::size_t i = 0; i < v.vertexCount; ++i) {
            float p[3];
            std::memcpy(p, m.positions.data() + i * v.positionStride, 12);
            std::fprintf(stderr, "    v%zu (%a, %a, %a)\n", i, p[0], p[1], p[2]);
        }
    }
}

// The brickmap's own consistency: what the tracer relies on.
inline void checkBrickmap(const bvx::Brickmap& map, std::uint64_t triangles) {
    BVX_FUZZ_CHECK(map.triangles.size() == triangles, "one record per input triangle");
    bvx::Status top = bvx::checkTopLevel(map);
    BVX_FUZZ_CHECK(top.isOk(), top.message());
    const std::size_t bricks = map.brickCount();
    BVX_FUZZ_CHECK(map.cellTriBegin.size() == bricks + 1 && map.brickMask.size() == bricks &&
                       map.brickSubBegin.size() == bricks + 1, "per-brick arrays");
    BVX_FUZZ_CHECK(map.cellTriBegin.back() == map.cellTris.size(), "cell list end");
    for (std::uint32_t t : map.cellTris) BVX_FUZZ_CHECK(t < triangles, "cell list triangle");
    std::uint64_t occupied = 0;
    for (std::size_t b = 0; b < bricks; ++b) {
        BVX_FUZZ_CHECK(map.cellTriBegin[b] <= map.cellTriBegin[b + 1], "cell lists in order");
        BVX_FUZZ_CHECK(map.brickSubBegin[b] == occupied, "brickSubBegin is the popcount prefix");
        occupied += std::uint64_t(std::popcount(map.brickMask[b]));
    }
    BVX_FUZZ_CHECK(map.brickSubBegin.back() == occupied && map.subTriBegin.size() == occupied + 1, "sub-cell offsets");
    BVX_FUZZ_CHECK(map.subTriBegin.back() == map.brickTris.size(), "sub-cell list end");
    for (std::size_t i = 0; i + 1 < map.subTriBegin.size(); ++i)
        BVX_FUZZ_CHECK(map.subTriBegin[i] < map.subTriBegin[i + 1], "an occupied sub-cell lists a triangle");
    for (std::uint32_t t : map.brickTris) BVX_FUZZ_CHECK(t < triangles, "sub-cell list triangle");
}

}  // namespace bvxfuzz
