#include "cpu/static_layer.h"

#include <algorithm>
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
    mGrid = grid;
    mEntriesValid = true;
    ++builds;
    return Status::ok();
}

namespace {

// Appends bricks [b0, b1) of `m` to `out`, their offsets moved to out's lists.
void appendRun(const Brickmap& m, std::size_t b0, std::size_t b1, Brickmap& out) {
    if (b0 >= b1) return;
    out.brickCell.insert(out.brickCell.end(), m.brickCell.begin() + std::ptrdiff_t(b0), m.brickCell.begin() + std::ptrdiff_t(b1));
    out.brickMask.insert(out.brickMask.end(), m.brickMask.begin() + std::ptrdiff_t(b0), m.brickMask.begin() + std::ptrdiff_t(b1));
    const std::uint32_t e0 = m.cellTriBegin[b0], e1 = m.cellTriBegin[b1];
    const std::uint32_t de = std::uint32_t(out.cellTris.size()) - e0;
    for (std::size_t b = b0; b < b1; ++b) out.cellTriBegin.push_back(m.cellTriBegin[b] + de);
    out.cellTris.insert(out.cellTris.end(), m.cellTris.begin() + e0, m.cellTris.begin() + e1);
    const std::uint32_t s0 = m.brickSubBegin[b0], s1 = m.brickSubBegin[b1];
    const std::uint32_t ds = std::uint32_t(out.subTriBegin.size()) - s0;
    for (std::size_t b = b0; b < b1; ++b) out.brickSubBegin.push_back(m.brickSubBegin[b] + ds);
    const std::uint32_t t0 = m.subTriBegin[s0], t1 = m.subTriBegin[s1];
    const std::uint32_t dt = std::uint32_t(out.brickTris.size()) - t0;
    for (std::uint32_t s = s0; s < s1; ++s) out.subTriBegin.push_back(m.subTriBegin[s] + dt);
    out.brickTris.insert(out.brickTris.end(), m.brickTris.begin() + t0, m.brickTris.begin() + t1);
}

// Appends the brick both maps have (a's brick i, b's brick j): the lists merged by triangle.
void appendBoth(const Brickmap& a, std::size_t i, const Brickmap& b, std::size_t j, Brickmap& out) {
    out.brickCell.push_back(a.brickCell[i]);
    const std::uint64_t ma = a.brickMask[i], mb = b.brickMask[j];
    out.brickMask.push_back(ma | mb);
    out.cellTriBegin.push_back(std::uint32_t(out.cellTris.size()));
    std::merge(a.cellTris.begin() + a.cellTriBegin[i], a.cellTris.begin() + a.cellTriBegin[i + 1], b.cellTris.begin() + b.cellTriBegin[j],
               b.cellTris.begin() + b.cellTriBegin[j + 1], std::back_inserter(out.cellTris));
    out.brickSubBegin.push_back(std::uint32_t(out.subTriBegin.size()));
    std::uint32_t ra = a.brickSubBegin[i], rb = b.brickSubBegin[j];  // the next occupied sub-cell of each
    for (std::uint64_t m = ma | mb; m; m &= m - 1) {
        const std::uint64_t bit = m & (~m + 1);
        out.subTriBegin.push_back(std::uint32_t(out.brickTris.size()));
        const std::uint32_t* pa = a.brickTris.data() + (ma & bit ? a.subTriBegin[ra] : 0);
        const std::uint32_t* ea = ma & bit ? a.brickTris.data() + a.subTriBegin[ra + 1] : pa;
        const std::uint32_t* pb = b.brickTris.data() + (mb & bit ? b.subTriBegin[rb] : 0);
        const std::uint32_t* eb = mb & bit ? b.brickTris.data() + b.subTriBegin[rb + 1] : pb;
        std::merge(pa, ea, pb, eb, std::back_inserter(out.brickTris));
        ra += (ma & bit) != 0;
        rb += (mb & bit) != 0;
    }
}

}  // namespace

void stageMerge(const Brickmap& a, std::span<const std::uint64_t> ak, const Brickmap& b, std::span<const std::uint64_t> bk,
                Brickmap& out) {
    out.brickCell.clear();
    out.brickMask.clear();
    out.cellTriBegin.clear();
    out.cellTris.clear();
    out.brickSubBegin.clear();
    out.subTriBegin.clear();
    out.brickTris.clear();
    out.brickCell.reserve(ak.size() + bk.size());
    out.brickMask.reserve(ak.size() + bk.size());
    out.cellTriBegin.reserve(ak.size() + bk.size() + 1);
    out.brickSubBegin.reserve(ak.size() + bk.size() + 1);
    out.cellTris.reserve(a.cellTris.size() + b.cellTris.size());
    out.subTriBegin.reserve(a.subTriBegin.size() + b.subTriBegin.size());
    out.brickTris.reserve(a.brickTris.size() + b.brickTris.size());
    std::vector<std::uint64_t> keys;
    keys.reserve(ak.size() + bk.size());
    std::size_t i = 0, j = 0;
    while (i < ak.size() || j < bk.size()) {
        if (j == bk.size() || (i < ak.size() && ak[i] < bk[j])) {  // a run of a's bricks before b's next
            const std::size_t i1 = j == bk.size() ? ak.size() : std::size_t(std::lower_bound(ak.begin() + std::ptrdiff_t(i), ak.end(), bk[j]) - ak.begin());
            appendRun(a, i, i1, out);
            keys.insert(keys.end(), ak.begin() + std::ptrdiff_t(i), ak.begin() + std::ptrdiff_t(i1));
            i = i1;
        } else if (i == ak.size() || bk[j] < ak[i]) {
            const std::size_t j1 = i == ak.size() ? bk.size() : std::size_t(std::lower_bound(bk.begin() + std::ptrdiff_t(j), bk.end(), ak[i]) - bk.begin());
            appendRun(b, j, j1, out);
            keys.insert(keys.end(), bk.begin() + std::ptrdiff_t(j), bk.begin() + std::ptrdiff_t(j1));
            j = j1;
        } else {
            appendBoth(a, i, b, j, out);
            keys.push_back(ak[i]);
            ++i;
            ++j;
        }
    }
    out.cellTriBegin.push_back(std::uint32_t(out.cellTris.size()));
    out.brickSubBegin.push_back(std::uint32_t(out.subTriBegin.size()));
    out.subTriBegin.push_back(std::uint32_t(out.brickTris.size()));
    detail::buildTree(out.grid, keys, out.topNodes, out.nodes);
}

}  // namespace bvx::cpu
