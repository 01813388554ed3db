#include "cpu/static_layer.h"

#include <algorithm>
#include <cstring>

#include "core/grid_scan.h"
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
    mGrid = grid;
    mEntriesValid = true;
    ++builds;
    return Status::ok();
}

void stageMerge(const CoarseEntries& a, const CoarseEntries& b, unsigned threads, CoarseEntries& out) {
    const std::vector<CoarseEntry>& x = a.sorted;
    const std::vector<CoarseEntry>& y = b.sorted;
    const std::size_t n = x.size() + y.size();
    out.sorted.resize(n);
    out.triBits = a.triBits;
    out.outside = a.outside + b.outside;
    // keyTri is unique in a frame (one entry per cell and triangle): the first k outputs are x[0, i) and
    // y[0, k - i) for the one i with x[i - 1] < y[k - i] and y[k - i - 1] < x[i] (merge path), so
    // the output splits into parts merged on their own.
    auto coRank = [&](std::size_t k) {
        std::size_t lo = k > y.size() ? k - y.size() : 0, hi = std::min(k, x.size());
        while (lo < hi) {
            const std::size_t i = (lo + hi) / 2;  // x[0, i) taken: too few when x[i] < y[k - i - 1]
            if (x[i].keyTri < y[k - i - 1].keyTri)
                lo = i + 1;
            else
                hi = i;
        }
        return lo;
    };
    const std::size_t parts = std::max<std::size_t>(1, std::min<std::size_t>(n / 65536, 16));
    detail::parallelBlocks(n, parts, threads, [&](std::size_t k0, std::size_t k1, std::size_t) {
        const std::size_t i0 = coRank(k0), i1 = coRank(k1);
        auto less = [](const CoarseEntry& p, const CoarseEntry& q) { return p.keyTri < q.keyTri; };
        std::merge(x.begin() + std::ptrdiff_t(i0), x.begin() + std::ptrdiff_t(i1), y.begin() + std::ptrdiff_t(k0 - i0),
                   y.begin() + std::ptrdiff_t(k1 - i1), out.sorted.begin() + std::ptrdiff_t(k0), less);
    });
}

}  // namespace bvx::cpu
