// Automatic grids (GridSpec::autoSized, bvx::autoGrid): the size rule, the memory budget, and the
// list lengths it gives on every shared model (CPU backend; the GPU twin is in test_vulkan_build).
#include <cmath>

#include <gtest/gtest.h>

#include "assets.h"
#include "brickvox/builder.h"
#include "brickvox/grid.h"
#include "brickvox/io.h"

namespace {

bvx::Brickmap buildAuto(const bvx::Scene& scene, std::uint64_t budget, bvx::BuildStats& stats) {
    auto b = bvx::Builder::create({});
    EXPECT_TRUE(b);
    const auto views = scene.views();
    bvx::Status s = (*b)->build(views, bvx::GridSpec::autoSized(budget));
    EXPECT_TRUE(s) << s.message();
    stats = (*b)->stats();
    return (*b)->result();
}

// Mean triangles per occupied sub-cell list.
double meanListLength(const bvx::Brickmap& m) {
    const std::uint64_t occupied = m.occupiedSubCells();
    return occupied ? double(m.brickTris.size()) / double(occupied) : 0.0;
}

TEST(AutoGrid, HistogramBinsTheShortestAndLongestSquaredEdge) {
    bvx::EdgeHistogram h;
    // Edges 3 (9 = 1.125 * 2^3), 4 (16 = 2^4) and 5 (25 = 1.5625 * 2^4).
    h.add({0, 0, 0}, {3, 0, 0}, {0, 4, 0});
    EXPECT_EQ(h.total, 1u);
    EXPECT_EQ(h.shortest[127 + 3], 1u);
    EXPECT_EQ(h.longest[127 + 4], 1u);
    EXPECT_EQ(h.medianBin(), 127 + 3);
}

TEST(AutoGrid, SubCellIsHalfThePowerOfTwoBelowTheMedianShortestEdge) {
    // Squares of side 0.3 split into two triangles: shortest edge 0.3, L = 0.25, sub-cell 0.125.
    bvx::Mesh m;
    for (int i = 0; i < 10; ++i) {
        const float x = 0.3f * float(i);
        const std::uint32_t v = std::uint32_t(m.positions.size());
        m.positions.insert(m.positions.end(), {{x, 0, 0}, {x + 0.3f, 0, 0}, {x + 0.3f, 0.3f, 0}, {x, 0.3f, 0}});
        m.indices.insert(m.indices.end(), {v, v + 1, v + 2, v, v + 2, v + 3});
    }
    const bvx::MeshView view = m.view();
    const bvx::EdgeHistogram h = bvx::edgeHistogram({&view, 1});
    bvx::Bounds b = bvx::computeBounds({&view, 1});
    auto a = bvx::autoGrid(b, h, bvx::GridSpec::kDefaultMemoryBudget);
    ASSERT_TRUE(a) << a.status().message();
    EXPECT_EQ(a->medianEdge, 0.25f);
    EXPECT_EQ(a->subCellSize, 0.125f);
    EXPECT_EQ(a->doublings, 0u);
    EXPECT_EQ(a->frame.grid.cellSize, 0.5f);
    for (int i = 0; i < 3; ++i) {  // anchored at the origin: the origin is a multiple of the cell size
        const float k = a->frame.grid.origin[i] / a->frame.grid.cellSize;
        EXPECT_EQ(k, std::floor(k));
    }
    EXPECT_LE(a->estimateBytes, bvx::GridSpec::kDefaultMemoryBudget);
}

TEST(AutoGrid, EveryModelGetsShortListsUnderTheBudget) {
    for (const char* rel : kAllModels) {
        const std::string path = bvxtest::asset(rel);
        BVX_REQUIRE_ASSET(path);
        auto scene = bvx::loadScene(path);
        ASSERT_TRUE(scene) << scene.status().message();
        bvx::BuildStats st;
        const bvx::Brickmap m = buildAuto(*scene, bvx::GridSpec::kDefaultMemoryBudget, st);
        const double mean = meanListLength(m);
        EXPECT_TRUE(st.autoGrid.used) << rel;
        EXPECT_GE(mean, 1.0) << rel;
        EXPECT_LE(mean, 8.0) << rel;
        EXPECT_LE(st.bytes, st.autoGrid.estimateBytes) << rel << ": the estimate must not be below the real size";
        EXPECT_LE(st.autoGrid.estimateBytes, bvx::GridSpec::kDefaultMemoryBudget) << rel;
    }
}

TEST(AutoGrid, ATightBudgetDoublesTheCellAndIsKept) {
    const bvx::Scene scene = bvx::builtinScene();
    bvx::BuildStats wide, tight;
    buildAuto(scene, bvx::GridSpec::kDefaultMemoryBudget, wide);
    const std::uint64_t budget = std::uint64_t(24) << 20;
    buildAuto(scene, budget, tight);
    EXPECT_GT(tight.autoGrid.doublings, wide.autoGrid.doublings);
    EXPECT_GT(tight.autoGrid.subCellSize, wide.autoGrid.subCellSize);
    EXPECT_LE(tight.bytes, budget);
    EXPECT_LE(tight.autoGrid.estimateBytes, budget);
}

TEST(AutoGrid, AnImpossibleBudgetNamesIt) {
    const bvx::Scene scene = bvx::builtinScene();
    auto b = bvx::Builder::create({});
    ASSERT_TRUE(b);
    const auto views = scene.views();
    bvx::Status s = (*b)->build(views, bvx::GridSpec::autoSized(1000));
    ASSERT_FALSE(s);
    EXPECT_EQ(s.code(), bvx::ErrorCode::OutOfMemory);
    EXPECT_NE(s.message().find("memory budget of 1000 bytes"), std::string::npos) << s.message();
}

// Vertices near 1e38: no cell size places them, so the error says that and the range a grid
// holds, not that the budget is short (it used to: "raise the budget").
TEST(AutoGrid, ASceneNoGridCanHoldIsNamedAsSuch) {
    bvx::Mesh m;
    m.positions = {glm::vec3(1e38f), glm::vec3(1e38f, 1.1e38f, 1e38f), glm::vec3(1e38f, 1e38f, 1.1e38f)};
    m.indices = {0, 1, 2};
    auto b = bvx::Builder::create({});
    ASSERT_TRUE(b);
    const bvx::MeshView v = m.view();
    for (std::uint64_t budget : {bvx::GridSpec::kDefaultMemoryBudget, std::uint64_t(1) << 40}) {
        bvx::Status s = (*b)->build({&v, 1}, bvx::GridSpec::autoSized(budget));
        ASSERT_FALSE(s);
        EXPECT_EQ(s.code(), bvx::ErrorCode::InvalidArgument);
        EXPECT_NE(s.message().find("no grid can hold the scene (bounds (1e+38, 1e+38, 1e+38) to (1e+38, 1.1e+38, 1.1e+38))"),
                  std::string::npos) << s.message();
        EXPECT_NE(s.message().find("coordinates within +-2^92"), std::string::npos) << s.message();
        EXPECT_EQ(s.message().find("budget"), std::string::npos) << s.message();
    }
    bvx::Status f = (*b)->build({&v, 1}, bvx::GridSpec::fit(64));
    ASSERT_FALSE(f);
    EXPECT_NE(f.message().find("scene bounds are too large for a fitted grid"), std::string::npos) << f.message();
    // Far but placeable: only a budget too small is the budget's fault.
    for (auto& p : m.positions) p *= 1e-20f;
    bvx::Status small = (*b)->build({&v, 1}, bvx::GridSpec::autoSized(100));
    EXPECT_EQ(small.code(), bvx::ErrorCode::OutOfMemory) << small.message();
    EXPECT_TRUE((*b)->build({&v, 1}, bvx::GridSpec::autoSized())) << "1e18 is placeable";
}

TEST(AutoGrid, NoTrianglesGiveOneCell) {
    auto b = bvx::Builder::create({});
    ASSERT_TRUE(b);
    ASSERT_TRUE((*b)->build({}, bvx::GridSpec::autoSized()));
    EXPECT_EQ((*b)->result().grid.dims, glm::uvec3(1));
}

}  // namespace
