// Caller-owned triangle input: a view over positions and indices, no copy required.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace bvx {

enum class IndexType : std::uint8_t { None, U16, U32 };

// A view of one mesh's world-space triangles.
// Preconditions: `positions` points to `vertexCount` records `positionStride` bytes apart, each
// starting with 3 floats (x,y,z). With IndexType::None, triangle t uses vertices 3t..3t+2;
// otherwise `indices` holds `triangleCount` triples of `indexType`, `indexStride` bytes between
// triangles (0 = tightly packed). Memory must stay valid during the build call only (a static
// mesh's too: the builder keeps what it built of it, not the view).
// Thread safety: builds only read through it: builds on several threads may share one view.
struct MeshView {
    const void* positions = nullptr;
    std::size_t positionStride = 3 * sizeof(float);
    std::size_t vertexCount = 0;
    const void* indices = nullptr;
    IndexType indexType = IndexType::None;
    std::size_t indexStride = 0;
    std::size_t triangleCount = 0;
    std::uint32_t meshId = 0;      // copied into TriRecord::meshId
    std::uint32_t instanceId = 0;  // copied into TriRecord::instanceId
    // Nonzero: a static mesh (a level's geometry). The CPU builder voxelizes the frame's static
    // meshes once and keeps what they gave while every static view is unchanged (these fields,
    // this revision, its place in the list and the triangle counts before it) and the frame's
    // grid is the same; each frame then voxelizes only the other meshes and merges them in. The
    // result is the same as without the flag. Give a new revision whenever the mesh's vertices or
    // indices change: the builder does not read a static mesh's memory again to find out.
    // 0 (the default): voxelized every frame. The Vulkan backend voxelizes every mesh each frame.
    std::uint64_t staticRevision = 0;
};

// An owning world-space triangle mesh, as loaders produce it.
struct Mesh {
    std::string name;
    std::vector<glm::vec3> positions;
    std::vector<std::uint32_t> indices;  // 3 per triangle
    std::size_t triangleCount() const { return indices.size() / 3; }
    MeshView view(std::uint32_t meshId = 0) const;
};

// A set of meshes, e.g. one loaded file or the built-in procedural scene.
// Thread safety (Mesh, Scene): plain data; concurrent reads are safe.
struct Scene {
    std::string source;  // file path, or "builtin:<name>"
    std::vector<Mesh> meshes;
    std::vector<std::string> warnings;  // things skipped while loading (named)
    std::size_t triangleCount() const;
    std::vector<MeshView> views() const;  // meshId = index in `meshes`
};

}  // namespace bvx
