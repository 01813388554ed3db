#include <algorithm>
#include <bit>
#include <string>

#include "brickvox/layout.h"
#include "core/parallel.h"
#include "cpu/stages.h"

namespace bvx::cpu {

Status stageFine(const CoarseEntries& entries, unsigned threads, Brickmap& out) {
    const std::size_t bricks = out.brickCell.size();
    const std::vector<CoarseEntry>& e = entries.sorted;
    const std::size_t blocks = std::max<std::size_t>(1, std::min<std::size_t>(bricks / 64, 64));
    // Pass 1: each brick's mask and its number of sub-cell entries.
    out.brickMask.resize(bricks);
    std::vector<std::uint64_t> listSize(bricks);
    detail::parallelBlocks(bricks, blocks, threads, [&](std::size_t lo, std::size_t hi, std::size_t) {
        for (std::size_t b = lo; b < hi; ++b) {
            std::uint64_t mask = 0, size = 0;
            for (std::uint32_t i = out.cellTriBegin[b]; i < out.cellTriBegin[b + 1]; ++i) {
                mask |= e[i].mask;
                size += std::uint64_t(std::popcount(e[i].mask));
            }
            out.brickMask[b] = mask;
            listSize[b] = size;
        }
    });
    // Offsets: occupied sub-cells and list entries, brick by brick.
    out.brickSubBegin.resize(bricks + 1);
    std::uint64_t occupied = 0, total = 0;
    for (std::size_t b = 0; b < bricks; ++b) {
        out.brickSubBegin[b] = std::uint32_t(occupied);
        occupied += std::uint64_t(std::popcount(out.brickMask[b]));
        const std::uint64_t size = listSize[b];
        listSize[b] = total;
        total += size;
    }
    if (total > 0xFFFFFFFFull)
        return Status(ErrorCode::OutOfMemory, "fine stage: " + std::to_string(total) + " sub-cell entries exceed 2^32-1");
    out.brickSubBegin[bricks] = std::uint32_t(occupied);
    out.subTriBegin.resize(occupied + 1);
    out.subTriBegin[occupied] = std::uint32_t(total);
    out.brickTris.resize(total);
    // Pass 2: each brick's lists, sub-cell by sub-cell, triangles in entry (= triangle) order.
    detail::parallelBlocks(bricks, blocks, threads, [&](std::size_t lo, std::size_t hi, std::size_t) {
        std::uint32_t at[kBrickCells];
        for (std::size_t b = lo; b < hi; ++b) {
            std::fill_n(at, kBrickCells, 0u);
            const std::uint32_t e0 = out.cellTriBegin[b], e1 = out.cellTriBegin[b + 1];
            for (std::uint32_t i = e0; i < e1; ++i)
                for (std::uint64_t m = e[i].mask; m; m &= m - 1) ++at[std::countr_zero(m)];
            std::uint32_t o = std::uint32_t(listSize[b]);
            std::uint32_t r = out.brickSubBegin[b];
            for (std::uint64_t m = out.brickMask[b]; m; m &= m - 1) {
                const int s = std::countr_zero(m);
                out.subTriBegin[r++] = o;
                const std::uint32_t c = at[s];
                at[s] = o;
                o += c;
            }
            for (std::uint32_t i = e0; i < e1; ++i) {
                const std::uint32_t t = entries.tri(e[i]);
                for (std::uint64_t m = e[i].mask; m; m &= m - 1) out.brickTris[at[std::countr_zero(m)]++] = t;
            }
        }
    });
    return Status::ok();
}

}  // namespace bvx::cpu
