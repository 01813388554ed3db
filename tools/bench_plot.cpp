// The runs behind `brickvox bench --plot DIR` and its charts.
#include "bench_plot.h"

#include <filesystem>
#include <thread>

#include "chart.h"

namespace bvxtool {

namespace {

const Rgb kBrickvox{31, 119, 180}, kEmbree{255, 127, 14}, kNaive{44, 160, 44}, kOpenvdb{214, 39, 40};
const char* const kStages[] = {"setup", "coarse", "bricks", "fine"};
const Rgb kStageColors[] = {{31, 119, 180}, {255, 127, 14}, {148, 103, 189}, {44, 160, 44}};

struct Point {
    double x = 0;
    BuildMedians m;
};

bvx::Status runPoint(const std::string& name, std::vector<glm::vec3> soup, unsigned resolution, const PlotRequest& req,
                     const bvx::BuilderDesc& desc, Progress& progress, Point& out) {
    auto scene = BenchScene::fromSoup(name, std::move(soup), desc);
    if (!scene) return scene.status();
    FrameLoop loop = req.loop;
    loop.peers.embreeRefit = false;  // a static soup: only the LOW/LOW rebuild is of interest here
    const std::string label = name + ", ";
    loop.label = label.c_str();
    LastFrame last;
    return measureBuilds(**scene, bvx::GridSpec::fit(resolution), loop, progress, out.m, last);
}

void addSeries(LineChart& ch, const std::vector<Point>& pts, bool wantEmbree) {
    ChartSeries b{"brickvox", kBrickvox, {}, {}}, e{"Embree LOW/LOW", kEmbree, {}, {}}, n{"naive exact", kNaive, {}, {}},
        v{"OpenVDB UDF", kOpenvdb, {}, {}};
    for (const Point& p : pts) {
        b.x.push_back(p.x), b.y.push_back(p.m.brickvox);
        e.x.push_back(p.x), e.y.push_back(p.m.embreeLow);
        n.x.push_back(p.x), n.y.push_back(p.m.naive);
        v.x.push_back(p.x), v.y.push_back(p.m.openvdb);
    }
    ch.series = {b};
    if (wantEmbree) ch.series.push_back(e);
    ch.series.push_back(n);
    ch.series.push_back(v);
}

StackedBars stageBars(const std::string& title, const std::string& note, const std::vector<Point>& pts, bool thousands) {
    StackedBars sb;
    sb.title = title, sb.note = note, sb.yLabel = "brickvox CPU build, ms per stage";
    for (int i = 0; i < 4; ++i) sb.parts.push_back(kStages[i]), sb.colors.push_back(kStageColors[i]);
    for (const Point& p : pts) {
        char buf[48];
        if (!thousands) std::snprintf(buf, sizeof buf, "%.0f", p.x);
        else if (p.x >= 1e6) std::snprintf(buf, sizeof buf, "%.2fM", p.x / 1e6);
        else std::snprintf(buf, sizeof buf, "%.0fk", p.x / 1e3);
        sb.categories.push_back(buf);
        std::vector<double> v;
        for (const char* s : kStages) v.push_back(p.m.stages.count(s) ? p.m.stages.at(s) : 0.0);
        sb.values.push_back(v);
    }
    return sb;
}

}  // namespace

bvx::Status writePlots(const PlotRequest& req, const bvx::BuilderDesc& desc, Progress& progress, PlotData& out) {
    const unsigned threads = req.loop.threads ? req.loop.threads : std::max(1u, std::thread::hardware_concurrency());
    char machine[96];
    std::snprintf(machine, sizeof machine, "%u threads, median of %u", threads, req.loop.repeat);

    // Build time against triangle count: the same knot, tessellated from 1k to 1M triangles.
    std::vector<Point> tris;
    for (unsigned sides : {8u, 16u, 32u, 64u, 128u, 256u}) {
        Point p;
        std::vector<glm::vec3> soup = knotSoup(sides);
        p.x = double(soup.size() / 3);
        if (bvx::Status s = runPoint("knot " + std::to_string(soup.size() / 3), std::move(soup), req.resolution, req, desc, progress, p); !s)
            return s;
        tris.push_back(std::move(p));
    }
    // Build time against resolution: the bench scene's last frame, as a static soup.
    std::vector<Point> res;
    for (unsigned r : {128u, 256u, 512u, 1024u}) {
        Point p;
        p.x = r;
        if (bvx::Status s = runPoint(req.sceneName + " at " + std::to_string(r), req.sceneSoup, r, req, desc, progress, p); !s) return s;
        res.push_back(std::move(p));
    }

    for (const Point& p : tris) out.rows.push_back({"triangles", p.x, p.m});
    for (const Point& p : res) out.rows.push_back({"resolution", p.x, p.m});
    const std::filesystem::path dir = req.dir;
    LineChart a;
    a.title = "Build time against triangle count";
    a.note = "a knot tube tessellated finer, resolution " + std::to_string(req.resolution) + "; " + machine;
    a.xLabel = "triangles";
    a.yLabel = "build ms (log)";
    a.slopeOneGuide = true;
    addSeries(a, tris, true);
    const std::string pa = (dir / "build_vs_triangles.png").string();
    if (bvx::Status s = writeLineChart(pa, a); !s) return s;
    out.files.push_back(pa);

    LineChart b;
    b.title = "Build time against resolution";
    b.note = req.sceneName + ", " + std::to_string(req.sceneSoup.size() / 3) + " triangles; " + machine;
    b.xLabel = "sub-cells along the longest axis";
    b.yLabel = "build ms (log)";
    b.xTicks = {128, 256, 512, 1024};
    addSeries(b, res, true);
    const std::string pb = (dir / "build_vs_resolution.png").string();
    if (bvx::Status s = writeLineChart(pb, b); !s) return s;
    out.files.push_back(pb);

    const std::string pc = (dir / "stages_vs_resolution.png").string();
    if (bvx::Status s = writeStackedBars(pc, stageBars("brickvox build per stage against resolution", b.note, res, false)); !s) return s;
    out.files.push_back(pc);
    const std::string pd = (dir / "stages_vs_triangles.png").string();
    if (bvx::Status s = writeStackedBars(pd, stageBars("brickvox build per stage against triangle count", a.note, tris, true)); !s) return s;
    out.files.push_back(pd);
    return bvx::Status::ok();
}

}  // namespace bvxtool
