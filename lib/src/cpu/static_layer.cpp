#include "cpu/static_layer.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <iterator>

#include "core/grid_scan.h"
#include "core/tree.h"
#include "core/parallel.h"

namespace bvx::cpu {

void FrameParts::split(std::span<const MeshView> meshes) {
    for (auto& v : views) v.clear();
    runs.clear();
    std::uint64_t first = 0, partSize[2] = {0, 0};
    for (const MeshView& m : meshes) {
        const int p = m.staticRevision != 0;
        if (m.triangleCount) {
            if (!runs.empty() && runs.back().isStatic == bool(p))
                runs.back().count += m.triangleCount;
            else
                runs.push_back({bool(p), first, m.triangleCount, partSize[p]});
            partSize[p] += m.triangleCount;
        }
        views[p].push_back(m);
        first += m.triangleCount;
    }
    triangles = first;
}

void FrameParts::indexPart(int part) {
    frameIndex[part].clear();
    for (const Run& r : runs)
        if (r.isStatic == bool(part))
            for (std::uint64_t t = 0; t < r.count; ++t) frameIndex[part].push_back(std::uint32_t(r.first + t));
}

bool StaticLayer::sameMeshes(std::span<const MeshView> meshes) const {
    if (meshes.size() != mKeys.size()) return false;
    for (std::size_t i = 0; i < meshes.size(); ++i) {
        const MeshView& m = meshes[i];
        const Key& k = mKeys[i];
        if ((m.staticRevision != 0) != k.isStatic || m.triangleCount != k.triangles) return false;
        if (!k.isStatic) continue;
        const MeshView& v = k.view;
        if (m.positions != v.positions || m.positionStride != v.positionStride || m.vertexCount != v.vertexCount ||
            m.indices != v.indices || m.indexType != v.indexType || m.indexStride != v.indexStride || m.meshId != v.meshId ||
            m.instanceId != v.instanceId || m.staticRevision != v.staticRevision)
            return false;
    }
    return true;
}

void StaticLayer::reset(std::span<const MeshView> meshes, const FrameParts& parts, unsigned threads, bool withEdges) {
    mKeys.clear();
    for (const MeshView& m : meshes) mKeys.push_back({m.staticRevision != 0, m.triangleCount, m});
    detail::scanFrame(parts.views[1], threads, bounds, withEdges ? &edges : nullptr);
    hasEdges = withEdges;
    mEntriesValid = false;
}

Status StaticLayer::ensureEntries(const FrameParts& parts, const FrameGrid& grid, unsigned threads) {
    const bool sameGrid = std::memcmp(&grid.grid, &mGrid.grid, sizeof grid.grid) == 0 && grid.anchor == mGrid.anchor &&
                          grid.anchorCells == mGrid.anchorCells;
    if (mEntriesValid && sameGrid) return Status::ok();
    mEntriesValid = false;
    if (Status s = stageSetup(parts.views[1], grid, threads, tris); !s) return s;
    if (Status s = stageCoarse(tris, grid.grid, threads, entries, parts.frameIndex[1].data(), parts.triangles); !s) return s;
    map.grid = grid.grid;
    stageBricks(entries, map, &keys);
    if (Status s = stageFine(entries, threads, map); !s) return s;
    // The map is what the frames merge: the entries and pieces go (the town: some 250 MB), their
    // counts stay.
    const std::uint64_t outside = entries.outside;
    entries = CoarseEntries{};
    entries.outside = outside;
    for (auto* v : {&tris.pieces, &tris.extra}) *v = {};
    tris.pieceCount = {};
    tris.rejectedFlag = {};
    tris.extraBegin = {};
    tris.blockExtra = {};
    tris.blockClipped = {};
    mGrid = grid;
    mEntriesValid = true;
    ++builds;
    return Status::ok();
}

namespace {

// One piece of the merged output: a run of bricks [b0, b1) of one map (kind 0: a, 1: b), or the brick
// both maps have (kind 2: a's b0, b's b1), and where its bricks, coarse entries, occupied sub-cells and
// sub-cell entries start in the output.
struct Segment {
    int kind;
    std::size_t b0, b1;
    std::size_t brick, cell, sub, tri;
};

constexpr std::size_t kRunBricks = 16384;  // longer runs are cut, so that the segments share out evenly

// Writes a run of `m`'s bricks at the segment's offsets.
void copyRun(const Brickmap& m, std::span<const std::uint64_t> mk, const Segment& g, Brickmap& out, std::vector<std::uint64_t>& keys) {
    const std::size_t n = g.b1 - g.b0;
    std::copy_n(m.brickCell.begin() + std::ptrdiff_t(g.b0), n, out.brickCell.begin() + std::ptrdiff_t(g.brick));
    std::copy_n(m.brickMask.begin() + std::ptrdiff_t(g.b0), n, out.brickMask.begin() + std::ptrdiff_t(g.brick));
    std::copy_n(mk.begin() + std::ptrdiff_t(g.b0), n, keys.begin() + std::ptrdiff_t(g.brick));
    const std::uint32_t e0 = m.cellTriBegin[g.b0], e1 = m.cellTriBegin[g.b1];
    const std::uint32_t de = std::uint32_t(g.cell) - e0;
    for (std::size_t k = 0; k < n; ++k) out.cellTriBegin[g.brick + k] = m.cellTriBegin[g.b0 + k] + de;
    std::copy(m.cellTris.begin() + e0, m.cellTris.begin() + e1, out.cellTris.begin() + std::ptrdiff_t(g.cell));
    const std::uint32_t s0 = m.brickSubBegin[g.b0], s1 = m.brickSubBegin[g.b1];
    const std::uint32_t ds = std::uint32_t(g.sub) - s0;
    for (std::size_t k = 0; k < n; ++k) out.brickSubBegin[g.brick + k] = m.brickSubBegin[g.b0 + k] + ds;
    const std::uint32_t t0 = m.subTriBegin[s0], t1 = m.subTriBegin[s1];
    const std::uint32_t dt = std::uint32_t(g.tri) - t0;
    for (std::uint32_t k = s0; k < s1; ++k) out.subTriBegin[g.sub + (k - s0)] = m.subTriBegin[k] + dt;
    std::copy(m.brickTris.begin() + t0, m.brickTris.begin() + t1, out.brickTris.begin() + std::ptrdiff_t(g.tri));
}

// Writes the brick both maps have (a's brick i, b's brick j): its lists merged by triangle.
void mergeBoth(const Brickmap& a, std::size_t i, const Brickmap& b, std::size_t j, std::uint64_t key, const Segment& g, Brickmap& out,
               std::vector<std::uint64_t>& keys) {
    out.brickCell[g.brick] = a.brickCell[i];
    keys[g.brick] = key;
    const std::uint64_t ma = a.brickMask[i], mb = b.brickMask[j];
    out.brickMask[g.brick] = ma | mb;
    out.cellTriBegin[g.brick] = std::uint32_t(g.cell);
    std::merge(a.cellTris.begin() + a.cellTriBegin[i], a.cellTris.begin() + a.cellTriBegin[i + 1], b.cellTris.begin() + b.cellTriBegin[j],
               b.cellTris.begin() + b.cellTriBegin[j + 1], out.cellTris.begin() + std::ptrdiff_t(g.cell));
    out.brickSubBegin[g.brick] = std::uint32_t(g.sub);
    std::uint32_t ra = a.brickSubBegin[i], rb = b.brickSubBegin[j];  // the next occupied sub-cell of each
    std::size_t sub = g.sub, tri = g.tri;
    for (std::uint64_t m = ma | mb; m; m &= m - 1) {
        const std::uint64_t bit = m & (~m + 1);
        out.subTriBegin[sub++] = std::uint32_t(tri);
        const std::uint32_t* pa = a.brickTris.data() + (ma & bit ? a.subTriBegin[ra] : 0);
        const std::uint32_t* ea = ma & bit ? a.brickTris.data() + a.subTriBegin[ra + 1] : pa;
        const std::uint32_t* pb = b.brickTris.data() + (mb & bit ? b.subTriBegin[rb] : 0);
        const std::uint32_t* eb = mb & bit ? b.brickTris.data() + b.subTriBegin[rb + 1] : pb;
        std::merge(pa, ea, pb, eb, out.brickTris.begin() + std::ptrdiff_t(tri));
        tri += std::size_t(ea - pa) + std::size_t(eb - pb);
        ra += (ma & bit) != 0;
        rb += (mb & bit) != 0;
    }
}

}  // namespace

void stageMerge(const Brickmap& a, std::span<const std::uint64_t> ak, const Brickmap& b, std::span<const std::uint64_t> bk,
                unsigned threads, Brickmap& out) {
    // Plan: the segments in key order with their output offsets (sizes from the CSR offsets).
    std::vector<Segment> plan;
    Segment at{0, 0, 0, 0, 0, 0, 0};
    auto addRun = [&](int kind, const Brickmap& m, std::size_t b0, std::size_t b1) {
        for (std::size_t c = b0; c < b1; c += kRunBricks) {
            const std::size_t c1 = std::min(b1, c + kRunBricks);
            Segment g = at;
            g.kind = kind;
            g.b0 = c;
            g.b1 = c1;
            plan.push_back(g);
            at.brick += c1 - c;
            at.cell += m.cellTriBegin[c1] - m.cellTriBegin[c];
            at.sub += m.brickSubBegin[c1] - m.brickSubBegin[c];
            at.tri += m.subTriBegin[m.brickSubBegin[c1]] - m.subTriBegin[m.brickSubBegin[c]];
        }
    };
    std::size_t i = 0, j = 0;
    while (i < ak.size() || j < bk.size()) {
        if (j == bk.size() || (i < ak.size() && ak[i] < bk[j])) {  // a run of a's bricks before b's next
            const std::size_t i1 = j == bk.size() ? ak.size() : std::size_t(std::lower_bound(ak.begin() + std::ptrdiff_t(i), ak.end(), bk[j]) - ak.begin());
            addRun(0, a, i, i1);
            i = i1;
        } else if (i == ak.size() || bk[j] < ak[i]) {
            const std::size_t j1 = i == ak.size() ? bk.size() : std::size_t(std::lower_bound(bk.begin() + std::ptrdiff_t(j), bk.end(), ak[i]) - bk.begin());
            addRun(1, b, j, j1);
            j = j1;
        } else {
            Segment g = at;
            g.kind = 2;
            g.b0 = i;
            g.b1 = j;
            plan.push_back(g);
            at.brick += 1;
            at.cell += (a.cellTriBegin[i + 1] - a.cellTriBegin[i]) + (b.cellTriBegin[j + 1] - b.cellTriBegin[j]);
            at.sub += std::size_t(std::popcount(a.brickMask[i] | b.brickMask[j]));
            at.tri += (a.subTriBegin[a.brickSubBegin[i + 1]] - a.subTriBegin[a.brickSubBegin[i]]) +
                      (b.subTriBegin[b.brickSubBegin[j + 1]] - b.subTriBegin[b.brickSubBegin[j]]);
            ++i;
            ++j;
        }
    }
    // Sized once (a frame like the last reuses the vectors' memory), then the segments in parallel.
    out.brickCell.resize(at.brick);
    out.brickMask.resize(at.brick);
    out.cellTriBegin.resize(at.brick + 1);
    out.brickSubBegin.resize(at.brick + 1);
    out.cellTris.resize(at.cell);
    out.subTriBegin.resize(at.sub + 1);
    out.brickTris.resize(at.tri);
    std::vector<std::uint64_t> keys(at.brick);
    const std::size_t blocks = std::max<std::size_t>(1, std::min<std::size_t>(plan.size(), 64));
    detail::parallelBlocks(plan.size(), blocks, threads, [&](std::size_t lo, std::size_t hi, std::size_t) {
        for (std::size_t s = lo; s < hi; ++s) {
            const Segment& g = plan[s];
            if (g.kind == 0) copyRun(a, ak, g, out, keys);
            else if (g.kind == 1) copyRun(b, bk, g, out, keys);
            else mergeBoth(a, g.b0, b, g.b1, ak[g.b0], g, out, keys);
        }
    });
    out.cellTriBegin[at.brick] = std::uint32_t(at.cell);
    out.brickSubBegin[at.brick] = std::uint32_t(at.sub);
    out.subTriBegin[at.sub] = std::uint32_t(at.tri);
    detail::buildTree(out.grid, keys, out.topNodes, out.nodes);
}

}  // namespace bvx::cpu
