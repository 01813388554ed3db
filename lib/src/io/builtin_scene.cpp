// The built-in procedural scene: Y up, about 8 x 4 x 8 units, ~37k triangles, no files needed.
// Every closed mesh winds counter-clockwise seen from outside (positive signed volume).
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "brickvox/io.h"

namespace bvx {
namespace {

constexpr double kPi = std::numbers::pi;

void addQuad(Mesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
    m.indices.insert(m.indices.end(), {a, b, c, a, c, d});  // a,b,c,d counter-clockwise
}

// A y = 0 grid of n x n quads over [-h, h]^2, facing +y. A grid rather than two triangles keeps
// triangle sizes comparable to the rest of the scene.
Mesh groundPlane(float h, std::uint32_t n) {
    Mesh m;
    m.name = "ground";
    for (std::uint32_t j = 0; j <= n; ++j)
        for (std::uint32_t i = 0; i <= n; ++i)
            m.positions.emplace_back(-h + 2 * h * float(i) / float(n), 0.0f, -h + 2 * h * float(j) / float(n));
    auto at = [&](std::uint32_t i, std::uint32_t j) { return j * (n + 1) + i; };
    for (std::uint32_t j = 0; j < n; ++j)
        for (std::uint32_t i = 0; i < n; ++i) addQuad(m, at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j));
    return m;
}

// Indices of a closed tube: `rings` rings of `sides` vertices, both directions wrapping.
void tubeIndices(Mesh& m, std::uint32_t rings, std::uint32_t sides) {
    for (std::uint32_t r = 0; r < rings; ++r)
        for (std::uint32_t s = 0; s < sides; ++s) {
            std::uint32_t r1 = (r + 1) % rings, s1 = (s + 1) % sides;
            addQuad(m, r * sides + s, r1 * sides + s, r1 * sides + s1, r * sides + s1);
        }
}

glm::dvec3 knotCurve(double u, int p, int q, double radius) {
    double k = double(q) / p * u;
    double r = radius * (2.0 + std::cos(k)) * 0.5;
    return {r * std::cos(u), r * std::sin(u), radius * std::sin(k) * 0.5};
}

// A (p,q) torus knot tube standing upright around `center`. The frame comes from the curve and a
// nearby point (as three.js does), a function of u alone, so the tube closes without a seam.
Mesh torusKnot(glm::dvec3 center, double radius, double tube, int p, int q, std::uint32_t rings, std::uint32_t sides) {
    Mesh m;
    m.name = "torus_knot";
    for (std::uint32_t r = 0; r < rings; ++r) {
        double u = double(r) / rings * p * 2.0 * kPi;
        glm::dvec3 p1 = knotCurve(u, p, q, radius), p2 = knotCurve(u + 0.01, p, q, radius);
        glm::dvec3 t = p2 - p1, n = p2 + p1;
        glm::dvec3 b = glm::normalize(glm::cross(t, n));
        n = glm::normalize(glm::cross(b, t));
        for (std::uint32_t s = 0; s < sides; ++s) {
            double v = double(s) / sides * 2.0 * kPi;
            glm::dvec3 off = tube * (-std::cos(v) * n + std::sin(v) * b);
            m.positions.emplace_back(center + p1 + off);
        }
    }
    tubeIndices(m, rings, sides);  // the (-n, b) ring turns counter-clockwise about t: outward
    return m;
}

Mesh uvSphere(std::string name, glm::dvec3 c, double r, std::uint32_t seg, std::uint32_t rings) {
    Mesh m;
    m.name = std::move(name);
    m.positions.emplace_back(c + glm::dvec3(0, r, 0));  // north pole: 0
    for (std::uint32_t i = 1; i < rings; ++i) {
        double th = kPi * i / rings;
        for (std::uint32_t j = 0; j < seg; ++j) {
            double ph = 2.0 * kPi * j / seg;
            m.positions.emplace_back(c + r * glm::dvec3(std::sin(th) * std::cos(ph), std::cos(th),
                                                        -std::sin(th) * std::sin(ph)));
        }
    }
    std::uint32_t south = std::uint32_t(m.positions.size());
    m.positions.emplace_back(c - glm::dvec3(0, r, 0));
    auto at = [&](std::uint32_t i, std::uint32_t j) { return 1 + (i - 1) * seg + j % seg; };
    for (std::uint32_t j = 0; j < seg; ++j) {
        m.indices.insert(m.indices.end(), {0u, at(1, j), at(1, j + 1)});
        m.indices.insert(m.indices.end(), {south, at(rings - 1, j + 1), at(rings - 1, j)});
        for (std::uint32_t i = 1; i + 1 < rings; ++i) addQuad(m, at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
    }
    return m;
}

Mesh box(glm::vec3 lo, glm::vec3 hi) {
    Mesh m;
    m.name = "box";
    for (int k = 0; k < 8; ++k)  // corner k: bit 0 = x, bit 1 = y, bit 2 = z
        m.positions.emplace_back(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z);
    addQuad(m, 0, 4, 6, 2);  // -x
    addQuad(m, 1, 3, 7, 5);  // +x
    addQuad(m, 0, 1, 5, 4);  // -y
    addQuad(m, 2, 6, 7, 3);  // +y
    addQuad(m, 0, 2, 3, 1);  // -z
    addQuad(m, 4, 5, 7, 6);  // +z
    return m;
}

}  // namespace

Scene builtinScene() {
    Scene s;
    s.source = "builtin:default";
    s.meshes.push_back(groundPlane(4.0f, 32));                                          // 2,048 triangles
    s.meshes.push_back(torusKnot({0.0, 2.05, 0.0}, 1.2, 0.32, 2, 3, 600, 24));          // 28,800
    s.meshes.push_back(uvSphere("sphere0", {-2.7, 0.6, 1.6}, 0.6, 48, 24));             // 2,208 each
    s.meshes.push_back(uvSphere("sphere1", {2.6, 0.8, -1.9}, 0.8, 48, 24));
    s.meshes.push_back(uvSphere("sphere2", {2.4, 0.45, 2.3}, 0.45, 48, 24));
    s.meshes.push_back(box({-3.1f, 0.0f, -2.9f}, {-1.9f, 0.9f, -1.9f}));                // 12
    return s;
}

}  // namespace bvx
