// loadAnimatedGltf: nodes, skins, skinned and rigid primitives in mesh space, TRS animations.
#include <cmath>
#include <exception>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include <glm/gtc/type_ptr.hpp>
#include <tiny_gltf.h>

#include "brickvox/animation.h"
#include "io/gltf_access.h"

namespace bvx {
namespace {

using gltf::fail;
using gltf::str;

std::string nodeName(const tinygltf::Model& m, std::size_t i) {
    return "node " + str(i) + (m.nodes[i].name.empty() ? "" : " '" + m.nodes[i].name + "'");
}

class AnimLoader {
public:
    AnimLoader(const tinygltf::Model& m, const std::string& path, AnimatedModel& out) : mM(m), mPath(path), mOut(out) {}

    void run() {
        loadNodes();
        loadSkins();
        loadPrimitives();
        loadAnimations();
    }

private:
    void warn(const std::string& s) { mOut.warnings.push_back(mPath + ": " + s); }

    void loadNodes() {
        std::vector<int> parents = gltf::nodeParents(mM);
        mOut.nodes.resize(mM.nodes.size());
        for (std::size_t i = 0; i < mM.nodes.size(); ++i) {
            const tinygltf::Node& n = mM.nodes[i];
            AnimNode& a = mOut.nodes[i];
            a.name = n.name;
            a.parent = parents[i];
            gltf::localMatrix(n, int(i));  // validates the field sizes
            NodeTransform& t = a.rest;
            if (!n.matrix.empty()) {
                t.hasMatrix = true;
                t.matrix = glm::make_mat4(n.matrix.data());
            }
            if (!n.translation.empty()) t.translation = glm::make_vec3(n.translation.data());
            if (!n.scale.empty()) t.scale = glm::make_vec3(n.scale.data());
            if (!n.rotation.empty()) {
                glm::dquat q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
                double len = glm::length(q);
                if (len > 0.0) t.rotation = q / len;  // as loadGltf: a zero quaternion is no rotation
            }
        }
        // Parents-first order from the roots; nodes left over sit on a cycle.
        std::vector<std::uint32_t>& order = mOut.order;
        for (std::size_t i = 0; i < parents.size(); ++i)
            if (parents[i] == -1) order.push_back(std::uint32_t(i));
        for (std::size_t k = 0; k < order.size(); ++k)
            for (int c : mM.nodes[order[k]].children) order.push_back(std::uint32_t(c));
        if (order.size() != mM.nodes.size()) {
            std::vector<char> seen(mM.nodes.size(), 0);
            for (std::uint32_t n : order) seen[n] = 1;
            std::size_t bad = 0;
            while (seen[bad]) ++bad;
            fail("node hierarchy has a cycle through node " + str(bad));
        }
    }

    void loadSkins() {
        for (std::size_t s = 0; s < mM.skins.size(); ++s) {
            const tinygltf::Skin& in = mM.skins[s];
            std::string what = "skin " + str(s) + (in.name.empty() ? "" : " '" + in.name + "'");
            Skin out;
            out.name = in.name.empty() ? "skin" + str(s) : in.name;
            if (in.joints.empty()) fail(what + ": no joints");
            for (int j : in.joints) {
                if (j < 0 || std::size_t(j) >= mM.nodes.size())
                    fail(what + ": joint node " + std::to_string(j) + " out of range (" + str(mM.nodes.size()) +
                         " nodes)");
                out.joints.push_back(std::uint32_t(j));
            }
            if (in.skeleton < -1 || in.skeleton >= int(mM.nodes.size()))
                fail(what + ": skeleton node " + std::to_string(in.skeleton) + " out of range");
            out.skeleton = in.skeleton;
            out.inverseBind.assign(out.joints.size(), glm::mat4(1.0f));  // identity when absent (spec)
            if (in.inverseBindMatrices >= 0) {
                std::vector<float> f =
                    gltf::readFloats(mM, in.inverseBindMatrices, TINYGLTF_TYPE_MAT4, false, what + ": inverseBindMatrices");
                if (f.size() / 16 < out.joints.size())
                    fail(what + ": inverseBindMatrices has " + str(f.size() / 16) + " elements for " +
                         str(out.joints.size()) + " joints");
                for (std::size_t j = 0; j < out.joints.size(); ++j) out.inverseBind[j] = glm::make_mat4(&f[16 * j]);
            }
            mOut.skins.push_back(std::move(out));
        }
    }

