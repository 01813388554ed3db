// bench_static_world: what the CPU builder's static layer (MeshView::staticRevision) saves per frame,
// on the procedural town (bvx::townScene: a tessellated ground and box buildings, static) with CesiumMan
// characters walking its streets (skinned each frame: dynamic). Per frame, in one run, the layered
// build (static meshes marked), the build of the characters alone and the full build of the same
// frame (nothing marked), on one anchored grid; every layered frame is checked equal to the full one.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "brickvox/animation.h"
#include "brickvox/builder.h"
#include "brickvox/io.h"

namespace {

struct Options {
    int buildings = 1000, tess = 10, characters = 20, frames = 16, warmup = 6;
    float cellSize = 0.5f;
    unsigned threads = 0;
    std::string assets = BRICKVOX_ASSETS;
};

const char* kHelp =
    "usage: bench_static_world [--buildings N] [--tess T] [--characters N] [--frames N] [--warmup N]\n"
    "                          [--cell-size H] [--threads N] [--assets DIR]\n"
    "Times the CPU build of a procedural town (N buildings of 10 T^2 triangles each and a ground of\n"
    "20000, static) with N CesiumMan characters walking (dynamic), per frame: with the static layer,\n"
    "the characters alone, and a full build; prints the medians of the frames after the warm-up (frame 0\n"
    "makes the layer; the first frames fault in the builders' results) and their ratios. Defaults: 1000\n"
    "buildings, T = 10 (about 1M triangles), 20 characters, 16 frames of which 6 warm up, cells of 0.5\n"
    "(sub-cells of 0.125), all threads, assets from $BRICKVOX_ASSETS or the build's ../shared/assets.\n"
    "exit status: 0 measured and equal, 1 a layered frame differed from the full build, 2 bad usage or input\n";

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    if (const char* env = std::getenv("BRICKVOX_ASSETS"); env && *env) o.assets = env;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--help") {
            std::fputs(kHelp, stdout);
            return 0;
        }
        if (i + 1 >= argc) {
            std::fprintf(stderr, "bench_static_world: %s needs a value (see --help)\n", a.c_str());
            return 2;
        }
        const char* v = argv[++i];
        char* end = nullptr;
        const long n = std::strtol(v, &end, 10);
        const bool intOk = end && *end == 0 && n >= 0 && n <= 100000;
        if (a == "--buildings" && intOk) o.buildings = int(n);
        else if (a == "--tess" && intOk && n >= 1 && n <= 100) o.tess = int(n);

        else if (a == "--characters" && intOk && n <= 1000) o.characters = int(n);
        else if (a == "--frames" && intOk && n >= 1 && n <= 1000) o.frames = int(n);
        else if (a == "--warmup" && intOk && n <= 1000) o.warmup = int(n);
        else if (a == "--threads" && intOk && n <= 1024) o.threads = unsigned(n);
        else if (a == "--cell-size" && (o.cellSize = std::strtof(v, &end), end && *end == 0 && o.cellSize > 0 && std::isfinite(o.cellSize))) {
        } else if (a == "--assets") o.assets = v;
        else {
            std::fprintf(stderr, "bench_static_world: bad %s '%s' (see --help)\n", a.c_str(), v);
            return 2;
        }
    }
    const std::string man = o.assets + "/gltf/CesiumMan/CesiumMan.glb";
    auto model = bvx::loadAnimatedGltf(man);
    if (!model) {
        std::fprintf(stderr, "bench_static_world: %s\n", model.status().message().c_str());
        return 2;
    }
    bvx::TownOptions town;
    town.buildings = o.buildings;
    town.tessellation = o.tess;
    const bvx::Scene statics = bvx::townScene(town);
    const std::size_t staticTris = statics.triangleCount();

    bvx::BuilderDesc desc;
    desc.threads = o.threads;
    auto layered = bvx::Builder::create(desc), alone = bvx::Builder::create(desc), full = bvx::Builder::create(desc);
    if (!layered || !alone || !full) {
        std::fprintf(stderr, "bench_static_world: %s\n", layered.status().message().c_str());
        return 2;
    }
    if (o.warmup >= o.frames) {
        std::fprintf(stderr, "bench_static_world: --warmup %d leaves none of the %d frames to measure\n", o.warmup, o.frames);
        return 2;
    }
    const bvx::GridSpec spec = bvx::GridSpec::anchoredAt(o.cellSize);
    std::vector<double> tLayered, tAlone, tFull;
    std::size_t dynamicTris = 0;
    int differing = 0;
    for (int f = 0; f < o.frames; ++f) {
        // The characters at this frame: each at its own phase, walking a street of the town.
        std::vector<bvx::Scene> chars;
        for (int c = 0; c < o.characters; ++c) {
            auto s = bvx::evaluateAnimatedGltf(*model, {}, 0.1 * f + 0.37 * c);
            if (!s) {
                std::fprintf(stderr, "bench_static_world: %s: %s\n", man.c_str(), s.status().message().c_str());
                return 2;
            }
            const glm::vec3 at = bvx::townStreetPoint(town, c, 0.5f * float(f));
            for (bvx::Mesh& m : s->meshes)
                for (glm::vec3& p : m.positions) p += at;
            chars.push_back(std::move(*s));
        }
        std::vector<bvx::MeshView> marked, plain, dyn;
        for (bvx::MeshView v : statics.views()) {
            plain.push_back(v);
            v.staticRevision = 1;
            marked.push_back(v);
        }
        for (const bvx::Scene& s : chars)
            for (const bvx::MeshView& v : s.views()) {
                marked.push_back(v);
                plain.push_back(v);
                dyn.push_back(v);
            }
        dynamicTris = 0;
        for (const bvx::MeshView& v : dyn) dynamicTris += v.triangleCount;
        for (auto [b, views, times] : {std::tuple{layered->get(), &marked, &tLayered}, {alone->get(), &dyn, &tAlone}, {full->get(), &plain, &tFull}}) {
            bvx::Status st = b->build(*views, spec);
            if (!st) {
                std::fprintf(stderr, "bench_static_world: frame %d: %s\n", f, st.message().c_str());
                return 2;
            }
            // Frame 0 makes the layer; the first frames also fault in and grow the pages of the
            // builders' two results (measured: frames 1-5 cost 2-15x the later ones in all three).
            if (f >= o.warmup) times->push_back(b->stats().hostMs);
        }
        const bvx::Brickmap &a = (*layered)->result(), &b = (*full)->result();
        const bool same = a.cellTris == b.cellTris && a.brickTris == b.brickTris && a.brickCell == b.brickCell &&
                          a.subTriBegin == b.subTriBegin && a.cellTriBegin == b.cellTriBegin && a.brickMask == b.brickMask &&
                          a.topNodes.size() == b.topNodes.size() &&
                          std::memcmp(a.triangles.data(), b.triangles.data(), a.triangles.size() * sizeof(bvx::TriRecord)) == 0;
        differing += !same;
        std::printf("frame %d: layered %.1f ms, characters alone %.1f ms, full %.1f ms%s\n", f,
                    (*layered)->stats().hostMs, (*alone)->stats().hostMs, (*full)->stats().hostMs, same ? "" : "  DIFFERS");
    }
    const double l = median(tLayered), d = median(tAlone), fu = median(tFull);
    std::printf("town: %zu static triangles, %d characters: %zu dynamic triangles; cells %g, %zu bricks\n", staticTris,
                o.characters, dynamicTris, double(o.cellSize), (*full)->result().brickCount());
    std::printf("median per frame: layered %.1f ms, characters alone %.1f ms (layered / alone %.2fx), full %.1f ms "
                "(full / layered %.1fx)\n",
                l, d, d > 0 ? l / d : 0.0, fu, l > 0 ? fu / l : 0.0);
    std::printf("last layered frame's stages:");
    for (const bvx::StageTime& t : (*layered)->stats().stages) std::printf(" %s %.1f", t.stage.c_str(), t.ms);
    std::printf(" ms\n");
    if (differing) std::fprintf(stderr, "bench_static_world: %d layered frames differ from the full build\n", differing);
    return differing ? 1 : 0;
}
