// Ray setup and the watertight ray/triangle test shared by the DDA tracer and the brute-force
// oracle. shaders/brickvox_trace.glsl repeats these formulas operation for operation (scalar, no
// contraction: this header is only included by files compiled with -ffp-contract=off), so CPU and
// GPU take the same decisions on the same inputs.
#pragma once
#include <cmath>
#include <cstdint>

#include "brickvox/layout.h"
#include "brickvox/trace.h"

namespace bvx::detail {

// Per-ray constants of the watertight test (Woop, Benthin and Wald, JCGT 2013): kz is the axis
// of the largest |dir| (ties to the lower axis), kx and ky follow it cyclically (swapped when
// dir[kz] < 0, which keeps the winding), and the shear (sx, sy) = (d[kx], d[ky]) / d[kz] maps dir
// onto the kz axis.
// o is the origin permuted (o[0] = origin[kx], ...). Precondition: !rayInvalid(ray).
struct RayShear {
    int kx, ky, kz;
    float o[3];
    float sx, sy, sz;
};

// `inv`, when given, holds 1 / d[a] on the axis of the largest |d| (the tracer's walk has it).
inline RayShear shearRay(const float o[3], const float d[3], const float* inv = nullptr) {
    RayShear r;
    const float ax = std::fabs(d[0]), ay = std::fabs(d[1]), az = std::fabs(d[2]);
    r.kz = ax >= ay && ax >= az ? 0 : ay >= az ? 1 : 2;
    r.kx = r.kz == 2 ? 0 : r.kz + 1;
    r.ky = r.kx == 2 ? 0 : r.kx + 1;
    if (d[r.kz] < 0.0f) {
        const int k = r.kx;
        r.kx = r.ky;
        r.ky = k;
    }
    r.o[0] = o[r.kx];
    r.o[1] = o[r.ky];
    r.o[2] = o[r.kz];
    // One division: |d[kx]|, |d[ky]| <= |d[kz]| and 1 / d[kz] is finite for a valid ray, so the
    // products are finite. (Any per-ray shear keeps the test watertight: all of a ray's triangles
    // see the same one.)
    r.sz = inv ? inv[r.kz] : 1.0f / d[r.kz];
    r.sx = d[r.kx] * r.sz;
    r.sy = d[r.ky] * r.sz;
    return r;
}

// The rounding error a*b - p of the float product p = a*b, exact (Dekker's product, Veltkamp's
// split by 2^12 + 1) while nothing overflows or goes subnormal.
inline float productError(float a, float b, float p) {
    constexpr float kSplit = 4097.0f;
    const float ta = kSplit * a, ah = ta - (ta - a), al = a - ah;
    const float tb = kSplit * b, bh = tb - (tb - b), bl = b - bh;
    return ((ah * bh - p) + ah * bl + al * bh) + al * bl;
}

// The edge function a*b - c*d, with its exact sign. Rounding is monotone, so the float difference
// of the rounded products has the exact sign or is zero; it is zero also when the products are far
// larger than their difference (a small triangle far from the ray, its edges nearly pointing at it),
// and a zero counts as inside: three such zeros accepted triangles metres away from the ray. When
// the products round equal, the difference of their exact rounding errors is the exact value's sign.
inline float edgeFunction(float a, float b, float c, float d) {
    const float p = a * b, q = c * d;
    const float e = p - q;
    return e != 0.0f ? e : productError(a, b, p) - productError(c, d, q);
}

// The watertight test against TriRecord (v0, v1, v2). Each vertex is moved to the ray's frame on
// its own (a vertex shared by two triangles lands on the same bits in both), and each edge's
// function has the exact sign of the transformed vertices' cross product (edgeFunction): the
// neighbour across the edge computes exactly its negation. Zero counts as inside, so a ray through
// an edge or vertex hits at least one of the triangles there: no leaks on a closed mesh. The
// decision uses no division; one division gives t and the barycentrics (u, v) of v1 and v2.
// Degenerate or NaN triangles (det == 0 or NaN) are never hit, and neither is a triangle whose test
// overflows float (a huge direction or origin): an infinite det would make 1/det zero and accept
// t = 0, so det and t must be finite. Returns true on a hit of the supporting triangle (any finite
// t); the caller checks t's range.
inline bool intersectTriangle(const TriRecord& tr, const RayShear& r, float& t, float& u, float& v) {
    // The coordinates by pointer: glm's vec3::operator[] is a switch (callgrind: 39% of this test's
    // instructions). The members are three contiguous floats (what glm::value_ptr relies on).
    static_assert(sizeof(glm::vec3) == 3 * sizeof(float));
    const float *p0 = &tr.v0.x, *p1 = &tr.v1.x, *p2 = &tr.v2.x;
    const float az = p0[r.kz] - r.o[2], bz = p1[r.kz] - r.o[2], cz = p2[r.kz] - r.o[2];
    const float ax = (p0[r.kx] - r.o[0]) - r.sx * az, ay = (p0[r.ky] - r.o[1]) - r.sy * az;
    const float bx = (p1[r.kx] - r.o[0]) - r.sx * bz, by = (p1[r.ky] - r.o[1]) - r.sy * bz;
    const float cx = (p2[r.kx] - r.o[0]) - r.sx * cz, cy = (p2[r.ky] - r.o[1]) - r.sy * cz;
    const float eu = edgeFunction(cx, by, cy, bx);  // edge v1 v2: the weight of v0
    const float ev = edgeFunction(ax, cy, ay, cx);  // edge v2 v0: the weight of v1
    const float ew = edgeFunction(bx, ay, by, ax);  // edge v0 v1: the weight of v2
    // Signs mixed: a miss (bitwise: one unpredictable branch, not six).
    if (((eu < 0.0f) | (ev < 0.0f) | (ew < 0.0f)) & ((eu > 0.0f) | (ev > 0.0f) | (ew > 0.0f))) return false;
    const float det = eu + ev + ew;
    if (det == 0.0f || !std::isfinite(det)) return false;
    const float tt = eu * (r.sz * az) + ev * (r.sz * bz) + ew * (r.sz * cz);
    const float inv = 1.0f / det;
    t = tt * inv;
    u = ev * inv;
    v = ew * inv;
    return std::isfinite(t);  // also false when 1/det overflowed (u, v would be NaN or infinite)
}

inline bool finite3(const glm::vec3& a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }

// kInvalid rule shared by tracer and oracle: non-finite origin/direction, NaN tmin/tmax, or a
// direction with no axis whose reciprocal is finite.
// `inv` = (1 / dir.x, 1 / dir.y, 1 / dir.z), computed by the caller that needs them anyway.
inline bool rayInvalid(const Ray& r, const float inv[3]) {
    if (!finite3(r.origin) || !finite3(r.dir) || std::isnan(r.tmin) || std::isnan(r.tmax)) return true;
    for (int a = 0; a < 3; ++a)
        if (r.dir[a] != 0.0f && std::isfinite(inv[a])) return false;
    return true;
}
inline bool rayInvalid(const Ray& r) {
    const float inv[3] = {1.0f / r.dir.x, 1.0f / r.dir.y, 1.0f / r.dir.z};
    return rayInvalid(r, inv);
}

// Geometric normal normalize((v1 - v0) x (v2 - v0)) (not flipped), in double: exact edges and a
// stable length.
inline glm::vec3 triangleNormal(const TriRecord& tr) {
    const double e1x = double(tr.v1.x) - tr.v0.x, e1y = double(tr.v1.y) - tr.v0.y, e1z = double(tr.v1.z) - tr.v0.z;
    const double e2x = double(tr.v2.x) - tr.v0.x, e2y = double(tr.v2.y) - tr.v0.y, e2z = double(tr.v2.z) - tr.v0.z;
    const double x = e1y * e2z - e1z * e2y;
    const double y = e1z * e2x - e1x * e2z;
    const double z = e1x * e2y - e1y * e2x;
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
