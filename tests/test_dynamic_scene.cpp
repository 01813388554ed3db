// DynamicScene: instances of registered meshes moved per frame; the Vulkan path (GPU assembly,
// device-side builder input) equals the CPU reference frame by frame; unchanged instances are not
// re-deformed; bad handles and meshes give clear errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include <glm/gtc/matrix_transform.hpp>

#include "assets.h"
#include "brickvox/animation.h"
#include "brickvox/dynamic_scene.h"
#include "brickvox/io.h"
#include "brickvox/subdivision.h"
#include "brickmap_compare.h"
#include "vk_test.h"

using namespace bvx;

namespace {

using bvxtest::firstDifference;


glm::mat4 placement(int i, float time) {
    glm::mat4 m = glm::translate(glm::mat4(1.0f), glm::vec3(float(i % 4) * 2.5f, 0.3f * std::sin(time + float(i)), float(i / 4) * 2.5f));
    return glm::rotate(m, 0.7f * time + 0.3f * float(i), glm::vec3(0, 1, 0));
}

// Populates a scene with the built-in scene's meshes as one instance each plus a crowd of 6 tori.
void populate(DynamicScene& s, float time) {
    Scene src = builtinScene();
    for (std::size_t m = 0; m < src.meshes.size(); ++m) {
        auto h = s.addMesh(src.meshes[m].positions, src.meshes[m].indices, src.meshes[m].name);
        ASSERT_TRUE(h.isOk()) << h.status().message();
        const int copies = m == 1 ? 6 : 1;
        for (int c = 0; c < copies; ++c) ASSERT_TRUE(s.addInstance(*h, placement(c, time)).isOk());
    }
}

}  // namespace

TEST(DynamicScene, CpuMatchesBuilderOnTransformedMeshes) {
    auto scene = DynamicScene::create({});
    ASSERT_TRUE(scene.isOk());
    const std::vector<glm::vec3> tri = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const std::vector<std::uint32_t> idx = {0, 1, 2, 0, 2, 3};
    auto mesh = (*scene)->addMesh(tri, idx, "tet");
    ASSERT_TRUE(mesh.isOk());
    const glm::mat4 m = placement(3, 0.4f);
    ASSERT_TRUE((*scene)->addInstance(*mesh, m).isOk());
    ASSERT_TRUE((*scene)->build(GridSpec::fit(32)).isOk());
    std::vector<glm::vec3> world;
    for (const auto& p : tri) world.push_back(transformPoint(m, p));
    // transformPoint is an affine transform: check it against glm.
    for (std::size_t i = 0; i < tri.size(); ++i) {
        const glm::vec4 g = m * glm::vec4(tri[i], 1.0f);
        EXPECT_NEAR(world[i].x, g.x, 1e-5f);
        EXPECT_NEAR(world[i].y, g.y, 1e-5f);
        EXPECT_NEAR(world[i].z, g.z, 1e-5f);
    }
    MeshView v;
    v.positions = world.data();
    v.vertexCount = world.size();
    v.indices = idx.data();
    v.indexType = IndexType::U32;
    v.triangleCount = 2;
    auto ref = Builder::create({});
    ASSERT_TRUE((*ref)->build({&v, 1}, GridSpec::fit(32)).isOk());
    EXPECT_EQ(firstDifference((*ref)->result(), (*scene)->builder().result()), "");
    EXPECT_EQ((*scene)->builder().result().triangles[1].primId, 1u);
}

TEST(DynamicScene, VulkanEqualsCpuFrameByFrame) {
    auto cpu = DynamicScene::create({});
    auto gpu = DynamicScene::create(bvxtest::vulkanDesc());
    ASSERT_TRUE(cpu.isOk());
    ASSERT_TRUE(gpu.isOk()) << gpu.status().message();
    populate(**cpu, 0.0f);
    populate(**gpu, 0.0f);
    EXPECT_GT((*gpu)->triangleCount(), 50000u);
    const GridDesc fixed{{-2.0f, -1.0f, -2.0f}, 0.25f, {56, 12, 40}, 0};
    for (int frame = 0; frame < 4; ++frame) {
        const float t = 0.25f * float(frame);
        for (InstanceHandle i = 1; i < 7; ++i) {  // the tori move; the rest stays
            ASSERT_TRUE((*cpu)->setTransform(i, placement(int(i) - 1, t)).isOk());
            ASSERT_TRUE((*gpu)->setTransform(i, placement(int(i) - 1, t)).isOk());
        }
        const GridSpec spec = frame % 2 ? GridSpec::fixed(fixed) : GridSpec::fit(96);
        ASSERT_TRUE((*cpu)->build(spec).isOk());
        Status s = (*gpu)->build(spec);
        ASSERT_TRUE(s.isOk()) << s.message();
        EXPECT_EQ(firstDifference((*cpu)->builder().result(), (*gpu)->builder().result()), "") << "frame " << frame;
        EXPECT_EQ((*cpu)->builder().stats().occupiedSubCells, (*gpu)->builder().stats().occupiedSubCells);
        EXPECT_EQ((*gpu)->deformedInstances(), frame == 0 ? 11u : 6u) << "frame " << frame;
        EXPECT_EQ((*cpu)->deformedInstances(), (*gpu)->deformedInstances());
    }
    EXPECT_EQ(bvxtest::validationMessages().load(), 0);
}

