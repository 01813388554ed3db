// The CPU builder end to end: CSR lists hold every triangle in exactly the cells and sub-cells it
// overlaps, results are deterministic, and bad input gives clear errors or documented counts.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <thread>

#include "oracle.h"
#include "soup.h"
#include "brickvox/builder.h"
#include "brickvox/layout.h"
#include "core/raster.h"
#include "core/snap.h"

using namespace bvx;
using detail::i64;
using detail::IVec3;

namespace {
using bvxtest::Soup;

Soup randomSoup(unsigned seed, int n) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> p(0.0f, 10.0f), d(-1.0f, 1.0f);
    Soup s;
    for (int i = 0; i < n; ++i) {
        glm::vec3 a(p(rng), p(rng), p(rng));
        float scale = i % 50 == 0 ? 6.0f : 0.6f;
        s.pos.push_back(a);
        s.pos.push_back(a + scale * glm::vec3(d(rng), d(rng), d(rng)));
        s.pos.push_back(a + scale * glm::vec3(d(rng), d(rng), d(rng)));
    }
    return s;
}

std::unique_ptr<Builder> cpuBuilder(unsigned threads = 0) {
    auto b = Builder::create({Backend::Cpu, threads});
    EXPECT_TRUE(b.isOk());
    return std::move(b.value());
}

// CSR invariants, brick bookkeeping and the tree: every cell of the grid is looked up in the tree
// and compared with a dense index made from brickCell.
void checkStructure(const Brickmap& m) {
    const std::uint64_t cells = cellCount(m.grid);
    ASSERT_EQ(m.cellTriBegin.size(), m.brickCount() + 1);
    ASSERT_EQ(m.cellTriBegin.front(), 0u);
    ASSERT_EQ(m.cellTriBegin.back(), m.cellTris.size());
    ASSERT_EQ(m.brickMask.size(), m.brickCount());
    ASSERT_EQ(m.brickSubBegin.size(), m.brickCount() + 1);
    ASSERT_EQ(m.brickSubBegin.front(), 0u);
    ASSERT_EQ(m.brickSubBegin.back(), m.occupiedSubCells());
    ASSERT_EQ(m.subTriBegin.size(), m.occupiedSubCells() + 1);
    ASSERT_EQ(m.subTriBegin.back(), m.brickTris.size());
    ASSERT_TRUE(checkTopLevel(m).isOk()) << checkTopLevel(m).message();
    for (size_t b = 0; b < m.brickCount(); ++b)  // one offset per brick: the popcounts' prefixes
        ASSERT_EQ(m.brickSubBegin[b + 1] - m.brickSubBegin[b], std::uint32_t(std::popcount(m.brickMask[b])));
    for (size_t i = 0; i + 1 < m.subTriBegin.size(); ++i) ASSERT_LT(m.subTriBegin[i], m.subTriBegin[i + 1]) << "an empty occupied list";
    const std::uint32_t levels = layout::bvxTreeLevels(m.grid.dims);
    std::vector<std::uint32_t> dense(cells, kEmpty);
    for (size_t b = 0; b < m.brickCount(); ++b) {
        ASSERT_LT(m.brickCell[b], cells);
        ASSERT_EQ(dense[m.brickCell[b]], kEmpty) << "two bricks for one cell";
        dense[m.brickCell[b]] = std::uint32_t(b);
        ASSERT_LT(m.cellTriBegin[b], m.cellTriBegin[b + 1]) << "a brick without triangles";
        for (auto e = m.cellTriBegin[b] + 1; e < m.cellTriBegin[b + 1]; ++e) ASSERT_LT(m.cellTris[e - 1], m.cellTris[e]);
        if (b > 0) {  // bricks in key order
            auto key = [&](std::uint64_t c) { return layout::bvxCellKey(cellCoord(m.grid, c), m.grid.dims, levels); };
            ASSERT_LT(key(m.brickCell[b - 1]), key(m.brickCell[b]));
        }
    }
    for (std::uint32_t z = 0; z < m.grid.dims.z; ++z)
        for (std::uint32_t y = 0; y < m.grid.dims.y; ++y)
            for (std::uint32_t x = 0; x < m.grid.dims.x; ++x)
                ASSERT_EQ(m.findBrick(x, y, z), dense[cellIndex64(m.grid, x, y, z)]) << x << "," << y << "," << z;
    EXPECT_EQ(m.findBrick(m.grid.dims.x, 0, 0), kEmpty);
    for (size_t b = 0; b < m.brickCount(); ++b) {
        ASSERT_NE(m.brickMask[b], 0u) << "an occupied cell has an empty brick";
        for (std::uint32_t s = 0; s < kBrickCells; ++s) {
            const auto list = m.subCellList(b, s);
            const auto lo = list.first, hi = list.last;
            ASSERT_EQ((m.brickMask[b] >> s & 1) != 0, hi > lo);
            for (auto e = lo + 1; e < hi; ++e) ASSERT_LT(m.brickTris[e - 1], m.brickTris[e]);
        }
    }
}

