#include <algorithm>
#include <string>

#include "brickvox/layout.h"
#include "core/parallel.h"
#include "cpu/stages.h"

namespace bvx::cpu {

using detail::i64;
using detail::IVec3;

Result<std::uint64_t> stageCoarse(const FrameTriangles& tris, const GridDesc& grid, unsigned threads, Brickmap& out) {
    const std::uint64_t cells = cellCount(grid);
    const i64 C = i64(layout::BVX_BRICK_DIM) * layout::BVX_LATTICE;
    const IVec3 rangeLo{0, 0, 0};
    const IVec3 rangeHi{i64(grid.dims.x) - 1, i64(grid.dims.y) - 1, i64(grid.dims.z) - 1};
    const std::size_t n = tris.records.size();
    const std::size_t blocks = std::max<std::size_t>(1, std::min<std::size_t>(n / 256, 64));

    // Each block rasterizes a contiguous triangle range into (cell, triangle) pairs, in triangle order.
    struct Pair {
        std::uint32_t cell, tri;
    };
    std::vector<std::vector<Pair>> pairs(blocks);
    std::vector<std::uint64_t> outside(blocks, 0);
    detail::parallelBlocks(n, blocks, threads, [&](std::size_t lo, std::size_t hi, std::size_t b) {
        std::vector<std::uint32_t> local;
        for (std::size_t t = lo; t < hi; ++t) {
            local.clear();
            for (std::uint32_t p = tris.pieceBegin[t]; p < tris.pieceBegin[t + 1]; ++p)
                detail::rasterize(tris.pieces[p], C, rangeLo, rangeHi, [&](i64 x, i64 y, i64 z) {
                    local.push_back(std::uint32_t(cellIndex64(grid, std::uint32_t(x), std::uint32_t(y), std::uint32_t(z))));
                });
            if (tris.pieceBegin[t + 1] - tris.pieceBegin[t] > 1) {  // clipped pieces may share cells
                std::sort(local.begin(), local.end());
                local.erase(std::unique(local.begin(), local.end()), local.end());
            }
            if (local.empty() && !tris.rejectedFlag[t]) ++outside[b];
            for (std::uint32_t c : local) pairs[b].push_back({c, std::uint32_t(t)});
        }
    });

    // count -> exclusive scan -> fill
    std::vector<std::uint32_t> count(cells + 1, 0);
    std::uint64_t entries = 0;
    for (const auto& v : pairs) {
        entries += v.size();
        for (const Pair& p : v) ++count[p.cell];
    }
    if (entries > 0xFFFFFFFFull)
        return Status(ErrorCode::OutOfMemory, "coarse stage: " + std::to_string(entries) + " cell entries exceed 2^32-1");
    out.cellTriBegin.assign(cells + 1, 0);
    std::uint32_t sum = 0;
    for (std::uint64_t c = 0; c < cells; ++c) {
        out.cellTriBegin[c] = sum;
        sum += count[c];
    }
    out.cellTriBegin[cells] = sum;
    out.cellTris.assign(entries, 0);
    std::vector<std::uint32_t> cursor(out.cellTriBegin.begin(), out.cellTriBegin.end() - 1);
    for (const auto& v : pairs)
        for (const Pair& p : v) out.cellTris[cursor[p.cell]++] = p.tri;
    std::uint64_t outsideTotal = 0;
    for (auto o : outside) outsideTotal += o;
    return outsideTotal;
}

}  // namespace bvx::cpu
