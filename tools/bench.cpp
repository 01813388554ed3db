// brickvox bench: build time per stage, CPU vs Vulkan, on the shared models and a crowd scene.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <brickvox/builder.h>
#include <brickvox/io.h>

#include "args.h"
#include "builder_options.h"
#include "commands.h"
#include "frames.h"
#include "json.h"
#include "input_limits.h"

namespace bvxtool {

namespace {
const char* kHelp =
    "usage: brickvox bench [SCENE...] [options]\n"
    "\n"
    "Times brickmap builds per stage on each backend, side by side in one run, and prints medians\n"
    "and the Vulkan/CPU ratio. Without SCENE: every model under --assets, the built-in scene, and a\n"
    "crowd of --instances CesiumMan copies (about 4.7k triangles each). A tool, not a test.\n"
    "\n"
    "options:\n"
    "  --assets DIR       models folder (default ../shared/assets)\n"
    "  --backends LIST    comma-separated: cpu,vulkan (default both)\n"
    "  --resolution N     sub-cells along the longest axis, 4..2048 (default 256)\n"
    "  --instances N      CesiumMan copies in the crowd scene, 0..1000 (default 20; 0: no crowd)\n"
    "  --repeat N         builds per scene and backend, after one warm-up, 1..100 (default 5)\n"
    "  --device N|NAME    Vulkan device by index (0..65535) or name substring\n"
    "  --no-animated      skip the animated crowd (skinned CesiumMan copies, deform + build per frame)\n"
    "  --passes           Vulkan: also print the GPU time of every pass (always in --json: passes_ms)\n"
    "  --no-dense         skip the dense-cell scene (20,000 triangles in one coarse cell vs spread)\n"
    "  --json             one JSON object\n"
    "  --help             this text\n"
    "\n"
    "exit status: 0 success, 2 bad usage, a model that does not load or any failed build (each named)\n";

// `n` copies of the scene's meshes on a square grid in x/z, spaced by its extent.
bvx::Scene crowd(const bvx::Scene& one, unsigned n) {
    bvx::Scene s;
    s.source = one.source + " x" + std::to_string(n);
    const auto views = one.views();
    const bvx::Bounds b = bvx::computeBounds(views);
    const glm::vec3 ext = b.hi - b.lo;
    const unsigned side = unsigned(std::ceil(std::sqrt(double(n))));
    for (unsigned i = 0; i < n; ++i)
        for (const auto& m : one.meshes) {
            bvx::Mesh c = m;
            const glm::vec3 off(float(i % side) * ext.x * 1.2f, 0.0f, float(i / side) * ext.z * 1.2f);
            for (auto& p : c.positions) p += off;
            s.meshes.push_back(std::move(c));
        }
    return s;
}

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

struct Timing {
    std::map<std::string, double> stages;
    std::vector<std::pair<std::string, double>> passes;  // Vulkan: per pass, in pipeline order
    double host = 0, gpuTotal = 0;
    std::string device;
    std::string error;
};

Timing timeBuild(bvx::Builder& b, const bvx::Scene& s, const bvx::GridSpec& spec, unsigned repeat) {
    Timing t;
    t.device = b.deviceName();
    const auto views = s.views();
    std::map<std::string, std::vector<double>> stages, passes;
    std::vector<std::string> passOrder;
    std::vector<double> host, total;
    for (unsigned r = 0; r <= repeat; ++r) {
        bvx::Status st = b.build(views, spec);
        if (!st) {
            t.error = st.message();
            return t;
        }
        if (r == 0) continue;  // warm-up: pipeline caches, first-touch allocations
        for (const auto& x : b.stats().stages) stages[x.stage].push_back(x.ms);
        for (const auto& x : b.stats().passes) {
            if (passes.find(x.stage) == passes.end()) passOrder.push_back(x.stage);
            passes[x.stage].push_back(x.ms);
        }
        host.push_back(b.stats().hostMs);
        total.push_back(b.stats().totalMs);
    }
    for (auto& [k, v] : stages) t.stages[k] = median(v);
    for (const auto& k : passOrder) t.passes.push_back({k, median(passes[k])});
    t.host = median(host);
    t.gpuTotal = median(total);
    return t;
}
// `n` small triangles (edge ~0.02) at random points of `lo + [0, size)^3`, reproducible.
bvx::Scene smallTriangles(const std::string& name, unsigned n, glm::vec3 lo, float size) {
    bvx::Scene s;
    s.source = name;
    bvx::Mesh m;
    std::uint32_t seed = 12345;
    auto rnd = [&]() {  // xorshift: the same scene on every machine
        seed ^= seed << 13;
        seed ^= seed >> 17;
        seed ^= seed << 5;
        return float(seed) / 4294967296.0f;
    };
    for (unsigned i = 0; i < n; ++i) {
        const glm::vec3 a = lo + glm::vec3(0.04f + rnd() * (size - 0.08f), 0.04f + rnd() * (size - 0.08f), 0.04f + rnd() * (size - 0.08f));
        for (int k = 0; k < 3; ++k) {
            m.positions.push_back(k == 0 ? a : a + glm::vec3(rnd() - 0.5f, rnd() - 0.5f, rnd() - 0.5f) * 0.04f);
            m.indices.push_back(std::uint32_t(m.positions.size() - 1));
        }
    }
    s.meshes.push_back(std::move(m));
    return s;
}

}  // namespace

int runBench(int argc, char** argv) {
    // --scene selects the comparison with the peers (bench_compare.cpp); without it, the per-stage suite.
    for (int i = 2; i < argc; ++i)
        if (std::string(argv[i]) == "--scene" || std::string(argv[i]).rfind("--scene=", 0) == 0) return runBenchScene(argc, argv);
    Args args;
    if (std::string e = args.parse(argc, argv, 2, {"assets", "backends", "resolution", "instances", "repeat", "device"}, {"json", "help", "no-animated", "no-dense", "passes"});
        !e.empty()) {
        std::fprintf(stderr, "brickvox bench: %s (see --help)\n", e.c_str());
        return 2;
    }
    if (args.has("help")) {
        std::fputs(kHelp, stdout);
        return 0;
    }
    auto bad = [](const std::string& m) {
        std::fprintf(stderr, "brickvox bench: %s\n", m.c_str());
        return 2;
    };
    std::string err;
    auto res = args.getUnsignedIn("resolution", 256, 4, 2048, err);
    if (!res) return bad(err);
    auto inst = args.getUnsignedIn("instances", 20, 0, 1000, err);
    if (!inst) return bad(err);
    auto repeat = args.getUnsignedIn("repeat", 5, 1, 100, err);
    if (!repeat) return bad(err);
    bvx::VulkanDeviceDesc vkDevice;
    if (std::string e = applyDevice(args, vkDevice); !e.empty()) return bad(e);
    const std::string list = args.get("backends", "cpu,vulkan");
    std::vector<bvx::Backend> backends;
    {
        const std::string l = list + ",";
        for (std::size_t p = 0, q; (q = l.find(',', p)) != std::string::npos; p = q + 1) {
            const std::string b = l.substr(p, q - p);
            const bvx::Backend be = b == "cpu" ? bvx::Backend::Cpu : bvx::Backend::Vulkan;
            if (b != "cpu" && b != "vulkan") return bad("--backends takes cpu and vulkan, comma-separated; got '" + b + "' in '" + list + "'");
            if (std::find(backends.begin(), backends.end(), be) == backends.end()) backends.push_back(be);
        }
    }

    std::vector<bvx::Scene> scenes;
    auto load = [&](const std::string& p) {
        if (std::string e = checkInputFile(p); !e.empty()) {
            std::fprintf(stderr, "brickvox bench: %s\n", e.c_str());
            return false;
        }
        auto s = bvx::loadScene(p);
        if (!s) {
            std::fprintf(stderr, "brickvox bench: %s\n", s.status().message().c_str());
            return false;
        }
        scenes.push_back(std::move(*s));
        return true;
    };
    if (!args.positional().empty()) {
        for (const auto& p : args.positional())
            if (!load(p)) return 2;
    } else {
        const std::filesystem::path dir = args.get("assets", "../shared/assets");
        std::vector<std::string> files;
        std::error_code ec;
        for (auto it = std::filesystem::recursive_directory_iterator(dir, ec); !ec && it != std::filesystem::recursive_directory_iterator(); ++it) {
            const auto ext = it->path().extension().string();
            if (ext == ".glb" || ext == ".gltf" || ext == ".obj") files.push_back(it->path().string());
        }
        if (files.empty()) std::fprintf(stderr, "brickvox bench: no models under %s (use --assets)\n", dir.string().c_str());
        std::sort(files.begin(), files.end());
        for (const auto& f : files)
            if (!load(f)) return 2;
        scenes.push_back(bvx::builtinScene());
        for (const auto& s : scenes)
            if (s.source.find("CesiumMan") != std::string::npos && *inst > 0) {
                if (s.triangleCount() * *inst > kMaxFrameTriangles)
                    return bad("--instances " + std::to_string(*inst) + " x " + std::to_string(s.triangleCount()) + " triangles is more than the " +
                               std::to_string(kMaxFrameTriangles) + " a frame may have");
                scenes.push_back(crowd(s, unsigned(*inst)));
                break;
            }
    }

    std::vector<std::unique_ptr<bvx::Builder>> builders;
    for (auto be : backends) {
        bvx::BuilderDesc d;
        d.backend = be;
        d.vulkan = vkDevice;
        auto b = bvx::Builder::create(d);
        if (!b) {
            std::fprintf(stderr, "brickvox bench: %s backend unavailable: %s\n", bvx::toString(be), b.status().message().c_str());
            return 2;
        }
        builders.push_back(std::move(*b));
    }
    const bool json = args.has("json");
    Json j;
    j.beginObject().value("resolution", unsigned(*res)).value("repeat", unsigned(*repeat)).beginArray("scenes");
    if (!json) {
        std::printf("medians of %llu builds after one warm-up, resolution %llu; stage times: CPU wall clock / GPU timestamps\n",
                    (unsigned long long)*repeat, (unsigned long long)*res);
        for (auto& b : builders) std::printf("  %s: %s\n", bvx::toString(b->backend()), b->deviceName().c_str());
        std::printf("\n%-44s %8s  %-7s %9s %9s %9s %9s %9s %9s\n", "scene", "tris", "backend", "setup", "coarse", "bricks", "fine", "stages", "host");
    }
    std::vector<std::string> failed;  // "scene (backend): error" of every failed build
    unsigned attempted = 0;
    for (const auto& s : scenes) {
        j.beginObject().value("scene", s.source).value("triangles", (unsigned long long)s.triangleCount()).beginArray("backends");
        std::vector<double> hosts;
        for (auto& b : builders) {
            Timing t = timeBuild(*b, s, bvx::GridSpec::fit(unsigned(*res)), unsigned(*repeat));
            ++attempted;
            if (!t.error.empty()) failed.push_back(s.source + " (" + bvx::toString(b->backend()) + "): " + t.error);
            j.beginObject().value("backend", bvx::toString(b->backend())).value("device", t.device);
            if (!t.error.empty()) j.value("error", t.error);
            j.beginObject("stages_ms");
            for (auto& [k, v] : t.stages) j.value(k.c_str(), v);
            j.endObject();
            if (!t.passes.empty()) {
                j.beginObject("passes_ms");
                for (auto& [k, v] : t.passes) j.value(k.c_str(), v);
                j.endObject();
            }
            j.value("stages_total_ms", t.gpuTotal).value("host_ms", t.host).endObject();
            hosts.push_back(t.host);
            if (!json) {
                std::string name = std::filesystem::path(s.source).filename().string();
                if (!t.error.empty()) {
                    std::printf("%-44s %8zu  %-7s error: %s\n", name.c_str(), s.triangleCount(), bvx::toString(b->backend()), t.error.c_str());
                    continue;
                }
                std::printf("%-44s %8zu  %-7s %9.2f %9.2f %9.2f %9.2f %9.2f %9.2f\n", name.c_str(), s.triangleCount(),
                            bvx::toString(b->backend()), t.stages["setup"], t.stages["coarse"], t.stages["bricks"], t.stages["fine"],
                            t.gpuTotal, t.host);
                if (args.has("passes") && !t.passes.empty()) {
                    std::printf("%-44s   passes:", "");
                    for (auto& [k, v] : t.passes) std::printf(" %s %.2f", k.c_str(), v);
                    std::printf("\n");
                }
            }
        }
        if (hosts.size() == 2 && hosts[0] > 0) {
            j.value("vulkan_over_cpu_host", hosts[1] / hosts[0]);
            if (!json) std::printf("%-44s %8s  %-7s %59s %.2fx\n", "", "", "ratio", "vulkan/cpu host time", hosts[1] / hosts[0]);
        }
        j.endArray().endObject();
    }
    j.endArray();

    // A dense cell (20,000 triangles in one coarse cell of a fixed 16^3 grid) against the same
    // number of triangles spread over the grid: sorted lists should cost about the same.
    if (!args.has("no-dense") && args.positional().empty()) {
        const bvx::GridSpec grid = bvx::GridSpec::fixed(bvx::GridDesc{{0, 0, 0}, 1.0f, {16, 16, 16}, 0});
        const bvx::Scene dense = smallTriangles("dense cell", 20000, glm::vec3(8.0f), 1.0f);
        const bvx::Scene spread = smallTriangles("spread", 20000, glm::vec3(0.0f), 16.0f);
        if (!json)
            std::printf("\ndense cell: 20,000 triangles in one coarse cell vs spread over a 16^3 grid (median of %llu builds)\n",
                        (unsigned long long)*repeat);
        j.beginArray("dense_cell");
        for (auto& b : builders) {
            const Timing td = timeBuild(*b, dense, grid, unsigned(*repeat));
            const std::uint64_t denseEntries = b->stats().cellEntries;
            const Timing ts = timeBuild(*b, spread, grid, unsigned(*repeat));
            const std::uint64_t spreadEntries = b->stats().cellEntries;
            attempted += 2;
            for (const Timing* t : {&td, &ts})
                if (!t->error.empty()) failed.push_back(std::string(t == &td ? "dense cell" : "spread") + " (" + bvx::toString(b->backend()) + "): " + t->error);
            const bool gpu = b->backend() == bvx::Backend::Vulkan;
            const double d = gpu ? td.gpuTotal : td.host, sp = gpu ? ts.gpuTotal : ts.host;
            j.beginObject().value("backend", bvx::toString(b->backend())).value("dense_ms", d).value("spread_ms", sp)
                .value("dense_entries", (unsigned long long)denseEntries).value("spread_entries", (unsigned long long)spreadEntries)
                .value("dense_over_spread", sp > 0 ? d / sp : 0.0).endObject();
            if (!json)
                std::printf("  %-7s dense %8.2f ms (%llu entries)  spread %8.2f ms (%llu entries)  dense/spread %.2fx%s\n",
                            bvx::toString(b->backend()), d, (unsigned long long)denseEntries, sp, (unsigned long long)spreadEntries,
                            sp > 0 ? d / sp : 0.0, gpu ? " (GPU time)" : "");
        }
        j.endArray();
    }

    // The animated crowd: per frame, animation sampling + skinning + instancing + build.
    const std::string cesium = (std::filesystem::path(args.get("assets", "../shared/assets")) / "gltf/CesiumMan/CesiumMan.glb").string();
    if (!args.has("no-animated") && args.positional().empty() && std::filesystem::exists(cesium) && *inst > 0) {
        if (!json) std::printf("\nanimated crowd: %llu skinned CesiumMan, per frame deform + build (host wall time, median of %llu frames)\n",
                               (unsigned long long)*inst, (unsigned long long)*repeat);
        j.beginObject("animated").value("scene", cesium).value("instances", (unsigned long long)*inst).beginArray("backends");
        std::vector<double> medians;
        for (auto be : backends) {
            bvx::BuilderDesc d;
            d.backend = be;
            d.vulkan = vkDevice;
            FrameOptions fo;
            fo.path = cesium;
            fo.instances = unsigned(*inst);
            auto fs = FrameSource::create(fo, d);
            if (!fs) {
                std::fprintf(stderr, "brickvox bench: %s\n", fs.status().message().c_str());
                return 2;
            }
            std::vector<double> ms;
            for (unsigned f = 0; f <= *repeat; ++f) {
                const auto t0 = std::chrono::steady_clock::now();
                bvx::Status st = (*fs)->setTime(0.1 * f);
                if (st) st = (*fs)->scene().build(bvx::GridSpec::fit(unsigned(*res)));
                if (!st) {
                    std::fprintf(stderr, "brickvox bench: %s\n", st.message().c_str());
                    return 2;
                }
                if (f > 0) ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
            }
            medians.push_back(median(ms));
            j.beginObject().value("backend", bvx::toString(be)).value("triangles", (unsigned long long)(*fs)->scene().triangleCount())
                .value("frame_ms", medians.back()).endObject();
            if (!json)
                std::printf("  %-7s %8llu triangles  %9.2f ms per frame\n", bvx::toString(be),
                            (unsigned long long)(*fs)->scene().triangleCount(), medians.back());
        }
        j.endArray();
        if (medians.size() == 2 && medians[0] > 0) {
            j.value("vulkan_over_cpu", medians[1] / medians[0]);
            if (!json) std::printf("  ratio   vulkan/cpu %.2fx\n", medians[1] / medians[0]);
        }
        j.endObject();
    }
    if (!failed.empty()) j.value("failed_builds", (unsigned long long)failed.size());
    j.endObject();
    if (json) std::printf("%s\n", j.str().c_str());
    if (!failed.empty()) {
        std::string all;
        for (const auto& f : failed) all += (all.empty() ? "" : "; ") + f;
        std::fprintf(stderr, "brickvox bench: %zu of %u builds failed: %s\n", failed.size(), attempted, all.c_str());
        return 2;
    }
    return 0;
}

}  // namespace bvxtool
