// brickvox::vdb: the OpenVDB sandwich test of occupancy (every voxel with d < h/2 occupied, no
// occupied voxel with d > sqrt(3)/2 h), that it can fail, and the .vdb export.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <random>
#include <sstream>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <brickvox/builder.h>
#include <brickvox/grid.h>
#include <brickvox/io.h>
#include <brickvox/vdb.h>

#include "assets.h"

// Test hook of brickvox::vdb (lib/src/vdb/vdb.cpp, not public API): reads a .vdb file back with
// openvdb::io::File::getGrids() and describes it as text. This test does not link OpenVDB itself:
// brickvox_vdb links it privately and is a shared library (FindOpenVDB sets BUILD_SHARED_LIBS).
namespace bvx::vdb_testing {
Result<std::string> dumpVdbFile(const std::string& path);
}

namespace {

namespace fs = std::filesystem;
using glm::dvec3;
using glm::vec3;

// ---------------------------------------------------------------- helpers

using CoordSet = std::set<std::tuple<int, int, int>>;

struct Tri {
    vec3 a, b, c;
};

bvx::Scene sceneOf(const std::vector<Tri>& tris) {
    bvx::Scene s;
    s.source = "test";
    bvx::Mesh m;
    m.name = "tris";
    for (const Tri& t : tris) {
        for (const vec3& p : {t.a, t.b, t.c}) {
            m.indices.push_back(std::uint32_t(m.positions.size()));
            m.positions.push_back(p);
        }
    }
    s.meshes.push_back(std::move(m));
    return s;
}

bvx::Brickmap build(const bvx::Scene& scene, const bvx::GridSpec& spec) {
    auto b = bvx::Builder::create({});
    EXPECT_TRUE(b.isOk()) << b.status().message();
    if (!b) return {};
    const std::vector<bvx::MeshView> views = scene.views();
    bvx::Status s = (*b)->build(views, spec);
    EXPECT_TRUE(s.isOk()) << s.message();
    return (*b)->result();
}

bvx::ValidationCounts validate(const bvx::Brickmap& map) {
    bvx::Result<bvx::ValidationCounts> r = bvx::validateOccupancy(map);
    EXPECT_TRUE(r.isOk()) << r.status().message();
    return r ? *r : bvx::ValidationCounts{~0ull, ~0ull, 0};
}

bvx::GridDesc gridDesc(vec3 origin, float cellSize, glm::uvec3 dims) {
    bvx::GridDesc g{};
    g.origin = origin;
    g.cellSize = cellSize;
    g.dims = dims;
    return g;
}

// Exact (double) distance from p to segment ab and to triangle abc (any triangle, degenerate too).
double segmentDistance(dvec3 p, dvec3 a, dvec3 b) {
    const dvec3 ab = b - a;
    const double l2 = glm::dot(ab, ab);
    const double t = l2 > 0 ? std::clamp(glm::dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + t * ab));
}
double triangleDistance(dvec3 p, dvec3 a, dvec3 b, dvec3 c) {
    double d = std::min({segmentDistance(p, a, b), segmentDistance(p, b, c), segmentDistance(p, c, a)});
    dvec3 n = glm::cross(b - a, c - a);
    const double nl = glm::length(n);
    if (!(nl > 0)) return d;
    n /= nl;
    const double s = glm::dot(p - a, n);
    const dvec3 q = p - s * n;
    auto side = [&](dvec3 u, dvec3 v) { return glm::dot(glm::cross(v - u, q - u), n); };
    if (side(a, b) >= 0 && side(b, c) >= 0 && side(c, a) >= 0) d = std::min(d, std::abs(s));
    return d;
}

dvec3 subCellCenter(const bvx::GridDesc& g, int i, int j, int k) {
    const double h = double(g.cellSize) / 4.0;
    return dvec3(g.origin) + h * dvec3(i + 0.5, j + 0.5, k + 0.5);
}

// Exact distance (in units of h) from sub-cell center (i,j,k) to the map's triangles.
double exactDistance(const bvx::Brickmap& map, int i, int j, int k) {
    const dvec3 p = subCellCenter(map.grid, i, j, k);
    double d = 1e300;
    for (const bvx::TriRecord& t : map.triangles) {
        const dvec3 a(t.v0), b(t.v1), c(t.v2);
        d = std::min(d, triangleDistance(p, a, b, c));
    }
    return d / (double(map.grid.cellSize) / 4.0);
}

