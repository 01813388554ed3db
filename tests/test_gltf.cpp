// glTF loading: the sample assets, synthesized files for transforms and primitive modes, bad input.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "assets.h"
#include "test_files.h"
#include "brickvox/animation.h"
#include "brickvox/io.h"

#include <sys/stat.h>

namespace fs = std::filesystem;

namespace {

using bvxtest::TempDir;

std::string readFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

using bvxtest::base64;

// Builds a small .gltf with one embedded base64 buffer. JSON fragments are written by hand so
// tests can also make them wrong on purpose.
struct GltfBuilder {
    std::string bin;
    std::vector<std::string> views, accessors;

    template <typename T>
    std::size_t append(const std::vector<T>& data) {
        while (bin.size() % 4) bin.push_back('\0');
        std::size_t at = bin.size();
        bin.append(reinterpret_cast<const char*>(data.data()), data.size() * sizeof(T));
        return at;
    }
    int view(std::size_t offset, std::size_t length, std::size_t stride = 0) {
        views.push_back("{\"buffer\":0,\"byteOffset\":" + std::to_string(offset) + ",\"byteLength\":" +
                        std::to_string(length) + (stride ? ",\"byteStride\":" + std::to_string(stride) : "") + "}");
        return int(views.size() - 1);
    }
    int accessor(int view, std::size_t offset, int componentType, std::size_t count, const char* type) {
        accessors.push_back("{\"bufferView\":" + std::to_string(view) + ",\"byteOffset\":" + std::to_string(offset) +
                            ",\"componentType\":" + std::to_string(componentType) + ",\"count\":" +
                            std::to_string(count) + ",\"type\":\"" + type + "\"}");
        return int(accessors.size() - 1);
    }
    int positions(const std::vector<float>& xyz) {
        std::size_t at = append(xyz);
        return accessor(view(at, xyz.size() * 4), 0, 5126, xyz.size() / 3, "VEC3");
    }
    template <typename T>
    int indices(const std::vector<T>& idx) {
        std::size_t at = append(idx);
        int ct = sizeof(T) == 1 ? 5121 : sizeof(T) == 2 ? 5123 : 5125;
        return accessor(view(at, idx.size() * sizeof(T)), 0, ct, idx.size(), "SCALAR");
    }
    static std::string join(const std::vector<std::string>& v) {
        std::string s;
        for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
        return s;
    }
    // `meshes` and `nodes` are JSON array bodies; `scenes` may be empty for a file without scenes.
    std::string json(const std::string& meshes, const std::string& nodes, const std::string& scenes = "") const {
        std::string s = "{\"asset\":{\"version\":\"2.0\"},";
        if (!scenes.empty()) s += "\"scene\":0,\"scenes\":[" + scenes + "],";
        s += "\"nodes\":[" + nodes + "],\"meshes\":[" + meshes + "],";
        s += "\"buffers\":[{\"byteLength\":" + std::to_string(bin.size()) +
             ",\"uri\":\"data:application/octet-stream;base64," + base64(bin) + "\"}],";
        s += "\"bufferViews\":[" + join(views) + "],\"accessors\":[" + join(accessors) + "]}";
        return s;
    }
};

const std::vector<float> kTriangle = {0, 0, 0, 1, 0, 0, 0, 1, 0};

glm::dvec3 normalOf(const bvx::Mesh& m, std::size_t t) {
    glm::dvec3 a(m.positions[m.indices[3 * t]]), b(m.positions[m.indices[3 * t + 1]]),
        c(m.positions[m.indices[3 * t + 2]]);
    return glm::cross(b - a, c - a);
}

struct AssetCase {
    const char* file;
    std::size_t triangles;
};

void PrintTo(const AssetCase& c, std::ostream* os) { *os << c.file; }

class GltfAsset : public testing::TestWithParam<AssetCase> {};

}  // namespace

