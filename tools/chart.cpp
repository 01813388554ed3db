#include "chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <stb/stb_image_write.h>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <stb/stb_easy_font.h>

#include <brickvox/output_file.h>

#include "input_limits.h"
#pragma GCC diagnostic pop

namespace bvxtool {

namespace {

constexpr int kW = 1000, kH = 620;
constexpr int kLeft = 90, kRight = 230, kTop = 100, kBottom = 60;  // plot area margins (legend on the right)

struct Canvas {
    std::vector<std::uint8_t> rgb = std::vector<std::uint8_t>(std::size_t(kW) * kH * 3, 255);
    void pixel(int x, int y, Rgb c) {
        if (x < 0 || y < 0 || x >= kW || y >= kH) return;
        std::uint8_t* p = &rgb[(std::size_t(y) * kW + x) * 3];
        p[0] = c[0], p[1] = c[1], p[2] = c[2];
    }
    void rect(int x0, int y0, int x1, int y1, Rgb c) {
        for (int y = std::min(y0, y1); y <= std::max(y0, y1); ++y)
            for (int x = std::min(x0, x1); x <= std::max(x0, x1); ++x) pixel(x, y, c);
    }
    // A line `width` pixels wide; dash > 0 draws dash pixels on, dash off.
    void line(double x0, double y0, double x1, double y1, Rgb c, int width = 2, int dash = 0) {
        const int steps = int(std::max(std::fabs(x1 - x0), std::fabs(y1 - y0))) + 1;
        for (int i = 0; i <= steps; ++i) {
            if (dash > 0 && (i / dash) % 2) continue;
            const double t = double(i) / steps;
            const int x = int(std::lround(x0 + t * (x1 - x0))), y = int(std::lround(y0 + t * (y1 - y0)));
            rect(x - (width - 1) / 2, y - (width - 1) / 2, x + width / 2, y + width / 2, c);
        }
    }
    // stb_easy_font text (7 units high) at `scale` pixels per unit; returns its width in pixels.
    int text(int x, int y, const std::string& s, Rgb c, int scale = 2) {
        std::vector<char> quads(32 * 1024);
        const int n = stb_easy_font_print(0, 0, const_cast<char*>(s.c_str()), nullptr, quads.data(), int(quads.size()));
        const float* v = reinterpret_cast<const float*>(quads.data());
        for (int q = 0; q < n; ++q) {
            const float* a = v + q * 16;  // 4 vertices of (x, y, z, rgba)
            rect(x + int(a[0] * scale), y + int(a[1] * scale), x + int(a[8] * scale) - 1, y + int(a[9] * scale) - 1, c);
        }
        return textWidth(s, scale);
    }
    static int textWidth(const std::string& s, int scale = 2) { return stb_easy_font_width(const_cast<char*>(s.c_str())) * scale; }
};

const Rgb kAxis{40, 40, 40}, kGrid{225, 225, 225}, kMinor{242, 242, 242}, kGuide{150, 150, 150};

std::string label(double v) {
    char buf[32];
    if (v >= 1e6) std::snprintf(buf, sizeof buf, "%gM", v / 1e6);
    else if (v >= 1e3) std::snprintf(buf, sizeof buf, "%gk", v / 1e3);
    else std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

bvx::Status save(const std::string& path, const Canvas& c) {
    if (std::string e = checkOutputFile("--plot", path); !e.empty() && e.find("does not exist") == std::string::npos)
        return bvx::Status(bvx::ErrorCode::InvalidArgument, e);  // (a missing directory is made below)
    std::error_code ec;
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    if (!dir.empty()) std::filesystem::create_directories(dir, ec);
    std::vector<std::uint8_t> png;  // encoded in memory, then written whole or not at all
    auto append = [](void* ctx, void* data, int size) {
        auto* v = static_cast<std::vector<std::uint8_t>*>(ctx);
        v->insert(v->end(), static_cast<std::uint8_t*>(data), static_cast<std::uint8_t*>(data) + size);
    };
    if (!stbi_write_png_to_func(append, &png, kW, kH, 3, c.rgb.data(), kW * 3))
        return bvx::Status(bvx::ErrorCode::IoError, path + ": cannot encode the PNG");
    return bvx::writeFileAtomically(path, png);
}

void header(Canvas& c, const std::string& title, const std::string& note) {
    c.text(kLeft, 12, title, kAxis, 3);
    if (!note.empty()) c.text(kLeft, 44, note, {90, 90, 90}, 2);
}

}  // namespace

bvx::Status writeLineChart(const std::string& path, const LineChart& ch) {
    Canvas c;
    header(c, ch.title, ch.note);
    double xlo = 1e300, xhi = -1e300, ylo = 1e300, yhi = -1e300;
    for (const auto& s : ch.series)
        for (std::size_t i = 0; i < s.x.size(); ++i)
            if (s.x[i] > 0 && s.y[i] > 0) xlo = std::min(xlo, s.x[i]), xhi = std::max(xhi, s.x[i]), ylo = std::min(ylo, s.y[i]), yhi = std::max(yhi, s.y[i]);
    if (xlo > xhi) return bvx::Status(bvx::ErrorCode::InvalidArgument, path + ": nothing to plot");
    // Whole decades on y; on x the ticks, or whole decades.
    const double ly0 = std::floor(std::log10(ylo)), ly1 = std::max(ly0 + 1, std::ceil(std::log10(yhi)));
    const double pad = 0.05 * std::max(1.0, std::log10(xhi) - std::log10(xlo));
    const double lx0 = std::log10(xlo) - pad, lx1 = std::log10(xhi) + pad;
    const int px0 = kLeft, px1 = kW - kRight, py0 = kH - kBottom, py1 = kTop;
    auto X = [&](double x) { return px0 + (std::log10(x) - lx0) / (lx1 - lx0) * (px1 - px0); };
    auto Y = [&](double y) { return py0 - (std::log10(y) - ly0) / (ly1 - ly0) * (py0 - py1); };
    for (double d = ly0; d < ly1; ++d)  // minor grid 2..9 x 10^d
        for (int m = 2; m <= 9; ++m) c.line(px0, Y(m * std::pow(10.0, d)), px1, Y(m * std::pow(10.0, d)), kMinor, 1);
    for (double d = ly0; d <= ly1; ++d) {
        const double v = std::pow(10.0, d);
        c.line(px0, Y(v), px1, Y(v), kGrid, 1);
        const std::string s = label(v);
        c.text(px0 - 8 - Canvas::textWidth(s), int(Y(v)) - 7, s, kAxis);
    }
    std::vector<double> xt = ch.xTicks;
    if (xt.empty())
        for (double d = std::ceil(lx0); d <= lx1; ++d) xt.push_back(std::pow(10.0, d));
    for (double v : xt) {
        c.line(X(v), py0, X(v), py1, kGrid, 1);
        char buf[32];
        std::snprintf(buf, sizeof buf, "%g", v);
        const std::string s = ch.xTicks.empty() ? label(v) : std::string(buf);
        c.text(int(X(v)) - Canvas::textWidth(s) / 2, py0 + 8, s, kAxis);
    }
    c.line(px0, py0, px1, py0, kAxis, 2);
    c.line(px0, py0, px0, py1, kAxis, 2);
    c.text(px0 + (px1 - px0) / 2 - Canvas::textWidth(ch.xLabel) / 2, py0 + 32, ch.xLabel, kAxis);
    c.text(8, py1 - 24, ch.yLabel, kAxis);
    if (ch.slopeOneGuide && !ch.series.empty() && !ch.series[0].x.empty()) {
        // y = y0 * x / x0 across the plot: a cost linear in x runs parallel to it.
        const double x0 = ch.series[0].x[0], y0 = ch.series[0].y[0], xa = std::pow(10.0, lx0), xb = std::pow(10.0, lx1);
        double ya = y0 * xa / x0, yb = y0 * xb / x0;
        const double ymin = std::pow(10.0, ly0), ymax = std::pow(10.0, ly1);
        double xs = xa, xe = xb;
        if (ya < ymin) xs = x0 * ymin / y0, ya = ymin;
        if (yb > ymax) xe = x0 * ymax / y0, yb = ymax;
        c.line(X(xs), Y(ya), X(xe), Y(yb), kGuide, 1, 6);
    }
    int ly = py1 + 4;
    for (const auto& s : ch.series) {
        double lastX = -1, lastY = -1;
        for (std::size_t i = 0; i < s.x.size(); ++i) {
            if (!(s.x[i] > 0 && s.y[i] > 0)) continue;
            const double x = X(s.x[i]), y = Y(s.y[i]);
            if (lastX >= 0) c.line(lastX, lastY, x, y, s.color, 3);
            c.rect(int(x) - 4, int(y) - 4, int(x) + 4, int(y) + 4, s.color);
            lastX = x, lastY = y;
        }
        c.rect(px1 + 16, ly + 4, px1 + 36, ly + 9, s.color);
        c.text(px1 + 44, ly, s.name, kAxis);
        ly += 24;
    }
    if (ch.slopeOneGuide) {
        c.line(px1 + 16, ly + 7, px1 + 36, ly + 7, kGuide, 1, 4);
        c.text(px1 + 44, ly, "slope 1 (linear)", kAxis);
    }
    return save(path, c);
}

bvx::Status writeStackedBars(const std::string& path, const StackedBars& ch) {
    Canvas c;
    header(c, ch.title, ch.note);
    double top = 0;
    for (const auto& v : ch.values) {
        double s = 0;
        for (double x : v) s += std::max(0.0, x);
        top = std::max(top, s);
    }
    if (ch.categories.empty() || top <= 0) return bvx::Status(bvx::ErrorCode::InvalidArgument, path + ": nothing to plot");
    // A round axis top: 1, 2 or 5 times a power of ten, with 5 to 10 ticks.
    const double p = std::pow(10.0, std::floor(std::log10(top)));
    double step = p / 5;
    for (double m : {0.2, 0.5, 1.0, 2.0, 5.0})
        if (top / (m * p) <= 8) {
            step = m * p;
            break;
        }
    const double axisTop = std::ceil(top / step) * step;
    const int px0 = kLeft, px1 = kW - kRight, py0 = kH - kBottom, py1 = kTop;
    auto Y = [&](double v) { return py0 - v / axisTop * (py0 - py1); };
    for (double v = 0; v <= axisTop + 1e-9 * axisTop; v += step) {
        c.line(px0, Y(v), px1, Y(v), kGrid, 1);
        char buf[32];
        std::snprintf(buf, sizeof buf, "%g", v);
        c.text(px0 - 8 - Canvas::textWidth(buf), int(Y(v)) - 7, buf, kAxis);
    }
    const double slot = double(px1 - px0) / double(ch.categories.size());
    for (std::size_t k = 0; k < ch.categories.size(); ++k) {
        const int bx0 = int(px0 + slot * (k + 0.2)), bx1 = int(px0 + slot * (k + 0.8));
        double base = 0;
        for (std::size_t part = 0; part < ch.parts.size() && part < ch.values[k].size(); ++part) {
            const double v = std::max(0.0, ch.values[k][part]);
            if (v > 0) c.rect(bx0, int(Y(base + v)), bx1, int(Y(base)), ch.colors[part]);
            base += v;
        }
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.1f", base);
        c.text((bx0 + bx1) / 2 - Canvas::textWidth(buf) / 2, int(Y(base)) - 18, buf, kAxis);
        c.text((bx0 + bx1) / 2 - Canvas::textWidth(ch.categories[k]) / 2, py0 + 8, ch.categories[k], kAxis);
    }
    c.line(px0, py0, px1, py0, kAxis, 2);
    c.line(px0, py0, px0, py1, kAxis, 2);
    c.text(8, py1 - 24, ch.yLabel, kAxis);
    int ly = py1 + 4;
    for (std::size_t part = ch.parts.size(); part-- > 0;) {  // legend top to bottom like the stack
        c.rect(px1 + 16, ly + 2, px1 + 36, ly + 12, ch.colors[part]);
        c.text(px1 + 44, ly, ch.parts[part], kAxis);
        ly += 24;
    }
    return save(path, c);
}

}  // namespace bvxtool
