#include "image_io.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <stb/stb_image_write.h>

namespace viewer {

bvx::Status writePng(const std::string& path, const Rgba8Image& img) {
    if (!stbi_write_png(path.c_str(), int(img.width), int(img.height), 4, img.pixels.data(), int(img.width * 4)))
        return bvx::Status(bvx::ErrorCode::IoError, path + ": cannot write the PNG file");
    return bvx::Status::ok();
}

Rgba8Image contactSheet(const std::vector<Rgba8Image>& frames, std::uint32_t columns, std::uint32_t thumbWidth) {
    Rgba8Image sheet;
    if (frames.empty()) return sheet;
    const std::uint32_t w = frames[0].width, h = frames[0].height;
    const std::uint32_t f = std::max<std::uint32_t>(1, (w + thumbWidth - 1) / thumbWidth);  // integer box filter
    const std::uint32_t tw = w / f, th = h / f, gap = 2;
    const std::uint32_t cols = std::min<std::uint32_t>(columns, std::uint32_t(frames.size()));
    const std::uint32_t rows = std::uint32_t((frames.size() + cols - 1) / cols);
    sheet.width = cols * (tw + gap) + gap;
    sheet.height = rows * (th + gap) + gap;
    sheet.pixels.assign(std::size_t(sheet.width) * sheet.height * 4, 32);
    for (std::size_t i = 0; i < frames.size(); ++i) {
        const std::uint32_t ox = gap + std::uint32_t(i % cols) * (tw + gap), oy = gap + std::uint32_t(i / cols) * (th + gap);
        for (std::uint32_t y = 0; y < th; ++y)
            for (std::uint32_t x = 0; x < tw; ++x)
                for (int c = 0; c < 4; ++c) {
                    unsigned sum = 0;
                    for (std::uint32_t dy = 0; dy < f; ++dy)
                        for (std::uint32_t dx = 0; dx < f; ++dx)
                            sum += frames[i].pixels[(std::size_t(y * f + dy) * w + (x * f + dx)) * 4 + c];
                    sheet.pixels[(std::size_t(oy + y) * sheet.width + (ox + x)) * 4 + c] = std::uint8_t(sum / (f * f));
                }
    }
    return sheet;
}

double meanAbsDifference(const Rgba8Image& a, const Rgba8Image& b) {
    if (a.pixels.size() != b.pixels.size() || a.pixels.empty()) return 0.0;
    double sum = 0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) sum += std::abs(int(a.pixels[i]) - int(b.pixels[i]));
    return sum / double(a.pixels.size());
}

double luminanceStdDev(const Rgba8Image& img) {
    const std::size_t n = std::size_t(img.width) * img.height;
    if (n == 0) return 0.0;
    double s = 0, s2 = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double l = 0.2126 * img.pixels[4 * i] + 0.7152 * img.pixels[4 * i + 1] + 0.0722 * img.pixels[4 * i + 2];
        s += l;
        s2 += l * l;
    }
    const double mean = s / double(n);
    return std::sqrt(std::max(0.0, s2 / double(n) - mean * mean));
}

}  // namespace viewer
