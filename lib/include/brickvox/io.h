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

// The "town" (source "builtin:town"): a game-sized static level, procedural (no files needed): a
// ground of 20,000 triangles and `buildings` boxes (walls and roof, each face cut into
// tessellation^2 quads: 10 * tessellation^2 triangles a building) on a square of 6 m plots, 2-4 m
// wide and 3-15 m tall; the defaults make 1,020,000 triangles on a 192 m square.
struct TownOptions {
    int buildings = 1000;    // 0..100000
    int tessellation = 10;   // 1..100
    int characters = 20;     // loadTownScene's CesiumMen
};
Scene townScene(const TownOptions& options = {});
// The side of the town's square, and a point of its streets for character i having walked `walked`
// metres (along z, wrapping).
float townSide(const TownOptions& options);
glm::vec3 townStreetPoint(const TownOptions& options, int i, float walked);
// townScene with options.characters copies of CesiumMan (gltf/CesiumMan/CesiumMan.glb under
// `assetsDir`, bind pose) standing in its streets; errors name the file.
Result<Scene> loadTownScene(const std::string& assetsDir, const TownOptions& options = {});

}  // namespace bvx
