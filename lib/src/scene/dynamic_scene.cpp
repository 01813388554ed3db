// DynamicScene: the registry of meshes and instances, with a CPU and a Vulkan deformation path.
#include "brickvox/dynamic_scene.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "scene/scene_backend.h"

namespace bvx {

namespace {

class DynamicSceneImpl final : public DynamicScene {
public:
    explicit DynamicSceneImpl(std::unique_ptr<detail::SceneBackend> backend) : mBackend(std::move(backend)) {}

    Result<MeshHandle> addMesh(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices,
                               std::string name) override {
        auto m = makeMesh(positions, indices, std::move(name), "addMesh");
        if (!m) return m.status();
        return registerMesh(std::move(*m));
    }

    Result<detail::SceneMesh> makeMesh(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices,
                                       std::string name, const char* where) {
        const std::string what = std::string(where) + " '" + name + "'";
        if (indices.size() % 3 != 0)
            return Status(ErrorCode::InvalidArgument, what + ": " + std::to_string(indices.size()) + " indices is not a multiple of 3");
        for (std::size_t i = 0; i < indices.size(); ++i)
            if (indices[i] >= positions.size())
                return Status(ErrorCode::InvalidArgument, what + ": triangle " + std::to_string(i / 3) + " index " +
                                                              std::to_string(indices[i]) + " out of range (" +
                                                              std::to_string(positions.size()) + " vertices)");
        detail::SceneMesh m;
        m.name = std::move(name);
        m.positions.assign(positions.begin(), positions.end());
        m.indices.assign(indices.begin(), indices.end());
        return m;
    }

    Result<MeshHandle> registerMesh(detail::SceneMesh&& m) {
        if (Status s = mBackend->uploadMesh(m); !s) return s;
        mMeshes.push_back(std::move(m));
        return MeshHandle(mMeshes.size() - 1);
    }

    Result<MeshHandle> addSkinnedMesh(std::span<const glm::vec3> bind, std::span<const glm::uvec4> joints,
                                      std::span<const glm::vec4> weights, std::uint32_t jointCount,
                                      std::span<const std::uint32_t> indices, std::string name) override {
        const std::string what = "addSkinnedMesh '" + name + "'";
        if (jointCount == 0) return Status(ErrorCode::InvalidArgument, what + ": jointCount is 0");
        if (joints.size() != bind.size() || weights.size() != bind.size())
            return Status(ErrorCode::InvalidArgument, what + ": " + std::to_string(bind.size()) + " positions but " +
                                                          std::to_string(joints.size()) + " joints and " + std::to_string(weights.size()) + " weights");
        for (std::size_t v = 0; v < bind.size(); ++v)
            for (int i = 0; i < 4; ++i) {
                if (!(weights[v][i] >= 0.0f) || !std::isfinite(weights[v][i]))
                    return Status(ErrorCode::InvalidArgument, what + ": vertex " + std::to_string(v) + " has weight " + std::to_string(weights[v][i]));
                if (weights[v][i] != 0.0f && joints[v][i] >= jointCount)
                    return Status(ErrorCode::InvalidArgument, what + ": vertex " + std::to_string(v) + " uses joint " +
                                                                  std::to_string(joints[v][i]) + " of " + std::to_string(jointCount));
            }
        auto m = makeMesh(bind, indices, std::move(name), "addSkinnedMesh");
        if (!m) return m.status();
        m->joints.assign(joints.begin(), joints.end());
        m->weights.assign(weights.begin(), weights.end());
        m->jointCount = jointCount;
        return registerMesh(std::move(*m));
    }

    Result<MeshHandle> addSubdivMesh(const SubdivSurface& surface, std::span<const glm::vec3> cagePoints, std::string name) override {
        std::vector<glm::vec3> refined;
        if (Status s = surface.refineCpu(cagePoints, refined); !s) return s.prefixed("addSubdivMesh '" + name + "': ");
        auto m = makeMesh(refined, surface.triangles(), std::move(name), "addSubdivMesh");
        if (!m) return m.status();
        m->subdiv = std::make_shared<const SubdivSurface>(surface);
        m->cage.assign(cagePoints.begin(), cagePoints.end());
        m->cageDirty = true;
        return registerMesh(std::move(*m));
    }

    Status setCagePoints(MeshHandle mesh, std::span<const glm::vec3> cagePoints) override {
        if (mesh >= mMeshes.size() || !mMeshes[mesh].subdiv)
            return Status(ErrorCode::InvalidArgument, "setCagePoints: mesh handle " + std::to_string(mesh) + " is not a subdivision mesh");
        detail::SceneMesh& m = mMeshes[mesh];
        if (cagePoints.size() != m.cage.size())
            return Status(ErrorCode::InvalidArgument, "setCagePoints: mesh '" + m.name + "' has " + std::to_string(m.cage.size()) +
                                                          " cage points, got " + std::to_string(cagePoints.size()) + " (the cage topology is fixed)");
        m.cage.assign(cagePoints.begin(), cagePoints.end());
        m.cageDirty = true;
        for (auto& in : mInstances)
            if (in.mesh == mesh) in.dirty = true;
        return Status::ok();
    }

    Status setMeshPositions(MeshHandle mesh, std::span<const glm::vec3> positions) override {
        if (mesh >= mMeshes.size())
            return Status(ErrorCode::InvalidArgument, "setMeshPositions: mesh handle " + std::to_string(mesh) + " does not exist");
        detail::SceneMesh& m = mMeshes[mesh];
        if (m.skinned()) return Status(ErrorCode::InvalidArgument, "setMeshPositions: mesh '" + m.name + "' is skinned: set joint matrices");
        if (m.subdiv) return Status(ErrorCode::InvalidArgument, "setMeshPositions: mesh '" + m.name + "' is subdivided: set cage points");
        if (positions.size() != m.positions.size())
            return Status(ErrorCode::InvalidArgument, "setMeshPositions: mesh '" + m.name + "' has " + std::to_string(m.positions.size()) +
                                                          " vertices, got " + std::to_string(positions.size()));
        m.positions.assign(positions.begin(), positions.end());
        if (Status s = mBackend->updatePositions(m); !s) return s;
        for (auto& in : mInstances)
            if (in.mesh == mesh) in.dirty = true;
        return Status::ok();
    }

