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
        Status bad;
        const bool ok = forEachIndexTriple(m, first, last, [&](std::size_t t, std::uint32_t i0, std::uint32_t i1, std::uint32_t i2) {
            const std::uint32_t idx[3] = {i0, i1, i2};
            glm::vec3 p[3];
            bool finite = true;
            for (int c = 0; c < 3; ++c) {
                if (idx[c] >= m.vertexCount) {
                    bad = Status(ErrorCode::InvalidArgument, "mesh " + std::to_string(k) + " triangle " + std::to_string(t) + ": index " +
                                                                 std::to_string(idx[c]) + " out of range (vertexCount " +
                                                                 std::to_string(m.vertexCount) + ")");
                    return false;
                }
                p[c] = readPosition(m, idx[c]);
                finite = finite && detail::finite(p[c]);
            }
            fn(p, m, t, finite);
            return true;
        });
        if (!ok) return bad;
    }
    return Status::ok();
}

template <typename Fn>
Status forEachTriangle(std::span<const MeshView> meshes, Fn&& fn) {
    return forEachTriangleIn(meshes, 0, ~std::uint64_t(0), fn);
}


}  // namespace bvx::detail