TEST(DynamicScene, UnchangedFrameDeformsNothing) {
    auto s = DynamicScene::create({});
    populate(**s, 0.0f);
    ASSERT_TRUE((*s)->build(GridSpec::fit(64)).isOk());
    ASSERT_TRUE((*s)->setTransform(2, placement(1, 0.0f)).isOk());  // same transform: not a change
    ASSERT_TRUE((*s)->build(GridSpec::fit(64)).isOk());
    EXPECT_EQ((*s)->deformedInstances(), 0u);
    ASSERT_TRUE((*s)->setTransform(2, placement(1, 1.0f)).isOk());
    ASSERT_TRUE((*s)->build(GridSpec::fit(64)).isOk());
    EXPECT_EQ((*s)->deformedInstances(), 1u);
}

TEST(DynamicScene, BadInputIsAClearError) {
    auto s = DynamicScene::create({});
    const std::vector<glm::vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    auto bad = (*s)->addMesh(p, std::vector<std::uint32_t>{0, 1, 3}, "broken");
    ASSERT_FALSE(bad.isOk());
    EXPECT_NE(bad.status().message().find("'broken'"), std::string::npos);
    EXPECT_NE(bad.status().message().find("index 3 out of range"), std::string::npos);
    EXPECT_FALSE((*s)->addMesh(p, std::vector<std::uint32_t>{0, 1}, "short").isOk());
    EXPECT_FALSE((*s)->addInstance(7, glm::mat4(1.0f)).isOk());
    auto m = (*s)->addMesh(p, std::vector<std::uint32_t>{0, 1, 2}, "ok");
    ASSERT_TRUE(m.isOk());
    glm::mat4 nan(1.0f);
    nan[3][0] = std::nanf("");
    EXPECT_FALSE((*s)->addInstance(*m, nan).isOk());
    EXPECT_FALSE((*s)->setTransform(0, glm::mat4(1.0f)).isOk());
    ASSERT_TRUE((*s)->addInstance(*m, glm::mat4(1.0f)).isOk());
    EXPECT_TRUE((*s)->build(GridSpec::fit(16)).isOk());
    EXPECT_FALSE((*s)->build(GridSpec::fit(0)).isOk());
}