TEST_P(GltfAsset, LoadsWithExpectedTriangleCount) {
    std::string path = bvxtest::asset(GetParam().file);
    BVX_REQUIRE_ASSET(path);
    auto r = bvx::loadGltf(path);
    ASSERT_TRUE(r) << r.status().message();
    EXPECT_EQ(r->triangleCount(), GetParam().triangles);
    EXPECT_EQ(r->source, path);
    for (const auto& m : r->meshes) {
        EXPECT_NE(m.name.find('#'), std::string::npos) << m.name;
        for (std::uint32_t i : m.indices) ASSERT_LT(i, m.positions.size()) << m.name;
        for (const auto& p : m.positions)
            ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) << m.name;
    }
}

INSTANTIATE_TEST_SUITE_P(Gltf, GltfAsset,
                         testing::Values(AssetCase{"gltf/Box/Box.glb", 12},
                                         AssetCase{"gltf/BoxAnimated/BoxAnimated.glb", 254},
                                         AssetCase{"gltf/CesiumMan/CesiumMan.glb", 4672},
                                         AssetCase{"gltf/RiggedFigure/RiggedFigure.glb", 256},
                                         AssetCase{"gltf/RiggedSimple/RiggedSimple.glb", 188},
                                         AssetCase{"gltf/SimpleSkin/SimpleSkin.gltf", 8},
                                         AssetCase{"gltf/Suzanne/Suzanne.gltf", 3936}),
                         [](const testing::TestParamInfo<AssetCase>& info) {
                             return fs::path(info.param.file).stem().string();
                         });

TEST(Gltf, BoxBoundsAreTheUnitCube) {
    std::string path = bvxtest::asset("gltf/Box/Box.glb");
    BVX_REQUIRE_ASSET(path);
    auto r = bvx::loadGltf(path);
    ASSERT_TRUE(r) << r.status().message();
    ASSERT_EQ(r->meshes.size(), 1u);
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (const auto& p : r->meshes[0].positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    // Box.glb's root node rotates -90 degrees about X, which maps the cube onto itself.
    for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(lo[a], -0.5f, 1e-6f) << a;
        EXPECT_NEAR(hi[a], 0.5f, 1e-6f) << a;
    }
    // Every vertex is a cube corner, so every face is axis-aligned.
    for (const auto& p : r->meshes[0].positions)
        for (int a = 0; a < 3; ++a) EXPECT_NEAR(std::abs(p[a]), 0.5f, 1e-6f);
}

TEST(Gltf, SuzanneLoadsDespiteMissingTextures) {
    std::string path = bvxtest::asset("gltf/Suzanne/Suzanne.gltf");
    BVX_REQUIRE_ASSET(path);
    auto r = bvx::loadGltf(path);
    ASSERT_TRUE(r) << r.status().message();
    EXPECT_EQ(r->triangleCount(), 3936u);
}

TEST(Gltf, AppliesNodeTransforms) {
    TempDir dir;
    GltfBuilder b;
    b.positions(kTriangle);
    // Parent: translate (10,0,0); child: rotate 90 degrees about Z, then scale by 2; a third node
    // places the mesh with a column-major matrix translating by (0,0,-5).
    std::string nodes = R"({"translation":[10,0,0],"children":[1]},
        {"rotation":[0,0,0.70710678118,0.70710678118],"scale":[2,2,2],"mesh":0},
        {"matrix":[1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,-5,1],"mesh":0})";
    std::string path = dir.write("xf.gltf", b.json(R"({"name":"tri","primitives":[{"attributes":{"POSITION":0}}]})",
                                                   nodes, R"({"nodes":[0,2]})"));
    auto r = bvx::loadGltf(path);
    ASSERT_TRUE(r) << r.status().message();
    ASSERT_EQ(r->meshes.size(), 2u);
    const auto& m = r->meshes[0];
    EXPECT_EQ(m.name, "tri#0");
    ASSERT_EQ(m.positions.size(), 3u);
    // (1,0,0) -> scale (2,0,0) -> rotate (0,2,0) -> translate (10,2,0).
    const glm::vec3 want[3] = {{10, 0, 0}, {10, 2, 0}, {8, 0, 0}};
    for (int i = 0; i < 3; ++i)
        for (int a = 0; a < 3; ++a) EXPECT_NEAR(m.positions[i][a], want[i][a], 1e-5f) << i << "," << a;
    EXPECT_EQ(r->meshes[1].positions[1], glm::vec3(1, 0, -5));
    EXPECT_EQ(m.indices, (std::vector<std::uint32_t>{0, 1, 2}));  // non-indexed: 0..n-1
}

