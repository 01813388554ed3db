// Walking the caller's meshes triangle by triangle: shared by the CPU `setup` stage and the
// Vulkan backend's upload, so both accept, reject and number triangles identically.
#pragma once
#include <algorithm>
#include <cmath>
#include <span>
#include <string>

#include "brickvox/mesh.h"
#include "brickvox/status.h"
#include "brickvox/layout.h"
#include "core/mesh_read.h"

namespace bvx::detail {

Status checkMeshViews(std::span<const MeshView> meshes, std::uint64_t& totalTriangles);

// The record of a rejected triangle: all coordinates a canonical quiet NaN (same bits on CPU and GPU).
TriRecord rejectedRecord(const MeshView& m, std::size_t t);

// Calls fn(p[3], mesh, triangleIndex, finite) for every triangle in mesh order; `finite` is false
// when a coordinate is NaN or infinite (such triangles are rejected: kept in the triangle records
// so that ids stay the input order, listed in no cell). Fails, naming mesh, triangle and index, on
// an index >= vertexCount. Precondition: checkMeshViews() passed.
// The same for the triangles whose frame index (mesh by mesh, in order) lies in [lo, hi).
template <typename Fn>
Status forEachTriangleIn(std::span<const MeshView> meshes, std::uint64_t lo, std::uint64_t hi, Fn&& fn) {
    std::uint64_t base = 0;
    for (std::size_t k = 0; k < meshes.size() && base < hi; base += meshes[k].triangleCount, ++k) {
        const MeshView& m = meshes[k];
        if (base + m.triangleCount <= lo) continue;
        const std::size_t first = lo > base ? std::size_t(lo - base) : 0;
        const std::size_t last = std::size_t(std::min<std::uint64_t>(m.triangleCount, hi - base));
        for (std::size_t t = first; t < last; ++t) {
            glm::vec3 p[3];
            bool finite = true;
            for (int c = 0; c < 3; ++c) {
                const std::uint32_t idx = readIndex(m, t, c);
                if (idx >= m.vertexCount)
                    return Status(ErrorCode::InvalidArgument, "mesh " + std::to_string(k) + " triangle " + std::to_string(t) +
                                                                  ": index " + std::to_string(idx) + " out of range (vertexCount " +
                                                                  std::to_string(m.vertexCount) + ")");
                p[c] = readPosition(m, idx);
                finite = finite && std::isfinite(p[c].x) && std::isfinite(p[c].y) && std::isfinite(p[c].z);
            }
            fn(p, m, t, finite);
        }
    }
    return Status::ok();
}

template <typename Fn>
Status forEachTriangle(std::span<const MeshView> meshes, Fn&& fn) {
    return forEachTriangleIn(meshes, 0, ~std::uint64_t(0), fn);
}


}  // namespace bvx::detail