bool sameMap(const Brickmap& a, const Brickmap& b) {
    return a.topNodes == b.topNodes && a.nodes == b.nodes && a.cellTriBegin == b.cellTriBegin && a.cellTris == b.cellTris &&
           a.brickCell == b.brickCell && a.brickMask == b.brickMask && a.brickSubBegin == b.brickSubBegin && a.subTriBegin == b.subTriBegin &&
           a.brickTris == b.brickTris;
}
}  // namespace

// Every triangle is listed in exactly the cells and sub-cells whose grown box it overlaps
// (exact test over the whole grid), and nowhere else.
// Per triangle, the cells (index as cellIndex64) and sub-cells (x + sx * (y + sy * z)) listing it.
struct ListsOf {
    std::vector<std::set<std::uint64_t>> cells, subs;
};
ListsOf listsOf(const Brickmap& m) {
    ListsOf l{std::vector<std::set<std::uint64_t>>(m.triangles.size()), std::vector<std::set<std::uint64_t>>(m.triangles.size())};
    for (std::uint64_t b = 0; b < m.brickCount(); ++b)
        for (auto e = m.cellTriBegin[b]; e < m.cellTriBegin[b + 1]; ++e) l.cells[m.cellTris[e]].insert(m.brickCell[b]);
    const glm::uvec3 sd = m.grid.dims * kBrickDim;
    for (size_t br = 0; br < m.brickCount(); ++br) {
        const std::uint64_t c = m.brickCell[br];
        const glm::uvec3 cc(c % m.grid.dims.x, (c / m.grid.dims.x) % m.grid.dims.y, c / (m.grid.dims.x * m.grid.dims.y));
        for (std::uint32_t sidx = 0; sidx < kBrickCells; ++sidx) {
            const glm::uvec3 sc = cc * kBrickDim + layout::bvxSubCoord(sidx);
            const auto list = m.subCellList(br, sidx);
            for (auto e = list.first; e < list.last; ++e)
                l.subs[m.brickTris[e]].insert(sc.x + std::uint64_t(sd.x) * (sc.y + std::uint64_t(sd.y) * sc.z));
        }
    }
    return l;
}

TEST(Build, ListsHoldExactlyTheOverlappedCells) {
    Soup s = randomSoup(1, 400);
    MeshView v = s.view();
    auto b = cpuBuilder();
    ASSERT_TRUE(b->build({&v, 1}, GridSpec::fit(48)).isOk());
    const Brickmap& m = b->result();
    checkStructure(m);
    const ListsOf lists = listsOf(m);
    const auto& cellsOf = lists.cells;
    const auto& subsOf = lists.subs;
    const glm::uvec3 sd = m.grid.dims * kBrickDim;
    const auto sp = detail::snapParams(m.grid);
    for (size_t t = 0; t < m.triangles.size(); ++t) {
        const TriRecord& r = m.triangles[t];
        glm::vec3 p[3] = {r.v0, r.v1, r.v2};
        // v0 + e1 may round differently from the input vertex: use the input instead.
        p[1] = s.pos[3 * r.primId + 1];
        p[2] = s.pos[3 * r.primId + 2];
        std::vector<detail::SnappedTri> pieces;
        detail::snapTriangle(sp, p, pieces);
        ASSERT_EQ(pieces.size(), 1u);
        std::set<std::uint64_t> cells, subs;
        for (std::uint32_t z = 0; z < m.grid.dims.z; ++z)
            for (std::uint32_t y = 0; y < m.grid.dims.y; ++y)
                for (std::uint32_t x = 0; x < m.grid.dims.x; ++x)
                    if (detail::overlapsExact(pieces[0], detail::cellBox({x, y, z}, 4 * layout::BVX_LATTICE)))
                        cells.insert(cellIndex64(m.grid, x, y, z));
        ASSERT_EQ(cells, cellsOf[t]) << "triangle " << t;
        for (std::uint64_t c : cells) {
            const IVec3 cc{i64(c % m.grid.dims.x), i64((c / m.grid.dims.x) % m.grid.dims.y), i64(c / (m.grid.dims.x * m.grid.dims.y))};
            for (i64 z = 4 * cc[2]; z < 4 * cc[2] + 4; ++z)
                for (i64 y = 4 * cc[1]; y < 4 * cc[1] + 4; ++y)
                    for (i64 x = 4 * cc[0]; x < 4 * cc[0] + 4; ++x)
                        if (detail::overlapsExact(pieces[0], detail::cellBox({x, y, z}, layout::BVX_LATTICE)))
                            subs.insert(std::uint64_t(x) + sd.x * (std::uint64_t(y) + std::uint64_t(sd.y) * z));
        }
        ASSERT_EQ(subs, subsOf[t]) << "triangle " << t;
    }
}

