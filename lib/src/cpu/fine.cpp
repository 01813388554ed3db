#include <algorithm>
#include <bit>
#include <string>

#include "brickvox/layout.h"
#include "core/parallel.h"
#include "cpu/stages.h"

namespace bvx::cpu {

using detail::i64;
using detail::IVec3;

Status stageFine(const FrameTriangles& tris, unsigned threads, Brickmap& out) {
    const GridDesc& g = out.grid;
    const std::size_t bricks = out.brickCell.size();
    const i64 L = layout::BVX_LATTICE;
    const std::size_t blocks = std::max<std::size_t>(1, std::min<std::size_t>(bricks / 64, 64));
    out.brickMask.assign(bricks, 0);
    std::vector<std::uint32_t> subCount(bricks * kBrickCells, 0);
    std::vector<std::vector<std::uint32_t>> lists(blocks);  // per block: sub-cell lists in (brick, sub) order

    detail::parallelBlocks(bricks, blocks, threads, [&](std::size_t lo, std::size_t hi, std::size_t b) {
        std::vector<std::pair<std::uint32_t, std::uint64_t>> triMask;
        for (std::size_t brick = lo; brick < hi; ++brick) {
            const std::uint32_t cell = out.brickCell[brick];
            const layout::uvec3 cc = cellCoord(g, cell);
            const IVec3 c{i64(cc.x), i64(cc.y), i64(cc.z)};
            const IVec3 rlo{4 * c[0], 4 * c[1], 4 * c[2]};
            const IVec3 rhi{rlo[0] + 3, rlo[1] + 3, rlo[2] + 3};
            triMask.clear();
            std::uint64_t brickMask = 0;
            for (std::uint32_t e = out.cellTriBegin[brick]; e < out.cellTriBegin[brick + 1]; ++e) {
                const std::uint32_t t = out.cellTris[e];
                std::uint64_t mask = 0;
                for (std::uint32_t p = tris.pieceBegin[t]; p < tris.pieceBegin[t + 1]; ++p)
                    detail::rasterize(tris.pieces[p], L, rlo, rhi, [&](i64 x, i64 y, i64 z) {
                        mask |= std::uint64_t(1) << layout::bvxSubIndex(layout::uvec3(x - rlo[0], y - rlo[1], z - rlo[2]));
                    });
                triMask.push_back({t, mask});
                brickMask |= mask;
            }
            out.brickMask[brick] = brickMask;
            for (std::uint32_t s = 0; s < kBrickCells; ++s)
                for (const auto& [t, mask] : triMask)
                    if (mask >> s & 1) {
                        lists[b].push_back(t);
                        ++subCount[brick * kBrickCells + s];
                    }
        }
    });

    std::uint64_t entries = 0;
    for (const auto& l : lists) entries += l.size();
    if (entries > 0xFFFFFFFFull)
        return Status(ErrorCode::OutOfMemory, "fine stage: " + std::to_string(entries) + " sub-cell entries exceed 2^32-1");
    // Offsets for the occupied sub-cells only, brick by brick in sub-cell order.
    out.brickSubBegin.assign(bricks + 1, 0);
    out.subTriBegin.clear();
    std::uint32_t sum = 0;
    for (std::size_t b = 0; b < bricks; ++b) {
        out.brickSubBegin[b] = std::uint32_t(out.subTriBegin.size());
        for (std::uint32_t s = 0; s < kBrickCells; ++s)
            if (out.brickMask[b] >> s & 1) {
                out.subTriBegin.push_back(sum);
                sum += subCount[b * kBrickCells + s];
            }
    }
    out.brickSubBegin[bricks] = std::uint32_t(out.subTriBegin.size());
    out.subTriBegin.push_back(sum);
    out.brickTris.clear();
    out.brickTris.reserve(entries);
    for (const auto& l : lists) out.brickTris.insert(out.brickTris.end(), l.begin(), l.end());
    return Status::ok();
}

}  // namespace bvx::cpu
