// Random triangles + snap parameters that exercise every path of the lattice snap: inside the
// clip box, clipped with far vertices (up to the float range), straddling the box, vertices and
// edges exactly on the clip planes, tiny and subnormal coordinates, huge triangles whose interior
// crosses the grid, degenerate ones; grid-relative and world-anchored parameters, extreme scales.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <glm/vec3.hpp>

#include "brickvox/layout.h"
#include "core/snap.h"

namespace bvxtest {

struct SnapCase {
    glm::vec3 p[3];
    bvx::GridDesc grid;
    glm::vec3 anchor;
    glm::ivec3 cells;  // whole cells from the anchor to the grid origin (0: grid-relative)
    bvx::detail::SnapParams params() const { return bvx::detail::snapParamsAnchored(grid, anchor, cells); }
};

class SnapCaseGen {
public:
    explicit SnapCaseGen(unsigned seed) : mRng(seed) {}

    // wellConditioned: leave out what lies outside the error bound of snap.h: huge tilted triangles
    // with all three vertices beyond 2^30 lattice units (their clip chords through the grid have
    // both ends far away), and vertices clamped to the float range (that may bend an edge into one
    // that passes through the grid with both ends far away).
    SnapCase next(bool wellConditioned = false) {
        SnapCase c;
        for (;;) {
            mWell = wellConditioned;
            c = make(wellConditioned);
            bool finite = true;
            for (const auto& v : c.p) finite = finite && std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
            if (finite) return c;
        }
    }

private:
    float uni(float a, float b) { return std::uniform_real_distribution<float>(a, b)(mRng); }
    int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(mRng); }
    glm::vec3 dir() {
        glm::vec3 d;
        do d = {uni(-1, 1), uni(-1, 1), uni(-1, 1)};
        while (!(d.x * d.x + d.y * d.y + d.z * d.z > 1e-4f));
        return d;
    }
    // A world point at about `mag` world units from q in a random direction (double, then float).
    glm::vec3 away(const glm::vec3& q, double mag) {
        if (mWell) mag = std::min(mag, 1e38);  // no clamping below (it would bend edges through the grid)
        const glm::vec3 d = dir();
        glm::vec3 r;
        for (int i = 0; i < 3; ++i) {
            const double v = double(q[i]) + double(d[i]) * mag;
            r[i] = float(std::clamp(v, -3.0e38, 3.0e38));
        }
        return r;
    }
    double farMagnitude() { return std::pow(10.0, uni(0.0f, 38.5f)); }

