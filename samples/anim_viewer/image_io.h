// PNG frames and the contact sheet of a headless run (stb_image_write).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <brickvox/status.h>

namespace viewer {

struct Rgba8Image {
    std::uint32_t width = 0, height = 0;
    std::vector<std::uint8_t> pixels;  // RGBA, row-major from the top
};

// Writes `img` to `path` as PNG; IoError naming the path on failure.
bvx::Status writePng(const std::string& path, const Rgba8Image& img);

// `img` box-filtered by an integer factor to at most `maxWidth` pixels wide.
Rgba8Image thumbnail(const Rgba8Image& img, std::uint32_t maxWidth);
// Tiles `thumbs` (all the same size) into a sheet of at most `columns` columns.
Rgba8Image contactSheet(const std::vector<Rgba8Image>& thumbs, std::uint32_t columns);

// Mean absolute difference of two images of one size, per channel value (0..255).
double meanAbsDifference(const Rgba8Image& a, const Rgba8Image& b);
// Standard deviation of the luminance (a blank image has 0).
double luminanceStdDev(const Rgba8Image& img);

}  // namespace viewer