TEST(Gltf, WithoutScenesLoadsParentlessNodes) {
    TempDir dir;
    GltfBuilder b;
    b.positions(kTriangle);
    std::string path = dir.write("noscene.gltf",
                                 b.json(R"({"primitives":[{"attributes":{"POSITION":0}}]})",
                                        R"({"children":[1],"translation":[0,1,0]},{"mesh":0},{"mesh":0})"));
    auto r = bvx::loadGltf(path);
    ASSERT_TRUE(r) << r.status().message();
    ASSERT_EQ(r->meshes.size(), 2u);  // node 1 via node 0, and node 2; node 1 is not a root itself
    EXPECT_EQ(r->meshes[0].name, "mesh0#0");
    EXPECT_EQ(r->meshes[0].positions[0], glm::vec3(0, 1, 0));
    EXPECT_EQ(r->meshes[1].positions[0], glm::vec3(0, 0, 0));
}

TEST(Gltf, RejectsBadNodeHierarchies) {
    TempDir dir;
    GltfBuilder b;
    b.positions(kTriangle);
    const char* mesh = R"({"primitives":[{"attributes":{"POSITION":0}}]})";
    const char* cases[][2] = {{R"({"children":[1],"mesh":0},{"children":[0]})", "cycle"},
                              {R"({"children":[2]},{"children":[2]},{"mesh":0})", "more than one parent"},
                              {R"({"children":[7]})", "child 7 out of range"},
                              {R"({"mesh":3})", "mesh 3 out of range"}};
    for (const auto& c : cases) {
        std::string path = dir.write("nodes.gltf", b.json(mesh, c[0], R"({"nodes":[0]})"));
        auto r = bvx::loadGltf(path);
        ASSERT_FALSE(r) << c[0];
        EXPECT_EQ(r.status().code(), bvx::ErrorCode::ParseError);
        EXPECT_NE(r.status().message().find(c[1]), std::string::npos) << r.status().message();
    }
}

TEST(Gltf, ConvertsStripsAndFans) {
    TempDir dir;
    GltfBuilder b;
    // A strip zig-zagging along +x and a fan around the origin, all counter-clockwise from +z.
    b.positions({0, 1, 0, 0, 0, 0, 1, 1, 0, 1, 0, 0, 2, 1, 0, 2, 0, 0});
    b.positions({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, -1, 1, 0});
    int strip16 = b.indices(std::vector<std::uint16_t>{0, 1, 2, 3, 4, 5});
    int fan8 = b.indices(std::vector<std::uint8_t>{0, 1, 2, 3, 4});
    std::string meshes = "{\"name\":\"s\",\"primitives\":[{\"attributes\":{\"POSITION\":0},\"mode\":5,\"indices\":" +
                         std::to_string(strip16) + "},{\"attributes\":{\"POSITION\":0},\"mode\":5}," +
                         "{\"attributes\":{\"POSITION\":1},\"mode\":6,\"indices\":" + std::to_string(fan8) + "}]}";
    std::string path = dir.write("strip.gltf", b.json(meshes, R"({"mesh":0})", R"({"nodes":[0]})"));
    auto r = bvx::loadGltf(path);
    ASSERT_TRUE(r) << r.status().message();
    ASSERT_EQ(r->meshes.size(), 3u);
    EXPECT_EQ(r->meshes[0].name, "s#0");
    EXPECT_EQ(r->meshes[2].name, "s#2");
    EXPECT_EQ(r->meshes[0].triangleCount(), 4u);
    EXPECT_EQ(r->meshes[1].triangleCount(), 4u);
    EXPECT_EQ(r->meshes[2].triangleCount(), 3u);
    EXPECT_EQ(r->meshes[0].indices, r->meshes[1].indices);
    for (const auto& m : r->meshes)
        for (std::size_t t = 0; t < m.triangleCount(); ++t) {
            glm::dvec3 n = normalOf(m, t);
            EXPECT_GT(n.z, 0.0) << m.name << " triangle " << t;  // winding kept: all face +z
            EXPECT_NEAR(std::abs(n.z), glm::length(n), 1e-9);
        }
    // The spec's order for strips: (0,1,2), (1,3,2), ...; for fans: (1,2,0), ...
    EXPECT_EQ(std::vector<std::uint32_t>(r->meshes[0].indices.begin(), r->meshes[0].indices.begin() + 6),
              (std::vector<std::uint32_t>{0, 1, 2, 1, 3, 2}));
}

