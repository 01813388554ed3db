// glTF parsing and validated accessor reads shared by the static and the animated loader.
#include "io/gltf_access.h"

#include "io/file_open.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string_view>
#include <utility>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

namespace bvx::gltf {
namespace {

// Images are irrelevant to voxelization; accepting them unread also makes missing textures harmless.
bool ignoreImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
    return true;
}

std::size_t indexSize(int componentType) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return 4;
        default: return 0;
    }
}

std::size_t componentSize(int componentType) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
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

// An accessor without a bufferView is zeros (then sparse substitutes): nothing in the file backs
// its count, so a 200-byte file could ask for 4e9 elements. Real files use it for sparse morph
// data; 2^24 elements is far beyond those and keeps the zeros within 1 GiB (a MAT4 is 64 bytes).
constexpr std::size_t kMaxImplicitElements = std::size_t(1) << 24;

void checkImplicitCount(const tinygltf::Accessor& a, const std::string& what) {
    if (a.bufferView < 0 && a.count > kMaxImplicitElements)
        fail(what + ": " + str(a.count) + " elements without a bufferView (implicit zeros) exceed the limit of " +
             str(kMaxImplicitElements));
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

// Every element of accessor `a` (base data, zeros without a bufferView, then sparse) handed to
// `put(i, bytes)`; `elemSize` is the packed element size.
template <typename Put>
void forEachElement(const tinygltf::Model& m, const tinygltf::Accessor& a, std::size_t elemSize,
                    const std::string& what, Put put) {
    if (a.bufferView >= 0) {
        Bytes b = viewBytes(m, a.bufferView, a.byteOffset, a.count, elemSize, 0, what);
        for (std::size_t i = 0; i < a.count; ++i) put(i, b.data + i * b.stride);
    }
    applySparse(m, a, elemSize, what, put);
}

float normalizedComponent(const unsigned char* p, int componentType) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return float(*p) / 255.0f;
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            std::int8_t v;
            std::memcpy(&v, p, 1);
            return std::max(float(v) / 127.0f, -1.0f);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            std::uint16_t v;
            std::memcpy(&v, p, 2);
            return float(v) / 65535.0f;
        }
        default: {  // SHORT
            std::int16_t v;
            std::memcpy(&v, p, 2);
            return std::max(float(v) / 32767.0f, -1.0f);
        }
    }
}

}  // namespace

void fail(std::string message) { throw LoadError{std::move(message)}; }

std::string str(std::size_t v) { return std::to_string(v); }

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