    Status setJointMatrices(InstanceHandle i, std::span<const glm::mat4> matrices) override {
        if (i >= mInstances.size())
            return Status(ErrorCode::InvalidArgument, "setJointMatrices: instance handle " + std::to_string(i) + " does not exist");
        detail::SceneInstance& in = mInstances[i];
        const detail::SceneMesh& m = mMeshes[in.mesh];
        if (!m.skinned())
            return Status(ErrorCode::InvalidArgument, "setJointMatrices: instance " + std::to_string(i) + " is of mesh '" + m.name +
                                                          "', which is not skinned");
        if (matrices.size() != m.jointCount)
            return Status(ErrorCode::InvalidArgument, "setJointMatrices: mesh '" + m.name + "' needs " + std::to_string(m.jointCount) +
                                                          " matrices, got " + std::to_string(matrices.size()));
        for (const auto& mat : matrices)
            if (Status s = checkTransform(mat, "setJointMatrices"); !s) return s;
        if (!std::equal(matrices.begin(), matrices.end(), in.jointMatrices.begin())) {
            in.jointMatrices.assign(matrices.begin(), matrices.end());
            in.dirty = in.jointsDirty = true;
        }
        return Status::ok();
    }

    Result<InstanceHandle> addInstance(MeshHandle mesh, const glm::mat4& transform) override {
        if (mesh >= mMeshes.size())
            return Status(ErrorCode::InvalidArgument, "addInstance: mesh handle " + std::to_string(mesh) + " does not exist (" +
                                                          std::to_string(mMeshes.size()) + " meshes)");
        if (Status s = checkTransform(transform, "addInstance"); !s) return s;
        detail::SceneInstance in;
        in.mesh = mesh;
        in.transform = transform;
        in.firstTri = std::uint32_t(mTriangles);
        if (mMeshes[mesh].skinned()) in.jointMatrices.assign(mMeshes[mesh].jointCount, glm::mat4(1.0f));
        if (Status s = mBackend->addInstance(mMeshes[mesh], in); !s) return s;
        mTriangles += mMeshes[mesh].indices.size() / 3;
        mInstances.push_back(std::move(in));
        return InstanceHandle(mInstances.size() - 1);
    }

    Status setTransform(InstanceHandle i, const glm::mat4& transform) override {
        if (i >= mInstances.size())
            return Status(ErrorCode::InvalidArgument, "setTransform: instance handle " + std::to_string(i) + " does not exist");
        if (Status s = checkTransform(transform, "setTransform"); !s) return s;
        if (mInstances[i].transform != transform) {
            mInstances[i].transform = transform;
            mInstances[i].dirty = true;
        }
        return Status::ok();
    }

    Status setStatic(InstanceHandle i, bool isStatic) override {
        if (i >= mInstances.size())
            return Status(ErrorCode::InvalidArgument, "setStatic: instance handle " + std::to_string(i) + " does not exist");
        mInstances[i].isStatic = isStatic;
        return Status::ok();
    }

    Status build(const GridSpec& spec) override {
        if (mTriangles >= 0xFFFFFFFFull) return Status(ErrorCode::InvalidArgument, "scene has too many triangles");
        std::uint32_t deformed = 0;
        Status s = mBackend->build(mMeshes, mInstances, std::uint32_t(mTriangles), spec, deformed);
        if (s)
            for (auto& m : mMeshes) m.cageDirty = false;
        mDeformed = deformed;
        return s;
    }

    Result<VulkanRecordedFrame> record(VkCommandBuffer cmd, const GridSpec& spec) override {
        if (mTriangles >= 0xFFFFFFFFull) return Status(ErrorCode::InvalidArgument, "scene has too many triangles");
        std::uint32_t deformed = 0;
        Result<VulkanRecordedFrame> r = mBackend->record(cmd, mMeshes, mInstances, std::uint32_t(mTriangles), spec, deformed);
        if (r)
            for (auto& m : mMeshes) m.cageDirty = false;
        mDeformed = deformed;
        return r;
    }

    Builder& builder() override { return mBackend->builder(); }
    std::uint64_t triangleCount() const override { return mTriangles; }
    std::uint32_t deformedInstances() const override { return mDeformed; }

private:
    static Status checkTransform(const glm::mat4& m, const char* where) {
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r)
                if (!std::isfinite(m[c][r])) return Status(ErrorCode::InvalidArgument, std::string(where) + ": transform is not finite");
        return Status::ok();
    }

    std::unique_ptr<detail::SceneBackend> mBackend;
    std::vector<detail::SceneMesh> mMeshes;
    std::vector<detail::SceneInstance> mInstances;
    std::uint64_t mTriangles = 0;
    std::uint32_t mDeformed = 0;
};

}  // namespace

Result<std::unique_ptr<DynamicScene>> DynamicScene::create(const BuilderDesc& desc) {
    auto b = Builder::create(desc);
    if (!b) return b.status();
    auto backend = desc.backend == Backend::Vulkan ? detail::makeVulkanSceneBackend(std::move(*b))
                                                   : detail::makeCpuSceneBackend(std::move(*b));
    if (!backend) return backend.status();
    return std::unique_ptr<DynamicScene>(new DynamicSceneImpl(std::move(*backend)));
}

}  // namespace bvx
