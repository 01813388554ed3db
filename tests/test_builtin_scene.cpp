// The built-in procedural scene: deterministic, in the intended size range, well-formed.
#include <cmath>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "brickvox/io.h"

namespace {

// Six times the signed volume: positive when a closed mesh winds counter-clockwise from outside.
double signedVolume6(const bvx::Mesh& m) {
    double v = 0.0;
    for (std::size_t t = 0; t < m.indices.size(); t += 3) {
        glm::dvec3 a(m.positions[m.indices[t]]), b(m.positions[m.indices[t + 1]]), c(m.positions[m.indices[t + 2]]);
        v += glm::dot(a, glm::cross(b, c));
    }
    return v;
}

const bvx::Mesh* find(const bvx::Scene& s, const std::string& name) {
    for (const auto& m : s.meshes)
        if (m.name == name) return &m;
    return nullptr;
}

}  // namespace

TEST(Builtin, IsDeterministic) {
    bvx::Scene a = bvx::builtinScene(), b = bvx::builtinScene();
    EXPECT_EQ(a.source, "builtin:default");
    ASSERT_EQ(a.meshes.size(), b.meshes.size());
    for (std::size_t i = 0; i < a.meshes.size(); ++i) {
        EXPECT_EQ(a.meshes[i].name, b.meshes[i].name);
        EXPECT_EQ(a.meshes[i].indices, b.meshes[i].indices);
        EXPECT_EQ(a.meshes[i].positions, b.meshes[i].positions);  // bitwise equal floats
    }
}

TEST(Builtin, TriangleCountInRange) {
    bvx::Scene s = bvx::builtinScene();
    EXPECT_GE(s.triangleCount(), 30000u);
    EXPECT_LE(s.triangleCount(), 50000u);
    const bvx::Mesh* knot = find(s, "torus_knot");
    ASSERT_NE(knot, nullptr);
    EXPECT_GE(knot->triangleCount(), 20000u);
    EXPECT_LE(knot->triangleCount(), 30000u);
    for (const char* name : {"ground", "sphere0", "sphere1", "sphere2", "box"}) EXPECT_NE(find(s, name), nullptr) << name;
    EXPECT_EQ(find(s, "box")->triangleCount(), 12u);
    EXPECT_TRUE(s.warnings.empty());
}

TEST(Builtin, WellFormedAndBounded) {
    bvx::Scene s = bvx::builtinScene();
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (const auto& m : s.meshes) {
        ASSERT_EQ(m.indices.size() % 3, 0u) << m.name;
        for (std::uint32_t i : m.indices) ASSERT_LT(i, m.positions.size()) << m.name;
        for (const auto& p : m.positions) {
            ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) << m.name;
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
    }
    EXPECT_LT(lo.x, hi.x);
    EXPECT_LT(lo.y, hi.y);
    EXPECT_LT(lo.z, hi.z);
    EXPECT_FLOAT_EQ(lo.y, 0.0f);  // everything stands on the ground plane
    EXPECT_LT(hi.y, 5.0f);
    EXPECT_FLOAT_EQ(lo.x, -4.0f);
    EXPECT_FLOAT_EQ(hi.x, 4.0f);
}

TEST(Builtin, NoDegenerateTriangles) {
    bvx::Scene s = bvx::builtinScene();
    for (const auto& m : s.meshes)
        for (std::size_t t = 0; t < m.indices.size(); t += 3) {
            glm::dvec3 a(m.positions[m.indices[t]]), b(m.positions[m.indices[t + 1]]), c(m.positions[m.indices[t + 2]]);
            ASSERT_GT(glm::length(glm::cross(b - a, c - a)), 1e-9) << m.name << " triangle " << t / 3;
        }
}

TEST(Builtin, ClosedMeshesFaceOutward) {
    bvx::Scene s = bvx::builtinScene();
    for (const auto& m : s.meshes) {
        if (m.name == "ground") continue;
        EXPECT_GT(signedVolume6(m), 0.0) << m.name;
    }
    const bvx::Mesh* box = find(s, "box");
    EXPECT_NEAR(signedVolume6(*box) / 6.0, 1.2 * 0.9 * 1.0, 1e-5);
    const bvx::Mesh* sphere = find(s, "sphere1");
    EXPECT_NEAR(signedVolume6(*sphere) / 6.0, 4.0 / 3.0 * M_PI * 0.8 * 0.8 * 0.8, 0.05);
    // The ground faces up.
    const bvx::Mesh* g = find(s, "ground");
    glm::dvec3 a(g->positions[g->indices[0]]), b(g->positions[g->indices[1]]), c(g->positions[g->indices[2]]);
    EXPECT_GT(glm::cross(b - a, c - a).y, 0.0);
}
