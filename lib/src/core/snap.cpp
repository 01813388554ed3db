#include "core/snap.h"

#include <algorithm>
#include <cmath>

namespace bvx::detail {

SnapParams snapParams(const GridDesc& g) {
    SnapParams sp;
    sp.origin = g.origin;
    sp.scale = float(double(4 * layout::BVX_LATTICE) / double(g.cellSize));
    sp.clipLo = -layout::BVX_LATTICE;
    for (int i = 0; i < 3; ++i) sp.clipHi[i] = i64(4) * g.dims[i] * layout::BVX_LATTICE + layout::BVX_LATTICE;
    return sp;
}

namespace {
using D3 = std::array<double, 3>;

// Keeps the part of polygon `in` with sign*(x[axis] - plane) <= 0. Intersections are
// interpolated from the kept vertex, so a far-away vertex costs no precision near the grid.
void clipPlane(const std::vector<D3>& in, std::vector<D3>& out, int axis, double plane, double sign) {
    out.clear();
    const size_t n = in.size();
    for (size_t i = 0; i < n; ++i) {
        const D3& a = in[i];
        const D3& b = in[(i + 1) % n];
        double da = sign * (a[axis] - plane), db = sign * (b[axis] - plane);
        bool ina = da <= 0, inb = db <= 0;
        if (ina) out.push_back(a);
        if (ina != inb) {
            const D3& k = ina ? a : b;  // kept end
            const D3& f = ina ? b : a;  // far end
            double dk = ina ? da : db, df = ina ? db : da;
            double t = dk / (dk - df);
            D3 x;
            for (int j = 0; j < 3; ++j) x[j] = k[j] + t * (f[j] - k[j]);
            x[axis] = plane;
            out.push_back(x);
        }
    }
}
}  // namespace

SnapOutcome snapTriangle(const SnapParams& sp, const glm::vec3 p[3], std::vector<SnappedTri>& pieces) {
    float f[3][3];
    bool inside = true;
    float fmin[3], fmax[3];
    for (int i = 0; i < 3; ++i) {
        fmin[i] = 1e38f;
        fmax[i] = -1e38f;
    }
    for (int k = 0; k < 3; ++k) {
        for (int i = 0; i < 3; ++i) {
            float d = p[k][i] - sp.origin[i];
            f[k][i] = d * sp.scale;
            inside = inside && f[k][i] >= float(sp.clipLo) && f[k][i] <= float(sp.clipHi[i]);
            fmin[i] = std::min(fmin[i], f[k][i]);
            fmax[i] = std::max(fmax[i], f[k][i]);
        }
    }
    if (inside) {
        SnappedTri t;
        for (int k = 0; k < 3; ++k)
            for (int i = 0; i < 3; ++i) t.v[k][i] = i64(std::nearbyint(f[k][i]));
        pieces.push_back(t);
        return SnapOutcome::Inside;
    }
    // Far outside the grid on some axis (the bound has half a sub-cell of slack for float error).
    const float half = 0.5f * layout::BVX_LATTICE;
    for (int i = 0; i < 3; ++i)
        if (fmax[i] < -half || fmin[i] > float(sp.clipHi[i] - layout::BVX_LATTICE) + half)
            return SnapOutcome::Outside;

    std::vector<D3> poly(3), tmp;
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i)
            poly[k][i] = (double(p[k][i]) - double(sp.origin[i])) * double(sp.scale);
    for (int i = 0; i < 3 && !poly.empty(); ++i) {
        clipPlane(poly, tmp, i, double(sp.clipLo), -1.0);
        clipPlane(tmp, poly, i, double(sp.clipHi[i]), 1.0);
    }
    if (poly.size() < 3) return SnapOutcome::Outside;
    auto snap = [&](const D3& x) {
        IVec3 r;
        for (int i = 0; i < 3; ++i)
            r[i] = std::clamp(i64(std::nearbyint(x[i])), sp.clipLo, sp.clipHi[i]);
        return r;
    };
    const IVec3 a = snap(poly[0]);
    for (size_t k = 1; k + 1 < poly.size(); ++k) pieces.push_back({{a, snap(poly[k]), snap(poly[k + 1])}});
    return SnapOutcome::Clipped;
}

}  // namespace bvx::detail
