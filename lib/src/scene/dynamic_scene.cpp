// DynamicScene: the registry of meshes and instances, with a CPU and a Vulkan deformation path.
#include "brickvox/dynamic_scene.h"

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
        const std::string what = "addMesh '" + name + "'";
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
        if (Status s = mBackend->uploadMesh(m); !s) return s;
        mMeshes.push_back(std::move(m));
        return MeshHandle(mMeshes.size() - 1);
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

    Status build(const GridSpec& spec) override {
        if (mTriangles >= 0xFFFFFFFFull) return Status(ErrorCode::InvalidArgument, "scene has too many triangles");
        std::uint32_t deformed = 0;
        Status s = mBackend->build(mMeshes, mInstances, std::uint32_t(mTriangles), spec, deformed);
        mDeformed = deformed;
        return s;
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
