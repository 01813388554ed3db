// Reading a caller's MeshView (strided positions, 16/32-bit or implicit indices).
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>

#include <glm/vec3.hpp>

#include "brickvox/mesh.h"

namespace bvx::detail {

inline glm::vec3 readPosition(const MeshView& m, std::size_t i) {
    float p[3];
    std::memcpy(p, static_cast<const char*>(m.positions) + i * m.positionStride, sizeof p);
    return {p[0], p[1], p[2]};
}

inline bool finite(const glm::vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

// Calls fn(t, i0, i1, i2) for the triangles t in [first, last) of m with their three indices, in
// order, until fn returns false; returns false then. The index type is looked at once, not per
// corner (with this the bounds scan went from 224 to 173 instructions a triangle: callgrind, the crowd).
template <typename Fn>
bool forEachIndexTriple(const MeshView& m, std::size_t first, std::size_t last, Fn&& fn) {
    if (m.indexType == IndexType::None) {
        for (std::size_t t = first; t < last; ++t)
            if (!fn(t, std::uint32_t(3 * t), std::uint32_t(3 * t + 1), std::uint32_t(3 * t + 2))) return false;
        return true;
    }
    auto loop = [&]<typename Index>(Index) {
        const std::size_t stride = m.indexStride ? m.indexStride : 3 * sizeof(Index);
        const char* p = static_cast<const char*>(m.indices) + first * stride;
        for (std::size_t t = first; t < last; ++t, p += stride) {
            Index v[3];
            std::memcpy(v, p, sizeof v);
            if (!fn(t, std::uint32_t(v[0]), std::uint32_t(v[1]), std::uint32_t(v[2]))) return false;
        }
        return true;
    };
    return m.indexType == IndexType::U16 ? loop(std::uint16_t{}) : loop(std::uint32_t{});
}

}  // namespace bvx::detail
