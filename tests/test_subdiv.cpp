// Subdivision (CPU): the OBJ cage loader and its `t` tags, SubdivSurface's stencils against
// OpenSubdiv's level-by-level PrimvarRefiner on every shape, creases and corners, triangulation,
// an animated cage through the CPU builder and the OpenVDB sandwich, and bad input.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <brickvox/builder.h>
#include <brickvox/subdivision.h>
#if BVX_TEST_VDB
#include <brickvox/vdb.h>
#endif

#include "assets.h"
#include "subdiv_reference.h"

namespace {

namespace fs = std::filesystem;
using bvx::SubdivCage;
using bvx::SubdivScheme;
using bvx::SubdivSurface;

std::string shapePath(const std::string& name) { return bvxtest::asset("opensubdiv/" + name + ".obj"); }

SubdivCage loadShape(const std::string& name) {
    const std::string path = shapePath(name);
    auto scheme = bvx::subdivSchemeFromFileName(path);
    EXPECT_TRUE(scheme.has_value()) << path;
    auto cage = bvx::loadSubdivObj(path, scheme.value_or(SubdivScheme::CatmullClark));
    EXPECT_TRUE(cage.isOk()) << cage.status().message();
    return cage ? *cage : SubdivCage{};
}

SubdivSurface mustCreate(const SubdivCage& cage, int level) {
    auto s = SubdivSurface::create(cage, level);
    EXPECT_TRUE(s.isOk()) << s.status().message();
    if (!s) std::abort();
    return std::move(s).value();
}

std::vector<glm::vec3> refine(const SubdivSurface& s, const std::vector<glm::vec3>& cage) {
    std::vector<glm::vec3> out;
    bvx::Status st = s.refineCpu(cage, out);
    EXPECT_TRUE(st.isOk()) << st.message();
    return out;
}

// A file in a per-test temporary folder.
struct TempFile {
    fs::path path;
    explicit TempFile(const std::string& text) {
        path = fs::temp_directory_path() / ("brickvox_subdiv_" + std::to_string(::getpid()) + "_" +
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".obj");
        std::ofstream(path) << text;
    }
    ~TempFile() {
        std::error_code ec;
        fs::remove(path, ec);
    }
};

const char* kQuadCube =
    "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

SubdivCage quadCube() {
    SubdivCage c;
    c.points = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1}, {-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}};
    c.faceVertexCounts = {4, 4, 4, 4, 4, 4};
    c.faceVertexIndices = {0, 3, 2, 1, 4, 5, 6, 7, 0, 1, 5, 4, 1, 2, 6, 5, 2, 3, 7, 6, 3, 0, 4, 7};
    return c;
}

// ---------------------------------------------------------------- loader

TEST(SubdivObj, CreaseTagsAndBoundary) {
    BVX_REQUIRE_ASSET(shapePath("catmark_cube_creases0"));
    const SubdivCage c = loadShape("catmark_cube_creases0");
    EXPECT_EQ(c.points.size(), 8u);
    EXPECT_EQ(c.faceVertexCounts, std::vector<int>(6, 4));
    ASSERT_EQ(c.creases.size(), 2u);
    EXPECT_EQ(c.creases[0].v0, 0);
    EXPECT_EQ(c.creases[0].v1, 1);
    EXPECT_FLOAT_EQ(c.creases[0].sharpness, 2.0f);
    EXPECT_EQ(c.creases[1].v0, 1);
    EXPECT_EQ(c.creases[1].v1, 3);
    EXPECT_EQ(c.boundary, bvx::SubdivBoundary::EdgeOnly);
    EXPECT_TRUE(c.corners.empty());
    const SubdivCage helmet = loadShape("catmark_helmet");
    EXPECT_EQ(helmet.creases.size(), 38u);
    EXPECT_EQ(helmet.boundary, bvx::SubdivBoundary::EdgeAndCorner);  // `interpolateboundary 1/0/0 1`
}

TEST(SubdivObj, SchemeFromFileName) {
    EXPECT_EQ(bvx::subdivSchemeFromFileName("/a/catmark_torus.obj"), SubdivScheme::CatmullClark);
    EXPECT_EQ(bvx::subdivSchemeFromFileName("loop_cube.obj"), SubdivScheme::Loop);
    EXPECT_EQ(bvx::subdivSchemeFromFileName("x/bilinear_cube.obj"), SubdivScheme::Bilinear);
    EXPECT_FALSE(bvx::subdivSchemeFromFileName("cube.obj").has_value());
}

