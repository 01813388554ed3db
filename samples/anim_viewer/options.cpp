#include "options.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "shaders/viewer_layout.h"

namespace viewer {
namespace {

const char* kViewNames[VIEW_COUNT] = {"lit", "normals", "ao", "shadows", "reflections", "heat", "cells", "bricks"};

bool parseUint(const char* s, std::uint64_t lo, std::uint64_t hi, std::uint64_t& out) {
    if (!*s || *s == '-' || *s == '+') return false;
    errno = 0;
    char* end = nullptr;
    const unsigned long long v = std::strtoull(s, &end, 10);
    if (errno || *end || v < lo || v > hi) return false;
    out = v;
    return true;
}

bool parseDouble(const char* s, double lo, double hi, double& out) {
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(s, &end);
    if (errno || end == s || *end || !std::isfinite(v) || v < lo || v > hi) return false;
    out = v;
    return true;
}

}  // namespace

const char* viewName(std::uint32_t v) { return v < VIEW_COUNT ? kViewNames[v] : "?"; }

const char* usage() {
    return "usage: brickvox-viewer [SCENE] [--headless --frames N [--fps F] --out DIR [--json] [--check]]\n"
           "                       [--size WxH] [--frames N] [--animation NAME|INDEX] [--speed X] [--time T]\n"
           "                       [--resolution N|auto] [--max-steps N] [--ao-samples N] [--view MODE] [--no-vsync]\n"
           "                       [--no-overlay] [--vk-validation] [--device N] [--help]\n"
           "\n"
           "Plays an animated scene with a hybrid renderer on the brickmap that brickvox rebuilds every frame on\n"
           "the GPU: the G-buffer is rasterized from the brickmap's own triangles, then shadow, ambient-occlusion\n"
           "and reflection rays are traced through the brickmap (brickvox_trace.glsl) with a step cap.\n"
           "\n"
           "  SCENE              .gltf/.glb (skinned and rigid animation) or .obj; default: the built-in animated\n"
           "                     scene (built-in static scene, a skinned character, a waving subdivision flag)\n"
           "  --headless         no window or display: render N frames into DIR/frame_NNNN.png and\n"
           "                     DIR/contact_sheet.png, print per-frame statistics (--json: one JSON object)\n"
           "  --frames N         stop after N frames (windowed: default until the window closes)\n"
           "  --fps F            headless: animation time step 1/F s (default 30)\n"
           "  --size WxH         image size (default 640x360; windowed: the initial window size)\n"
           "  --check            headless: trace every frame's shadow and AO rays again on the CPU backend (same\n"
           "                     G-buffer samples, same rays, the CPU build of the same frame) and require at least\n"
           "                     --check-min (default 0.99) equal decisions; also require frames that are not blank\n"
           "                     and that change from frame to frame (so --frames 2 at least), and some ray\n"
           "                     compared. Exit 1 when a check fails.\n"
           "  --animation A      animation by name or index (an unknown one lists those that exist)\n"
           "  --speed X, --time T  playback speed (default 1) and start time in seconds (default 0)\n"
           "  --resolution N|auto  sub-cells along the grid's longest axis (16..2048, default 256), or auto:\n"
           "                     sized by the triangles (GridSpec::autoSized, 256 MB budget)\n"
           "  --max-steps N      step cap per ray: cells + sub-cells + triangle tests (0 = none, default 512)\n"
           "  --ao-samples N     ambient-occlusion rays per pixel (0..8, default 2)\n"
           "  --view MODE        lit, normals, ao, shadows, reflections, heat, cells, bricks\n"
           "  --no-vsync         present without waiting for vertical sync (mailbox or immediate)\n"
           "  --vk-validation    enable the Khronos validation layer (with synchronization checks); exit 3 if it\n"
           "                     reported anything\n"
           "  --resize-every N   windowed: resize the window every N frames (a test of the swapchain path)\n"
           "\n"
           "Window: left drag orbit, right/middle drag pan, wheel zoom. Keys: Space play/pause, N single step,\n"
           "A next animation, [ ] speed, V / 1..8 view mode, Up/Down step cap x2, +/- grid resolution x2,\n"
           "PageUp/PageDown render scale, O ambient-occlusion samples, Y vsync, P screenshot (PNG into --out or .),\n"
           "Tab overlay, Esc/Q quit.\n"
           "Exit codes: 0 ok, 1 a failure or a failed check, 2 bad input (arguments, scene file), 3 validation messages.";
}

bool parseOptions(int argc, char** argv, Options& o, std::string& error, bool& help) {
    help = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&](const char*& v) {
            if (i + 1 >= argc) {
                error = a + " needs a value";
                return false;
            }
            v = argv[++i];
            return true;
        };
        const char* v = nullptr;
        std::uint64_t u = 0;
        if (a == "--help" || a == "-h") {
            help = true;
            return true;
        } else if (a == "--headless") {
            o.headless = true;
        } else if (a == "--json") {
            o.json = true;
        } else if (a == "--check") {
            o.check = true;
        } else if (a == "--no-vsync") {
            o.vsync = false;
        } else if (a == "--no-overlay") {
            o.overlay = false;
        } else if (a == "--vk-validation") {
            o.validation = true;
        } else if (a == "--frames") {
            if (!value(v) || !parseUint(v, 1, 1000000, u)) return error = "--frames: expected 1..1000000, got '" + std::string(v ? v : "") + "'", false;
            o.frames = int(u);
        } else if (a == "--fps") {
            if (!value(v) || !parseDouble(v, 0.01, 10000, o.fps)) return error = "--fps: expected a number in 0.01..10000", false;
        } else if (a == "--size") {
            if (!value(v)) return false;
            const char* x = std::strchr(v, 'x');
            std::uint64_t w = 0, h = 0;
            if (!x || !parseUint(std::string(v, x).c_str(), 16, 8192, w) || !parseUint(x + 1, 16, 8192, h))
                return error = "--size: expected WxH with 16..8192 each, got '" + std::string(v) + "'", false;
            o.width = std::uint32_t(w);
            o.height = std::uint32_t(h);
        } else if (a == "--out") {
            if (!value(v)) return false;
            o.out = v;
        } else if (a == "--animation") {
            if (!value(v)) return false;
            o.animation = v;
        } else if (a == "--speed") {
            if (!value(v) || !parseDouble(v, -100, 100, o.speed)) return error = "--speed: expected a number in -100..100", false;
        } else if (a == "--time") {
            if (!value(v) || !parseDouble(v, -1e6, 1e6, o.startTime)) return error = "--time: expected seconds in -1e6..1e6", false;
        } else if (a == "--resolution") {
            if (!value(v)) return false;
            if (std::string(v) == "auto") {
                o.resolution = 0;
            } else {
                if (!parseUint(v, 16, 2048, u)) return error = "--resolution: expected 16..2048 or auto", false;
                o.resolution = std::uint32_t(u);
            }
        } else if (a == "--max-steps") {
            if (!value(v) || !parseUint(v, 0, 1u << 24, u)) return error = "--max-steps: expected 0..16777216", false;
            o.maxSteps = std::uint32_t(u);
        } else if (a == "--ao-samples") {
            if (!value(v) || !parseUint(v, 0, MAX_AO_SAMPLES, u)) return error = "--ao-samples: expected 0..8", false;
            o.aoSamples = std::uint32_t(u);
        } else if (a == "--check-min") {
            if (!value(v) || !parseDouble(v, 0, 1, o.checkMin)) return error = "--check-min: expected 0..1", false;
        } else if (a == "--resize-every") {
            if (!value(v) || !parseUint(v, 1, 1000000, u)) return error = "--resize-every: expected 1..1000000", false;
            o.resizeEvery = int(u);
        } else if (a == "--device") {
            if (!value(v) || !parseUint(v, 0, 64, u)) return error = "--device: expected an index 0..64", false;
            o.device = int(u);
        } else if (a == "--view") {
            if (!value(v)) return false;
            std::uint32_t k = 0;
            while (k < VIEW_COUNT && std::string(kViewNames[k]) != v) ++k;
            if (k == VIEW_COUNT) return error = "--view: unknown mode '" + std::string(v) + "' (lit, normals, ao, shadows, reflections, heat, cells, bricks)", false;
            o.view = k;
        } else if (!a.empty() && a[0] == '-') {
            error = "unknown option " + a;
            return false;
        } else if (o.scene.empty()) {
            o.scene = a;
        } else {
            error = "more than one scene given ('" + o.scene + "' and '" + a + "')";
            return false;
        }
    }
    if (o.headless && o.frames == 0) return error = "--headless needs --frames N", false;
    if (o.headless && o.out.empty()) return error = "--headless needs --out DIR", false;
    if (o.check && !o.headless) return error = "--check needs --headless", false;
    return true;
}

}  // namespace viewer