int componentCount(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return 1;
        case TINYGLTF_TYPE_VEC2: return 2;
        case TINYGLTF_TYPE_VEC3: return 3;
        case TINYGLTF_TYPE_VEC4: return 4;
        case TINYGLTF_TYPE_MAT2: return 4;
        case TINYGLTF_TYPE_MAT3: return 9;
        case TINYGLTF_TYPE_MAT4: return 16;
        default: return 0;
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

const tinygltf::Accessor& accessorAt(const tinygltf::Model& m, int index, const std::string& what) {
    if (index < 0 || std::size_t(index) >= m.accessors.size())
        fail(what + ": accessor " + std::to_string(index) + " out of range (" + str(m.accessors.size()) +
             " accessors)");
    return m.accessors[index];
}

std::vector<glm::vec3> readPositions(const tinygltf::Model& m, int index, const std::string& where) {
    std::string what = where + ": POSITION accessor " + std::to_string(index);
    const tinygltf::Accessor& a = accessorAt(m, index, where + ": POSITION");
    if (a.type != TINYGLTF_TYPE_VEC3 || a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
        fail(what + ": POSITION must be float VEC3 (is " + typeName(a.type) + ", componentType " +
             std::to_string(a.componentType) + ")");
    if (a.count > std::numeric_limits<std::uint32_t>::max()) fail(what + ": too many vertices");
    if (a.bufferView >= 0) viewBytes(m, a.bufferView, a.byteOffset, a.count, 12, 0, what);  // before allocating
    checkImplicitCount(a, what);
    std::vector<glm::vec3> out(a.count, glm::vec3(0.0f));  // no bufferView: zeros (then sparse)
    forEachElement(m, a, 12, what, [&](std::size_t i, const unsigned char* p) { std::memcpy(&out[i], p, 12); });
    return out;
}

std::vector<std::uint32_t> readIndices(const tinygltf::Model& m, int index, const std::string& where) {
    std::string what = where + ": indices accessor " + std::to_string(index);
    const tinygltf::Accessor& a = accessorAt(m, index, where + ": indices");
    std::size_t isz = indexSize(a.componentType);
    if (a.type != TINYGLTF_TYPE_SCALAR || isz == 0)
        fail(what + ": indices must be unsigned byte/short/int SCALAR (is " + typeName(a.type) +
             ", componentType " + std::to_string(a.componentType) + ")");
    if (a.bufferView >= 0) viewBytes(m, a.bufferView, a.byteOffset, a.count, isz, 0, what);
    checkImplicitCount(a, what);
    std::vector<std::uint32_t> out(a.count, 0u);
    forEachElement(m, a, isz, what, [&](std::size_t i, const unsigned char* p) { out[i] = readIndex(p, isz); });
    return out;
}

std::vector<float> readFloats(const tinygltf::Model& m, int index, int type, bool normalized, const std::string& what) {
    const tinygltf::Accessor& a = accessorAt(m, index, what);
    std::string w = what + " (accessor " + std::to_string(index) + ")";
    const int n = componentCount(type);
    const bool isFloat = a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT;
    const bool isNorm = normalized && a.normalized && a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT &&
                        componentSize(a.componentType) != 0 && !isFloat;
    if (a.type != type || !(isFloat || isNorm))
        fail(w + ": must be " + typeName(type) + (normalized ? " float or normalized (u)byte/(u)short" : " float") +
             " (is " + typeName(a.type) + ", componentType " + std::to_string(a.componentType) +
             (a.normalized ? ", normalized" : "") + ")");
    const std::size_t cs = componentSize(a.componentType), elem = cs * std::size_t(n);
    if (a.bufferView >= 0) viewBytes(m, a.bufferView, a.byteOffset, a.count, elem, 0, w);  // before allocating
    checkImplicitCount(a, w);
    std::vector<float> out(a.count * std::size_t(n), 0.0f);
    forEachElement(m, a, elem, w, [&](std::size_t i, const unsigned char* p) {
        for (int c = 0; c < n; ++c) {
            float& dst = out[i * std::size_t(n) + std::size_t(c)];
            if (isFloat) std::memcpy(&dst, p + 4 * c, 4);
            else dst = normalizedComponent(p + cs * std::size_t(c), a.componentType);
        }
    });
    return out;
}

std::vector<glm::uvec4> readJoints(const tinygltf::Model& m, int index, const std::string& what) {
    const tinygltf::Accessor& a = accessorAt(m, index, what);
    std::string w = what + " (accessor " + std::to_string(index) + ")";
    const std::size_t cs = indexSize(a.componentType);
    if (a.type != TINYGLTF_TYPE_VEC4 || cs == 0 || cs == 4)
        fail(w + ": must be unsigned byte/short VEC4 (is " + typeName(a.type) + ", componentType " +
             std::to_string(a.componentType) + ")");
    if (a.bufferView >= 0) viewBytes(m, a.bufferView, a.byteOffset, a.count, 4 * cs, 0, w);
    checkImplicitCount(a, w);
    std::vector<glm::uvec4> out(a.count, glm::uvec4(0u));
    forEachElement(m, a, 4 * cs, w, [&](std::size_t i, const unsigned char* p) {
        for (int c = 0; c < 4; ++c) out[i][c] = readIndex(p + cs * std::size_t(c), cs);
    });
    return out;
}

namespace {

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

}  // namespace

bool readPrimitive(const tinygltf::Model& m, const tinygltf::Primitive& prim, const std::string& path,
                   const std::string& where, PrimitiveGeometry& out, std::vector<std::string>& warnings) {
    int mode = prim.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
        warnings.push_back(path + ": " + where + ": mode " + std::to_string(mode) + " (" + modeName(mode) +
                           ") is not triangles, skipped");
        return false;
    }
    auto pos = prim.attributes.find("POSITION");
    if (pos == prim.attributes.end()) fail(where + ": no POSITION attribute");
    out.positions = readPositions(m, pos->second, where);
    std::vector<std::uint32_t> idx;
    if (prim.indices >= 0) {
        idx = readIndices(m, prim.indices, where);
        for (std::uint32_t i : idx)
            if (i >= out.positions.size())
                fail(where + ": index " + str(i) + " out of range (" + str(out.positions.size()) + " vertices)");
    } else {
        idx.resize(out.positions.size());
        for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = std::uint32_t(i);
    }
    if (mode == TINYGLTF_MODE_TRIANGLES && idx.size() % 3 != 0)
        warnings.push_back(path + ": " + where + ": " + str(idx.size()) + " indices is not a multiple of 3; the last " +
                           str(idx.size() % 3) + " dropped");
    out.indices = toTriangleList(std::move(idx), mode);
    return true;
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

std::vector<int> nodeParents(const tinygltf::Model& m) {
    std::vector<int> parent(m.nodes.size(), -1);
    for (std::size_t i = 0; i < m.nodes.size(); ++i)
        for (int c : m.nodes[i].children) {
            if (c < 0 || std::size_t(c) >= m.nodes.size())
                fail("node " + str(i) + ": child " + std::to_string(c) + " out of range (" + str(m.nodes.size()) +
                     " nodes)");
            // The spec requires strict trees; this also bounds walks over the hierarchy.
            if (parent[c] != -1) fail("node " + std::to_string(c) + " has more than one parent");
            parent[c] = int(i);
        }
    return parent;
}

std::vector<int> sceneRoots(const tinygltf::Model& m, const std::vector<int>& parents) {
    std::vector<int> roots;
    std::vector<char> listed(m.nodes.size(), 0);  // scenes may share roots: emit each once
    auto addScene = [&](std::size_t s) {
        for (int n : m.scenes[s].nodes) {
            if (n < 0 || std::size_t(n) >= m.nodes.size())
                fail("scene " + str(s) + ": node " + std::to_string(n) + " out of range (" + str(m.nodes.size()) +
                     " nodes)");
            if (!listed[n]) roots.push_back(n);
            listed[n] = 1;
        }
    };
    if (m.defaultScene >= 0 && std::size_t(m.defaultScene) < m.scenes.size()) {
        addScene(std::size_t(m.defaultScene));
    } else if (!m.scenes.empty()) {
        for (std::size_t s = 0; s < m.scenes.size(); ++s) addScene(s);
    } else {
        for (std::size_t i = 0; i < m.nodes.size(); ++i)
            if (parents[i] == -1) roots.push_back(int(i));
    }
    return roots;
}

// tinygltf's messages are newline-separated and may quote bytes of a corrupt file: fold them to
// one printable line.
std::string oneLine(std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    for (char& c : s)
        if (c == '\n') c = ';';
        else if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
    return s;
}

namespace {

// File callbacks for bytes from memory: every external URI is "not found", nothing is opened.
bool noFileExists(const std::string&, void*) { return false; }
std::string noExpand(const std::string& p, void*) { return p; }
bool noRead(std::vector<unsigned char>*, std::string* err, const std::string& p, void*) {
    if (err) *err = "external file '" + p + "' is not read when loading from memory";
    return false;
}
bool noWrite(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) *err = "writing is not supported";
    return false;
}

// External files a glTF names, checked before tinygltf touches them: its own callbacks fopen a
// FIFO (which blocks) and read a file whole before comparing its size with byteLength. The
// references come from our own scan of the JSON, since tinygltf's callbacks get only a path.
struct ExternalRef {
    bool image = false;
    std::size_t index = 0;
    std::string uri, decoded;       // as written; percent-decoded as tinygltf decodes it
    std::uint64_t byteLength = 0;  // buffers
    bool used = false;
};

struct ExternalFiles {
    std::vector<ExternalRef> refs;
    std::uint64_t maxByteLength = 0;
    std::string error;  // the first refusal, for the Status (tinygltf's message would bury it)
};

// tinygltf's dlib::urldecode, which it applies to every external URI.
std::string urlDecode(const std::string& s) {
    auto hex = [](unsigned char c) -> unsigned {
        if (c >= '0' && c <= '9') return c - '0';
        if (c >= 'a' && c <= 'f') return c - 'a' + 10;
        if (c >= 'A' && c <= 'F') return c - 'A' + 10;
        return 0;
    };
    std::string r;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '+') r += ' ';
        else if (s[i] == '%' && s.size() > i + 2) {
            r += char((hex(s[i + 1]) << 4) | hex(s[i + 2]));
            i += 2;
        } else r += s[i];
    }
    return r;
}

