// The built-in animated content: the character's skin, mesh and animations are well-formed and
// work with the animation API unchanged; the flag cage refines and waves (pole still, periodic);
// both go through a CPU DynamicScene.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "brickvox/animation.h"
#include "brickvox/builtin_animated.h"
#include "brickvox/dynamic_scene.h"
#include "brickvox/subdivision.h"

using namespace bvx;

namespace {

// The skinned mesh at `time` of animation `anim` (kRestPose: the rest pose).
std::vector<glm::vec3> skinnedAt(const AnimatedModel& m, int anim, double time) {
    Pose pose;
    evaluatePose(m, anim, time, TimeMode::Loop, pose);
    std::vector<glm::mat4> mats;
    const AnimatedPrimitive& p = m.primitives.at(0);
    jointMatrices(m, p, pose, mats);
    std::vector<glm::vec3> out(p.positions.size());
    skinCpu(p.positions, p.joints, p.weights, mats, out);
    return out;
}

float maxDistance(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
    float d = 0.0f;
    for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, glm::length(a[i] - b[i]));
    return d;
}

int animIndex(const AnimatedModel& m, const char* name) {
    AnimationSelect sel;
    sel.name = name;
    Result<int> r = findAnimation(m, sel);
    EXPECT_TRUE(r.isOk()) << name << ": " << r.status().message();
    return r.isOk() ? *r : AnimationSelect::kRestPose;
}

}  // namespace

TEST(BuiltinCharacter, IsDeterministicAndSized) {
    const AnimatedModel a = builtinCharacter(), b = builtinCharacter();
    EXPECT_EQ(a.source, "builtin:character");
    ASSERT_EQ(a.primitives.size(), 1u);
    EXPECT_EQ(a.primitives[0].positions, b.primitives[0].positions);
    EXPECT_EQ(a.primitives[0].indices, b.primitives[0].indices);
    EXPECT_EQ(a.primitives[0].weights, b.primitives[0].weights);
    EXPECT_GE(a.triangleCount(), 3000u);
    EXPECT_LE(a.triangleCount(), 8000u);
    ASSERT_EQ(a.skins.size(), 1u);
    EXPECT_GE(a.skins[0].joints.size(), 12u);
    EXPECT_LE(a.skins[0].joints.size(), 16u);
    EXPECT_TRUE(a.warnings.empty());
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (const glm::vec3& p : a.primitives[0].positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    EXPECT_NEAR(lo.y, 0.0f, 1e-4f);  // feet on the ground
    EXPECT_GT(hi.y, 1.6f);
    EXPECT_LT(hi.y, 1.8f);
    EXPECT_LT(hi.x - lo.x, 0.8f);
    EXPECT_LT(hi.z - lo.z, 0.5f);
}

TEST(BuiltinCharacter, HierarchyAndSkinAreValid) {
    const AnimatedModel m = builtinCharacter();
    ASSERT_EQ(m.order.size(), m.nodes.size());
    std::vector<int> seen(m.nodes.size(), 0);
    for (std::uint32_t n : m.order) {
        ASSERT_LT(n, m.nodes.size());
        const int parent = m.nodes[n].parent;
        if (parent >= 0) {
            EXPECT_TRUE(seen[std::size_t(parent)]) << m.nodes[n].name << " before its parent";
        }
        seen[n] = 1;
    }
    const Skin& skin = m.skins[0];
    ASSERT_EQ(skin.joints.size(), skin.inverseBind.size());
    for (std::uint32_t j : skin.joints) EXPECT_LT(j, m.nodes.size());
    const AnimatedPrimitive& p = m.primitives[0];
    EXPECT_EQ(p.skin, 0);
    EXPECT_LT(p.node, m.nodes.size());
    ASSERT_EQ(p.joints.size(), p.positions.size());
    ASSERT_EQ(p.weights.size(), p.positions.size());
    ASSERT_EQ(p.indices.size() % 3, 0u);
    for (std::uint32_t i : p.indices) ASSERT_LT(i, p.positions.size());
    std::vector<int> used(skin.joints.size(), 0);
    for (std::size_t v = 0; v < p.positions.size(); ++v) {
        float sum = 0.0f;
        for (int i = 0; i < 4; ++i) {
            ASSERT_LT(p.joints[v][i], skin.joints.size()) << "vertex " << v;
            ASSERT_GE(p.weights[v][i], 0.0f) << "vertex " << v;
            sum += p.weights[v][i];
            if (p.weights[v][i] > 0.0f) used[p.joints[v][i]] = 1;
        }
        ASSERT_NEAR(sum, 1.0f, 1e-5f) << "vertex " << v;
    }
    for (std::size_t j = 0; j < used.size(); ++j) EXPECT_TRUE(used[j]) << "joint " << m.nodes[skin.joints[j]].name << " moves nothing";
    // Blending: some vertices have two influences (the joints bend smoothly).
    std::size_t blended = 0;
    for (const glm::vec4& w : p.weights) {
        blended += w[1] > 0.0f;
        EXPECT_EQ(w[2], 0.0f);  // as documented: at most two influences
        EXPECT_EQ(w[3], 0.0f);
    }
    EXPECT_GT(blended, p.positions.size() / 20);
}

TEST(BuiltinCharacter, RestPoseSkinsToBindPositions) {
    const AnimatedModel m = builtinCharacter();
    Pose pose;
    evaluatePose(m, AnimationSelect::kRestPose, 0.0, TimeMode::Loop, pose);
    std::vector<glm::mat4> mats;
    jointMatrices(m, m.primitives[0], pose, mats);
    ASSERT_EQ(mats.size(), m.skins[0].joints.size() + 1);
    for (std::size_t j = 0; j < mats.size(); ++j)
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) ASSERT_NEAR(mats[j][c][r], c == r ? 1.0f : 0.0f, 1e-5f) << "joint " << j;
    EXPECT_LT(maxDistance(skinnedAt(m, AnimationSelect::kRestPose, 0.0), m.primitives[0].positions), 1e-5f);
}