// The same lists against an oracle that shares no code with the build: the float triangle in double
// precision, clipped to each box (tests/oracle.h). Every cell and sub-cell the triangle meets is
// listed (boxes shrunk by 1e-6 sub-cell, off the ties), and every listed one lies within 1% of a
// sub-cell of it (the snap moves a vertex by at most half a lattice unit, 1/512 of a sub-cell, and
// the margin adds one unit). Soups of small, large and sliver triangles, two grids.
TEST(Build, ListsSandwichTheFloatTriangles) {
    for (int round = 0; round < 2; ++round) {
        Soup s = randomSoup(7 + unsigned(round), 300);
        for (int i = 0; i < 30; ++i) {  // slivers: a vertex near the opposite edge's line
            const glm::vec3 a = s.pos[3 * i], b = s.pos[3 * i + 1];
            s.pos.insert(s.pos.end(), {a, b, 0.5f * (a + b) + glm::vec3(1e-4f, 0.0f, -1e-4f)});
        }
        MeshView v = s.view();
        auto builder = cpuBuilder();
        ASSERT_TRUE(builder->build({&v, 1}, round == 0 ? GridSpec::fit(48) : GridSpec::fit(23)).isOk());
        const Brickmap& m = builder->result();
        ASSERT_EQ(m.triangles.size(), s.pos.size() / 3);
        const ListsOf lists = listsOf(m);
        const double sub = double(m.grid.cellSize) / kBrickDim;  // world units per sub-cell
        const std::int64_t sd[3] = {std::int64_t(m.grid.dims.x) * kBrickDim, std::int64_t(m.grid.dims.y) * kBrickDim,
                                    std::int64_t(m.grid.dims.z) * kBrickDim};
        std::uint64_t listed = 0;
        for (std::size_t t = 0; t < m.triangles.size(); ++t) {
            const std::uint32_t prim = m.triangles[t].primId;
            bvxtest::D3 d[3];  // the input triangle in sub-cell units, relative to the grid origin
            for (int k = 0; k < 3; ++k)
                for (int i = 0; i < 3; ++i) d[k][i] = (double(s.pos[3 * prim + k][i]) - double(m.grid.origin[i])) / sub;
            std::int64_t lo[3], hi[3];
            for (int i = 0; i < 3; ++i) {
                lo[i] = std::max<std::int64_t>(0, std::int64_t(std::floor(std::min({d[0][i], d[1][i], d[2][i]}))) - 1);
                hi[i] = std::min<std::int64_t>(sd[i] - 1, std::int64_t(std::floor(std::max({d[0][i], d[1][i], d[2][i]}))) + 1);
            }
            auto meets = [&](const double blo[3], double size, double grow) {
                const bvxtest::D3 a{blo[0] - grow, blo[1] - grow, blo[2] - grow}, b{blo[0] + size + grow, blo[1] + size + grow, blo[2] + size + grow};
                return bvxtest::clipOverlaps(d, a, b);
            };
            // Sub-cells.
            for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
                for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
                    for (std::int64_t x = lo[0]; x <= hi[0]; ++x) {
                        const double blo[3] = {double(x), double(y), double(z)};
                        const bool isListed = lists.subs[t].count(std::uint64_t(x + sd[0] * (y + sd[1] * z))) > 0;
                        listed += isListed;
                        if (meets(blo, 1.0, -1e-6)) ASSERT_TRUE(isListed) << "sub-cell missed, triangle " << t;
                        if (isListed) ASSERT_TRUE(meets(blo, 1.0, 0.01)) << "sub-cell over-filled, triangle " << t;
                    }
            // No sub-cell outside the triangle's bounds (+1) is listed.
            std::uint64_t inBounds = 0;
            for (std::uint64_t id : lists.subs[t]) {
                const std::int64_t x = std::int64_t(id % std::uint64_t(sd[0])), y = std::int64_t(id / std::uint64_t(sd[0]) % std::uint64_t(sd[1])),
                                   z = std::int64_t(id / std::uint64_t(sd[0] * sd[1]));
                inBounds += x >= lo[0] && x <= hi[0] && y >= lo[1] && y <= hi[1] && z >= lo[2] && z <= hi[2];
            }
            ASSERT_EQ(inBounds, lists.subs[t].size()) << "a sub-cell far from triangle " << t;
            // Cells: listed iff one of its sub-cells is (the brick holds the union), checked by the
            // oracle on the whole cell box.
            for (std::uint64_t c : lists.cells[t]) {
                const glm::uvec3 cc = cellCoord(m.grid, std::uint32_t(c));
                const double blo[3] = {double(cc.x * kBrickDim), double(cc.y * kBrickDim), double(cc.z * kBrickDim)};
                ASSERT_TRUE(meets(blo, double(kBrickDim), 0.01)) << "cell over-filled, triangle " << t;
            }
            for (std::int64_t z = lo[2] / kBrickDim; z <= hi[2] / kBrickDim; ++z)
                for (std::int64_t y = lo[1] / kBrickDim; y <= hi[1] / kBrickDim; ++y)
                    for (std::int64_t x = lo[0] / kBrickDim; x <= hi[0] / kBrickDim; ++x) {
                        const double blo[3] = {double(x * kBrickDim), double(y * kBrickDim), double(z * kBrickDim)};
                        if (meets(blo, double(kBrickDim), -1e-6))
                            ASSERT_TRUE(lists.cells[t].count(cellIndex64(m.grid, std::uint32_t(x), std::uint32_t(y), std::uint32_t(z))))
                                << "cell missed, triangle " << t;
                    }
        }
        EXPECT_GT(listed, 5 * m.triangles.size()) << "too few listed sub-cells to mean anything";
    }
}

