// `brickvox bench --plot DIR`: the charts (PNG, drawn here: lines, axes and stb_easy_font text into
// an RGB image written with stb_image_write) and the extra runs they need.
#pragma once
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include <brickvox/builder.h>

#include "bench_measure.h"

namespace bvxtool {

struct PlotRequest {
    std::string dir;
    unsigned resolution = 256;             // of the triangle-count series
    FrameLoop loop;                        // warm-up, repeat, threads and peers of each point
    std::vector<glm::vec3> sceneSoup;      // the bench scene's last frame (the resolution series)
    std::string sceneName;
};

struct PlotData {
    std::vector<std::string> files;  // the PNGs written
    struct Row {
        std::string series;  // "triangles" or "resolution"
        double x = 0;        // triangle count or resolution
        BuildMedians m;
    };
    std::vector<Row> rows;  // every point of the charts, printed with the results
};

// Runs the series (build time against triangle count, against resolution; stages) and writes
// DIR/build_vs_triangles.png, DIR/build_vs_resolution.png and DIR/stages.png.
bvx::Status writePlots(const PlotRequest& req, const bvx::BuilderDesc& desc, Progress& progress, PlotData& out);

}  // namespace bvxtool
