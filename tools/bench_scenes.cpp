#include "bench_scenes.h"

#include <chrono>
#include <cmath>
#include <filesystem>

#include <glm/geometric.hpp>

#include "input_limits.h"

namespace bvxtool {

namespace {
double msSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

bvx::Result<std::unique_ptr<BenchScene>> BenchScene::create(const std::string& which, const BenchSceneOptions& opt,
                                                            const bvx::BuilderDesc& desc) {
    auto s = std::unique_ptr<BenchScene>(new BenchScene);
    const std::filesystem::path assets = opt.assets;
    if (which == "crowd" || which == "subdiv") {
        FrameOptions fo;
        if (which == "crowd") {
            fo.path = (assets / "gltf/CesiumMan/CesiumMan.glb").string();
            fo.instances = opt.instances;
            fo.gridLayout = true;
        } else {
            fo.path = (assets / "opensubdiv/catmark_pawn.obj").string();
            fo.subdivLevel = opt.subdivLevel;
        }
        if (!std::filesystem::exists(fo.path))
            return bvx::Status(bvx::ErrorCode::IoError, fo.path + ": not found (--assets DIR names the models folder)");
        auto fs = FrameSource::create(fo, desc);
        if (!fs) return fs.status();
        s->mFrames = std::move(*fs);
        s->mDescription = which + ": " + s->mFrames->description();
        return s;
    }
    if (which == "builtin") {
        s->mScene = bvx::builtinScene();
    } else if (which == "town" || which == "stadium") {
        auto loaded = which == "town" ? bvx::loadTownScene(assets.string()) : bvx::loadStadiumScene(assets.string());
        if (!loaded) return loaded.status();
        s->mScene = std::move(*loaded);
    } else {
        if (std::string e = checkInputFile(which); !e.empty()) return bvx::Status(bvx::ErrorCode::InvalidArgument, e);
        auto loaded = bvx::loadScene(which);
        if (!loaded) return loaded.status();
        s->mScene = std::move(*loaded);
    }
    auto b = bvx::Builder::create(desc);
    if (!b) return b.status();
    s->mBuilder = std::move(*b);
    s->mViews = s->mScene.views();
    s->mDescription = s->mScene.source + " (static)";
    return s;
}

bvx::Result<std::unique_ptr<BenchScene>> BenchScene::fromSoup(const std::string& name, std::vector<glm::vec3> soup,
                                                             const bvx::BuilderDesc& desc) {
    auto s = std::unique_ptr<BenchScene>(new BenchScene);
    bvx::Mesh m;
    m.positions = std::move(soup);
    m.indices.resize(m.positions.size());
    for (std::uint32_t i = 0; i < m.indices.size(); ++i) m.indices[i] = i;
    s->mScene.source = name;
    s->mScene.meshes.push_back(std::move(m));
    auto b = bvx::Builder::create(desc);
    if (!b) return b.status();
    s->mBuilder = std::move(*b);
    s->mViews = s->mScene.views();
    s->mDescription = name;
    return s;
}

bvx::Status BenchScene::buildFrame(double time, const bvx::GridSpec& spec, double& totalMs) {
    const auto t0 = std::chrono::steady_clock::now();
    bvx::Status st;
    if (mFrames) {
        st = mFrames->setTime(time);
        if (st) st = mFrames->scene().build(spec);
    } else {
        st = mBuilder->build(mViews, spec);
    }
    totalMs = msSince(t0);
    return st;
}

std::uint64_t BenchScene::triangleCount() const { return mFrames ? mFrames->scene().triangleCount() : mScene.triangleCount(); }

void BenchScene::triangles(std::vector<glm::vec3>& soup) {
    const auto& tris = builder().result().triangles;
    soup.resize(3 * tris.size());
    for (std::size_t i = 0; i < tris.size(); ++i) {
        const bvx::TriRecord& t = tris[i];
        const glm::vec3 p[3] = {t.v0, t.v1, t.v2};
        for (int k = 0; k < 3; ++k) {
            const bool finite = std::isfinite(p[k].x) && std::isfinite(p[k].y) && std::isfinite(p[k].z);
            soup[3 * i + k] = finite ? p[k] : glm::vec3(0.0f);
        }
    }
}

std::vector<glm::vec3> knotSoup(unsigned sides) {
    const unsigned segs = 8 * sides;
    auto curve = [](float u) {  // the (2,3) torus knot, u in [0, 2 pi)
        const float r = 0.9f + 0.35f * std::cos(3.0f * u);
        return glm::vec3(r * std::cos(2.0f * u), r * std::sin(2.0f * u), 0.35f * std::sin(3.0f * u));
    };
    auto point = [&](unsigned i, unsigned j) {
        const float u = 6.2831853f * float(i % segs) / float(segs), v = 6.2831853f * float(j % sides) / float(sides);
        const glm::vec3 c = curve(u), t = glm::normalize(curve(u + 1e-3f) - curve(u - 1e-3f));
        const glm::vec3 n = glm::normalize(glm::cross(t, glm::vec3(0, 0, 1))), b = glm::cross(t, n);
        return c + 0.12f * (std::cos(v) * n + std::sin(v) * b);
    };
    std::vector<glm::vec3> soup;
    soup.reserve(std::size_t(6) * segs * sides);
    for (unsigned i = 0; i < segs; ++i)
        for (unsigned j = 0; j < sides; ++j) {
            const glm::vec3 a = point(i, j), b = point(i + 1, j), c = point(i + 1, j + 1), d = point(i, j + 1);
            soup.insert(soup.end(), {a, b, c, a, c, d});
        }
    return soup;
}

}  // namespace bvxtool
