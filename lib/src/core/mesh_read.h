// Reading a caller's MeshView (strided positions, 16/32-bit or implicit indices).
#pragma once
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

inline std::uint32_t readIndex(const MeshView& m, std::size_t tri, int corner) {
    if (m.indexType == IndexType::None) return std::uint32_t(3 * tri + corner);
    const std::size_t size = m.indexType == IndexType::U16 ? 2 : 4;
    const std::size_t stride = m.indexStride ? m.indexStride : 3 * size;
    const char* p = static_cast<const char*>(m.indices) + tri * stride + corner * size;
    if (size == 2) {
        std::uint16_t v;
        std::memcpy(&v, p, 2);
        return v;
    }
    std::uint32_t v;
    std::memcpy(&v, p, 4);
    return v;
}

}  // namespace bvx::detail
