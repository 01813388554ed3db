// glTF 2.0 loader: tinygltf parses, gltf_access validates, this file flattens to world-space
// triangles at the bind pose.
#include <cmath>
#include <exception>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <tiny_gltf.h>

#include "brickvox/io.h"
#include "io/gltf_access.h"

namespace bvx {
namespace {

using gltf::fail;
using gltf::str;

class Flattener {
public:
    Flattener(const tinygltf::Model& m, const std::string& path, Scene& scene) : mModel(m), mPath(path), mScene(scene) {}

    void run() {
        std::vector<int> parents = gltf::nodeParents(mModel);
        for (int r : gltf::sceneRoots(mModel, parents)) walk(r);
    }

private:
    // Iterative, so a deep hierarchy cannot overflow the stack; a path longer than the node count
    // can only come from a cycle.
    void walk(int root) {
        struct Item {
            int node;
            glm::dmat4 parent;
            std::size_t depth;
        };
        std::vector<Item> stack{{root, glm::dmat4(1.0), 0}};
        while (!stack.empty()) {
            Item it = stack.back();
            stack.pop_back();
            if (it.depth >= mModel.nodes.size()) fail("node hierarchy has a cycle through node " + std::to_string(it.node));
            const tinygltf::Node& n = mModel.nodes[it.node];
            glm::dmat4 world = it.parent * gltf::localMatrix(n, it.node);
            if (n.mesh >= 0) {
                if (std::size_t(n.mesh) >= mModel.meshes.size())
                    fail("node " + std::to_string(it.node) + ": mesh " + std::to_string(n.mesh) + " out of range (" +
                         str(mModel.meshes.size()) + " meshes)");
                addMesh(n.mesh, world);
            } else if (n.mesh < -1) {
                fail("node " + std::to_string(it.node) + ": mesh " + std::to_string(n.mesh) + " out of range");
            }
            for (auto c = n.children.rbegin(); c != n.children.rend(); ++c) stack.push_back({*c, world, it.depth + 1});
        }
    }

    void addMesh(int meshIndex, const glm::dmat4& world) {
        const tinygltf::Mesh& mesh = mModel.meshes[meshIndex];
        std::string meshName = mesh.name.empty() ? "mesh" + std::to_string(meshIndex) : mesh.name;
        for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
            std::string where = "mesh '" + meshName + "' primitive " + str(p);
            gltf::PrimitiveGeometry geo;
            if (!gltf::readPrimitive(mModel, mesh.primitives[p], mPath, where, geo, mScene.warnings)) continue;
            Mesh out;
            out.name = meshName + "#" + str(p);
            out.indices = std::move(geo.indices);
            out.positions.reserve(geo.positions.size());
            for (std::size_t v = 0; v < geo.positions.size(); ++v) {
                glm::dvec4 w = world * glm::dvec4(glm::dvec3(geo.positions[v]), 1.0);
                glm::vec3 f(w);
                if (!std::isfinite(f.x) || !std::isfinite(f.y) || !std::isfinite(f.z))
                    fail(where + ": vertex " + str(v) + " has a non-finite world position");
                out.positions.push_back(f);
            }
            if (out.indices.empty()) {
                mScene.warnings.push_back(mPath + ": " + where + ": no triangles, skipped");
                continue;
            }
            mScene.meshes.push_back(std::move(out));
        }
    }

    const tinygltf::Model& mModel;
    const std::string& mPath;
    Scene& mScene;
};

// `parse` fills the model (from a file or from memory); `name` prefixes every message.
template <typename Parse>
Result<Scene> loadGltfImpl(const std::string& name, Parse parse) {
    Scene scene;
    scene.source = name;
    tinygltf::Model model;
    if (Status s = parse(model, scene.warnings); !s) return s;
    Flattener(model, name, scene).run();
    return scene;
}

}  // namespace

Result<Scene> loadGltf(const std::string& path) {
    return gltf::guardedLoad<Scene>(path, [&] {
        return loadGltfImpl(path, [&](tinygltf::Model& m, std::vector<std::string>& w) {
            return gltf::parseFile(path, m, w);
        });
    });
}

Result<Scene> loadGltfFromMemory(std::span<const std::uint8_t> bytes, const std::string& name) {
    return gltf::guardedLoad<Scene>(name, [&] {
        return loadGltfImpl(name, [&](tinygltf::Model& m, std::vector<std::string>& w) {
            return gltf::parseBytes(bytes, name, std::nullopt, m, w);
        });
    });
}

}  // namespace bvx
