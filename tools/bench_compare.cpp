// brickvox bench --scene: brickvox against Embree 3, OpenVDB and a naive voxelizer in one run, on
// the same triangles and the same rays (see kHelp and the README's bench section).
#include <algorithm>
#include <cstdio>
#include <string>
#include <thread>

#include <brickvox/trace_vulkan.h>

#include "args.h"
#include "bench_measure.h"
#include "builder_options.h"
#include "input_limits.h"
#include "bench_plot.h"
#include "bench_rays.h"
#include "commands.h"
#include "json.h"

namespace bvxtool {

namespace {
const char* kHelp =
    "usage: brickvox bench --scene crowd|subdiv|builtin|stadium|town|FILE [options]\n"
    "\n"
    "Measures brickvox against its peers in one process, on the same triangles and the same rays, with\n"
    "all cores: per frame brickvox's deform + build (per stage), Embree 3's BVH (dynamic scene at\n"
    "LOW/LOW quality, refit, and the default SAH build for reference), OpenVDB's unsigned distance field\n"
    "at the sub-cell size, and a naive exact voxelizer (every sub-cell of each triangle's bounds tested);\n"
    "then primary rays from a camera framing the scene, shadow and ambient-occlusion rays from their hits,\n"
    "through brickvox and Embree (rtcIntersect1 / rtcOccluded1, and rtcIntersect8/16 packets for the\n"
    "primaries). Prints medians after a warm-up and the ratios brickvox / peer (< 1: brickvox faster).\n"
    "\n"
    "scenes:\n"
    "  crowd              --instances CesiumMan copies on a square grid, each playing its animation\n"
    "                     (20 by default: 93,440 triangles), skinned by the library every frame\n"
    "  subdiv             the OpenSubdiv pawn cage refined to --subdiv-level (3: 75,264 triangles), waving\n"
    "  builtin            the built-in static scene (37,484 triangles)\n"
    "  stadium, town      the teapot in a stadium (36,160 triangles) and the town (1,113,440: a procedural\n"
    "                     level and 20 CesiumMen at the bind pose), from the assets, static\n"
    "  FILE               a .gltf, .glb or .obj file, static at the bind pose\n"
    "\n"
    "options:\n"
    "  --resolution N     sub-cells along the longest axis of the fitted grid, 128..1024 (default 256)\n"
    "  --repeat N         timed frames and trace runs, 1..100 (default 5)\n"
    "  --warmup N         frames before the timed ones, 1..10 (default 1)\n"
    "  --size WxH         primary rays, 1..8192 each, W*H*(2+ao) at most 67108864 (default 1024x768)\n"
    "  --ao N             AO rays per primary hit, 1..64 (default 4)\n"
    "  --threads N        CPU threads of every peer, 0 = all cores (default 0)\n"
    "  --backends LIST    cpu or cpu,vulkan: also the Vulkan backend's build and trace (default cpu)\n"
    "  --device N|NAME    Vulkan device by index (0..65535) or name substring\n"
    "  --assets DIR       models folder (default ../shared/assets)\n"
    "  --instances N      crowd copies, 1..1000 (default 20)\n"
    "  --subdiv-level L   subdiv scene level, 1..4 (default 3)\n"
    "  --vdb-band N       OpenVDB band half width in voxels, 1..10 (default 3, OpenVDB's default)\n"
    "  --no-openvdb       skip OpenVDB (its UDF is the slowest peer)\n"
    "  --plot DIR         also write PNG charts to DIR: build time against triangle count (a knot\n"
    "                     tessellated to 1k..1M triangles, log-log) and against resolution (this scene's\n"
    "                     last frame at 128..1024), and the per-stage breakdown\n"
    "  --json             one JSON object (build_ms, stages_ms, trace_mrays, frame_ms, ratios, ...)\n"
    "  --help             this text\n"
    "\n"
    "build_ms.brickvox is the build alone (BuildStats::hostMs); build_ms.brickvox_deform is the rest of\n"
    "the animated frame (pose, skinning, instancing), which the peers get for free: they read the frame's\n"
    "triangles from brickvox's result. frame_ms = build + primary + shadow (Embree: its LOW/LOW build and\n"
    "rays on that BVH). A progress line goes to stderr when it is a terminal.\n"
    "exit status: 0 success, 2 bad usage, missing models or a failed build (the Vulkan one included)\n";

int fail(const std::string& msg) {
    std::fprintf(stderr, "brickvox bench: %s\n", msg.c_str());
    return 2;
}

bool parseSize(const std::string& s, std::uint32_t& w, std::uint32_t& h) {
    const std::size_t x = s.find_first_of("xX");
    unsigned long long a = 0, b = 0;
    if (x == std::string::npos || !parseUnsigned(s.substr(0, x), a) || !parseUnsigned(s.substr(x + 1), b)) return false;
    if (a < 1 || b < 1 || a > 8192 || b > 8192) return false;
    w = std::uint32_t(a), h = std::uint32_t(b);
    return true;
}

// Peer time / brickvox time as the issue defines the ratios: brickvox ms / peer ms.
double ratio(double bvxMs, double peerMs) { return bvxMs > 0 && peerMs > 0 ? bvxMs / peerMs : -1.0; }
double mr(const TraceTimes& t, double ms) { return ms > 0 ? mraysPerSecond(t.rays, ms) : -1.0; }

// Vulkan: the same frames' deform + build and the same rays, when --backends names it.
struct VulkanRun {
    std::string device, error;
    double hostMs = -1, gpuMs = -1;
    std::map<std::string, double> stages;
    double primary = -1, shadow = -1, ao = -1, primaryGpu = -1, shadowGpu = -1, aoGpu = -1;  // ms
};

VulkanRun runVulkan(const std::string& which, const BenchSceneOptions& so, const bvx::BuilderDesc& base, const bvx::GridSpec& spec,
                    unsigned warmup, unsigned repeat, const RaySets& rays, Progress& progress) {
    VulkanRun v;
    bvx::BuilderDesc d = base;
    d.backend = bvx::Backend::Vulkan;
    auto scene = BenchScene::create(which, so, d);
    if (!scene) {
        v.error = scene.status().message();
        return v;
    }
    std::vector<double> host, gpu;
    std::map<std::string, std::vector<double>> stages;
    for (unsigned f = 0; f < warmup + repeat; ++f) {
        progress.update("vulkan frame %u/%u", f + 1, warmup + repeat);
        double total = 0;
        if (bvx::Status st = (*scene)->buildFrame(0.1 * f, spec, total); !st) {
            v.error = st.message();
            return v;
        }
        if (f < warmup) continue;
        host.push_back(total);
        gpu.push_back((*scene)->builder().stats().totalMs);
        for (const auto& s : (*scene)->builder().stats().stages) stages[s.stage].push_back(s.ms);
    }
    v.device = (*scene)->builder().deviceName();
    v.hostMs = median(host), v.gpuMs = median(gpu);
    for (auto& [k, x] : stages) v.stages[k] = median(x);
    auto tracer = bvx::VulkanTracer::create((*scene)->builder());
    if (!tracer) {
        v.error = tracer.status().message();
        return v;
    }
    auto timeSet = [&](const std::vector<bvx::Ray>& r, bool anyHit, double& wall, double& gpuMs) {
        std::vector<bvx::Hit> hits(r.size());
        bvx::TraceOptions o;
        o.anyHit = anyHit;
        std::vector<double> w, g;
        for (unsigned i = 0; i <= repeat; ++i) {
            const auto t0 = std::chrono::steady_clock::now();
            if (bvx::Status st = (*tracer)->trace(r, hits, o); !st) {
                v.error = st.message();
                return;
            }
            if (i == 0) continue;
            w.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
            g.push_back((*tracer)->lastDispatchMs());
        }
        wall = median(w), gpuMs = median(g);
    };
    progress.update("vulkan trace");
    timeSet(rays.primary, false, v.primary, v.primaryGpu);
    timeSet(rays.shadow, true, v.shadow, v.shadowGpu);
    timeSet(rays.ao, true, v.ao, v.aoGpu);
    return v;
}

// A time in ms, or null in JSON when the peer did not run.
void msValue(Json& j, const char* key, double ms) { ms >= 0 ? j.value(key, ms) : j.value(key, std::nan("")); }

}  // namespace

int runBenchScene(int argc, char** argv) {
    Args args;
    if (std::string e = args.parse(argc, argv, 2,
                                   {"scene", "resolution", "repeat", "warmup", "size", "ao", "threads", "backends", "device", "assets",
                                    "instances", "subdiv-level", "vdb-band", "plot"},
                                   {"json", "help", "no-openvdb"});
        !e.empty())
        return fail(e + " (see --help)");
    if (args.has("help")) {
        std::fputs(kHelp, stdout);
        return 0;
    }
    if (!args.positional().empty()) return fail("unexpected argument '" + args.positional()[0] + "' (the scene goes after --scene)");
    std::string err;
    const auto res = args.getUnsigned("resolution", 256, err), repeat = args.getUnsigned("repeat", 5, err),
               warmup = args.getUnsigned("warmup", 1, err), ao = args.getUnsigned("ao", 4, err), thr = args.getUnsigned("threads", 0, err),
               inst = args.getUnsigned("instances", 20, err), level = args.getUnsigned("subdiv-level", 3, err),
               band = args.getUnsigned("vdb-band", 3, err);
    if (!res || !repeat || !warmup || !ao || !thr || !inst || !level || !band) return fail(err);
    struct Range {
        const char* name;
        unsigned long long v, lo, hi;
    };
    for (const Range& r : {Range{"resolution", *res, 128, 1024}, Range{"repeat", *repeat, 1, 100}, Range{"warmup", *warmup, 1, 10},
                           Range{"ao", *ao, 1, 64}, Range{"threads", *thr, 0, 256}, Range{"instances", *inst, 1, 1000},
                           Range{"subdiv-level", *level, 1, 4}, Range{"vdb-band", *band, 1, 10}})
        if (r.v < r.lo || r.v > r.hi)
            return fail("--" + std::string(r.name) + " must be " + std::to_string(r.lo) + ".." + std::to_string(r.hi) + ", got " + std::to_string(r.v));
    std::uint32_t width = 1024, height = 768;
    if (args.has("size") && !parseSize(args.get("size"), width, height))
        return fail("--size expects WxH with 1..8192 pixels each, got '" + args.get("size") + "'");
    // The rays and their hits are held for every peer: W*H primary, as many shadow, W*H*ao AO rays at most.
    if (const std::uint64_t rays = std::uint64_t(width) * height * (2 + *ao); rays > kMaxBenchRays)
        return fail("--size " + std::to_string(width) + "x" + std::to_string(height) + " with --ao " + std::to_string(*ao) + " makes up to " +
                    std::to_string(rays) + " rays (W*H*(2+ao)), more than the limit of " + std::to_string(kMaxBenchRays));
    else if (std::string e = checkMemory("--size and --ao", rays * kBenchBytesPerRay); !e.empty())
        return fail(e);
    if (args.has("plot")) {
        namespace fs = std::filesystem;
        std::error_code ec;
        const auto st = fs::status(args.get("plot"), ec);
        if (args.get("plot").empty()) return fail("--plot needs a directory, got ''");
        if (!ec && st.type() != fs::file_type::not_found && st.type() != fs::file_type::directory)
            return fail("--plot " + args.get("plot") + ": is " + fileKind(st.type()) + ", not a directory");
    }
    bool wantVulkan = false;
    {
        const std::string list = args.get("backends", "cpu") + ",";
        for (std::size_t p = 0, q; (q = list.find(',', p)) != std::string::npos; p = q + 1) {
            const std::string b = list.substr(p, q - p);
            if (b == "vulkan") wantVulkan = true;
            else if (b != "cpu") return fail("--backends takes cpu and vulkan, comma-separated; got '" + b + "'");
        }
    }
    const std::string which = args.get("scene");
    if (which.empty()) return fail("--scene needs crowd, subdiv, builtin, stadium, town or a FILE");
    const unsigned threads = *thr ? unsigned(*thr) : std::max(1u, std::thread::hardware_concurrency());
    const bool json = args.has("json");

    BenchSceneOptions so;
    so.assets = args.get("assets", "../shared/assets");
    so.instances = unsigned(*inst);
    so.subdivLevel = int(*level);
    bvx::BuilderDesc desc;
    desc.threads = threads;
    if (std::string e = applyDevice(args, desc.vulkan); !e.empty()) return fail(e);
    auto scene = BenchScene::create(which, so, desc);
    if (!scene) return fail(scene.status().message());
    const bvx::GridSpec spec = bvx::GridSpec::fit(unsigned(*res));

    Progress progress;
    FrameLoop loop;
    loop.warmup = unsigned(*warmup), loop.repeat = unsigned(*repeat), loop.threads = threads, loop.vdbBand = float(*band);
    loop.peers.openvdb = !args.has("no-openvdb");
    BuildMedians bm;
    LastFrame last;
    if (bvx::Status st = measureBuilds(**scene, spec, loop, progress, bm, last); !st) {
        progress.done();
        return fail("build failed: " + st.message());
    }

    const bvx::Brickmap& map = (*scene)->builder().result();
    progress.update("rays");
    const RaySets rays = makeRays(map, last.vertices, width, height, unsigned(*ao), threads);
    // Shadow and AO rays start at primary hits: with none, their times and ratios would be of
    // rays never traced, reported as measured.
    if (rays.primary.empty() || rays.shadow.empty() || (*ao > 0 && rays.ao.empty())) {
        progress.done();
        return fail("nothing to compare: " + std::to_string(rays.primary.size()) + " primary rays, " + std::to_string(rays.shadow.size()) +
                    " shadow and " + std::to_string(rays.ao.size()) + " AO rays (they start where primary rays hit): no time or ratio "
                    "of rays never traced is reported (a scene without area, or a camera that does not see it)");
    }
    progress.update("tracing primary rays");
    const TraceTimes tp = measureTrace(map, last, rays.primary, false, width, height, unsigned(*repeat), threads);
    progress.update("tracing shadow rays");
    const TraceTimes ts = measureTrace(map, last, rays.shadow, true, 0, 0, unsigned(*repeat), threads);
    progress.update("tracing AO rays");
    const TraceTimes ta = measureTrace(map, last, rays.ao, true, 0, 0, unsigned(*repeat), threads);
    VulkanRun vk;
    if (wantVulkan) vk = runVulkan(which, so, desc, spec, unsigned(*warmup), unsigned(*repeat), rays, progress);

    PlotData plots;
    if (args.has("plot")) {
        PlotRequest pr;
        pr.dir = args.get("plot");
        pr.resolution = unsigned(*res);
        pr.loop = loop;
        pr.loop.repeat = std::min(3u, loop.repeat);
        pr.sceneSoup.assign(last.vertices.begin(), last.vertices.end() - 1);
        pr.sceneName = which;
        if (bvx::Status st = writePlots(pr, desc, progress, plots); !st) {
            progress.done();
            return fail(st.message());
        }
    }
    progress.done();

    const double frameBvx = bm.brickvox + tp.brickvox + ts.brickvox;
    const double frameEmb = bm.embreeLow >= 0 && tp.embree >= 0 ? bm.embreeLow + tp.embree + ts.embree : -1.0;
    if (json) {
        Json j;
        j.beginObject().value("scene", which).value("input", (*scene)->description()).value("triangles", (unsigned long long)bm.triangles);
        j.value("resolution", unsigned(*res));
        j.beginArray("grid_dims").value(nullptr, bm.grid.dims.x).value(nullptr, bm.grid.dims.y).value(nullptr, bm.grid.dims.z).endArray();
        j.value("subcell_size", double(bm.grid.cellSize) / 4.0).value("threads", threads).value("warmup", unsigned(*warmup)).value("repeat", unsigned(*repeat));
        j.beginObject("build_ms");
        msValue(j, "brickvox", bm.brickvox);
        msValue(j, "brickvox_deform", bm.deform);
        msValue(j, "embree_low", bm.embreeLow);
        msValue(j, "embree_refit", bm.embreeRefit);
        msValue(j, "embree_sah", bm.embreeSah);
        msValue(j, "openvdb_udf", bm.openvdb);
        msValue(j, "naive", bm.naive);
        j.endObject().beginObject("stages_ms");
        for (auto& [k, v] : bm.stages) j.value(k.c_str(), v);
        j.endObject();
        j.beginObject("rays").value("width", width).value("height", height).value("primary", (unsigned long long)tp.rays)
            .value("shadow", (unsigned long long)ts.rays).value("ao", (unsigned long long)ta.rays).endObject();
        j.beginObject("trace_mrays");
        j.value("brickvox_primary", mr(tp, tp.brickvox)).value("embree_primary", mr(tp, tp.embree));
        j.value("brickvox_shadow", mr(ts, ts.brickvox)).value("embree_shadow", mr(ts, ts.embree));
        j.value("brickvox_ao", mr(ta, ta.brickvox)).value("embree_ao", mr(ta, ta.embree));
        j.value("embree_primary_packet8", mr(tp, tp.embreePacket8)).value("embree_primary_packet16", mr(tp, tp.embreePacket16));
        j.value("embree_sah_primary", mr(tp, tp.embreeSah)).value("embree_sah_shadow", mr(ts, ts.embreeSah)).value("embree_sah_ao", mr(ta, ta.embreeSah));
        j.endObject();
        j.beginObject("frame_ms");
        msValue(j, "brickvox", frameBvx);
        msValue(j, "embree", frameEmb);
        j.endObject();
        j.beginObject("ratios");
        j.value("build_vs_embree_low", ratio(bm.brickvox, bm.embreeLow));
        j.value("primary_vs_embree", ratio(tp.brickvox, tp.embree));
        j.value("shadow_vs_embree", ratio(ts.brickvox, ts.embree));
        j.value("ao_vs_embree", ratio(ta.brickvox, ta.embree));
        j.value("frame_vs_embree", ratio(frameBvx, frameEmb));
        j.value("build_vs_naive", ratio(bm.brickvox, bm.naive));
        j.value("build_vs_openvdb", ratio(bm.brickvox, bm.openvdb));
        j.value("build_vs_embree_refit", ratio(bm.brickvox, bm.embreeRefit));
        j.value("primary_vs_embree_packet16", ratio(tp.brickvox, tp.embreePacket16));
        j.endObject();
        j.beginObject("checks").value("agreement_primary", tp.agreement).value("agreement_shadow", ts.agreement).value("agreement_ao", ta.agreement)
            .value("occupied_subcells", (unsigned long long)bm.occupiedSubCells).value("naive_occupied", (unsigned long long)bm.naiveOccupied)
            .value("naive_differs", (unsigned long long)bm.naiveDiffers).value("openvdb_active_voxels", (unsigned long long)bm.vdbActiveVoxels).endObject();
        if (!bm.embreeError.empty()) j.value("embree_error", bm.embreeError);
        if (!bm.openvdbError.empty()) j.value("openvdb_error", bm.openvdbError);
        if (wantVulkan) {
            j.beginObject("vulkan").value("device", vk.device);
            if (!vk.error.empty()) j.value("error", vk.error);
            msValue(j, "frame_host_ms", vk.hostMs);
            msValue(j, "build_gpu_ms", vk.gpuMs);
            j.beginObject("stages_gpu_ms");
            for (auto& [k, v] : vk.stages) j.value(k.c_str(), v);
            j.endObject();
            j.value("primary_mrays", mr(tp, vk.primary)).value("shadow_mrays", mr(ts, vk.shadow)).value("ao_mrays", mr(ta, vk.ao));
            j.value("primary_gpu_mrays", mr(tp, vk.primaryGpu)).value("shadow_gpu_mrays", mr(ts, vk.shadowGpu)).value("ao_gpu_mrays", mr(ta, vk.aoGpu));
            j.endObject();
        }
        if (!plots.files.empty()) {
            j.beginArray("plots");
            for (const auto& f : plots.files) j.value(nullptr, f);
            j.endArray();
            j.beginArray("plot_series");  // the charts' points, in ms
            for (const auto& r : plots.rows) {
                j.beginObject().value("series", r.series).value(r.series == "triangles" ? "triangles" : "resolution", (unsigned long long)r.x);
                msValue(j, "brickvox", r.m.brickvox);
                msValue(j, "embree_low", r.m.embreeLow);
                msValue(j, "naive", r.m.naive);
                msValue(j, "openvdb_udf", r.m.openvdb);
                j.beginObject("stages_ms");
                for (auto& [k, v] : r.m.stages) j.value(k.c_str(), v);
                j.endObject().value("naive_differs", (unsigned long long)r.m.naiveDiffers).endObject();
            }
            j.endArray();
        }
        j.endObject();
        std::printf("%s\n", j.str().c_str());
        return wantVulkan && !vk.error.empty() ? fail("the Vulkan backend failed: " + vk.error) : 0;
    }
    auto ms = [](double v) { return v >= 0 ? std::to_string(v).substr(0, std::to_string(v).find('.') + 3) : std::string("-"); };
    std::printf("%s: %llu triangles, grid %u x %u x %u cells (resolution %llu), %u threads, medians of %llu frames after %llu warm-up\n",
                (*scene)->description().c_str(), (unsigned long long)bm.triangles, bm.grid.dims.x, bm.grid.dims.y, bm.grid.dims.z,
                (unsigned long long)*res, threads, (unsigned long long)*repeat, (unsigned long long)*warmup);
    std::printf("\nbuild ms       brickvox %s (deform %s; setup %s coarse %s bricks %s fine %s)\n", ms(bm.brickvox).c_str(), ms(bm.deform).c_str(),
                ms(bm.stages["setup"]).c_str(), ms(bm.stages["coarse"]).c_str(), ms(bm.stages["bricks"]).c_str(), ms(bm.stages["fine"]).c_str());
    std::printf("               embree low %s  refit %s  sah %s  openvdb udf %s  naive %s\n", ms(bm.embreeLow).c_str(), ms(bm.embreeRefit).c_str(),
                ms(bm.embreeSah).c_str(), ms(bm.openvdb).c_str(), ms(bm.naive).c_str());
    std::printf("\n%-8s %9s  %10s %10s %10s %10s %10s  %8s\n", "Mrays/s", "rays", "brickvox", "embree", "emb sah", "emb pkt8", "emb pkt16", "agree");
    const TraceTimes* sets[3] = {&tp, &ts, &ta};
    const char* names[3] = {"primary", "shadow", "ao"};
    for (int i = 0; i < 3; ++i) {
        const TraceTimes& t = *sets[i];
        std::printf("%-8s %9zu  %10.3f %10.3f %10.3f %10.3f %10.3f  %8.5f\n", names[i], t.rays, mr(t, t.brickvox), mr(t, t.embree), mr(t, t.embreeSah),
                    mr(t, t.embreePacket8), mr(t, t.embreePacket16), t.agreement);
    }
    std::printf("\nframe ms (build + primary + shadow): brickvox %s, embree %s\n", ms(frameBvx).c_str(), ms(frameEmb).c_str());
    std::printf("ratios brickvox/peer (< 1: brickvox faster): build/embree_low %.3f  primary %.3f  shadow %.3f  frame %.3f  build/naive %.3f  "
                "build/openvdb %.4f\n",
                ratio(bm.brickvox, bm.embreeLow), ratio(tp.brickvox, tp.embree), ratio(ts.brickvox, ts.embree), ratio(frameBvx, frameEmb),
                ratio(bm.brickvox, bm.naive), ratio(bm.brickvox, bm.openvdb));
    std::printf("naive voxelizer: %llu occupied sub-cells, %llu differ from brickvox's %llu\n", (unsigned long long)bm.naiveOccupied,
                (unsigned long long)bm.naiveDiffers, (unsigned long long)bm.occupiedSubCells);
    if (wantVulkan)
        std::printf("vulkan (%s): frame %s ms host, build %s ms GPU; primary %.3f shadow %.3f ao %.3f Mrays/s%s%s\n", vk.device.c_str(),
                    ms(vk.hostMs).c_str(), ms(vk.gpuMs).c_str(), mr(tp, vk.primary), mr(ts, vk.shadow), mr(ta, vk.ao),
                    vk.error.empty() ? "" : "; error: ", vk.error.c_str());
    if (!plots.rows.empty()) {
        std::printf("\nplot series, build ms: %-10s %9s %9s %9s %9s %9s   stages setup/coarse/bricks/fine\n", "series", "x", "brickvox", "embree",
                    "naive", "openvdb");
        for (const auto& r : plots.rows)
            std::printf("                        %-10s %9.0f %9s %9s %9s %9s   %s/%s/%s/%s\n", r.series.c_str(), r.x, ms(r.m.brickvox).c_str(),
                        ms(r.m.embreeLow).c_str(), ms(r.m.naive).c_str(), ms(r.m.openvdb).c_str(), ms(r.m.stages.count("setup") ? r.m.stages.at("setup") : -1).c_str(),
                        ms(r.m.stages.count("coarse") ? r.m.stages.at("coarse") : -1).c_str(), ms(r.m.stages.count("bricks") ? r.m.stages.at("bricks") : -1).c_str(),
                        ms(r.m.stages.count("fine") ? r.m.stages.at("fine") : -1).c_str());
    }
    for (const auto& f : plots.files) std::printf("wrote %s\n", f.c_str());
    if (!bm.embreeError.empty()) std::printf("embree: %s\n", bm.embreeError.c_str());
    if (!bm.openvdbError.empty()) std::printf("openvdb: %s\n", bm.openvdbError.c_str());
    return wantVulkan && !vk.error.empty() ? fail("the Vulkan backend failed: " + vk.error) : 0;
}

}  // namespace bvxtool
