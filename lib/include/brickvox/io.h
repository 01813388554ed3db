// Loading scenes: glTF 2.0, OBJ, and the built-in procedural scene.
#pragma once
#include <string>

#include "brickvox/mesh.h"
#include "brickvox/status.h"

namespace bvx {

// Loads a .gltf/.glb (by tinygltf) or .obj file into world-space meshes, picked by extension.
// glTF: every TRIANGLES/TRIANGLE_STRIP/TRIANGLE_FAN primitive of every node, with the node's
// world transform, at the bind pose; other modes are skipped with a warning naming them.
// OBJ: polygons fan-triangulated, negative indices, OpenSubdiv `t` tags ignored.
// Errors name the file and the element.
Result<Scene> loadScene(const std::string& path);
Result<Scene> loadGltf(const std::string& path);
Result<Scene> loadObj(const std::string& path);

// The built-in procedural scene (no files needed): a ground plane, a torus knot and spheres.
Scene builtinScene();

}  // namespace bvx