    // Depth-first from the scene roots, children in order: the order loadGltf emits meshes in.
    void loadPrimitives() {
        std::vector<int> parents(mOut.nodes.size());
        for (std::size_t i = 0; i < parents.size(); ++i) parents[i] = mOut.nodes[i].parent;
        for (int root : gltf::sceneRoots(mM, parents)) {
            std::vector<int> stack{root};
            while (!stack.empty()) {
                int n = stack.back();
                stack.pop_back();
                addNode(n);
                const auto& ch = mM.nodes[n].children;
                for (auto c = ch.rbegin(); c != ch.rend(); ++c) stack.push_back(*c);
            }
        }
    }

    void addNode(int nodeIndex) {
        const tinygltf::Node& n = mM.nodes[nodeIndex];
        if (n.mesh < -1 || n.mesh >= int(mM.meshes.size()))
            fail("node " + std::to_string(nodeIndex) + ": mesh " + std::to_string(n.mesh) + " out of range (" +
                 str(mM.meshes.size()) + " meshes)");
        if (n.mesh < 0) return;
        if (n.skin < -1 || n.skin >= int(mOut.skins.size()))
            fail(nodeName(mM, std::size_t(nodeIndex)) + ": skin " + std::to_string(n.skin) + " out of range (" +
                 str(mOut.skins.size()) + " skins)");
        const tinygltf::Mesh& mesh = mM.meshes[n.mesh];
        std::string meshName = mesh.name.empty() ? "mesh" + std::to_string(n.mesh) : mesh.name;
        bool morphWarned = false;
        for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
            const tinygltf::Primitive& prim = mesh.primitives[p];
            std::string where = "mesh '" + meshName + "' primitive " + str(p);
            if (!prim.targets.empty() && !morphWarned) {
                morphWarned = true;
                bool nonzero = false;
                for (double w : n.weights.empty() ? mesh.weights : n.weights) nonzero |= w != 0.0;
                if (nonzero) warn("mesh '" + meshName + "': morph targets are not supported; default weights ignored");
            }
            gltf::PrimitiveGeometry geo;
            if (!gltf::readPrimitive(mM, prim, mPath, where, geo, mOut.warnings)) continue;
            if (geo.indices.empty()) {
                warn(where + ": no triangles, skipped");
                continue;
            }
            AnimatedPrimitive out;
            out.name = meshName + "#" + str(p);
            out.node = std::uint32_t(nodeIndex);
            out.skin = n.skin;
            out.positions = std::move(geo.positions);
            out.indices = std::move(geo.indices);
            if (n.skin >= 0) readInfluences(prim, where, out);
            mOut.primitives.push_back(std::move(out));
        }
    }

    void readInfluences(const tinygltf::Primitive& prim, const std::string& where, AnimatedPrimitive& out) {
        const Skin& skin = mOut.skins[std::size_t(out.skin)];
        auto j = prim.attributes.find("JOINTS_0");
        auto w = prim.attributes.find("WEIGHTS_0");
        if (j == prim.attributes.end() || w == prim.attributes.end())
            fail(where + ": skinned by skin '" + skin.name + "' but has no " +
                 (j == prim.attributes.end() ? "JOINTS_0" : "WEIGHTS_0") + " attribute");
        if (prim.attributes.count("JOINTS_1") || prim.attributes.count("WEIGHTS_1"))
            warn(where + ": more than four influences per vertex; JOINTS_1/WEIGHTS_1 ignored");
        out.joints = gltf::readJoints(mM, j->second, where + ": JOINTS_0");
        std::vector<float> wf = gltf::readFloats(mM, w->second, TINYGLTF_TYPE_VEC4, true, where + ": WEIGHTS_0");
        const std::size_t nv = out.positions.size();
        if (out.joints.size() != nv || wf.size() / 4 != nv)
            fail(where + ": JOINTS_0 has " + str(out.joints.size()) + " and WEIGHTS_0 " + str(wf.size() / 4) +
                 " elements for " + str(nv) + " vertices");
        const auto jointCount = std::uint32_t(skin.joints.size());
        out.weights.resize(nv);
        std::size_t zeroSum = 0, renormalized = 0, droppedIndex = 0;
        for (std::size_t v = 0; v < nv; ++v) {
            glm::vec4 wv = glm::make_vec4(&wf[4 * v]);
            glm::uvec4& jv = out.joints[v];
            double sum = 0.0;
            for (int c = 0; c < 4; ++c) {
                if (!std::isfinite(wv[c]) || wv[c] < 0.0f)
                    fail(where + ": vertex " + str(v) + ": weight " + std::to_string(wv[c]) + " (WEIGHTS_0 component " +
                         std::to_string(c) + ") is " + (std::isfinite(wv[c]) ? "negative" : "not finite"));
                if (jv[c] >= jointCount) {
                    if (wv[c] != 0.0f)
                        fail(where + ": vertex " + str(v) + ": joint index " + std::to_string(jv[c]) + " (JOINTS_0 component " +
                             std::to_string(c) + ") is beyond skin '" + skin.name + "' (" + str(jointCount) + " joints)");
                    jv[c] = 0;
                    ++droppedIndex;
                }
                sum += wv[c];
            }
            if (sum == 0.0) {
                jv = glm::uvec4(jointCount, 0, 0, 0);  // the node joint
                wv = glm::vec4(1, 0, 0, 0);
                ++zeroSum;
            } else {
                if (std::abs(sum - 1.0) > 1e-3) ++renormalized;  // rounding-level deviations are not news
                wv = glm::vec4(glm::dvec4(wv) / sum);
            }
            out.weights[v] = wv;
        }
        if (zeroSum) warn(where + ": " + str(zeroSum) + " vertices with weights summing to zero bound to the mesh node");
        if (renormalized) warn(where + ": " + str(renormalized) + " vertices with weights not summing to 1 renormalized");
        if (droppedIndex)
            warn(where + ": " + str(droppedIndex) + " zero-weight joint indices beyond the skin set to 0");
    }

