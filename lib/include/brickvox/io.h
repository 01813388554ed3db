// Loading scenes: glTF 2.0, OBJ, and the built-in procedural scene.
#pragma once
#include <cstdint>
#include <span>
#include <string>

#include "brickvox/mesh.h"
#include "brickvox/status.h"

namespace bvx {

// Loads a .gltf/.glb (by tinygltf) or .obj file into world-space meshes, picked by extension.
// glTF: every TRIANGLES/TRIANGLE_STRIP/TRIANGLE_FAN primitive of every node, with the node's
// world transform, at the bind pose; other modes are skipped with a warning naming them.
// OBJ: polygons fan-triangulated, negative indices, OpenSubdiv `t` tags ignored.
// Errors name the file and the element.
// Thread safety: the loaders and scene makers of this header keep no global state: they may run
// on several threads at once.
Result<Scene> loadScene(const std::string& path);
Result<Scene> loadGltf(const std::string& path);
Result<Scene> loadObj(const std::string& path);
// loadGltf of glTF JSON or GLB bytes held in memory; `name` stands for the path in messages.
// External URIs (buffers, images) are refused, never read: only data: URIs and the GLB BIN chunk.
Result<Scene> loadGltfFromMemory(std::span<const std::uint8_t> bytes, const std::string& name);

// The built-in procedural scene (no files needed): a ground plane, a torus knot and spheres.
Scene builtinScene();

// The "teapot in a stadium" scene (source "builtin:stadium"): `centre` at the middle of a square
// of side `side` in x and z, and a copy of `ring` at each of its corners and edge midpoints (8),
// every copy standing on y = 0 (its bounds' bottom centre moved there).
Scene stadiumScene(const Scene& centre, const Scene& ring, float side = 200.0f);
// stadiumScene of CesiumMan (gltf/CesiumMan/CesiumMan.glb, bind pose) and Suzanne
// (gltf/Suzanne/Suzanne.gltf) under `assetsDir` (e.g. ../shared/assets); errors name the file.
Result<Scene> loadStadiumScene(const std::string& assetsDir);

}  // namespace bvx