TEST(SubdivObj, CornersPairsAndOptions) {
    TempFile f(std::string(kQuadCube) +
               "t crease 4/2/0 0 1 1 2 1.5 3.0\nt corner 2/1/0 6 7 10\nt creasemethod 0/0/1 chaikin\n"
               "t smoothtriangles 0/0/1 smooth\nt facevaryingpropagatecorners 1/0/0 1\n");
    auto c = bvx::loadSubdivObj(f.path.string(), SubdivScheme::CatmullClark);
    ASSERT_TRUE(c.isOk()) << c.status().message();
    ASSERT_EQ(c->creases.size(), 2u);
    EXPECT_EQ(c->creases[1].v0, 1);
    EXPECT_EQ(c->creases[1].v1, 2);
    EXPECT_FLOAT_EQ(c->creases[1].sharpness, 3.0f);
    ASSERT_EQ(c->corners.size(), 2u);
    EXPECT_EQ(c->corners[1].vertex, 7);
    EXPECT_FLOAT_EQ(c->corners[1].sharpness, 10.0f);
    EXPECT_EQ(c->creasing, bvx::SubdivCreasing::Chaikin);
    EXPECT_TRUE(c->smoothTriangles);
    ASSERT_EQ(c->warnings.size(), 1u);
    EXPECT_NE(c->warnings[0].find("facevaryingpropagatecorners"), std::string::npos);
}

TEST(SubdivObj, BadTagsNameFileAndLine) {
    struct Case {
        const char* tag;
        const char* expect;
        bvx::ErrorCode code = bvx::ErrorCode::ParseError;
    };
    const Case cases[] = {
        {"t crease 2/1/0 0 1", "needs 3 arguments, has 2"},
        {"t crease 2/1/0 0 1 2.0 9", "needs 3 arguments, has 4"},
        {"t crease 2/1 0 1 2.0", "not nInts/nFloats/nStrings"},
        // Found by fuzz/fuzz_subdiv_obj.cpp: the counts' sum overflowed (UB), and could wrap to the
        // argument count (then the arguments were read past the line's end).
        {"t crease 9223372036854775807/9223372036854775807/0 0 1", "needs more than 2 arguments, has 2"},
        {"t crease 9223372036854775807/9223372036854775807/3 0 1 2", "needs more than 3 arguments, has 3"},
        {"t crease 2/1/0 0 x 2.0", "cannot parse tag integer 'x'"},
        {"t crease 3/1/0 0 1 2 2.0", "vertex pairs"},
        {"t crease 2/1/0 0 1 -1", "negative sharpness"},
        {"t crease 2/1/0 0 6 2.0", "crease 0-6 is not an edge of the cage"},
        {"t crease 2/1/0 0 42 2.0", "crease vertex 42 out of range"},
        {"t corner 1/1/0 99 1.0", "corner vertex 99 out of range"},
        {"t interpolateboundary 1/0/0 7", "interpolateboundary 7 is not 0, 1 or 2"},
        {"t creasemethod 0/0/1 sharp", "creasemethod 'sharp'"},
        {"t wobble 0/0/0", "unknown tag 'wobble'"},
        {"t hole 1/0/0 0", "'hole' is not supported", bvx::ErrorCode::Unsupported},
        {"t", "tag needs a name"},
    };
    for (const Case& c : cases) {
        TempFile f(std::string(kQuadCube) + "# comment\n" + c.tag + "\n");
        auto r = bvx::loadSubdivObj(f.path.string(), SubdivScheme::CatmullClark);
        ASSERT_FALSE(r.isOk()) << c.tag;
        EXPECT_EQ(r.status().code(), c.code) << c.tag;
        const std::string m = r.status().message();
        EXPECT_NE(m.find(f.path.string() + ":16: "), std::string::npos) << c.tag << " -> " << m;
        EXPECT_NE(m.find(c.expect), std::string::npos) << c.tag << " -> " << m;
    }
    auto missing = bvx::loadSubdivObj("/nonexistent/cage.obj", SubdivScheme::Loop);
    ASSERT_FALSE(missing.isOk());
    EXPECT_EQ(missing.status().code(), bvx::ErrorCode::IoError);
    EXPECT_NE(missing.status().message().find("/nonexistent/cage.obj"), std::string::npos);
}

