// The CPU builder's static layer (MeshView::staticRevision): static meshes voxelized once, the others
// each frame and merged in. Every frame must equal a full build of the same triangles, buffer for
// buffer; moving, adding and removing a static mesh makes the layer again.
#include <cmath>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "brickmap_compare.h"
#include "brickvox/builder.h"
#include "brickvox/dynamic_scene.h"
#include "brickvox/io.h"
#include "soup.h"

using namespace bvx;
using bvxtest::Soup;

namespace {

// A box of 12 triangles.
Soup box(glm::vec3 lo, glm::vec3 hi) {
    const glm::vec3 c[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
                            {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
    const int f[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                          {3, 6, 2}, {3, 7, 6}, {0, 4, 7}, {0, 7, 3}, {1, 2, 6}, {1, 6, 5}};
    Soup s;
    for (const auto& t : f)
        for (int k : t) s.pos.push_back(c[k]);
    return s;
}

// Moving "characters": tilted boxes that walk and turn with the frame (including across the static
// boxes, so that their cells are shared with static ones).
Soup walker(int i, int frame) {
    const float a = 0.07f * float(frame) + float(i);
    const glm::vec3 at(4.0f * std::cos(a + float(i)), 0.3f + 0.1f * float(i), 4.0f * std::sin(1.3f * a));
    Soup s = box(at - glm::vec3(0.3f, 0.3f, 0.2f), at + glm::vec3(0.3f, 0.9f, 0.2f));
    for (glm::vec3& p : s.pos) p += 0.05f * glm::vec3(std::sin(p.y * 3.0f + a), 0.0f, std::cos(p.x * 2.0f - a));
    return s;
}

struct Frame {
    std::vector<Soup> statics, dynamics;
};

// The views of `f`, static ones marked with `revision` (0: all dynamic), in an interleaved order:
// dynamic, static, static, dynamic, ... so that the static triangles' frame indices are not a prefix.
std::vector<MeshView> views(const Frame& f, std::uint64_t revision) {
    std::vector<MeshView> v;
    std::size_t s = 0, d = 0;
    for (std::uint32_t id = 0; s < f.statics.size() || d < f.dynamics.size(); ++id) {
        const bool takeStatic = d >= f.dynamics.size() || (s < f.statics.size() && id % 3 != 0);
        MeshView m = takeStatic ? f.statics[s++].view() : f.dynamics[d++].view();
        m.meshId = id;
        m.staticRevision = takeStatic ? revision : 0;
        v.push_back(m);
    }
    return v;
}

Frame level(int walkers, int frame) {
    Frame f;
    f.statics.push_back(box({-6, -0.2f, -6}, {6, 0, 6}));  // the ground
    for (int i = 0; i < 9; ++i) {
        const float x = -4.0f + 4.0f * float(i % 3), z = -4.0f + 4.0f * float(i / 3);
        f.statics.push_back(box({x - 0.5f, 0, z - 0.7f}, {x + 0.5f, 1.0f + 0.3f * float(i), z + 0.7f}));
    }
    const Scene b = builtinScene();  // a detailed static mesh too
    for (const Mesh& m : b.meshes) {
        Soup s;
        for (std::size_t t = 0; t < m.indices.size(); ++t) s.pos.push_back(0.3f * m.positions[m.indices[t]] + glm::vec3(1, 0.5f, 1));
        f.statics.push_back(std::move(s));
    }
    for (int i = 0; i < walkers; ++i) f.dynamics.push_back(walker(i, frame));
    return f;
}

std::unique_ptr<Builder> cpuBuilder() {
    auto b = Builder::create(BuilderDesc{});
    EXPECT_TRUE(b) << b.status().message();
    return b ? std::move(*b) : nullptr;
}

void expectSame(Builder& layered, Builder& full, const std::vector<MeshView>& marked, const std::vector<MeshView>& plain,
                const GridSpec& spec, const std::string& what) {
    Status a = layered.build(marked, spec), b = full.build(plain, spec);
    ASSERT_TRUE(a.isOk()) << what << ": " << a.message();
    ASSERT_TRUE(b.isOk()) << what << ": " << b.message();
    EXPECT_EQ(bvxtest::firstDifference(layered.result(), full.result()), "") << what;
    EXPECT_EQ(std::memcmp(&layered.result().grid, &full.result().grid, sizeof(GridDesc)), 0) << what;
    EXPECT_EQ(layered.stats().outsideTriangles, full.stats().outsideTriangles) << what;
    EXPECT_EQ(layered.stats().clippedTriangles, full.stats().clippedTriangles) << what;
}

}  // namespace

// 100 frames of walkers over a static level, on an anchored, an automatic, a fitted and a fixed grid
// (a fixed one that clips the level): equal to a full build at every frame; the layer is made once
// where the grid stays the same.
TEST(StaticLayer, EqualsAFullBuildEveryFrame) {
    const GridSpec specs[] = {GridSpec::anchoredAt(0.125f), GridSpec::autoSized(), GridSpec::fit(256),
                              GridSpec::fixed(GridDesc{{-5, -1, -5}, 0.25f, {36, 12, 40}, 0})};
    for (const GridSpec& spec : specs) {
        auto layered = cpuBuilder(), full = cpuBuilder();
        ASSERT_TRUE(layered && full);
        int made = 0;
        Frame f = level(6, 0);  // the static meshes stay where they are (their views unchanged)
        for (int frame = 0; frame < 100; ++frame) {
            for (int i = 0; i < 6; ++i) f.dynamics[std::size_t(i)] = walker(i, frame);
            const std::string what = "spec " + std::to_string(&spec - specs) + " frame " + std::to_string(frame);
            expectSame(*layered, *full, views(f, 1), views(f, 0), spec, what);
            if (HasFatalFailure() || HasFailure()) return;
            made += layered->stats().staticLayerBuilt;
            EXPECT_GT(layered->stats().staticTriangles, 0u);
        }
        if (!spec.fitted) {
            EXPECT_EQ(made, 1) << "spec " << (&spec - specs) << ": the grid stayed the same";
        }
    }
}

// A static mesh moved (new revision), added and removed: the layer is made again and the frames stay
// equal to full builds; an unchanged frame after each keeps it.
TEST(StaticLayer, MovingAddingAndRemovingAStaticMeshRebuildsIt) {
    auto layered = cpuBuilder(), full = cpuBuilder();
    ASSERT_TRUE(layered && full);
    const GridSpec spec = GridSpec::anchoredAt(0.125f);
    Frame f = level(4, 0);
    std::uint64_t revision = 1;
    auto step = [&](const std::string& what, bool expectMade) {
        expectSame(*layered, *full, views(f, revision), views(f, 0), spec, what);
        EXPECT_EQ(layered->stats().staticLayerBuilt, expectMade) << what;
        expectSame(*layered, *full, views(f, revision), views(f, 0), spec, what + ", again");
        EXPECT_FALSE(layered->stats().staticLayerBuilt) << what << ", again";
    };
    step("first", true);
    for (glm::vec3& p : f.statics[3].pos) p += glm::vec3(0.3f, 0.0f, -0.2f);  // moved: a new revision
    ++revision;
    step("moved", true);
    f.statics.push_back(box({2, 0, -5}, {3, 2, -4}));
    step("added", true);
    f.statics.erase(f.statics.begin() + 2);
    step("removed", true);
    f.dynamics.push_back(walker(9, 3));  // a dynamic mesh added: the static triangles' indices shift
    step("dynamic added", true);
}

// A bad mesh, static or dynamic, fails as it does in a full build (same message), the previous result kept.
TEST(StaticLayer, BadMeshesFailAsInAFullBuild) {
    auto layered = cpuBuilder(), full = cpuBuilder();
    ASSERT_TRUE(layered && full);
    Frame f = level(2, 0);
    ASSERT_TRUE(layered->build(views(f, 1), GridSpec::anchoredAt(0.125f)).isOk());
    const Brickmap before = layered->result();
    std::vector<std::uint32_t> idx = {0, 1, 99};
    for (bool badStatic : {true, false}) {
        std::vector<MeshView> marked = views(f, 1), plain = views(f, 0);
        for (std::size_t i = 0; i < marked.size(); ++i) {
            if ((marked[i].staticRevision != 0) != badStatic) continue;
            for (auto* v : {&marked[i], &plain[i]}) {
                v->indices = idx.data();
                v->indexType = IndexType::U32;
                v->triangleCount = 1;
            }
            break;
        }
        Status a = layered->build(marked, GridSpec::anchoredAt(0.125f)), b = full->build(plain, GridSpec::anchoredAt(0.125f));
        ASSERT_FALSE(a.isOk());
        EXPECT_EQ(a.message(), b.message());
        EXPECT_EQ(bvxtest::firstDifference(layered->result(), before), "") << "the previous result is kept";
    }
}

// DynamicScene::setStatic on the CPU backend: static instances go to the layer; every frame equals
// the same scene without the flag; moving a static instance makes the layer again.
TEST(StaticLayer, DynamicSceneStaticInstances) {
    auto marked = DynamicScene::create(), plain = DynamicScene::create();
    ASSERT_TRUE(marked && plain);
    const Soup cube = box({-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f});
    std::vector<std::uint32_t> idx(cube.pos.size());
    for (std::uint32_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::vector<InstanceHandle> handles;
    for (DynamicScene* s : {marked->get(), plain->get()}) {
        auto mesh = s->addMesh(cube.pos, idx, "cube");
        ASSERT_TRUE(mesh);
        handles.clear();
        for (int i = 0; i < 12; ++i) {
            glm::mat4 t(1.0f);
            t[3] = glm::vec4(1.5f * float(i % 4), 0.0f, 1.5f * float(i / 4), 1.0f);
            auto h = s->addInstance(*mesh, t);
            ASSERT_TRUE(h);
            handles.push_back(*h);
        }
    }
    for (int i = 0; i < 12; i += 2) ASSERT_TRUE((*marked)->setStatic(handles[std::size_t(i)], true).isOk());
    EXPECT_FALSE((*marked)->setStatic(99, true).isOk());
    // A fixed grid: an anchored one follows the bobbing instances' bounds, and a new grid makes the layer again.
    const GridSpec spec = GridSpec::fixed(GridDesc{{-2, -2, -2}, 0.25f, {32, 16, 24}, 0});
    for (int frame = 0; frame < 30; ++frame) {
        for (DynamicScene* s : {marked->get(), plain->get()}) {
            for (int i = 1; i < 12; i += 2) {  // the odd instances turn and bob
                glm::mat4 t(1.0f);
                const float a = 0.2f * float(frame + i);
                t[0] = glm::vec4(std::cos(a), 0, std::sin(a), 0);
                t[2] = glm::vec4(-std::sin(a), 0, std::cos(a), 0);
                t[3] = glm::vec4(1.5f * float(i % 4), 0.3f * std::sin(a), 1.5f * float(i / 4), 1.0f);
                ASSERT_TRUE(s->setTransform(handles[std::size_t(i)], t).isOk());
            }
            if (frame == 20) {  // a static one moves
                glm::mat4 t(1.0f);
                t[3] = glm::vec4(0.2f, 0.1f, 0.0f, 1.0f);
                ASSERT_TRUE(s->setTransform(handles[0], t).isOk());
            }
            ASSERT_TRUE(s->build(spec).isOk());
        }
        EXPECT_EQ(bvxtest::firstDifference((*marked)->builder().result(), (*plain)->builder().result()), "") << "frame " << frame;
        EXPECT_EQ((*marked)->builder().stats().staticLayerBuilt, frame == 0 || frame == 20) << "frame " << frame;
        EXPECT_EQ((*marked)->builder().stats().staticTriangles, 6u * 12u) << "frame " << frame;
    }
}
