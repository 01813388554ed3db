#include "check.h"

#include <cstdio>
#include <cstring>

#include <brickvox/trace.h>
#include <brickvox_frame.h>

namespace viewer {

std::string CheckResult::summary() const {
    char buf[320];
    std::snprintf(buf, sizeof(buf),
                  "check: %llu samples; shadow rays %llu, %.4f%% equal; AO rays %llu, %.4f%% equal; traced-set differences %llu; "
                  "grid %s; GPU frame %s",
                  (unsigned long long)pixels, (unsigned long long)shadowRays, 100.0 * shadowAgreement(), (unsigned long long)aoRays,
                  100.0 * aoAgreement(), (unsigned long long)tracedDiffer, gridEqual ? "equal" : "DIFFERENT",
                  gpuComplete ? "complete" : "INCOMPLETE");
    return buf;
}

namespace {
std::uint32_t decision(const bvx::Hit& h) {
    return (h.flags & bvx::kHit ? SHADOW_OCCLUDED : 0u) | (h.flags & bvx::kCapped ? SHADOW_CAPPED : 0u);
}
}  // namespace

CheckResult checkFrame(const FrameReadback& gpu, const bvx::Brickmap& cpu, const ViewPush& push) {
    CheckResult r;
    bvx::layout::FrameInfo info;
    std::memcpy(&info, gpu.frameInfo, sizeof(info));
    r.gridEqual = std::memcmp(&info.grid, &cpu.grid, sizeof(bvx::GridDesc)) == 0;
    r.gpuComplete = info.status == 0;
    const float offset = viewerOffset(info.grid.cellSize);  // the GPU frame's grid, as rays.comp uses
    std::vector<bvx::Ray> shadowRays, aoRays;
    std::vector<std::uint32_t> shadowGpu, aoGpu;
    for (std::size_t i = 0; i < gpu.triangle.size(); ++i) {
        if (gpu.triangle[i] == 0) continue;
        ++r.pixels;
        const vec3 p(gpu.position[i]);
        const vec3 n = viewerFacing(vec3(gpu.normal[i]), p, push.eye);
        const PixelRays& px = gpu.pixels[i];
        const bool traced = viewerFacesLight(n, push.lightDir);
        if (traced != ((px.shadow & SHADOW_TRACED) != 0)) ++r.tracedDiffer;
        if (traced && (px.shadow & SHADOW_TRACED)) {
            shadowRays.push_back(viewerShadowRay(p, n, push.lightDir, offset));
            shadowGpu.push_back(px.shadow & (SHADOW_OCCLUDED | SHADOW_CAPPED));
        }
        for (std::uint32_t k = 0; k < push.aoSamples; ++k) {
            aoRays.push_back(viewerAoRay(p, n, offset, push.aoRadius, std::uint32_t(i), push.frame, k));
            aoGpu.push_back(((px.ao >> k) & 1u ? SHADOW_OCCLUDED : 0u) | ((px.ao >> (8 + k)) & 1u ? SHADOW_CAPPED : 0u));
        }
    }
    bvx::TraceOptions opt;
    opt.anyHit = true;
    opt.maxSteps = push.maxSteps;
    std::vector<bvx::Hit> hits(shadowRays.size());
    (void)bvx::traceRays(cpu, shadowRays, hits, opt);  // hits sized to the rays: cannot fail
    r.shadowRays = hits.size();
    for (std::size_t i = 0; i < hits.size(); ++i) r.shadowEqual += decision(hits[i]) == shadowGpu[i];
    hits.resize(aoRays.size());
    (void)bvx::traceRays(cpu, aoRays, hits, opt);
    r.aoRays = hits.size();
    for (std::size_t i = 0; i < hits.size(); ++i) r.aoEqual += decision(hits[i]) == aoGpu[i];
    return r;
}

}  // namespace viewer