TEST(Gltf, HandlesStrideOffsetAndIndexTypes) {
    TempDir dir;
    GltfBuilder b;
    // Interleaved vertices: position then a 4-byte pad, 16-byte stride, accessor offset 16 skips
    // a junk vertex. Indices are u32 with an accessor offset of 4.
    std::vector<float> inter = {99, 99, 99, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0};
    std::size_t at = b.append(inter);
    int v = b.view(at, inter.size() * 4, 16);
    int pos = b.accessor(v, 16, 5126, 3, "VEC3");
    std::size_t iat = b.append(std::vector<std::uint32_t>{7, 2, 1, 0});
    int idx = b.accessor(b.view(iat, 16), 4, 5125, 3, "SCALAR");
    std::string meshes = "{\"name\":\"m\",\"primitives\":[{\"attributes\":{\"POSITION\":" + std::to_string(pos) +
                         "},\"indices\":" + std::to_string(idx) + "}]}";
    auto r = bvx::loadGltf(dir.write("stride.gltf", b.json(meshes, R"({"mesh":0})", R"({"nodes":[0]})")));
    ASSERT_TRUE(r) << r.status().message();
    ASSERT_EQ(r->meshes.size(), 1u);
    EXPECT_EQ(r->meshes[0].positions, (std::vector<glm::vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
    EXPECT_EQ(r->meshes[0].indices, (std::vector<std::uint32_t>{2, 1, 0}));
}

TEST(Gltf, SkipsLinesWithWarning) {
    TempDir dir;
    GltfBuilder b;
    b.positions(kTriangle);
    std::string meshes =
        R"({"name":"wire","primitives":[{"attributes":{"POSITION":0},"mode":1},{"attributes":{"POSITION":0}}]})";
    auto r = bvx::loadGltf(dir.write("lines.gltf", b.json(meshes, R"({"mesh":0})", R"({"nodes":[0]})")));
    ASSERT_TRUE(r) << r.status().message();
    ASSERT_EQ(r->meshes.size(), 1u);
    EXPECT_EQ(r->meshes[0].name, "wire#1");
    ASSERT_EQ(r->warnings.size(), 1u);
    const std::string& w = r->warnings[0];
    EXPECT_NE(w.find("'wire'"), std::string::npos) << w;
    EXPECT_NE(w.find("primitive 0"), std::string::npos) << w;
    EXPECT_NE(w.find("mode 1"), std::string::npos) << w;
}

// loadGltfFromMemory (the fuzz target's entry point) loads what loadGltf loads, and never reads
// an external URI: a .bin beside the file, which loadGltf reads, is refused (as is the current
// directory, tinygltf's fallback).
TEST(Gltf, FromMemoryRefusesExternalUris) {
    GltfBuilder g;
    int pos = g.positions(kTriangle);
    const std::string meshes = "{\"primitives\":[{\"attributes\":{\"POSITION\":" + std::to_string(pos) + "}}]}";
    const std::string embedded = g.json(meshes, "{\"mesh\":0}", "{\"nodes\":[0]}");
    auto bytes = [](const std::string& s) {
        return std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
    };
    auto mem = bvx::loadGltfFromMemory(bytes(embedded), "mem.gltf");
    ASSERT_TRUE(mem) << mem.status().message();
    ASSERT_EQ(mem->meshes.size(), 1u);
    EXPECT_EQ(mem->meshes[0].triangleCount(), 1u);
    EXPECT_EQ(mem->source, "mem.gltf");

    TempDir dir;
    dir.write("tri.bin", g.bin);
    std::string external = embedded;
    const std::string dataUri = "data:application/octet-stream;base64," + base64(g.bin);
    external.replace(external.find(dataUri), dataUri.size(), "tri.bin");
    auto file = bvx::loadGltf(dir.write("tri.gltf", external));
    ASSERT_TRUE(file) << file.status().message();
    EXPECT_EQ(file->triangleCount(), 1u);
    auto refused = bvx::loadGltfFromMemory(bytes(external), "mem.gltf");
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.status().code(), bvx::ErrorCode::ParseError);
    EXPECT_EQ(refused.status().message().rfind("mem.gltf: ", 0), 0u) << refused.status().message();
    EXPECT_NE(refused.status().message().find("tri.bin"), std::string::npos) << refused.status().message();

    auto empty = bvx::loadGltfFromMemory({}, "empty.glb");
    ASSERT_FALSE(empty);
    EXPECT_EQ(empty.status().message().rfind("empty.glb: ", 0), 0u) << empty.status().message();
}

// Files a model refers to get the model file's checks before they are read: tinygltf's own
// callbacks opened a FIFO (blocking), and read a 2 GB file whole before comparing its size.
TEST(Gltf, ExternalFilesAreCheckedBeforeReading) {
    GltfBuilder g;
    int pos = g.positions(kTriangle);
    const std::string meshes = "{\"primitives\":[{\"attributes\":{\"POSITION\":" + std::to_string(pos) + "}}]}";
    const std::string embedded = g.json(meshes, "{\"mesh\":0}", "{\"nodes\":[0]}");
    const std::string dataUri = "data:application/octet-stream;base64," + base64(g.bin);
    TempDir dir;
    auto withUri = [&](const std::string& uri, const std::string& extra = "") {
        std::string s = embedded;
        s.replace(s.find(dataUri), dataUri.size(), uri);
        return s.substr(0, s.size() - 1) + extra + "}";
    };
    dir.write("tri one.bin", g.bin);
    const std::string base = fs::path(dir.write("x", "")).parent_path().string();
    ASSERT_EQ(::mkfifo((base + "/fifo").c_str(), 0600), 0);
    fs::create_directory(base + "/adir");
    // Percent-encoded as tinygltf decodes it; an image naming a FIFO is not opened (not decoded).
    auto ok = bvx::loadGltf(dir.write("ok.gltf", withUri("tri%20one.bin", ",\"images\":[{\"uri\":\"fifo\"}]")));
    ASSERT_TRUE(ok) << ok.status().message();
    EXPECT_EQ(ok->triangleCount(), 1u);
    auto animated = bvx::loadAnimatedGltf(dir.write("ok2.gltf", withUri("tri%20one.bin")));
    ASSERT_TRUE(animated) << animated.status().message();

    struct Case {
        std::string uri, message;
    };
    for (const Case& c : {Case{"fifo", "buffer 0 (uri 'fifo'): is a FIFO, not a regular file"},
                          Case{"adir", "buffer 0 (uri 'adir'): is a directory, not a regular file"},
                          Case{"x", "buffer 0 (uri 'x'): the file is 0 bytes, but the buffer's byteLength is 36"}}) {
        const std::string model = dir.write("bad.gltf", withUri(c.uri));
        for (const bvx::Status& st : {bvx::loadGltf(model).status(), bvx::loadAnimatedGltf(model).status()}) {
            EXPECT_EQ(st.code(), bvx::ErrorCode::IoError) << st.message();
            EXPECT_EQ(st.message(), model + ": " + c.message);
        }
    }
    // A GLB's external buffer, and the index of a second buffer.
    std::string json = withUri("fifo");
    json.replace(json.find("\"buffers\":["), 11, "\"buffers\":[{\"byteLength\":4,\"uri\":\"data:application/octet-stream;base64,AAAAAA==\"},");
    json.replace(json.find("{\"buffer\":0,"), 12, "{\"buffer\":1,");
    while (json.size() % 4) json += ' ';
    auto le32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
    const std::string glb = "glTF" + le32(2) + le32(std::uint32_t(20 + json.size())) + le32(std::uint32_t(json.size())) + "JSON" + json;
    auto r = bvx::loadGltf(dir.write("bad.glb", glb));
    ASSERT_FALSE(r);
    EXPECT_NE(r.status().message().find("bad.glb: buffer 1 (uri 'fifo'): is a FIFO"), std::string::npos) << r.status().message();
}

// Found by fuzz/fuzz_gltf.cpp: an accessor without a bufferView (implicit zeros) and a count of
// 4e9 made a 200-byte file allocate 48 GB. Such counts are bounded (2^24); smaller ones still load.
TEST(Gltf, ImplicitZeroAccessorsAreBounded) {
    auto file = [](std::size_t count) {
        return std::string("{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],") +
               "\"nodes\":[{\"mesh\":0}],\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}]," +
               "\"accessors\":[{\"componentType\":5126,\"count\":" + std::to_string(count) + ",\"type\":\"VEC3\"}]}";
    };
    auto load = [](const std::string& s) {
        return bvx::loadGltfFromMemory({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}, "zeros.gltf");
    };
    auto huge = load(file(4000000000u));
    ASSERT_FALSE(huge);
    EXPECT_EQ(huge.status().code(), bvx::ErrorCode::ParseError);
    EXPECT_NE(huge.status().message().find("POSITION accessor 0: 4000000000 elements without a bufferView"),
              std::string::npos) << huge.status().message();
    auto small = load(file(6));
    ASSERT_TRUE(small) << small.status().message();
    EXPECT_EQ(small->triangleCount(), 2u);  // degenerate (all zeros) but loaded
}

TEST(Gltf, MissingFileIsIoError) {
    std::string path = (fs::temp_directory_path() / "brickvox_no_such_dir" / "missing.glb").string();
    auto r = bvx::loadGltf(path);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.status().code(), bvx::ErrorCode::IoError);
    EXPECT_EQ(r.status().message().rfind(path, 0), 0u) << r.status().message();
}