// A minimal, non-recursive scan of glTF JSON for buffers[i].uri/byteLength and images[i].uri
// (without bufferView). Nothing else is interpreted; malformed JSON gives false (tinygltf then
// refuses it with its own message).
class RefScanner {
public:
    explicit RefScanner(std::string_view text) : mText(text) {}

    bool run(ExternalFiles& out) {
        if (mText.substr(0, 3) == "\xEF\xBB\xBF") mPos = 3;  // a UTF-8 byte order mark, as tinygltf allows
        ws();
        if (!eat('{')) return false;
        ws();
        if (eat('}')) return true;
        for (;;) {
            std::string key;
            if (!string(key) || !colonWs()) return false;
            if ((key == "buffers" || key == "images") && peek() == '[') {
                if (!refArray(key == "images", out)) return false;
            } else if (!skipValue()) {
                return false;
            }
            ws();
            if (eat('}')) return true;
            if (!eat(',')) return false;
            ws();
        }
    }

private:
    char peek() const { return mPos < mText.size() ? mText[mPos] : '\0'; }
    bool eat(char c) {
        if (peek() != c) return false;
        ++mPos;
        return true;
    }
    void ws() {
        while (mPos < mText.size() && (mText[mPos] == ' ' || mText[mPos] == '\t' || mText[mPos] == '\n' || mText[mPos] == '\r'))
            ++mPos;
    }
    bool colonWs() {
        ws();
        if (!eat(':')) return false;
        ws();
        return true;
    }

