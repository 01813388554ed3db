// OBJ loading: OpenSubdiv's shapes, face-reference forms, negative indices, errors with lines.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "assets.h"
#include "test_files.h"
#include "brickvox/io.h"

namespace fs = std::filesystem;

namespace {

using bvxtest::TempDir;

struct ObjCase {
    const char* file;
    std::size_t vertices;
    std::size_t triangles;  // sum over faces of (corners - 2)
};

void PrintTo(const ObjCase& c, std::ostream* os) { *os << c.file; }

class ObjAsset : public testing::TestWithParam<ObjCase> {};

// Loads `text` as an OBJ and expects a ParseError naming the file and `line`.
void expectErrorAtLine(const std::string& text, int line, const std::string& what) {
    TempDir dir;
    std::string path = dir.write("bad.obj", text);
    auto r = bvx::loadObj(path);
    ASSERT_FALSE(r) << text;
    EXPECT_EQ(r.status().code(), bvx::ErrorCode::ParseError);
    std::string msg = r.status().message();  // status() returns by value
    EXPECT_EQ(msg.rfind(path + ":" + std::to_string(line) + ": ", 0), 0u) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
}

}  // namespace

TEST_P(ObjAsset, LoadsWithPlausibleCounts) {
    std::string path = bvxtest::asset(GetParam().file);
    BVX_REQUIRE_ASSET(path);
    auto r = bvx::loadObj(path);
    ASSERT_TRUE(r) << r.status().message();
    ASSERT_EQ(r->meshes.size(), 1u);
    const bvx::Mesh& m = r->meshes[0];
    EXPECT_EQ(m.positions.size(), GetParam().vertices);
    EXPECT_EQ(m.triangleCount(), GetParam().triangles);
    EXPECT_EQ(r->source, path);
    EXPECT_TRUE(r->warnings.empty()) << r->warnings[0];  // `t`, vt, vn, s are silently ignored
    for (std::uint32_t i : m.indices) ASSERT_LT(i, m.positions.size());
    for (const auto& p : m.positions) ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
}

INSTANTIATE_TEST_SUITE_P(Obj, ObjAsset,
                         testing::Values(ObjCase{"opensubdiv/bilinear_cube.obj", 8, 12},
                                         ObjCase{"opensubdiv/catmark_cube.obj", 8, 12},
                                         ObjCase{"opensubdiv/catmark_cube_creases0.obj", 8, 12},
                                         ObjCase{"opensubdiv/catmark_helmet.obj", 72, 116},
                                         ObjCase{"opensubdiv/catmark_pawn.obj", 601, 1176},
                                         ObjCase{"opensubdiv/catmark_pyramid.obj", 5, 6},
                                         ObjCase{"opensubdiv/catmark_torus.obj", 32, 64},
                                         ObjCase{"opensubdiv/loop_cube.obj", 14, 24},
                                         ObjCase{"opensubdiv/loop_icosahedron.obj", 12, 20}),
                         [](const testing::TestParamInfo<ObjCase>& info) {
                             return fs::path(info.param.file).stem().string();
                         });

TEST(Obj, CatmarkCubeIsTwelveTriangles) {
    std::string path = bvxtest::asset("opensubdiv/catmark_cube.obj");
    BVX_REQUIRE_ASSET(path);
    auto r = bvx::loadObj(path);
    ASSERT_TRUE(r) << r.status().message();
    EXPECT_EQ(r->triangleCount(), 12u);
    ASSERT_EQ(r->meshes.size(), 1u);
    EXPECT_EQ(r->meshes[0].positions.size(), 8u);
    EXPECT_EQ(r->meshes[0].positions[1], glm::vec3(1.414214f, 0.0f, 1.0f));
    // The first quad "1 2 4 3" fans into (0,1,3) and (0,3,2).
    EXPECT_EQ(std::vector<std::uint32_t>(r->meshes[0].indices.begin(), r->meshes[0].indices.begin() + 6),
              (std::vector<std::uint32_t>{0, 1, 3, 0, 3, 2}));
}

