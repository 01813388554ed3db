// glTF 2.0 loader: tinygltf parses, this file validates and flattens to world-space triangles.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <tiny_gltf.h>

#include "brickvox/io.h"

namespace bvx {
namespace {

// Thrown inside this file only; loadGltf turns it into a ParseError naming the file.
struct LoadError {
    std::string message;
};

[[noreturn]] void fail(std::string message) { throw LoadError{std::move(message)}; }

std::string str(std::size_t v) { return std::to_string(v); }

// Images are irrelevant to voxelization; accepting them unread also makes missing textures harmless.
bool ignoreImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
    return true;
}

const char* typeName(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return "SCALAR";
        case TINYGLTF_TYPE_VEC2: return "VEC2";
        case TINYGLTF_TYPE_VEC3: return "VEC3";
        case TINYGLTF_TYPE_VEC4: return "VEC4";
        case TINYGLTF_TYPE_MAT2: return "MAT2";
        case TINYGLTF_TYPE_MAT3: return "MAT3";
        case TINYGLTF_TYPE_MAT4: return "MAT4";
        default: return "unknown";
    }
}

const char* modeName(int mode) {
    switch (mode) {
        case TINYGLTF_MODE_POINTS: return "POINTS";
        case TINYGLTF_MODE_LINE: return "LINES";
        case TINYGLTF_MODE_LINE_LOOP: return "LINE_LOOP";
        case TINYGLTF_MODE_LINE_STRIP: return "LINE_STRIP";
        default: return "unknown";
    }
}

std::size_t indexSize(int componentType) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return 4;
        default: return 0;
    }
}

// memcpy because glTF only promises component alignment, and a hostile file not even that.
std::uint32_t readIndex(const unsigned char* p, std::size_t size) {
    if (size == 1) return *p;
    if (size == 2) {
        std::uint16_t v;
        std::memcpy(&v, p, 2);
        return v;
    }
    std::uint32_t v;
    std::memcpy(&v, p, 4);
    return v;
}

struct Bytes {
    const unsigned char* data = nullptr;
    std::size_t stride = 0;
};

// `count` elements of `elemSize` bytes from `offset` in bufferView `bv`, bounds-checked against
// the view and the view against its buffer. `stride` 0 takes the view's byteStride (or packed).
Bytes viewBytes(const tinygltf::Model& m, int bv, std::size_t offset, std::size_t count, std::size_t elemSize,
                std::size_t stride, const std::string& what) {
    if (bv < 0 || std::size_t(bv) >= m.bufferViews.size())
        fail(what + ": bufferView " + std::to_string(bv) + " out of range (" + str(m.bufferViews.size()) + " views)");
    const tinygltf::BufferView& view = m.bufferViews[bv];
    if (view.buffer < 0 || std::size_t(view.buffer) >= m.buffers.size())
        fail(what + ": bufferView " + std::to_string(bv) + " names buffer " + std::to_string(view.buffer) +
             ", out of range (" + str(m.buffers.size()) + " buffers)");
    const std::vector<unsigned char>& buf = m.buffers[view.buffer].data;
    if (view.byteOffset > buf.size() || view.byteLength > buf.size() - view.byteOffset)
        fail(what + ": bufferView " + std::to_string(bv) + " (offset " + str(view.byteOffset) + ", length " +
             str(view.byteLength) + ") exceeds buffer " + std::to_string(view.buffer) + " (" + str(buf.size()) +
             " bytes)");
    std::size_t s = stride ? stride : (view.byteStride ? view.byteStride : elemSize);
    if (s < elemSize) fail(what + ": byteStride " + str(s) + " is smaller than the element (" + str(elemSize) + " bytes)");
    // (count-1)*s + elemSize <= length - offset, written so that nothing can overflow.
    std::size_t len = view.byteLength;
    if (count > 0 && (offset > len || elemSize > len - offset || (count - 1) > (len - offset - elemSize) / s))
        fail(what + ": " + str(count) + " elements of " + str(elemSize) + " bytes, stride " + str(s) + ", at offset " +
             str(offset) + " exceed bufferView " + std::to_string(bv) + " (" + str(len) + " bytes)");
    return {buf.data() + view.byteOffset + offset, s};
}

