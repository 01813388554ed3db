// Ray setup and the Möller–Trumbore test shared by the DDA tracer and the brute-force oracle.
// shaders/brickvox_trace.glsl repeats these formulas operation for operation (scalar, no contraction:
// this header is only included by files compiled with -ffp-contract=off), so CPU and GPU take
// the same decisions on the same inputs.
#pragma once
#include <cmath>
#include <cstdint>

#include "brickvox/layout.h"
#include "brickvox/trace.h"

namespace bvx::detail {

// Möller–Trumbore against TriRecord (v0, e1, e2). The accept/reject decision uses products and
// sums only (no division), so it is exact and identical wherever IEEE float without contraction
// runs; the single division gives t, u, v. Degenerate triangles (det == 0) are never hit, and
// neither is a triangle whose test overflows float (a huge direction or origin): an infinite det
// would make 1/det zero and accept t = 0, a NaN barycentric slips past `<` comparisons, so the
// tests are written to fail on NaN and det and t must be finite.
// Returns true on a hit of the supporting triangle (any finite t); the caller checks t's range.
inline bool intersectTriangle(const TriRecord& tr, const float o[3], const float d[3], float& t, float& u, float& v) {
    const float e1x = tr.e1.x, e1y = tr.e1.y, e1z = tr.e1.z;
    const float e2x = tr.e2.x, e2y = tr.e2.y, e2z = tr.e2.z;
    // p = d x e2
    const float px = d[1] * e2z - d[2] * e2y;
    const float py = d[2] * e2x - d[0] * e2z;
    const float pz = d[0] * e2y - d[1] * e2x;
    const float det = e1x * px + e1y * py + e1z * pz;
    if (det == 0.0f || !std::isfinite(det)) return false;
    const float sx = o[0] - tr.v0.x, sy = o[1] - tr.v0.y, sz = o[2] - tr.v0.z;
    const float uu = sx * px + sy * py + sz * pz;
    // q = s x e1
    const float qx = sy * e1z - sz * e1y;
    const float qy = sz * e1x - sx * e1z;
    const float qz = sx * e1y - sy * e1x;
    const float vv = d[0] * qx + d[1] * qy + d[2] * qz;
    if (det > 0.0f) {
        if (!(uu >= 0.0f && vv >= 0.0f && uu + vv <= det)) return false;
    } else {
        if (!(uu <= 0.0f && vv <= 0.0f && uu + vv >= det)) return false;
    }
    const float inv = 1.0f / det;
    const float tt = e2x * qx + e2y * qy + e2z * qz;
    t = tt * inv;
    u = uu * inv;
    v = vv * inv;
    return std::isfinite(t);  // also false when 1/det overflowed (u, v would be NaN or infinite)
}

inline bool finite3(const glm::vec3& a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }

// kInvalid rule shared by tracer and oracle: non-finite origin/direction, NaN tmin/tmax, or a
// direction with no axis whose reciprocal is finite.
inline bool rayInvalid(const Ray& r) {
    if (!finite3(r.origin) || !finite3(r.dir) || std::isnan(r.tmin) || std::isnan(r.tmax)) return true;
    for (int a = 0; a < 3; ++a)
        if (r.dir[a] != 0.0f && std::isfinite(1.0f / r.dir[a])) return false;
    return true;
}

// Geometric normal normalize(e1 x e2) (not flipped), in double for a stable length.
inline glm::vec3 triangleNormal(const TriRecord& tr) {
    const double x = double(tr.e1.y) * tr.e2.z - double(tr.e1.z) * tr.e2.y;
    const double y = double(tr.e1.z) * tr.e2.x - double(tr.e1.x) * tr.e2.z;
    const double z = double(tr.e1.x) * tr.e2.y - double(tr.e1.y) * tr.e2.x;
    const double l = std::sqrt(x * x + y * y + z * z);
    if (!(l > 0.0)) return glm::vec3(0.0f);
    return glm::vec3(float(x / l), float(y / l), float(z / l));
}

inline Hit missHit(std::uint32_t flags) {
    Hit h{};
    h.t = INFINITY;
    h.tri = kNoTriangle;
    h.flags = flags;
    return h;
}

}  // namespace bvx::detail
