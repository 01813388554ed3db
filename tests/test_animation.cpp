// glTF animation: loading skins and animations, sampling against hand-computed values (SimpleSkin,
// RiggedSimple, synthesized STEP / CUBICSPLINE files), bad input, and the OpenVDB sandwich on the
// CPU-skinned triangles of every skinned model at several times.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <tuple>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <gtest/gtest.h>

#include "assets.h"
#include "brickvox/animation.h"
#include "brickvox/builder.h"
#include "brickvox/io.h"
#ifdef BVX_TEST_VDB
#include "brickvox/vdb.h"
#endif
#include "gltf_synth.h"

using bvxtest::SynthGltf;
using bvxtest::TempDir;
using glm::dvec3;
using glm::dvec4;

namespace {

const char* const kSkinned[] = {"gltf/SimpleSkin/SimpleSkin.gltf", "gltf/RiggedSimple/RiggedSimple.glb",
                                "gltf/RiggedFigure/RiggedFigure.glb", "gltf/CesiumMan/CesiumMan.glb"};

bvx::AnimatedModel load(const std::string& path) {
    bvx::Result<bvx::AnimatedModel> m = bvx::loadAnimatedGltf(path);
    EXPECT_TRUE(m.isOk()) << m.status().message();
    return m ? std::move(m.value()) : bvx::AnimatedModel{};
}

bvx::Pose pose(const bvx::AnimatedModel& m, double t, bvx::TimeMode mode = bvx::TimeMode::Loop, int anim = 0) {
    bvx::Pose p;
    bvx::evaluatePose(m, anim, t, mode, p);
    return p;
}

// glm::dquat as (x, y, z, w).
dvec4 xyzw(const glm::dquat& q) { return dvec4(q.x, q.y, q.z, q.w); }

// Quaternions as rotations: q and -q are equal.
void expectSameRotation(dvec4 got, dvec4 want, double tol, const std::string& what) {
    want /= glm::length(want);
    EXPECT_NEAR(std::abs(glm::dot(got, want)), 1.0, tol) << what << ": got (" << got.x << "," << got.y << "," << got.z
                                                         << "," << got.w << ") want (" << want.x << "," << want.y
                                                         << "," << want.z << "," << want.w << ")";
    EXPECT_NEAR(glm::length(got), 1.0, 1e-12) << what;
}

void expectVec(dvec3 got, dvec3 want, double tol, const std::string& what) {
    EXPECT_NEAR(got.x, want.x, tol) << what;
    EXPECT_NEAR(got.y, want.y, tol) << what;
    EXPECT_NEAR(got.z, want.z, tol) << what;
}

// Rotation about z by `angle` as (x, y, z, w): the hand formula, independent of any slerp.
dvec4 zRotation(double angle) { return dvec4(0, 0, std::sin(angle / 2), std::cos(angle / 2)); }
double zAngle(double z, double w) { return 2.0 * std::atan2(z, w); }

// An independent slerp on (x,y,z,w): normalize, take the short arc, sin-weighted sum.
dvec4 handSlerp(dvec4 a, dvec4 b, double u) {
    a /= glm::length(a);
    b /= glm::length(b);
    double d = glm::dot(a, b);
    if (d < 0) b = -b, d = -d;
    double th = std::acos(std::min(d, 1.0));
    if (th < 1e-9) return glm::normalize((1 - u) * a + u * b);
    return glm::normalize((std::sin((1 - u) * th) * a + std::sin(u * th) * b) / std::sin(th));
}

}  // namespace

// ---------------------------------------------------------------- the assets

TEST(AnimationLoad, SkinnedAssets) {
    for (const char* rel : kSkinned) {
        const std::string path = bvxtest::asset(rel);
        BVX_REQUIRE_ASSET(path);
        bvx::AnimatedModel m = load(path);
        bvx::Result<bvx::Scene> still = bvx::loadGltf(path);
        ASSERT_TRUE(still.isOk()) << still.status().message();
        ASSERT_EQ(m.primitives.size(), still->meshes.size()) << rel;
        ASSERT_FALSE(m.animations.empty()) << rel;
        for (const std::string& w : m.warnings) std::printf("  %s: warning: %s\n", rel, w.c_str());
        for (std::size_t i = 0; i < m.primitives.size(); ++i) {
            const bvx::AnimatedPrimitive& p = m.primitives[i];
            EXPECT_EQ(p.name, still->meshes[i].name) << rel;
            EXPECT_EQ(p.indices, still->meshes[i].indices) << rel;
            ASSERT_GE(p.skin, 0) << rel;
            const std::size_t jc = m.skins[std::size_t(p.skin)].joints.size();
            ASSERT_EQ(p.joints.size(), p.positions.size());
            ASSERT_EQ(p.weights.size(), p.positions.size());
            for (std::size_t v = 0; v < p.positions.size(); ++v) {
                const glm::vec4 w = p.weights[v];
                EXPECT_NEAR(w.x + w.y + w.z + w.w, 1.0, 1e-6) << rel << " vertex " << v;
                for (int c = 0; c < 4; ++c) EXPECT_LE(p.joints[v][c], jc) << rel << " vertex " << v;
            }
        }
        std::printf("  %s: %zu primitives, %zu triangles, %zu nodes, %zu joints, %zu animations, %.4f s\n", rel,
                    m.primitives.size(), m.triangleCount(), m.nodes.size(), m.skins[0].joints.size(),
                    m.animations.size(), m.animations[0].duration);
    }
}

TEST(AnimationLoad, BoxAnimatedIsRigid) {
    const std::string path = bvxtest::asset("gltf/BoxAnimated/BoxAnimated.glb");
    BVX_REQUIRE_ASSET(path);
    bvx::AnimatedModel m = load(path);
    ASSERT_EQ(m.primitives.size(), 2u);
    for (const auto& p : m.primitives) {
        EXPECT_EQ(p.skin, -1);
        EXPECT_TRUE(p.joints.empty());
        EXPECT_TRUE(p.weights.empty());
    }
    ASSERT_EQ(m.animations.size(), 1u);
    EXPECT_EQ(m.animations[0].channels.size(), 2u);
    EXPECT_NEAR(m.animations[0].duration, 3.708329916000366, 1e-12);
}