TEST(Gltf, TruncatedGlbIsParseError) {
    std::string box = bvxtest::asset("gltf/Box/Box.glb");
    BVX_REQUIRE_ASSET(box);
    TempDir dir;
    std::string bytes = readFile(box);
    std::string path = dir.write("half.glb", bytes.substr(0, bytes.size() / 2));
    auto r = bvx::loadGltf(path);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.status().code(), bvx::ErrorCode::ParseError);
    EXPECT_EQ(r.status().message().rfind(path, 0), 0u) << r.status().message();
}

TEST(Gltf, CorruptGlbIsParseError) {
    std::string box = bvxtest::asset("gltf/Box/Box.glb");
    BVX_REQUIRE_ASSET(box);
    TempDir dir;
    std::mt19937 rng(1234);
    std::string garbage(4096, '\0');
    for (char& c : garbage) c = char(rng());
    // Pure garbage, garbage behind a valid GLB magic, and Box.glb with its JSON chunk scrambled.
    std::string magic = "glTF" + garbage;
    std::string scrambled = readFile(box);
    for (std::size_t i = 20; i < 120 && i < scrambled.size(); ++i) scrambled[i] = char(rng());
    for (const std::string* bytes : {&garbage, &magic, &scrambled}) {
        std::string path = dir.write("corrupt.glb", *bytes);
        auto r = bvx::loadGltf(path);
        ASSERT_FALSE(r);
        EXPECT_EQ(r.status().code(), bvx::ErrorCode::ParseError);
        EXPECT_EQ(r.status().message().rfind(path, 0), 0u) << r.status().message();
    }
}