    void loadAnimations() {
        for (std::size_t a = 0; a < mM.animations.size(); ++a) {
            const tinygltf::Animation& in = mM.animations[a];
            std::string what = "animation " + str(a) + (in.name.empty() ? "" : " '" + in.name + "'");
            Animation out;
            out.name = in.name;
            // Samplers are read when a TRS channel uses them: a "weights" sampler's output type
            // depends on the morph target count, which is irrelevant here.
            std::vector<int> remap(in.samplers.size(), -1);
            for (std::size_t c = 0; c < in.channels.size(); ++c) {
                const tinygltf::AnimationChannel& ch = in.channels[c];
                std::string cw = what + " channel " + str(c);
                if (ch.sampler < 0 || std::size_t(ch.sampler) >= in.samplers.size())
                    fail(cw + ": sampler " + std::to_string(ch.sampler) + " out of range (" + str(in.samplers.size()) +
                         " samplers)");
                if (ch.target_node == -1) {
                    warn(cw + ": no target node, ignored");
                    continue;
                }
                if (ch.target_node < 0 || std::size_t(ch.target_node) >= mM.nodes.size())
                    fail(cw + ": targets node " + std::to_string(ch.target_node) + ", which does not exist (" +
                         str(mM.nodes.size()) + " nodes)");
                const std::size_t node = std::size_t(ch.target_node);
                AnimPath path;
                if (ch.target_path == "translation") path = AnimPath::Translation;
                else if (ch.target_path == "rotation") path = AnimPath::Rotation;
                else if (ch.target_path == "scale") path = AnimPath::Scale;
                else if (ch.target_path == "weights") {
                    morphChannel(cw, node);
                    continue;
                } else {
                    warn(cw + ": path '" + ch.target_path + "' is not supported, ignored");
                    continue;
                }
                if (mOut.nodes[node].rest.hasMatrix)
                    fail(cw + ": animates " + nodeName(mM, node) + ", which has a matrix (glTF allows only TRS there)");
                int& s = remap[std::size_t(ch.sampler)];
                if (s < 0) {
                    s = int(out.samplers.size());
                    out.samplers.push_back(readSampler(in.samplers[std::size_t(ch.sampler)], path,
                                                       what + " sampler " + std::to_string(ch.sampler)));
                }
                const int need = path == AnimPath::Rotation ? 4 : 3;
                if (out.samplers[std::size_t(s)].components != need)
                    fail(cw + ": " + ch.target_path + " needs VEC" + std::to_string(need) + " outputs, sampler " +
                         std::to_string(ch.sampler) + " has VEC" + std::to_string(out.samplers[std::size_t(s)].components));
                out.channels.push_back({std::uint32_t(node), path, std::uint32_t(s)});
            }
            for (const AnimSampler& s : out.samplers) out.duration = std::max(out.duration, double(s.input.back()));
            mOut.animations.push_back(std::move(out));
        }
    }

