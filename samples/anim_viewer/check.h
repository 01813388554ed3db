// The check of the hybrid renderer against the CPU tracer: for one frame, every shadow and AO ray
// the GPU traced is generated again on the host from the read-back G-buffer sample (the same
// functions, viewer_layout.h) and traced by bvx::traceRays through the CPU backend's brickmap of
// the same frame (a CPU DynamicScene posed identically); the decisions are compared.
#pragma once
#include <cstdint>
#include <string>

#include <brickvox/brickmap.h>

#include "renderer.h"

namespace viewer {

struct CheckResult {
    std::uint64_t pixels = 0;        // G-buffer samples on geometry
    std::uint64_t shadowRays = 0, shadowEqual = 0;
    std::uint64_t aoRays = 0, aoEqual = 0;
    std::uint64_t tracedDiffer = 0;  // pixels where GPU and CPU disagree on whether a shadow ray is traced
    bool gridEqual = false;          // the GPU frame's grid (FrameInfo) equals the CPU build's, bit for bit
    bool gpuComplete = false;        // FrameInfo::status == 0
    double shadowAgreement() const { return shadowRays ? double(shadowEqual) / double(shadowRays) : 1.0; }
    double aoAgreement() const { return aoRays ? double(aoEqual) / double(aoRays) : 1.0; }
    std::string summary() const;
};

CheckResult checkFrame(const FrameReadback& gpu, const bvx::Brickmap& cpu, const ViewPush& push);

}  // namespace viewer
