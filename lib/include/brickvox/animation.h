// Animated glTF: node hierarchy, skins and TRS animations; sampling, joint matrices, and linear
// blend skinning on the CPU (the oracle of the GPU skinning pass).
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "brickvox/mesh.h"
#include "brickvox/status.h"

namespace bvx {

// A node's local transform: T * R * S, or a fixed matrix (glTF forbids animating such nodes).
struct NodeTransform {
    glm::dvec3 translation{0.0};
    glm::dquat rotation{1.0, 0.0, 0.0, 0.0};  // glm order (w, x, y, z); unit length
    glm::dvec3 scale{1.0};
    bool hasMatrix = false;
    glm::dmat4 matrix{1.0};  // used when hasMatrix
    glm::dmat4 toMatrix() const;
};

struct AnimNode {
    std::string name;
    int parent = -1;     // node index, -1 for a root
    NodeTransform rest;  // as stored in the file
};

struct Skin {
    std::string name;
    std::vector<std::uint32_t> joints;   // node indices
    std::vector<glm::mat4> inverseBind;  // one per joint; identity where the file has none
    int skeleton = -1;                   // the file's hint; not needed for skinning
};

// One TRIANGLES / TRIANGLE_STRIP / TRIANGLE_FAN primitive of a mesh node, in mesh space.
// Skinned (skin >= 0): `joints` and `weights` hold four influences per vertex, weights >= 0
// summing to 1. Joint index j < J (J = the skin's joint count) is skin joint j; j == J is the
// "node joint", the mesh node's own world matrix (see jointMatrices), used by repaired vertices.
// Rigid (skin == -1): `joints` and `weights` are empty and the node's world matrix moves it.
struct AnimatedPrimitive {
    std::string name;                    // "MESH#p", as loadGltf names it
    std::uint32_t node = 0;              // the node that instantiates the mesh
    int skin = -1;                       // index into AnimatedModel::skins, or -1
    std::vector<glm::vec3> positions;    // bind pose
    std::vector<std::uint32_t> indices;  // 3 per triangle, each < positions.size()
    std::vector<glm::uvec4> joints;
    std::vector<glm::vec4> weights;
    std::size_t triangleCount() const { return indices.size() / 3; }
};

enum class AnimPath : std::uint8_t { Translation, Rotation, Scale };
enum class Interpolation : std::uint8_t { Linear, Step, CubicSpline };

// Keyframes. `output` holds `components` floats per value (3: translation/scale; 4: rotation
// x,y,z,w), one value per key, or for CUBICSPLINE three per key: in-tangent, value, out-tangent.
struct AnimSampler {
    Interpolation interpolation = Interpolation::Linear;
    std::vector<float> input;  // key times in seconds, strictly increasing, finite
    std::vector<float> output;
    int components = 3;
};

struct AnimChannel {
    std::uint32_t node = 0;
    AnimPath path = AnimPath::Translation;
    std::uint32_t sampler = 0;  // index into Animation::samplers
};

struct Animation {
    std::string name;
    std::vector<AnimSampler> samplers;
    std::vector<AnimChannel> channels;  // applied in order (a later one on the same target wins)
    double duration = 0.0;              // largest key time; the timeline starts at 0
};

// Thread safety: plain data; the functions of this header only read their const inputs (the loader
// keeps no global state), so threads may share one model, each evaluating into its own Pose.
struct AnimatedModel {
    std::string source;
    std::vector<AnimNode> nodes;
    std::vector<std::uint32_t> order;  // every node, parents before children
    std::vector<Skin> skins;
    std::vector<AnimatedPrimitive> primitives;  // the scene's, in loadGltf's order
    std::vector<Animation> animations;
    std::vector<std::string> warnings;  // things ignored or repaired while loading (named)
    std::size_t triangleCount() const;
};

// Loads a .gltf/.glb for animation. Primitives as loadGltf finds them (non-triangle modes skipped
// with a warning), kept in mesh space with their node and skin; the whole node hierarchy; every
// animation's translation/rotation/scale channels (LINEAR, STEP, CUBICSPLINE; float outputs, or
// normalized integers for rotations).
// JOINTS_0 is unsigned byte/short; WEIGHTS_0 float or normalized unsigned byte/short. Repairs
// (each reported in `warnings` with the primitive's name and a vertex count):
//   - weights are divided by their sum when it is positive (reported when it is off 1 by > 1e-3);
//   - a vertex whose weights sum to zero is bound to the node joint (it moves with the mesh node,
//     like a rigid mesh);
//   - a joint index beyond the skin whose weight is zero is set to 0;
//   - JOINTS_1/WEIGHTS_1 (more than four influences) are ignored, the first four renormalized.
// Morph targets are ignored (a warning when the default weights are not all zero), except that
// an animation channel animating the weights of a mesh with morph targets is an Unsupported
// error naming the mesh; "weights" channels on meshes without targets are ignored with a warning.
// ParseError, naming the element: a negative or non-finite weight; a joint index beyond the
// skin's joint count with a nonzero weight; a skinned mesh without JOINTS_0/WEIGHTS_0; a channel
// targeting a node that does not exist, or a node with a matrix; sampler input and output counts
// that do not match (CUBICSPLINE needs three outputs per key and two keys); key times not
// strictly increasing or not finite; an output type that does not fit the channel's path;
// inverseBindMatrices with fewer elements than joints; cycles in the node hierarchy.
Result<AnimatedModel> loadAnimatedGltf(const std::string& path);
// The same for glTF JSON or GLB bytes in memory (`name` in messages); external URIs are refused.
Result<AnimatedModel> loadAnimatedGltfFromMemory(std::span<const std::uint8_t> bytes, const std::string& name);

enum class TimeMode : std::uint8_t {
    Loop,   // time wraps into [0, duration): t - duration * floor(t / duration)
    Clamp,  // time clamps to [0, duration]
};

struct AnimationSelect {
    static constexpr int kRestPose = -1;
    int index = 0;     // used when `name` is empty; kRestPose: no animation
    std::string name;  // picks the first animation with this name
    TimeMode mode = TimeMode::Loop;
};

// The selected animation's index, or kRestPose. Index 0 on a model without animations is the
// rest pose. InvalidArgument for an unknown name or an index out of range (both named).
Result<int> findAnimation(const AnimatedModel& model, const AnimationSelect& select);

// The time at which an animation's samplers are evaluated for global time `time` (finite).
double animationTime(const Animation& animation, double time, TimeMode mode);

// The sampler's value at `t` seconds (its own time, e.g. from animationTime), per glTF 2.0
// appendix C: before the first key the first value, after the last key the last value, on a key
// that key's value; LINEAR translation/scale lerp, LINEAR rotation slerp along the shorter arc
// (keys normalized first); STEP the previous key; CUBICSPLINE Hermite with tangents scaled by
// the key interval. Rotations come back normalized as (x, y, z, w); translation/scale in xyz.
// Preconditions: the sampler is valid (as loadAnimatedGltf makes them) and fits `path`.
glm::dvec4 sampleAnimSampler(const AnimSampler& sampler, AnimPath path, double t);

// Every node's local transform and world matrix at one time.
struct Pose {
    std::vector<NodeTransform> local;
    std::vector<glm::dmat4> world;
};

// Fills `pose` (reusing its storage). Preconditions: `animation` is kRestPose or a valid index;
// `time` is finite.
void evaluatePose(const AnimatedModel& model, int animation, double time, TimeMode mode, Pose& pose);
// The same after findAnimation; InvalidArgument for a bad selection or a non-finite time.
Result<Pose> evaluatePose(const AnimatedModel& model, const AnimationSelect& select, double time);

// The matrices a primitive is deformed with at `pose`, into `out`: for a skinned primitive
// world(joint k) * inverseBind(k) for each skin joint k, then the node joint (the mesh node's
// world matrix) — the mesh node's transform is otherwise ignored, as glTF specifies; for a rigid
// primitive the node's world matrix alone. Precondition: `pose` was evaluated for `model`.
void jointMatrices(const AnimatedModel& model, const AnimatedPrimitive& prim, const Pose& pose,
                   std::vector<glm::mat4>& out);

// Linear blend skinning with four influences:
//   out[v] = sum_i weights[v][i] * (M[joints[v][i]] * vec4(bind[v], 1)).xyz   (in double)
// With `joints` and `weights` empty every vertex uses M[0] (a rigid transform).
// Preconditions: out.size() == bind.size(); joints and weights both empty or both bind.size()
// long; every joint index < M.size(); M is not empty.
void skinCpu(std::span<const glm::vec3> bind, std::span<const glm::uvec4> joints, std::span<const glm::vec4> weights,
             std::span<const glm::mat4> M, std::span<glm::vec3> out);

// World-space triangles of every primitive at `time` (one Mesh per primitive, named and ordered
// as loadGltf does), CPU-skinned. InvalidArgument for a bad selection or a non-finite time.
// At the rest pose the rigid primitives equal loadGltf's; skinned ones equal it only where the
// file's inverse bind matrices undo the joints' rest transforms relative to the mesh node.
Result<Scene> evaluateAnimatedGltf(const AnimatedModel& model, const AnimationSelect& select, double time);

}  // namespace bvx