// Rigid primitives at the rest pose are exactly what the static loader gives (which applies node
// transforms to every mesh). Skinned ones agree with it only where the inverse bind matrices undo
// the joints' rest transforms relative to the mesh node: true of SimpleSkin, RiggedFigure and
// CesiumMan; RiggedSimple's are relative to its root 'Z_UP' instead, so by glTF's rule (the mesh
// node's own transform is ignored) its skinned rest pose is Z_UP * bind, not Z_UP * Armature * bind
// (the static pose turned 90 degrees about the cylinder's axis).
TEST(AnimationLoad, RestPoseAgainstStaticLoader) {
    for (const char* rel : kAllModels) {
        const std::string path = bvxtest::asset(rel);
        if (path.find(".obj") != std::string::npos) continue;
        BVX_REQUIRE_ASSET(path);
        bvx::AnimatedModel m = load(path);
        bvx::AnimationSelect rest;
        rest.index = bvx::AnimationSelect::kRestPose;
        bvx::Result<bvx::Scene> a = bvx::evaluateAnimatedGltf(m, rest, 0.0);
        bvx::Result<bvx::Scene> s = bvx::loadGltf(path);
        ASSERT_TRUE(a.isOk() && s.isOk());
        ASSERT_EQ(a->meshes.size(), s->meshes.size()) << rel;
        const bool riggedSimple = std::string(rel).find("RiggedSimple") != std::string::npos;
        for (std::size_t i = 0; i < a->meshes.size(); ++i) {
            const auto& pa = a->meshes[i].positions;
            const auto& ps = s->meshes[i].positions;
            ASSERT_EQ(pa.size(), ps.size());
            const glm::dmat4 zUp = m.nodes[0].rest.toMatrix();
            bvx::Bounds b;
            double dev = 0, devZUp = 0;
            for (std::size_t v = 0; v < pa.size(); ++v) {
                b.extend(ps[v]);
                dev = std::max(dev, double(glm::length(pa[v] - ps[v])));
                const dvec3 z(zUp * dvec4(dvec3(m.primitives[i].positions[v]), 1.0));
                devZUp = std::max(devZUp, glm::length(dvec3(pa[v]) - z));
            }
            const double extent = glm::length(b.hi - b.lo);
            if (m.primitives[i].skin >= 0)
                std::printf("  %s %s: skinned rest pose vs static: max deviation %.3g (extent %.3g)\n", rel,
                            a->meshes[i].name.c_str(), dev, extent);
            if (riggedSimple) {
                EXPECT_NEAR(dev, std::sqrt(2.0), 1e-3) << rel;  // radius-1 cylinder turned 90 degrees
                EXPECT_LE(devZUp, 1e-6 * extent) << rel;
            } else {
                EXPECT_LE(dev, 1e-6 * extent) << rel << " " << a->meshes[i].name;
            }
        }
    }
}

// ---------------------------------------------------------------- sampling, SimpleSkin

// SimpleSkin: node 2 rotates about z, keys every 0.5 s (raw, slightly non-unit):
// 0:(0,0,0,1) 1:(0,0,.383,.924) 2,3:(0,0,.707,.707) 4:(0,0,.383,.924) 5,6:(0,0,0,1)
// 7:(0,0,-.383,.924) 8,9:(0,0,-.707,.707) 10:(0,0,-.383,.924) 11:(0,0,0,1); duration 5.5 s.
TEST(AnimationSample, SimpleSkinHandValues) {
    const std::string path = bvxtest::asset("gltf/SimpleSkin/SimpleSkin.gltf");
    BVX_REQUIRE_ASSET(path);
    bvx::AnimatedModel m = load(path);
    ASSERT_EQ(m.animations.size(), 1u);
    EXPECT_NEAR(m.animations[0].duration, 5.5, 0);
    const double a1 = zAngle(0.382999986410141, 0.9240000247955322);  // key 1, about 45 degrees
    const double a2 = zAngle(0.7070000171661377, 0.7070000171661377);  // exactly 90 degrees
    auto rot = [&](double t, bvx::TimeMode mode) { return xyzw(pose(m, t, mode).local[2].rotation); };
    using bvx::TimeMode;
    // Between keys 0 and 1: a z rotation is slerped by its angle.
    expectSameRotation(rot(0.125, TimeMode::Loop), zRotation(0.25 * a1), 1e-12, "t=0.125");
    expectSameRotation(rot(0.25, TimeMode::Clamp), zRotation(0.5 * a1), 1e-12, "t=0.25");
    // On a key: that key, normalized.
    expectSameRotation(rot(1.0, TimeMode::Loop), zRotation(a2), 1e-12, "t=1.0 (key 2)");
    EXPECT_NEAR(a2, M_PI / 2, 1e-12);
    // Between the equal keys 2 and 3.
    expectSameRotation(rot(1.3, TimeMode::Loop), zRotation(a2), 1e-12, "t=1.3");
    // Between keys 7 and 8 (negative angles).
    const double a7 = zAngle(-0.382999986410141, 0.9240000247955322);
    expectSameRotation(rot(3.75, TimeMode::Loop), zRotation(a7 + 0.5 * (-a2 - a7)), 1e-12, "t=3.75");
    // Past the end: looped 7.0 -> 1.5 (key 3); clamped -> the last key (identity).
    expectSameRotation(rot(7.0, TimeMode::Loop), zRotation(a2), 1e-12, "t=7 looped");
    expectSameRotation(rot(7.0, TimeMode::Clamp), zRotation(0), 1e-12, "t=7 clamped");
    // Looped 6.625 -> 1.125, a quarter into 45 -> 90 degrees... but keys 2,3 are both 90: use 5.5 + 0.25.
    expectSameRotation(rot(5.75, TimeMode::Loop), zRotation(0.5 * a1), 1e-12, "t=5.75 looped");
    // Before the start: looped -0.25 -> 5.25, half-way from key 10 to the identity; clamped: key 0.
    const double a10 = zAngle(-0.382999986410141, 0.9240000247955322);
    expectSameRotation(rot(-0.25, TimeMode::Loop), zRotation(0.5 * a10), 1e-12, "t=-0.25 looped");
    expectSameRotation(rot(-0.25, TimeMode::Clamp), zRotation(0), 1e-12, "t=-0.25 clamped");
    // The unanimated joint keeps its rest translation.
    expectVec(pose(m, 1.0).local[2].translation, dvec3(0, 1, 0), 0, "node 2 translation");

    // Skinned vertex 6 (-0.5, 1.5, 0), weights 0.25 (joint node 1, identity) and 0.75 (node 2,
    // pivot (0,1,0)). At t = 1 node 2 is turned 90 degrees: 0.25 p + 0.75 (R90 (p - pivot) + pivot).
    bvx::AnimationSelect sel;
    bvx::Result<bvx::Scene> s = bvx::evaluateAnimatedGltf(m, sel, 1.0);
    ASSERT_TRUE(s.isOk()) << s.status().message();
    ASSERT_EQ(s->meshes.size(), 1u);
    expectVec(dvec3(s->meshes[0].positions[6]), dvec3(-0.5, 0.75, 0), 1e-6, "vertex 6 at t=1");
    expectVec(dvec3(s->meshes[0].positions[9]), dvec3(-1.0, 1.5, 0), 1e-6, "vertex 9 at t=1");  // (.5,2) fully on node 2
    expectVec(dvec3(s->meshes[0].positions[0]), dvec3(-0.5, 0, 0), 0, "vertex 0 at t=1");
}

