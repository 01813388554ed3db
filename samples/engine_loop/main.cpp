// engine_loop: how an engine drives brickvox. Register meshes once, place instances, and every
// frame move what moved, build, and read the stats (or bind builder().vulkanBuffers() in your own
// shaders): skinned characters (glTF), a subdivision surface (OpenSubdiv), static meshes.
// Run: engine_loop [--backend cpu|vulkan] [--frames N] [--instances N] [--resolution N] [--unsorted]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include <brickvox/animation.h>
#include <brickvox/dynamic_scene.h>
#include <brickvox/io.h>
#include <brickvox/subdivision.h>

namespace {

struct Options {
    bvx::Backend backend = bvx::Backend::Vulkan;
    int frames = 100;
    int instances = 8;
    unsigned resolution = 192;
    bool sortLists = true;
    std::string assets = "../shared/assets";
};

bool parse(int argc, char** argv, Options& o) {
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool more = i + 1 < argc;
        if (a == "--help") {
            std::puts("usage: engine_loop [--backend cpu|vulkan] [--frames N] [--instances N] [--resolution N] [--unsorted]\n"
                      "                   [--assets DIR]\n"
                      "Animates a crowd of skinned CesiumMan characters and a waving subdivided pawn (models from\n"
                      "DIR, default ../shared/assets) over the built-in scene and builds a brickmap per frame.");
            std::exit(0);
        } else if (a == "--backend" && more) {
            const std::string b = argv[++i];
            if (b != "cpu" && b != "vulkan") return false;
            o.backend = b == "cpu" ? bvx::Backend::Cpu : bvx::Backend::Vulkan;
        } else if (a == "--frames" && more) {
            o.frames = std::atoi(argv[++i]);
        } else if (a == "--instances" && more) {
            o.instances = std::atoi(argv[++i]);
        } else if (a == "--assets" && more) {
            o.assets = argv[++i];
        } else if (a == "--unsorted") {
            o.sortLists = false;
        } else if (a == "--resolution" && more) {
            o.resolution = unsigned(std::atoi(argv[++i]));
        } else {
            return false;
        }
    }
    return o.frames > 0 && o.instances >= 0;
}

// Where character i is at time t: walking around a circle on the ground, facing along it.
glm::mat4 placement(int i, int n, float t) {
    const float angle = 6.2831853f * float(i) / float(std::max(n, 1)) + 0.15f * t;
    glm::mat4 m = glm::translate(glm::mat4(1.0f), glm::vec3(3.0f * std::cos(angle), 0.0f, 3.0f * std::sin(angle)));
    return glm::rotate(m, -angle, glm::vec3(0.0f, 1.0f, 0.0f));
}

int fail(const bvx::Status& s) {
    std::fprintf(stderr, "engine_loop: %s\n", s.message().c_str());
    return 1;
}

}  // namespace

// A subdivision surface whose cage waves: the scene refines it by its stencil table each frame
// (on Vulkan in a compute pass of the frame's build).
struct WavingSurface {
    bvx::SubdivCage cage;
    std::unique_ptr<bvx::SubdivSurface> surface;
    bvx::MeshHandle mesh = 0;
    std::vector<glm::vec3> points;

    bvx::Status update(bvx::DynamicScene& scene, float t) {
        points = cage.points;
        for (auto& p : points) p.y += 0.08f * std::sin(3.0f * p.x + 2.0f * t);
        return scene.setCagePoints(mesh, points);
    }
};

