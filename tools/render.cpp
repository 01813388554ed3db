// Shading modes of `brickvox trace` and PNG output.
#include "render.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <glm/geometric.hpp>
#include <stb/stb_image_write.h>  // implementation in libstb

#include <brickvox/output_file.h>

#include "input_limits.h"

namespace bvxtool {

namespace {

using bvx::Hit;
using bvx::Ray;

constexpr glm::vec3 kBackground{0.16f, 0.18f, 0.22f};
constexpr glm::vec3 kCapped{1.0f, 0.0f, 1.0f};

// Normal turned towards the ray's origin side.
glm::vec3 facing(const Hit& h, const Ray& r) { return glm::dot(h.normal, r.dir) > 0.0f ? -h.normal : h.normal; }
glm::vec3 hitPoint(const Hit& h, const Ray& r) { return r.origin + h.t * r.dir; }

// A small deterministic hash (PCG) for per-pixel AO directions.
std::uint32_t hash(std::uint32_t x) {
    x = x * 747796405u + 2891336453u;
    x = ((x >> ((x >> 28u) + 4u)) ^ x) * 277803737u;
    return (x >> 22u) ^ x;
}
float unit(std::uint32_t x) { return float(hash(x) >> 8) * (1.0f / 16777216.0f); }

// Cosine-weighted direction around n.
glm::vec3 cosineDir(const glm::vec3& n, float r1, float r2) {
    const glm::vec3 a = std::fabs(n.x) > 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    const glm::vec3 t = glm::normalize(glm::cross(a, n)), b = glm::cross(n, t);
    const float phi = 6.2831853f * r1, s = std::sqrt(r2);
    return glm::normalize(std::cos(phi) * s * t + std::sin(phi) * s * b + std::sqrt(std::max(0.0f, 1.0f - r2)) * n);
}

// black -> blue -> red -> yellow -> white
glm::vec3 ramp(float v) {
    v = std::clamp(v, 0.0f, 1.0f);
    const glm::vec3 stops[] = {{0, 0, 0}, {0.1f, 0.2f, 0.9f}, {0.9f, 0.1f, 0.2f}, {1.0f, 0.85f, 0.1f}, {1, 1, 1}};
    const float x = v * 4.0f;
    const int i = std::min(int(x), 3);
    return glm::mix(stops[i], stops[i + 1], x - float(i));
}

void put(Image& img, std::size_t i, glm::vec3 c) {
    for (int k = 0; k < 3; ++k) {
        const float s = std::pow(std::clamp(c[k], 0.0f, 1.0f), 1.0f / 2.2f);  // to sRGB-ish
        img.rgb[3 * i + k] = std::uint8_t(std::lround(s * 255.0f));
    }
}

// Traces `rays` as any-hit secondary rays and adds to `info`.
bvx::Status traceSecondary(const ShadeParams& p, const TraceFn& trace, const std::vector<Ray>& rays, std::vector<Hit>& hits,
                           ShadeInfo& info) {
    hits.resize(rays.size());
    bvx::TraceOptions o = p.options;
    o.anyHit = true;
    const auto t0 = std::chrono::steady_clock::now();
    bvx::Status s = trace(rays, hits, o, &info.secondary, {});
    info.secondaryMs += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    info.secondaryRays += rays.size();
    return s;
}

}  // namespace

bool parseMode(const std::string& s, Mode& m) {
    if (s == "normals") m = Mode::Normals;
    else if (s == "shaded") m = Mode::Shaded;
    else if (s == "ao") m = Mode::Ao;
    else if (s == "heat") m = Mode::Heat;
    else return false;
    return true;
}

const char* toString(Mode m) {
    switch (m) {
        case Mode::Normals: return "normals";
        case Mode::Shaded: return "shaded";
        case Mode::Ao: return "ao";
        case Mode::Heat: return "heat";
    }
    return "?";
}

bvx::Status shade(const ShadeParams& p, std::span<const Ray> primary, std::span<const Hit> hits,
                  std::span<const bvx::RayCost> costs, const TraceFn& trace, Image& img, ShadeInfo& info) {
    const std::size_t n = primary.size();
    img.rgb.assign(n * 3, 0);
    const glm::vec3 light = glm::normalize(p.light);
    std::vector<float> visible(n, 1.0f);  // shaded: 0/1 light visibility; ao: unoccluded fraction

    if (p.mode == Mode::Shaded || p.mode == Mode::Ao) {
        // One batch of secondary rays for all pixels (per AO sample), so the GPU gets big dispatches.
        const unsigned samples = p.mode == Mode::Shaded ? 1u : std::max(1u, p.aoRays);
        std::vector<std::size_t> pixel;
        for (std::size_t i = 0; i < n; ++i)
            if (hits[i].flags & bvx::kHit) pixel.push_back(i);
        std::vector<Ray> rays(pixel.size());
        std::vector<Hit> out;
        std::vector<unsigned> open(n, 0);
        for (unsigned s = 0; s < samples; ++s) {
            for (std::size_t k = 0; k < pixel.size(); ++k) {
                const std::size_t i = pixel[k];
                const glm::vec3 nf = facing(hits[i], primary[i]);
                Ray& r = rays[k];
                r.origin = hitPoint(hits[i], primary[i]) + p.offset * nf;
                r.tmin = 0.0f;
                if (p.mode == Mode::Shaded) {
                    r.dir = light;
                    r.tmax = INFINITY;
                } else {
                    const std::uint32_t seed = std::uint32_t(i) * 16u * 1024u + s * 2u;
                    r.dir = cosineDir(nf, unit(seed), unit(seed + 1u));
                    r.tmax = p.aoDistance;
                }
            }
            if (bvx::Status st = traceSecondary(p, trace, rays, out, info); !st) return st;
            for (std::size_t k = 0; k < pixel.size(); ++k) open[pixel[k]] += (out[k].flags & bvx::kHit) ? 0u : 1u;
        }
        for (std::size_t k = 0; k < pixel.size(); ++k) visible[pixel[k]] = float(open[pixel[k]]) / float(samples);
    }

    if (p.mode == Mode::Heat) {
        std::vector<std::uint32_t> c;
        for (std::size_t i = 0; i < n && i < costs.size(); ++i)
            c.push_back(costs[i].cells + costs[i].subCells + costs[i].triangleTests);
        std::sort(c.begin(), c.end());
        info.heatScale = c.empty() ? 1.0 : std::max<double>(1.0, c[c.size() * 99 / 100]);  // 99th percentile
    }

    for (std::size_t i = 0; i < n; ++i) {
        const Hit& h = hits[i];
        if (p.mode == Mode::Heat) {
            const bvx::RayCost c = i < costs.size() ? costs[i] : bvx::RayCost{};
            put(img, i, ramp(float(double(c.cells + c.subCells + c.triangleTests) / info.heatScale)));
            continue;
        }
        if (h.flags & bvx::kInvalid) continue;  // black
        if (h.flags & bvx::kCapped) {
            put(img, i, kCapped);
            continue;
        }
        if (!(h.flags & bvx::kHit)) {
            put(img, i, kBackground);
            continue;
        }
        const glm::vec3 nf = facing(h, primary[i]);
        glm::vec3 c;
        switch (p.mode) {
            case Mode::Normals: c = 0.5f * (nf + 1.0f); break;
            case Mode::Shaded: c = glm::vec3(0.8f, 0.78f, 0.74f) * (0.12f + 0.88f * std::max(0.0f, glm::dot(nf, light)) * visible[i]); break;
            default: c = glm::vec3(std::pow(visible[i], 2.2f)); break;  // shown linearly: put() applies gamma
        }
        put(img, i, c);
    }
    return bvx::Status::ok();
}

bvx::Status writePng(const std::string& path, const Image& img) {
    namespace fs = std::filesystem;
    if (std::string e = checkOutputFile("--out", path); !e.empty()) return bvx::Status(bvx::ErrorCode::InvalidArgument, e);
    // Encoded in memory, then written whole or not at all (bvx::OutputFile).
    std::vector<std::uint8_t> png;
    auto append = [](void* ctx, void* data, int size) {
        auto* v = static_cast<std::vector<std::uint8_t>*>(ctx);
        v->insert(v->end(), static_cast<std::uint8_t*>(data), static_cast<std::uint8_t*>(data) + size);
    };
    if (!stbi_write_png_to_func(append, &png, int(img.width), int(img.height), 3, img.rgb.data(), int(img.width * 3)))
        return bvx::Status(bvx::ErrorCode::IoError, path + ": cannot encode the PNG");
    return bvx::writeFileAtomically(path, png);
}

}  // namespace bvxtool