    // A JSON string, unescaped (\u escapes to UTF-8, surrogate pairs joined).
    bool string(std::string& s) {
        if (!eat('"')) return false;
        while (mPos < mText.size()) {
            char c = mText[mPos++];
            if (c == '"') return true;
            if (c != '\\') {
                s += c;
                continue;
            }
            if (mPos >= mText.size()) return false;
            char e = mText[mPos++];
            switch (e) {
                case 'b': s += '\b'; break;
                case 'f': s += '\f'; break;
                case 'n': s += '\n'; break;
                case 'r': s += '\r'; break;
                case 't': s += '\t'; break;
                case 'u': {
                    unsigned cp = 0;
                    if (!hex4(cp)) return false;
                    if (cp >= 0xD800 && cp < 0xDC00 && mText.substr(mPos, 2) == "\\u") {
                        mPos += 2;
                        unsigned lo = 0;
                        if (!hex4(lo)) return false;
                        cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
                    }
                    utf8(cp, s);
                    break;
                }
                default: s += e;  // " \ /
            }
        }
        return false;
    }
    bool hex4(unsigned& v) {
        if (mPos + 4 > mText.size()) return false;
        for (int k = 0; k < 4; ++k) {
            char c = mText[mPos++];
            unsigned d = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : c >= 'A' && c <= 'F' ? c - 'A' + 10 : 16;
            if (d == 16) return false;
            v = v * 16 + d;
        }
        return true;
    }
    static void utf8(unsigned cp, std::string& s) {
        if (cp < 0x80) s += char(cp);
        else if (cp < 0x800) s += {char(0xC0 | (cp >> 6)), char(0x80 | (cp & 0x3F))};
        else if (cp < 0x10000) s += {char(0xE0 | (cp >> 12)), char(0x80 | ((cp >> 6) & 0x3F)), char(0x80 | (cp & 0x3F))};
        else s += {char(0xF0 | (cp >> 18)), char(0x80 | ((cp >> 12) & 0x3F)), char(0x80 | ((cp >> 6) & 0x3F)), char(0x80 | (cp & 0x3F))};
    }

    // Any value, by bracket depth (strings skipped whole), without recursion.
    bool skipValue() {
        std::size_t depth = 0;
        do {
            ws();
            char c = peek();
            if (c == '"') {
                std::string unused;
                if (!string(unused)) return false;
            } else if (c == '{' || c == '[') {
                ++depth;
                ++mPos;
            } else if (c == '}' || c == ']') {
                if (depth == 0) return false;
                --depth;
                ++mPos;
            } else if (c == ',' || c == ':') {
                if (depth == 0) return false;
                ++mPos;
            } else if (c == '\0') {
                return false;
            } else {
                std::size_t start = mPos;
                while (mPos < mText.size() && std::strchr(" \t\r\n,:]}[{\"", mText[mPos]) == nullptr) ++mPos;
                if (mPos == start) return false;
            }
        } while (depth > 0);
        return true;
    }

