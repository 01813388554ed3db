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

constexpr i64 kCellUnits = i64(layout::BVX_BRICK_DIM) * layout::BVX_LATTICE;
// A triangle whose cell bounds hold at most this many cells is rasterized once at sub-cell size
// into a table of per-cell masks; a larger one cell by cell (coarse raster, then each cell's 4^3).
constexpr i64 kTableCells = 512;

using Entry = CoarseEntry;

// bvxCellKey(c) as x[c.x] + y[c.y] + z[c.z]: the key is (top cell index) << 6 * levels | the
// per-level digits, the top index is linear in each axis's part and the digits of the three axes
// are disjoint bits, so each axis contributes a term of its own (callgrind: bvxCellKey's loop cost
// about 65 instructions per entry). Built once per frame for the grid.
struct CellKeys {
    explicit CellKeys(const layout::uvec3& dims) {
        const std::uint32_t levels = layout::bvxTreeLevels(dims), s = 2 * levels;
        const layout::uvec3 top = layout::bvxTopDims(dims, levels);
        const std::uint32_t topStride[3] = {1, top.x, top.x * top.y};
        for (int a = 0; a < 3; ++a) {
            axis[a].resize(dims[a]);
            for (std::uint32_t c = 0; c < dims[a]; ++c) {
                std::uint64_t k = std::uint64_t((c >> s) * topStride[a]) << 6 * levels;
                for (std::uint32_t l = 0; l < levels; ++l) k |= std::uint64_t((c >> 2 * l) & 3u) << (6 * l + 2 * a);
                axis[a][c] = k;
            }
        }
    }
    std::vector<std::uint64_t> axis[3];
};

// The (key, mask) entries of triangle t, appended to `out` (each key once, any order). The mask of
// cell c is the set of its sub-cells whose grown box overlaps a piece of t: the cell's grown box
// is the union of its sub-cells' grown boxes, so the cells with a nonzero mask are exactly the
// cells the coarse raster accepts, and each mask is what the per-cell fine raster gives.
class TriangleCells {
public:
    TriangleCells(const GridDesc& grid, const CellKeys& keys, std::uint32_t triBits) : mKeys(keys), mTriBits(triBits) {
        mSubHi = {i64(grid.dims.x) * 4 - 1, i64(grid.dims.y) * 4 - 1, i64(grid.dims.z) * 4 - 1};
        mTable.resize(kTableCells, 0);
    }

