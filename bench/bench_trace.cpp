// bench_trace: Mrays/s of the brickmap tracer on the CPU and on Vulkan beside Embree 3
// (rtcIntersect1 / rtcOccluded1) on the same rays and the same triangles, in one run: primary
// rays from a camera, shadow rays (any hit) towards a light and AO rays (any hit, max distance)
// from the primary hits. Scene: N instances of a model on a grid (default 20 CesiumMan, 93k
// triangles). Build times are printed too: the brickmap's point is that it rebuilds every frame.
// The rays are those of `brickvox bench --scene` (tools/bench_rays.h), which also measures Embree's
// dynamic LOW/LOW build, refit and packets, OpenVDB and a naive voxelizer: prefer it.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <embree3/rtcore.h>
#include <glm/geometric.hpp>

#include <brickvox/builder.h>
#include <brickvox/io.h>
#include <brickvox/trace.h>
#include <brickvox/trace_vulkan.h>

#include "args.h"
#include "bench_rays.h"
#include "json.h"

namespace {

using namespace bvx;
using Clock = std::chrono::steady_clock;

const char* kHelp =
    "usage: bench_trace [options]\n"
    "  --scene FILE       model to instance (default: CesiumMan from the shared assets; built-in scene if missing)\n"
    "  --instances N      copies on a grid (default 20)\n"
    "  --resolution N     brickmap sub-cells along the longest axis (default 256)\n"
    "  --size WxH         primary rays (default 1024x768)\n"
    "  --ao N             AO rays per primary hit (default 4)\n"
    "  --repeat N         timed runs per measurement, best is kept (default 3)\n"
    "  --threads N        CPU threads for brickvox and Embree (default: all cores)\n"
    "  --no-vulkan        skip the Vulkan backend\n"
    "  --json             one JSON object instead of the table\n";

double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

Scene crowd(const Scene& model, unsigned n) {
    Scene s;
    s.source = model.source + " x" + std::to_string(n);
    const Bounds b = computeBounds(model.views());
    const glm::vec3 ext = b.hi - b.lo;
    const float step = 1.15f * std::max(ext.x, ext.z);
    const unsigned cols = unsigned(std::ceil(std::sqrt(double(n) * 1.25)));
    for (unsigned i = 0; i < n; ++i)
        for (const Mesh& m : model.meshes) {
            Mesh c = m;
            const glm::vec3 off(float(i % cols) * step, 0.0f, float(i / cols) * step);
            for (auto& p : c.positions) p += off;
            s.meshes.push_back(std::move(c));
        }
    return s;
}

struct RaySet {
    const char* name;
    std::vector<Ray> rays;
    bool anyHit;
};

// Embree 3 over the brickmap's own triangle records.
struct EmbreeScene {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    double buildMs = 0;
    explicit EmbreeScene(const Brickmap& map) {
        device = rtcNewDevice(nullptr);
        scene = rtcNewScene(device);
        RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        const std::size_t n = map.triangles.size();
        auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * n));
        auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), n));
        for (std::size_t i = 0; i < n; ++i) {
            const TriRecord& t = map.triangles[i];
            const glm::vec3 p[3] = {t.v0, t.v1, t.v2};
            for (int k = 0; k < 3; ++k)
                for (int c = 0; c < 3; ++c) v[9 * i + 3 * k + c] = std::isfinite(p[k][c]) ? p[k][c] : 0.0f;
            idx[3 * i] = unsigned(3 * i), idx[3 * i + 1] = unsigned(3 * i + 1), idx[3 * i + 2] = unsigned(3 * i + 2);
        }
        rtcCommitGeometry(g);
        rtcAttachGeometry(scene, g);
        rtcReleaseGeometry(g);
        const auto t0 = Clock::now();
        rtcCommitScene(scene);
        buildMs = msSince(t0);
    }
    ~EmbreeScene() {
        rtcReleaseScene(scene);
        rtcReleaseDevice(device);
    }
    // Closest (or any) hit of every ray on `threads` threads; fills Hit.flags / tri / t.
    void trace(const std::vector<Ray>& rays, std::vector<Hit>& out, bool anyHit, unsigned threads) const {
        std::atomic<std::size_t> next{0};
        constexpr std::size_t kBlock = 256;
        auto work = [&] {
            RTCIntersectContext ctx;
            rtcInitIntersectContext(&ctx);
            for (std::size_t b; (b = next.fetch_add(kBlock)) < rays.size();)
                for (std::size_t i = b; i < std::min(rays.size(), b + kBlock); ++i) {
                    const Ray& r = rays[i];
                    RTCRayHit rh;
                    rh.ray.org_x = r.origin.x, rh.ray.org_y = r.origin.y, rh.ray.org_z = r.origin.z;
                    rh.ray.dir_x = r.dir.x, rh.ray.dir_y = r.dir.y, rh.ray.dir_z = r.dir.z;
                    rh.ray.tnear = r.tmin, rh.ray.tfar = r.tmax, rh.ray.time = 0.0f;
                    rh.ray.mask = 0xFFFFFFFFu, rh.ray.id = 0, rh.ray.flags = 0;
                    Hit h{};
                    if (anyHit) {
                        rtcOccluded1(scene, &ctx, &rh.ray);
                        h.flags = rh.ray.tfar < 0.0f ? kHit : 0u;
                    } else {
                        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                        rtcIntersect1(scene, &ctx, &rh);
                        h.flags = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID ? kHit : 0u;
                        h.tri = rh.hit.primID, h.t = rh.ray.tfar;
                    }
                    out[i] = h;
                }
        };
        std::vector<std::thread> pool;
        for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
        work();
        for (auto& th : pool) th.join();
    }
};

