#include "scene_source.h"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include <brickvox/builtin_animated.h>
#include <brickvox/io.h>

namespace viewer {
namespace {

bool endsWith(const std::string& s, const char* suffix) {
    const std::string x(suffix);
    if (s.size() < x.size()) return false;
    std::string tail = s.substr(s.size() - x.size());
    for (char& c : tail) c = char(std::tolower(static_cast<unsigned char>(c)));
    return tail == x;
}

// The built-in character walks a circle of this radius around the knot, 0.35 rad/s.
constexpr float kCircle = 2.15f;
glm::mat4 circlePlacement(double t) {
    const float a = 0.35f * float(t);
    glm::mat4 m = glm::translate(glm::mat4(1.0f), glm::vec3(kCircle * std::cos(a), 0.0f, kCircle * std::sin(a)));
    return glm::rotate(m, -a, glm::vec3(0.0f, 1.0f, 0.0f));  // facing along the circle
}

// The flag's pole: a thin box at the flag's x = 0 edge.
bvx::Mesh pole(glm::vec3 base, float height) {
    bvx::Mesh m;
    m.name = "pole";
    const glm::vec3 lo = base - glm::vec3(0.03f, 0.0f, 0.03f), hi = base + glm::vec3(0.03f, height, 0.03f);
    for (int k = 0; k < 8; ++k) m.positions.emplace_back(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z);
    const std::uint32_t q[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    for (auto& f : q) m.indices.insert(m.indices.end(), {f[0], f[1], f[2], f[0], f[2], f[3]});
    return m;
}
const glm::vec3 kFlagAt{-0.6f, 0.0f, -3.1f};

}  // namespace

bvx::Result<std::unique_ptr<SceneSource>> SceneSource::load(const std::string& path) {
    auto src = std::unique_ptr<SceneSource>(new SceneSource());
    if (path.empty()) {
        src->mName = "builtin:animated";
        bvx::Scene s = bvx::builtinScene();
        src->mStatic = std::move(s.meshes);
        src->mStatic.push_back(pole(kFlagAt, 2.1f));
        src->mModels.push_back({bvx::builtinCharacter(), true});
        src->mFlagCage = bvx::builtinFlagCage();
        auto surface = bvx::SubdivSurface::create(src->mFlagCage, 3);
        if (!surface) return surface.status();
        src->mFlag = std::make_unique<bvx::SubdivSurface>(std::move(*surface));
    } else if (endsWith(path, ".gltf") || endsWith(path, ".glb")) {
        auto model = bvx::loadAnimatedGltf(path);
        if (!model) return model.status();
        src->mName = path;
        src->mModels.push_back({std::move(*model), false});
    } else {
        auto s = bvx::loadScene(path);
        if (!s) return s.status();
        src->mName = path;
        src->mStatic = std::move(s->meshes);
    }
    // Rest-pose bounds.
    std::vector<bvx::MeshView> views;
    for (const auto& m : src->mStatic) views.push_back(m.view());
    std::vector<bvx::Scene> posed;
    for (const Model& m : src->mModels) {
        auto s = bvx::evaluateAnimatedGltf(m.model, {bvx::AnimationSelect::kRestPose}, 0.0);
        if (!s) return s.status();
        posed.push_back(std::move(*s));
    }
    for (const auto& s : posed)
        for (const auto& m : s.meshes) views.push_back(m.view());
    src->mBounds = bvx::computeBounds(views);
    if (src->mFlag) {
        for (const auto& p : src->mFlagCage.points) src->mBounds.extend(p + kFlagAt);
    }
    if (src->triangleCount() == 0) return bvx::Status(bvx::ErrorCode::InvalidArgument, path + ": no triangles to show");
    return src;
}

std::uint64_t SceneSource::triangleCount() const {
    std::uint64_t n = 0;
    for (const auto& m : mStatic) n += m.triangleCount();
    for (const auto& m : mModels) n += m.model.triangleCount();
    if (mFlag) n += mFlag->triangleCount();
    return n;
}

std::vector<std::string> SceneSource::animationNames() const {
    std::vector<std::string> names;
    for (const auto& m : mModels)
        for (std::size_t i = 0; i < m.model.animations.size(); ++i)
            names.push_back(m.model.animations[i].name.empty() ? "#" + std::to_string(i) : m.model.animations[i].name);
    return names;
}

bvx::Result<int> SceneSource::findAnimation(const std::string& nameOrIndex) const {
    const std::vector<std::string> names = animationNames();
    for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == nameOrIndex) return int(i);
    char* end = nullptr;
    const long k = std::strtol(nameOrIndex.c_str(), &end, 10);
    if (!nameOrIndex.empty() && *end == 0 && k >= 0 && std::size_t(k) < names.size()) return int(k);
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    return bvx::Status(bvx::ErrorCode::InvalidArgument, "no animation '" + nameOrIndex + "' in " + mName + "; it has " +
                                                            (names.empty() ? std::string("none") : list));
}

double SceneSource::duration(int animation) const {
    for (const auto& m : mModels) {
        if (animation >= 0 && std::size_t(animation) < m.model.animations.size()) return m.model.animations[animation].duration;
        animation -= int(m.model.animations.size());
    }
    return 0.0;
}

bvx::Status SceneSource::populate(bvx::DynamicScene& scene) {
    Bound b;
    b.scene = &scene;
    for (const auto& m : mStatic) {
        auto h = scene.addMesh(m.positions, m.indices, m.name);
        if (!h) return h.status();
        if (auto i = scene.addInstance(*h, glm::mat4(1.0f)); !i) return i.status();
    }
    bvx::Pose pose;
    std::vector<glm::mat4> joints;
    for (const Model& m : mModels) {
        bvx::evaluatePose(m.model, bvx::AnimationSelect::kRestPose, 0.0, bvx::TimeMode::Loop, pose);
        std::vector<bvx::InstanceHandle> insts;
        for (const auto& prim : m.model.primitives) {
            bvx::jointMatrices(m.model, prim, pose, joints);
            bvx::Result<bvx::MeshHandle> h = prim.skin >= 0
                                                 ? scene.addSkinnedMesh(prim.positions, prim.joints, prim.weights,
                                                                        std::uint32_t(joints.size()), prim.indices, prim.name)
                                                 : scene.addMesh(prim.positions, prim.indices, prim.name);
            if (!h) return h.status();
            auto inst = scene.addInstance(*h, prim.skin >= 0 ? glm::mat4(1.0f) : joints.at(0));
            if (!inst) return inst.status();
            insts.push_back(*inst);
        }
        b.primInstances.push_back(std::move(insts));
    }
    if (mFlag) {
        auto h = scene.addSubdivMesh(*mFlag, mFlagCage.points, "flag");
        if (!h) return h.status();
        b.flag = *h;
        if (auto i = scene.addInstance(*h, glm::translate(glm::mat4(1.0f), kFlagAt)); !i) return i.status();
    }
    mBound.push_back(std::move(b));
    return bvx::Status::ok();
}

bvx::Status SceneSource::update(double time, int animation) {
    int first = 0;  // animation indices run over the models in order
    for (std::size_t mi = 0; mi < mModels.size(); ++mi) {
        const Model& m = mModels[mi];
        const int count = int(m.model.animations.size());
        const int local = animation - first >= 0 && animation - first < count ? animation - first
                          : count > 0                                      ? 0
                                                                           : bvx::AnimationSelect::kRestPose;
        first += count;
        bvx::evaluatePose(m.model, local, time, bvx::TimeMode::Loop, mPose);
        const glm::mat4 place = m.walksInCircle ? circlePlacement(time) : glm::mat4(1.0f);
        for (std::size_t p = 0; p < m.model.primitives.size(); ++p) {
            const auto& prim = m.model.primitives[p];
            bvx::jointMatrices(m.model, prim, mPose, mJoints);
            for (Bound& b : mBound) {
                const bvx::InstanceHandle inst = b.primInstances[mi][p];
                if (prim.skin >= 0) {
                    if (auto s = b.scene->setJointMatrices(inst, mJoints); !s) return s;
                    if (auto s = b.scene->setTransform(inst, place); !s) return s;
                } else if (auto s = b.scene->setTransform(inst, place * mJoints.at(0)); !s) {
                    return s;
                }
            }
        }
    }
    if (mFlag) {
        bvx::builtinFlagPoints(mFlagCage, time, mFlagPoints);
        for (Bound& b : mBound)
            if (auto s = b.scene->setCagePoints(b.flag, mFlagPoints); !s) return s;
    }
    return bvx::Status::ok();
}

}  // namespace viewer
