#include "image_io.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <stb/stb_image_write.h>
#include <brickvox/output_file.h>

namespace viewer {

bvx::Status writePng(const std::string& path, const Rgba8Image& img) {
    std::vector<std::uint8_t> png;  // encoded in memory, then written whole or not at all
    auto append = [](void* ctx, void* data, int size) {
        auto* v = static_cast<std::vector<std::uint8_t>*>(ctx);
        v->insert(v->end(), static_cast<std::uint8_t*>(data), static_cast<std::uint8_t*>(data) + size);
    };
    if (!stbi_write_png_to_func(append, &png, int(img.width), int(img.height), 4, img.pixels.data(), int(img.width * 4)))
        return bvx::Status(bvx::ErrorCode::IoError, path + ": cannot encode the PNG");
    return bvx::writeFileAtomically(path, png);
}

Rgba8Image thumbnail(const Rgba8Image& img, std::uint32_t maxWidth) {
    const std::uint32_t f = std::max<std::uint32_t>(1, (img.width + maxWidth - 1) / maxWidth);
    Rgba8Image t;
    t.width = img.width / f;
    t.height = img.height / f;
    t.pixels.resize(std::size_t(t.width) * t.height * 4);
    for (std::uint32_t y = 0; y < t.height; ++y)
        for (std::uint32_t x = 0; x < t.width; ++x)
            for (int c = 0; c < 4; ++c) {
                unsigned sum = 0;
                for (std::uint32_t dy = 0; dy < f; ++dy)
                    for (std::uint32_t dx = 0; dx < f; ++dx) sum += img.pixels[(std::size_t(y * f + dy) * img.width + (x * f + dx)) * 4 + c];
                t.pixels[(std::size_t(y) * t.width + x) * 4 + c] = std::uint8_t(sum / (f * f));
            }
    return t;
}

Rgba8Image contactSheet(const std::vector<Rgba8Image>& thumbs, std::uint32_t columns) {
    Rgba8Image sheet;
    if (thumbs.empty()) return sheet;
    const std::uint32_t tw = thumbs[0].width, th = thumbs[0].height, gap = 2;
    const std::uint32_t cols = std::min<std::uint32_t>(columns, std::uint32_t(thumbs.size()));
    const std::uint32_t rows = std::uint32_t((thumbs.size() + cols - 1) / cols);
    sheet.width = cols * (tw + gap) + gap;
    sheet.height = rows * (th + gap) + gap;
    sheet.pixels.assign(std::size_t(sheet.width) * sheet.height * 4, 32);
    for (std::size_t i = 0; i < thumbs.size(); ++i) {
        const std::uint32_t ox = gap + std::uint32_t(i % cols) * (tw + gap), oy = gap + std::uint32_t(i / cols) * (th + gap);
        for (std::uint32_t y = 0; y < th && y < thumbs[i].height; ++y)
            std::copy_n(&thumbs[i].pixels[std::size_t(y) * thumbs[i].width * 4], std::size_t(std::min(tw, thumbs[i].width)) * 4,
                        &sheet.pixels[(std::size_t(oy + y) * sheet.width + ox) * 4]);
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
