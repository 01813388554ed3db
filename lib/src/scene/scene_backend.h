// How a DynamicScene deforms and builds: the CPU reference and the Vulkan path.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>

#include "brickvox/builder.h"
#include "brickvox/subdivision.h"
#include "brickvox/vulkan_frame.h"

namespace bvx::detail {

struct SceneMesh {
    std::string name;
    std::vector<glm::vec3> positions;
    std::vector<std::uint32_t> indices;
    std::uint32_t gpu = 0;  // backend's index of its uploaded copy
    // Skinned meshes (jointCount > 0): per vertex four joints and weights.
    std::vector<glm::uvec4> joints;
    std::vector<glm::vec4> weights;
    std::uint32_t jointCount = 0;
    bool skinned() const { return jointCount > 0; }
    // Subdivision meshes: the surface, its cage points, whether they changed since refined.
    std::shared_ptr<const SubdivSurface> subdiv;
    std::vector<glm::vec3> cage;
    bool cageDirty = false;
};

struct SceneInstance {
    std::uint32_t mesh = 0;
    glm::mat4 transform{1.0f};
    std::uint32_t firstTri = 0;  // first triangle in the frame's numbering
    bool dirty = true;           // transform (or mesh) changed since its triangles were made
    bool isStatic = false;       // DynamicScene::setStatic
    std::uint64_t revision = 0;  // counts the times its triangles were made (the static layer's revision)
    bool jointsDirty = true;     // skinned: joint matrices changed (to upload)
    std::vector<glm::mat4> jointMatrices;  // skinned meshes only
    std::uint32_t gpu = 0;                 // backend's per-instance slot
};

class SceneBackend {
public:
    virtual ~SceneBackend() = default;
    virtual Status uploadMesh(SceneMesh& mesh) = 0;
    virtual Status addInstance(const SceneMesh& mesh, SceneInstance& instance) = 0;
    virtual Status updatePositions(const SceneMesh& mesh) = 0;  // mesh.positions changed (same count)
    // Re-deforms the dirty instances (clearing `dirty`; counted in `deformed`) and builds.
    // Refines the meshes with cageDirty (their instances are already marked dirty), then deforms
    // and builds; the scene clears cageDirty after a successful build.
    virtual Status build(std::vector<SceneMesh>& meshes, std::vector<SceneInstance>& instances, std::uint32_t triangles,
                         const GridSpec& spec, std::uint32_t& deformed) = 0;
    // The same, recorded into `cmd` (Vulkan only).
    virtual Result<VulkanRecordedFrame> record(VkCommandBuffer cmd, std::vector<SceneMesh>& meshes, std::vector<SceneInstance>& instances,
                                               std::uint32_t triangles, const GridSpec& spec, std::uint32_t& deformed) {
        (void)cmd, (void)meshes, (void)instances, (void)triangles, (void)spec, (void)deformed;
        return Status(ErrorCode::InvalidArgument, "DynamicScene::record needs a scene created with Backend::Vulkan");
    }
    virtual Builder& builder() = 0;
};

Result<std::unique_ptr<SceneBackend>> makeCpuSceneBackend(std::unique_ptr<Builder> builder);
Result<std::unique_ptr<SceneBackend>> makeVulkanSceneBackend(std::unique_ptr<Builder> builder);

}  // namespace bvx::detail
