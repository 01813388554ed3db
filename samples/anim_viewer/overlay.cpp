#include "overlay.h"

#include <algorithm>
#include <cmath>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include <stb/stb_easy_font.h>
#pragma GCC diagnostic pop

namespace viewer {

OverlayMask renderOverlay(const std::vector<std::string>& lines, std::uint32_t maxWidth, std::uint32_t maxHeight, int scale) {
    OverlayMask m;
    if (lines.empty() || maxWidth == 0 || maxHeight == 0) return m;
    constexpr int kLine = 9;  // font units per line (the font is 7 high)
    int widest = 0;
    for (const auto& l : lines) widest = std::max(widest, stb_easy_font_width(const_cast<char*>(l.c_str())));
    m.width = std::min<std::uint32_t>(maxWidth, std::uint32_t((widest + 4) * scale));
    m.height = std::min<std::uint32_t>(maxHeight, std::uint32_t((int(lines.size()) * kLine + 3) * scale));
    m.coverage.assign(std::size_t(m.width) * m.height, 0);
    std::vector<char> quads(64 * 1024);
    for (std::size_t li = 0; li < lines.size(); ++li) {
        const int n = stb_easy_font_print(2.0f, 2.0f + float(li * kLine), const_cast<char*>(lines[li].c_str()), nullptr, quads.data(),
                                          int(quads.size()));
        const float* v = reinterpret_cast<const float*>(quads.data());
        for (int q = 0; q < n; ++q) {  // 4 vertices of 16 bytes (x, y, z, rgba) per axis-aligned quad
            const float* a = v + q * 16;
            const float x0 = a[0] * float(scale), y0 = a[1] * float(scale), x1 = a[8] * float(scale), y1 = a[9] * float(scale);
            const int ix0 = std::max(0, int(std::floor(std::min(x0, x1)))), ix1 = std::min(int(m.width), int(std::ceil(std::max(x0, x1))));
            const int iy0 = std::max(0, int(std::floor(std::min(y0, y1)))), iy1 = std::min(int(m.height), int(std::ceil(std::max(y0, y1))));
            for (int y = iy0; y < iy1; ++y)
                for (int x = ix0; x < ix1; ++x) m.coverage[std::size_t(y) * m.width + std::size_t(x)] = 255;
        }
    }
    return m;
}

}  // namespace viewer
