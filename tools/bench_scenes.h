// The scenes of `brickvox bench --scene`: one interface over animated scenes (a DynamicScene
// deformed by the library each frame) and static ones (a Builder over fixed meshes), so the
// harness times "deform + build" the same way for both and hands every peer the same triangles.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include <brickvox/builder.h>
#include <brickvox/io.h>

#include "frames.h"

namespace bvxtool {

struct BenchSceneOptions {
    std::string assets = "../shared/assets";
    unsigned instances = 20;  // crowd: CesiumMan copies
    int subdivLevel = 3;      // subdiv: level of the pawn cage (75,264 triangles at 3)
};

class BenchScene {
public:
    // `which`: crowd (instances x CesiumMan, animated, on a square grid), subdiv (the OpenSubdiv
    // pawn cage refined to subdivLevel, waving), builtin (the built-in static scene) or a file
    // (.gltf/.glb/.obj, static at the bind pose).
    static bvx::Result<std::unique_ptr<BenchScene>> create(const std::string& which, const BenchSceneOptions& opt,
                                                           const bvx::BuilderDesc& desc);
    // A static scene over the given triangle soup (3 vertices per triangle), for the plots' series.
    static bvx::Result<std::unique_ptr<BenchScene>> fromSoup(const std::string& name, std::vector<glm::vec3> soup,
                                                             const bvx::BuilderDesc& desc);

    // Poses the frame at `time` seconds (animated scenes) and builds it. Returns the wall time of
    // the whole call in `totalMs`; builder().stats().hostMs is the build alone.
    bvx::Status buildFrame(double time, const bvx::GridSpec& spec, double& totalMs);
    bvx::Builder& builder() { return mFrames ? mFrames->scene().builder() : *mBuilder; }
    bool animated() const { return mFrames != nullptr; }
    const std::string& description() const { return mDescription; }
    std::uint64_t triangleCount() const;
    // The last frame's world triangles, 3 vertices each, from the build result (non-finite ones
    // become the origin, so peers that cannot reject them see a point).
    void triangles(std::vector<glm::vec3>& soup);

private:
    std::unique_ptr<FrameSource> mFrames;
    std::unique_ptr<bvx::Builder> mBuilder;
    bvx::Scene mScene;
    std::vector<bvx::MeshView> mViews;
    std::string mDescription;
};

// A tube around a (2,3) torus knot in [-1.3, 1.3]^2 x [-0.5, 0.5], 16 s^2 triangles (s sides,
// 8 s segments): the plots' triangle-count series keeps the extent and varies the tessellation.
std::vector<glm::vec3> knotSoup(unsigned sides);

}  // namespace bvxtool
