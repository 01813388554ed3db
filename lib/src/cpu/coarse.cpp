#include <algorithm>
#include <array>
#include <string>

#include "brickvox/layout.h"
#include "core/parallel.h"
#include "cpu/stages.h"

namespace bvx::cpu {

using detail::i64;
using detail::IVec3;

namespace {

// Stable LSD radix sort of (key << 32 | tri) words by their key's low `keyBits` bits (8-bit digits).
void radixSortByKey(std::vector<std::uint64_t>& v, std::uint32_t keyBits) {
    std::vector<std::uint64_t> tmp(v.size());
    for (std::uint32_t shift = 32; shift < 32 + keyBits; shift += 8) {
        std::array<std::size_t, 257> count{};
        for (std::uint64_t x : v) ++count[(x >> shift & 0xFF) + 1];
        if (count[1] == v.size()) continue;  // every digit 0: nothing moves
        for (int d = 0; d < 256; ++d) count[d + 1] += count[d];
        for (std::uint64_t x : v) tmp[count[x >> shift & 0xFF]++] = x;
        v.swap(tmp);
    }
}

}  // namespace

Status stageCoarse(const FrameTriangles& tris, const GridDesc& grid, unsigned threads, CoarseEntries& out) {
    const i64 C = i64(layout::BVX_BRICK_DIM) * layout::BVX_LATTICE;
    const IVec3 rangeLo{0, 0, 0};
    const IVec3 rangeHi{i64(grid.dims.x) - 1, i64(grid.dims.y) - 1, i64(grid.dims.z) - 1};
    const std::uint32_t levels = layout::bvxTreeLevels(grid.dims);
    const std::size_t n = tris.records.size();
    const std::size_t blocks = std::max<std::size_t>(1, std::min<std::size_t>(n / 256, 64));

    // Each block rasterizes a contiguous triangle range into (key, triangle) words, in triangle order.
    std::vector<std::vector<std::uint64_t>> pairs(blocks);
    std::vector<std::uint64_t> outside(blocks, 0);
    detail::parallelBlocks(n, blocks, threads, [&](std::size_t lo, std::size_t hi, std::size_t b) {
        std::vector<std::uint32_t> local;
        for (std::size_t t = lo; t < hi; ++t) {
            local.clear();
            for (std::uint32_t p = tris.pieceBegin[t]; p < tris.pieceBegin[t + 1]; ++p)
                detail::rasterize(tris.pieces[p], C, rangeLo, rangeHi, [&](i64 x, i64 y, i64 z) {
                    local.push_back(layout::bvxCellKey(layout::uvec3(std::uint32_t(x), std::uint32_t(y), std::uint32_t(z)), grid.dims, levels));
                });
            if (tris.pieceBegin[t + 1] - tris.pieceBegin[t] > 1) {  // clipped pieces may share cells
                std::sort(local.begin(), local.end());
                local.erase(std::unique(local.begin(), local.end()), local.end());
            }
            if (local.empty() && !tris.rejectedFlag[t]) ++outside[b];
            for (std::uint32_t k : local) pairs[b].push_back(std::uint64_t(k) << 32 | std::uint32_t(t));
        }
    });

    std::uint64_t entries = 0;
    for (const auto& v : pairs) entries += v.size();
    if (entries > 0xFFFFFFFFull)
        return Status(ErrorCode::OutOfMemory, "coarse stage: " + std::to_string(entries) + " cell entries exceed 2^32-1");
    std::vector<std::uint64_t> all;
    all.reserve(entries);
    for (auto& v : pairs) {
        all.insert(all.end(), v.begin(), v.end());
        std::vector<std::uint64_t>().swap(v);
    }
    std::uint32_t keyBits = 1;
    while (keyBits < 32 && (std::uint64_t(1) << keyBits) < layout::bvxKeySpace(grid.dims)) ++keyBits;
    radixSortByKey(all, keyBits);
    out.keys.resize(entries);
    out.tris.resize(entries);
    for (std::size_t e = 0; e < all.size(); ++e) {
        out.keys[e] = std::uint32_t(all[e] >> 32);
        out.tris[e] = std::uint32_t(all[e]);
    }
    out.outside = 0;
    for (auto o : outside) out.outside += o;
    return Status::ok();
}

}  // namespace bvx::cpu
