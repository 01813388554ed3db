// brickvox trace: build one brickmap, trace a picture of it, optionally check every primary ray
// against brute force.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>

#include <glm/geometric.hpp>

#include <brickvox/builder.h>
#include <brickvox/io.h>
#include <brickvox/trace.h>
#include <brickvox/trace_vulkan.h>

#include "args.h"
#include "bench_measure.h"  // median
#include "builder_options.h"
#include "commands.h"
#include "scene_arg.h"
#include "frames.h"
#include "json.h"
#include "input_limits.h"
#include "ray_file.h"
#include "render.h"

namespace bvxtool {

namespace {
const char* kHelp =
    "usage: brickvox trace [SCENE] [options]\n"
    "\n"
    "Builds the brickmap of SCENE (.gltf, .glb or .obj; the built-in scene when omitted; `stadium`:\n"
    "CesiumMan in a 200 m square with eight Suzanne heads; `town`: a procedural level of 1,020,000 triangles\n"
    "with 20 CesiumMen in its streets; both from $BRICKVOX_ASSETS or ../shared/assets), traces one\n"
    "primary ray per pixel through it with the 3D-DDA tracer and writes a picture.\n"
    "\n"
    "options:\n"
    "  --resolution N|auto  sub-cells along the longest axis of the fitted grid (4..2048, default 256),\n"
    "                     or auto: sized by the triangles, as voxelize's default (256 MB budget)\n"
    "  --size WxH         image size in pixels, 1..16384 each and at most 16777216 in all (default 512x512)\n"
    "  --camera ex,ey,ez,tx,ty,tz,ux,uy,uz,fov\n"
    "                     eye, target, up and vertical field of view in degrees, 0 < fov < 180 (default:\n"
    "                     frames the scene)\n"
    "  --mode M           normals | shaded (Lambert, hard shadows by any-hit rays; default)\n"
    "                     | ao (ambient occlusion, --ao-rays hemisphere rays up to 10% of the scene size)\n"
    "                     | heat (traversal cost: cells + sub-cells + triangle tests, 99th percentile = white)\n"
    "  --ao-rays N        rays per pixel for --mode ao, 1..1024 and W*H*N at most 268435456 (default 16)\n"
    "  --max-steps N      cap on cells + sub-cells + triangle tests per ray, 0..4294967295 (0 = none,\n"
    "                     default); capped\n"
    "                     pixels are magenta\n"
    "  --backend B        cpu or vulkan: builder and tracer (default cpu)\n"
    "  --device N|NAME    Vulkan device by index (0..65535) or name substring (also: env BRICKVOX_DEVICE)\n"
    "  --vk-validation    enable the Vulkan validation layer; exit status 1 on any message\n"
    "  --threads N        CPU worker threads, 0..1024 (default 0: all cores)\n"
    "  --repeat N         trace the rays N times, 1..100 (default 1): trace_ms and mrays_per_s are the\n"
    "                     median, trace_ms_best and mrays_per_s_best the fastest (same hits every time)\n"
    "  --out FILE.png     write the picture (written to a temporary name, then renamed; replaces only a\n"
    "                     regular file)\n"
    "  --check            trace every primary ray also by brute force over all triangles; exit status 1\n"
    "                     on any mismatch (other hit/miss, or another triangle farther than 2 eps), or\n"
    "                     when it compared nothing (no ray, all capped, or none hit in either tracer)\n"
    "  --time T           animated SCENE (glTF animation, or an OBJ cage with --subdiv): trace the\n"
    "                     frame at T seconds, deformed as `brickvox voxelize --time` does\n"
    "  --subdiv L         OBJ cage: subdivide to level L, 1..4 (with --time)\n"
    "  --rays IN          trace the rays of the ray file IN instead of a camera's (format: README,\n"
    "                     tools/ray_file.h) and write one hit record per ray to --hits OUT\n"
    "  --hits OUT         the hit file of --rays (t, triangle, u, v, flags; a miss has flags 0)\n"
    "  --any-hit          with --rays: any-hit queries (shadow rays) instead of closest hits\n"
    "  --write-rays FILE  also write the primary rays of the picture as a ray file\n"
    "  --json             print one JSON object instead of text\n"
    "  --help             this text\n"
    "\n"
    "exit status: 0 success, 1 check failed or validation messages, 2 bad usage, input or build failure\n";

int fail(const std::string& msg) {
    std::fprintf(stderr, "brickvox trace: %s\n", msg.c_str());
    return 2;
}

// `n` comma-separated numbers, each finite as a float.
bool parseFloats(const std::string& s, float* v, int n) {
    double d[16];
    if (n > 16 || !parseFiniteList(s, d, n)) return false;
    for (int i = 0; i < n; ++i)
        if (!std::isfinite(v[i] = float(d[i]))) return false;
    return true;
}

// --size WxH: an error message, empty when fine. Each side 1..16384, at most kMaxTracePixels in
// all, and no more memory than the machine has.
std::string parseSize(const std::string& s, std::uint32_t& w, std::uint32_t& h) {
    const std::size_t x = s.find_first_of("xX");
    unsigned long long a = 0, b = 0;
    if (x == std::string::npos || !parseUnsigned(s.substr(0, x), a) || !parseUnsigned(s.substr(x + 1), b))
        return "--size expects WxH (two whole numbers), got '" + s + "'";
    if (a < 1 || b < 1 || a > 16384 || b > 16384) return "--size expects WxH with 1..16384 pixels each, got '" + s + "'";
    if (a * b > kMaxTracePixels)
        return "--size " + s + " is " + std::to_string(a * b) + " pixels, more than the limit of " + std::to_string(kMaxTracePixels) + " (4096x4096)";
    if (std::string e = checkMemory("--size " + s, a * b * kTraceBytesPerPixel); !e.empty()) return e;
    w = std::uint32_t(a), h = std::uint32_t(b);
    return {};
}

// A camera that makes rays: eye apart from target, up not along the view, 0 < fov < 180.
std::string checkCamera(const float* c) {
    const glm::vec3 eye(c[0], c[1], c[2]), target(c[3], c[4], c[5]), up(c[6], c[7], c[8]);
    const glm::vec3 view = target - eye;
    if (!(glm::length(view) > 0) || !std::isfinite(glm::length(view))) return "--camera: the eye and the target must be apart (and their distance finite)";
    if (!(glm::length(glm::cross(glm::normalize(view), up)) > 1e-6f * glm::length(up)) || !std::isfinite(glm::length(up)))
        return "--camera: the up vector must be nonzero and not along the view direction";
    if (!(c[9] > 0 && c[9] < 180)) return "--camera: the field of view must be between 0 and 180 degrees, got " + fmtNum(c[9]);
    return {};
}

// Primary-ray mismatches between the tracer and the brute-force oracle (capped rays excluded).
std::uint64_t countMismatches(const bvx::GridDesc& g, std::span<const bvx::Ray> rays, std::span<const bvx::Hit> got,
                              std::span<const bvx::Hit> want, std::string& first) {
    std::uint64_t bad = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const bvx::Hit &a = got[i], &b = want[i];
        if (a.flags & bvx::kCapped) continue;
        bool ok = a.flags == b.flags;
        if (ok && (a.flags & bvx::kHit) && a.tri != b.tri) ok = std::fabs(a.t - b.t) <= 2.0f * bvx::traceEpsilon(g, rays[i]);
        if (ok) continue;
        if (++bad <= 3) {
            char buf[256];
            std::snprintf(buf, sizeof buf, "%sray %zu: tracer flags %u tri %u t %.9g, brute force flags %u tri %u t %.9g",
                          first.empty() ? "" : "; ", i, a.flags, a.tri, double(a.t), b.flags, b.tri, double(b.t));
            first += buf;
        }
    }
    return bad;
}

// Why a --check that found no mismatch still compared nothing (empty if it compared something):
// no ray, every ray capped (skipped), or no ray that hit anything in either tracer.
std::string nothingCompared(std::size_t rays, std::span<const bvx::Hit> got, std::span<const bvx::Hit> want) {
    std::size_t compared = 0, hit = 0;
    for (std::size_t i = 0; i < rays; ++i) {
        if (got[i].flags & bvx::kCapped) continue;
        ++compared;
        hit += ((got[i].flags | want[i].flags) & bvx::kHit) != 0;
    }
    if (rays == 0) return "there are no rays";
    if (compared == 0) return "all " + std::to_string(rays) + " rays were capped by --max-steps";
    if (hit == 0) return "none of the " + std::to_string(compared) + " rays compared hit anything in either tracer (an empty grid, or a camera that does not see the scene)";
    return {};
}

// A --check that compared nothing fails (exit 1, as a failed check): it shows nothing.
int checkedNothing(const std::string& why) {
    std::fprintf(stderr, "brickvox trace: check FAILED: nothing was compared: %s\n", why.c_str());
    return 1;
}

double since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// --rays IN --hits OUT: traces the file's rays on the chosen backend and writes their hit records.
int replayRays(const Args& args, const std::vector<bvx::Ray>& rays, const TraceFn& trace, const bvx::Brickmap* map, unsigned threads,
               unsigned repeat, const std::string& input, const std::string& backend, const bvx::Builder& bld) {
    std::string err;
    const auto maxSteps = args.getUnsigned("max-steps", 0, err);
    bvx::TraceOptions opt;
    opt.anyHit = args.has("any-hit");
    opt.maxSteps = std::uint32_t(maxSteps.value_or(0));
    std::vector<bvx::Hit> hits(rays.size());
    bvx::TraceStats st;
    std::vector<double> times;
    for (unsigned k = 0; k < repeat; ++k) {
        st = bvx::TraceStats{};
        const auto t0 = std::chrono::steady_clock::now();
        if (bvx::Status s = trace(rays, hits, opt, &st, {}); !s) return fail("trace failed: " + s.message());
        times.push_back(since(t0));
    }
    const double ms = median(times), bestMs = *std::min_element(times.begin(), times.end());
    std::uint64_t mismatches = 0;
    std::string first, vacuous;
    if (args.has("check")) {  // brute force: closest hits as countMismatches, any hits by hit/miss
        std::vector<bvx::Hit> bf(rays.size());
        bvx::TraceOptions bo = opt;
        bo.threads = threads;
        if (bvx::Status s = bvx::traceRaysBruteForce(*map, rays, bf, bo); !s) return fail("brute-force check failed: " + s.message());
        if (!opt.anyHit) {
            mismatches = countMismatches(map->grid, rays, hits, bf, first);
        } else {
            for (std::size_t i = 0; i < rays.size(); ++i)
                mismatches += !(hits[i].flags & bvx::kCapped) && (hits[i].flags & (bvx::kHit | bvx::kInvalid)) != (bf[i].flags & (bvx::kHit | bvx::kInvalid));
        }
        if (mismatches == 0) vacuous = nothingCompared(rays.size(), hits, bf);
    }
    if (bvx::Status s = writeHitFile(args.get("hits"), hits); !s) return fail(s.message());
    const double mrays = ms > 0 ? double(st.rays) / (ms * 1e3) : 0.0;
    if (args.has("json")) {
        Json j;
        j.beginObject().value("input", input).value("backend", backend).value("device", bld.deviceName()).value("rays_file", args.get("rays"));
        j.value("hits_file", args.get("hits")).value("any_hit", opt.anyHit).value("rays", (unsigned long long)st.rays);
        j.value("hits", (unsigned long long)st.hits).value("misses", (unsigned long long)(st.rays - st.hits - st.capped - st.invalid));
        j.value("capped", (unsigned long long)st.capped).value("invalid", (unsigned long long)st.invalid).value("trace_ms", ms).value("mrays_per_s", mrays);
        j.value("repeat", repeat).value("trace_ms_best", bestMs).value("mrays_per_s_best", bestMs > 0 ? double(st.rays) / (bestMs * 1e3) : 0.0);
        if (args.has("check")) j.value("mismatches", (unsigned long long)mismatches);
        j.endObject();
        std::printf("%s\n", j.str().c_str());
    } else {
        std::printf("traced %llu rays from %s (%s): %llu hits, %llu capped, %llu invalid in %.2f ms (%.3f Mrays/s); wrote %s\n",
                    (unsigned long long)st.rays, args.get("rays").c_str(), opt.anyHit ? "any hit" : "closest hit", (unsigned long long)st.hits,
                    (unsigned long long)st.capped, (unsigned long long)st.invalid, ms, mrays, args.get("hits").c_str());
        if (repeat > 1) std::printf("timing     median of %u traces; best %.2f ms\n", repeat, bestMs);
        if (args.has("check") && vacuous.empty())
            std::printf("check %s: %llu mismatches%s%s\n", mismatches ? "FAILED" : "passed", (unsigned long long)mismatches, first.empty() ? "" : ": ",
                        first.c_str());
    }
    if (!vacuous.empty()) return checkedNothing(vacuous);
    return mismatches == 0 ? 0 : 1;
}
}  // namespace