    bool refArray(bool images, ExternalFiles& out) {
        eat('[');
        ws();
        if (eat(']')) return true;
        for (std::size_t index = 0;; ++index) {
            if (peek() == '{') {
                if (!refObject(images, index, out)) return false;
            } else if (!skipValue()) {
                return false;
            }
            ws();
            if (eat(']')) return true;
            if (!eat(',')) return false;
            ws();
        }
    }

    bool refObject(bool images, std::size_t index, ExternalFiles& out) {
        eat('{');
        ws();
        ExternalRef ref;
        ref.image = images;
        ref.index = index;
        bool hasUri = false, hasView = false;
        if (!eat('}')) {
            for (;;) {
                std::string key;
                if (!string(key) || !colonWs()) return false;
                if (key == "uri" && peek() == '"') {
                    ref.uri.clear();
                    if (!string(ref.uri)) return false;
                    hasUri = true;
                } else if (key == "byteLength" && std::isdigit(static_cast<unsigned char>(peek()))) {
                    std::size_t start = mPos;
                    if (!skipValue()) return false;
                    double v = std::strtod(std::string(mText.substr(start, mPos - start)).c_str(), nullptr);
                    ref.byteLength = v >= 0 && v < 1.8e19 ? std::uint64_t(v) : std::numeric_limits<std::uint64_t>::max();
                } else {
                    if (key == "bufferView") hasView = true;
                    if (!skipValue()) return false;
                }
                ws();
                if (eat('}')) break;
                if (!eat(',')) return false;
                ws();
            }
        }
        if (!images) out.maxByteLength = std::max(out.maxByteLength, ref.byteLength);
        if (hasUri && !(images && hasView) && ref.uri.rfind("data:", 0) != 0) {
            ref.decoded = urlDecode(ref.uri);
            out.refs.push_back(std::move(ref));
        }
        return true;
    }

    std::string_view mText;
    std::size_t mPos = 0;
};

// The JSON of a .gltf, or the JSON chunk of a .glb (empty if the header is malformed).
std::string_view jsonText(std::span<const unsigned char> bytes, bool binary) {
    const char* p = reinterpret_cast<const char*>(bytes.data());
    if (!binary) return {p, bytes.size()};
    if (bytes.size() < 20 || std::memcmp(p + 16, "JSON", 4) != 0) return {};
    std::uint32_t len;
    std::memcpy(&len, p + 12, 4);
    if (len > bytes.size() - 20) return {};
    return {p + 20, len};
}

std::string refName(const ExternalRef& r) {
    return std::string(r.image ? "image " : "buffer ") + str(r.index) + " (uri '" + oneLine(r.uri) + "')";
}

// tinygltf finds a file by FileExists: any existing name counts, so that a FIFO or a directory
// reaches readExternal to be refused by name (tinygltf's own check opens it, and a FIFO blocks).
bool statExists(const std::string& p, void*) {
    struct stat st;
    return ::stat(p.c_str(), &st) == 0;
}

const char* statKind(mode_t m) {
    if (S_ISDIR(m)) return "a directory";
    if (S_ISFIFO(m)) return "a FIFO";
    if (S_ISCHR(m)) return "a character device";
    if (S_ISBLK(m)) return "a block device";
    if (S_ISSOCK(m)) return "a socket";
    return "not a regular file";
}

