// The frame source of `brickvox voxelize` for animated input: a glTF animation played on skinned
// and rigid meshes (--time, --animation, --instances) or an OBJ cage subdivided with a procedural
// wave (--subdiv, --time), fed to a DynamicScene on the chosen backend.
#pragma once
#include <memory>
#include <string>

#include <brickvox/animation.h>
#include <brickvox/dynamic_scene.h>
#include <brickvox/subdivision.h>

namespace bvxtool {

// Subdivision levels of an OBJ cage (--subdiv): each level has four times the faces.
inline constexpr int kMaxSubdivLevel = 4;

struct FrameOptions {
    std::string path;
    std::string animation;  // name or index; empty = the first
    int subdivLevel = 0;    // OBJ cages: 0 = no subdivision
    unsigned instances = 1;
    bool gridLayout = false;  // copies on a square grid in x/z (bench's crowd) instead of a row along x
};

class FrameSource {
public:
    static bvx::Result<std::unique_ptr<FrameSource>> create(const FrameOptions& opt, const bvx::BuilderDesc& desc);
    // Poses every instance at `time` seconds (looped animation; the wave for cages).
    bvx::Status setTime(double time);
    bvx::DynamicScene& scene() { return *mScene; }
    const std::string& description() const { return mDescription; }

private:
    std::unique_ptr<bvx::DynamicScene> mScene;
    bvx::AnimatedModel mModel;
    int mAnimation = bvx::AnimationSelect::kRestPose;
    std::unique_ptr<bvx::SubdivSurface> mSurface;
    bvx::SubdivCage mCage;
    std::vector<bvx::InstanceHandle> mInstances;  // glTF: per primitive per copy; cage: one
    std::vector<glm::mat4> mPlacement;             // per copy
    bvx::MeshHandle mCageMesh = 0;
    std::string mDescription;
};

}  // namespace bvxtool