int runTrace(int argc, char** argv) {
    Args args;
    if (std::string e = args.parse(argc, argv, 2,
                                   {"resolution", "size", "camera", "mode", "backend", "out", "time", "device", "threads", "max-steps", "ao-rays", "subdiv",
                                    "rays", "hits", "write-rays", "repeat"},
                                   {"check", "json", "help", "vk-validation", "any-hit"});
        !e.empty())
        return fail(e + " (see --help)");
    if (args.has("help")) {
        std::fputs(kHelp, stdout);
        return 0;
    }
    if (args.positional().size() > 1) return fail("expected at most one SCENE, got " + std::to_string(args.positional().size()));
    if (!args.positional().empty() && args.positional()[0].empty()) return fail("SCENE is an empty file name");
    {
        // Outputs: regular files (or new), none the same file as an input or another output.
        std::vector<std::pair<std::string, std::string>> seen;
        if (!args.positional().empty()) seen.push_back({"SCENE", args.positional()[0]});
        if (args.has("rays")) seen.push_back({"--rays", args.get("rays")});
        for (const char* o : {"out", "write-rays", "hits"})
            if (args.has(o)) {
                const std::string opt = std::string("--") + o;
                if (std::string e = checkOutputFile(opt, args.get(o)); !e.empty()) return fail(e);
                if (std::string e = checkOutputDistinct(opt, args.get(o), seen); !e.empty()) return fail(e);
                seen.push_back({opt, args.get(o)});
            }
    }
    float animTime = 0;
    const bool animated = args.has("time");
    if (animated) {
        if (!parseFloats(args.get("time"), &animTime, 1)) return fail("--time expects seconds (a finite number within float range), got '" + args.get("time") + "'");
        if (args.positional().empty()) return fail("--time needs a SCENE file (a glTF animation or an OBJ cage with --subdiv)");
    }
    std::string err;
    const bool autoRes = args.get("resolution", "") == "auto";
    auto res = autoRes ? std::optional<unsigned long long>(256) : args.getUnsigned("resolution", 256, err);
    if (!res && err.find("out of range") != std::string::npos) return fail("resolution " + args.get("resolution") + " is out of range: it must be 4..2048");
    if (!res) return fail(err + " (--resolution takes N or auto)");
    if (*res < 4 || *res > 2048) return fail("resolution " + args.get("resolution") + " is out of range: it must be 4..2048");
    auto threads = args.getUnsignedIn("threads", 0, 0, 1024, err);
    if (!threads) return fail(err);
    auto maxSteps = args.getUnsignedIn("max-steps", 0, 0, 0xFFFFFFFFull, err);
    if (!maxSteps) return fail(err);
    auto aoRays = args.getUnsignedIn("ao-rays", 16, 1, 1024, err);
    if (!aoRays) return fail(err);
    auto repeat = args.getUnsignedIn("repeat", 1, 1, 100, err);
    if (!repeat) return fail(err);
    auto level = args.getUnsignedIn("subdiv", 0, 1, kMaxSubdivLevel, err);
    if (!level) return fail(err);
    const bvx::GridSpec gridSpec = autoRes ? bvx::GridSpec::autoSized() : bvx::GridSpec::fit(unsigned(*res));
    std::uint32_t width = 512, height = 512;
    if (args.has("size"))
        if (std::string e = parseSize(args.get("size"), width, height); !e.empty()) return fail(e);
    Mode mode = Mode::Shaded;
    if (args.has("mode") && !parseMode(args.get("mode"), mode))
        return fail("unknown mode '" + args.get("mode") + "' (normals, shaded, ao or heat)");
    if (mode == Mode::Ao && std::uint64_t(width) * height * *aoRays > kMaxTraceAoRays)
        return fail("--mode ao: " + std::to_string(width) + "x" + std::to_string(height) + " pixels x --ao-rays " + std::to_string(*aoRays) + " = " +
                    std::to_string(std::uint64_t(width) * height * *aoRays) + " rays, more than the limit of " + std::to_string(kMaxTraceAoRays));
    const std::string backend = args.get("backend", "cpu");
    if (backend != "cpu" && backend != "vulkan") return fail("unknown backend '" + backend + "' (cpu or vulkan)");
    float cam[10];
    if (args.has("camera")) {
        if (!parseFloats(args.get("camera"), cam, 10)) return fail("--camera expects ex,ey,ez,tx,ty,tz,ux,uy,uz,fov (10 finite numbers), got '" + args.get("camera") + "'");
        if (std::string e = checkCamera(cam); !e.empty()) return fail(e);
    }

    // Rays as data: read (and reject a bad file) before any build.
    const bool rayFile = args.has("rays");
    if (rayFile != args.has("hits")) return fail(rayFile ? "--rays needs --hits OUT" : "--hits needs --rays IN");
    if (args.has("any-hit") && !rayFile) return fail("--any-hit applies to --rays only");
    if (rayFile && (args.has("out") || args.has("mode") || args.has("camera") || args.has("write-rays")))
        return fail("--rays replaces the camera: --out, --mode, --camera and --write-rays do not apply");
    std::vector<bvx::Ray> fileRays;
    if (rayFile) {
        auto r = readRayFile(args.get("rays"));
        if (!r) return fail(r.status().message());
        fileRays = std::move(*r);
        // Exit 0 means something was traced: a hit file of no rays is no result.
        if (fileRays.empty()) return fail(args.get("rays") + ": the ray file holds 0 rays: nothing to trace");
    }

    const bool json = args.has("json");
    auto t0 = std::chrono::steady_clock::now();
    bvx::Scene scene;
    if (animated) {
        // loaded below, by the frame source
    } else if (args.positional().empty()) {
        scene = bvx::builtinScene();
    } else {
        auto loaded = loadSceneArgument(args.positional()[0]);
        if (!loaded) return fail(loaded.status().message());
        scene = std::move(loaded.value());
    }
    const double loadMs = since(t0);
    for (const auto& w : scene.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());

    auto vkMessageCount = std::make_shared<std::atomic<std::uint64_t>>(0);
    const bvx::BuilderDesc desc = builderDesc(args, backend, unsigned(*threads), vkMessageCount, err);
    if (!err.empty()) return fail(err);
    const std::atomic<std::uint64_t>& vkMessages = *vkMessageCount;
    std::unique_ptr<bvx::Builder> ownBuilder;
    std::unique_ptr<FrameSource> frames;
    bvx::Builder* bld = nullptr;
    const auto views = scene.views();
    if (animated) {
        FrameOptions fo;
        fo.path = args.positional()[0];
        fo.subdivLevel = int(*level);
        auto fs = FrameSource::create(fo, desc);
        if (!fs) return fail(fs.status().message());
        frames = std::move(*fs);
        if (bvx::Status s = frames->setTime(animTime); !s) return fail(fo.path + ": at t=" + fmtNum(animTime) + ": " + s.message());
        if (bvx::Status s = frames->scene().build(gridSpec); !s) return fail(fo.path + ": build failed: " + s.message());
        bld = &frames->scene().builder();
    } else {
        auto builder = bvx::Builder::create(desc);
        if (!builder) return fail(builder.status().message());
        ownBuilder = std::move(*builder);
        bld = ownBuilder.get();
        if (bvx::Status s = bld->build(views, gridSpec); !s) return fail(scene.source + ": build failed: " + s.message());
    }
    const bvx::BuildStats buildStats = bld->stats();

    std::unique_ptr<bvx::VulkanTracer> vkTracer;
    const bvx::Brickmap* map = nullptr;  // host copy: the CPU tracer's input, and --check's
    if (backend == "vulkan") {
        auto t = bvx::VulkanTracer::create(*bld);
        if (!t) return fail(t.status().message());
        vkTracer = std::move(t.value());
    }
    if (backend == "cpu" || args.has("check")) map = &bld->result();
    const unsigned nThreads = unsigned(*threads);
    TraceFn trace = [&](std::span<const bvx::Ray> r, std::span<bvx::Hit> h, const bvx::TraceOptions& o, bvx::TraceStats* st,
                        std::span<bvx::RayCost> c) -> bvx::Status {
        if (vkTracer) return vkTracer->trace(r, h, o, st, c);
        bvx::TraceOptions oo = o;
        oo.threads = nThreads;
        return bvx::traceRays(*map, r, h, oo, st, c);
    };

    if (rayFile) return replayRays(args, fileRays, trace, map, nThreads, unsigned(*repeat), frames ? frames->description() : scene.source, backend, *bld);

    bvx::Bounds bounds = bvx::computeBounds(views);
    if (animated)  // the deformed frame's own triangles
        for (const bvx::TriRecord& r : bld->result().triangles)
            for (const glm::vec3& p : {r.v0, r.v1, r.v2})
                if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) bounds.extend(p);
    bvx::Camera camera = bvx::defaultCamera(bounds, float(width) / float(height));
    if (args.has("camera")) {
        camera.eye = {cam[0], cam[1], cam[2]};
        camera.target = {cam[3], cam[4], cam[5]};
        camera.up = {cam[6], cam[7], cam[8]};
        camera.fovYDegrees = cam[9];
    }
    const auto rays = bvx::generatePrimaryRays(camera, width, height);
    if (args.has("write-rays"))
        if (bvx::Status s = writeRayFile(args.get("write-rays"), rays); !s) return fail(s.message());
    std::vector<bvx::Hit> hits(rays.size());
    std::vector<bvx::RayCost> costs(rays.size());
    bvx::TraceStats st;
    bvx::TraceOptions opt;
    opt.maxSteps = std::uint32_t(*maxSteps);
    // --repeat: the same rays traced N times (same hits each time); the median and the best time.
    std::vector<double> traceTimes, gpuTimes;
    for (unsigned long long k = 0; k < *repeat; ++k) {
        st = bvx::TraceStats{};
        t0 = std::chrono::steady_clock::now();
        if (bvx::Status s = trace(rays, hits, opt, &st, costs); !s) return fail("trace failed: " + s.message());
        traceTimes.push_back(since(t0));
        if (vkTracer) gpuTimes.push_back(vkTracer->lastDispatchMs());
    }
    const double traceMs = median(traceTimes), traceBestMs = *std::min_element(traceTimes.begin(), traceTimes.end());
    const double gpuMs = vkTracer ? median(gpuTimes) : 0.0;

    const bvx::GridDesc& g = bld->vulkanBuffers() ? bld->vulkanBuffers()->grid : bld->result().grid;
    const glm::vec3 ext = g.cellSize * glm::vec3(g.dims);
    ShadeParams sp;
    sp.mode = mode;
    sp.aoRays = unsigned(*aoRays);
    sp.aoDistance = 0.1f * glm::length(bounds.empty() ? ext : bounds.hi - bounds.lo);
    sp.offset = 1e-4f * glm::length(ext);
    sp.options = opt;
    Image img;
    img.width = width;
    img.height = height;
    ShadeInfo info;
    if (bvx::Status s = shade(sp, rays, hits, costs, trace, img, info); !s) return fail("shading failed: " + s.message());

    std::uint64_t mismatches = 0;
    std::string firstMismatch, vacuous;
    double checkMs = 0;
    if (args.has("check")) {
        if (!json) std::fprintf(stderr, "checking %zu rays by brute force over %zu triangles...\n", rays.size(), map->triangles.size());
        t0 = std::chrono::steady_clock::now();
        std::vector<bvx::Hit> bf(rays.size());
        bvx::TraceOptions bo;
        bo.threads = nThreads;
        if (bvx::Status s = bvx::traceRaysBruteForce(*map, rays, bf, bo); !s) return fail("brute-force check failed: " + s.message());
        checkMs = since(t0);
        mismatches = countMismatches(g, rays, hits, bf, firstMismatch);
        if (mismatches == 0) vacuous = nothingCompared(rays.size(), hits, bf);
    }
    if (args.has("out"))
        if (bvx::Status s = writePng(args.get("out"), img); !s) return fail(s.message());

    const double n = double(std::max<std::uint64_t>(st.rays, 1));
    const double mrays = traceMs > 0 ? double(st.rays) / (traceMs * 1e3) : 0.0;
    const std::string device = bld->deviceName();
    if (json) {
        Json j;
        j.beginObject();
        j.value("input", frames ? frames->description() : scene.source);
        j.value("backend", backend);
        j.value("device", device);
        j.value("mode", toString(mode));
        j.value("width", width);
        j.value("height", height);
        j.value("triangles", (unsigned long long)buildStats.acceptedTriangles);
        j.beginArray("grid_dims").value(nullptr, g.dims.x).value(nullptr, g.dims.y).value(nullptr, g.dims.z).endArray();
        j.value("rays", (unsigned long long)st.rays);
        j.value("hits", (unsigned long long)st.hits);
        j.value("capped", (unsigned long long)st.capped);
        j.value("invalid", (unsigned long long)st.invalid);
        j.value("repeat", (unsigned long long)*repeat);
        j.value("trace_ms", traceMs);
        j.value("mrays_per_s", mrays);
        j.value("trace_ms_best", traceBestMs);
        j.value("mrays_per_s_best", traceBestMs > 0 ? double(st.rays) / (traceBestMs * 1e3) : 0.0);
        if (vkTracer) {
            j.value("gpu_ms", gpuMs);
            j.value("gpu_mrays_per_s", gpuMs > 0 ? double(st.rays) / (gpuMs * 1e3) : 0.0);
        }
        j.value("mean_cells_per_ray", double(st.cellsVisited) / n);
        j.value("mean_subcells_per_ray", double(st.subCellsVisited) / n);
        j.value("mean_triangle_tests_per_ray", double(st.triangleTests) / n);
        j.value("max_steps", (unsigned long long)*maxSteps);
        j.beginObject("secondary");
        j.value("rays", (unsigned long long)info.secondaryRays);
        j.value("hits", (unsigned long long)info.secondary.hits);
        j.value("capped", (unsigned long long)info.secondary.capped);
        j.value("ms", info.secondaryMs);
        j.value("mrays_per_s", info.secondaryMs > 0 ? double(info.secondaryRays) / (info.secondaryMs * 1e3) : 0.0);
        j.endObject();
        if (mode == Mode::Heat) j.value("heat_scale", info.heatScale);
        j.value("build_ms", buildStats.hostMs);
        j.value("load_ms", loadMs);
        if (args.has("check")) {
            j.value("mismatches", (unsigned long long)mismatches);
            j.value("check_ms", checkMs);
            if (!firstMismatch.empty()) j.value("first_mismatches", firstMismatch);
        }
        if (args.has("vk-validation")) j.value("validation_messages", (unsigned long long)vkMessages.load());
        if (args.has("out")) j.value("out", args.get("out"));
        j.endObject();
        std::printf("%s\n", j.str().c_str());
    } else {
        std::printf("scene      %s (%llu triangles), grid %u x %u x %u cells\n", (frames ? frames->description() : scene.source).c_str(),
                    (unsigned long long)buildStats.acceptedTriangles, g.dims.x, g.dims.y, g.dims.z);
        std::printf("backend    %s on %s\n", backend.c_str(), device.c_str());
        std::printf("primary    %llu rays, %llu hits, %llu capped, %llu invalid in %.2f ms: %.3f Mrays/s", (unsigned long long)st.rays,
                    (unsigned long long)st.hits, (unsigned long long)st.capped, (unsigned long long)st.invalid, traceMs, mrays);
        if (vkTracer) std::printf(" (GPU %.2f ms)", gpuMs);
        if (*repeat > 1) std::printf(" (median of %llu; best %.2f ms)", (unsigned long long)*repeat, traceBestMs);
        std::printf("\ncost/ray   %.2f cells, %.2f sub-cells, %.2f triangle tests\n", double(st.cellsVisited) / n,
                    double(st.subCellsVisited) / n, double(st.triangleTests) / n);
        if (info.secondaryRays)
            std::printf("secondary  %llu %s rays in %.2f ms: %.3f Mrays/s\n", (unsigned long long)info.secondaryRays,
                        mode == Mode::Shaded ? "shadow" : "ao", info.secondaryMs,
                        info.secondaryMs > 0 ? double(info.secondaryRays) / (info.secondaryMs * 1e3) : 0.0);
        if (args.has("check") && vacuous.empty())
            std::printf("check      %s: %llu mismatches in %zu rays (%.0f ms)%s%s\n", mismatches ? "FAILED" : "passed",
                        (unsigned long long)mismatches, rays.size(), checkMs, firstMismatch.empty() ? "" : ": ", firstMismatch.c_str());
        if (args.has("out")) std::printf("wrote      %s (%s)\n", args.get("out").c_str(), toString(mode));
    }
    if (!vacuous.empty()) return checkedNothing(vacuous);
    return mismatches == 0 && vkMessages == 0 ? 0 : 1;
}

}  // namespace bvxtool
