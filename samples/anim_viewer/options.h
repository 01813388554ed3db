// Command line of brickvox-viewer.
#pragma once
#include <cstdint>
#include <string>

namespace viewer {

struct Options {
    std::string scene;  // empty: the built-in animated scene
    bool headless = false;
    int frames = 0;  // 0: until the window closes (windowed); headless needs N
    double fps = 30.0;
    std::uint32_t width = 640, height = 360;
    std::string out;  // headless: PNG frames, contact sheet; windowed: screenshots ("." if empty)
    bool json = false;
    std::string animation;  // name or index; empty: the first
    double speed = 1.0;
    double startTime = 0.0;
    std::uint32_t resolution = 256;  // 0: automatic (GridSpec::autoSized)
    std::uint32_t maxSteps = 512;
    std::uint32_t aoSamples = 2;
    std::uint32_t view = 0;
    bool vsync = true;
    bool check = false;
    double checkMin = 0.99;
    bool validation = false;
    int device = -1;
    bool overlay = true;
    int resizeEvery = 0;  // windowed test hook: resize the window every N frames
};

// Parses argv; on error returns false with a one-line `error`. `--help` sets `help`.
bool parseOptions(int argc, char** argv, Options& o, std::string& error, bool& help);
const char* usage();
const char* viewName(std::uint32_t view);

}  // namespace viewer