TEST(BuiltinCharacter, ClosedConsistentlyWoundPositiveVolume) {
    const AnimatedModel m = builtinCharacter();
    const AnimatedPrimitive& p = m.primitives[0];
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
    double volume6 = 0.0;
    for (std::size_t t = 0; t < p.indices.size(); t += 3) {
        const std::uint32_t a = p.indices[t], b = p.indices[t + 1], c = p.indices[t + 2];
        ASSERT_TRUE(a != b && b != c && a != c) << "triangle " << t / 3;
        ++edges[{a, b}];
        ++edges[{b, c}];
        ++edges[{c, a}];
        const glm::dvec3 A(p.positions[a]), B(p.positions[b]), C(p.positions[c]);
        EXPECT_GT(glm::length(glm::cross(B - A, C - A)), 0.0) << "degenerate triangle " << t / 3;
        volume6 += glm::dot(A, glm::cross(B, C));
    }
    for (const auto& [e, n] : edges) {
        ASSERT_EQ(n, 1) << "directed edge " << e.first << "-" << e.second;
        auto rev = edges.find({e.second, e.first});
        ASSERT_NE(rev, edges.end()) << "open edge " << e.first << "-" << e.second;
        ASSERT_EQ(rev->second, 1);
    }
    // A body of ~60 litres: between 0.02 and 0.2 cubic units.
    EXPECT_GT(volume6 / 6.0, 0.02);
    EXPECT_LT(volume6 / 6.0, 0.2);
}

TEST(BuiltinCharacter, AnimationsAreWellFormed) {
    const AnimatedModel m = builtinCharacter();
    const int walk = animIndex(m, "walk"), wave = animIndex(m, "wave");
    ASSERT_GE(walk, 0);
    ASSERT_GE(wave, 0);
    EXPECT_NE(walk, wave);
    EXPECT_DOUBLE_EQ(m.animations[std::size_t(walk)].duration, 1.0);
    EXPECT_DOUBLE_EQ(m.animations[std::size_t(wave)].duration, 2.0);
    for (const Animation& a : m.animations) {
        double last = 0.0;
        for (const AnimChannel& c : a.channels) {
            ASSERT_LT(c.node, m.nodes.size()) << a.name;
            ASSERT_LT(c.sampler, a.samplers.size()) << a.name;
            const AnimSampler& s = a.samplers[c.sampler];
            EXPECT_EQ(s.interpolation, Interpolation::Linear);
            EXPECT_EQ(s.components, c.path == AnimPath::Rotation ? 4 : 3);
            ASSERT_EQ(s.output.size(), s.input.size() * std::size_t(s.components)) << a.name;
            EXPECT_EQ(s.input.front(), 0.0f);
            for (std::size_t k = 1; k < s.input.size(); ++k) ASSERT_LT(s.input[k - 1], s.input[k]) << a.name;
            last = std::max(last, double(s.input.back()));
            if (c.path == AnimPath::Rotation)
                for (std::size_t k = 0; k < s.input.size(); ++k) {
                    const float* q = &s.output[4 * k];
                    EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0f, 1e-5f);
                }
        }
        EXPECT_DOUBLE_EQ(a.duration, last) << a.name;
    }
}

