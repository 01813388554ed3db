// What the viewer shows: a glTF file (skinned and rigid primitives with their animations), an
// OBJ (static), or the built-in animated scene (the built-in static scene, a skinned character
// and a waving subdivision surface, all generated in code). Registered into one or more
// DynamicScenes (the Vulkan one that renders, and a CPU twin for the check) and posed each frame
// with the same matrices and cage points for all of them.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include <brickvox/animation.h>
#include <brickvox/dynamic_scene.h>
#include <brickvox/grid.h>
#include <brickvox/subdivision.h>

namespace viewer {

class SceneSource {
public:
    // `path` empty: the built-in animated scene. Errors name the file and the problem.
    static bvx::Result<std::unique_ptr<SceneSource>> load(const std::string& path);

    const std::string& name() const { return mName; }
    std::uint64_t triangleCount() const;
    // The animations one can select (those of the character or file), possibly none.
    std::vector<std::string> animationNames() const;
    // Index of an animation by name or decimal index; InvalidArgument listing those that exist.
    bvx::Result<int> findAnimation(const std::string& nameOrIndex) const;
    double duration(int animation) const;  // seconds (0 without animations)
    // The scene's extent at its rest pose (camera framing, AO radius).
    const bvx::Bounds& bounds() const { return mBounds; }
    // Camera distance in bounding-sphere radii: a file's model is framed whole; the built-in
    // scene's wide ground plane is allowed to leave the picture.
    float framing() const { return mFlag ? 1.9f : 2.7f; }

    // Registers the meshes and instances in `scene` (call once per scene, before update()).
    bvx::Status populate(bvx::DynamicScene& scene);
    // Poses every populated scene at `time` seconds of `animation`.
    bvx::Status update(double time, int animation);

private:
    struct Model {  // an animated glTF model (or the built-in character) and where it walks
        bvx::AnimatedModel model;
        bool walksInCircle = false;
    };
    struct Bound {  // the handles of one populated scene
        bvx::DynamicScene* scene = nullptr;
        std::vector<std::vector<bvx::InstanceHandle>> primInstances;  // per model, per primitive
        bvx::MeshHandle flag = 0;
    };
    std::string mName;
    std::vector<bvx::Mesh> mStatic;
    std::vector<Model> mModels;
    std::unique_ptr<bvx::SubdivSurface> mFlag;
    bvx::SubdivCage mFlagCage;
    std::vector<Bound> mBound;
    bvx::Bounds mBounds;
    bvx::Pose mPose;
    std::vector<glm::mat4> mJoints;
    std::vector<glm::vec3> mFlagPoints;
};

}  // namespace viewer