TEST(Build, DeterministicAcrossRunsAndThreadCounts) {
    Soup s = randomSoup(2, 3000);
    MeshView v = s.view();
    auto one = cpuBuilder(1), two = cpuBuilder(2), many = cpuBuilder(7);
    for (auto* b : {one.get(), two.get(), many.get()}) ASSERT_TRUE(b->build({&v, 1}, GridSpec::fit(128)).isOk());
    EXPECT_TRUE(sameMap(one->result(), two->result()));
    EXPECT_TRUE(sameMap(one->result(), many->result()));
    ASSERT_TRUE(two->build({&v, 1}, GridSpec::fit(128)).isOk());
    EXPECT_TRUE(sameMap(one->result(), two->result()));
    EXPECT_GT(one->stats().bricks, 100u);
}

// The headers' thread-safety contract: distinct builders may run on distinct threads at once,
// each with its own worker threads, and read the same input meshes (run under TSan too).
TEST(Build, DistinctBuildersOnDistinctThreads) {
    Soup s = randomSoup(3, 2000);
    const MeshView v = s.view();
    auto reference = cpuBuilder(1);
    ASSERT_TRUE(reference->build({&v, 1}, GridSpec::fit(96)).isOk());
    constexpr int kThreads = 3;
    std::vector<std::unique_ptr<Builder>> builders;
    for (int t = 0; t < kThreads; ++t) builders.push_back(cpuBuilder(2));
    std::vector<Status> status(kThreads);
    std::vector<std::thread> pool;
    for (int t = 0; t < kThreads; ++t)
        pool.emplace_back([&, t] {
            for (int frame = 0; frame < 2 && status[t].isOk(); ++frame) status[t] = builders[t]->build({&v, 1}, GridSpec::fit(96));
        });
    for (auto& th : pool) th.join();
    for (int t = 0; t < kThreads; ++t) {
        ASSERT_TRUE(status[t].isOk()) << t << ": " << status[t].message();
        EXPECT_TRUE(sameMap(reference->result(), builders[t]->result())) << t;
    }
}