// ---------------------------------------------------------------- refinement = OpenSubdiv

TEST(Subdiv, EveryShapeMatchesPrimvarRefiner) {
    for (const char* name : bvxtest::kSubdivShapes) {
        BVX_REQUIRE_ASSET(shapePath(name));
        const SubdivCage cage = loadShape(name);
        const float tol = 1e-5f * bvxtest::extentOf(cage.points);
        for (int level = 1; level <= 3; ++level) {
            const SubdivSurface s = mustCreate(cage, level);
            const std::vector<glm::vec3> ref = bvxtest::referenceRefine(cage, level);
            ASSERT_FALSE(ref.empty()) << name;
            ASSERT_EQ(s.refinedPointCount(), ref.size()) << name << " level " << level;
            const std::vector<glm::vec3> got = refine(s, cage.points);
            EXPECT_LE(bvxtest::maxDifference(got, ref), tol) << name << " level " << level;
            // Every refined face is a triangle (Loop) or a quad (Catmull-Clark, bilinear).
            const std::size_t faces = cage.scheme == SubdivScheme::Loop ? s.triangleCount() : s.triangleCount() / 2;
            EXPECT_EQ(s.triangleCount() % (cage.scheme == SubdivScheme::Loop ? 1 : 2), 0u) << name;
            EXPECT_GT(faces, cage.faceVertexCounts.size()) << name;
            for (std::uint32_t i : s.triangles()) ASSERT_LT(i, ref.size()) << name;
            EXPECT_EQ(s.level(), level);
            EXPECT_EQ(s.cagePointCount(), cage.points.size());
        }
    }
}

// Closed cages stay closed and consistently wound: every directed edge once, its reverse once,
// and the signed volume keeps the cage's sign.
TEST(Subdiv, TrianglesClosedAndConsistentlyWound) {
    for (const char* name : {"catmark_cube", "catmark_torus", "loop_icosahedron", "bilinear_cube", "catmark_pyramid"}) {
        BVX_REQUIRE_ASSET(shapePath(name));
        const SubdivCage cage = loadShape(name);
        const SubdivSurface s = mustCreate(cage, 2);
        const std::vector<glm::vec3> p = refine(s, cage.points);
        std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
        double volume = 0;
        auto t = s.triangles();
        for (std::size_t i = 0; i < t.size(); i += 3) {
            for (int k = 0; k < 3; ++k) ++directed[{t[i + k], t[i + (k + 1) % 3]}];
            volume += glm::dot(glm::dvec3(p[t[i]]), glm::cross(glm::dvec3(p[t[i + 1]]), glm::dvec3(p[t[i + 2]]))) / 6.0;
        }
        for (const auto& [e, n] : directed) {
            ASSERT_EQ(n, 1) << name << " edge " << e.first << "-" << e.second;
            ASSERT_EQ(directed.count({e.second, e.first}), 1u) << name << " open edge " << e.first << "-" << e.second;
        }
        double cageVolume = 0;  // fan-triangulated cage
        for (std::size_t f = 0, k = 0; f < cage.faceVertexCounts.size(); k += cage.faceVertexCounts[f++])
            for (int j = 1; j + 1 < cage.faceVertexCounts[f]; ++j) {
                const auto& a = cage.points[cage.faceVertexIndices[k]];
                const auto& b = cage.points[cage.faceVertexIndices[k + j]];
                const auto& c = cage.points[cage.faceVertexIndices[k + j + 1]];
                cageVolume += glm::dot(glm::dvec3(a), glm::cross(glm::dvec3(b), glm::dvec3(c))) / 6.0;
            }
        EXPECT_GT(volume * cageVolume, 0.0) << name;
    }
}

TEST(Subdiv, CreasesChangeTheSurface) {
    BVX_REQUIRE_ASSET(shapePath("catmark_cube_creases0"));
    const SubdivCage plain = loadShape("catmark_cube");
    const SubdivCage creased = loadShape("catmark_cube_creases0");
    ASSERT_EQ(plain.points, creased.points);  // same cage, only the tags differ
    const float ext = bvxtest::extentOf(plain.points);
    for (int level = 1; level <= 3; ++level) {
        const auto a = refine(mustCreate(plain, level), plain.points);
        const auto b = refine(mustCreate(creased, level), creased.points);
        ASSERT_EQ(a.size(), b.size());
        EXPECT_GT(bvxtest::maxDifference(a, b), 1e-2f * ext) << "level " << level;
        SubdivCage stripped = creased;
        stripped.creases.clear();
        EXPECT_LE(bvxtest::maxDifference(refine(mustCreate(stripped, level), stripped.points), a), 1e-6f * ext);
    }
}

