// The "teapot in a stadium" scene: a small detailed object in a large empty square.
#include <algorithm>

#include "brickvox/grid.h"
#include "brickvox/io.h"

namespace bvx {

namespace {
// Appends `s`'s meshes moved so that their bounds' bottom centre lies at `at`.
void place(const Scene& s, const glm::vec3& at, Scene& out) {
    const Bounds b = computeBounds(s.views());
    const glm::vec3 base = b.empty() ? glm::vec3(0.0f) : glm::vec3((b.lo.x + b.hi.x) * 0.5f, b.lo.y, (b.lo.z + b.hi.z) * 0.5f);
    for (Mesh m : s.meshes) {
        for (auto& p : m.positions) p += at - base;
        out.meshes.push_back(std::move(m));
    }
}
}  // namespace

Scene stadiumScene(const Scene& centre, const Scene& ring, float side) {
    Scene out;
    out.source = "builtin:stadium";
    place(centre, glm::vec3(0.0f), out);
    const float h = side * 0.5f;
    for (int i = -1; i <= 1; ++i)
        for (int j = -1; j <= 1; ++j)
            if (i != 0 || j != 0) place(ring, glm::vec3(float(i) * h, 0.0f, float(j) * h), out);
    for (const auto* s : {&centre, &ring}) out.warnings.insert(out.warnings.end(), s->warnings.begin(), s->warnings.end());
    return out;
}

Result<Scene> loadStadiumScene(const std::string& assetsDir) {
    Result<Scene> man = loadScene(assetsDir + "/gltf/CesiumMan/CesiumMan.glb");
    if (!man) return man.status();
    Result<Scene> head = loadScene(assetsDir + "/gltf/Suzanne/Suzanne.gltf");
    if (!head) return head.status();
    return stadiumScene(*man, *head);
}

}  // namespace bvx