// Skinned characters: joint matrices from the glTF animation each frame; the GPU deform pass
// (skinning + instance transform) gives the same bits as the CPU, so the brickmaps are identical.
TEST(DynamicScene, SkinnedCrowdVulkanEqualsCpu) {
    const std::string path = bvxtest::asset("gltf/CesiumMan/CesiumMan.glb");
    BVX_REQUIRE_ASSET(path);
    auto model = loadAnimatedGltf(path);
    ASSERT_TRUE(model.isOk()) << model.status().message();
    auto cpu = DynamicScene::create({});
    auto gpu = DynamicScene::create(bvxtest::vulkanDesc());
    ASSERT_TRUE(gpu.isOk()) << gpu.status().message();
    std::vector<std::vector<InstanceHandle>> inst(2);
    const int crowd = 3;
    std::vector<glm::mat4> mats;
    Pose pose;
    for (int b = 0; b < 2; ++b) {
        DynamicScene& s = b ? **gpu : **cpu;
        for (const AnimatedPrimitive& p : model->primitives) {
            ASSERT_GE(p.skin, 0);
            evaluatePose(*model, 0, 0.0, TimeMode::Loop, pose);
            jointMatrices(*model, p, pose, mats);
            auto h = s.addSkinnedMesh(p.positions, p.joints, p.weights, std::uint32_t(mats.size()), p.indices, p.name);
            ASSERT_TRUE(h.isOk()) << h.status().message();
            for (int i = 0; i < crowd; ++i) inst[b].push_back(*s.addInstance(*h, placement(i, 0.0f)));
        }
    }
    for (double t : {0.0, 0.35, 0.7, 1.4}) {
        for (int b = 0; b < 2; ++b) {
            DynamicScene& s = b ? **gpu : **cpu;
            for (int i = 0; i < crowd; ++i) {
                evaluatePose(*model, 0, t + 0.2 * i, TimeMode::Loop, pose);  // each one at its own phase
                jointMatrices(*model, model->primitives[0], pose, mats);
                ASSERT_TRUE(s.setJointMatrices(inst[b][i], mats).isOk());
            }
            ASSERT_TRUE(s.build(GridSpec::fit(128)).isOk());
        }
        EXPECT_EQ(firstDifference((*cpu)->builder().result(), (*gpu)->builder().result()), "") << "t = " << t;
        EXPECT_EQ((*gpu)->deformedInstances(), unsigned(crowd));
        EXPECT_GT((*cpu)->builder().stats().bricks, 100u);
    }
    // The skinned CPU triangles equal the animation module's own skinning (up to float rounding).
    auto ref = evaluateAnimatedGltf(*model, AnimationSelect{}, 1.4 + 0.0);
    ASSERT_TRUE(ref.isOk());
    const Brickmap& m = (*cpu)->builder().result();
    const glm::mat4 place = placement(0, 0.0f);
    const auto& tri0 = m.triangles[0];
    const glm::vec3 expect = transformPoint(place, ref->meshes[0].positions[ref->meshes[0].indices[0]]);
    EXPECT_NEAR(tri0.v0.x, expect.x, 1e-4f);
    EXPECT_NEAR(tri0.v0.y, expect.y, 1e-4f);
    EXPECT_NEAR(tri0.v0.z, expect.z, 1e-4f);
    EXPECT_EQ(bvxtest::validationMessages().load(), 0);
    const std::vector<glm::mat4> wrong(2, glm::mat4(1.0f));
    EXPECT_FALSE((*cpu)->setJointMatrices(inst[0][0], wrong).isOk());
}

// A subdivision surface with a moving cage: refined on the GPU by the stencil pass inside the
// frame's build, bit-identical to the CPU's refineCpu.
TEST(DynamicScene, SubdivCageVulkanEqualsCpu) {
    const std::string path = bvxtest::asset("opensubdiv/catmark_torus.obj");
    BVX_REQUIRE_ASSET(path);
    auto cage = loadSubdivObj(path, SubdivScheme::CatmullClark);
    ASSERT_TRUE(cage.isOk()) << cage.status().message();
    auto surface = SubdivSurface::create(*cage, 3);
    ASSERT_TRUE(surface.isOk()) << surface.status().message();
    auto cpu = DynamicScene::create({});
    auto gpu = DynamicScene::create(bvxtest::vulkanDesc());
    ASSERT_TRUE(gpu.isOk());
    MeshHandle h[2];
    for (int b = 0; b < 2; ++b) {
        DynamicScene& s = b ? **gpu : **cpu;
        auto m = s.addSubdivMesh(*surface, cage->points, "torus");
        ASSERT_TRUE(m.isOk()) << m.status().message();
        h[b] = *m;
        ASSERT_TRUE(s.addInstance(*m, placement(0, 0.0f)).isOk());
        ASSERT_TRUE(s.addInstance(*m, placement(3, 0.5f)).isOk());
    }
    for (float t : {0.0f, 0.3f, 0.9f}) {
        std::vector<glm::vec3> pts = cage->points;
        for (auto& p : pts) p.y += 0.1f * std::sin(4.0f * p.x + 3.0f * t);
        for (int b = 0; b < 2; ++b) {
            DynamicScene& s = b ? **gpu : **cpu;
            ASSERT_TRUE(s.setCagePoints(h[b], pts).isOk());
            ASSERT_TRUE(s.build(GridSpec::fit(96)).isOk());
        }
        EXPECT_EQ(firstDifference((*cpu)->builder().result(), (*gpu)->builder().result()), "") << "t = " << t;
        EXPECT_EQ((*gpu)->deformedInstances(), 2u);
    }
    EXPECT_FALSE((*cpu)->setCagePoints(h[0], std::vector<glm::vec3>(3)).isOk());
    EXPECT_EQ(bvxtest::validationMessages().load(), 0);
}