// An infinitely sharp corner keeps its cage position; a smooth vertex does not.
TEST(Subdiv, SharpCornerStaysPut) {
    SubdivCage cage = quadCube();
    auto closest = [](const std::vector<glm::vec3>& pts, glm::vec3 q) {
        float d = 1e30f;
        for (const auto& p : pts) d = std::min(d, glm::length(p - q));
        return d;
    };
    EXPECT_GT(closest(refine(mustCreate(cage, 3), cage.points), cage.points[6]), 0.1f);
    cage.corners.push_back({6, 10.0f});
    const auto sharp = refine(mustCreate(cage, 3), cage.points);
    EXPECT_LT(closest(sharp, cage.points[6]), 1e-6f);
    EXPECT_LE(bvxtest::maxDifference(sharp, bvxtest::referenceRefine(cage, 3)), 1e-5f * 2.0f);
}

// ---------------------------------------------------------------- animated cage, OpenVDB sandwich

#if BVX_TEST_VDB
TEST(Subdiv, AnimatedCageSandwich) {
    for (const auto& [name, level] : {std::pair<const char*, int>{"catmark_torus", 3}, {"catmark_pawn", 2}, {"loop_icosahedron", 3}}) {
        BVX_REQUIRE_ASSET(shapePath(name));
        const SubdivCage cage = loadShape(name);
        const SubdivSurface s = mustCreate(cage, level);  // topology refined once for all frames
        auto builder = bvx::Builder::create({});
        ASSERT_TRUE(builder.isOk()) << builder.status().message();
        for (float t : {0.0f, 0.4f, 1.1f, 2.3f, 3.7f}) {
            bvx::Mesh mesh;
            mesh.name = name;
            mesh.positions = refine(s, bvxtest::waveCage(cage.points, t));
            mesh.indices.assign(s.triangles().begin(), s.triangles().end());
            const bvx::MeshView view = mesh.view();
            bvx::Status st = (*builder)->build({&view, 1}, bvx::GridSpec::fit(128));
            ASSERT_TRUE(st.isOk()) << st.message();
            const bvx::Brickmap& map = (*builder)->result();
            ASSERT_GT(map.occupiedSubCells(), 0u);
            auto c = bvx::validateOccupancy(map);
            ASSERT_TRUE(c.isOk()) << c.status().message();
            EXPECT_EQ(c->missed, 0u) << name << " t=" << t;
            EXPECT_EQ(c->spurious, 0u) << name << " t=" << t;
            EXPECT_GT(c->checked, 0u);
        }
    }
}
#endif

// ---------------------------------------------------------------- bad input

void expectInvalid(const SubdivCage& cage, int level, const std::string& expect) {
    auto r = SubdivSurface::create(cage, level);
    ASSERT_FALSE(r.isOk()) << expect;
    EXPECT_EQ(r.status().code(), bvx::ErrorCode::InvalidArgument) << r.status().message();
    EXPECT_NE(r.status().message().find(expect), std::string::npos) << r.status().message();
}

TEST(SubdivBadInput, Levels) {
    expectInvalid(quadCube(), 0, "subdivision level 0 is outside 1..4");
    expectInvalid(quadCube(), 9, "subdivision level 9 is outside 1..4");
    expectInvalid(quadCube(), -1, "outside 1..4");
    EXPECT_TRUE(SubdivSurface::create(quadCube(), 4).isOk());
}

TEST(SubdivBadInput, ThreeFacesOnOneEdge) {
    SubdivCage c;
    c.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
    c.faceVertexCounts = {3, 3, 3};
    c.faceVertexIndices = {0, 1, 2, 1, 0, 3, 0, 1, 4};
    expectInvalid(c, 1, "edge 0-1 is shared by 3 faces (0, 1, 2): non-manifold");
}

TEST(SubdivBadInput, InconsistentWinding) {
    SubdivCage c = quadCube();
    std::swap(c.faceVertexIndices[1], c.faceVertexIndices[3]);  // flip face 0
    expectInvalid(c, 1, "runs the same way in faces 0 and");
}

