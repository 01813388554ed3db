// The overlay: lines of text rasterized on the host (stb_easy_font) into a coverage mask that the
// composite pass blends over the image's top-left corner — the same in a window and in PNGs.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace viewer {

struct OverlayMask {
    std::uint32_t width = 0, height = 0;  // 0 x 0: no overlay
    std::vector<std::uint8_t> coverage;   // width * height bytes, row-major
};

// Rasterizes `lines` at `scale` pixels per font unit, clipped to maxWidth x maxHeight.
OverlayMask renderOverlay(const std::vector<std::string>& lines, std::uint32_t maxWidth, std::uint32_t maxHeight, int scale = 2);

}  // namespace viewer