int main(int argc, char** argv) {
    Options opt;
    if (!parse(argc, argv, opt)) {
        std::fprintf(stderr, "engine_loop: bad arguments (see --help)\n");
        return 2;
    }
    // 1. Once: the scene object, on the backend of choice.
    bvx::BuilderDesc desc;
    desc.backend = opt.backend;
    desc.sortLists = opt.sortLists;
    auto created = bvx::DynamicScene::create(desc);
    if (!created) {
        std::fprintf(stderr, "engine_loop: %s\n", created.status().message().c_str());
        return 1;
    }
    bvx::DynamicScene& scene = **created;

    // 2. Once: meshes and their instances. The built-in scene's static meshes...
    const bvx::Scene src = bvx::builtinScene();
    for (std::size_t m = 0; m < src.meshes.size(); ++m) {
        if (src.meshes[m].name.find("knot") != std::string::npos) continue;
        auto h = scene.addMesh(src.meshes[m].positions, src.meshes[m].indices, src.meshes[m].name);
        if (!h) return fail(h.status());
        scene.addInstance(*h, glm::mat4(1.0f));
    }
    // ... a crowd of skinned characters (glTF skin + animation) ...
    bvx::AnimatedModel character;
    std::vector<bvx::InstanceHandle> crowd;
    const std::string cesium = opt.assets + "/gltf/CesiumMan/CesiumMan.glb";
    if (auto model = bvx::loadAnimatedGltf(cesium)) {
        character = std::move(*model);
        bvx::Pose pose;
        bvx::evaluatePose(character, 0, 0.0, bvx::TimeMode::Loop, pose);
        std::vector<glm::mat4> joints;
        const bvx::AnimatedPrimitive& body = character.primitives.at(0);
        bvx::jointMatrices(character, body, pose, joints);
        auto h = scene.addSkinnedMesh(body.positions, body.joints, body.weights, std::uint32_t(joints.size()), body.indices, body.name);
        if (!h) return fail(h.status());
        for (int i = 0; i < opt.instances; ++i) crowd.push_back(*scene.addInstance(*h, placement(i, opt.instances, 0.0f)));
    } else {
        std::fprintf(stderr, "engine_loop: no character (%s): %s\n", cesium.c_str(), model.status().message().c_str());
        return 1;
    }
    // ... and a subdivided object whose cage moves.
    WavingSurface wave;
    if (auto cage = bvx::loadSubdivObj(opt.assets + "/opensubdiv/catmark_pawn.obj", bvx::SubdivScheme::CatmullClark)) {
        wave.cage = std::move(*cage);
        auto surface = bvx::SubdivSurface::create(wave.cage, 2);
        if (!surface) return fail(surface.status());
        wave.surface = std::make_unique<bvx::SubdivSurface>(std::move(*surface));
        auto h = scene.addSubdivMesh(*wave.surface, wave.cage.points, "pawn");
        if (!h) return fail(h.status());
        wave.mesh = *h;
        scene.addInstance(wave.mesh, glm::translate(glm::mat4(1.0f), glm::vec3(-1.7f, 0.0f, 1.4f)));
    }
    std::printf("%s on %s: %llu triangles, %zu animated characters%s\n", bvx::toString(opt.backend),
                scene.builder().deviceName().c_str(), (unsigned long long)scene.triangleCount(), crowd.size(),
                wave.surface ? ", a waving subdivision surface" : "");

    // 3. Every frame: update what moved (transforms, joint matrices, cage), build, use the result.
    const bvx::GridSpec grid = bvx::GridSpec::fit(opt.resolution);
    bvx::Pose pose;
    std::vector<glm::mat4> joints;
    double total = 0;
    for (int f = 0; f < opt.frames; ++f) {
        const float t = float(f) / 30.0f;
        const auto t0 = std::chrono::steady_clock::now();
        for (int i = 0; i < int(crowd.size()); ++i) {
            bvx::evaluatePose(character, 0, t + 0.3 * i, bvx::TimeMode::Loop, pose);
            bvx::jointMatrices(character, character.primitives[0], pose, joints);
            scene.setJointMatrices(crowd[i], joints);
            scene.setTransform(crowd[i], placement(i, opt.instances, t));
        }
        if (wave.surface)
            if (bvx::Status s = wave.update(scene, t); !s) return fail(s);
        if (bvx::Status s = scene.build(grid); !s) {
            std::fprintf(stderr, "engine_loop: frame %d: %s\n", f, s.message().c_str());
            return 1;
        }
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        total += ms;
        const bvx::BuildStats& st = scene.builder().stats();
        if (f % 10 == 0 || f + 1 == opt.frames)
            std::printf("frame %3d: %7.2f ms, %u instances deformed, %llu bricks, %llu sub-cells, %llu list entries%s\n", f, ms,
                        scene.deformedInstances(), (unsigned long long)st.bricks, (unsigned long long)st.occupiedSubCells,
                        (unsigned long long)(st.cellEntries + st.subCellEntries), st.capacityRebuilds ? " (buffers grown)" : "");
    }
    std::printf("%d frames, mean %.2f ms per frame (animation + deform + build)\n", opt.frames, total / opt.frames);
    return 0;
}