TEST(Obj, FaceReferenceFormsAndNegativeIndices) {
    TempDir dir;
    std::string path = dir.write("forms.obj",
                                 "# all four reference forms, then relative indices\n"
                                 "mtllib none.mtl\no thing\ng part\nusemtl red\ns 1\n"
                                 "v 0 0 0\nv 1 0 0\nv 1 1 0 1.0\nv 0 1 0\n"
                                 "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
                                 "f 1 2 3\n"
                                 "f 1/1 2/2 3/3\r\n"
                                 "f 1//1 3//1 4//1\n"
                                 "f 1/1/1 3/3/1 4/4/1  # trailing comment\n"
                                 "f -4 -3 -2 -1\n"
                                 "t crease 2/1/0 0 1 2.0\n"
                                 "v +2 -0.5e1 3\n"
                                 "f -1 1 2\n");
    auto r = bvx::loadObj(path);
    ASSERT_TRUE(r) << r.status().message();
    ASSERT_EQ(r->meshes.size(), 1u);
    const bvx::Mesh& m = r->meshes[0];
    ASSERT_EQ(m.positions.size(), 5u);
    EXPECT_EQ(m.positions[4], glm::vec3(2.0f, -5.0f, 3.0f));
    EXPECT_EQ(m.indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 1, 2, 0, 2, 3, 0, 2, 3, 0, 1, 2, 0, 2, 3, 4, 0, 1}));
    EXPECT_TRUE(r->warnings.empty());
}

TEST(Obj, ErrorsNameTheLine) {
    const std::string verts = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    expectErrorAtLine(verts + "\nf 1 2 4\n", 5, "face index 4 out of range (3 vertices");
    expectErrorAtLine(verts + "f 0 1 2\n", 4, "face index 0");
    expectErrorAtLine(verts + "f -4 1 2\n", 4, "face index -4 out of range");
    expectErrorAtLine(verts + "f 1 2\n", 4, "needs at least 3");
    expectErrorAtLine("v 0 0 0\nv 1 zero 0\n", 2, "cannot parse number 'zero'");
    expectErrorAtLine("v 0 0\n", 1, "3 coordinates");
    expectErrorAtLine("v 0 0 1e99\n", 1, "out of float range");
    expectErrorAtLine("v 0 0 1\nv inf 0 0\n", 2, "non-finite");
    expectErrorAtLine(verts + "f 1/x 2 3\n", 4, "cannot parse face index '1/x'");
    expectErrorAtLine(verts + "f /1 2 3\n", 4, "no position index");
    expectErrorAtLine(verts + "f 1 2 3/1/1/1\n", 4, "bad face vertex");
}

TEST(Obj, UnknownKeywordsAndLinesWarn) {
    TempDir dir;
    auto r = bvx::loadObj(dir.write("warn.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\ncstype bezier\nf 1 2 3\n"));
    ASSERT_TRUE(r) << r.status().message();
    EXPECT_EQ(r->triangleCount(), 1u);
    EXPECT_EQ(r->warnings.size(), 2u);
}

TEST(Obj, NoFacesGivesNoMeshes) {
    TempDir dir;
    auto r = bvx::loadObj(dir.write("empty.obj", "# nothing\n"));
    ASSERT_TRUE(r) << r.status().message();
    EXPECT_TRUE(r->meshes.empty());
    EXPECT_EQ(r->triangleCount(), 0u);
}

TEST(Obj, MissingFileIsIoError) {
    std::string path = (fs::temp_directory_path() / "brickvox_no_such_dir" / "missing.obj").string();
    auto r = bvx::loadObj(path);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.status().code(), bvx::ErrorCode::IoError);
    EXPECT_EQ(r.status().message().rfind(path, 0), 0u) << r.status().message();
    auto s = bvx::loadScene(path);
    ASSERT_FALSE(s);
    EXPECT_EQ(s.status().code(), bvx::ErrorCode::IoError);
}

TEST(Obj, LoadSceneDispatchesObj) {
    std::string path = bvxtest::asset("opensubdiv/loop_icosahedron.obj");
    BVX_REQUIRE_ASSET(path);
    auto r = bvx::loadScene(path);
    ASSERT_TRUE(r) << r.status().message();
    EXPECT_EQ(r->triangleCount(), 20u);
    EXPECT_EQ(r->source, path);
}
