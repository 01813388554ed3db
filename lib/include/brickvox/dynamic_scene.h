// The per-frame scene an engine keeps: meshes registered once, instances moved every frame, one
// brickmap build per frame. Deformation runs on the builder's backend: on Vulkan, the frame's
// triangles are made on the GPU and never pass through the host.
#pragma once
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "brickvox/builder.h"
#include "brickvox/subdivision.h"
#include "brickvox/vulkan_frame.h"

namespace bvx {

using MeshHandle = std::uint32_t;
using InstanceHandle = std::uint32_t;

// Usage: create once; addMesh / addInstance once per object; each frame setTransform for what
// moved, then build(spec) and read result() / vulkanBuffers() / stats() of builder().
// TriRecord ids: meshId = the MeshHandle, instanceId = the InstanceHandle, primId = the triangle
// within the mesh. Triangles are numbered instance by instance, in the order instances were added.
// Thread safety: one thread at a time per DynamicScene and its builder(); distinct scenes may run
// concurrently (as distinct Builders).
class DynamicScene {
public:
    static Result<std::unique_ptr<DynamicScene>> create(const BuilderDesc& desc = {});
    virtual ~DynamicScene() = default;

    // A static mesh in its own space; copied (and on Vulkan uploaded) once.
    // Preconditions: indices.size() % 3 == 0, every index < positions.size().
    virtual Result<MeshHandle> addMesh(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices,
                                       std::string name = {}) = 0;
    // A skinned mesh: bind-pose positions, four joints and weights per vertex (weights >= 0 summing
    // to 1; a zero weight's joint is not read), and the number of joint matrices each of its
    // instances supplies with setJointMatrices (e.g. AnimatedModel: skin joints + node joint).
    // Preconditions: the spans have one element per vertex; every joint with a nonzero weight
    // < jointCount; indices as for addMesh.
    virtual Result<MeshHandle> addSkinnedMesh(std::span<const glm::vec3> bindPositions, std::span<const glm::uvec4> joints,
                                              std::span<const glm::vec4> weights, std::uint32_t jointCount,
                                              std::span<const std::uint32_t> indices, std::string name = {}) = 0;
    // An instance of `mesh` placed by the affine `transform` (mesh space -> world). A skinned
    // mesh's instance starts with identity joint matrices (the bind pose).
    virtual Result<InstanceHandle> addInstance(MeshHandle mesh, const glm::mat4& transform) = 0;
    virtual Status setTransform(InstanceHandle instance, const glm::mat4& transform) = 0;
    // Marks an instance static (a level's geometry) or dynamic again (the default). CPU backend: the
    // static instances go to the builder's static layer (MeshView::staticRevision), voxelized once
    // and merged into every frame until one of them moves, changes mesh positions or is added (then
    // the layer is made again); the result is the same either way. Vulkan: every instance is
    // voxelized each frame (no static layer yet); the flag is kept.
    virtual Status setStatic(InstanceHandle instance, bool isStatic) = 0;
    // A subdivision surface: `surface`'s refined, triangulated topology (the surface is copied),
    // refined from `cagePoints` and again from every setCagePoints — on Vulkan by the stencil
    // pass on the GPU (subdiv.comp), recorded into the frame's build.
    virtual Result<MeshHandle> addSubdivMesh(const SubdivSurface& surface, std::span<const glm::vec3> cagePoints,
                                             std::string name = {}) = 0;
    // New cage points (same count) of a subdivision mesh; refined and re-deformed at the next build.
    virtual Status setCagePoints(MeshHandle mesh, std::span<const glm::vec3> cagePoints) = 0;
    // New mesh-space positions of a static mesh (same vertex count), e.g. a subdivision surface
    // refined from an animated cage; its instances are deformed again at the next build.
    virtual Status setMeshPositions(MeshHandle mesh, std::span<const glm::vec3> positions) = 0;
    // The joint matrices (jointCount of them) of a skinned mesh's instance for this frame.
    virtual Status setJointMatrices(InstanceHandle instance, std::span<const glm::mat4> matrices) = 0;

    // Deforms what changed and builds the frame's brickmap (submitted and waited for on Vulkan).
    // A failed build keeps the previous result.
    virtual Status build(const GridSpec& spec) = 0;
    // Vulkan: records the frame — refinement of moved cages, skinning, instancing, and the build
    // reading the deformed triangles in place — into the engine's `cmd`, with no submit and no
    // wait (the record path: see vulkan_frame.h for what the engine must do, frames in flight
    // included). Call the setters of a frame after waiting for the frame framesInFlight earlier:
    // joint matrices and cage points go to a ring of that many host-visible copies. Adding
    // instances that grow the scene waits for the device once. Fails on the CPU backend.
    virtual Result<VulkanRecordedFrame> record(VkCommandBuffer cmd, const GridSpec& spec) = 0;

    virtual Builder& builder() = 0;
    virtual std::uint64_t triangleCount() const = 0;
    // Instances whose world-space triangles were recomputed in the last build (unchanged ones are not).
    virtual std::uint32_t deformedInstances() const = 0;
};

// Mesh space -> world with the operation order both backends use (x' = ((m00 x + m01 y) + m02 z) + m03,
// no fused multiply-add), so CPU and GPU triangles are bit-identical.
glm::vec3 transformPoint(const glm::mat4& m, const glm::vec3& p);

// Linear blend skinning of one vertex with the same operation order on both backends:
// r = 0; for i in 0..3 with w[i] != 0: r = r + w[i] * transformPoint(M[j[i]], p).
glm::vec3 skinPoint(std::span<const glm::mat4> matrices, const glm::uvec4& joints, const glm::vec4& weights, const glm::vec3& p);

}  // namespace bvx