TEST(BuiltinCharacter, WalkMovesLoopsAndKeepsFeetOnGround) {
    const AnimatedModel m = builtinCharacter();
    const int walk = animIndex(m, "walk");
    ASSERT_GE(walk, 0);
    const std::vector<glm::vec3> a = skinnedAt(m, walk, 0.0), b = skinnedAt(m, walk, 0.25);
    EXPECT_GT(maxDistance(a, b), 0.05f);
    // The loop closes: the end of the cycle is its start.
    Pose pose;
    evaluatePose(m, walk, 1.0 - 1e-9, TimeMode::Clamp, pose);
    std::vector<glm::mat4> mats;
    jointMatrices(m, m.primitives[0], pose, mats);
    std::vector<glm::vec3> end(a.size());
    skinCpu(m.primitives[0].positions, m.primitives[0].joints, m.primitives[0].weights, mats, end);
    EXPECT_LT(maxDistance(a, end), 1e-4f);
    float lowest = INFINITY, highestLow = -INFINITY;
    for (int k = 0; k <= 64; ++k) {
        const std::vector<glm::vec3> v = skinnedAt(m, walk, k / 64.0);
        float low = INFINITY;
        for (const glm::vec3& p : v) low = std::min(low, p.y);
        lowest = std::min(lowest, low);
        highestLow = std::max(highestLow, low);
    }
    EXPECT_GE(lowest, -0.05f);
    EXPECT_LE(highestLow, 0.1f);
    EXPECT_NEAR(lowest, 0.0f, 0.01f);  // grounded at the keys, near it between them
    EXPECT_NEAR(highestLow, 0.0f, 0.01f);
}

TEST(BuiltinCharacter, WaveRaisesAnArmAndReturnsToRest) {
    const AnimatedModel m = builtinCharacter();
    const int wave = animIndex(m, "wave");
    ASSERT_GE(wave, 0);
    const std::vector<glm::vec3>& bind = m.primitives[0].positions;
    EXPECT_LT(maxDistance(skinnedAt(m, wave, 0.0), bind), 1e-5f);
    float top = -INFINITY;
    for (const glm::vec3& p : skinnedAt(m, wave, 1.0)) top = std::max(top, p.y);
    EXPECT_GT(top, 1.8f);  // the waving hand is above the head
    EXPECT_GT(maxDistance(skinnedAt(m, wave, 0.9), skinnedAt(m, wave, 1.1)), 0.05f);  // and it waves
}

TEST(BuiltinCharacter, EvaluateAnimatedGltfWorks) {
    const AnimatedModel m = builtinCharacter();
    AnimationSelect sel;
    sel.name = "walk";
    Result<Scene> s = evaluateAnimatedGltf(m, sel, 0.3);
    ASSERT_TRUE(s.isOk()) << s.status().message();
    ASSERT_EQ(s->meshes.size(), 1u);
    EXPECT_EQ(s->source, "builtin:character");
    EXPECT_EQ(s->meshes[0].name, "character#0");
    EXPECT_EQ(s->meshes[0].indices, m.primitives[0].indices);
    EXPECT_LT(maxDistance(s->meshes[0].positions, skinnedAt(m, animIndex(m, "walk"), 0.3)), 1e-6f);
    sel.name = "wave";
    EXPECT_TRUE(evaluateAnimatedGltf(m, sel, 5.0).isOk());
}