    void collect(std::span<const detail::SnappedTri> pieces, std::uint32_t t, std::vector<Entry>& out) {
        if (pieces.size() == 1 && collectOne(pieces[0], t, out)) return;
        // Cell bounds of the pieces' grown bounding boxes, clamped to the grid.
        constexpr i64 m = layout::BVX_MARGIN;
        IVec3 lo{i64(1) << 62, i64(1) << 62, i64(1) << 62}, hi{-(i64(1) << 62), -(i64(1) << 62), -(i64(1) << 62)};
        for (const auto& p : pieces)
            for (int i = 0; i < 3; ++i)
                for (int k = 0; k < 3; ++k) {
                    lo[i] = std::min(lo[i], p.v[k][i]);
                    hi[i] = std::max(hi[i], p.v[k][i]);
                }
        i64 volume = 1;
        for (int i = 0; i < 3; ++i) {
            lo[i] = std::max<i64>(0, detail::ceilDiv(lo[i] - m - kCellUnits, kCellUnits));  // closed boxes: as the raster
            hi[i] = std::min<i64>(mSubHi[i] / 4, detail::floorDiv(hi[i] + m, kCellUnits));
            if (lo[i] > hi[i]) return;
            volume *= hi[i] - lo[i] + 1;
        }
        if (volume <= kTableCells) {
            const IVec3 shi{4 * hi[0] + 3, 4 * hi[1] + 3, 4 * hi[2] + 3};
            tableEntries(lo, hi, t, out, [&](auto&& emit) {
                for (const auto& p : pieces) detail::rasterize(p, layout::BVX_LATTICE, IVec3{4 * lo[0], 4 * lo[1], 4 * lo[2]}, shi, emit);
            });
            return;
        }
        // Large: the coarse raster finds the cells, then each cell's sub-cells. Clipped pieces may
        // share cells, so a multi-piece triangle's entries are merged by key.
        const std::size_t first = out.size();
        for (const auto& p : pieces)
            detail::rasterize(p, kCellUnits, lo, hi, [&](i64 cx, i64 cy, i64 cz) {
                const IVec3 slo{4 * cx, 4 * cy, 4 * cz};
                const IVec3 shi{slo[0] + 3, slo[1] + 3, slo[2] + 3};
                std::uint64_t mask = 0;
                detail::rasterize(p, layout::BVX_LATTICE, slo, shi, [&](i64 x, i64 y, i64 z) {
                    mask |= std::uint64_t(1) << ((x - slo[0]) + 4 * (y - slo[1]) + 16 * (z - slo[2]));
                });
                if (mask) out.push_back({entry(cx, cy, cz, t), mask});
            });
        if (pieces.size() > 1) {
            std::sort(out.begin() + first, out.end(), [](const Entry& a, const Entry& b) { return a.keyTri < b.keyTri; });
            std::size_t w = first;
            for (std::size_t r = first; r < out.size(); ++r)
                if (w > first && out[w - 1].keyTri == out[r].keyTri)
                    out[w - 1].mask |= out[r].mask;
                else
                    out[w++] = out[r];
            out.resize(w);
        }
    }

private:
    // One piece, its bounds computed once: with one candidate sub-cell (whose grown box meets its
    // bounds) along two axes every candidate overlaps it (detail::rasterize), so its entries come
    // from the box; in one cell, the raster ORs one mask; else a table of masks for up to
    // kTableCells cells (most triangles of a fine grid take the first two: callgrind, the crowd at
    // 256). Returns false, adding nothing, for a piece whose cells are more.
    bool collectOne(const detail::SnappedTri& p, std::uint32_t t, std::vector<Entry>& out) {
        constexpr i64 m = layout::BVX_MARGIN;
        constexpr int bits = int(layout::BVX_LATTICE_BITS);
        IVec3 lo, hi;  // candidate sub-cells, clamped to the grid; their cells are lo >> 2 .. hi >> 2
        int singles = 0;
        for (int i = 0; i < 3; ++i) {
            const i64 s0 = -((m + layout::BVX_LATTICE - std::min({p.v[0][i], p.v[1][i], p.v[2][i]})) >> bits);
            const i64 s1 = (std::max({p.v[0][i], p.v[1][i], p.v[2][i]}) + m) >> bits;
            singles += s0 == s1;
            lo[i] = std::max<i64>(0, s0);
            hi[i] = std::min(mSubHi[i], s1);
            if (lo[i] > hi[i]) return true;
        }
        if (singles >= 2) {
            for (i64 cz = lo[2] >> 2; cz <= hi[2] >> 2; ++cz) {
                const std::uint64_t zs = spread(lo[2], hi[2], cz, 16);
                for (i64 cy = lo[1] >> 2; cy <= hi[1] >> 2; ++cy) {
                    const std::uint64_t ys = spread(lo[1], hi[1], cy, 4);
                    for (i64 cx = lo[0] >> 2; cx <= hi[0] >> 2; ++cx)
                        out.push_back({entry(cx, cy, cz, t), spread(lo[0], hi[0], cx, 1) * ys * zs});
                }
            }
            return true;
        }
        const IVec3 clo{lo[0] >> 2, lo[1] >> 2, lo[2] >> 2}, chi{hi[0] >> 2, hi[1] >> 2, hi[2] >> 2};
        const IVec3 slo{4 * clo[0], 4 * clo[1], 4 * clo[2]};
        if (clo == chi) {
            std::uint64_t mask = 0;
            detail::rasterize(p, layout::BVX_LATTICE, lo, hi, [&](i64 x, i64 y, i64 z) {
                mask |= std::uint64_t(1) << ((x - slo[0]) + 4 * (y - slo[1]) + 16 * (z - slo[2]));
            });
            if (mask) out.push_back({entry(clo[0], clo[1], clo[2], t), mask});
            return true;
        }
        if ((chi[0] - clo[0] + 1) * (chi[1] - clo[1] + 1) * (chi[2] - clo[2] + 1) > kTableCells) return false;
        tableEntries(clo, chi, t, out, [&](auto&& emit) { detail::rasterize(p, layout::BVX_LATTICE, lo, hi, emit); });
        return true;
    }
    // The entries of cells [clo, chi] (at most kTableCells) from a sub-cell raster: raster(emit)
    // calls emit(x, y, z) for the sub-cells, whose bits go into a table of the cells' masks.
    template <typename Raster>
    void tableEntries(const IVec3& clo, const IVec3& chi, std::uint32_t t, std::vector<Entry>& out, Raster&& raster) {
        const i64 nx = chi[0] - clo[0] + 1, ny = chi[1] - clo[1] + 1;
        std::fill_n(mTable.begin(), nx * ny * (chi[2] - clo[2] + 1), 0);
        const IVec3 slo{4 * clo[0], 4 * clo[1], 4 * clo[2]};
        raster([&](i64 x, i64 y, i64 z) {
            x -= slo[0];
            y -= slo[1];
            z -= slo[2];
            mTable[(x >> 2) + nx * ((y >> 2) + ny * (z >> 2))] |= std::uint64_t(1) << ((x & 3) + 4 * (y & 3) + 16 * (z & 3));
        });
        i64 i = 0;
        for (i64 z = clo[2]; z <= chi[2]; ++z)
            for (i64 y = clo[1]; y <= chi[1]; ++y)
                for (i64 x = clo[0]; x <= chi[0]; ++x, ++i)
                    if (mTable[i]) out.push_back({entry(x, y, z, t), mTable[i]});
    }
    // The sub-cells of [lo, hi] in cell c along an axis, as bits every `stride` (1, 4 or 16) bits:
    // the box's mask is the product of the three axes' (disjoint bit fields: no carries).
    static std::uint64_t spread(i64 lo, i64 hi, i64 c, int stride) {
        static constexpr auto kTable = [] {
            std::array<std::array<std::uint64_t, 16>, 3> r{};
            for (int v = 0; v < 16; ++v)
                for (int k = 0; k < 4; ++k)
                    if (v >> k & 1) {
                        r[0][v] |= std::uint64_t(1) << k;
                        r[1][v] |= std::uint64_t(1) << (4 * k);
                        r[2][v] |= std::uint64_t(1) << (16 * k);
                    }
            return r;
        }();
        const i64 a = std::max(lo, 4 * c) - 4 * c, b = std::min(hi, 4 * c + 3) - 4 * c;
        return kTable[stride == 1 ? 0 : stride == 4 ? 1 : 2][(2 << b) - (1 << a)];
    }
    std::uint64_t entry(i64 x, i64 y, i64 z, std::uint32_t t) const {
        return (mKeys.axis[0][std::size_t(x)] + mKeys.axis[1][std::size_t(y)] + mKeys.axis[2][std::size_t(z)]) << mTriBits | t;
    }
    const CellKeys& mKeys;
    std::uint32_t mTriBits;
    IVec3 mSubHi;
    std::vector<std::uint64_t> mTable;
};

