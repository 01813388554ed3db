// The CPU reference of DynamicScene: world-space triangles per instance, cached until it moves.
#include "brickvox/dynamic_scene.h"
#include "scene/scene_backend.h"

namespace bvx::detail {

namespace {
class CpuSceneBackend final : public SceneBackend {
public:
    explicit CpuSceneBackend(std::unique_ptr<Builder> b) : mBuilder(std::move(b)) {}

    Status uploadMesh(SceneMesh&) override { return Status::ok(); }
    Status addInstance(const SceneMesh&, SceneInstance&) override { return Status::ok(); }
    Status updatePositions(const SceneMesh&) override { return Status::ok(); }

    Status build(std::vector<SceneMesh>& meshes, std::vector<SceneInstance>& instances, std::uint32_t,
                 const GridSpec& spec, std::uint32_t& deformed) override {
        for (SceneMesh& m : meshes)
            if (m.subdiv && m.cageDirty)
                if (Status s = m.subdiv->refineCpu(m.cage, m.positions); !s) return s;
        mWorld.resize(instances.size());
        std::vector<MeshView> views;
        views.reserve(instances.size());
        deformed = 0;
        for (std::size_t i = 0; i < instances.size(); ++i) {
            SceneInstance& in = instances[i];
            const SceneMesh& m = meshes[in.mesh];
            std::vector<glm::vec3>& w = mWorld[i];
            if (in.dirty || w.size() != m.positions.size()) {
                w.resize(m.positions.size());
                if (m.skinned())
                    for (std::size_t v = 0; v < w.size(); ++v)
                        w[v] = transformPoint(in.transform, skinPoint(in.jointMatrices, m.joints[v], m.weights[v], m.positions[v]));
                else
                    for (std::size_t v = 0; v < w.size(); ++v) w[v] = transformPoint(in.transform, m.positions[v]);
                in.dirty = false;
                ++in.revision;
                ++deformed;
            }
            MeshView mv;
            mv.positions = w.data();
            mv.vertexCount = w.size();
            mv.indices = m.indices.data();
            mv.indexType = IndexType::U32;
            mv.triangleCount = m.indices.size() / 3;
            mv.meshId = in.mesh;
            mv.instanceId = std::uint32_t(i);
            mv.staticRevision = in.isStatic ? in.revision : 0;  // >= 1: made at least once above
            views.push_back(mv);
        }
        return mBuilder->build(views, spec);
    }

    Builder& builder() override { return *mBuilder; }

private:
    std::unique_ptr<Builder> mBuilder;
    std::vector<std::vector<glm::vec3>> mWorld;  // per instance
};
}  // namespace

Result<std::unique_ptr<SceneBackend>> makeCpuSceneBackend(std::unique_ptr<Builder> b) {
    return std::unique_ptr<SceneBackend>(new CpuSceneBackend(std::move(b)));
}

}  // namespace bvx::detail