// Sets or clears one sub-cell's mask bit; a new brick goes in at its key-ordered place and the
// tree is rebuilt (bvx::buildTopLevel). The per-sub-cell lists are left as they are: validation
// reads the masks only.
void setSubCell(bvx::Brickmap& map, int i, int j, int k, bool on) {
    const bvx::GridDesc& g = map.grid;
    const glm::uvec3 c(std::uint32_t(i / 4), std::uint32_t(j / 4), std::uint32_t(k / 4));
    std::uint32_t b = map.findBrick(c.x, c.y, c.z);
    if (b == bvx::kEmpty) {
        ASSERT_TRUE(on);
        const std::uint32_t levels = bvx::layout::bvxTreeLevels(g.dims);
        auto key = [&](std::uint64_t cell) {
            return bvx::layout::bvxCellKey(bvx::cellCoord(g, cell), g.dims, levels);
        };
        const std::uint64_t cell = bvx::cellIndex64(g, c.x, c.y, c.z);
        b = 0;
        while (b < map.brickCell.size() && key(map.brickCell[b]) < key(cell)) ++b;
        map.brickCell.insert(map.brickCell.begin() + b, cell);
        map.brickMask.insert(map.brickMask.begin() + b, 0);
        ASSERT_TRUE(bvx::buildTopLevel(map).isOk());
    }
    const std::uint64_t bit = std::uint64_t(1) << bvx::layout::bvxSubIndex(glm::uvec3(i % 4, j % 4, k % 4));
    if (on)
        map.brickMask[b] |= bit;
    else
        map.brickMask[b] &= ~bit;
}

std::vector<glm::ivec3> occupiedList(const bvx::Brickmap& map) {
    std::vector<glm::ivec3> out;
    const glm::uvec3 n = map.grid.dims * 4u;
    for (std::uint32_t z = 0; z < n.z; ++z)
        for (std::uint32_t y = 0; y < n.y; ++y)
            for (std::uint32_t x = 0; x < n.x; ++x)
                if (map.subCellOccupied(x, y, z)) out.emplace_back(x, y, z);
    return out;
}

std::vector<Tri> randomTriangles(unsigned seed, int count, float extent) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> pos(0.0f, extent), size(-0.15f * extent, 0.15f * extent);
    std::vector<Tri> tris;
    for (int n = 0; n < count; ++n) {
        const vec3 a(pos(rng), pos(rng), pos(rng));
        tris.push_back({a, a + vec3(size(rng), size(rng), size(rng)), a + vec3(size(rng), size(rng), size(rng))});
    }
    return tris;
}