    void morphChannel(const std::string& cw, std::size_t node) {
        int mesh = mM.nodes[node].mesh;
        bool hasTargets = false;
        if (mesh >= 0 && std::size_t(mesh) < mM.meshes.size())
            for (const auto& p : mM.meshes[std::size_t(mesh)].primitives) hasTargets |= !p.targets.empty();
        if (!hasTargets) {
            warn(cw + ": animates morph weights of " + nodeName(mM, node) + ", which has no morph targets; ignored");
            return;
        }
        const std::string& mn = mM.meshes[std::size_t(mesh)].name;
        throw gltf::LoadError{cw + ": animates the morph target weights of mesh '" +
                                  (mn.empty() ? "mesh" + std::to_string(mesh) : mn) + "' (" + nodeName(mM, node) +
                                  "): morph targets are not supported",
                              ErrorCode::Unsupported};
    }

    AnimSampler readSampler(const tinygltf::AnimationSampler& in, AnimPath path, const std::string& what) {
        AnimSampler s;
        if (in.interpolation.empty() || in.interpolation == "LINEAR") s.interpolation = Interpolation::Linear;
        else if (in.interpolation == "STEP") s.interpolation = Interpolation::Step;
        else if (in.interpolation == "CUBICSPLINE") s.interpolation = Interpolation::CubicSpline;
        else fail(what + ": unknown interpolation '" + in.interpolation + "'");
        s.input = gltf::readFloats(mM, in.input, TINYGLTF_TYPE_SCALAR, false, what + ": input");
        if (s.input.empty()) fail(what + ": input has no keys");
        for (std::size_t k = 0; k < s.input.size(); ++k) {
            if (!std::isfinite(s.input[k])) fail(what + ": input time " + str(k) + " is not finite");
            if (k > 0 && !(s.input[k] > s.input[k - 1]))
                fail(what + ": input times not strictly increasing (key " + str(k) + ": " + std::to_string(s.input[k]) +
                     " after " + std::to_string(s.input[k - 1]) + ")");
        }
        const tinygltf::Accessor& out = gltf::accessorAt(mM, in.output, what + ": output");
        s.components = gltf::componentCount(out.type);
        if (s.components != 3 && s.components != 4)
            fail(what + ": output is " + gltf::typeName(out.type) + ", not VEC3 (translation/scale) or VEC4 (rotation)");
        // Normalized integers are allowed for rotations only (glTF 2.0, animation samplers).
        s.output = gltf::readFloats(mM, in.output, out.type, path == AnimPath::Rotation && s.components == 4,
                                    what + ": output");
        const std::size_t values = s.output.size() / std::size_t(s.components);
        const bool cubic = s.interpolation == Interpolation::CubicSpline;
        if (cubic && s.input.size() < 2) fail(what + ": CUBICSPLINE needs at least 2 keys, has 1");
        if (values != s.input.size() * (cubic ? 3 : 1))
            fail(what + ": " + str(s.input.size()) + " input keys but " + str(values) + " output values (" +
                 (cubic ? "CUBICSPLINE needs 3 per key: " + str(3 * s.input.size()) : "needs " + str(s.input.size())) +
                 ")");
        for (float f : s.output)
            if (!std::isfinite(f)) fail(what + ": output has a non-finite value");
        return s;
    }

    const tinygltf::Model& mM;
    const std::string& mPath;
    AnimatedModel& mOut;
};

template <typename Parse>
Result<AnimatedModel> loadImpl(const std::string& name, Parse parse) {
    AnimatedModel model;
    model.source = name;
    tinygltf::Model m;
    if (Status s = parse(m, model.warnings); !s) return s;
    AnimLoader(m, name, model).run();
    return model;
}

}  // namespace

Result<AnimatedModel> loadAnimatedGltf(const std::string& path) {
    return gltf::guardedLoad<AnimatedModel>(path, [&] {
        return loadImpl(path, [&](tinygltf::Model& m, std::vector<std::string>& w) {
            return gltf::parseFile(path, m, w);
        });
    });
}

Result<AnimatedModel> loadAnimatedGltfFromMemory(std::span<const std::uint8_t> bytes, const std::string& name) {
    return gltf::guardedLoad<AnimatedModel>(name, [&] {
        return loadImpl(name, [&](tinygltf::Model& m, std::vector<std::string>& w) {
            return gltf::parseBytes(bytes, name, std::nullopt, m, w);
        });
    });
}

}  // namespace bvx
