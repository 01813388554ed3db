// engine_loop: how an engine drives brickvox. Register meshes once, place instances, and every
// frame move what moved, record the build into the frame's own command buffer (Vulkan), submit it
// with the frame's fence, and read the stats (or bind builder().vulkanBuffers() in your own
// shaders): skinned characters (glTF), a subdivision surface (OpenSubdiv), static meshes.
// With N frames in flight the loop waits only for the fence of frame k - N.
// Run: engine_loop [--backend cpu|vulkan] [--frames N] [--instances N] [--resolution N | --cell-size H]
//                  [--frames-in-flight N] [--assets DIR] [--character FILE]
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include <brickvox/animation.h>
#include <brickvox/dynamic_scene.h>
#include <brickvox/io.h>
#include <brickvox/subdivision.h>
#include <brickvox/vulkan_frame.h>

namespace {

struct Options {
    bvx::Backend backend = bvx::Backend::Vulkan;
    int frames = 100;
    int instances = 8;
    bool crowdOnly = false;  // no built-in static meshes and no pawn: only the characters
    unsigned resolution = 192;
    float cellSize = 0;  // > 0: a world-anchored grid of this coarse cell size
    unsigned framesInFlight = 2;
    std::string assets = "../shared/assets";
    std::string character;  // empty: DIR/gltf/CesiumMan/CesiumMan.glb
};

// Strict numbers: the whole argument, in range (no atoi: "12x", "1e99" and overflow are errors).
bool parseInt(const char* v, long long lo, long long hi, long long& out) {
    char* end = nullptr;
    errno = 0;
    const long long x = std::strtoll(v, &end, 10);
    if (errno != 0 || end == v || *end != 0 || x < lo || x > hi) return false;
    out = x;
    return true;
}
bool parseFloat(const char* v, float lo, float hi, float& out) {
    char* end = nullptr;
    errno = 0;
    const float x = std::strtof(v, &end);
    if (errno != 0 || end == v || *end != 0 || !std::isfinite(x) || x < lo || x > hi) return false;
    out = x;
    return true;
}

// Fills `o`; on a bad argument, false with `error` naming the option and its limits.
bool parse(int argc, char** argv, Options& o, std::string& error) {
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
        auto integer = [&](long long lo, long long hi, auto& out) {
            long long x = 0;
            if (!v || !parseInt(v, lo, hi, x)) {
                error = a + ": expected an integer in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got '" +
                        (v ? v : "nothing") + "'";
                return false;
            }
            out = static_cast<std::remove_reference_t<decltype(out)>>(x);
            ++i;
            return true;
        };
        if (a == "--help") {
            std::puts("usage: engine_loop [--backend cpu|vulkan] [--frames N] [--instances N] [--resolution N | --cell-size H]\n"
                      "                   [--frames-in-flight N] [--crowd-only] [--assets DIR] [--character FILE]\n"
                      "Animates a crowd of skinned CesiumMan characters and a waving subdivided pawn (models from\n"
                      "DIR, default ../shared/assets) over the built-in scene and builds a brickmap per frame. On\n"
                      "Vulkan each frame is recorded into the sample's own command buffer and submitted with its\n"
                      "fence; with N frames in flight (default 2) it waits only for the fence of frame k - N.\n"
                      "--frames 1..100000 (default 100), --instances 0..256 (default 8), --resolution 16..2048\n"
                      "(default 192), --frames-in-flight 2..16.\n"
                      "--cell-size H: a world-anchored grid of coarse cell size H (static voxels stay still).\n"
                      "--crowd-only: only the characters (no built-in static meshes, no pawn).\n"
                      "--character FILE: the crowd's model instead of CesiumMan (.gltf/.glb with a skinned mesh\n"
                      "and an animation; a model without either is refused, exit 2).");
            std::exit(0);
        } else if (a == "--backend") {
            const std::string b = v ? v : "";
            if (b != "cpu" && b != "vulkan") return error = "--backend: expected cpu or vulkan, got '" + b + "'", false;
            o.backend = b == "cpu" ? bvx::Backend::Cpu : bvx::Backend::Vulkan;
            ++i;
        } else if (a == "--frames") {
            if (!integer(1, 100000, o.frames)) return false;
        } else if (a == "--instances") {
            if (!integer(0, 256, o.instances)) return false;
        } else if (a == "--crowd-only") {
            o.crowdOnly = true;
        } else if (a == "--assets") {
            if (!v) return error = "--assets: expected a folder", false;
            o.assets = argv[++i];
        } else if (a == "--character") {
            if (!v) return error = "--character: expected a .gltf/.glb file", false;
            o.character = argv[++i];
        } else if (a == "--cell-size") {
            if (!v || !parseFloat(v, 1e-6f, 1e6f, o.cellSize))
                return error = "--cell-size: expected a number in 1e-6..1e6, got '" + std::string(v ? v : "nothing") + "'", false;
            ++i;
        } else if (a == "--frames-in-flight") {
            if (!integer(2, 16, o.framesInFlight)) return false;
        } else if (a == "--resolution") {
            if (!integer(16, 2048, o.resolution)) return false;
        } else {
            return error = "unknown option '" + a + "'", false;
        }
    }
    return true;
}