// Bits of keys below keySpace (at least 1).
std::uint32_t bitsFor(std::uint64_t keySpace) {
    std::uint32_t bits = 1;
    while (bits < 64 && (std::uint64_t(1) << bits) < keySpace) ++bits;
    return bits;
}

// Key spaces up to 2^18 (grids up to about 1024 sub-cells a side) take one counting sort; larger
// ones an LSD radix sort of 11-bit digits.
constexpr std::uint64_t kCountingSortKeys = std::uint64_t(1) << 18;

// The blocks' entries (each block in triangle order, blocks in order) sorted by key, stably, into
// `out`; counts and scatters run per part in parallel.
void sortByKey(std::vector<std::vector<Entry>>& blocks, std::uint64_t keySpace, std::uint32_t triBits, unsigned threads,
               std::vector<Entry>& out, std::vector<Entry>& tmp, std::vector<std::uint32_t>& count) {
    constexpr std::uint32_t kDigitBits = 11, kDigits = 1u << kDigitBits;
    std::size_t n = 0;
    std::vector<std::size_t> begin(blocks.size() + 1, 0);
    for (std::size_t b = 0; b < blocks.size(); ++b) begin[b + 1] = n += blocks[b].size();
    out.resize(n);
    const std::uint32_t keyBits = bitsFor(keySpace);
    if (keySpace <= kCountingSortKeys) {
        // One counting sort straight from the blocks: per part (a run of blocks) a count per key,
        // offsets key-major then part (stable), one scatter.
        const std::size_t keys = std::size_t(keySpace);
        const std::size_t parts = std::max<std::size_t>(1, std::min<std::size_t>(blocks.size(), threads));
        count.assign(parts * keys, 0);
        auto partBlocks = [&](std::size_t p) { return std::pair{blocks.size() * p / parts, blocks.size() * (p + 1) / parts}; };
        detail::parallelBlocks(parts, parts, threads, [&](std::size_t, std::size_t, std::size_t p) {
            std::uint32_t* c = &count[p * keys];
            const auto [b0, b1] = partBlocks(p);
            for (std::size_t b = b0; b < b1; ++b)
                for (const Entry& e : blocks[b]) ++c[e.keyTri >> triBits];
        });
        std::uint32_t sum = 0;
        for (std::size_t k = 0; k < keys; ++k)
            for (std::size_t p = 0; p < parts; ++p) {
                const std::uint32_t c = count[p * keys + k];
                count[p * keys + k] = sum;
                sum += c;
            }
        detail::parallelBlocks(parts, parts, threads, [&](std::size_t, std::size_t, std::size_t p) {
            std::uint32_t* c = &count[p * keys];
            const auto [b0, b1] = partBlocks(p);
            for (std::size_t b = b0; b < b1; ++b)
                for (const Entry& e : blocks[b]) out[c[e.keyTri >> triBits]++] = e;
        });
        return;
    }
    tmp.resize(n);
    // Gather the blocks into `out` (in parallel), then sort out <-> tmp.
    detail::parallelBlocks(blocks.size(), blocks.size(), threads, [&](std::size_t, std::size_t, std::size_t b) {
        std::copy(blocks[b].begin(), blocks[b].end(), out.begin() + std::ptrdiff_t(begin[b]));
    });
    const std::size_t parts = std::max<std::size_t>(1, std::min<std::size_t>(n / 16384, 2 * std::size_t(threads)));
    count.resize(parts * kDigits);
    for (std::uint32_t shift = triBits; shift < triBits + keyBits; shift += kDigitBits) {
        std::fill(count.begin(), count.end(), 0);
        detail::parallelBlocks(n, parts, threads, [&](std::size_t lo, std::size_t hi, std::size_t p) {
            std::uint32_t* c = &count[p * kDigits];
            for (std::size_t e = lo; e < hi; ++e) ++c[out[e].keyTri >> shift & (kDigits - 1)];
        });
        // Exclusive offsets, digit-major then part: stable.
        std::uint32_t sum = 0;
        bool moves = true;
        for (std::uint32_t d = 0; d < kDigits; ++d) {
            const std::uint32_t first = sum;
            for (std::size_t p = 0; p < parts; ++p) {
                const std::uint32_t c = count[p * kDigits + d];
                count[p * kDigits + d] = sum;
                sum += c;
            }
            if (sum - first == n) moves = false;
        }
        if (!moves) continue;  // one digit value holds every entry: nothing moves
        detail::parallelBlocks(n, parts, threads, [&](std::size_t lo, std::size_t hi, std::size_t p) {
            std::uint32_t* c = &count[p * kDigits];
            for (std::size_t e = lo; e < hi; ++e) tmp[c[out[e].keyTri >> shift & (kDigits - 1)]++] = out[e];
        });
        out.swap(tmp);
    }
}

}  // namespace

