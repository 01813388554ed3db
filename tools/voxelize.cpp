// brickvox voxelize: build one brickmap and report it.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include <brickvox/builder.h>
#include <brickvox/io.h>
#ifdef BRICKVOX_WITH_OPENVDB
#include <brickvox/vdb.h>
#endif

#include "args.h"
#include "builder_options.h"
#include "commands.h"
#include "scene_arg.h"
#include "frames.h"
#include "json.h"
#include "input_limits.h"
#include "progress.h"

namespace bvxtool {

namespace {
const char* kHelp =
    "usage: brickvox voxelize [SCENE] [options]\n"
    "\n"
    "Builds the brickmap of SCENE (.gltf, .glb or .obj; the built-in scene when omitted; `stadium`:\n"
    "CesiumMan in a 200 m square with eight Suzanne heads; `town`: a procedural level of 1,020,000\n"
    "triangles with 20 CesiumMen in its streets; both from $BRICKVOX_ASSETS or ../shared/assets)\n"
    "and prints its statistics.\n"
    "\n"
    "options:\n"
    "  --resolution N|auto\n"
    "                     auto (default): the sub-cell size follows the triangles — half the power of\n"
    "                     two at or below the median shortest triangle edge, so a typical triangle spans\n"
    "                     2..4 sub-cells — on a world-anchored lattice, doubled while the grid would\n"
    "                     exceed 16384 cells per axis or the memory budget; N: a fitted grid with N\n"
    "                     sub-cells along the longest axis (4..2048, rounded up to a multiple of 4)\n"
    "  --memory MB        memory budget of the automatic grid, 1 MB up to the machine's memory (default 256)\n"
    "  --grid X,Y,Z,S,NX,NY,NZ\n"
    "                     explicit grid instead: origin X,Y,Z, coarse cell size S, NX*NY*NZ cells\n"
    "  --cell-size H      world-anchored grid instead: coarse cells of size H on a lattice through the\n"
    "                     world origin, dims following the frame's bounds (static geometry keeps its\n"
    "                     voxels from frame to frame; on Vulkan computed on the GPU)\n"
    "  --backend B        cpu (reference, multi-threaded) or vulkan (compute shaders; default cpu)\n"
    "  --device N|NAME    Vulkan device by index (0..65535) or name substring (also: env BRICKVOX_DEVICE)\n"
    "  --vk-validation    enable the Vulkan validation layer; exit status 1 on any message\n"
    "  --threads N        CPU worker threads, 0..1024 (default 0: all cores)\n"
    "  --out FILE.vdb     write the occupancy as an OpenVDB BoolGrid 'occupancy' (replaces only a regular\n"
    "                     file; OpenVDB takes sub-cells of at least 1.4423e-05)\n"
    "  --cells            with --out, also write the coarse cells as a BoolGrid 'cells'\n"
    "  --validate         check the occupancy against OpenVDB's unsigned distance field;\n"
    "                     exit status 1 unless missed = spurious = 0\n"
    "  --time T           animated input: build the frame at T seconds (glTF animation, looped;\n"
    "                     OBJ cages with --subdiv: a travelling wave on the cage)\n"
    "  --animation A      glTF animation by name or index (default the first)\n"
    "  --instances N      N copies of a glTF model side by side, each at its own animation phase\n"
    "                     (1..10000, and at most 16777216 triangles in all)\n"
    "  --subdiv L         OBJ cage: subdivide to level L (1..4; Catmull-Clark, Loop or bilinear by the\n"
    "                     file name prefix catmark_/loop_/bilinear_)\n"
    "  --frames A:B:S     animated input: build every frame from A to B seconds in steps of S and\n"
    "                     report each (with --validate, each is validated); at most 100000 frames\n"
    "  --json             print one JSON object instead of text\n"
    "  --help             this text\n"
    "\n"
    "exit status: 0 success, 1 validation failed, 2 bad usage, input or build failure (one line on stderr\n"
    "naming the option or file and the problem)\n";

// --grid X,Y,Z,S,NX,NY,NZ; an error message, empty when fine. The grid's limits are the
// library's (validateGrid: cell size 2^-38..2^62, 1..16384 cells per axis, < 2^32 cell keys).
std::string parseGrid(const std::string& s, bvx::GridDesc& g) {
    double v[7];
    if (!parseFiniteList(s, v, 7)) return "--grid expects X,Y,Z,S,NX,NY,NZ (7 finite numbers), got '" + s + "'";
    for (int i = 4; i < 7; ++i)
        if (v[i] < 1 || v[i] > 16384 || v[i] != std::floor(v[i]))
            return "--grid cell counts NX,NY,NZ must be whole numbers 1..16384, got '" + s + "'";
    for (int i = 0; i < 4; ++i)
        if (!std::isfinite(float(v[i]))) return "--grid value " + fmtNum(v[i]) + " is beyond float range";
    g = bvx::GridDesc{{float(v[0]), float(v[1]), float(v[2])}, float(v[3]), {unsigned(v[4]), unsigned(v[5]), unsigned(v[6])}, 0};
    if (bvx::Status st = bvx::validateGrid(g); !st) return "--grid: " + st.message();
    return {};
}

// --frames A:B:STEP: the frame times a + i * STEP up to B, each later than the one before.
std::string parseFrames(const std::string& s, std::vector<double>& times) {
    double v[3];
    if (!parseFiniteList(s, v, 3, ':')) return "--frames expects A:B:STEP (3 finite numbers), got '" + s + "'";
    const double a = v[0], b = v[1], step = v[2];
    if (!(step > 0)) return "--frames STEP must be > 0, got '" + s + "'";
    if (!(b >= a)) return "--frames needs A <= B, got '" + s + "'";
    const double n = std::floor((b - a) / step + 1e-9) + 1;
    if (!(n <= double(kMaxFrames)))
        return "--frames " + s + " gives " + std::to_string((unsigned long long)std::min(n, 1e19)) + " frames, more than the limit of " +
               std::to_string(kMaxFrames);
    for (std::uint64_t i = 0; i < std::uint64_t(n); ++i) {
        const double t = a + double(i) * step;
        if (t > b + 1e-9 && i > 0) break;
        if (!times.empty() && !(t > times.back()))
            return "--frames STEP " + fmtNum(step) + " does not advance A " + fmtNum(a, 17) + " (below its double precision), got '" + s + "'";
        times.push_back(t);
    }
    return {};
}

// OpenVDB cannot take a voxel below kMinVdbVoxel, but the occupancy does not change when the
// whole map is scaled by a power of two (exact in float): validate such a map scaled up.
bvx::Brickmap scaledForVdb(const bvx::Brickmap& map) {
    const double h = double(map.grid.cellSize) / 4;
    if (!(h < kMinVdbVoxel) || !(h > 0)) return map;
    const int k = int(std::ceil(std::log2(kMinVdbVoxel / h)));
    bvx::Brickmap m = map;
    auto sc = [k](glm::vec3& p) { p = glm::vec3(std::ldexp(p.x, k), std::ldexp(p.y, k), std::ldexp(p.z, k)); };
    sc(m.grid.origin);
    m.grid.cellSize = std::ldexp(m.grid.cellSize, k);
    for (auto& t : m.triangles) {
        sc(t.v0);
        sc(t.v1);
        sc(t.v2);
    }
    return m;
}

int fail(const std::string& msg) {
    std::fprintf(stderr, "brickvox voxelize: %s\n", msg.c_str());
    return 2;
}

// Triangles per occupied sub-cell list.
struct ListLengths {
    double mean = 0;
    std::uint32_t max = 0;
};
ListLengths listLengths(const bvx::Brickmap& m) {
    ListLengths l;
    std::uint64_t lists = 0, entries = 0;
    for (std::size_t b = 0; b < m.brickMask.size(); ++b)
        for (std::uint32_t s = 0; s < 64; ++s)
            if (m.brickMask[b] >> s & 1) {
                const bvx::Brickmap::ListRange r = m.subCellList(b, s);
                const std::uint32_t n = r.last - r.first;
                ++lists;
                entries += n;
                l.max = std::max(l.max, n);
            }
    l.mean = lists ? double(entries) / double(lists) : 0.0;
    return l;
}
}  // namespace

int runVoxelize(int argc, char** argv) {
    Args args;
    if (std::string e = args.parse(argc, argv, 2, {"resolution", "memory", "grid", "cell-size", "backend", "threads", "out", "device", "time", "animation", "instances", "subdiv", "frames"},
                                   {"validate", "json", "help", "cells", "vk-validation"});
        !e.empty())
        return fail(e + " (see --help)");
    if (args.has("help")) {
        std::fputs(kHelp, stdout);
        return 0;
    }
    if (args.positional().size() > 1) return fail("expected at most one SCENE, got " + std::to_string(args.positional().size()));
    if (!args.positional().empty() && args.positional()[0].empty()) return fail("SCENE is an empty file name");
    std::string err;
    const bool autoRes = !args.has("resolution") || args.get("resolution") == "auto";
    auto res = autoRes ? std::optional<unsigned long long>(0) : args.getUnsigned("resolution", 256, err);
    if (!res && err.find("out of range") != std::string::npos) return fail("resolution " + args.get("resolution") + " is out of range: it must be 4..2048");
    if (!res) return fail(err + " (--resolution takes N or auto)");
    if (!autoRes && (*res < 4 || *res > 2048)) return fail("resolution " + args.get("resolution") + " is out of range: it must be 4..2048");
    auto threads = args.getUnsignedIn("threads", 0, 0, 1024, err);
    if (!threads) return fail(err);
    auto memory = args.getUnsigned("memory", unsigned(bvx::GridSpec::kDefaultMemoryBudget >> 20), err);
    if (!memory) return fail(err);
    if (*memory < 1 || *memory > (1ull << 24)) return fail("--memory " + args.get("memory") + " is out of range: it must be 1..16777216 MB");
    if (const std::uint64_t have = physicalMemory(); have && (*memory << 20) > have)
        return fail("--memory " + args.get("memory") + " MB is more than this machine's " + std::to_string(have >> 20) + " MiB of memory");
    const std::string backend = args.get("backend", "cpu");
    if (backend != "cpu" && backend != "vulkan") return fail("unknown backend '" + backend + "' (cpu or vulkan)");
#ifndef BRICKVOX_WITH_OPENVDB
    if (args.has("out") || args.has("validate")) return fail("--out and --validate need a build with OpenVDB");
#endif
    bvx::GridSpec spec = autoRes ? bvx::GridSpec::autoSized(*memory << 20) : bvx::GridSpec::fit(unsigned(*res));
    if (args.has("grid")) {
        bvx::GridDesc g;
        if (std::string e = parseGrid(args.get("grid"), g); !e.empty()) return fail(e);
        spec = bvx::GridSpec::fixed(g);
    }
    if (args.has("cell-size")) {
        if (args.has("grid")) return fail("--cell-size and --grid exclude each other");
        const std::string v = args.get("cell-size");
        double h = 0;
        if (!parseFinite(v, h) || !(h > 0)) return fail("--cell-size expects a positive cell size, got '" + v + "'");
        if (!(h >= 0x1p-38 && h <= 0x1p62)) return fail("--cell-size " + v + " is out of range: it must be 2^-38..2^62");
        spec = bvx::GridSpec::anchoredAt(float(h));
    }
    if (args.has("out")) {
        if (std::string e = checkOutputFile("--out", args.get("out")); !e.empty()) return fail(e);
        if (!args.positional().empty())
            if (std::string e = checkOutputDistinct("--out", args.get("out"), {{"SCENE", args.positional()[0]}}); !e.empty()) return fail(e);
        if (args.has("frames")) return fail("--out writes one frame: it does not apply with --frames");
    }
    if (args.has("cells") && !args.has("out")) return fail("--cells applies with --out only");

    using clock = std::chrono::steady_clock;
    auto vkMessageCount = std::make_shared<std::atomic<std::uint64_t>>(0);
    const bvx::BuilderDesc desc = builderDesc(args, backend, unsigned(*threads), vkMessageCount, err);
    if (!err.empty()) return fail(err);
    const std::atomic<std::uint64_t>& vkMessages = *vkMessageCount;

    // Animated input: the frame times to build.
    const bool animated = args.has("time") || args.has("animation") || args.has("frames") || args.has("subdiv") || args.has("instances");
    std::vector<double> times;
    if (args.has("frames")) {
        if (args.has("time")) return fail("--time and --frames exclude each other");
        if (std::string e = parseFrames(args.get("frames"), times); !e.empty()) return fail(e);
    } else {
        double t = 0;
        if (args.has("time") && !parseFinite(args.get("time"), t)) return fail("--time expects seconds (a finite number), got '" + args.get("time") + "'");
        times.push_back(t);
    }
    auto inst = args.getUnsignedIn("instances", 1, 1, 10000, err);
    if (!inst) return fail(err);
    auto level = args.getUnsignedIn("subdiv", 0, 1, kMaxSubdivLevel, err);
    if (!level) return fail(err);
    if (animated && args.positional().empty()) return fail("--time, --animation, --frames, --subdiv and --instances need a SCENE file");

    auto t0 = clock::now();
    bvx::Scene scene;
    std::unique_ptr<FrameSource> frames, cpuFrames;
    std::unique_ptr<bvx::Builder> ownBuilder;
    bvx::Builder* builder = nullptr;
    std::string source;
    if (animated) {
        FrameOptions fo;
        fo.path = args.positional()[0];
        fo.animation = args.get("animation");
        if (args.has("animation") && fo.animation.empty()) return fail("--animation expects a name or an index, got ''");
        fo.instances = unsigned(*inst);
        fo.subdivLevel = int(*level);
        auto fs = FrameSource::create(fo, desc);
        if (!fs) return fail(fs.status().message());
        frames = std::move(*fs);
        builder = &frames->scene().builder();
        source = frames->description();
        if (desc.backend == bvx::Backend::Vulkan && args.has("validate")) {  // the CPU-deformed reference
            bvx::BuilderDesc cd;
            cd.threads = desc.threads;
            auto cf = FrameSource::create(fo, cd);
            if (!cf) return fail(cf.status().message());
            cpuFrames = std::move(*cf);
        }
    } else {
        if (args.positional().empty()) {
            scene = bvx::builtinScene();
        } else {
            auto loaded = loadSceneArgument(args.positional()[0]);
            if (!loaded) return fail(loaded.status().message());
            scene = std::move(loaded.value());
        }
        for (const auto& w : scene.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
        auto b = bvx::Builder::create(desc);
        if (!b) return fail(b.status().message());
        ownBuilder = std::move(*b);
        builder = ownBuilder.get();
        source = scene.source;
    }
    const double loadMs = std::chrono::duration<double, std::milli>(clock::now() - t0).count();

    bool valid = true;
    Json j;
    j.beginObject();
    const bool many = times.size() > 1;
    if (many) j.value("input", source).value("backend", backend).value("device", builder->deviceName()).beginArray("frames");
    Progress progress;  // on a terminal only: "frame k/N" while each frame of --frames builds
    std::size_t frameNo = 0, builtFrames = 0;
    for (double time : times) {
        if (many) progress.update("frame %zu/%zu (t=%g)", ++frameNo, times.size(), time);
        if (frames) {
            if (bvx::Status s = frames->setTime(time); !s) return fail(args.positional()[0] + ": at t=" + fmtNum(time) + ": " + s.message());
            if (bvx::Status s = frames->scene().build(spec); !s)
                return fail(args.positional()[0] + ": build failed at t=" + fmtNum(time) + ": " + s.message());
        } else {
            const auto views = scene.views();
            if (bvx::Status s = builder->build(views, spec); !s) return fail(source + ": build failed: " + s.message());
        }
        progress.done();
        const bvx::Brickmap& map = builder->result();
        const bvx::BuildStats& st = builder->stats();
        // Exit 0 means something was built: an empty grid is refused before it is exported or
        // validated (a validation of nothing would "pass" having checked 0 voxels).
        if (st.occupiedSubCells == 0) {
            const std::string what = std::to_string(st.acceptedTriangles) + " triangles accepted, " +
                                     std::to_string(st.outsideTriangles) + " wholly outside the grid, " +
                                     std::to_string(st.rejectedTriangles) + " non-finite";
            if (args.has("validate"))
                return fail(source + (many ? " at t=" + fmtNum(time) : "") +
                            ": --validate: nothing to compare: the grid holds no occupied sub-cell (" + what + ")");
            if (!many) return fail(source + ": nothing was built: the grid holds no occupied sub-cell (" + what + ")");
        } else {
            ++builtFrames;
        }
#ifdef BRICKVOX_WITH_OPENVDB
        if (args.has("out") && !many) {
            bvx::VdbExportOptions o;
            o.coarseCells = args.has("cells");
            if (const double h = double(map.grid.cellSize) / 4; h < kMinVdbVoxel)
                return fail("--out " + args.get("out") + ": the sub-cell size " + fmtNum(h) + " is below the smallest voxel an OpenVDB file takes (" +
                            fmtNum(kMinVdbVoxel, 5) + ": its transform needs voxel^3 >= 3e-15); use a coarser grid, e.g. --cell-size 6.103515625e-05 (2^-14)");
            if (bvx::Status s = bvx::exportVdb(map, args.get("out"), o); !s) return fail(s.message());
        }
        bvx::ValidationCounts vc;
        double validateMs = 0;
        int gpuEqualsCpu = -1;
        if (args.has("validate")) {
            if (!args.has("json")) std::fprintf(stderr, "validating against OpenVDB...\n");
            auto t1 = clock::now();
            bvx::Brickmap checked = map;
            if (cpuFrames) {  // validate with the CPU-deformed triangles of the same frame
                if (bvx::Status s = cpuFrames->setTime(time); !s) return fail(s.message());
                if (bvx::Status s = cpuFrames->scene().build(spec); !s) return fail("CPU reference build failed: " + s.message());
                const bvx::Brickmap& ref = cpuFrames->scene().builder().result();
                gpuEqualsCpu = ref.topNodes == map.topNodes && ref.nodes == map.nodes && ref.brickCell == map.brickCell && ref.cellTriBegin == map.cellTriBegin && ref.cellTris == map.cellTris &&
                               ref.brickMask == map.brickMask && ref.brickSubBegin == map.brickSubBegin && ref.subTriBegin == map.subTriBegin && ref.brickTris == map.brickTris;
                checked.triangles = ref.triangles;
            }
            auto r = bvx::validateOccupancy(scaledForVdb(checked));
            if (!r) return fail("validation failed to run: " + r.status().message());
            vc = *r;
            validateMs = std::chrono::duration<double, std::milli>(clock::now() - t1).count();
            valid = valid && vc.missed == 0 && vc.spurious == 0 && gpuEqualsCpu != 0;
        }
#endif
        const bvx::GridDesc& g = map.grid;
        if (args.has("json")) {
            if (many) j.beginObject().value("time", time);
            else j.value("input", source).value("backend", backend).value("device", builder->deviceName());
            if (animated && !many) j.value("time", time);
            j.value("triangles", (unsigned long long)st.acceptedTriangles);
            j.value("input_triangles", (unsigned long long)st.inputTriangles);
            j.value("rejected", (unsigned long long)st.rejectedTriangles);
            j.value("outside", (unsigned long long)st.outsideTriangles);
            j.value("clipped", (unsigned long long)st.clippedTriangles);
            j.beginObject("grid");
            j.beginArray("origin").value(nullptr, double(g.origin.x)).value(nullptr, double(g.origin.y)).value(nullptr, double(g.origin.z)).endArray();
            j.value("cell_size", double(g.cellSize));
            j.value("subcell_size", double(g.cellSize) / 4);
            j.beginArray("dims").value(nullptr, g.dims.x).value(nullptr, g.dims.y).value(nullptr, g.dims.z).endArray();
            j.value("mode", spec.automatic() ? "auto" : spec.anchored() ? "anchored" : spec.fitted ? "fitted" : "fixed");
            if (st.autoGrid.used) {
                const bvx::AutoGridStats& a = st.autoGrid;
                j.beginObject("auto");
                j.value("statistic", "median shortest triangle edge");
                j.value("median_edge_min", double(a.medianEdge));
                j.value("median_edge_max", double(a.medianEdge) * 2);
                j.value("subcell_size", double(a.subCellSize));
                j.value("doublings", a.doublings);
                j.value("reason", a.doublings ? "doubled to fit 16384 cells per axis, 2^32 cell keys or the memory budget" : "half the median shortest edge");
                j.value("estimate_bytes", (unsigned long long)a.estimateBytes);
                j.value("budget_bytes", (unsigned long long)a.budgetBytes);
                j.endObject();
            }
            j.endObject();
            const ListLengths ll = listLengths(map);
            j.beginObject("list_length").value("mean", ll.mean).value("max", ll.max).endObject();
            j.value("occupied_cells", (unsigned long long)st.occupiedCells);
            j.value("bricks", (unsigned long long)st.bricks);
            j.value("occupied_subcells", (unsigned long long)st.occupiedSubCells);
            j.value("cell_entries", (unsigned long long)st.cellEntries);
            j.value("subcell_entries", (unsigned long long)st.subCellEntries);
            j.value("bytes", (unsigned long long)st.bytes);
            j.beginObject("stages_ms");
            for (const auto& x : st.stages) j.value(x.stage.c_str(), x.ms);
            j.endObject();
            j.value("build_ms", st.totalMs);
            j.value("host_ms", st.hostMs);
            j.value("stage_clock", backend == "vulkan" ? "gpu timestamps" : "cpu wall");
            j.value("capacity_rebuilds", st.capacityRebuilds);
            if (!st.capacityNote.empty()) j.value("capacity_note", st.capacityNote);
            if (frames) j.value("deformed_instances", frames->scene().deformedInstances());
#ifdef BRICKVOX_WITH_OPENVDB
            if (args.has("validate")) {
                j.beginObject("validation");
                j.value("missed", (unsigned long long)vc.missed);
                j.value("spurious", (unsigned long long)vc.spurious);
                j.value("checked", (unsigned long long)vc.checked);
                j.value("ms", validateMs);
                if (gpuEqualsCpu >= 0) j.value("gpu_equals_cpu", gpuEqualsCpu == 1);
                j.endObject();
            }
#endif
            if (many) j.endObject();
        } else {
            if (many) std::printf("t = %.3f s: ", time);
            if (!many || time == times.front()) {
                std::printf("scene      %s\n", source.c_str());
                std::printf("backend    %s on %s\n", backend.c_str(), builder->deviceName().c_str());
            }
            std::printf("triangles  %llu accepted, %llu rejected (non-finite), %llu outside, %llu clipped\n",
                        (unsigned long long)st.acceptedTriangles, (unsigned long long)st.rejectedTriangles,
                        (unsigned long long)st.outsideTriangles, (unsigned long long)st.clippedTriangles);
            std::printf("grid       origin (%g, %g, %g), cell %g, %u x %u x %u cells (%u x %u x %u sub-cells)\n", g.origin.x,
                        g.origin.y, g.origin.z, g.cellSize, g.dims.x, g.dims.y, g.dims.z, 4 * g.dims.x, 4 * g.dims.y, 4 * g.dims.z);
            if (st.autoGrid.used)
                std::printf("auto       sub-cell %g: the median shortest edge is in [%g, %g), halved%s%s (estimate %.1f of %.0f MiB)\n",
                            st.autoGrid.subCellSize, st.autoGrid.medianEdge, 2 * st.autoGrid.medianEdge,
                            st.autoGrid.doublings ? ", then doubled x" : "",
                            st.autoGrid.doublings ? std::to_string(st.autoGrid.doublings).c_str() : "",
                            double(st.autoGrid.estimateBytes) / (1 << 20), double(st.autoGrid.budgetBytes) / (1 << 20));
            {
                const ListLengths ll = listLengths(map);
                std::printf("list len   mean %.2f, max %u triangles per occupied sub-cell\n", ll.mean, ll.max);
            }
            std::printf("occupancy  %llu cells (= bricks), %llu sub-cells\n", (unsigned long long)st.occupiedCells,
                        (unsigned long long)st.occupiedSubCells);
            std::printf("lists      %llu cell entries, %llu sub-cell entries, %.2f MiB\n", (unsigned long long)st.cellEntries,
                        (unsigned long long)st.subCellEntries, double(st.bytes) / (1 << 20));
            if (st.capacityRebuilds) std::printf("capacity   rebuilt %u time(s): %s\n", st.capacityRebuilds, st.capacityNote.c_str());
            std::printf("time       load %.2f ms, build %.2f ms host, stages (%s) %.2f ms (", loadMs, st.hostMs,
                        backend == "vulkan" ? "GPU" : "CPU", st.totalMs);
            for (size_t i = 0; i < st.stages.size(); ++i)
                std::printf("%s%s %.2f", i ? ", " : "", st.stages[i].stage.c_str(), st.stages[i].ms);
            std::printf(")\n");
            if (args.has("out") && !many) std::printf("wrote      %s\n", args.get("out").c_str());
#ifdef BRICKVOX_WITH_OPENVDB
            if (args.has("validate"))
                std::printf("validation %s: missed %llu, spurious %llu, checked %llu (%.0f ms)%s\n",
                            vc.missed == 0 && vc.spurious == 0 ? "passed" : "FAILED", (unsigned long long)vc.missed,
                            (unsigned long long)vc.spurious, (unsigned long long)vc.checked, validateMs,
                            gpuEqualsCpu < 0 ? "" : gpuEqualsCpu ? ", GPU = CPU" : ", GPU != CPU");
#endif
        }
    }
    if (args.has("json")) {
        if (many) j.endArray();
        j.value("load_ms", loadMs);
        j.beginArray("warnings");
        for (const auto& w : scene.warnings) j.value(nullptr, w);
        j.endArray();
        if (args.has("out")) j.value("out", args.get("out"));
        if (args.has("vk-validation")) j.value("validation_messages", (unsigned long long)vkMessages.load());
        j.endObject();
        std::printf("%s\n", j.str().c_str());
    }
    if (builtFrames == 0)
        return fail(source + ": nothing was built: the grid holds no occupied sub-cell in any of the " + std::to_string(times.size()) + " frames");
    return valid && vkMessages == 0 ? 0 : 1;
}

}  // namespace bvxtool
