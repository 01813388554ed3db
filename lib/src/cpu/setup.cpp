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
    out.pieceBegin.resize(n + 1);  // piece counts first (at t + 1), then their prefix sums
    // Snapped against the frame's anchor (the origin itself unless the grid is world-anchored).
    const detail::SnapParams sp = detail::snapParamsAnchored(grid, frame.anchor, frame.anchorCells);
    // Contiguous blocks of triangles in parallel; pieces are joined in block order, so the result
    // does not depend on the thread count. An index error reports the first bad triangle.
    const std::size_t blocks = std::max<std::size_t>(1, std::min<std::size_t>(n / 4096, 64));
    // Pieces lie in the clip box: when it is no wider than kMaxPieceExtent, none can be too large.
    bool clipBoxFits = true;
    for (int i = 0; i < 3; ++i) clipBoxFits = clipBoxFits && sp.clipHi[i] - sp.clipLo <= detail::kMaxPieceExtent;
    struct Block {
        std::uint64_t rejected = 0, clipped = 0;
        Status error, tooLarge;
    };
    std::vector<Block> part(blocks);
    out.blockPieces.resize(blocks);
    detail::parallelBlocks(n, blocks, threads, [&](std::size_t lo, std::size_t hi, std::size_t b) {
        Block blk;  // local, as the pieces' vector header: no false sharing between blocks
        std::vector<detail::SnappedTri> pieces;
        pieces.swap(out.blockPieces[b]);
        pieces.clear();
        std::size_t g = lo;  // frame index of the triangle being visited
        blk.error = detail::forEachTriangleIn(meshes, lo, hi, [&](const glm::vec3 p[3], const MeshView& m, std::size_t t, bool finite) {
            if (!finite) {
                ++blk.rejected;
                out.records[g] = detail::rejectedRecord(m, t);
                out.rejectedFlag[g] = 1;
                out.pieceBegin[++g] = 0;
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
            const std::size_t before = pieces.size();
            if (detail::snapTriangle(sp, p, pieces) == detail::SnapOutcome::Clipped) ++blk.clipped;
            for (std::size_t k = before; k < pieces.size() && blk.tooLarge && !clipBoxFits; ++k)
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
            out.pieceBegin[++g] = std::uint32_t(pieces.size() - before);
        });
        part[b] = std::move(blk);
        out.blockPieces[b].swap(pieces);
    });
    for (const Block& blk : part)
        if (!blk.error) return blk.error;
    for (const Block& blk : part)
        if (!blk.tooLarge) return blk.tooLarge;
    std::size_t total = 0;
    for (std::size_t b = 0; b < blocks; ++b) {
        out.rejected += part[b].rejected;
        out.clipped += part[b].clipped;
        total += out.blockPieces[b].size();
    }
    if (total > 0xFFFFFFFFull)
        return Status(ErrorCode::OutOfMemory, "setup stage: " + std::to_string(total) + " triangle pieces exceed 2^32-1");
    // Each block copies its pieces to its offset and turns its counts into offsets, in parallel.
    std::vector<std::size_t> offset(blocks + 1, 0);
    for (std::size_t b = 0; b < blocks; ++b) offset[b + 1] = offset[b] + out.blockPieces[b].size();
    out.pieces.resize(total);
    out.pieceBegin[0] = 0;
    detail::parallelBlocks(n, blocks, threads, [&](std::size_t lo, std::size_t hi, std::size_t b) {
        const auto& v = out.blockPieces[b];
        std::copy(v.begin(), v.end(), out.pieces.begin() + std::ptrdiff_t(offset[b]));
        std::uint32_t sum = std::uint32_t(offset[b]);
        for (std::size_t t = lo; t < hi; ++t) out.pieceBegin[t + 1] = sum += out.pieceBegin[t + 1];
    });
    return Status::ok();
}

}  // namespace bvx::cpu