TEST(BuiltinFlag, CageRefinesAtEveryLevel) {
    const SubdivCage cage = builtinFlagCage();
    EXPECT_EQ(cage.points.size(), 54u);
    EXPECT_EQ(cage.faceVertexCounts.size(), 40u);
    for (int level : {1, 2, 3, 4}) {
        Result<SubdivSurface> s = SubdivSurface::create(cage, level);
        ASSERT_TRUE(s.isOk()) << "level " << level << ": " << s.status().message();
        EXPECT_EQ(s->triangleCount(), 40u * 2u << (2 * level));
        std::vector<glm::vec3> refined;
        ASSERT_TRUE(s->refineCpu(cage.points, refined).isOk());
        glm::vec3 lo(INFINITY), hi(-INFINITY);
        for (const glm::vec3& p : refined) {
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
        // EdgeAndCorner: the refined flag keeps the cage's rectangle.
        EXPECT_NEAR(lo.x, 0.0f, 1e-5f);
        EXPECT_NEAR(hi.x, kBuiltinFlagWidth, 1e-5f);
        EXPECT_NEAR(lo.y, kBuiltinFlagBottom, 1e-5f);
        EXPECT_NEAR(hi.y, kBuiltinFlagBottom + kBuiltinFlagHeight, 1e-5f);
    }
}

TEST(BuiltinFlag, PoleStillOthersMovePeriodic) {
    const SubdivCage cage = builtinFlagCage();
    std::vector<glm::vec3> a, b;
    float moved = 0.0f;
    for (int k = 0; k < 12; ++k) {
        const double t = 0.37 * k;
        builtinFlagPoints(cage, t, a);
        ASSERT_EQ(a.size(), cage.points.size());
        for (std::size_t i = 0; i < a.size(); ++i) {
            if (cage.points[i].x == 0.0f) {
                ASSERT_EQ(a[i], cage.points[i]) << "pole point " << i << " moved at t = " << t;
            } else {
                moved = std::max(moved, glm::length(a[i] - cage.points[i]));
                ASSERT_LT(glm::length(a[i] - cage.points[i]), 0.2f);
            }
        }
        builtinFlagPoints(cage, t + kBuiltinFlagPeriod, b);
        EXPECT_LT(maxDistance(a, b), 1e-5f) << "t = " << t;
        builtinFlagPoints(cage, t + 0.5 * kBuiltinFlagPeriod, b);
        EXPECT_GT(maxDistance(a, b), 0.05f) << "t = " << t;
    }
    EXPECT_GT(moved, 0.08f);
    // The animated cage still refines (the topology is the cage's).
    Result<SubdivSurface> s = SubdivSurface::create(cage, 2);
    ASSERT_TRUE(s.isOk());
    std::vector<glm::vec3> refined;
    EXPECT_TRUE(s->refineCpu(a, refined).isOk());
}

TEST(BuiltinAnimated, DynamicSceneBuildsCharacterAndFlagOnCpu) {
    BuilderDesc desc;
    desc.backend = Backend::Cpu;
    auto created = DynamicScene::create(desc);
    ASSERT_TRUE(created.isOk()) << created.status().message();
    DynamicScene& scene = **created;

    const AnimatedModel character = builtinCharacter();
    const AnimatedPrimitive& body = character.primitives[0];
    const int walk = animIndex(character, "walk");
    Pose pose;
    std::vector<glm::mat4> joints;
    evaluatePose(character, walk, 0.0, TimeMode::Loop, pose);
    jointMatrices(character, body, pose, joints);
    auto mesh = scene.addSkinnedMesh(body.positions, body.joints, body.weights, std::uint32_t(joints.size()), body.indices, body.name);
    ASSERT_TRUE(mesh.isOk()) << mesh.status().message();
    auto inst = scene.addInstance(*mesh, glm::translate(glm::mat4(1.0f), glm::vec3(-1.0f, 0.0f, 1.5f)));
    ASSERT_TRUE(inst.isOk());

    const SubdivCage cage = builtinFlagCage();
    auto surface = SubdivSurface::create(cage, 2);
    ASSERT_TRUE(surface.isOk()) << surface.status().message();
    auto flag = scene.addSubdivMesh(*surface, cage.points, kBuiltinFlagName);
    ASSERT_TRUE(flag.isOk()) << flag.status().message();
    ASSERT_TRUE(scene.addInstance(*flag, glm::translate(glm::mat4(1.0f), glm::vec3(1.0f, 0.0f, 1.5f))).isOk());
    EXPECT_EQ(scene.triangleCount(), character.triangleCount() + surface->triangleCount());

    std::vector<glm::vec3> points;
    std::uint64_t bricks[2] = {0, 0};
    for (int f = 0; f < 2; ++f) {
        const double t = 0.3 * f;
        evaluatePose(character, walk, t, TimeMode::Loop, pose);
        jointMatrices(character, body, pose, joints);
        ASSERT_TRUE(scene.setJointMatrices(*inst, joints).isOk());
        builtinFlagPoints(cage, t, points);
        ASSERT_TRUE(scene.setCagePoints(*flag, points).isOk());
        Status s = scene.build(GridSpec::fit(128));
        ASSERT_TRUE(s.isOk()) << s.message();
        const BuildStats& st = scene.builder().stats();
        EXPECT_GT(st.bricks, 0u);
        EXPECT_EQ(st.rejectedTriangles, 0u);
        EXPECT_EQ(st.inputTriangles, scene.triangleCount());
        bricks[f] = st.bricks;
    }
    EXPECT_EQ(scene.deformedInstances(), 2u);  // both moved in the second frame
    EXPECT_GT(bricks[1], 0u);
}