// Where character i is at time t: walking around a circle on the ground, facing along it.
glm::mat4 placement(int i, int n, float t) {
    const float angle = 6.2831853f * float(i) / float(std::max(n, 1)) + 0.15f * t;
    glm::mat4 m = glm::translate(glm::mat4(1.0f), glm::vec3(3.0f * std::cos(angle), 0.0f, 3.0f * std::sin(angle)));
    return glm::rotate(m, -angle, glm::vec3(0.0f, 1.0f, 0.0f));
}

// Why `m` cannot be the crowd's character (empty if it can): the loop plays animation 0 on the
// first primitive's skin, which a model without an animation or a skinned mesh does not have.
std::string characterProblem(const bvx::AnimatedModel& m) {
    if (m.primitives.empty()) return "no triangle mesh to animate";
    if (m.animations.empty()) return "no animation (the crowd plays animation 0)";
    if (m.primitives[0].skin < 0) return "its first mesh '" + m.primitives[0].name + "' is not skinned (the crowd is skinned characters)";
    return {};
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

// The engine side of the record path: a command pool on brickvox's queue family, one command
// buffer and fence per frame in flight. The only waits of the loop are here.
struct FrameRing {
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    VkCommandPool pool = VK_NULL_HANDLE;
    std::vector<VkCommandBuffer> cmds;
    std::vector<VkFence> fences;

    bvx::Status create(const bvx::Builder& b, std::uint32_t n) {
        device = bvx::builderDevice(b);
        queue = bvx::builderQueue(b);
        VkCommandPoolCreateInfo pi{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
        pi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
        pi.queueFamilyIndex = bvx::builderQueueFamily(b);
        if (vkCreateCommandPool(device, &pi, nullptr, &pool) != VK_SUCCESS)
            return bvx::Status(bvx::ErrorCode::DeviceError, "vkCreateCommandPool failed");
        cmds.resize(n);
        VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        ai.commandPool = pool;
        ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        ai.commandBufferCount = n;
        if (vkAllocateCommandBuffers(device, &ai, cmds.data()) != VK_SUCCESS)
            return bvx::Status(bvx::ErrorCode::DeviceError, "vkAllocateCommandBuffers failed");
        fences.resize(n);
        for (auto& f : fences) {
            VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
            fi.flags = VK_FENCE_CREATE_SIGNALED_BIT;
            if (vkCreateFence(device, &fi, nullptr, &f) != VK_SUCCESS) return bvx::Status(bvx::ErrorCode::DeviceError, "vkCreateFence failed");
        }
        return bvx::Status::ok();
    }
    VkCommandBuffer begin(std::uint32_t slot) {
        if (vkWaitForFences(device, 1, &fences[slot], VK_TRUE, UINT64_MAX) != VK_SUCCESS) return VK_NULL_HANDLE;
        vkResetCommandBuffer(cmds[slot], 0);
        VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
        bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        return vkBeginCommandBuffer(cmds[slot], &bi) == VK_SUCCESS ? cmds[slot] : VK_NULL_HANDLE;
    }
    bvx::Status submit(std::uint32_t slot) {
        if (vkEndCommandBuffer(cmds[slot]) != VK_SUCCESS) return bvx::Status(bvx::ErrorCode::DeviceError, "vkEndCommandBuffer failed");
        vkResetFences(device, 1, &fences[slot]);
        VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
        si.commandBufferCount = 1;
        si.pCommandBuffers = &cmds[slot];
        if (vkQueueSubmit(queue, 1, &si, fences[slot]) != VK_SUCCESS) return bvx::Status(bvx::ErrorCode::DeviceError, "vkQueueSubmit failed");
        return bvx::Status::ok();
    }
    bvx::Status finish() {  // the end of the loop: every frame done, then free
        if (!device) return bvx::Status::ok();
        VkResult r = vkWaitForFences(device, std::uint32_t(fences.size()), fences.data(), VK_TRUE, UINT64_MAX);
        for (VkFence f : fences) vkDestroyFence(device, f, nullptr);
        vkDestroyCommandPool(device, pool, nullptr);
        device = VK_NULL_HANDLE;
        return r == VK_SUCCESS ? bvx::Status::ok() : bvx::Status(bvx::ErrorCode::DeviceError, "vkWaitForFences failed");
    }
};

int main(int argc, char** argv) {
    Options opt;
    if (std::string error; !parse(argc, argv, opt, error)) {
        std::fprintf(stderr, "engine_loop: %s (see --help)\n", error.c_str());
        return 2;
    }
    // 1. Once: the scene object, on the backend of choice.
    bvx::BuilderDesc desc;
    desc.backend = opt.backend;
    desc.framesInFlight = opt.framesInFlight;
    auto created = bvx::DynamicScene::create(desc);
    if (!created) {
        std::fprintf(stderr, "engine_loop: %s\n", created.status().message().c_str());
        return 1;
    }
    bvx::DynamicScene& scene = **created;

    // 2. Once: meshes and their instances. The built-in scene's static meshes...
    const bvx::Scene src = bvx::builtinScene();
    for (std::size_t m = 0; m < (opt.crowdOnly ? 0 : src.meshes.size()); ++m) {
        if (src.meshes[m].name.find("knot") != std::string::npos) continue;
        auto h = scene.addMesh(src.meshes[m].positions, src.meshes[m].indices, src.meshes[m].name);
        if (!h) return fail(h.status());
        if (auto i = scene.addInstance(*h, glm::mat4(1.0f)); !i) return fail(i.status());
    }
    // ... a crowd of skinned characters (glTF skin + animation) ...
    bvx::AnimatedModel character;
    std::vector<bvx::InstanceHandle> crowd;
    const std::string cesium = opt.character.empty() ? opt.assets + "/gltf/CesiumMan/CesiumMan.glb" : opt.character;
    if (auto model = bvx::loadAnimatedGltf(cesium)) {
        character = std::move(*model);
        if (const std::string why = characterProblem(character); !why.empty()) {
            std::fprintf(stderr, "engine_loop: %s: %s\n", cesium.c_str(), why.c_str());
            return 2;
        }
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
        return 2;
    }
    // ... and a subdivided object whose cage moves.
    WavingSurface wave;
    auto cage = bvx::loadSubdivObj(opt.assets + "/opensubdiv/catmark_pawn.obj", bvx::SubdivScheme::CatmullClark);
    if (cage && !opt.crowdOnly) {
        wave.cage = std::move(*cage);
        auto surface = bvx::SubdivSurface::create(wave.cage, 2);
        if (!surface) return fail(surface.status());
        wave.surface = std::make_unique<bvx::SubdivSurface>(std::move(*surface));
        auto h = scene.addSubdivMesh(*wave.surface, wave.cage.points, "pawn");
        if (!h) return fail(h.status());
        wave.mesh = *h;
        if (auto i = scene.addInstance(wave.mesh, glm::translate(glm::mat4(1.0f), glm::vec3(-1.7f, 0.0f, 1.4f))); !i) return fail(i.status());
    }
    std::printf("%s on %s: %llu triangles, %zu animated characters%s\n", bvx::toString(opt.backend),
                scene.builder().deviceName().c_str(), (unsigned long long)scene.triangleCount(), crowd.size(),
                wave.surface ? ", a waving subdivision surface" : "");

    // 3. Vulkan: the engine's own command buffers and fences, one per frame in flight.
    FrameRing ring;
    if (opt.backend == bvx::Backend::Vulkan)
        if (bvx::Status s = ring.create(scene.builder(), opt.framesInFlight); !s) return fail(s);

    // 4. Every frame: wait for the frame that used this slot, update what moved (transforms, joint
    //    matrices, cage), record the build, submit; use the result.
    const bvx::GridSpec grid = opt.cellSize > 0 ? bvx::GridSpec::anchoredAt(opt.cellSize) : bvx::GridSpec::fit(opt.resolution);
    bvx::Pose pose;
    std::vector<glm::mat4> joints;
    double total = 0;
    for (int f = 0; f < opt.frames; ++f) {
        const float t = float(f) / 30.0f;
        const auto t0 = std::chrono::steady_clock::now();
        VkCommandBuffer cmd = VK_NULL_HANDLE;
        if (opt.backend == bvx::Backend::Vulkan) {
            cmd = ring.begin(std::uint32_t(f) % opt.framesInFlight);  // waits for frame f - N only
            if (!cmd) return fail(bvx::Status(bvx::ErrorCode::DeviceError, "cannot begin the frame's command buffer"));
        }
        for (int i = 0; i < int(crowd.size()); ++i) {
            bvx::evaluatePose(character, 0, t + 0.3 * i, bvx::TimeMode::Loop, pose);
            bvx::jointMatrices(character, character.primitives[0], pose, joints);
            if (bvx::Status s = scene.setJointMatrices(crowd[i], joints); !s) return fail(s);
            if (bvx::Status s = scene.setTransform(crowd[i], placement(i, opt.instances, t)); !s) return fail(s);
        }
        if (wave.surface)
            if (bvx::Status s = wave.update(scene, t); !s) return fail(s);
        bvx::Status built;
        if (cmd) {
            auto rec = scene.record(cmd, grid);
            // ... here an engine records its own passes that read builder().vulkanBuffers() ...
            if (rec) built = ring.submit(std::uint32_t(f) % opt.framesInFlight);
            else built = rec.status();
        } else {
            built = scene.build(grid);
        }
        if (!built) {
            std::fprintf(stderr, "engine_loop: frame %d: %s\n", f, built.message().c_str());
            return 1;
        }
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        total += ms;
        const bvx::BuildStats& st = scene.builder().stats();  // Vulkan: of frame f - N (read without a wait)
        if (f % 10 == 0 || f + 1 == opt.frames)
            std::printf("frame %3d: %7.2f ms host, %u instances deformed; stats of frame %llu: %llu bricks, %llu sub-cells, "
                        "%llu list entries, GPU %.2f ms%s\n",
                        f, ms, scene.deformedInstances(), (unsigned long long)st.frameIndex, (unsigned long long)st.bricks,
                        (unsigned long long)st.occupiedSubCells, (unsigned long long)(st.cellEntries + st.subCellEntries), st.totalMs,
                        st.complete ? (st.capacityRebuilds ? " (buffers grown)" : "") : " (incomplete: buffers grow)");
    }
    if (bvx::Status s = ring.finish(); !s) return fail(s);
    std::printf("%d frames, mean %.2f ms per frame on the host (animation + deform + %s)\n", opt.frames, total / opt.frames,
                opt.backend == bvx::Backend::Vulkan ? "record + submit; the GPU runs behind" : "build");
    return 0;
}
