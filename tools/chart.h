// Small PNG charts for `brickvox bench --plot`: log-log line charts and stacked bars, drawn into an
// RGB image (lines, axes, stb_easy_font text) and written with stb_image_write. No plotting library.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <brickvox/status.h>

namespace bvxtool {

using Rgb = std::array<std::uint8_t, 3>;

struct ChartSeries {
    std::string name;
    Rgb color{0, 0, 0};
    std::vector<double> x, y;  // points with y <= 0 are left out (a peer that did not run)
};

struct LineChart {
    std::string title, xLabel, yLabel;
    std::vector<ChartSeries> series;
    std::vector<double> xTicks;         // labelled x positions; empty: the decades
    bool slopeOneGuide = false;         // a dashed line of slope 1 (linear cost) through the first series' first point
    std::string note;                   // a line under the title (command, machine)
};

struct StackedBars {
    std::string title, yLabel, note;
    std::vector<std::string> categories;              // one bar each
    std::vector<std::string> parts;                   // stacked bottom to top
    std::vector<Rgb> colors;                          // per part
    std::vector<std::vector<double>> values;          // [category][part], ms
};

// Both axes logarithmic.
bvx::Status writeLineChart(const std::string& path, const LineChart& chart);
bvx::Status writeStackedBars(const std::string& path, const StackedBars& chart);

}  // namespace bvxtool