TEST(SubdivBadInput, BowTieVertex) {
    SubdivCage c;  // two triangles touching only at vertex 0
    c.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
    c.faceVertexCounts = {3, 3};
    c.faceVertexIndices = {0, 1, 2, 0, 3, 4};
    expectInvalid(c, 1, "vertex 0 is non-manifold");
}

TEST(SubdivBadInput, LoopNeedsTriangles) {
    BVX_REQUIRE_ASSET(shapePath("catmark_cube"));
    auto cage = bvx::loadSubdivObj(shapePath("catmark_cube"), SubdivScheme::Loop);
    ASSERT_TRUE(cage.isOk()) << cage.status().message();
    expectInvalid(*cage, 1, "face 0 has 4 vertices; the Loop scheme needs triangles only");
    SubdivCage pyramid = loadShape("catmark_pyramid");  // 4 triangles + 1 quad: fine for Catmull-Clark
    EXPECT_TRUE(SubdivSurface::create(pyramid, 2).isOk());
    pyramid.scheme = SubdivScheme::Loop;
    expectInvalid(pyramid, 2, "face 4 has 4 vertices");
}

TEST(SubdivBadInput, MalformedCages) {
    SubdivCage c = quadCube();
    c.faceVertexIndices[5] = 8;
    expectInvalid(c, 1, "face 1 vertex 8 out of range (8 points)");
    c = quadCube();
    c.faceVertexIndices[1] = 0;
    expectInvalid(c, 1, "face 0 uses vertex 0 twice");
    c = quadCube();
    c.faceVertexCounts[2] = 2;
    expectInvalid(c, 1, "face 2 has 2 vertices");
    c = quadCube();
    c.faceVertexIndices.pop_back();
    expectInvalid(c, 1, "face vertex counts sum to 24 but there are 23");
    c = quadCube();
    c.points[3].y = NAN;
    expectInvalid(c, 1, "point 3 is not finite");
    c = quadCube();
    c.creases.push_back({0, 6, 2.0f});
    expectInvalid(c, 1, "crease 0 (edge 0-6) is not an edge of the cage");
    c = quadCube();
    c.creases.push_back({0, 1, -2.0f});
    expectInvalid(c, 1, "sharpness");
    c = quadCube();
    c.corners.push_back({12, 1.0f});
    expectInvalid(c, 1, "corner 0 (vertex 12): vertex out of range");
}

TEST(SubdivBadInput, CagePointCountChanged) {
    const SubdivCage cage = quadCube();
    const SubdivSurface s = mustCreate(cage, 2);
    std::vector<glm::vec3> pts = cage.points, out = {glm::vec3(7.0f)};
    pts.push_back(glm::vec3(0.0f));
    bvx::Status st = s.refineCpu(pts, out);
    ASSERT_FALSE(st.isOk());
    EXPECT_EQ(st.code(), bvx::ErrorCode::InvalidArgument);
    EXPECT_NE(st.message().find("9 cage points given, the surface was created with 8"), std::string::npos) << st.message();
    EXPECT_EQ(out.size(), 1u);  // untouched
}

// Level 4 of the largest shape: sizes and time (reported by the test log).
TEST(Subdiv, Level4Pawn) {
    BVX_REQUIRE_ASSET(shapePath("catmark_pawn"));
    const SubdivCage cage = loadShape("catmark_pawn");
    const auto t0 = std::chrono::steady_clock::now();
    const SubdivSurface s = mustCreate(cage, 4);
    const auto t1 = std::chrono::steady_clock::now();
    const auto p = refine(s, cage.points);
    const auto t2 = std::chrono::steady_clock::now();
    EXPECT_EQ(s.triangleCount(), cage.faceVertexCounts.size() * 256 * 2);
    EXPECT_LE(bvxtest::maxDifference(p, bvxtest::referenceRefine(cage, 4)), 1e-5f * bvxtest::extentOf(cage.points));
    std::printf("pawn level 4: %zu points, %zu triangles, %zu stencil weights; create %.1f ms, refineCpu %.2f ms\n",
                s.refinedPointCount(), s.triangleCount(), s.stencilWeights().size(),
                std::chrono::duration<double, std::milli>(t1 - t0).count(),
                std::chrono::duration<double, std::milli>(t2 - t1).count());
}

}  // namespace
