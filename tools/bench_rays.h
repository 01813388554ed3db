// The rays of the benchmarks (`brickvox bench --scene`, bench_trace): primary rays from a camera
// framing the scene, then shadow rays (any hit, towards a fixed light) and ambient-occlusion rays
// (any hit, cosine-weighted, a tenth of the scene's size long) from the primary hits. Every peer
// traces these same rays.
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/geometric.hpp>

#include <brickvox/trace.h>

namespace bvxtool {

inline std::uint32_t benchHash(std::uint32_t x) {
    x = x * 747796405u + 2891336453u;
    x = ((x >> ((x >> 28u) + 4u)) ^ x) * 277803737u;
    return (x >> 22u) ^ x;
}
inline float benchUnit(std::uint32_t x) { return float(benchHash(x) >> 8) * (1.0f / 16777216.0f); }

inline glm::vec3 benchLight() { return glm::normalize(glm::vec3(0.35f, 0.85f, 0.4f)); }

// Shadow and AO rays from the hits of `primary`: origins `offset` off the surface on the side the
// ray came from; `ao` hemisphere rays of length `aoDistance` per hit.
inline void secondaryRays(const std::vector<bvx::Ray>& primary, const std::vector<bvx::Hit>& hits, float offset, float aoDistance,
                          unsigned ao, std::vector<bvx::Ray>& shadow, std::vector<bvx::Ray>& occlusion) {
    const glm::vec3 light = benchLight();
    for (std::size_t i = 0; i < primary.size(); ++i) {
        if (!(hits[i].flags & bvx::kHit)) continue;
        const bvx::Ray& r = primary[i];
        const glm::vec3 n = glm::dot(hits[i].normal, r.dir) > 0 ? -hits[i].normal : hits[i].normal;
        const glm::vec3 p = r.origin + hits[i].t * r.dir + offset * n;
        shadow.push_back({p, 0.0f, light, INFINITY});
        const glm::vec3 a = std::fabs(n.x) > 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
        const glm::vec3 t = glm::normalize(glm::cross(a, n)), b = glm::cross(n, t);
        for (unsigned k = 0; k < ao; ++k) {
            const float phi = 6.2831853f * benchUnit(std::uint32_t(i * 64 + 2 * k)), s2 = benchUnit(std::uint32_t(i * 64 + 2 * k + 1));
            const glm::vec3 d = std::cos(phi) * std::sqrt(s2) * t + std::sin(phi) * std::sqrt(s2) * b + std::sqrt(1.0f - s2) * n;
            occlusion.push_back({p, 0.0f, glm::normalize(d), aoDistance});
        }
    }
}

// Million rays per second.
inline double mraysPerSecond(std::size_t rays, double ms) { return ms > 0 ? double(rays) / (ms * 1e3) : 0.0; }

}  // namespace bvxtool
