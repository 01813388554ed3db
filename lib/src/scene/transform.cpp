// Compiled with -ffp-contract=off: the same roundings as shaders/assemble.comp (precise).
#include "brickvox/dynamic_scene.h"

namespace bvx {

glm::vec3 transformPoint(const glm::mat4& m, const glm::vec3& p) {
    const float x = ((m[0][0] * p.x + m[1][0] * p.y) + m[2][0] * p.z) + m[3][0];
    const float y = ((m[0][1] * p.x + m[1][1] * p.y) + m[2][1] * p.z) + m[3][1];
    const float z = ((m[0][2] * p.x + m[1][2] * p.y) + m[2][2] * p.z) + m[3][2];
    return {x, y, z};
}

glm::vec3 skinPoint(std::span<const glm::mat4> m, const glm::uvec4& j, const glm::vec4& w, const glm::vec3& p) {
    glm::vec3 r(0.0f);
    for (int i = 0; i < 4; ++i) {
        if (w[i] == 0.0f) continue;
        const glm::vec3 q = transformPoint(m[j[i]], p);
        r.x = r.x + w[i] * q.x;
        r.y = r.y + w[i] * q.y;
        r.z = r.z + w[i] * q.z;
    }
    return r;
}

}  // namespace bvx
