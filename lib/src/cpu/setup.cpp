#include <limits>
#include <string>

#include "core/gather.h"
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
    r.v0 = r.e1 = r.e2 = glm::vec3(nan);
    r.meshId = m.meshId;
    r.primId = std::uint32_t(t);
    r.instanceId = m.instanceId;
    return r;
}

}  // namespace bvx::detail

namespace bvx::cpu {

Status stageSetup(std::span<const MeshView> meshes, const GridDesc& grid, FrameTriangles& out) {
    out = FrameTriangles{};
    if (Status s = detail::checkMeshViews(meshes, out.input); !s) return s;
    out.records.reserve(out.input);
    out.pieces.reserve(out.input);
    out.pieceBegin.reserve(out.input + 1);
    const detail::SnapParams sp = detail::snapParams(grid);
    return detail::forEachTriangle(meshes, [&](const glm::vec3 p[3], const MeshView& m, std::size_t t, bool finite) {
        if (!finite) {
            ++out.rejected;
            out.records.push_back(detail::rejectedRecord(m, t));
            out.rejectedFlag.push_back(1);
            out.pieceBegin.push_back(std::uint32_t(out.pieces.size()));
            return;
        }
        out.rejectedFlag.push_back(0);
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
    });
}

}  // namespace bvx::cpu
