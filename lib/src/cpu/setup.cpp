#include <cmath>
#include <cstring>
#include <string>

#include "core/mesh_read.h"
#include "core/snap.h"
#include "cpu/stages.h"

namespace bvx::cpu {

namespace {
using detail::readIndex;
using detail::readPosition;

Status checkView(const MeshView& m, std::size_t k) {
    auto bad = [&](const std::string& what) {
        return Status(ErrorCode::InvalidArgument, "mesh " + std::to_string(k) + ": " + what);
    };
    if (m.triangleCount == 0) return Status::ok();
    if (!m.positions && m.vertexCount) return bad("positions is null");
    if (m.positionStride < 3 * sizeof(float)) return bad("positionStride " + std::to_string(m.positionStride) + " < 12");
    if (m.indexType != IndexType::None && !m.indices) return bad("indices is null");
    if (m.indexType == IndexType::None && m.triangleCount > m.vertexCount / 3)
        return bad(std::to_string(m.triangleCount) + " non-indexed triangles need " + std::to_string(3 * m.triangleCount) +
                   " vertices, vertexCount is " + std::to_string(m.vertexCount));
    return Status::ok();
}
}  // namespace

Status stageSetup(std::span<const MeshView> meshes, const GridDesc& grid, FrameTriangles& out) {
    out = FrameTriangles{};
    std::uint64_t total = 0;
    for (std::size_t k = 0; k < meshes.size(); ++k) {
        if (Status s = checkView(meshes[k], k); !s) return s;
        total += meshes[k].triangleCount;
    }
    if (total >= 0xFFFFFFFFull)
        return Status(ErrorCode::InvalidArgument, "frame has " + std::to_string(total) + " triangles; the limit is 2^32-1");
    out.input = total;
    out.records.reserve(total);
    out.pieces.reserve(total);
    out.pieceBegin.reserve(total + 1);
    const detail::SnapParams sp = detail::snapParams(grid);
    for (std::size_t k = 0; k < meshes.size(); ++k) {
        const MeshView& m = meshes[k];
        for (std::size_t t = 0; t < m.triangleCount; ++t) {
            glm::vec3 p[3];
            bool finite = true;
            for (int c = 0; c < 3; ++c) {
                std::uint32_t idx = readIndex(m, t, c);
                if (idx >= m.vertexCount)
                    return Status(ErrorCode::InvalidArgument,
                                  "mesh " + std::to_string(k) + " triangle " + std::to_string(t) + ": index " +
                                      std::to_string(idx) + " out of range (vertexCount " +
                                      std::to_string(m.vertexCount) + ")");
                p[c] = readPosition(m, idx);
                finite = finite && std::isfinite(p[c].x) && std::isfinite(p[c].y) && std::isfinite(p[c].z);
            }
            if (!finite) {
                ++out.rejected;
                continue;
            }
            TriRecord r;
            r.v0 = p[0];
            r.e1 = p[1] - p[0];
            r.e2 = p[2] - p[0];
            r.meshId = m.meshId;
            r.primId = std::uint32_t(t);
            r.instanceId = m.instanceId;
            out.records.push_back(r);
            if (detail::snapTriangle(sp, p, out.pieces) == detail::SnapOutcome::Clipped) ++out.clipped;
            out.pieceBegin.push_back(std::uint32_t(out.pieces.size()));
        }
    }
    return Status::ok();
}

}  // namespace bvx::cpu
