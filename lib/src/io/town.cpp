// The "town" scene: a game-sized static level (a tessellated ground and box buildings on a square
// of streets) with characters standing in the streets.
#include <cmath>
#include <random>

#include "brickvox/grid.h"
#include "brickvox/io.h"

namespace bvx {

namespace {
// A quad o + [0,1]^2 (u, v) cut into t x t cells of two triangles each, appended to m.
void quad(Mesh& m, glm::vec3 o, glm::vec3 u, glm::vec3 v, int t) {
    const std::uint32_t base = std::uint32_t(m.positions.size());
    for (int j = 0; j <= t; ++j)
        for (int i = 0; i <= t; ++i) m.positions.push_back(o + u * (float(i) / float(t)) + v * (float(j) / float(t)));
    for (int j = 0; j < t; ++j)
        for (int i = 0; i < t; ++i) {
            const std::uint32_t a = base + std::uint32_t(j * (t + 1) + i), b = a + 1, c = a + std::uint32_t(t + 1), d = c + 1;
            m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
        }
}
}  // namespace

Scene townScene(const TownOptions& o) {
    Scene out;
    out.source = "builtin:town";
    const int perRow = std::max(1, int(std::ceil(std::sqrt(double(o.buildings)))));
    const float side = townSide(o);
    Mesh ground;
    ground.name = "ground";
    quad(ground, {0, 0, 0}, {side, 0, 0}, {0, 0, side}, 100);
    out.meshes.push_back(std::move(ground));
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> w(2.0f, 4.0f), h(3.0f, 15.0f);
    for (int b = 0; b < o.buildings; ++b) {
        const float x = 6.0f * float(b % perRow) + 1.0f, z = 6.0f * float(b / perRow) + 1.0f;
        const float sx = w(rng), sz = w(rng), sy = h(rng);
        Mesh m;
        m.name = "building " + std::to_string(b);
        quad(m, {x, 0, z}, {0, sy, 0}, {sx, 0, 0}, o.tessellation);
        quad(m, {x + sx, 0, z}, {0, sy, 0}, {0, 0, sz}, o.tessellation);
        quad(m, {x + sx, 0, z + sz}, {0, sy, 0}, {-sx, 0, 0}, o.tessellation);
        quad(m, {x, 0, z + sz}, {0, sy, 0}, {0, 0, -sz}, o.tessellation);
        quad(m, {x, sy, z}, {0, 0, sz}, {sx, 0, 0}, o.tessellation);
        out.meshes.push_back(std::move(m));
    }
    return out;
}

float townSide(const TownOptions& o) { return 6.0f * float(std::max(1, int(std::ceil(std::sqrt(double(o.buildings)))))); }

glm::vec3 townStreetPoint(const TownOptions& o, int i, float walked) {
    const float side = townSide(o);
    const int streets = std::max(1, int(side / 6.0f));
    // Streets run along z between the building columns (x = 6k, k = 0..streets), 1 m wide of the 2 m gap.
    return glm::vec3(6.0f * float(i % (streets + 1)) + 0.05f, 0.0f, std::fmod(3.0f * float(i) + walked, side));
}

Result<Scene> loadTownScene(const std::string& assetsDir, const TownOptions& o) {
    Scene town = townScene(o);
    Result<Scene> man = loadScene(assetsDir + "/gltf/CesiumMan/CesiumMan.glb");
    if (!man) return man.status();
    const Bounds b = computeBounds(man->views());
    const glm::vec3 base = b.empty() ? glm::vec3(0.0f) : glm::vec3((b.lo.x + b.hi.x) * 0.5f, b.lo.y, (b.lo.z + b.hi.z) * 0.5f);
    for (int c = 0; c < o.characters; ++c)
        for (Mesh m : man->meshes) {
            for (glm::vec3& p : m.positions) p += townStreetPoint(o, c, 0.0f) - base;
            m.name = "character " + std::to_string(c) + " " + m.name;
            town.meshes.push_back(std::move(m));
        }
    town.warnings = man->warnings;
    return town;
}

}  // namespace bvx
