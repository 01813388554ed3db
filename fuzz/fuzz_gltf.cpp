// glTF loaders (static and animated) on arbitrary .gltf JSON / .glb bytes, from memory: external
// URIs are refused there, so the target reads no file whatever the input names.
#include <cstddef>
#include <cstdint>
#include <span>

#include "brickvox/animation.h"
#include "brickvox/io.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::span<const std::uint8_t> bytes(data, size);
    const std::string name = "fuzz-input.gltf";

    bvx::Result<bvx::Scene> scene = bvx::loadGltfFromMemory(bytes, name);
    if (scene) {
        for (const bvx::Mesh& m : scene->meshes) {
            bvxfuzz::checkMesh(m);
            BVX_FUZZ_CHECK(!m.indices.empty(), "loadGltf keeps only meshes with triangles");
        }
    } else {
        bvxfuzz::checkError(scene.status(), name);
    }

    bvx::Result<bvx::AnimatedModel> model = bvx::loadAnimatedGltfFromMemory(bytes, name);
    if (!model) {
        bvxfuzz::checkError(model.status(), name);
        return 0;
    }
    // The rest pose and every animation (up to a few) at two times: sampling and CPU skinning.
    const int animations = int(std::min<std::size_t>(model->animations.size(), 4));
    for (int a = bvx::AnimationSelect::kRestPose; a < animations; ++a) {
        for (double t : {0.0, 0.7}) {
            bvx::AnimationSelect sel;
            sel.index = a;
            bvx::Result<bvx::Scene> posed = bvx::evaluateAnimatedGltf(*model, sel, t);
            if (!posed) {
                BVX_FUZZ_CHECK(!posed.status().message().empty(), "empty error message");
                continue;
            }
            for (const bvx::Mesh& m : posed->meshes) {
                BVX_FUZZ_CHECK(m.indices.size() % 3 == 0, m.name);
                for (std::uint32_t i : m.indices) BVX_FUZZ_CHECK(i < m.positions.size(), m.name);
            }
        }
    }
    return 0;
}
