#include "report.h"

#include <cstdio>

namespace viewer {
namespace {

std::string jsonString(const std::string& s) {
    std::string o = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') o += '\\', o += c;
        else if (static_cast<unsigned char>(c) < 0x20) {
            char b[8];
            std::snprintf(b, sizeof(b), "\\u%04x", c);
            o += b;
        } else {
            o += c;
        }
    }
    return o + "\"";
}

std::string pct(double x) {
    char b[32];
    std::snprintf(b, sizeof(b), "%.2f%%", 100 * x);
    return b;
}

}  // namespace

void printFrameLine(const FrameReport& r) {
    const PassTimes& p = r.passes;
    std::printf("frame %d: t %.3f s, G-buffer %.2f, shadow %.2f, AO %.2f, reflect %.2f, composite %.2f ms GPU; %u shadow / %u AO / %u "
                "reflection rays, %u capped",
                r.frame, r.time, p.raster, p.shadow, p.ao, p.reflect, p.composite, p.rays.shadowRays, p.rays.aoRays, p.rays.reflectRays,
                p.rays.shadowCapped + p.rays.aoCapped + p.rays.reflectCapped);
    if (r.stddev >= 0) std::printf("; image stddev %.1f", r.stddev);
    if (r.change >= 0) std::printf(", change %.2f", r.change);
    if (r.checked) std::printf("\n  %s; %.1f%% geometry, %s of the samples moved", r.check.summary().c_str(), 100 * r.geometry,
                               r.moved >= 0 ? pct(r.moved).c_str() : "n/a");
    std::printf("\n");
    std::fflush(stdout);
}

std::string checkFailures(const std::map<int, FrameReport>& reports, double minAgreement) {
    std::string f;
    int moving = 0, compared = 0;
    std::uint64_t rays = 0;  // shadow and AO rays compared with the CPU tracer, all frames
    for (const auto& [frame, r] : reports) {
        rays += r.check.shadowRays + r.check.aoRays;
        const std::string name = "frame " + std::to_string(frame);
        if (!r.checked) {
            f += name + " was not checked; ";
            continue;
        }
        if (r.geometry < 0.01) f += name + " is blank (" + pct(r.geometry) + " of the pixels show geometry); ";
        if (r.moved >= 0) ++compared, moving += r.moved > 0;
        if (!r.check.gpuComplete) f += name + " is an incomplete GPU frame; ";
        if (!r.check.gridEqual) f += name + " has a grid that differs from the CPU build's; ";
        if (r.check.shadowAgreement() < minAgreement) f += name + " shadow agreement " + pct(r.check.shadowAgreement()) + "; ";
        if (r.check.aoAgreement() < minAgreement) f += name + " AO agreement " + pct(r.check.aoAgreement()) + "; ";
    }
    if (compared > 0 && moving == 0) f += "no frame's G-buffer differs from the one before (nothing moves); ";
    // Agreement over no rays, or motion with no frame before, would pass without comparing anything.
    if (reports.empty()) f += "no frame was rendered; ";
    else if (rays == 0) f += "no shadow or AO ray was compared with the CPU tracer in any frame (nothing to check); ";
    if (!reports.empty() && compared == 0) f += "no frame had one before it to compare with (motion is checked from --frames 2); ";
    return f;
}

void printJson(const RunInfo& run, const std::map<int, FrameReport>& reports, bool checked, const std::string& failures) {
    std::printf("{\"scene\": %s, \"device\": %s, \"size\": [%u, %u], \"triangles\": %llu, \"contact_sheet\": %s, \"frames\": [\n",
                jsonString(run.scene).c_str(), jsonString(run.device).c_str(), run.width, run.height, (unsigned long long)run.triangles,
                jsonString(run.contactSheet).c_str());
    std::size_t i = 0;
    for (const auto& [frame, r] : reports) {
        const PassTimes& p = r.passes;
        std::printf("  {\"frame\": %d, \"time\": %.4f, \"png\": %s, \"stddev\": %.2f, \"change\": %.3f, \"gpu_ms\": {\"gbuffer\": %.3f, "
                    "\"shadow\": %.3f, \"ao\": %.3f, \"reflect\": %.3f, \"composite\": %.3f}, \"rays\": {\"shadow\": %u, \"ao\": %u, "
                    "\"reflect\": %u, \"capped\": %u}",
                    frame, r.time, jsonString(r.png).c_str(), r.stddev, r.change, p.raster, p.shadow, p.ao, p.reflect, p.composite,
                    p.rays.shadowRays, p.rays.aoRays, p.rays.reflectRays, p.rays.shadowCapped + p.rays.aoCapped + p.rays.reflectCapped);
        if (r.haveBuild) {
            std::printf(", \"build\": {\"gpu_ms\": %.3f, \"complete\": %s, \"occupied_cells\": %llu, \"bricks\": %llu, \"list_entries\": %llu, "
                        "\"bytes\": %llu, \"stages\": {",
                        r.build.totalMs, r.build.complete ? "true" : "false", (unsigned long long)r.build.occupiedCells,
                        (unsigned long long)r.build.bricks, (unsigned long long)(r.build.cellEntries + r.build.subCellEntries),
                        (unsigned long long)r.build.bytes);
            for (std::size_t k = 0; k < r.build.stages.size(); ++k)
                std::printf("%s%s: %.3f", k ? ", " : "", jsonString(r.build.stages[k].stage).c_str(), r.build.stages[k].ms);
            std::printf("}}");
        } else {
            std::printf(", \"build\": null");  // the last two frames: their statistics would arrive with later frames
        }
        if (r.checked)
            std::printf(", \"check\": {\"samples\": %llu, \"geometry\": %.4f, \"moved\": %.4f, \"shadow_rays\": %llu, \"shadow_agreement\": %.6f, "
                        "\"ao_rays\": %llu, \"ao_agreement\": %.6f, \"grid_equal\": %s, \"gpu_complete\": %s}",
                        (unsigned long long)r.check.pixels, r.geometry, r.moved, (unsigned long long)r.check.shadowRays,
                        r.check.shadowAgreement(), (unsigned long long)r.check.aoRays, r.check.aoAgreement(),
                        r.check.gridEqual ? "true" : "false", r.check.gpuComplete ? "true" : "false");
        std::printf("}%s\n", ++i < reports.size() ? "," : "");
    }
    std::printf("], \"check\": %s}\n", !checked ? "null" : failures.empty() ? "\"passed\"" : jsonString("failed: " + failures).c_str());
}

}  // namespace viewer