Status stageCoarse(const FrameTriangles& tris, const GridDesc& grid, unsigned threads, CoarseEntries& out,
                   const std::uint32_t* frameIndex, std::uint64_t frameTriangles) {
    const std::size_t n = tris.records.size();
    if (!frameIndex) frameTriangles = n;
    const std::size_t blocks = std::max<std::size_t>(1, std::min<std::size_t>(n / 256, 64));

    const CellKeys keys(grid.dims);
    const std::uint64_t keySpace = layout::bvxKeySpace(grid.dims);
    const std::uint32_t keyBits = bitsFor(keySpace);
    out.triBits = keyBits <= 32 ? 32 : std::max<std::uint32_t>(1, bitsFor(frameTriangles));
    if (keyBits + out.triBits > 64)
        return Status(ErrorCode::OutOfMemory, "coarse stage: the grid's 2^" + std::to_string(keyBits) + " cell keys and " +
                                                  std::to_string(frameTriangles) +
                                                  " triangles need more than 64 bits per entry; use a coarser cell");
    // Each block rasterizes a contiguous triangle range, in triangle order.
    out.blocks.resize(blocks);
    std::vector<std::uint64_t> outside(blocks, 0);
    detail::parallelBlocks(n, blocks, threads, [&](std::size_t lo, std::size_t hi, std::size_t b) {
        TriangleCells cells(grid, keys, out.triBits);
        // A local vector (its header on this thread's stack: no false sharing with the other
        // blocks' headers), swapped with the kept one to reuse its capacity.
        std::vector<Entry> v;
        v.swap(out.blocks[b]);
        v.clear();
        std::uint64_t missed = 0;
        detail::SnappedTri scratch[7];
        for (std::size_t t = lo; t < hi; ++t) {
            const std::size_t before = v.size();
            const std::span<const detail::SnappedTri> pieces = tris.piecesOf(t, scratch);
            if (!pieces.empty()) cells.collect(pieces, frameIndex ? frameIndex[t] : std::uint32_t(t), v);
            if (v.size() == before && !tris.rejectedFlag[t]) ++missed;
        }
        outside[b] = missed;
        out.blocks[b].swap(v);
    });
    out.blocks.resize(blocks);

    std::uint64_t entries = 0;
    for (const auto& v : out.blocks) entries += v.size();
    if (entries > 0xFFFFFFFFull)
        return Status(ErrorCode::OutOfMemory, "coarse stage: " + std::to_string(entries) + " cell entries exceed 2^32-1");
    sortByKey(out.blocks, keySpace, out.triBits, threads, out.sorted, out.scratch, out.counts);
    out.outside = 0;
    for (auto o : outside) out.outside += o;
    return Status::ok();
}

}  // namespace bvx::cpu