TEST(Build, ZeroTrianglesIsAValidEmptyResult) {
    auto b = cpuBuilder();
    ASSERT_TRUE(b->build({}, GridSpec::fit(64)).isOk());
    checkStructure(b->result());
    EXPECT_EQ(b->stats().bricks, 0u);
    EXPECT_EQ(b->result().cellTris.size(), 0u);
    GridDesc g{{0, 0, 0}, 1.0f, {3, 2, 5}, 0};
    ASSERT_TRUE(b->build({}, GridSpec::fixed(g)).isOk());
    EXPECT_EQ(b->result().topNodes.size(), 2u);  // 3x2x5 cells: 1x1x2 top cells of 4^3 cells
    checkStructure(b->result());
}

TEST(Build, NonFiniteTrianglesAreRejectedAndCounted) {
    Soup s = randomSoup(3, 200);
    MeshView clean = s.view();
    auto ref = cpuBuilder();
    GridDesc g{{-1, -1, -1}, 0.5f, {24, 24, 24}, 0};
    ASSERT_TRUE(ref->build({&clean, 1}, GridSpec::fixed(g)).isOk());
    Soup bad = s;
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    bad.pos.insert(bad.pos.end(), {{nan, 0, 0}, {1, 1, 1}, {2, 2, 2}, {0, 0, 0}, {inf, 1, 1}, {1, 2, 3}, {0, 0, -inf}, {1, 1, 1}, {2, 2, 2}});
    MeshView v = bad.view();
    auto b = cpuBuilder();
    ASSERT_TRUE(b->build({&v, 1}, GridSpec::fixed(g)).isOk());
    EXPECT_EQ(b->stats().rejectedTriangles, 3u);
    EXPECT_EQ(b->stats().acceptedTriangles, 200u);
    EXPECT_TRUE(sameMap(ref->result(), b->result()));
    // A fitted grid ignores the non-finite vertices too.
    ASSERT_TRUE(b->build({&v, 1}, GridSpec::fit(64)).isOk());
    EXPECT_TRUE(std::isfinite(b->result().grid.cellSize));
}

TEST(Build, DegenerateTrianglesAreVoxelizedAsSegmentsAndPoints) {
    GridDesc g{{0, 0, 0}, 1.0f, {4, 4, 4}, 0};
    // A segment along the diagonal through sub-cell centers, and a point in sub-cell (5, 6, 7).
    Soup s;
    s.pos = {{0.1f, 0.1f, 0.1f}, {3.9f, 3.9f, 3.9f}, {3.9f, 3.9f, 3.9f}, {1.375f, 1.625f, 1.875f}, {1.375f, 1.625f, 1.875f}, {1.375f, 1.625f, 1.875f}};
    MeshView v = s.view();
    auto b = cpuBuilder();
    ASSERT_TRUE(b->build({&v, 1}, GridSpec::fixed(g)).isOk());
    const Brickmap& m = b->result();
    for (std::uint32_t i = 0; i < 16; ++i) EXPECT_TRUE(m.subCellOccupied(i, i, i)) << i;
    EXPECT_TRUE(m.subCellOccupied(5, 6, 7));
    EXPECT_FALSE(m.subCellOccupied(0, 15, 0));
    EXPECT_EQ(b->stats().outsideTriangles, 0u);
}

TEST(Build, IndexOutOfRangeFailsAndKeepsThePreviousResult) {
    Soup s = randomSoup(4, 50);
    MeshView ok = s.view();
    auto b = cpuBuilder();
    ASSERT_TRUE(b->build({&ok, 1}, GridSpec::fit(32)).isOk());
    const Brickmap before = b->result();
    std::vector<std::uint32_t> idx = {0, 1, 2, 3, 4, 999};
    MeshView bad = ok;
    bad.indices = idx.data();
    bad.indexType = IndexType::U32;
    bad.triangleCount = 2;
    Status st = b->build({&bad, 1}, GridSpec::fit(32));
    ASSERT_FALSE(st.isOk());
    EXPECT_NE(st.message().find("triangle 1"), std::string::npos) << st.message();
    EXPECT_NE(st.message().find("index 999"), std::string::npos) << st.message();
    EXPECT_TRUE(sameMap(before, b->result()));
}

