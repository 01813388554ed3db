// glTF helpers shared by the static loader (gltf.cpp) and the animated one (anim/gltf_anim.cpp):
// file parsing, bounds-checked accessor reads, primitive triangles, node transforms and hierarchy.
// Internal: the readers throw LoadError, which each loader turns into a Status at its API boundary.
#pragma once
#include <cstddef>
#include <cstdint>
#include <exception>
#include <new>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <tiny_gltf.h>

#include "brickvox/status.h"

namespace bvx::gltf {

struct LoadError {
    std::string message;
    ErrorCode code = ErrorCode::ParseError;
};

[[noreturn]] void fail(std::string message);
std::string str(std::size_t v);
const char* typeName(int type);
const char* modeName(int mode);
int componentCount(int type);  // SCALAR 1 ... MAT4 16; 0 if unknown

// Runs a loader's body and turns what it throws into a Status prefixed with `name`: LoadError
// keeps its code, bad_alloc is OutOfMemory, anything else a ParseError.
template <typename T, typename Body>
Result<T> guardedLoad(const std::string& name, Body body) {
    try {
        return body();
    } catch (const LoadError& e) {
        return Status(e.code, name + ": " + e.message);
    } catch (const std::bad_alloc&) {
        return Status(ErrorCode::OutOfMemory, name + ": out of memory while loading");
    } catch (const std::exception& e) {
        return Status(ErrorCode::ParseError, name + ": " + e.what());
    } catch (...) {
        return Status(ErrorCode::ParseError, name + ": unknown error while loading");
    }
}

// Reads `path` (GLB sniffed by its magic) into `model`; IoError / ParseError name the file.
// tinygltf's own warnings go to `warnings`, prefixed with the path. Images are not decoded.
Status parseFile(const std::string& path, tinygltf::Model& model, std::vector<std::string>& warnings);
// Parses glTF JSON or GLB `bytes`; messages name `name`. External URIs (buffers, images) resolve
// against `baseDir`; without one they are refused (only data: URIs and the GLB BIN chunk are read),
// so bytes from memory cannot make the loader read arbitrary files.
Status parseBytes(std::span<const unsigned char> bytes, const std::string& name,
                  const std::optional<std::string>& baseDir, tinygltf::Model& model,
                  std::vector<std::string>& warnings);

const tinygltf::Accessor& accessorAt(const tinygltf::Model& m, int index, const std::string& what);

// Float VEC3 positions (sparse applied). `where` names the primitive.
std::vector<glm::vec3> readPositions(const tinygltf::Model& m, int index, const std::string& where);
// Unsigned byte/short/int scalars.
std::vector<std::uint32_t> readIndices(const tinygltf::Model& m, int index, const std::string& where);

// count × components floats of accessor `index`, which must have type `type`. Float components
// are copied; with `normalized` allowed, (u)byte/(u)short components marked normalized are
// converted as the spec says (unsigned c/max, signed max(c/max, -1)). `what` names the element.
std::vector<float> readFloats(const tinygltf::Model& m, int index, int type, bool normalized, const std::string& what);
// Unsigned byte/short VEC4 (JOINTS_n).
std::vector<glm::uvec4> readJoints(const tinygltf::Model& m, int index, const std::string& what);

// A TRIANGLES/TRIANGLE_STRIP/TRIANGLE_FAN primitive in mesh space: positions, and a triangle list
// in the spec's order and winding (strips and fans drop index-degenerate triangles).
struct PrimitiveGeometry {
    std::vector<glm::vec3> positions;
    std::vector<std::uint32_t> indices;  // 3 per triangle, each < positions.size()
};
// False (and a warning "PATH: WHERE: ...") for a primitive that is not made of triangles.
bool readPrimitive(const tinygltf::Model& m, const tinygltf::Primitive& prim, const std::string& path,
                   const std::string& where, PrimitiveGeometry& out, std::vector<std::string>& warnings);

// The node's local matrix (matrix, or T * R * S with the quaternion normalized).
glm::dmat4 localMatrix(const tinygltf::Node& n, int index);

// Parent of every node (-1 for none), checking child indices and the one-parent rule.
std::vector<int> nodeParents(const tinygltf::Model& m);
// Root nodes to draw: the default scene's; else every scene's (each once); with no scenes, every
// node without a parent. Checks scene node indices.
std::vector<int> sceneRoots(const tinygltf::Model& m, const std::vector<int>& parents);

// tinygltf messages as one printable line.
std::string oneLine(std::string s);

}  // namespace bvx::gltf
