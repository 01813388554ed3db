// Animation sampling (glTF 2.0 appendix C), node poses, joint matrices and CPU skinning.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "brickvox/animation.h"

namespace bvx {

glm::dmat4 NodeTransform::toMatrix() const {
    if (hasMatrix) return matrix;
    return glm::scale(glm::translate(glm::dmat4(1.0), translation) * glm::mat4_cast(rotation), scale);
}

std::size_t AnimatedModel::triangleCount() const {
    std::size_t n = 0;
    for (const AnimatedPrimitive& p : primitives) n += p.triangleCount();
    return n;
}

Result<int> findAnimation(const AnimatedModel& model, const AnimationSelect& select) {
    if (!select.name.empty()) {
        for (std::size_t i = 0; i < model.animations.size(); ++i)
            if (model.animations[i].name == select.name) return int(i);
        std::string names;
        for (const Animation& a : model.animations) names += (names.empty() ? "'" : ", '") + a.name + "'";
        return Status(ErrorCode::InvalidArgument, model.source + ": no animation named '" + select.name + "' (has " +
                                                      (names.empty() ? std::string("none") : names) + ")");
    }
    if (select.index == AnimationSelect::kRestPose || (select.index == 0 && model.animations.empty()))
        return AnimationSelect::kRestPose;
    if (select.index < 0 || std::size_t(select.index) >= model.animations.size())
        return Status(ErrorCode::InvalidArgument, model.source + ": animation index " + std::to_string(select.index) +
                                                      " out of range (" + std::to_string(model.animations.size()) +
                                                      " animations)");
    return select.index;
}

double animationTime(const Animation& animation, double time, TimeMode mode) {
    const double d = animation.duration;
    if (!(d > 0.0)) return 0.0;
    if (mode == TimeMode::Clamp) return std::clamp(time, 0.0, d);
    double t = time - d * std::floor(time / d);
    return t < d ? t : 0.0;  // rounding can land exactly on d
}

namespace {

glm::dvec4 value(const AnimSampler& s, std::size_t element) {
    const float* p = &s.output[element * std::size_t(s.components)];
    return glm::dvec4(p[0], p[1], p[2], s.components == 4 ? p[3] : 0.0f);
}

glm::dvec4 normalizeQuat(glm::dvec4 q) {
    double len = glm::length(q);
    return len > 0.0 ? q / len : glm::dvec4(0, 0, 0, 1);
}

// Appendix C's slerp on (x,y,z,w) vectors: a = acos(|d|), the second key's sign flipped when
// d < 0 so the path is the shorter arc; lerp where the keys (nearly) coincide.
glm::dvec4 slerp(glm::dvec4 a, glm::dvec4 b, double u) {
    double d = glm::dot(a, b);
    const double s = d < 0.0 ? -1.0 : 1.0;
    d = std::min(std::abs(d), 1.0);
    if (d > 1.0 - 1e-12) return normalizeQuat((1.0 - u) * a + s * u * b);
    const double angle = std::acos(d), sa = std::sin(angle);
    return normalizeQuat(std::sin(angle * (1.0 - u)) / sa * a + s * std::sin(angle * u) / sa * b);
}

}  // namespace

glm::dvec4 sampleAnimSampler(const AnimSampler& s, AnimPath path, double t) {
    const bool rot = path == AnimPath::Rotation;
    const bool cubic = s.interpolation == Interpolation::CubicSpline;
    const std::size_t n = s.input.size();
    // Element of key k's value: CUBICSPLINE stores (in-tangent, value, out-tangent) per key.
    auto key = [&](std::size_t k) {
        glm::dvec4 v = value(s, cubic ? 3 * k + 1 : k);
        return rot ? normalizeQuat(v) : v;
    };
    if (n == 1 || t <= double(s.input[0])) return key(0);
    if (t >= double(s.input[n - 1])) return key(n - 1);
    const std::size_t k = std::size_t(std::upper_bound(s.input.begin(), s.input.end(), t,
                                                       [](double x, float y) { return x < double(y); }) -
                                      s.input.begin()) - 1;
    const double t0 = s.input[k], t1 = s.input[k + 1];
    if (t == t0) return key(k);
    const double td = t1 - t0, u = (t - t0) / td;
    switch (s.interpolation) {
        case Interpolation::Step: return key(k);
        case Interpolation::Linear: return rot ? slerp(key(k), key(k + 1), u) : (1.0 - u) * key(k) + u * key(k + 1);
        case Interpolation::CubicSpline: {
            const double u2 = u * u, u3 = u2 * u;
            const glm::dvec4 v0 = value(s, 3 * k + 1), b0 = value(s, 3 * k + 2);
            const glm::dvec4 v1 = value(s, 3 * (k + 1) + 1), a1 = value(s, 3 * (k + 1));
            glm::dvec4 v = (2 * u3 - 3 * u2 + 1) * v0 + td * (u3 - 2 * u2 + u) * b0 + (-2 * u3 + 3 * u2) * v1 +
                           td * (u3 - u2) * a1;
            return rot ? normalizeQuat(v) : v;
        }
    }
    return key(k);
}

void evaluatePose(const AnimatedModel& model, int animation, double time, TimeMode mode, Pose& pose) {
    const std::size_t n = model.nodes.size();
    pose.local.resize(n);
    pose.world.resize(n);
    for (std::size_t i = 0; i < n; ++i) pose.local[i] = model.nodes[i].rest;
    if (animation >= 0) {
        const Animation& anim = model.animations[std::size_t(animation)];
        const double t = animationTime(anim, time, mode);
        for (const AnimChannel& c : anim.channels) {
            const glm::dvec4 v = sampleAnimSampler(anim.samplers[c.sampler], c.path, t);
            NodeTransform& l = pose.local[c.node];
            switch (c.path) {
                case AnimPath::Translation: l.translation = glm::dvec3(v); break;
                case AnimPath::Rotation: l.rotation = glm::dquat(v.w, v.x, v.y, v.z); break;
                case AnimPath::Scale: l.scale = glm::dvec3(v); break;
            }
        }
    }
    for (std::uint32_t i : model.order) {
        const int p = model.nodes[i].parent;
        pose.world[i] = p < 0 ? pose.local[i].toMatrix() : pose.world[std::size_t(p)] * pose.local[i].toMatrix();
    }
}

Result<Pose> evaluatePose(const AnimatedModel& model, const AnimationSelect& select, double time) {
    if (!std::isfinite(time)) return Status(ErrorCode::InvalidArgument, "animation time is not finite");
    Result<int> a = findAnimation(model, select);
    if (!a) return a.status();
    Pose pose;
    evaluatePose(model, *a, time, select.mode, pose);
    return pose;
}

void jointMatrices(const AnimatedModel& model, const AnimatedPrimitive& prim, const Pose& pose,
                   std::vector<glm::mat4>& out) {
    out.clear();
    if (prim.skin >= 0) {
        const Skin& skin = model.skins[std::size_t(prim.skin)];
        for (std::size_t j = 0; j < skin.joints.size(); ++j)
            out.push_back(glm::mat4(pose.world[skin.joints[j]] * glm::dmat4(skin.inverseBind[j])));
    }
    out.push_back(glm::mat4(pose.world[prim.node]));
}

void skinCpu(std::span<const glm::vec3> bind, std::span<const glm::uvec4> joints, std::span<const glm::vec4> weights,
             std::span<const glm::mat4> M, std::span<glm::vec3> out) {
    if (joints.empty()) {
        const glm::dmat4 m(M[0]);
        for (std::size_t v = 0; v < bind.size(); ++v) out[v] = glm::vec3(m * glm::dvec4(glm::dvec3(bind[v]), 1.0));
        return;
    }
    std::vector<glm::dmat4> md(M.begin(), M.end());
    for (std::size_t v = 0; v < bind.size(); ++v) {
        const glm::dvec4 p(glm::dvec3(bind[v]), 1.0);
        glm::dvec3 r(0.0);
        for (int i = 0; i < 4; ++i) {
            const double w = weights[v][i];
            if (w != 0.0) r += w * glm::dvec3(md[joints[v][i]] * p);
        }
        out[v] = glm::vec3(r);
    }
}

Result<Scene> evaluateAnimatedGltf(const AnimatedModel& model, const AnimationSelect& select, double time) {
    Result<Pose> pose = evaluatePose(model, select, time);
    if (!pose) return pose.status();
    Scene scene;
    scene.source = model.source;
    scene.warnings = model.warnings;
    std::vector<glm::mat4> mats;
    for (const AnimatedPrimitive& p : model.primitives) {
        jointMatrices(model, p, *pose, mats);
        Mesh m;
        m.name = p.name;
        m.indices = p.indices;
        m.positions.resize(p.positions.size());
        skinCpu(p.positions, p.joints, p.weights, mats, m.positions);
        scene.meshes.push_back(std::move(m));
    }
    return scene;
}

}  // namespace bvx
