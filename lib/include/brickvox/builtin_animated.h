// The animated content of the built-in animated scene, generated in code (no model files): a
// skinned character with a walk cycle and a wave, and a flag whose Catmull-Clark cage waves.
// Both are in their own space, Y up; the caller places instances of them.
#pragma once
#include <vector>

#include <glm/vec3.hpp>

#include "brickvox/animation.h"
#include "brickvox/subdivision.h"

namespace bvx {

// A skinned humanoid, as loadAnimatedGltf would return it from a file ("builtin:character"):
//   - nodes: 0 "character" (the mesh node, identity), then 15 joints under it, parents before
//     children: hips, spine, chest, neck, head, upperArm/lowerArm .L/.R, upperLeg/lowerLeg/foot
//     .L/.R; every rest rotation is identity, so a joint's local axes are the model's axes;
//   - skins[0]: those 15 joints, inverseBind = inverse of each joint's rest world matrix (the rest
//     pose skins to the bind positions);
//   - primitives[0] "character#0", node 0, skin 0: 6,672 triangles (3,350 vertices), one closed
//     surface per body part (torso with neck and head, arms, legs, feet; they overlap where they
//     join), wound counter-clockwise seen from outside; four influences per vertex (unused ones
//     joint 0, weight 0), at most two nonzero, blended smoothly across joints;
//   - animations "walk" (1 s, a loop in place) and "wave" (2 s, right arm; starts and ends at the
//     rest pose): LINEAR rotation (x,y,z,w) and translation keys.
// Units: model units ~ metres; 1.7 tall, feet on y = 0 (at rest; during the walk exactly at its
// keys and within 1 cm between them), facing +z, the character's left at +x. Deterministic
// (bitwise the same every call); a few ms to build (the walk's hips heights are solved by skinning).
// Use: addSkinnedMesh(prim.positions, prim.joints, prim.weights, skin joints + 1, prim.indices),
// then each frame evaluatePose + jointMatrices + setJointMatrices, as for a loaded glTF.
AnimatedModel builtinCharacter();

inline constexpr const char* kBuiltinFlagName = "flag";
inline constexpr double kBuiltinFlagPeriod = 1.0;  // seconds: builtinFlagPoints repeats with it
inline constexpr float kBuiltinFlagWidth = 1.2f;   // along +x from the pole edge at x = 0
inline constexpr float kBuiltinFlagHeight = 0.8f;  // along +y from the lower edge
inline constexpr float kBuiltinFlagBottom = 1.2f;  // y of the lower edge

// A flag's Catmull-Clark control cage: a single-sided sheet of 8 x 5 quads (9 x 6 points, point
// (i, j) at index j * 9 + i, i along x, j along y) in the z = 0 plane, x in [0, 1.2], y in
// [1.2, 2.0], facing +z (counter-clockwise seen from +z). Boundary EdgeAndCorner: the limit
// boundary is the B-spline curve of the boundary points and the four corners stay at their cage
// points, so the refined flag keeps its rectangle (EdgeOnly would round the corners off) and its
// pole edge stays where the pole column is. Valid for
// SubdivSurface::create at every level 1..4; a flag pole is the caller's (x = 0, along y).
SubdivCage builtinFlagCage();

// The cage animated at `time` seconds (any finite value): out[i] = cage.points[i] displaced in z
// by a wave travelling away from the pole, amplitude growing from 0 at x = 0 (the pole column
// stays exactly still) to 0.15 at x = 1.2, plus a slight sag of the free edge; periodic in time
// with kBuiltinFlagPeriod. `out` is resized to cage.points.size() (its storage reused).
// Preconditions: `cage` is builtinFlagCage()'s (or any cage whose points lie in that rectangle:
// the displacement is a function of a point's rest position only); `time` is finite.
void builtinFlagPoints(const SubdivCage& cage, double time, std::vector<glm::vec3>& out);

}  // namespace bvx
