// Test rays for the tracer suites and the comparison with the brute-force oracle.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "brickvox/grid.h"
#include "brickvox/trace.h"

namespace bvxtest {

// An explicit, non-cubic grid around `b` whose lattice is exact in binary: power-of-two cell size,
// origin on a multiple of it, so sub-cell corners, edges and faces are representable floats.
inline bvx::GridDesc binaryGrid(const bvx::Bounds& b) {
    const glm::vec3 ext = b.hi - b.lo;
    const float longest = std::max({ext.x, ext.y, ext.z, 1e-3f});
    const float cell = std::exp2(std::round(std::log2(longest / 12.0f)));
    const glm::vec3 origin = (glm::floor(b.lo / cell) - glm::vec3(1, 2, 1)) * cell;
    const glm::uvec3 dims = glm::uvec3(glm::ceil((b.hi - origin) / cell)) + glm::uvec3(1, 0, 2);
    return bvx::GridDesc{origin, cell, dims, 0};
}

// n rays in eight kinds (i % 8): from outside at the scene, from inside in random directions,
// axis-parallel, parallel to a coordinate plane, along sub-cell lattice lines from lattice points
// (through edges and corners), starting exactly on a sub-cell face, with tmin/tmax windows, and
// from outside through a coarse-cell corner. Directions are not normalized (lengths 0.01..100).
inline std::vector<bvx::Ray> testRays(const bvx::GridDesc& g, const bvx::Bounds& b, std::size_t n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f), u11(-1.0f, 1.0f);
    const glm::vec3 glo = g.origin, ghi = g.origin + g.cellSize * glm::vec3(g.dims);
    const glm::vec3 centre = 0.5f * (b.lo + b.hi);
    const float diag = std::max(glm::length(b.hi - b.lo), 1e-3f);
    const float h = g.cellSize / 4.0f;
    auto inBox = [&](glm::vec3 lo, glm::vec3 hi) { return lo + glm::vec3(u01(rng), u01(rng), u01(rng)) * (hi - lo); };
    auto sphere = [&] {
        for (;;) {
            glm::vec3 v(u11(rng), u11(rng), u11(rng));
            const float l = glm::length(v);
            if (l > 0.05f && l <= 1.0f) return v / l;
        }
    };
    auto scaleDir = [&](glm::vec3 d) { return d * std::pow(10.0f, 4.0f * u01(rng) - 2.0f); };
    auto outside = [&] { return centre + sphere() * diag * (0.8f + 1.5f * u01(rng)); };
    const glm::vec3 pad = 0.2f * (ghi - glo);
    std::vector<bvx::Ray> rays(n);
    for (std::size_t i = 0; i < n; ++i) {
        bvx::Ray& r = rays[i];
        r.tmin = 0.0f;
        r.tmax = INFINITY;
        switch (i % 8) {
            case 0:
                r.origin = outside();
                r.dir = scaleDir(inBox(b.lo, b.hi) - r.origin);
                break;
            case 1:
                r.origin = inBox(glo, ghi);
                r.dir = scaleDir(sphere());
                if (i % 16 == 1) r.tmin = -0.3f * diag / glm::length(r.dir);  // extends backwards
                break;
            case 2: {
                r.origin = inBox(glo - pad, ghi + pad);
                glm::vec3 d(0.0f);
                d[i / 8 % 3] = (i / 24 % 2 ? 1.0f : -1.0f);
                r.dir = scaleDir(d);
                break;
            }
            case 3: {
                r.origin = inBox(glo - pad, ghi + pad);
                glm::vec3 d = sphere();
                d[i / 8 % 3] = 0.0f;
                if (d == glm::vec3(0.0f)) d[(i / 8 + 1) % 3] = 1.0f;
                r.dir = scaleDir(d);
                break;
            }
            case 4: {
                std::uniform_int_distribution<int> dx(-3, int(4 * g.dims.x) + 3), dy(-3, int(4 * g.dims.y) + 3),
                    dz(-3, int(4 * g.dims.z) + 3), step(-2, 2);
                r.origin = g.origin + h * glm::vec3(dx(rng), dy(rng), dz(rng));
                glm::vec3 d(step(rng), step(rng), step(rng));
                if (d == glm::vec3(0.0f)) d.x = 1.0f;
                r.dir = h * d;
                break;
            }
            case 5: {
                r.origin = inBox(glo, ghi);
                const int a = int(i / 8 % 3);
                r.origin[a] = g.origin[a] + h * std::round((r.origin[a] - g.origin[a]) / h);
                r.dir = scaleDir(inBox(b.lo, b.hi) - r.origin);
                break;
            }
            case 6: {
                r.origin = outside();
                r.dir = inBox(b.lo, b.hi) - r.origin;
                const float dist = glm::length(centre - r.origin) / glm::length(r.dir);
                r.tmin = (0.4f + 0.8f * u01(rng)) * dist;
                r.tmax = r.tmin + 0.6f * u01(rng) * dist;
                break;
            }
            default: {
                std::uniform_int_distribution<int> cx(0, int(g.dims.x)), cy(0, int(g.dims.y)), cz(0, int(g.dims.z));
                const glm::vec3 corner = g.origin + g.cellSize * glm::vec3(cx(rng), cy(rng), cz(rng));
                r.origin = outside();
                r.dir = corner - r.origin;
                break;
            }
        }
    }
    return rays;
}

struct Comparison {
    std::size_t mismatches = 0, hits = 0;
    std::string first;  // description of the first mismatches
};

// Compares tracer hits with oracle hits: same flags; for closest hits the same triangle, or a t
// within 2 * traceEpsilon (two triangles tie); for any-hit only hit / no hit.
inline Comparison compareHits(const bvx::GridDesc& g, const std::vector<bvx::Ray>& rays, const std::vector<bvx::Hit>& got,
                              const std::vector<bvx::Hit>& want, bool anyHit) {
    Comparison c;
    std::ostringstream os;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const bvx::Hit &a = got[i], &b = want[i];
        c.hits += (b.flags & bvx::kHit) ? 1 : 0;
        bool bad = a.flags != b.flags;
        if (!bad && (a.flags & bvx::kHit) && !anyHit && a.tri != b.tri)
            bad = !(std::fabs(a.t - b.t) <= 2.0f * bvx::traceEpsilon(g, rays[i]));
        if (!bad && (a.flags & bvx::kHit) && !anyHit && a.tri == b.tri) bad = a.t != b.t;
        if (!bad) continue;
        if (++c.mismatches <= 5) {
            const bvx::Ray& r = rays[i];
            os.precision(9);
            os << "\n  ray " << i << " (kind " << i % 8 << ") o=(" << r.origin.x << "," << r.origin.y << "," << r.origin.z
               << ") d=(" << r.dir.x << "," << r.dir.y << "," << r.dir.z << ") [" << r.tmin << "," << r.tmax
               << "]: got flags " << a.flags << " tri " << a.tri << " t " << a.t << ", want flags " << b.flags << " tri "
               << b.tri << " t " << b.t << " (eps " << bvx::traceEpsilon(g, r) << ")";
        }
    }
    c.first = os.str();
    return c;
}

}  // namespace bvxtest
