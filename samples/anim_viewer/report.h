// What the viewer reports of each frame (a text line, or one JSON object for the run) and the
// headless run's acceptance checks.
#pragma once
#include <cstdint>
#include <map>
#include <string>

#include <brickvox/stats.h>

#include "check.h"
#include "renderer.h"

namespace viewer {

struct FrameReport {
    int frame = 0;
    double time = 0;
    PassTimes passes;
    bvx::BuildStats build;  // arrives two frames late (haveBuild)
    bool haveBuild = false;
    double stddev = -1, change = -1;  // image contrast and mean change from the previous frame (readback frames)
    std::string png;
    CheckResult check;
    bool checked = false;
    double geometry = 0;  // --check: fraction of pixels on geometry
    double moved = -1;    // --check: fraction of pixels whose G-buffer sample changed since the previous frame
};

struct RunInfo {
    std::string scene, device, contactSheet;
    std::uint32_t width = 0, height = 0;
    std::uint64_t triangles = 0;
};

void printFrameLine(const FrameReport& r);
// The failures of a checked headless run ("" when it passes): frames blank, nothing moving,
// agreement below `minAgreement`, grids that differ, incomplete GPU frames.
std::string checkFailures(const std::map<int, FrameReport>& reports, double minAgreement);
void printJson(const RunInfo& run, const std::map<int, FrameReport>& reports, bool checked, const std::string& failures);

}  // namespace viewer