const tinygltf::Accessor& accessorAt(const tinygltf::Model& m, int index, const std::string& what) {
    if (index < 0 || std::size_t(index) >= m.accessors.size())
        fail(what + ": accessor " + std::to_string(index) + " out of range (" + str(m.accessors.size()) +
             " accessors)");
    return m.accessors[index];
}

// Sparse accessors overwrite some elements of the (possibly all-zero) base data.
template <typename Put>
void applySparse(const tinygltf::Model& m, const tinygltf::Accessor& a, std::size_t elemSize, const std::string& what,
                 Put put) {
    if (!a.sparse.isSparse) return;
    const auto& sp = a.sparse;
    std::size_t isz = indexSize(sp.indices.componentType);
    if (sp.count < 0 || sp.indices.byteOffset < 0 || sp.values.byteOffset < 0 || isz == 0)
        fail(what + ": malformed sparse accessor");
    std::size_t n = std::size_t(sp.count);
    Bytes idx = viewBytes(m, sp.indices.bufferView, std::size_t(sp.indices.byteOffset), n, isz, isz,
                          what + " sparse indices");
    Bytes val = viewBytes(m, sp.values.bufferView, std::size_t(sp.values.byteOffset), n, elemSize, elemSize,
                          what + " sparse values");
    for (std::size_t k = 0; k < n; ++k) {
        std::uint32_t i = readIndex(idx.data + k * isz, isz);
        if (i >= a.count) fail(what + ": sparse index " + str(i) + " out of range (" + str(a.count) + " elements)");
        put(i, val.data + k * elemSize);
    }
}

std::vector<glm::vec3> readPositions(const tinygltf::Model& m, int index, const std::string& where) {
    std::string what = where + ": POSITION accessor " + std::to_string(index);
    const tinygltf::Accessor& a = accessorAt(m, index, where + ": POSITION");
    if (a.type != TINYGLTF_TYPE_VEC3 || a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
        fail(what + ": POSITION must be float VEC3 (is " + typeName(a.type) + ", componentType " +
             std::to_string(a.componentType) + ")");
    if (a.count > std::numeric_limits<std::uint32_t>::max()) fail(what + ": too many vertices");
    Bytes b;
    if (a.bufferView >= 0) b = viewBytes(m, a.bufferView, a.byteOffset, a.count, 12, 0, what);  // before allocating
    std::vector<glm::vec3> out(a.count, glm::vec3(0.0f));  // no bufferView: zeros (then sparse)
    if (b.data)
        for (std::size_t i = 0; i < a.count; ++i) std::memcpy(&out[i], b.data + i * b.stride, 12);
    applySparse(m, a, 12, what, [&](std::uint32_t i, const unsigned char* p) { std::memcpy(&out[i], p, 12); });
    return out;
}

std::vector<std::uint32_t> readIndices(const tinygltf::Model& m, int index, const std::string& where) {
    std::string what = where + ": indices accessor " + std::to_string(index);
    const tinygltf::Accessor& a = accessorAt(m, index, where + ": indices");
    std::size_t isz = indexSize(a.componentType);
    if (a.type != TINYGLTF_TYPE_SCALAR || isz == 0)
        fail(what + ": indices must be unsigned byte/short/int SCALAR (is " + typeName(a.type) +
             ", componentType " + std::to_string(a.componentType) + ")");
    Bytes b;
    if (a.bufferView >= 0) b = viewBytes(m, a.bufferView, a.byteOffset, a.count, isz, 0, what);
    std::vector<std::uint32_t> out(a.count, 0u);
    if (b.data)
        for (std::size_t i = 0; i < a.count; ++i) out[i] = readIndex(b.data + i * b.stride, isz);
    applySparse(m, a, isz, what, [&](std::uint32_t i, const unsigned char* p) { out[i] = readIndex(p, isz); });
    return out;
}

bool degenerate(std::uint32_t a, std::uint32_t b, std::uint32_t c) { return a == b || b == c || a == c; }

// Triangle lists in the order and winding the glTF spec defines (3.7.2.1). Strips and fans drop
// index-degenerate triangles: strips use them only to stitch runs together.
std::vector<std::uint32_t> toTriangleList(std::vector<std::uint32_t> v, int mode) {
    std::vector<std::uint32_t> t;
    std::size_t n = v.size();
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        v.resize(n / 3 * 3);
        return v;
    }
    for (std::size_t i = 0; i + 2 < n; ++i) {
        std::uint32_t a, b, c;
        if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
            a = v[i], b = v[i + 1 + i % 2], c = v[i + 2 - i % 2];
        } else {
            a = v[i + 1], b = v[i + 2], c = v[0];
        }
        if (!degenerate(a, b, c)) t.insert(t.end(), {a, b, c});
    }
    return t;
}