TEST(Gltf, IndexOutOfRangeIsNamed) {
    TempDir dir;
    GltfBuilder b;
    b.positions(kTriangle);
    b.indices(std::vector<std::uint16_t>{0, 1, 7});
    std::string path = dir.write(
        "badindex.gltf",
        b.json(R"({"name":"tri","primitives":[{"attributes":{"POSITION":0},"indices":1}]})", R"({"mesh":0})"));
    auto r = bvx::loadGltf(path);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.status().code(), bvx::ErrorCode::ParseError);
    EXPECT_EQ(r.status().message(), path + ": mesh 'tri' primitive 0: index 7 out of range (3 vertices)");
}

TEST(Gltf, AccessorOutOfBufferBounds) {
    TempDir dir;
    GltfBuilder b;
    std::size_t at = b.append(kTriangle);
    int v = b.view(at, kTriangle.size() * 4);
    b.accessor(v, 0, 5126, 4, "VEC3");   // one vertex more than the view holds
    b.accessor(v, 4, 5126, 3, "VEC3");   // right count, shifted past the end
    b.accessor(5, 0, 5126, 3, "VEC3");   // bufferView out of range
    b.view(0, 4096);                     // view past the end of the buffer
    b.accessor(1, 0, 5126, 3, "VEC3");
    for (int acc = 0; acc < 4; ++acc) {
        std::string meshes = "{\"name\":\"m\",\"primitives\":[{\"attributes\":{\"POSITION\":" + std::to_string(acc) + "}}]}";
        std::string path = dir.write("oob" + std::to_string(acc) + ".gltf", b.json(meshes, R"({"mesh":0})"));
        auto r = bvx::loadGltf(path);
        ASSERT_FALSE(r) << acc;
        EXPECT_EQ(r.status().code(), bvx::ErrorCode::ParseError) << acc;
        EXPECT_EQ(r.status().message().rfind(path + ": ", 0), 0u) << r.status().message();
    }
}