TEST(Build, BadResolutionAndGridAreClearErrors) {
    Soup s = randomSoup(5, 10);
    MeshView v = s.view();
    auto b = cpuBuilder();
    for (std::uint32_t r : {0u, 3u, 4096u, 1000000000u}) {
        Status st = b->build({&v, 1}, GridSpec::fit(r));
        ASSERT_FALSE(st.isOk()) << r;
        EXPECT_NE(st.message().find("resolution " + std::to_string(r)), std::string::npos) << st.message();
    }
    GridDesc huge{{0, 0, 0}, 1.0f, {100000, 100000, 100000}, 0};
    EXPECT_FALSE(b->build({&v, 1}, GridSpec::fixed(huge)).isOk());
    // Up to 16384 cells per axis, whatever the box's cell keys (64-bit); past 512 per axis only with
    // an exact snap (a power-of-two cell size anchored at the world origin).
    GridDesc big{{0, 0, 0}, 1.0f, {16384, 64, 64}, 0};  // 2^26 keys
    GridDesc over{{0, 0, 0}, 1.0f, {16385, 4, 4}, 0};
    GridDesc manyKeys{{0, 0, 0}, 1.0f, {16384, 16384, 64}, 0};  // 2^36 keys
    EXPECT_TRUE(validateGrid(big).isOk());
    EXPECT_FALSE(validateGrid(over).isOk());
    EXPECT_TRUE(validateGrid(manyKeys).isOk()) << validateGrid(manyKeys).message();
    EXPECT_TRUE(validateGrid(GridDesc{{0, 0, 0}, 1.0f, {16384, 16384, 16384}, 0}).isOk());  // 2^42 keys
    GridDesc tiny{{0, 0, 0}, 1e-20f, {4, 4, 4}, 0}, vast{{0, 0, 0}, 1e30f, {4, 4, 4}, 0};
    EXPECT_NE(validateGrid(tiny).message().find("cellSize 1e-20 is too small"), std::string::npos) << validateGrid(tiny).message();
    EXPECT_NE(validateGrid(vast).message().find("cellSize 1e+30 is too large"), std::string::npos) << validateGrid(vast).message();
    EXPECT_TRUE(checkSnapRange(big, big.origin).isOk());
    GridDesc inexact = big;
    inexact.cellSize = 0.3f;
    Status snap = checkSnapRange(inexact, inexact.origin);
    EXPECT_NE(snap.message().find("power of two"), std::string::npos) << snap.message();
    EXPECT_FALSE(checkSnapRange(big, glm::vec3(0.5f, 0, 0)).isOk());  // off the world origin
    EXPECT_FALSE(b->build({&v, 1}, GridSpec::fixed(inexact)).isOk());
    inexact.dims = {512, 64, 64};
    EXPECT_TRUE(checkSnapRange(inexact, inexact.origin).isOk());
    GridDesc zero{{0, 0, 0}, 0.0f, {4, 4, 4}, 0};
    EXPECT_FALSE(b->build({&v, 1}, GridSpec::fixed(zero)).isOk());
    GridDesc nanOrigin{{std::nanf(""), 0, 0}, 1.0f, {4, 4, 4}, 0};
    EXPECT_FALSE(b->build({&v, 1}, GridSpec::fixed(nanOrigin)).isOk());
}

// Large grids: a triangle piece longer than 4096 sub-cells is an error naming it (its plane test
// would overflow int64), and the previous result stays; shorter ones build.
TEST(Build, APieceOfMoreThan4096SubCellsIsAnError) {
    auto b = cpuBuilder();
    const float h = 0.0078125f;  // 2^-7: sub-cells of an exact-snap grid (cells of 2^-5, anchor 0)
    Soup fits, tooLong;
    fits.pos = {{0, 0, 0}, {4000 * h, 0, 0}, {0, 8 * h, 0}};
    tooLong.pos = {{0, 0, 0}, {5000 * h, 0, 0}, {0, 8 * h, 0}};
    MeshView vf = fits.view(), vt = tooLong.view();
    ASSERT_TRUE(b->build({&vf, 1}, GridSpec::anchoredAt(4 * h)).isOk());
    const Brickmap before = b->result();
    EXPECT_GT(before.grid.dims.x, 512u);
    Status st = b->build({&vt, 1}, GridSpec::anchoredAt(4 * h));
    ASSERT_FALSE(st.isOk());
    EXPECT_NE(st.message().find("mesh 0 triangle 0 spans"), std::string::npos) << st.message();
    EXPECT_NE(st.message().find("at most 4096"), std::string::npos) << st.message();
    EXPECT_TRUE(sameMap(before, b->result()));
}