// ---------------------------------------------------------------- sampling, RiggedSimple

// RiggedSimple: node 4 'Bone.001' has LINEAR T/R/S on 50 keys from 1/24 s to 2.0833 s. Raw keys
// (printed from the file):
namespace rs {
const double t8 = 0.3750000298023224, t9 = 0.41666659712791443, t0 = 0.04166661947965622;
const double duration = 2.0833330154418945;
const dvec3 T0(-3.4530497493474865e-14, 0.027977488934993744, 4.187077045440674);
const dvec3 T8(-1.245970015530118e-13, 0.02797750011086464, 4.187077045440674);
const dvec3 T9(-1.3586600919844594e-13, 0.027977509424090385, 4.187077045440674);
const dvec4 R0(-4.6566102085421335e-09, 0.0002899225219152868, 4.162090377207717e-12, -0.9999999403953552);
const dvec4 R8(0.0994371846318245, 0.0002884858113247901, -2.882915396185126e-05, -0.9950438141822815);
const dvec4 R9(0.11192873120307922, 0.00028810082585550845, -3.24506800097879e-05, -0.9937162399291992);
const dvec4 R11(0.13688841462135315, 0.0002871935139410198, -3.968711826018989e-05, -0.9905864596366882);
const dvec3 S8(1.0000001192092896, 0.9999999403953552, 0.9999999403953552);
const dvec3 S9(1.0000001192092896, 1.0, 1.0);
const dvec3 S49(1.0000001192092896, 0.9999999403953552, 1.0);
}  // namespace rs

