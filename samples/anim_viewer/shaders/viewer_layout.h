// viewer_layout.h — what the viewer's C++ and its shaders share, declared once (like the library's
// brickvox_layout.h): bindings, push constants, the per-pixel ray record, and the secondary rays
// themselves. The C++ check (check.cpp) generates its rays with these same functions from the
// same G-buffer samples. Shadow rays are bit-identical on both sides; AO directions use sqrt,
// cos, sin and a division, which a GPU need not round exactly, so there a few AO rays may differ
// by an ulp (on lavapipe they are identical) — hence the check's agreement threshold.
// GLSL: after brickvox_layout.h and brickvox_frame.h.
#ifndef BVX_VIEWER_LAYOUT_H
#define BVX_VIEWER_LAYOUT_H

#ifdef __cplusplus
#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include "brickvox/layout.h"
namespace viewer {
using uint = std::uint32_t;
using glm::vec3;
using glm::vec4;
using glm::mat4;
using bvx::layout::Ray;
using glm::cross;
using glm::dot;
using glm::normalize;
using std::cos;
using std::sin;
using std::sqrt;
#define VCONST inline constexpr
#define VINL inline
#define precise
#else
#define VCONST const
#define VINL
#endif

// Compute set: bindings 0..9 are the brickmap's ten result buffers in VulkanBrickmapBuffers order
// (brickvox_trace.glsl reads them at BVX_TRACE_BINDING 0), then these.
VCONST uint VB_MAP_BINDINGS = 10u;
VCONST uint VB_FRAME_INFO = 10u;  // layout::FrameInfo of the frame
VCONST uint VB_GPOS = 11u;        // G-buffer: world position (rgba32f, w = 1 on geometry)
VCONST uint VB_GNORMAL = 12u;     // G-buffer: geometric normal (rgba32f)
VCONST uint VB_GALBEDO = 13u;     // G-buffer: albedo (rgba8)
VCONST uint VB_GTRI = 14u;        // G-buffer: triangle id + 1 (r32ui, 0 = background)
VCONST uint VB_PIXELS = 15u;      // PixelRays per pixel
VCONST uint VB_OUTPUT = 16u;      // the final image (rgba8, sRGB-encoded by the shader)
VCONST uint VB_OVERLAY = 17u;     // overlay text coverage, one byte per pixel (4 per uint)
VCONST uint VB_COUNTERS = 18u;    // RayCounters of the frame
VCONST uint VB_BINDINGS = 19u;

// View modes (key V / 1..8).
VCONST uint VIEW_LIT = 0u, VIEW_NORMALS = 1u, VIEW_AO = 2u, VIEW_SHADOW = 3u, VIEW_REFLECT = 4u, VIEW_HEAT = 5u,
            VIEW_CELLS = 6u, VIEW_BRICKS = 7u, VIEW_COUNT = 8u;
VCONST uint MAX_AO_SAMPLES = 8u;

// Push constants of the ray passes and the composite (rays.comp).
struct ViewPush {
    vec3 eye;
    uint width;
    vec3 lightDir;  // towards the sun, normalized
    uint height;
    uint frame;      // seeds the AO directions
    uint maxSteps;   // traversal step cap per ray (0 = none)
    uint aoSamples;  // 0..MAX_AO_SAMPLES
    uint viewMode;
    float aoRadius;  // world units
    float reflectivity;
    uint overlayWidth;  // overlay rectangle at the top-left, in pixels
    uint overlayHeight;
};

// Push constants of the G-buffer raster (gbuffer.vert).
struct RasterPush {
    mat4 viewProj;
};

// What the ray passes found for one pixel.
struct PixelRays {
    uint shadow;   // bit 0 occluded, bit 1 capped, bit 2 traced
    uint ao;       // bits 0..7: AO sample i occluded; bits 8..15: sample i capped
    uint reflect;  // rgba8 of the reflected hit's colour; alpha 0 = not traced
    uint cost;     // coarse cells + sub-cells visited by the shadow ray (heat map)
};
VCONST uint SHADOW_OCCLUDED = 1u, SHADOW_CAPPED = 2u, SHADOW_TRACED = 4u;

// Totals of the frame's rays (atomics).
struct RayCounters {
    uint shadowRays, shadowCapped, aoRays, aoCapped, reflectRays, reflectCapped, pad0, pad1;
};

// ---- The secondary rays, the same on both sides.

VINL uint viewerHash(uint x) {  // PCG output permutation
    uint state = x * 747796405u + 2891336453u;
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}
// A uniform float in [0, 1) from 24 bits: exact on both sides.
VINL float viewerUnit(uint h) { return float(h >> 8u) * (1.0f / 16777216.0f); }

// The G-buffer normal turned to face the viewer.
VINL vec3 viewerFacing(vec3 n, vec3 p, vec3 eye) {
    precise float d = dot(n, eye - p);
    return d < 0.0f ? -n : n;
}

// Offset of secondary-ray origins along the normal: 1/16 of a sub-cell, against self-hits.
VINL float viewerOffset(float cellSize) {
    precise float o = cellSize * (0.25f / 16.0f);
    return o;
}

// A shadow ray is traced only where the surface faces the sun (else it is in its own shadow).
VINL bool viewerFacesLight(vec3 n, vec3 lightDir) {
    precise float d = dot(n, lightDir);
    return d > 0.0f;
}

// A palette colour per mesh and instance (the G-buffer albedo and reflected hits).
VINL vec3 viewerAlbedo(uint meshId, uint instanceId) {
    uint h = viewerHash(meshId * 131u + instanceId * 7u + 17u);
    float hue = viewerUnit(h) * 6.2831853f;
    return vec3(0.55f, 0.55f, 0.55f) + vec3(cos(hue), cos(hue + 2.0943951f), cos(hue + 4.1887902f)) * 0.3f;
}

VINL Ray viewerShadowRay(vec3 p, vec3 n, vec3 lightDir, float offset) {
    Ray r;
    precise vec3 o = p + n * offset;
    r.origin = o;
    r.tmin = 0.0f;
    r.dir = lightDir;
    r.tmax = 1e30f;
    return r;
}

// AO sample `s` of pixel `pixel` in frame `frame`: cosine-weighted about n, up to `radius`.
VINL Ray viewerAoRay(vec3 p, vec3 n, float offset, float radius, uint pixel, uint frame, uint s) {
    uint h1 = viewerHash(pixel * 9781u + frame * 6271u + s * 26699u + 1u);
    uint h2 = viewerHash(h1 ^ 0x68bc21ebu);
    float u1 = viewerUnit(h1), u2 = viewerUnit(h2);
    // Orthonormal basis (Duff et al. 2017).
    float sgn = n.z >= 0.0f ? 1.0f : -1.0f;
    precise float a = -1.0f / (sgn + n.z);
    precise float b = n.x * n.y * a;
    precise vec3 t = vec3(1.0f + sgn * n.x * n.x * a, sgn * b, -sgn * n.x);
    precise vec3 bt = vec3(b, sgn + n.y * n.y * a, -n.y);
    precise float rr = sqrt(u1);
    precise float phi = 6.2831853f * u2;
    precise vec3 d = t * (rr * cos(phi)) + bt * (rr * sin(phi)) + n * sqrt(1.0f - u1);
    Ray r;
    precise vec3 o = p + n * offset;
    r.origin = o;
    r.tmin = 0.0f;
    r.dir = d;
    r.tmax = radius;
    return r;
}

#ifdef __cplusplus
static_assert(sizeof(ViewPush) == 64 && sizeof(RasterPush) == 64 && sizeof(PixelRays) == 16 && sizeof(RayCounters) == 32);
#undef precise
}  // namespace viewer
#endif
#undef VCONST
#undef VINL
#endif
