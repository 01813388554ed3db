// Pictures from traced rays for `brickvox trace`: normals, Lambert with hard shadows, ambient
// occlusion and a traversal-cost heat map; PNG output.
#pragma once
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include <brickvox/status.h>
#include <brickvox/trace.h>

namespace bvxtool {

// Traces rays on the chosen backend (CPU or Vulkan), like bvx::traceRays.
using TraceFn = std::function<bvx::Status(std::span<const bvx::Ray>, std::span<bvx::Hit>, const bvx::TraceOptions&,
                                          bvx::TraceStats*, std::span<bvx::RayCost>)>;

enum class Mode { Normals, Shaded, Ao, Heat };
bool parseMode(const std::string& s, Mode& m);
const char* toString(Mode m);

struct Image {
    std::uint32_t width = 0, height = 0;
    std::vector<std::uint8_t> rgb;  // 3 bytes per pixel, rows from the top
};

struct ShadeParams {
    Mode mode = Mode::Shaded;
    glm::vec3 light{0.35f, 0.85f, 0.4f};  // direction towards the light (shaded)
    unsigned aoRays = 16;                 // hemisphere rays per pixel (ao)
    float aoDistance = 1.0f;              // their tmax (ao)
    float offset = 1e-4f;                 // secondary ray origins move this far off the surface
    bvx::TraceOptions options;            // maxSteps of the secondary rays
};

struct ShadeInfo {
    std::uint64_t secondaryRays = 0;
    double secondaryMs = 0.0;  // wall time of the secondary trace calls
    bvx::TraceStats secondary;
    double heatScale = 0.0;    // heat: the cost shown as white
};

// Shades one pixel per primary ray (`costs` is needed by Heat). Misses get a background colour,
// capped rays magenta, invalid rays black.
bvx::Status shade(const ShadeParams& p, std::span<const bvx::Ray> primary, std::span<const bvx::Hit> hits,
                  std::span<const bvx::RayCost> costs, const TraceFn& trace, Image& img, ShadeInfo& info);

// Writes an RGB PNG to a temporary name beside `path`, then renames it into place.
bvx::Status writePng(const std::string& path, const Image& img);

}  // namespace bvxtool
