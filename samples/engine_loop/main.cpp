// engine_loop: how an engine drives brickvox. Register meshes once, place instances, and every
// frame move what moved, build, and read the stats (or bind builder().vulkanBuffers() in your own
// shaders). Run: engine_loop [--backend cpu|vulkan] [--frames N] [--instances N] [--resolution N] [--unsorted]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include <brickvox/dynamic_scene.h>
#include <brickvox/io.h>

namespace {

struct Options {
    bvx::Backend backend = bvx::Backend::Vulkan;
    int frames = 100;
    int instances = 8;
    unsigned resolution = 192;
    bool sortLists = true;
};

bool parse(int argc, char** argv, Options& o) {
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool more = i + 1 < argc;
        if (a == "--help") {
            std::puts("usage: engine_loop [--backend cpu|vulkan] [--frames N] [--instances N] [--resolution N] [--unsorted]\n"
                      "Animates a crowd of torus knots over the built-in scene and builds a brickmap per frame.");
            std::exit(0);
        } else if (a == "--backend" && more) {
            const std::string b = argv[++i];
            if (b != "cpu" && b != "vulkan") return false;
            o.backend = b == "cpu" ? bvx::Backend::Cpu : bvx::Backend::Vulkan;
        } else if (a == "--frames" && more) {
            o.frames = std::atoi(argv[++i]);
        } else if (a == "--instances" && more) {
            o.instances = std::atoi(argv[++i]);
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

// Where instance i is at time t: a circle around the origin, bobbing and spinning.
glm::mat4 placement(int i, int n, float t) {
    const float angle = 6.2831853f * float(i) / float(std::max(n, 1)) + 0.4f * t;
    glm::mat4 m = glm::translate(glm::mat4(1.0f), glm::vec3(5.0f * std::cos(angle), 1.0f + 0.5f * std::sin(2.0f * t + float(i)),
                                                            5.0f * std::sin(angle)));
    m = glm::rotate(m, 1.5f * t + float(i), glm::vec3(0.3f, 1.0f, 0.0f));
    return glm::scale(m, glm::vec3(0.5f));
}

}  // namespace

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

    // 2. Once: meshes (here the built-in scene's) and their instances.
    const bvx::Scene src = bvx::builtinScene();
    bvx::MeshHandle knot = 0;
    for (std::size_t m = 0; m < src.meshes.size(); ++m) {
        auto h = scene.addMesh(src.meshes[m].positions, src.meshes[m].indices, src.meshes[m].name);
        if (!h) {
            std::fprintf(stderr, "engine_loop: %s\n", h.status().message().c_str());
            return 1;
        }
        if (src.meshes[m].name.find("knot") != std::string::npos) knot = *h;
        if (m != 1) scene.addInstance(*h, glm::mat4(1.0f));  // static ground, spheres, box
    }
    std::vector<bvx::InstanceHandle> crowd;
    for (int i = 0; i < opt.instances; ++i) crowd.push_back(*scene.addInstance(knot, placement(i, opt.instances, 0.0f)));
    std::printf("%s on %s: %llu triangles, %zu moving instances\n", bvx::toString(opt.backend),
                scene.builder().deviceName().c_str(), (unsigned long long)scene.triangleCount(), crowd.size());

    // 3. Every frame: update what moved, build, use the result.
    const bvx::GridSpec grid = bvx::GridSpec::fit(opt.resolution);
    double total = 0;
    for (int f = 0; f < opt.frames; ++f) {
        const float t = float(f) / 30.0f;
        for (int i = 0; i < opt.instances; ++i) scene.setTransform(crowd[i], placement(i, opt.instances, t));
        const auto t0 = std::chrono::steady_clock::now();
        if (bvx::Status s = scene.build(grid); !s) {
            std::fprintf(stderr, "engine_loop: frame %d: %s\n", f, s.message().c_str());
            return 1;
        }
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        total += ms;
        const bvx::BuildStats& st = scene.builder().stats();
        if (f % 10 == 0 || f + 1 == opt.frames)
            std::printf("frame %3d: %6.2f ms, %u instances deformed, %llu bricks, %llu sub-cells, %llu list entries%s\n", f, ms,
                        scene.deformedInstances(), (unsigned long long)st.bricks, (unsigned long long)st.occupiedSubCells,
                        (unsigned long long)(st.cellEntries + st.subCellEntries), st.capacityRebuilds ? " (buffers grown)" : "");
    }
    std::printf("%d frames, mean %.2f ms per frame (deform + build)\n", opt.frames, total / opt.frames);
    return 0;
}