TEST(Build, PartlyAndWhollyOutsideTriangles) {
    GridDesc g{{0, 0, 0}, 1.0f, {4, 4, 4}, 0};
    Soup s;
    s.pos = {// wholly outside
             {10, 10, 10}, {11, 10, 10}, {10, 11, 10},
             // partly outside: a big floor at z = 2 reaching 1e5 units past the grid
             {-1e5f, -1e5f, 2.0f}, {1e5f, -1e5f, 2.0f}, {0.0f, 1e5f, 2.0f}};
    MeshView v = s.view();
    auto b = cpuBuilder();
    ASSERT_TRUE(b->build({&v, 1}, GridSpec::fixed(g)).isOk());
    EXPECT_EQ(b->stats().outsideTriangles, 1u);
    EXPECT_EQ(b->stats().clippedTriangles, 1u);
    EXPECT_EQ(b->stats().acceptedTriangles, 2u);
    // z = 2 is a cell face: cells z = 1 and z = 2 on both sides, every x,y; sub-cells z = 7, 8.
    EXPECT_EQ(b->stats().occupiedCells, 4u * 4u * 2u);
    EXPECT_EQ(b->stats().occupiedSubCells, 16u * 16u * 2u);
    for (std::uint32_t x = 0; x < 16; ++x) EXPECT_TRUE(b->result().subCellOccupied(x, 15 - x, 8));
}

TEST(Build, StridedAndIndexedInputs) {
    // Interleaved vertex records (position + normal) and 16-bit indices with a padded stride.
    struct Vertex {
        float p[3];
        float n[3];
    };
    std::vector<Vertex> verts = {{{0, 0, 0}, {}}, {{1, 0, 0}, {}}, {{0, 1, 0}, {}}, {{0, 0, 1}, {}}};
    std::vector<std::uint16_t> idx = {0, 1, 2, 0xBEEF, 0, 2, 3, 0xBEEF};
    MeshView v;
    v.positions = verts.data();
    v.positionStride = sizeof(Vertex);
    v.vertexCount = verts.size();
    v.indices = idx.data();
    v.indexType = IndexType::U16;
    v.indexStride = 8;
    v.triangleCount = 2;
    Soup flat;
    flat.pos = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    MeshView f = flat.view();
    GridDesc g{{-0.5f, -0.5f, -0.5f}, 0.5f, {4, 4, 4}, 0};
    auto a = cpuBuilder(), b = cpuBuilder();
    ASSERT_TRUE(a->build({&v, 1}, GridSpec::fixed(g)).isOk());
    ASSERT_TRUE(b->build({&f, 1}, GridSpec::fixed(g)).isOk());
    EXPECT_TRUE(sameMap(a->result(), b->result()));
    EXPECT_GT(a->stats().occupiedSubCells, 0u);
    MeshView badStride = v;
    badStride.positionStride = 4;
    EXPECT_FALSE(a->build({&badStride, 1}, GridSpec::fixed(g)).isOk());
}

TEST(Build, FittedGridCoversTheBoundsWithPadding) {
    Soup s = randomSoup(6, 100);
    MeshView v = s.view();
    const Bounds bb = computeBounds({&v, 1});
    auto g = fitGrid(bb, 256);
    ASSERT_TRUE(g.isOk());
    const float h = g->cellSize / 4;
    for (int i = 0; i < 3; ++i) {
        EXPECT_LE(g->origin[i], bb.lo[i] - 0.49f * h);
        EXPECT_GE(g->origin[i] + g->dims[i] * g->cellSize, bb.hi[i] + 0.49f * h);
    }
    EXPECT_EQ(std::max({g->dims.x, g->dims.y, g->dims.z}), 64u);
}
