#include <bit>

#include "brickvox/brickmap.h"
#include "brickvox/builder.h"
#include "brickvox/mesh.h"
#include "brickvox/status.h"
#include "core/guard.h"

namespace bvx {

std::uint64_t Brickmap::occupiedSubCells() const {
    std::uint64_t n = 0;
    for (std::uint64_t m : brickMask) n += std::popcount(m);
    return n;
}

std::uint64_t Brickmap::byteSize() const {
    auto bytes = [](const auto& v) { return std::uint64_t(v.size()) * sizeof(v[0]); };
    return sizeof(GridDesc) + bytes(topNodes) + bytes(nodes) + bytes(cellTriBegin) + bytes(cellTris) + bytes(brickCell) +
           bytes(brickMask) + bytes(brickSubBegin) + bytes(subTriBegin) + bytes(brickTris) + bytes(triangles);
}

std::uint32_t Brickmap::findBrick(std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
    const GridDesc& g = grid;
    if (x >= g.dims.x || y >= g.dims.y || z >= g.dims.z || topNodes.empty()) return kEmpty;
    const std::uint32_t levels = layout::bvxTreeLevels(g.dims);
    const std::uint32_t s = 2 * levels;
    const TreeNode* node = &topNodes[layout::bvxCellIndex(layout::uvec3(x >> s, y >> s, z >> s), layout::bvxTopDims(g.dims, levels))];
    for (std::uint32_t k = levels;; --k) {
        const std::uint32_t sh = 2 * (k - 1);
        const std::uint32_t digit = layout::bvxSubIndex(layout::uvec3((x >> sh) & 3, (y >> sh) & 3, (z >> sh) & 3));
        const std::uint64_t mask = std::uint64_t(node->maskLo) | std::uint64_t(node->maskHi) << 32;
        if (!(mask >> digit & 1)) return kEmpty;
        const std::uint32_t n = node->child + std::uint32_t(std::popcount(mask & ((std::uint64_t(1) << digit) - 1)));
        if (k == 1) return n;
        node = &nodes[n];
    }
}

bool Brickmap::subCellOccupied(std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
    if (x >= grid.dims.x * kBrickDim || y >= grid.dims.y * kBrickDim || z >= grid.dims.z * kBrickDim) return false;
    const std::uint32_t b = findBrick(x / kBrickDim, y / kBrickDim, z / kBrickDim);
    if (b == kEmpty) return false;
    return brickMask[b] >> layout::bvxSubIndex(layout::uvec3(x % kBrickDim, y % kBrickDim, z % kBrickDim)) & 1;
}

MeshView Mesh::view(std::uint32_t meshId) const {
    MeshView v;
    v.positions = positions.data();
    v.positionStride = sizeof(glm::vec3);
    v.vertexCount = positions.size();
    v.indices = indices.data();
    v.indexType = IndexType::U32;
    v.triangleCount = triangleCount();
    v.meshId = meshId;
    return v;
}

std::size_t Scene::triangleCount() const {
    std::size_t n = 0;
    for (const auto& m : meshes) n += m.triangleCount();
    return n;
}

std::vector<MeshView> Scene::views() const {
    std::vector<MeshView> v;
    for (std::size_t i = 0; i < meshes.size(); ++i) v.push_back(meshes[i].view(std::uint32_t(i)));
    return v;
}

const char* toString(ErrorCode c) {
    switch (c) {
        case ErrorCode::Ok: return "ok";
        case ErrorCode::InvalidArgument: return "invalid argument";
        case ErrorCode::IoError: return "i/o error";
        case ErrorCode::ParseError: return "parse error";
        case ErrorCode::Unsupported: return "unsupported";
        case ErrorCode::OutOfMemory: return "out of memory";
        case ErrorCode::DeviceError: return "device error";
    }
    return "unknown";
}

const char* toString(Backend b) { return b == Backend::Cpu ? "cpu" : "vulkan"; }

namespace cpu {
std::unique_ptr<Builder> createCpuBuilder(const BuilderDesc& d);
}
namespace vk {
Result<std::unique_ptr<Builder>> createVulkanBuilder(const BuilderDesc& d);
}

Result<std::unique_ptr<Builder>> Builder::create(const BuilderDesc& desc) {
    return detail::guarded("Builder::create", "", [&]() -> Result<std::unique_ptr<Builder>> {
        if (desc.backend == Backend::Cpu) return cpu::createCpuBuilder(desc);
        return vk::createVulkanBuilder(desc);
    });
}

}  // namespace bvx