glm::dmat4 localMatrix(const tinygltf::Node& n, int index) {
    auto bad = [&](const char* field) {
        fail("node " + std::to_string(index) + " '" + n.name + "': " + field + " has the wrong number of values");
    };
    if (!n.matrix.empty()) {
        if (n.matrix.size() != 16) bad("matrix");
        return glm::make_mat4(n.matrix.data());  // both column-major
    }
    if (!n.translation.empty() && n.translation.size() != 3) bad("translation");
    if (!n.rotation.empty() && n.rotation.size() != 4) bad("rotation");
    if (!n.scale.empty() && n.scale.size() != 3) bad("scale");
    glm::dmat4 m(1.0);
    if (!n.translation.empty()) m = glm::translate(m, glm::make_vec3(n.translation.data()));
    if (!n.rotation.empty()) {
        const auto& r = n.rotation;  // glTF stores x,y,z,w; glm's constructor takes w first
        glm::dquat q(r[3], r[0], r[1], r[2]);
        double len = glm::length(q);
        if (len > 0.0) m *= glm::mat4_cast(q / len);
    }
    if (!n.scale.empty()) m = glm::scale(m, glm::make_vec3(n.scale.data()));
    return m;
}

class Flattener {
public:
    Flattener(const tinygltf::Model& m, const std::string& path, Scene& scene) : mModel(m), mPath(path), mScene(scene) {}