TEST(Gltf, RejectsMissingOrNonFloatPosition) {
    TempDir dir;
    GltfBuilder b;
    b.positions(kTriangle);
    b.indices(std::vector<std::uint16_t>{0, 1, 2});
    const char* bad[] = {R"({"name":"np","primitives":[{"attributes":{"NORMAL":0}}]})",
                         R"({"name":"np","primitives":[{"attributes":{"POSITION":1}}]})",
                         R"({"name":"np","primitives":[{"attributes":{"POSITION":9}}]})"};
    for (const char* meshes : bad) {
        std::string path = dir.write("pos.gltf", b.json(meshes, R"({"mesh":0})"));
        auto r = bvx::loadGltf(path);
        ASSERT_FALSE(r) << meshes;
        EXPECT_EQ(r.status().code(), bvx::ErrorCode::ParseError);
        EXPECT_NE(r.status().message().find("mesh 'np' primitive 0"), std::string::npos) << r.status().message();
    }
}

TEST(Gltf, LoadSceneDispatchesByExtension) {
    std::string box = bvxtest::asset("gltf/Box/Box.glb");
    BVX_REQUIRE_ASSET(box);
    TempDir dir;
    std::string upper = dir.write("BOX.GLB", readFile(box));
    auto r = bvx::loadScene(upper);
    ASSERT_TRUE(r) << r.status().message();
    EXPECT_EQ(r->triangleCount(), 12u);
    EXPECT_EQ(r->source, upper);
    std::string txt = dir.write("box.txt", "hello");
    auto u = bvx::loadScene(txt);
    ASSERT_FALSE(u);
    EXPECT_EQ(u.status().code(), bvx::ErrorCode::Unsupported);
    EXPECT_EQ(u.status().message().rfind(txt, 0), 0u);
}