TEST(AnimationSample, RiggedSimpleHandValues) {
    const std::string path = bvxtest::asset("gltf/RiggedSimple/RiggedSimple.glb");
    BVX_REQUIRE_ASSET(path);
    bvx::AnimatedModel m = load(path);
    ASSERT_EQ(m.animations.size(), 1u);
    EXPECT_NEAR(m.animations[0].duration, rs::duration, 0);
    using bvx::TimeMode;
    // Between keys 8 and 9.
    const double t = 0.4, u = (t - rs::t8) / (rs::t9 - rs::t8);
    bvx::Pose p = pose(m, t);
    const bvx::NodeTransform& l = p.local[4];
    expectVec(l.translation, (1 - u) * rs::T8 + u * rs::T9, 1e-15, "T at 0.4");
    expectVec(l.scale, (1 - u) * rs::S8 + u * rs::S9, 1e-15, "S at 0.4");
    const dvec4 r = xyzw(l.rotation), want = handSlerp(rs::R8, rs::R9, u);
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(r[c], want[c], 1e-12) << "R at 0.4, component " << c;
    // On key 11 (t = 0.5): the key itself.
    expectSameRotation(xyzw(pose(m, 0.5).local[4].rotation), rs::R11, 1e-14, "R on key 11");
    // Before the first key (t < 1/24): the first key.
    expectVec(pose(m, 0.02).local[4].translation, rs::T0, 0, "T before the first key");
    expectSameRotation(xyzw(pose(m, 0.02).local[4].rotation), rs::R0, 1e-14, "R before the first key");
    // Past the end: clamped -> key 49; looped (duration + 0.4) -> as at 0.4.
    expectVec(pose(m, 3.0, TimeMode::Clamp).local[4].scale, rs::S49, 0, "S clamped past the end");
    bvx::Pose pl = pose(m, rs::duration + 0.4, TimeMode::Loop);
    expectVec(pl.local[4].translation, l.translation, 1e-12, "T looped");
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(xyzw(pl.local[4].rotation)[c], r[c], 1e-6) << "R looped " << c;

    // The joint matrix of 'Bone.001' from the raw node matrices: Z_UP * Armature * Bone * TRS(0.4) * IBM[1].
    auto mat = [](std::vector<double> v) { return glm::make_mat4(v.data()); };
    const glm::dmat4 zUp = mat({1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1});
    const glm::dmat4 arm = mat({-4.3711398944878965e-08, -1, 0, 0, 1, -4.3711398944878965e-08, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
    const glm::dmat4 bone = mat({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1.3597299641787686e-07, -4.1803297996521, 1});
    const glm::dmat4 ibm1(glm::make_mat4(std::vector<float>{0, 1, 0, 0, -0.9999998211860657f, 0, 0.0005798449856229126f, 0,
                                                            0.0005798449856229126f, 0, 0.9999998211860657f, 0,
                                                            -3.912100055458723e-06f, -0.02797728031873703f,
                                                            -0.006746708881109953f, 1}
                                             .data()));
    const glm::dquat q(want.w, want.x, want.y, want.z);
    const glm::dmat4 trs = glm::scale(glm::translate(glm::dmat4(1), (1 - u) * rs::T8 + u * rs::T9) * glm::mat4_cast(q),
                                      (1 - u) * rs::S8 + u * rs::S9);
    const glm::dmat4 expect = zUp * arm * bone * trs * ibm1;
    std::vector<glm::mat4> jm;
    bvx::jointMatrices(m, m.primitives[0], p, jm);
    ASSERT_EQ(jm.size(), 3u);  // two joints + the node joint
    for (int c = 0; c < 4; ++c)
        for (int r2 = 0; r2 < 4; ++r2) EXPECT_NEAR(jm[1][c][r2], expect[c][r2], 1e-6) << c << "," << r2;
}

TEST(AnimationSample, BoxAnimatedRigidNodes) {
    const std::string path = bvxtest::asset("gltf/BoxAnimated/BoxAnimated.glb");
    BVX_REQUIRE_ASSET(path);
    bvx::AnimatedModel m = load(path);
    // Node 0 translation keys (0, 1.25, 2.5, 3.708) s: y 0, 2.52, 2.52, 0. Node 2 rotation keys
    // (1.25, 2.5) s: (-0,-0,-0,-1) -> (1, 0, 0, 4.5e-11), dot < 0: the short arc turns about +x.
    const double t = 1.875;  // rotation half-way; translation on its flat stretch
    bvx::AnimationSelect sel;
    bvx::Result<bvx::Scene> s = bvx::evaluateAnimatedGltf(m, sel, t);
    bvx::Result<bvx::Scene> still = bvx::loadGltf(path);
    ASSERT_TRUE(s.isOk() && still.isOk());
    // inner_box: world = T(0, 2.52, 0) * R_node0(identity) * R_x(90 degrees) (node 2's rest rotation is replaced).
    const glm::dmat4 w = glm::rotate(glm::translate(glm::dmat4(1), dvec3(0, 2.5199999809265137, 0)), M_PI / 2, dvec3(1, 0, 0));
    bvx::AnimationSelect rest;
    rest.index = bvx::AnimationSelect::kRestPose;
    bvx::Result<bvx::Scene> r = bvx::evaluateAnimatedGltf(m, rest, 0);
    ASSERT_TRUE(r.isOk());
    std::size_t inner = s->meshes[0].name.rfind("inner_box", 0) == 0 ? 0 : 1;
    ASSERT_EQ(s->meshes[inner].name, "inner_box#0");
    for (std::size_t v = 0; v < s->meshes[inner].positions.size(); ++v) {
        const dvec3 p0(r->meshes[inner].positions[v]);  // rest: node rotations are +-identity
        expectVec(dvec3(s->meshes[inner].positions[v]), dvec3(w * dvec4(p0, 1)), 1e-6, "inner box vertex");
    }
    // outer_box (node 3) is not animated: it equals the static loader at any time.
    for (std::size_t v = 0; v < s->meshes[1 - inner].positions.size(); ++v)
        EXPECT_EQ(s->meshes[1 - inner].positions[v], still->meshes[1 - inner].positions[v]);
}

// ---------------------------------------------------------------- synthesized samplers

namespace {

// A file with one node (0) animated by one sampler: `times`, `values` (floats of `type`).
std::string samplerFile(const TempDir& dir, const std::vector<float>& times, const std::vector<float>& values,
                        const char* type, const char* interpolation, const char* path, const char* name = "one") {
    SynthGltf g;
    int in = g.floats(times, "SCALAR");
    int out = g.floats(values, type);
    g.nodes = "{\"name\":\"animated\"}";
    g.animations = bvxtest::oneChannelAnimation(in, out, interpolation, 0, path);
    return dir.write(std::string(name) + ".gltf", g.json());
}

}  // namespace

TEST(AnimationSample, CubicSplineTranslation) {
    TempDir dir;
    // Keys at 1 s and 3 s (t_d = 2): (in-tangent, value, out-tangent) per key; the first
    // in-tangent and last out-tangent are unused (set to 9s to prove it).
    const std::string f = samplerFile(dir, {1, 3}, {9, 9, 9, 0, 0, 0, 1, 2, 0, /**/ 0, -1, 3, 4, 2, 1, 9, 9, 9}, "VEC3",
                                      "CUBICSPLINE", "translation");
    bvx::AnimatedModel m = load(f);
    ASSERT_EQ(m.animations.size(), 1u);
    EXPECT_EQ(m.animations[0].samplers[0].interpolation, bvx::Interpolation::CubicSpline);
    auto T = [&](double t) { return pose(m, t, bvx::TimeMode::Clamp).local[0].translation; };
    // u = 1/2: h00 = h01 = 1/2, h10 = 1/8, h11 = -1/8; tangents times t_d = 2:
    // 0.5 v0 + 0.25 b0 + 0.5 v1 - 0.25 a1 = (2.25, 1.75, -0.25).
    expectVec(T(2.0), dvec3(2.25, 1.75, -0.25), 1e-12, "u=1/2");
    // u = 1/4: h00 = 27/32, h10 = 9/64, h01 = 5/32, h11 = -3/64:
    // 5/32 (4,2,1) + 9/32 (1,2,0) - 3/32 (0,-1,3) = (0.90625, 0.96875, -0.125).
    expectVec(T(1.5), dvec3(0.90625, 0.96875, -0.125), 1e-12, "u=1/4");
    expectVec(T(1.0), dvec3(0, 0, 0), 0, "on the first key");
    expectVec(T(3.0), dvec3(4, 2, 1), 0, "on the last key");
    expectVec(T(0.2), dvec3(0, 0, 0), 0, "before the first key: its value, not a tangent");
    expectVec(T(7.0), dvec3(4, 2, 1), 0, "clamped past the end");
    // Looped: duration 3 s, 5 s -> 2 s.
    expectVec(pose(m, 5.0, bvx::TimeMode::Loop).local[0].translation, dvec3(2.25, 1.75, -0.25), 1e-12, "looped");
}

TEST(AnimationSample, CubicSplineRotationIsNormalized) {
    TempDir dir;
    const float h = std::sqrt(0.5f);
    const std::string f = samplerFile(dir, {0, 1}, {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, /**/ 0, 0, 0, 0, 0, 0, h, h, 0, 0, 0, 0},
                                      "VEC4", "CUBICSPLINE", "rotation");
    bvx::AnimatedModel m = load(f);
    // Zero tangents, u = 1/2: (identity + 90 degrees) / 2, normalized = 45 degrees about z.
    expectSameRotation(xyzw(pose(m, 0.5).local[0].rotation), zRotation(M_PI / 4), 1e-7, "cubic rotation");
}

TEST(AnimationSample, Step) {
    TempDir dir;
    const std::string f = samplerFile(dir, {0, 1, 2}, {0, 0, 0, 1, 1, 1, 2, 2, 2}, "VEC3", "STEP", "scale");
    bvx::AnimatedModel m = load(f);
    auto S = [&](double t, bvx::TimeMode mode) { return pose(m, t, mode).local[0].scale.x; };
    using bvx::TimeMode;
    EXPECT_EQ(S(0.99, TimeMode::Clamp), 0.0);
    EXPECT_EQ(S(1.0, TimeMode::Clamp), 1.0);  // on a key: that key
    EXPECT_EQ(S(1.999, TimeMode::Clamp), 1.0);
    EXPECT_EQ(S(2.0, TimeMode::Clamp), 2.0);
    EXPECT_EQ(S(5.0, TimeMode::Clamp), 2.0);  // past the end: the last key
    EXPECT_EQ(S(5.0, TimeMode::Loop), 1.0);   // 5 mod 2 = 1
    EXPECT_EQ(S(4.5, TimeMode::Loop), 0.0);   // 0.5
    EXPECT_EQ(S(2.0, TimeMode::Loop), 0.0);   // the loop restarts at the duration
}

TEST(AnimationSample, SlerpTakesTheShortArc) {
    TempDir dir;
    // 0 -> 120 degrees about z, the second key stored negated (dot < 0).
    const float s60 = std::sin(float(M_PI) / 3), c60 = std::cos(float(M_PI) / 3);
    const std::string f = samplerFile(dir, {0, 1}, {0, 0, 0, 1, 0, 0, -s60, -c60}, "VEC4", "LINEAR", "rotation");
    bvx::AnimatedModel m = load(f);
    expectSameRotation(xyzw(pose(m, 0.5).local[0].rotation), zRotation(M_PI / 3), 1e-7, "half-way is 60 degrees");
    expectSameRotation(xyzw(pose(m, 0.25).local[0].rotation), zRotation(M_PI / 6), 1e-7, "a quarter is 30 degrees");
}

TEST(AnimationSample, NormalizedIntegerRotations) {
    TempDir dir;
    SynthGltf g;
    int in = g.floats({0, 1}, "SCALAR");
    int out = g.add(std::vector<std::int16_t>{0, 0, 0, 32767, 0, 0, 23170, 23170}, bvxtest::kShort, 2, "VEC4", true);
    g.nodes = "{}";
    g.animations = bvxtest::oneChannelAnimation(in, out, "LINEAR", 0, "rotation");
    bvx::AnimatedModel m = load(dir.write("short.gltf", g.json()));
    expectSameRotation(xyzw(pose(m, 1.0, bvx::TimeMode::Clamp).local[0].rotation), zRotation(M_PI / 2), 1e-9, "key 1");
    expectSameRotation(xyzw(pose(m, 0.5).local[0].rotation), zRotation(M_PI / 4), 1e-9, "half-way");
}

TEST(AnimationChoice, ByNameAndIndex) {
    TempDir dir;
    SynthGltf g;
    int in = g.floats({0, 1}, "SCALAR");
    int a = g.floats({0, 0, 0, 1, 0, 0}, "VEC3");
    int b = g.floats({0, 0, 0, 0, 5, 0}, "VEC3");
    g.nodes = "{}";
    g.animations = bvxtest::oneChannelAnimation(in, a, "LINEAR", 0, "translation", "walk") + "," +
                   bvxtest::oneChannelAnimation(in, b, "LINEAR", 0, "translation", "jump");
    bvx::AnimatedModel m = load(dir.write("two.gltf", g.json()));
    ASSERT_EQ(m.animations.size(), 2u);
    bvx::AnimationSelect sel;
    sel.name = "jump";
    bvx::Result<bvx::Pose> p = bvx::evaluatePose(m, sel, 0.5);
    ASSERT_TRUE(p.isOk()) << p.status().message();
    expectVec(p->local[0].translation, dvec3(0, 2.5, 0), 1e-12, "jump by name");
    sel.name.clear();
    sel.index = 0;
    expectVec(bvx::evaluatePose(m, sel, 0.5)->local[0].translation, dvec3(0.5, 0, 0), 1e-12, "walk by index");
    sel.index = bvx::AnimationSelect::kRestPose;
    expectVec(bvx::evaluatePose(m, sel, 0.5)->local[0].translation, dvec3(0, 0, 0), 0, "rest pose");
    sel.index = 2;
    bvx::Result<int> bad = bvx::findAnimation(m, sel);
    ASSERT_FALSE(bad.isOk());
    EXPECT_EQ(bad.status().code(), bvx::ErrorCode::InvalidArgument);
    EXPECT_NE(bad.status().message().find("animation index 2 out of range (2 animations)"), std::string::npos)
        << bad.status().message();
    sel.name = "run";
    bad = bvx::findAnimation(m, sel);
    ASSERT_FALSE(bad.isOk());
    EXPECT_NE(bad.status().message().find("no animation named 'run' (has 'walk', 'jump')"), std::string::npos)
        << bad.status().message();
    sel.name.clear();
    sel.index = 0;
    EXPECT_EQ(bvx::evaluatePose(m, sel, std::nan("")).status().code(), bvx::ErrorCode::InvalidArgument);
    // Index 0 on a model without animations is its rest pose.
    const std::string box = bvxtest::asset("gltf/Box/Box.glb");
    if (std::filesystem::exists(box)) {
        EXPECT_EQ(*bvx::findAnimation(load(box), bvx::AnimationSelect{}), -1);
    }
}

// ---------------------------------------------------------------- synthesized skins, bad input

namespace {

// Four vertices (0,0,0) (1,0,0) (0,2,0) (1,2,0), two triangles, skinned by joints node 1 (at the
// origin) and node 2 (at (0,1,0), its child), inverse binds identity and T(0,-1,0). Animation
// "bend": node 2 turns 0 -> 90 degrees about z over 1 s. Mesh node 0 carries `meshNode` fields.
struct SkinnedFile {
    std::vector<std::uint16_t> joints = {0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    std::vector<float> weights = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    std::vector<std::uint8_t> weightsU8;  // when set: normalized unsigned byte weights
    bool jointsU8 = false;
    bool ibm = true;
    int ibmCount = 2;
    std::string meshNode;           // e.g. ",\"translation\":[10,0,0]"
    std::string primitiveExtra;     // e.g. ",\"targets\":[...]"
    std::string extraAnimations;    // appended to the animations array
    std::string channelTarget = "\"node\":2,\"path\":\"rotation\"";
    bool dropWeights = false;

    std::string write(const TempDir& dir, const std::string& name) const {
        SynthGltf g;
        int pos = g.floats({0, 0, 0, 1, 0, 0, 0, 2, 0, 1, 2, 0}, "VEC3");
        int idx = g.add(std::vector<std::uint16_t>{0, 1, 2, 2, 1, 3}, bvxtest::kUShort, 6, "SCALAR");
        int jnt = jointsU8 ? g.add(std::vector<std::uint8_t>(joints.begin(), joints.end()), bvxtest::kUByte, 4, "VEC4")
                           : g.add(joints, bvxtest::kUShort, 4, "VEC4");
        int wgt = weightsU8.empty() ? g.floats(weights, "VEC4") : g.add(weightsU8, bvxtest::kUByte, 4, "VEC4", true);
        std::vector<float> m = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1};
        m.resize(16 * std::size_t(ibmCount));
        int inv = g.floats(m, "MAT4");
        const float h = std::sqrt(0.5f);
        int in = g.floats({0, 1}, "SCALAR");
        int out = g.floats({0, 0, 0, 1, 0, 0, h, h}, "VEC4");
        g.nodes = "{\"name\":\"body\",\"mesh\":0,\"skin\":0" + meshNode +
                  "},{\"name\":\"root\",\"children\":[2]},{\"name\":\"tip\",\"translation\":[0,1,0]}";
        g.scenes = "{\"nodes\":[0,1]}";
        g.meshes = "{\"name\":\"strip\",\"primitives\":[{\"attributes\":{\"POSITION\":" + std::to_string(pos) +
                   ",\"JOINTS_0\":" + std::to_string(jnt) +
                   (dropWeights ? "" : ",\"WEIGHTS_0\":" + std::to_string(wgt)) + "},\"indices\":" + std::to_string(idx) +
                   primitiveExtra + "}]}";
        g.skins = "{\"name\":\"rig\",\"joints\":[1,2]" + (ibm ? ",\"inverseBindMatrices\":" + std::to_string(inv) : "") + "}";
        g.animations = "{\"name\":\"bend\",\"samplers\":[{\"input\":" + std::to_string(in) + ",\"output\":" +
                       std::to_string(out) + "}],\"channels\":[{\"sampler\":0,\"target\":{" + channelTarget + "}}]}" +
                       extraAnimations;
        return dir.write(name, g.json());
    }
};

std::vector<glm::vec3> skinnedAt(const bvx::AnimatedModel& m, double t) {
    bvx::AnimationSelect sel;
    sel.mode = bvx::TimeMode::Clamp;  // "bend" lasts 1 s: looped, t = 1 would be its start
    bvx::Result<bvx::Scene> s = bvx::evaluateAnimatedGltf(m, sel, t);
    EXPECT_TRUE(s.isOk()) << s.status().message();
    return s && !s->meshes.empty() ? s->meshes[0].positions : std::vector<glm::vec3>{};
}

// Loading must fail with `code` and a message containing every one of `parts`.
void expectError(const std::string& path, bvx::ErrorCode code, std::initializer_list<const char*> parts) {
    bvx::Result<bvx::AnimatedModel> m = bvx::loadAnimatedGltf(path);
    ASSERT_FALSE(m.isOk()) << path;
    EXPECT_EQ(m.status().code(), code) << m.status().message();
    for (const char* p : parts) EXPECT_NE(m.status().message().find(p), std::string::npos) << m.status().message();
    EXPECT_NE(m.status().message().find(path), std::string::npos) << m.status().message();
}

bool hasWarning(const bvx::AnimatedModel& m, const char* part) {
    for (const std::string& w : m.warnings)
        if (w.find(part) != std::string::npos) return true;
    return false;
}

}  // namespace

TEST(AnimationSkin, SynthesizedBend) {
    TempDir dir;
    SkinnedFile f;
    f.meshNode = ",\"translation\":[10,0,0]";  // ignored for skinned vertices (glTF)
    bvx::AnimatedModel m = load(f.write(dir, "bend.gltf"));
    EXPECT_TRUE(m.warnings.empty());
    std::vector<glm::vec3> p = skinnedAt(m, 1.0);
    ASSERT_EQ(p.size(), 4u);
    expectVec(dvec3(p[0]), dvec3(0, 0, 0), 1e-7, "vertex 0 on the root");
    expectVec(dvec3(p[1]), dvec3(1, 0, 0), 1e-7, "vertex 1 on the root");
    expectVec(dvec3(p[2]), dvec3(-1, 1, 0), 1e-6, "vertex 2 turned about (0,1,0)");
    expectVec(dvec3(p[3]), dvec3(-1, 2, 0), 1e-6, "vertex 3 turned about (0,1,0)");
    // At the rest pose the joint matrices are identities: the bind pose, without the node offset.
    bvx::AnimationSelect rest;
    rest.index = bvx::AnimationSelect::kRestPose;
    expectVec(dvec3(bvx::evaluateAnimatedGltf(m, rest, 0)->meshes[0].positions[3]), dvec3(1, 2, 0), 0, "rest");
}

TEST(AnimationSkin, UnsignedByteJointsAndNormalizedWeights) {
    TempDir dir;
    SkinnedFile f;
    f.jointsU8 = true;
    f.joints = {0, 1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    f.weightsU8 = {128, 127, 0, 0, 255, 0, 0, 0, 255, 0, 0, 0, 255, 0, 0, 0};
    bvx::AnimatedModel m = load(f.write(dir, "u8.gltf"));
    ASSERT_EQ(m.primitives.size(), 1u);
    EXPECT_NEAR(m.primitives[0].weights[0].x, 128.0 / 255.0, 1e-7);
    EXPECT_NEAR(m.primitives[0].weights[0].y, 127.0 / 255.0, 1e-7);
    EXPECT_EQ(m.primitives[0].joints[0], glm::uvec4(0, 1, 0, 0));
    EXPECT_TRUE(m.warnings.empty());
}

TEST(AnimationSkin, MissingInverseBindMatricesAreIdentity) {
    TempDir dir;
    SkinnedFile f;
    f.ibm = false;
    bvx::AnimatedModel m = load(f.write(dir, "noibm.gltf"));
    ASSERT_EQ(m.skins.size(), 1u);
    for (const glm::mat4& b : m.skins[0].inverseBind) EXPECT_EQ(b, glm::mat4(1.0f));
    // Vertex 2 then moves by node 2's whole world transform: (0,2,0) -> T(0,1,0) R90 (0,2,0) = (-2,1,0).
    expectVec(dvec3(skinnedAt(m, 1.0)[2]), dvec3(-2, 1, 0), 1e-6, "vertex 2");
    f.ibm = true;
    f.ibmCount = 1;
    expectError(f.write(dir, "fewibm.gltf"), bvx::ErrorCode::ParseError,
                {"skin 0 'rig'", "inverseBindMatrices has 1 elements for 2 joints"});
}

// Documented repair: weights summing to zero bind the vertex to the mesh node (it moves rigidly
// with the node, whose transform skinned vertices otherwise ignore).
TEST(AnimationSkin, ZeroWeightSumBindsToTheMeshNode) {
    TempDir dir;
    SkinnedFile f;
    f.meshNode = ",\"translation\":[10,0,0]";
    f.weights[12] = 0;  // vertex 3
    bvx::AnimatedModel m = load(f.write(dir, "zero.gltf"));
    EXPECT_TRUE(hasWarning(m, "mesh 'strip' primitive 0: 1 vertices with weights summing to zero bound to the mesh node"));
    const bvx::AnimatedPrimitive& p = m.primitives[0];
    EXPECT_EQ(p.joints[3], glm::uvec4(2, 0, 0, 0));  // the node joint: after the skin's 2 joints
    EXPECT_EQ(p.weights[3], glm::vec4(1, 0, 0, 0));
    for (double t : {0.0, 0.5, 1.0}) {
        std::vector<glm::vec3> q = skinnedAt(m, t);
        expectVec(dvec3(q[3]), dvec3(11, 2, 0), 1e-6, "vertex 3 follows the node");
        expectVec(dvec3(q[0]), dvec3(0, 0, 0), 1e-7, "vertex 0 follows its joint");
    }
}

TEST(AnimationSkin, WeightsAreRenormalized) {
    TempDir dir;
    SkinnedFile f;
    f.weights[8] = 2;  // vertex 2: sum 2
    f.weights[9] = 2;
    f.joints[9] = 0;
    bvx::AnimatedModel m = load(f.write(dir, "sum.gltf"));
    EXPECT_TRUE(hasWarning(m, "mesh 'strip' primitive 0: 1 vertices with weights not summing to 1 renormalized"));
    EXPECT_EQ(m.primitives[0].weights[2], glm::vec4(0.5f, 0.5f, 0, 0));
}

TEST(AnimationSkin, ZeroWeightJointBeyondTheSkinIsReset) {
    TempDir dir;
    SkinnedFile f;
    f.joints[1] = 7;  // vertex 0, weight 0
    bvx::AnimatedModel m = load(f.write(dir, "oobzero.gltf"));
    EXPECT_EQ(m.primitives[0].joints[0], glm::uvec4(0, 0, 0, 0));
    EXPECT_TRUE(hasWarning(m, "1 zero-weight joint indices beyond the skin set to 0"));
}

TEST(AnimationBadInput, JointIndexBeyondTheSkin) {
    TempDir dir;
    SkinnedFile f;
    f.joints[8] = 5;  // vertex 2, weight 1
    expectError(f.write(dir, "oob.gltf"), bvx::ErrorCode::ParseError,
                {"mesh 'strip' primitive 0", "vertex 2", "joint index 5", "beyond skin 'rig' (2 joints)"});
}

TEST(AnimationBadInput, NegativeOrNonFiniteWeight) {
    TempDir dir;
    SkinnedFile f;
    f.weights[5] = -0.25f;  // vertex 1
    f.weights[4] = 1.25f;
    expectError(f.write(dir, "neg.gltf"), bvx::ErrorCode::ParseError,
                {"mesh 'strip' primitive 0", "vertex 1", "-0.25", "component 1", "negative"});
    f.weights[5] = std::nanf("");
    expectError(f.write(dir, "nan.gltf"), bvx::ErrorCode::ParseError, {"vertex 1", "not finite"});
}

TEST(AnimationBadInput, SkinnedMeshWithoutWeights) {
    TempDir dir;
    SkinnedFile f;
    f.dropWeights = true;
    expectError(f.write(dir, "now.gltf"), bvx::ErrorCode::ParseError,
                {"mesh 'strip' primitive 0", "skin 'rig'", "no WEIGHTS_0"});
}

TEST(AnimationBadInput, ChannelTargetsMissingNode) {
    TempDir dir;
    SkinnedFile f;
    f.channelTarget = "\"node\":99,\"path\":\"rotation\"";
    expectError(f.write(dir, "nonode.gltf"), bvx::ErrorCode::ParseError,
                {"animation 0 'bend' channel 0", "targets node 99, which does not exist (3 nodes)"});
    // No node at all is allowed by the spec (extensions may target something else): tinygltf
    // drops such a channel with a warning, and the animation animates nothing.
    f.channelTarget = "\"path\":\"rotation\"";
    bvx::AnimatedModel m = load(f.write(dir, "undefined.gltf"));
    EXPECT_TRUE(hasWarning(m, "`node` field is missing"));
    ASSERT_EQ(m.animations.size(), 1u);
    EXPECT_TRUE(m.animations[0].channels.empty());
}

TEST(AnimationBadInput, ChannelTargetsNodeWithMatrix) {
    TempDir dir;
    SynthGltf g;
    int in = g.floats({0, 1}, "SCALAR");
    int out = g.floats({0, 0, 0, 1, 1, 1}, "VEC3");
    g.nodes = "{\"name\":\"fixed\",\"matrix\":[1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1]}";
    g.animations = bvxtest::oneChannelAnimation(in, out, "LINEAR", 0, "translation");
    expectError(dir.write("matrix.gltf", g.json()), bvx::ErrorCode::ParseError, {"channel 0", "node 0 'fixed'", "matrix"});
}

TEST(AnimationBadInput, SamplerCountMismatch) {
    TempDir dir;
    expectError(samplerFile(dir, {0, 1, 2}, {0, 0, 0, 1, 1, 1}, "VEC3", "LINEAR", "translation", "lin"),
                bvx::ErrorCode::ParseError, {"animation 0 'anim' sampler 0", "3 input keys but 2 output values"});
    expectError(samplerFile(dir, {0, 1}, {0, 0, 0, 1, 1, 1}, "VEC3", "CUBICSPLINE", "translation", "cub"),
                bvx::ErrorCode::ParseError, {"sampler 0", "2 input keys but 2 output values", "CUBICSPLINE needs 3 per key: 6"});
    expectError(samplerFile(dir, {0}, {0, 0, 0, 1, 1, 1, 2, 2, 2}, "VEC3", "CUBICSPLINE", "translation", "cub1"),
                bvx::ErrorCode::ParseError, {"sampler 0", "CUBICSPLINE needs at least 2 keys"});
    expectError(samplerFile(dir, {0, 1}, {0, 0, 0, 1, 1, 1}, "VEC3", "LINEAR", "rotation", "type"),
                bvx::ErrorCode::ParseError, {"channel 0", "rotation needs VEC4 outputs"});
    expectError(samplerFile(dir, {0, 1}, {0, 0, 0, 1, 1, 1}, "VEC3", "SMOOTH", "translation", "interp"),
                bvx::ErrorCode::ParseError, {"sampler 0", "unknown interpolation 'SMOOTH'"});
}

TEST(AnimationBadInput, TimesNotIncreasing) {
    TempDir dir;
    expectError(samplerFile(dir, {0, 1, 1}, {0, 0, 0, 1, 1, 1, 2, 2, 2}, "VEC3", "LINEAR", "translation", "eq"),
                bvx::ErrorCode::ParseError, {"animation 0 'anim' sampler 0", "input times not strictly increasing (key 2"});
    expectError(samplerFile(dir, {0, 2, 1}, {0, 0, 0, 1, 1, 1, 2, 2, 2}, "VEC3", "STEP", "translation", "dec"),
                bvx::ErrorCode::ParseError, {"not strictly increasing (key 2: 1.000000 after 2.000000)"});
    expectError(samplerFile(dir, {0, std::nanf("")}, {0, 0, 0, 1, 1, 1}, "VEC3", "LINEAR", "translation", "nan"),
                bvx::ErrorCode::ParseError, {"input time 1 is not finite"});
}

TEST(AnimationBadInput, MorphTargets) {
    TempDir dir;
    SkinnedFile f;
    // A morph target (its POSITION accessor is the mesh's own, 0): present but not animated is
    // ignored; animated is rejected naming the mesh.
    f.primitiveExtra = ",\"targets\":[{\"POSITION\":0}]";
    bvx::AnimatedModel m = load(f.write(dir, "morph.gltf"));
    EXPECT_EQ(m.primitives.size(), 1u);
    std::string weights = ",{\"name\":\"smile\",\"samplers\":[{\"input\":5,\"output\":5}],"
                          "\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"weights\"}}]}";
    f.extraAnimations = weights;
    expectError(f.write(dir, "morphanim.gltf"), bvx::ErrorCode::Unsupported,
                {"animation 1 'smile' channel 0", "morph target weights of mesh 'strip'", "not supported"});
    // Weights animated on a mesh without targets: ignored with a warning.
    f.primitiveExtra.clear();
    bvx::AnimatedModel w = load(f.write(dir, "notargets.gltf"));
    EXPECT_TRUE(hasWarning(w, "which has no morph targets; ignored"));
}

TEST(AnimationBadInput, MissingFile) {
    bvx::Result<bvx::AnimatedModel> m = bvx::loadAnimatedGltf("/nonexistent/walk.glb");
    ASSERT_FALSE(m.isOk());
    EXPECT_EQ(m.status().code(), bvx::ErrorCode::IoError);
    EXPECT_NE(m.status().message().find("/nonexistent/walk.glb"), std::string::npos);
}

#ifdef BVX_TEST_VDB
// ---------------------------------------------------------------- OpenVDB sandwich

// The CPU-skinned triangles of every skinned model (and the node-animated box) at five times,
// built by the CPU builder, are sandwiched by OpenVDB's distance field.
class AnimationVdb : public ::testing::TestWithParam<std::tuple<std::string, std::uint32_t>> {};

TEST_P(AnimationVdb, SandwichAtFiveTimes) {
    const auto [rel, resolution] = GetParam();
    const std::string path = bvxtest::asset(rel);
    BVX_REQUIRE_ASSET(path);
    bvx::AnimatedModel m = load(path);
    auto builder = bvx::Builder::create({});
    ASSERT_TRUE(builder.isOk()) << builder.status().message();
    for (double t : {0.1, 0.45, 0.8, 1.3, 1.95}) {
        bvx::Result<bvx::Scene> s = bvx::evaluateAnimatedGltf(m, bvx::AnimationSelect{}, t);
        ASSERT_TRUE(s.isOk()) << s.status().message();
        const std::vector<bvx::MeshView> views = s->views();
        bvx::Status st = (*builder)->build(views, bvx::GridSpec::fit(resolution));
        ASSERT_TRUE(st.isOk()) << st.message();
        const bvx::Brickmap& map = (*builder)->result();
        ASSERT_GT(map.occupiedSubCells(), 0u);
        bvx::Result<bvx::ValidationCounts> c = bvx::validateOccupancy(map);
        ASSERT_TRUE(c.isOk()) << c.status().message();
        EXPECT_EQ(c->missed, 0u) << rel << " t=" << t;
        EXPECT_EQ(c->spurious, 0u) << rel << " t=" << t;
        EXPECT_GE(c->checked, map.occupiedSubCells());
    }
}

INSTANTIATE_TEST_SUITE_P(Models, AnimationVdb,
                         ::testing::Combine(::testing::Values("gltf/SimpleSkin/SimpleSkin.gltf",
                                                              "gltf/RiggedSimple/RiggedSimple.glb",
                                                              "gltf/RiggedFigure/RiggedFigure.glb",
                                                              "gltf/CesiumMan/CesiumMan.glb",
                                                              "gltf/BoxAnimated/BoxAnimated.glb"),
                                            ::testing::Values(64u, 160u)),
                         [](const auto& info) {
                             std::string name;
                             for (char ch : std::get<0>(info.param))
                                 if (std::isalnum(static_cast<unsigned char>(ch))) name += ch;
                             return name + "_" + std::to_string(std::get<1>(info.param));
                         });
#endif  // BVX_TEST_VDB
