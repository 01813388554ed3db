#include <algorithm>
#include <limits>
#include <string>

#include "core/gather.h"
#include "core/parallel.h"
#include "core/snap.h"
#include "cpu/stages.h"

namespace bvx::detail {

Status checkMeshViews(std::span<const MeshView> meshes, std::uint64_t& total) {
    total = 0;
    for (std::size_t k = 0; k < meshes.size(); ++k) {
        const MeshView& m = meshes[k];
        auto bad = [&](const std::string& what) {
            return Status(ErrorCode::InvalidArgument, "mesh " + std::to_string(k) + ": " + what);
        };
        total += m.triangleCount;
        if (m.triangleCount == 0) continue;
        if (!m.positions && m.vertexCount) return bad("positions is null");
        if (m.positionStride < 3 * sizeof(float)) return bad("positionStride " + std::to_string(m.positionStride) + " < 12");
        if (m.indexType != IndexType::None && !m.indices) return bad("indices is null");
        if (m.indexType == IndexType::None && m.triangleCount > m.vertexCount / 3)
            return bad(std::to_string(m.triangleCount) + " non-indexed triangles need " + std::to_string(3 * m.triangleCount) +
                       " vertices, vertexCount is " + std::to_string(m.vertexCount));
    }
    if (total >= 0xFFFFFFFFull)
        return Status(ErrorCode::InvalidArgument, "frame has " + std::to_string(total) + " triangles; the limit is 2^32-1");
    return Status::ok();
}

TriRecord rejectedRecord(const MeshView& m, std::size_t t) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    TriRecord r;
    r.v0 = r.v1 = r.v2 = glm::vec3(nan);
    r.meshId = m.meshId;
    r.primId = std::uint32_t(t);
    r.instanceId = m.instanceId;
    return r;
}

}  // namespace bvx::detail

namespace bvx::cpu {

Status stageSetup(std::span<const MeshView> meshes, const bvx::FrameGrid& frame, unsigned threads, FrameTriangles& out) {
    const GridDesc& grid = frame.grid;
    // Reset in place: the vectors keep their capacity from the previous frame (no page faults).
    out.input = out.rejected = out.clipped = 0;
    if (Status s = detail::checkMeshViews(meshes, out.input); !s) return s;
    const std::uint64_t n = out.input;
    out.records.resize(n);
    out.rejectedFlag.resize(n);
    out.pieces.resize(n);
    out.pieceCount.resize(n);
    out.extraBegin.resize(n);
    // Snapped against the frame's anchor (the origin itself unless the grid is world-anchored).
    const detail::SnapParams sp = detail::snapParamsAnchored(grid, frame.anchor, frame.anchorCells);
    // Contiguous blocks of triangles in parallel, each writing its triangles' slots; the clipped
    // triangles' extra pieces are joined in block order, so the result does not depend on the
    // thread count. An index error reports the first bad triangle.
    const std::size_t blocks = std::max<std::size_t>(1, std::min<std::size_t>(n / 4096, 64));
    // Pieces lie in the clip box: when it is no wider than kMaxPieceExtent, none can be too large.
    bool clipBoxFits = true;
    for (int i = 0; i < 3; ++i) clipBoxFits = clipBoxFits && sp.clipHi[i] - sp.clipLo <= detail::kMaxPieceExtent;
    struct Block {
        std::uint64_t rejected = 0, clipped = 0;
        Status error, tooLarge;
    };
    std::vector<Block> part(blocks);
    out.blockExtra.resize(blocks);
    out.blockClipped.resize(blocks);
    detail::parallelBlocks(n, blocks, threads, [&](std::size_t lo, std::size_t hi, std::size_t b) {
        Block blk;  // local, as the vectors' headers: no false sharing between blocks
        std::vector<detail::SnappedTri> extra, pieces;
        std::vector<std::uint32_t> clipped;
        extra.swap(out.blockExtra[b]);
        clipped.swap(out.blockClipped[b]);
        extra.clear();
        clipped.clear();
        pieces.reserve(8);
        std::size_t g = lo;  // frame index of the triangle being visited
        blk.error = detail::forEachTriangleIn(meshes, lo, hi, [&](const glm::vec3 p[3], const MeshView& m, std::size_t t, bool finite) {
            if (!finite) {
                ++blk.rejected;
                out.records[g] = detail::rejectedRecord(m, t);
                out.rejectedFlag[g] = 1;
                out.pieceCount[g++] = 0;
                return;
            }
            TriRecord& r = out.records[g];
            r.v0 = p[0];
            r.v1 = p[1];
            r.v2 = p[2];
            r.meshId = m.meshId;
            r.primId = std::uint32_t(t);
            r.instanceId = m.instanceId;
            out.rejectedFlag[g] = 0;
            pieces.clear();
            if (detail::snapTriangle(sp, p, pieces) == detail::SnapOutcome::Clipped) ++blk.clipped;
            for (std::size_t k = 0; k < pieces.size() && blk.tooLarge && !clipBoxFits; ++k)
                for (int i = 0; i < 3; ++i) {
                    const auto& v = pieces[k].v;
                    const detail::i64 extent = std::max({v[0][i], v[1][i], v[2][i]}) - std::min({v[0][i], v[1][i], v[2][i]});
                    if (extent > detail::kMaxPieceExtent && blk.tooLarge)
                        blk.tooLarge = Status(ErrorCode::InvalidArgument,
                                           "mesh " + std::to_string(m.meshId) + " triangle " + std::to_string(t) + " spans " +
                                               std::to_string(extent / layout::BVX_LATTICE) + " sub-cells along axis " +
                                               std::to_string(i) + "; at most " +
                                               std::to_string(detail::kMaxPieceExtent / layout::BVX_LATTICE) +
                                               " in one piece (use coarser sub-cells)");
                }
            out.pieceCount[g] = std::uint8_t(pieces.size());
            if (!pieces.empty()) out.pieces[g] = pieces[0];
            if (pieces.size() > 1) {
                out.extraBegin[g] = std::uint32_t(extra.size());  // block-relative until the join below
                clipped.push_back(std::uint32_t(g));
                extra.insert(extra.end(), pieces.begin() + 1, pieces.end());
            }
            ++g;
        });
        part[b] = std::move(blk);
        out.blockExtra[b].swap(extra);
        out.blockClipped[b].swap(clipped);
    });
    for (const Block& blk : part)
        if (!blk.error) return blk.error;
    for (const Block& blk : part)
        if (!blk.tooLarge) return blk.tooLarge;
    std::size_t total = n;
    for (std::size_t b = 0; b < blocks; ++b) {
        out.rejected += part[b].rejected;
        out.clipped += part[b].clipped;
        total += out.blockExtra[b].size();
    }
    if (total > 0xFFFFFFFFull)
        return Status(ErrorCode::OutOfMemory, "setup stage: " + std::to_string(total) + " triangle pieces exceed 2^32-1");
    // The extra pieces (clipped triangles only: few) joined in block order, their offsets made global.
    out.extra.clear();
    for (std::size_t b = 0; b < blocks; ++b) {
        const std::uint32_t base = std::uint32_t(out.extra.size());
        for (std::uint32_t t : out.blockClipped[b]) out.extraBegin[t] += base;
        out.extra.insert(out.extra.end(), out.blockExtra[b].begin(), out.blockExtra[b].end());
    }
    return Status::ok();
}

}  // namespace bvx::cpu