    void run() {
        std::vector<int> roots = rootNodes();
        for (int r : roots) walk(r);
    }

private:
    // Default scene; else every scene's roots; with no scenes, every node without a parent.
    std::vector<int> rootNodes() {
        const auto& m = mModel;
        std::vector<int> parents(m.nodes.size(), 0);
        for (std::size_t i = 0; i < m.nodes.size(); ++i)
            for (int c : m.nodes[i].children) {
                if (c < 0 || std::size_t(c) >= m.nodes.size())
                    fail("node " + str(i) + ": child " + std::to_string(c) + " out of range (" +
                         str(m.nodes.size()) + " nodes)");
                // The spec requires strict trees; this also bounds the walk below.
                if (++parents[c] > 1) fail("node " + std::to_string(c) + " has more than one parent");
            }
        std::vector<int> roots;
        std::vector<char> listed(m.nodes.size(), 0);  // scenes may share roots: emit each once
        auto sceneRoots = [&](std::size_t s) {
            for (int n : m.scenes[s].nodes) {
                if (n < 0 || std::size_t(n) >= m.nodes.size())
                    fail("scene " + str(s) + ": node " + std::to_string(n) + " out of range (" +
                         str(m.nodes.size()) + " nodes)");
                if (!listed[n]) roots.push_back(n);
                listed[n] = 1;
            }
        };
        if (m.defaultScene >= 0 && std::size_t(m.defaultScene) < m.scenes.size()) {
            sceneRoots(std::size_t(m.defaultScene));
        } else if (!m.scenes.empty()) {
            for (std::size_t s = 0; s < m.scenes.size(); ++s) sceneRoots(s);
        } else {
            for (std::size_t i = 0; i < m.nodes.size(); ++i)
                if (parents[i] == 0) roots.push_back(int(i));
        }
        return roots;
    }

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
            glm::dmat4 world = it.parent * localMatrix(n, it.node);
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
            const tinygltf::Primitive& prim = mesh.primitives[p];
            std::string where = "mesh '" + meshName + "' primitive " + str(p);
            int mode = prim.mode;
            if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
                mode != TINYGLTF_MODE_TRIANGLE_FAN) {
                mScene.warnings.push_back(mPath + ": " + where + ": mode " + std::to_string(mode) + " (" +
                                          modeName(mode) + ") is not triangles, skipped");
                continue;
            }
            auto pos = prim.attributes.find("POSITION");
            if (pos == prim.attributes.end()) fail(where + ": no POSITION attribute");
            std::vector<glm::vec3> local = readPositions(mModel, pos->second, where);
            std::vector<std::uint32_t> idx;
            if (prim.indices >= 0) {
                idx = readIndices(mModel, prim.indices, where);
                for (std::uint32_t i : idx)
                    if (i >= local.size())
                        fail(where + ": index " + str(i) + " out of range (" + str(local.size()) + " vertices)");
            } else {
                idx.resize(local.size());
                for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = std::uint32_t(i);
            }
            if (mode == TINYGLTF_MODE_TRIANGLES && idx.size() % 3 != 0)
                mScene.warnings.push_back(mPath + ": " + where + ": " + str(idx.size()) +
                                          " indices is not a multiple of 3; the last " + str(idx.size() % 3) +
                                          " dropped");
            Mesh out;
            out.name = meshName + "#" + str(p);
            out.indices = toTriangleList(std::move(idx), mode);
            out.positions.reserve(local.size());
            for (std::size_t v = 0; v < local.size(); ++v) {
                glm::dvec4 w = world * glm::dvec4(glm::dvec3(local[v]), 1.0);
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

// tinygltf's messages are newline-separated and may quote bytes of a corrupt file: fold them to
// one printable line.
std::string oneLine(std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    for (char& c : s)
        if (c == '\n') c = ';';
        else if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
    return s;
}

Result<Scene> loadGltfImpl(const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::exists(path, ec)) return Status(ErrorCode::IoError, path + ": file not found");
    if (!fs::is_regular_file(path, ec)) return Status(ErrorCode::IoError, path + ": not a regular file");
    std::ifstream in(path, std::ios::binary);
    if (!in) return Status(ErrorCode::IoError, path + ": cannot open for reading");
    std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) return Status(ErrorCode::IoError, path + ": read failed");
    if (bytes.size() > std::numeric_limits<unsigned int>::max())
        return Status(ErrorCode::Unsupported, path + ": larger than 4 GiB");

    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(&ignoreImage, nullptr);
    tinygltf::Model model;
    std::string err, warn;
    std::string baseDir = fs::path(path).parent_path().string();
    // Sniff the GLB magic rather than trusting the extension.
    bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
    bool ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), unsigned(bytes.size()), baseDir)
                     : loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                                  unsigned(bytes.size()), baseDir);
    if (!ok) {
        std::string why = oneLine(err.empty() ? warn : err);
        return Status(ErrorCode::ParseError, path + ": " + (why.empty() ? "tinygltf could not parse the file" : why));
    }
    Scene scene;
    scene.source = path;
    if (!warn.empty()) scene.warnings.push_back(path + ": tinygltf: " + oneLine(warn));
    if (!err.empty()) scene.warnings.push_back(path + ": tinygltf: " + oneLine(err));
    Flattener(model, path, scene).run();
    return scene;
}

}  // namespace

Result<Scene> loadGltf(const std::string& path) {
    try {
        return loadGltfImpl(path);
    } catch (const LoadError& e) {
        return Status(ErrorCode::ParseError, path + ": " + e.message);
    } catch (const std::bad_alloc&) {
        return Status(ErrorCode::OutOfMemory, path + ": out of memory while loading");
    } catch (const std::exception& e) {
        return Status(ErrorCode::ParseError, path + ": " + e.what());
    } catch (...) {
        return Status(ErrorCode::ParseError, path + ": unknown error while loading");
    }
}

}  // namespace bvx