// A temporary folder for one test, removed afterwards.
struct TempDir {
    fs::path dir;
    TempDir() {
        dir = fs::temp_directory_path() /
              ("brickvox_vdb_" + std::to_string(::getpid()) + "_" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
    fs::path operator/(const std::string& name) const { return dir / name; }
};

// A grid of a .vdb file as read back by OpenVDB.
struct ReadGrid {
    std::string type;
    std::uint64_t activeVoxels = 0;
    std::map<std::string, std::string> meta;
    dvec3 world[4];  // index-to-world of (0,0,0), (1,0,0), (0,1,0), (0,0,1)
    std::vector<std::tuple<int, int, int>> voxels;
    std::uint64_t falseVoxels = 0;
    dvec3 indexToWorld(dvec3 ijk) const {
        return world[0] + ijk.x * (world[1] - world[0]) + ijk.y * (world[2] - world[0]) + ijk.z * (world[3] - world[0]);
    }
};

std::map<std::string, ReadGrid> readGrids(const fs::path& path) {
    std::map<std::string, ReadGrid> out;
    bvx::Result<std::string> dump = bvx::vdb_testing::dumpVdbFile(path.string());
    EXPECT_TRUE(dump.isOk()) << dump.status().message();
    if (!dump) return out;
    std::istringstream in(*dump);
    std::string line;
    ReadGrid* g = nullptr;
    while (std::getline(in, line)) {
        std::istringstream ls(line);
        std::string tag;
        ls >> tag;
        if (tag == "grid") {
            std::string name;
            ls >> name;
            g = &out[name];
            ls >> g->type >> g->activeVoxels;
        } else if (!g) {
            ADD_FAILURE() << "unexpected line: " << line;
        } else if (tag == "meta") {
            std::string key, value;
            ls >> key;
            std::getline(ls >> std::ws, value);
            g->meta[key] = value;
        } else if (tag == "world") {
            int i, j, k;
            dvec3 w;
            ls >> i >> j >> k >> w.x >> w.y >> w.z;
            g->world[i + 2 * j + 3 * k] = w;
        } else if (tag == "voxel") {
            int i, j, k, v;
            ls >> i >> j >> k >> v;
            g->voxels.emplace_back(i, j, k);
            if (!v) ++g->falseVoxels;
        }
    }
    return out;
}

// ---------------------------------------------------------------- sandwich on synthetic input

TEST(Vdb, RandomTrianglesFittedGrid) {
    const bvx::Scene scene = sceneOf(randomTriangles(7, 60, 3.0f));
    for (std::uint32_t res : {32u, 64u}) {
        const bvx::Brickmap map = build(scene, bvx::GridSpec::fit(res));
        ASSERT_GT(map.occupiedSubCells(), 0u);
        const bvx::ValidationCounts c = validate(map);
        EXPECT_EQ(c.missed, 0u) << "res " << res;
        EXPECT_EQ(c.spurious, 0u) << "res " << res;
        EXPECT_GE(c.checked, map.occupiedSubCells());
    }
}

TEST(Vdb, RandomTrianglesClippedByExplicitGrid) {
    // The grid covers only the middle of the triangles' box, off the lattice of the input.
    const bvx::Scene scene = sceneOf(randomTriangles(11, 60, 3.0f));
    const bvx::Brickmap map = build(scene, bvx::GridSpec::fixed(gridDesc(vec3(0.61f, 0.37f, 0.93f), 0.173f, {9, 11, 6})));
    ASSERT_GT(map.occupiedSubCells(), 0u);
    const bvx::ValidationCounts c = validate(map);
    EXPECT_EQ(c.missed, 0u);
    EXPECT_EQ(c.spurious, 0u);
}

TEST(Vdb, HugeTriangleThroughSmallGrid) {
    // A triangle 10^4 times the grid: validation clips it, so this stays fast and exact.
    const bvx::Scene scene = sceneOf({{vec3(-5000, -5000, 0.3f), vec3(5000, -5000, 0.7f), vec3(0, 5000, 0.45f)}});
    const bvx::Brickmap map = build(scene, bvx::GridSpec::fixed(gridDesc(vec3(0, 0, 0), 0.25f, {4, 4, 4})));
    ASSERT_GT(map.occupiedSubCells(), 0u);
    const bvx::ValidationCounts c = validate(map);
    EXPECT_EQ(c.missed, 0u);
    EXPECT_EQ(c.spurious, 0u);
    EXPECT_GT(c.checked, 0u);
}

TEST(Vdb, AxisAlignedQuadOnCellFaces) {
    // Cell size 1, h = 0.25: the quad lies in the cell face z = 2 with its edges on cell faces
    // x, y = 1 and 3. Voxel centers on either side are exactly h/2 away (required neither way).
    const bvx::GridDesc g = gridDesc(vec3(0), 1.0f, {4, 4, 4});
    const vec3 a(1, 1, 2), b(3, 1, 2), c(3, 3, 2), d(1, 3, 2);
    const bvx::Brickmap map = build(sceneOf({{a, b, c}, {a, c, d}}), bvx::GridSpec::fixed(g));
    const bvx::ValidationCounts cnt = validate(map);
    EXPECT_EQ(cnt.missed, 0u);
    EXPECT_EQ(cnt.spurious, 0u);
    // Both layers z = 7 and 8 touch the quad (conservative), none of the others.
    for (int k = 0; k < 16; ++k) EXPECT_EQ(map.subCellOccupied(8, 8, std::uint32_t(k)), k == 7 || k == 8) << k;

    // The same quad on the grid's outer faces z = 0 and z = 4.
    for (float z : {0.0f, 4.0f}) {
        const vec3 e(1, 1, z), f(3, 1, z), q(3, 3, z), r(1, 3, z);
        const bvx::Brickmap m2 = build(sceneOf({{e, f, q}, {e, q, r}}), bvx::GridSpec::fixed(g));
        ASSERT_GT(m2.occupiedSubCells(), 0u) << z;
        const bvx::ValidationCounts c2 = validate(m2);
        EXPECT_EQ(c2.missed, 0u) << z;
        EXPECT_EQ(c2.spurious, 0u) << z;
    }
}

TEST(Vdb, DegenerateTriangles) {
    // OpenVDB 10 keeps degenerate triangles (point, segment, collinear) in its distance field;
    // the builder voxelizes them as the point/segment they are.
    const bvx::GridDesc g = gridDesc(vec3(0), 1.0f, {4, 4, 4});
    const vec3 p(1.3f, 2.1f, 1.7f), q(2.9f, 1.2f, 3.1f);
    const std::vector<std::vector<Tri>> cases = {
        {{p, q, 0.5f * (p + q)}},  // three distinct collinear vertices
        {{p, p, q}},               // two equal vertices
        {{p, p, p}},               // a point
        {{vec3(0.5f, 1.125f, 2.125f), vec3(3.5f, 1.125f, 2.125f), vec3(2.0f, 1.125f, 2.125f)}},  // axis-aligned
    };
    for (std::size_t n = 0; n < cases.size(); ++n) {
        bvx::Brickmap map = build(sceneOf(cases[n]), bvx::GridSpec::fixed(g));
        ASSERT_GT(map.occupiedSubCells(), 0u) << "case " << n;
        const bvx::ValidationCounts c = validate(map);
        EXPECT_EQ(c.missed, 0u) << "case " << n;
        EXPECT_EQ(c.spurious, 0u) << "case " << n;
        // Clearing a voxel on the point/segment must be noticed: the distance field has it.
        const vec3 on = cases[n][0].a;
        const int i = int(on.x / 0.25f), j = int(on.y / 0.25f), k = int(on.z / 0.25f);
        ASSERT_LT(exactDistance(map, i, j, k), 0.5 - bvx::kMissTolerance) << "case " << n;
        ASSERT_TRUE(map.subCellOccupied(std::uint32_t(i), std::uint32_t(j), std::uint32_t(k))) << "case " << n;
        setSubCell(map, i, j, k, false);
        const bvx::ValidationCounts c2 = validate(map);
        EXPECT_EQ(c2.missed, 1u) << "case " << n;
        EXPECT_EQ(c2.spurious, 0u) << "case " << n;
    }
}

TEST(Vdb, EmptyInput) {
    bvx::Brickmap map = build(sceneOf({}), bvx::GridSpec::fit(64));
    bvx::ValidationCounts c = validate(map);
    EXPECT_EQ(c.missed, 0u);
    EXPECT_EQ(c.spurious, 0u);
    EXPECT_EQ(c.checked, 0u);
    // No triangles but occupied voxels: every one of them is spurious.
    setSubCell(map, 1, 2, 3, true);
    setSubCell(map, 0, 0, 0, true);
    c = validate(map);
    EXPECT_EQ(c.missed, 0u);
    EXPECT_EQ(c.spurious, 2u);
    EXPECT_EQ(c.checked, 2u);
}

TEST(Vdb, RejectsInconsistentMap) {
    bvx::Brickmap map = build(sceneOf(randomTriangles(3, 5, 1.0f)), bvx::GridSpec::fit(16));
    ASSERT_GT(map.brickCount(), 0u);
    map.brickCell[0] = bvx::cellCount(map.grid);
    bvx::Result<bvx::ValidationCounts> r = bvx::validateOccupancy(map);
    ASSERT_FALSE(r.isOk());
    EXPECT_EQ(r.status().code(), bvx::ErrorCode::InvalidArgument);
    bvx::Status s = bvx::exportVdb(map, (fs::temp_directory_path() / "brickvox_never_written.vdb").string());
    EXPECT_EQ(s.code(), bvx::ErrorCode::InvalidArgument);
    EXPECT_FALSE(fs::exists(fs::temp_directory_path() / "brickvox_never_written.vdb"));
    // A broken tree: a node's children past the bricks, a top level of the wrong size.
    bvx::Brickmap tree = build(sceneOf(randomTriangles(3, 5, 1.0f)), bvx::GridSpec::fit(16));
    ASSERT_TRUE(bvx::checkTopLevel(tree).isOk());
    std::size_t used = 0;  // a top node with children
    while (used < tree.topNodes.size() && tree.topNodes[used].maskLo == 0 && tree.topNodes[used].maskHi == 0) ++used;
    ASSERT_LT(used, tree.topNodes.size());
    bvx::Brickmap broken = tree;
    broken.topNodes[used].child = std::uint32_t(broken.brickCount() + broken.nodes.size());
    EXPECT_EQ(bvx::validateOccupancy(broken).status().code(), bvx::ErrorCode::InvalidArgument);
    EXPECT_NE(bvx::checkTopLevel(broken).message().find("out of range"), std::string::npos) << bvx::checkTopLevel(broken).message();
    broken = tree;
    broken.topNodes.push_back({});
    EXPECT_EQ(bvx::validateOccupancy(broken).status().code(), bvx::ErrorCode::InvalidArgument);
    broken = tree;
    broken.topNodes[used].maskLo ^= 1u;  // a brick lost or one too many: the bricks no longer match their cells
    EXPECT_EQ(bvx::checkTopLevel(broken).code(), bvx::ErrorCode::InvalidArgument);
}

void expectCatchesErrors(const bvx::Brickmap& good);

// OpenVDB's unsigned distances are in world units (background = band in world units): the
// counts must not depend on the scene's scale. Scaling by powers of two is exact in float, so
// even `checked` (the band) must be identical. Treating the distances as voxel units would make
// everything "missed" at 1/64 and everything "spurious" at 1024.
TEST(Vdb, DistanceUnitsAreWorld) {
    const std::vector<Tri> base = randomTriangles(5, 30, 2.0f);
    std::uint64_t checked = 0;
    for (float scale : {1.0f / 64.0f, 1.0f, 1024.0f}) {
        std::vector<Tri> tris = base;
        for (Tri& t : tris) {
            t.a *= scale;
            t.b *= scale;
            t.c *= scale;
        }
        const bvx::Brickmap map = build(sceneOf(tris), bvx::GridSpec::fixed(gridDesc(vec3(-0.5f * scale), 0.125f * scale, {22, 22, 22})));
        const bvx::ValidationCounts c = validate(map);
        EXPECT_EQ(c.missed, 0u) << scale;
        EXPECT_EQ(c.spurious, 0u) << scale;
        if (checked == 0) checked = c.checked;
        EXPECT_EQ(c.checked, checked) << scale;
        // And the sandwich still catches a cleared and a stray voxel at every scale.
        expectCatchesErrors(map);
    }
}

// ---------------------------------------------------------------- the sandwich can fail

void expectCatchesErrors(const bvx::Brickmap& good) {
    ASSERT_GT(good.occupiedSubCells(), 0u);
    const bvx::ValidationCounts base = validate(good);
    ASSERT_EQ(base.missed, 0u);
    ASSERT_EQ(base.spurious, 0u);
    const std::vector<glm::ivec3> occ = occupiedList(good);

    // Clear an occupied voxel that a triangle passes within h/2 of.
    bool cleared = false;
    for (std::size_t n = 0; n < occ.size() && !cleared; n += std::max<std::size_t>(1, occ.size() / 97)) {
        const glm::ivec3 v = occ[n];
        if (exactDistance(good, v.x, v.y, v.z) < 0.4) {
            bvx::Brickmap bad = good;
            setSubCell(bad, v.x, v.y, v.z, false);
            const bvx::ValidationCounts c = validate(bad);
            EXPECT_EQ(c.missed, 1u) << "cleared (" << v.x << "," << v.y << "," << v.z << ")";
            EXPECT_EQ(c.spurious, 0u);
            cleared = true;
        }
    }
    EXPECT_TRUE(cleared) << "no occupied voxel with d < 0.4 h found";

    // Set a voxel that is far from every triangle.
    const glm::ivec3 n = glm::ivec3(good.grid.dims * 4u);
    bool set = false;
    for (int k = 0; k < n.z && !set; k += 3)
        for (int j = 0; j < n.y && !set; j += 3)
            for (int i = 0; i < n.x && !set; i += 3) {
                if (good.subCellOccupied(std::uint32_t(i), std::uint32_t(j), std::uint32_t(k))) continue;
                if (exactDistance(good, i, j, k) < 2.0) continue;
                bvx::Brickmap bad = good;
                setSubCell(bad, i, j, k, true);
                const bvx::ValidationCounts c = validate(bad);
                EXPECT_EQ(c.spurious, 1u) << "set (" << i << "," << j << "," << k << ")";
                EXPECT_EQ(c.missed, 0u);
                set = true;
            }
    EXPECT_TRUE(set) << "no voxel farther than 2 h from the surface found";

    // Just outside the sandwich: a voxel at distance in (sqrt(3)/2 + tol, 1.2) h is spurious.
    bool nearSet = false;
    for (std::size_t m = 0; m < occ.size() && !nearSet; m += std::max<std::size_t>(1, occ.size() / 211)) {
        for (int axis = 0; axis < 3 && !nearSet; ++axis)
            for (int s : {-1, 1}) {
                glm::ivec3 v = occ[m];
                v[axis] += s;
                if (v[axis] < 0 || v[axis] >= n[axis]) continue;
                if (good.subCellOccupied(std::uint32_t(v.x), std::uint32_t(v.y), std::uint32_t(v.z))) continue;
                const double d = exactDistance(good, v.x, v.y, v.z);
                if (d < std::sqrt(3.0) / 2.0 + 0.05 || d > 1.2) continue;
                bvx::Brickmap bad = good;
                setSubCell(bad, v.x, v.y, v.z, true);
                EXPECT_EQ(validate(bad).spurious, 1u) << "set (" << v.x << "," << v.y << "," << v.z << "), d = " << d << " h";
                nearSet = true;
                break;
            }
    }
    EXPECT_TRUE(nearSet) << "no empty voxel with sqrt(3)/2 h < d < 1.2 h next to an occupied one found";
}

TEST(Vdb, CatchesErrorsSynthetic) {
    expectCatchesErrors(build(sceneOf(randomTriangles(21, 25, 2.0f)), bvx::GridSpec::fit(48)));
}

TEST(Vdb, CatchesErrorsOnModel) {
    const std::string path = bvxtest::asset("gltf/Suzanne/Suzanne.gltf");
    BVX_REQUIRE_ASSET(path);
    bvx::Result<bvx::Scene> scene = bvx::loadScene(path);
    ASSERT_TRUE(scene.isOk()) << scene.status().message();
    expectCatchesErrors(build(*scene, bvx::GridSpec::fit(64)));
}

// ---------------------------------------------------------------- sandwich on every model

enum class GridKind { Fit64, Fit160, NonCubic };
const char* kindName(GridKind k) {
    switch (k) {
        case GridKind::Fit64: return "fit64";
        case GridKind::Fit160: return "fit160";
        case GridKind::NonCubic: return "noncubic";
    }
    return "?";
}
void PrintTo(GridKind k, std::ostream* os) { *os << kindName(k); }

// A 12x7x9-cell grid over the model's bounds: x, y and z cover them, except that the grid starts
// (in y) halfway up the triangle with the largest y extent, so that triangle and its neighbours
// are clipped by the grid's lower face.
bvx::GridDesc nonCubicGrid(const bvx::Scene& scene) {
    const bvx::Bounds b = bvx::computeBounds(scene.views());
    const dvec3 lo(b.lo), hi(b.hi), ext = hi - lo, center = 0.5 * (lo + hi);
    double cutY = lo.y + 0.3 * ext.y, span = -1;
    for (const bvx::Mesh& m : scene.meshes)
        for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
            const float y0 = m.positions[m.indices[t]].y, y1 = m.positions[m.indices[t + 1]].y,
                        y2 = m.positions[m.indices[t + 2]].y;
            const double s = double(std::max({y0, y1, y2})) - double(std::min({y0, y1, y2}));
            if (s > span) {
                span = s;
                cutY = 0.5 * (double(std::max({y0, y1, y2})) + double(std::min({y0, y1, y2})));
            }
        }
    const double cell = std::max({ext.x / 11.5, (hi.y - cutY) / 6.5, ext.z / 8.5, 1e-3});
    bvx::GridDesc g{};
    g.dims = {12, 7, 9};
    g.cellSize = float(cell);
    g.origin = vec3(float(center.x - 6.0 * cell), float(cutY), float(center.z - 4.5 * cell));
    return g;
}

class VdbModels : public ::testing::TestWithParam<std::tuple<std::string, GridKind>> {};

TEST_P(VdbModels, Sandwich) {
    const auto [rel, kind] = GetParam();
    const std::string path = bvxtest::asset(rel);
    BVX_REQUIRE_ASSET(path);
    bvx::Result<bvx::Scene> scene = bvx::loadScene(path);
    ASSERT_TRUE(scene.isOk()) << scene.status().message();
    ASSERT_GT(scene->triangleCount(), 0u) << path;
    const std::vector<bvx::MeshView> views = scene->views();
    bvx::GridSpec spec;
    switch (kind) {
        case GridKind::Fit64: spec = bvx::GridSpec::fit(64); break;
        case GridKind::Fit160: spec = bvx::GridSpec::fit(160); break;
        case GridKind::NonCubic: spec = bvx::GridSpec::fixed(nonCubicGrid(*scene)); break;
    }
    auto builder = bvx::Builder::create({});
    ASSERT_TRUE(builder.isOk());
    bvx::Status s = (*builder)->build(views, spec);
    ASSERT_TRUE(s.isOk()) << s.message();
    const bvx::Brickmap& map = (*builder)->result();
    if (kind == GridKind::NonCubic) {
        EXPECT_GT((*builder)->stats().clippedTriangles, 0u) << path;
    }
    ASSERT_GT(map.occupiedSubCells(), 0u);
    const bvx::ValidationCounts c = validate(map);
    EXPECT_EQ(c.missed, 0u) << path;
    EXPECT_EQ(c.spurious, 0u) << path;
    EXPECT_GE(c.checked, map.occupiedSubCells());
}

std::string modelTestName(const ::testing::TestParamInfo<VdbModels::ParamType>& info) {
    std::string name;
    for (char ch : std::get<0>(info.param))
        if (std::isalnum(static_cast<unsigned char>(ch))) name += ch;
    return name + "_" + kindName(std::get<1>(info.param));
}

INSTANTIATE_TEST_SUITE_P(Vdb, VdbModels,
                         ::testing::Combine(::testing::ValuesIn(std::vector<std::string>(std::begin(kAllModels), std::end(kAllModels))),
                                            ::testing::Values(GridKind::Fit64, GridKind::Fit160, GridKind::NonCubic)),
                         modelTestName);

// ---------------------------------------------------------------- .vdb export

void expectRoundTrip(const bvx::Brickmap& map, const fs::path& file) {
    bvx::VdbExportOptions opts;
    opts.coarseCells = true;
    bvx::Status s = bvx::exportVdb(map, file.string(), opts);
    ASSERT_TRUE(s.isOk()) << s.message();
    ASSERT_TRUE(fs::exists(file));
    EXPECT_FALSE(fs::exists(file.string() + ".tmp"));

    const std::map<std::string, ReadGrid> grids = readGrids(file);
    ASSERT_TRUE(grids.count("occupancy")) << "no grid named occupancy";
    const ReadGrid& occ = grids.at("occupancy");
    EXPECT_EQ(occ.type, "bool");

    // Active voxels (all true) == occupied sub-cells, exactly.
    CoordSet expected;
    for (const glm::ivec3& v : occupiedList(map)) expected.insert({v.x, v.y, v.z});
    const CoordSet got(occ.voxels.begin(), occ.voxels.end());
    EXPECT_EQ(occ.activeVoxels, map.occupiedSubCells());
    EXPECT_EQ(occ.voxels.size(), map.occupiedSubCells());
    EXPECT_EQ(occ.falseVoxels, 0u);
    EXPECT_TRUE(got == expected);

    // Voxel (i,j,k) centers sit at the sub-cell centers.
    const bvx::GridDesc& g = map.grid;
    const double h = double(g.cellSize) / 4.0;
    const double tol = 1e-6 * (std::abs(double(g.origin.x)) + std::abs(double(g.origin.y)) + std::abs(double(g.origin.z)) +
                               4.0 * h * double(std::max({g.dims.x, g.dims.y, g.dims.z})));
    for (const glm::ivec3 c : {glm::ivec3(0, 0, 0), glm::ivec3(int(g.dims.x * 4 - 1), 3, int(g.dims.z * 2)),
                               glm::ivec3(5, int(g.dims.y * 4 - 1), 1)}) {
        const dvec3 w = occ.indexToWorld(dvec3(c));
        const dvec3 e = subCellCenter(g, c.x, c.y, c.z);
        EXPECT_NEAR(w.x, e.x, tol);
        EXPECT_NEAR(w.y, e.y, tol);
        EXPECT_NEAR(w.z, e.z, tol);
    }
    // Axis-aligned, voxel edge h.
    for (int a = 0; a < 3; ++a) {
        const dvec3 axis = occ.world[a + 1] - occ.world[0];
        for (int b = 0; b < 3; ++b) EXPECT_NEAR(axis[b], a == b ? h : 0.0, 1e-9 * h);
    }
    ASSERT_TRUE(occ.meta.count("brickvox_cell_size"));
    EXPECT_NEAR(std::stod(occ.meta.at("brickvox_cell_size")), double(g.cellSize), 1e-5 * double(g.cellSize));
    ASSERT_TRUE(occ.meta.count("brickvox_dims"));
    std::ostringstream dims;
    dims << "[" << g.dims.x << ", " << g.dims.y << ", " << g.dims.z << "]";
    EXPECT_EQ(occ.meta.at("brickvox_dims"), dims.str());

    // The coarse grid: one active voxel per brick, at the cell centers.
    ASSERT_TRUE(grids.count("cells")) << "no grid named cells";
    const ReadGrid& cells = grids.at("cells");
    EXPECT_EQ(cells.type, "bool");
    EXPECT_EQ(cells.activeVoxels, map.brickCount());
    EXPECT_EQ(cells.voxels.size(), map.brickCount());
    EXPECT_EQ(cells.falseVoxels, 0u);
    CoordSet brickCells;
    for (std::uint64_t c : map.brickCell)
        brickCells.insert({int(c % g.dims.x), int((c / g.dims.x) % g.dims.y), int(c / (g.dims.x * g.dims.y))});
    EXPECT_TRUE(CoordSet(cells.voxels.begin(), cells.voxels.end()) == brickCells);
    for (const glm::ivec3 c : {glm::ivec3(0), glm::ivec3(g.dims) - 1}) {
        const dvec3 w = cells.indexToWorld(dvec3(c));
        const dvec3 e = dvec3(g.origin) + double(g.cellSize) * (dvec3(c) + 0.5);
        EXPECT_NEAR(w.x, e.x, tol);
        EXPECT_NEAR(w.y, e.y, tol);
        EXPECT_NEAR(w.z, e.z, tol);
    }
}

TEST(Vdb, RoundTripSynthetic) {
    const TempDir dir;
    const bvx::Scene scene = sceneOf(randomTriangles(9, 40, 2.0f));
    expectRoundTrip(build(scene, bvx::GridSpec::fixed(gridDesc(vec3(-0.3f, 0.2f, -0.1f), 0.2f, {13, 7, 10}))),
                    dir / "synthetic.vdb");
}

TEST(Vdb, RoundTripOverwritesAndWithoutCells) {
    const TempDir dir;
    const fs::path file = dir / "twice.vdb";
    const bvx::Brickmap a = build(sceneOf(randomTriangles(1, 10, 1.0f)), bvx::GridSpec::fit(32));
    const bvx::Brickmap b = build(sceneOf(randomTriangles(2, 10, 1.0f)), bvx::GridSpec::fit(32));
    ASSERT_TRUE(bvx::exportVdb(a, file.string()).isOk());
    ASSERT_TRUE(bvx::exportVdb(b, file.string()).isOk());
    const std::map<std::string, ReadGrid> grids = readGrids(file);
    ASSERT_EQ(grids.size(), 1u);
    ASSERT_TRUE(grids.count("occupancy"));
    EXPECT_EQ(grids.at("occupancy").activeVoxels, b.occupiedSubCells());
    EXPECT_FALSE(grids.count("cells"));
}

TEST(Vdb, RoundTripEmpty) {
    const TempDir dir;
    const bvx::Brickmap map = build(sceneOf({}), bvx::GridSpec::fit(16));
    expectRoundTrip(map, dir / "empty.vdb");
}

TEST(Vdb, RoundTripModel) {
    const TempDir dir;
    const std::string path = bvxtest::asset("gltf/Suzanne/Suzanne.gltf");
    BVX_REQUIRE_ASSET(path);
    bvx::Result<bvx::Scene> scene = bvx::loadScene(path);
    ASSERT_TRUE(scene.isOk()) << scene.status().message();
    expectRoundTrip(build(*scene, bvx::GridSpec::fit(64)), dir / "suzanne.vdb");
}

TEST(Vdb, UnwritablePathFails) {
    const TempDir dir;
    const bvx::Brickmap map = build(sceneOf(randomTriangles(4, 10, 1.0f)), bvx::GridSpec::fit(16));
    const std::string bad = "/nonexistent_dir/x.vdb";
    bvx::Status s = bvx::exportVdb(map, bad);
    ASSERT_FALSE(s.isOk());
    EXPECT_EQ(s.code(), bvx::ErrorCode::IoError);
    EXPECT_NE(s.message().find(bad), std::string::npos) << s.message();
    EXPECT_FALSE(fs::exists(bad));
    EXPECT_FALSE(fs::exists(bad + ".tmp"));

    // A path that is a folder: the temporary file is written, the rename fails, nothing is left.
    const fs::path folder = dir / "a_folder.vdb";
    fs::create_directories(folder);
    s = bvx::exportVdb(map, folder.string());
    ASSERT_FALSE(s.isOk());
    EXPECT_EQ(s.code(), bvx::ErrorCode::IoError);
    EXPECT_NE(s.message().find(folder.string()), std::string::npos) << s.message();
    EXPECT_TRUE(fs::is_directory(folder));
    EXPECT_FALSE(fs::exists(folder.string() + ".tmp"));
}

}  // namespace
