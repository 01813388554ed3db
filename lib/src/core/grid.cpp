#include <algorithm>
#include <cmath>
#include <string>

#include <glm/common.hpp>

#include "brickvox/grid.h"
#include "core/mesh_read.h"

namespace bvx {

void Bounds::extend(const glm::vec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
}

Bounds computeBounds(std::span<const MeshView> meshes) {
    Bounds b;
    for (const MeshView& m : meshes) {
        if (!m.positions) continue;
        for (std::size_t t = 0; t < m.triangleCount; ++t) {
            glm::vec3 p[3];
            bool ok = true;
            for (int c = 0; c < 3; ++c) {
                std::uint32_t i = detail::readIndex(m, t, c);
                if (i >= m.vertexCount) {
                    ok = false;
                    break;
                }
                p[c] = detail::readPosition(m, i);
                ok = ok && std::isfinite(p[c].x) && std::isfinite(p[c].y) && std::isfinite(p[c].z);
            }
            if (ok)
                for (const auto& q : p) b.extend(q);
        }
    }
    return b;
}

Status validateGrid(const GridDesc& g) {
    auto bad = [](const std::string& s) { return Status(ErrorCode::InvalidArgument, "grid: " + s); };
    if (!std::isfinite(g.origin.x) || !std::isfinite(g.origin.y) || !std::isfinite(g.origin.z))
        return bad("origin is not finite");
    if (!(g.cellSize > 0) || !std::isfinite(g.cellSize)) return bad("cellSize must be positive and finite");
    const std::uint32_t maxDim = layout::BVX_MAX_SUBCELLS_PER_AXIS / kBrickDim;
    for (int i = 0; i < 3; ++i)
        if (g.dims[i] < 1 || g.dims[i] > maxDim)
            return bad("dims " + std::to_string(g.dims.x) + "x" + std::to_string(g.dims.y) + "x" + std::to_string(g.dims.z) +
                       ": each must be 1.." + std::to_string(maxDim) + " coarse cells");
    if (cellCount(g) > kMaxCells)
        return bad(std::to_string(cellCount(g)) + " coarse cells exceed the limit of " + std::to_string(kMaxCells));
    // The lattice must resolve the origin: snapping subtracts it in float.
    const float scale = float(4.0 * layout::BVX_LATTICE / g.cellSize);
    if (!std::isfinite(scale)) return bad("cellSize too small");
    return Status::ok();
}

Result<GridDesc> fitGrid(const Bounds& b, std::uint32_t resolution) {
    const std::uint32_t maxRes = layout::BVX_MAX_SUBCELLS_PER_AXIS;
    if (resolution < kBrickDim || resolution > maxRes)
        return Status(ErrorCode::InvalidArgument, "resolution " + std::to_string(resolution) + " is out of range: it must be " +
                                                      std::to_string(kBrickDim) + ".." + std::to_string(maxRes) +
                                                      " sub-cells along the longest axis");
    resolution = (resolution + kBrickDim - 1) / kBrickDim * kBrickDim;
    GridDesc g{};
    if (b.empty()) {
        g.origin = glm::vec3(0.0f);
        g.cellSize = 1.0f;
        g.dims = glm::uvec3(1);
        return g;
    }
    const glm::dvec3 lo(b.lo), hi(b.hi), ext = hi - lo;
    double e = std::max({ext.x, ext.y, ext.z});
    if (!std::isfinite(e)) return Status(ErrorCode::InvalidArgument, "scene bounds are not finite");
    if (e <= 0) e = std::max({1e-3, std::abs(lo.x), std::abs(lo.y), std::abs(lo.z)}) * 1e-3;
    // resolution sub-cells cover the extent plus half a sub-cell of padding on each side.
    const double h = e / double(resolution - 1);
    const double cell = h * kBrickDim;
    const glm::dvec3 center = 0.5 * (lo + hi);
    for (int i = 0; i < 3; ++i) {
        g.dims[i] = std::max(1u, std::uint32_t(std::ceil((ext[i] + h) / cell - 1e-9)));
        g.origin[i] = float(center[i] - 0.5 * g.dims[i] * cell);
    }
    g.cellSize = float(cell);
    if (Status s = validateGrid(g); !s) return s;
    return g;
}

Result<GridDesc> resolveGrid(const GridSpec& spec, std::span<const MeshView> meshes) {
    if (!spec.fitted) {
        if (Status s = validateGrid(spec.explicitGrid); !s) return s;
        return spec.explicitGrid;
    }
    return fitGrid(computeBounds(meshes), spec.resolution);
}

}  // namespace bvx