    SnapCase make(bool wellConditioned) {
        SnapCase c{};
        bvx::GridDesc& g = c.grid;
        const int gk = pick(5);
        if (gk == 0) {
            g.origin = {-1.3f, 0.2f, 5.0f};
            g.cellSize = 0.37f;
            g.dims = {8, 8, 8};
        } else if (gk == 1) {  // planes at exact world coordinates: -0.25, 0, 1, ..., dims + 0.25
            g.origin = {0, 0, 0};
            g.cellSize = 1.0f;
            g.dims = {4, 4, 4};
        } else if (gk == 2) {
            g.origin = {uni(-1e3f, 1e3f), uni(-1e3f, 1e3f), uni(-1e3f, 1e3f)};
            g.cellSize = std::pow(10.0f, uni(-3, 2));
            g.dims = {1u + pick(64), 1u + pick(64), 1u + pick(64)};
        } else if (gk == 3) {  // the ends of the supported scale range
            g.origin = {uni(-1, 1), uni(-1, 1), uni(-1, 1)};
            g.cellSize = pick(2) ? 0x1p-37f : 0x1p60f;
            g.origin *= g.cellSize;
            g.dims = {1u + pick(8), 1u + pick(8), 1u + pick(8)};
        } else {
            g.origin = {uni(-10, 10), uni(-10, 10), uni(-10, 10)};
            g.cellSize = uni(0.01f, 2.0f);
            g.dims = {1u + pick(512), 1u + pick(16), 1u + pick(512)};
        }
        c.anchor = g.origin;
        c.cells = {0, 0, 0};
        if (pick(2)) {  // anchored: the grid origin lies whole cells from a fixed anchor
            c.cells = {pick(601) - 300, pick(601) - 300, pick(601) - 300};
            for (int i = 0; i < 3; ++i) c.anchor[i] = g.origin[i] - float(c.cells[i]) * g.cellSize;
        }
        const glm::vec3 ext = glm::vec3(g.dims) * g.cellSize;
        auto inGrid = [&](float slack) {  // a point in the grid grown by `slack` cells
            glm::vec3 q;
            for (int i = 0; i < 3; ++i) q[i] = g.origin[i] + uni(-slack, 1.0f + slack) * ext[i] + uni(-slack, slack) * g.cellSize;
            return q;
        };
        const float sub = g.cellSize / 4;
        switch (pick(9)) {
            case 0:  // inside the grid, small
                c.p[0] = inGrid(0);
                for (int k = 1; k < 3; ++k) c.p[k] = c.p[0] + dir() * (sub * uni(0, 4));
                break;
            case 1:  // one vertex near the grid, two far away
                c.p[0] = inGrid(0.2f);
                c.p[1] = away(c.p[0], farMagnitude() * g.cellSize);
                c.p[2] = away(c.p[0], farMagnitude() * g.cellSize);
                break;
            case 2:  // two near, one far
                c.p[0] = inGrid(0.2f);
                c.p[1] = inGrid(0.2f);
                c.p[2] = away(c.p[0], farMagnitude() * g.cellSize);
                break;
            case 3:  // straddling the clip box, a few cells across
                for (auto& v : c.p) v = inGrid(0.1f);
                for (auto& v : c.p) v += dir() * (g.cellSize * uni(0, 3));
                break;
            case 4: {  // vertices (and so edges) on the clip planes and the grid faces, exactly
                for (auto& v : c.p)
                    for (int i = 0; i < 3; ++i) {
                        const float choices[] = {-0.25f, 0.0f, 0.5f, float(g.dims[i]), float(g.dims[i]) + 0.25f,
                                                 uni(-1.0f, float(g.dims[i]) + 1.0f)};
                        v[i] = g.origin[i] + choices[pick(6)] * g.cellSize;
                    }
                break;
            }
            case 5: {  // tiny and subnormal coordinates around a grid at the world origin
                g.origin = {-2 * sub, -2 * sub, -2 * sub};
                for (int i = 0; i < 3; ++i) c.anchor[i] = g.origin[i] - float(c.cells[i]) * g.cellSize;
                const float tiny[] = {0.0f, 1e-30f, -1e-30f, 1e-38f, 1e-40f, -1e-41f, 1e-45f, std::numeric_limits<float>::min()};
                for (auto& v : c.p)
                    for (int i = 0; i < 3; ++i) v[i] = pick(3) ? tiny[pick(8)] : uni(-1, 1) * sub * 8;
                if (pick(2)) c.p[pick(3)] = away(c.p[0], farMagnitude() * g.cellSize);
                break;
            }
            case 6: {  // huge triangle whose interior crosses the grid (a ground plane, or tilted)
                const glm::vec3 q = inGrid(0);
                const float tilt = pick(2) ? 0.0f : uni(-1, 1);
                double m = farMagnitude() * g.cellSize;
                if (wellConditioned) m = std::min(m, tilt != 0.0f ? 0x1p20 * g.cellSize : 1e37);  // no clamping below
                const int up = pick(3), a = (up + 1) % 3, b = (up + 2) % 3;
                const double xs[3][2] = {{-1, -1}, {2.5, -0.3}, {-0.4, 2.2}};
                for (int k = 0; k < 3; ++k) {
                    double v[3];
                    v[a] = q[a] + xs[k][0] * m;
                    v[b] = q[b] + xs[k][1] * m;
                    v[up] = q[up] + tilt * (v[a] - q[a]) * 1e-3;
                    for (int i = 0; i < 3; ++i) c.p[k][i] = float(std::clamp(v[i], -3.0e38, 3.0e38));
                }
                break;
            }
            case 7:  // degenerate: a repeated vertex, or collinear
                c.p[0] = inGrid(0.3f);
                c.p[1] = away(c.p[0], pick(2) ? farMagnitude() * g.cellSize : g.cellSize);
                c.p[2] = pick(2) ? c.p[1] : c.p[0] + (c.p[1] - c.p[0]) * 0.5f;
                break;
            default:  // anything near the grid
                for (auto& v : c.p) v = inGrid(1.0f);
                break;
        }
        return c;
    }

    std::mt19937 mRng;
    bool mWell = false;
};

}  // namespace bvxtest