// Reads the buffer tinygltf asks for, after the checks the model file gets: a regular file (opened
// without blocking, then fstat'ed), of exactly the declared byteLength, compared before anything
// is allocated. Images are not read at all: nothing here decodes them.
bool readExternal(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
    auto& files = *static_cast<ExternalFiles*>(user);
    ExternalRef* ref = nullptr;
    for (ExternalRef& r : files.refs) {
        const std::size_t n = r.decoded.size();
        if (!r.used && path.size() >= n && path.compare(path.size() - n, n, r.decoded) == 0 &&
            (path.size() == n || path[path.size() - n - 1] == '/')) {
            ref = &r;
            break;
        }
    }
    if (ref) ref->used = true;
    if (ref && ref->image) {
        out->assign(1, 0);  // a placeholder: tinygltf calls an empty image an error
        return true;
    }
    // A name our scan did not list (tinygltf resolved it differently): checked all the same, its
    // size bounded by the largest byteLength declared.
    const std::string what = ref ? refName(*ref) : "external file '" + oneLine(path) + "'";
    const std::uint64_t want = ref ? ref->byteLength : files.maxByteLength;
    auto refuse = [&](const std::string& why) {
        if (files.error.empty()) files.error = what + ": " + why;
        if (err) *err = why;
        return false;
    };
    int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) return refuse(std::string("cannot open: ") + std::strerror(errno));
    struct FdCloser {
        int fd;
        ~FdCloser() { ::close(fd); }
    } closer{fd};
    struct stat st;
    if (::fstat(fd, &st) != 0) return refuse(std::string("cannot stat: ") + std::strerror(errno));
    if (!S_ISREG(st.st_mode)) return refuse(std::string("is ") + statKind(st.st_mode) + ", not a regular file");
    const std::uint64_t size = std::uint64_t(st.st_size);
    if (ref ? size != want : size > want)
        return refuse("the file is " + std::to_string(size) + " bytes, but the buffer's byteLength is " +
                      std::to_string(want));
    if (size == 0) return refuse("the file is empty");
    out->resize(std::size_t(size));
    std::size_t got = 0;
    while (got < size) {
        ssize_t n = ::read(fd, out->data() + got, std::size_t(size) - got);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return refuse(n < 0 ? std::string("read failed: ") + std::strerror(errno) : "the file shrank while being read");
        got += std::size_t(n);
    }
    return true;
}

}  // namespace

Status parseBytes(std::span<const unsigned char> bytes, const std::string& name,
                  const std::optional<std::string>& baseDir, tinygltf::Model& model,
                  std::vector<std::string>& warnings) {
    if (bytes.size() > std::numeric_limits<unsigned int>::max())
        return Status(ErrorCode::Unsupported, name + ": larger than 4 GiB");
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(&ignoreImage, nullptr);
    // Sniff the GLB magic rather than trusting the extension.
    bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
    ExternalFiles files;
    if (!baseDir) {
        loader.SetFsCallbacks({&noFileExists, &noExpand, &noRead, &noWrite, nullptr});
    } else {
        RefScanner(jsonText(bytes, binary)).run(files);  // on malformed JSON tinygltf reports it
        loader.SetFsCallbacks({&statExists, &noExpand, &readExternal, &noWrite, &files});
    }
    std::string err, warn;
    const std::string dir = baseDir.value_or("");
    bool ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), unsigned(bytes.size()), dir)
                     : loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                                  unsigned(bytes.size()), dir);
    if (!files.error.empty()) return Status(ErrorCode::IoError, name + ": " + files.error);
    if (!ok) {
        std::string why = oneLine(err.empty() ? warn : err);
        return Status(ErrorCode::ParseError, name + ": " + (why.empty() ? "tinygltf could not parse the file" : why));
    }
    if (!warn.empty()) warnings.push_back(name + ": tinygltf: " + oneLine(warn));
    if (!err.empty()) warnings.push_back(name + ": tinygltf: " + oneLine(err));
    return Status::ok();
}

Status parseFile(const std::string& path, tinygltf::Model& model, std::vector<std::string>& warnings) {
    namespace fs = std::filesystem;
    std::ifstream in;
    if (Status s = detail::openRegularFile(path, in); !s) return s;
    // The size limit before the read, not after: a 5 GB file would be read whole to be refused.
    std::error_code ec;
    if (const std::uintmax_t size = fs::file_size(path, ec); !ec && size > std::numeric_limits<unsigned int>::max())
        return Status(ErrorCode::Unsupported, path + ": larger than 4 GiB (" + std::to_string(size) + " bytes)");
    std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) return Status(ErrorCode::IoError, path + ": read failed");
    return parseBytes(bytes, path, fs::path(path).parent_path().string(), model, warnings);
}

}  // namespace bvx::gltf