struct Row {
    std::string kind;
    std::size_t rays = 0;
    double cpuMs = 0, vkMs = 0, vkGpuMs = 0, embreeMs = 0;
    double agreeCpuEmbree = 0;  // fraction of rays where hit/miss (and, for closest hits, tri or t) agree
    double vkEqualsCpu = 0;     // fraction of identical hits, Vulkan vs CPU tracer
    double meanTests = 0, meanCells = 0, meanSubCells = 0;
};

double mrays(std::size_t n, double ms) { return ms > 0 ? double(n) / (ms * 1e3) : 0.0; }

}  // namespace

int main(int argc, char** argv) {
    bvxtool::Args args;
    if (std::string e = args.parse(argc, argv, 1, {"scene", "instances", "resolution", "size", "ao", "repeat", "threads"},
                                   {"no-vulkan", "json", "help"});
        !e.empty()) {
        std::fprintf(stderr, "bench_trace: %s\n%s", e.c_str(), kHelp);
        return 2;
    }
    if (args.has("help")) {
        std::fputs(kHelp, stdout);
        return 0;
    }
    std::string err;
    const auto instances = args.getUnsigned("instances", 20, err), res = args.getUnsigned("resolution", 256, err),
               ao = args.getUnsigned("ao", 4, err), repeat = args.getUnsigned("repeat", 3, err), thr = args.getUnsigned("threads", 0, err);
    unsigned w = 1024, h = 768;
    if (args.has("size") && std::sscanf(args.get("size").c_str(), "%ux%u", &w, &h) != 2) err = "--size expects WxH";
    if (!instances || !res || !ao || !repeat || !thr || !err.empty() || *instances < 1 || *repeat < 1 || w < 1 || h < 1) {
        std::fprintf(stderr, "bench_trace: %s\n", err.empty() ? "bad option value" : err.c_str());
        return 2;
    }
    const unsigned threads = *thr ? unsigned(*thr) : std::max(1u, std::thread::hardware_concurrency());
    const bool json = args.has("json");

    const std::string path = args.get("scene", std::string(BRICKVOX_ASSETS) + "/gltf/CesiumMan/CesiumMan.glb");
    auto loaded = loadScene(path);
    if (!loaded && args.has("scene")) {
        std::fprintf(stderr, "bench_trace: %s\n", loaded.status().message().c_str());
        return 2;
    }
    const Scene scene = crowd(loaded ? loaded.value() : builtinScene(), unsigned(*instances));
    const auto views = scene.views();

    BuilderDesc cd;
    cd.threads = threads;
    auto cpuB = Builder::create(cd);
    if (!cpuB || !(*cpuB)->build(views, GridSpec::fit(unsigned(*res)))) {
        std::fprintf(stderr, "bench_trace: CPU build failed\n");
        return 2;
    }
    const Brickmap& map = (*cpuB)->result();
    const double cpuBuildMs = (*cpuB)->stats().hostMs;

    std::unique_ptr<Builder> vkB;
    std::unique_ptr<VulkanTracer> vkT;
    double vkBuildMs = 0;
    if (!args.has("no-vulkan")) {
        BuilderDesc vd;
        vd.backend = Backend::Vulkan;
        auto b = Builder::create(vd);
        if (b && (*b)->build(views, GridSpec::fit(unsigned(*res)))) {
            vkB = std::move(b.value());
            vkBuildMs = vkB->stats().totalMs;
            auto t = VulkanTracer::create(*vkB);
            if (t) vkT = std::move(t.value());
        }
        if (!vkT) std::fprintf(stderr, "bench_trace: no Vulkan backend (%s); skipped\n", b ? "tracer" : b.status().message().c_str());
    }
    const EmbreeScene embree(map);

    // Rays: primary from the default camera; shadow and AO from the CPU tracer's primary hits.
    const Bounds bounds = computeBounds(views);
    const std::vector<Ray> primary = generatePrimaryRays(defaultCamera(bounds, float(w) / float(h)), w, h);
    std::vector<Hit> ph(primary.size());
    (void)traceRays(map, primary, ph, {});  // hits sized to the rays: cannot fail
    const glm::vec3 ext = map.grid.cellSize * glm::vec3(map.grid.dims);
    RaySet sets[3] = {{"primary", primary, false}, {"shadow", {}, true}, {"ao", {}, true}};
    bvxtool::secondaryRays(primary, ph, 1e-4f * glm::length(ext), 0.1f * glm::length(bounds.hi - bounds.lo), unsigned(*ao), sets[1].rays,
                           sets[2].rays);

    std::vector<Row> rows;
    for (const RaySet& s : sets) {
        Row row;
        row.kind = s.name;
        row.rays = s.rays.size();
        std::vector<Hit> cpu(s.rays.size()), gpu(s.rays.size()), emb(s.rays.size());
        TraceOptions o;
        o.anyHit = s.anyHit;
        o.threads = threads;
        TraceStats st;
        (void)traceRays(map, s.rays, cpu, o, &st);  // warm-up, and the cost statistics (sized to the rays: cannot fail)
        const double n = double(std::max<std::size_t>(s.rays.size(), 1));
        row.meanCells = double(st.cellsVisited) / n, row.meanSubCells = double(st.subCellsVisited) / n, row.meanTests = double(st.triangleTests) / n;
        row.cpuMs = row.vkMs = row.vkGpuMs = row.embreeMs = 1e300;
        embree.trace(s.rays, emb, s.anyHit, threads);  // warm-up
        if (vkT) (void)vkT->trace(s.rays, gpu, o);
        for (unsigned r = 0; r < *repeat; ++r) {
            auto t0 = Clock::now();
            (void)traceRays(map, s.rays, cpu, o);
            row.cpuMs = std::min(row.cpuMs, msSince(t0));
            t0 = Clock::now();
            embree.trace(s.rays, emb, s.anyHit, threads);
            row.embreeMs = std::min(row.embreeMs, msSince(t0));
            if (vkT) {
                t0 = Clock::now();
                if (Status vs = vkT->trace(s.rays, gpu, o); !vs) {
                    std::fprintf(stderr, "bench_trace: Vulkan trace failed: %s\n", vs.message().c_str());
                    vkT.reset();
                    continue;
                }
                row.vkMs = std::min(row.vkMs, msSince(t0));
                row.vkGpuMs = std::min(row.vkGpuMs, vkT->lastDispatchMs());
            }
        }
        std::size_t agree = 0, same = 0;
        for (std::size_t i = 0; i < s.rays.size(); ++i) {
            bool ok = (cpu[i].flags & kHit) == (emb[i].flags & kHit);
            if (ok && !s.anyHit && (cpu[i].flags & kHit) && cpu[i].tri != emb[i].tri)
                ok = std::fabs(cpu[i].t - emb[i].t) <= 1e-4f * std::max(1.0f, std::fabs(cpu[i].t));
            agree += ok;
            same += vkT && gpu[i].flags == cpu[i].flags && gpu[i].tri == cpu[i].tri;
        }
        row.agreeCpuEmbree = double(agree) / n;
        row.vkEqualsCpu = vkT ? double(same) / n : 0.0;
        if (!vkT) row.vkMs = row.vkGpuMs = 0;
        rows.push_back(row);
    }

    const std::string vkDevice = vkB ? vkB->deviceName() : "none";
    if (json) {
        bvxtool::Json j;
        j.beginObject();
        j.value("scene", scene.source);
        j.value("triangles", (unsigned long long)map.triangles.size());
        j.beginArray("grid_dims").value(nullptr, map.grid.dims.x).value(nullptr, map.grid.dims.y).value(nullptr, map.grid.dims.z).endArray();
        j.value("threads", threads);
        j.value("vulkan_device", vkDevice);
        j.beginObject("build_ms").value("brickmap_cpu", cpuBuildMs).value("brickmap_vulkan_gpu", vkBuildMs).value("embree", embree.buildMs).endObject();
        j.beginArray("rows");
        for (const Row& r : rows) {
            j.beginObject();
            j.value("kind", r.kind);
            j.value("rays", (unsigned long long)r.rays);
            j.value("cpu_mrays_per_s", mrays(r.rays, r.cpuMs));
            j.value("vulkan_mrays_per_s", mrays(r.rays, r.vkMs));
            j.value("vulkan_gpu_mrays_per_s", mrays(r.rays, r.vkGpuMs));
            j.value("embree_mrays_per_s", mrays(r.rays, r.embreeMs));
            j.value("cpu_over_embree", r.embreeMs > 0 && r.cpuMs > 0 ? r.embreeMs / r.cpuMs : 0.0);
            j.value("vulkan_over_embree", r.embreeMs > 0 && r.vkMs > 0 ? r.embreeMs / r.vkMs : 0.0);
            j.value("agreement_cpu_embree", r.agreeCpuEmbree);
            j.value("vulkan_equals_cpu", r.vkEqualsCpu);
            j.value("mean_cells", r.meanCells);
            j.value("mean_subcells", r.meanSubCells);
            j.value("mean_triangle_tests", r.meanTests);
            j.endObject();
        }
        j.endArray();
        j.endObject();
        std::printf("%s\n", j.str().c_str());
        return 0;
    }
    std::printf("scene %s: %zu triangles, brickmap %u x %u x %u cells (resolution %llu), %u CPU threads, Vulkan: %s\n",
                scene.source.c_str(), map.triangles.size(), map.grid.dims.x, map.grid.dims.y, map.grid.dims.z,
                (unsigned long long)*res, threads, vkDevice.c_str());
    std::printf("build: brickmap CPU %.1f ms, brickmap Vulkan %.1f ms (GPU), Embree BVH %.1f ms\n\n", cpuBuildMs, vkBuildMs, embree.buildMs);
    std::printf("%-8s %9s | %10s %10s %10s %10s | %9s %9s | %7s %7s | %6s %6s %6s\n", "rays", "count", "bvx cpu", "bvx vk",
                "bvx vk gpu", "embree", "cpu/emb", "vk/emb", "agree", "vk=cpu", "cells", "subs", "tests");
    std::printf("%-8s %9s | %43s | %19s | %15s | %20s\n", "", "", "Mrays/s (best of runs)", "speed ratio", "fraction", "mean per ray");
    for (const Row& r : rows)
        std::printf("%-8s %9zu | %10.3f %10.3f %10.3f %10.3f | %9.3f %9.3f | %7.4f %7.4f | %6.2f %6.2f %6.2f\n", r.kind.c_str(), r.rays,
                    mrays(r.rays, r.cpuMs), mrays(r.rays, r.vkMs), mrays(r.rays, r.vkGpuMs), mrays(r.rays, r.embreeMs),
                    r.cpuMs > 0 ? r.embreeMs / r.cpuMs : 0.0, r.vkMs > 0 ? r.embreeMs / r.vkMs : 0.0, r.agreeCpuEmbree, r.vkEqualsCpu,
                    r.meanCells, r.meanSubCells, r.meanTests);
    return 0;
}
