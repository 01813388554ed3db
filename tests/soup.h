// A triangle soup for tests: three positions per triangle, no indices.
#pragma once
#include <vector>

#include <glm/vec3.hpp>

#include "brickvox/mesh.h"

namespace bvxtest {

struct Soup {
    std::vector<glm::vec3> pos;
    bvx::MeshView view() const {
        bvx::MeshView v;
        v.positions = pos.data();
        v.vertexCount = pos.size();
        v.triangleCount = pos.size() / 3;
        return v;
    }
};

}  // namespace bvxtest
