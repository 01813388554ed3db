#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require
// The viewer's secondary rays, written the way an engine writes its own: it binds the brickmap's
// result buffers and includes the library's public traversal (brickvox_trace.glsl). One pixel per
// invocation; MODE selects the pass: 0 shadow (any hit towards the sun), 1 ambient occlusion (any
// hit, short cosine-weighted rays), 2 reflection (closest hit, one bounce), 3 composite.
layout(local_size_x = 8, local_size_y = 8) in;
#include "brickvox_layout.h"
#include "brickvox_frame.h"
#define BVX_TRACE_SET 0
#define BVX_TRACE_BINDING 0
#include "brickvox_trace.glsl"
#include "viewer_layout.h"

layout(scalar, binding = VB_FRAME_INFO) readonly buffer Info { FrameInfo info; };
layout(binding = VB_GPOS, rgba32f) readonly uniform image2D gPos;
layout(binding = VB_GNORMAL, rgba32f) readonly uniform image2D gNormal;
layout(binding = VB_GALBEDO, rgba8) readonly uniform image2D gAlbedo;
layout(binding = VB_GTRI, r32ui) readonly uniform uimage2D gTri;
layout(scalar, binding = VB_PIXELS) buffer Pixels { PixelRays pixels[]; };
layout(binding = VB_OUTPUT, rgba8) writeonly uniform image2D outImage;
layout(scalar, binding = VB_OVERLAY) readonly buffer Overlay { uint overlay[]; };
layout(scalar, binding = VB_COUNTERS) buffer Counters { RayCounters counters; };
layout(push_constant, scalar) uniform Push { ViewPush pc; };

vec3 sky(float up) { return mix(vec3(0.62, 0.70, 0.80), vec3(0.25, 0.42, 0.70), clamp(up, 0.0, 1.0)); }

uint packColor(vec3 c) { return packUnorm4x8(vec4(clamp(c, 0.0, 1.0), 1.0)); }

void main() {
    uvec2 px = gl_GlobalInvocationID.xy;
    if (px.x >= pc.width || px.y >= pc.height) return;
    uint pi = px.y * pc.width + px.x;
    ivec2 ip = ivec2(px);
    bool geo = imageLoad(gTri, ip).x != 0u;
    vec3 p = imageLoad(gPos, ip).xyz;
    vec3 n = viewerFacing(imageLoad(gNormal, ip).xyz, p, pc.eye);
    float offset = viewerOffset(info.grid.cellSize);
#if MODE == 0
    uint s = 0u, cost = 0u;
    if (geo && viewerFacesLight(n, pc.lightDir)) {
        Hit h = bvxTraceAny(bvxTraceGridFromFrame(info), viewerShadowRay(p, n, pc.lightDir, offset), pc.maxSteps);
        s = SHADOW_TRACED | ((h.flags & BVX_HIT) != 0u ? SHADOW_OCCLUDED : 0u) | ((h.flags & BVX_CAPPED) != 0u ? SHADOW_CAPPED : 0u);
        cost = bvxTraceCost.x + bvxTraceCost.y;
        atomicAdd(counters.shadowRays, 1u);
        if ((h.flags & BVX_CAPPED) != 0u) atomicAdd(counters.shadowCapped, 1u);
    }
    pixels[pi].shadow = s;
    pixels[pi].cost = cost;
#elif MODE == 1
    uint bits = 0u, capped = 0u;
    if (geo) {
        BvxTraceGrid g = bvxTraceGridFromFrame(info);
        for (uint k = 0u; k < pc.aoSamples; ++k) {
            Hit h = bvxTraceAny(g, viewerAoRay(p, n, offset, pc.aoRadius, pi, pc.frame, k), pc.maxSteps);
            if ((h.flags & BVX_HIT) != 0u) bits |= 1u << k;
            if ((h.flags & BVX_CAPPED) != 0u) capped |= 1u << k;
        }
        atomicAdd(counters.aoRays, pc.aoSamples);
        if (capped != 0u) atomicAdd(counters.aoCapped, bitCount(capped));
    }
    pixels[pi].ao = bits | (capped << 8u);
#elif MODE == 2
    uint refl = 0u;
    if (geo && pc.reflectivity > 0.0) {
        vec3 v = normalize(p - pc.eye);
        Ray r;
        r.origin = p + n * offset;
        r.tmin = 0.0;
        r.dir = reflect(v, n);
        r.tmax = 1e30;
        Hit h = bvxTraceClosest(bvxTraceGridFromFrame(info), r, pc.maxSteps);
        vec3 c = sky(r.dir.y);
        if ((h.flags & BVX_HIT) != 0u) {
            TriRecord t = bvxTriangles[h.tri];
            vec3 hn = dot(h.normal, r.dir) > 0.0 ? -h.normal : h.normal;
            c = viewerAlbedo(t.meshId, t.instanceId) * (0.3 + 0.7 * max(dot(hn, pc.lightDir), 0.0));
        }
        refl = packColor(c) & 0x00FFFFFFu | ((h.flags & BVX_CAPPED) != 0u ? 0x80000000u : 0xFF000000u);
        atomicAdd(counters.reflectRays, 1u);
        if ((h.flags & BVX_CAPPED) != 0u) atomicAdd(counters.reflectCapped, 1u);
    }
    pixels[pi].reflect = refl;
#else
    PixelRays pr = pixels[pi];
    vec3 color = sky(1.0 - float(px.y) / float(pc.height));
    if (geo) {
        vec3 albedo = imageLoad(gAlbedo, ip).rgb;
        float ao = 1.0;
        if (pc.aoSamples > 0u) ao = 1.0 - float(bitCount(pr.ao & 0xFFu)) / float(pc.aoSamples);
        float sun = (pr.shadow & SHADOW_TRACED) != 0u && (pr.shadow & SHADOW_OCCLUDED) == 0u ? max(dot(n, pc.lightDir), 0.0) : 0.0;
        vec3 refl = unpackUnorm4x8(pr.reflect).rgb;
        float kr = (pr.reflect >> 24u) != 0u ? pc.reflectivity : 0.0;
        vec3 lit = albedo * (0.45 * ao * vec3(0.75, 0.82, 0.95) + 1.1 * sun * vec3(1.0, 0.96, 0.88));
        lit = mix(lit, refl, kr);
        if (pc.viewMode == VIEW_LIT) color = lit;
        else if (pc.viewMode == VIEW_NORMALS) color = n * 0.5 + 0.5;
        else if (pc.viewMode == VIEW_AO) color = vec3(ao);
        else if (pc.viewMode == VIEW_SHADOW) color = (pr.shadow & SHADOW_CAPPED) != 0u ? vec3(1.0, 0.0, 1.0) : vec3(sun > 0.0 ? 1.0 : 0.15);
        else if (pc.viewMode == VIEW_REFLECT) color = kr > 0.0 ? refl : vec3(0.0);
        else if (pc.viewMode == VIEW_HEAT) {
            float h = clamp(float(pr.cost) / 96.0, 0.0, 1.0);  // blue (few steps) .. red (many)
            color = (pr.shadow & SHADOW_CAPPED) != 0u ? vec3(1.0) : vec3(h, 1.0 - abs(2.0 * h - 1.0), 1.0 - h);
        } else {
            // Occupancy at the surface point (nudged inside along -n): coarse cells or bricks'
            // sub-cells as a tint, their edges as a wireframe.
            float cs = info.grid.cellSize;
            float unit = pc.viewMode == VIEW_CELLS ? cs : cs * 0.25;
            vec3 q = (p - n * offset - info.grid.origin) / unit;
            ivec3 c = ivec3(floor(q));
            vec3 f = fract(q);
            float edge = min(min(min(f.x, 1.0 - f.x), min(f.y, 1.0 - f.y)), min(f.z, 1.0 - f.z));
            bool occupied = false;
            ivec3 cell = pc.viewMode == VIEW_CELLS ? c : c >> 2;
            if (all(greaterThanEqual(cell, ivec3(0))) && all(lessThan(cell, ivec3(info.grid.dims)))) {
                uint b = bvxLookupBrick(bvxTraceGridFromFrame(info), cell);
                if (b != BVX_EMPTY && b < info.bricks) {
                    occupied = true;
                    if (pc.viewMode == VIEW_BRICKS) {
                        uint si = bvxSubIndex(uvec3(c & 3));
                        uvec2 m = bvxBrickMask[b];
                        occupied = ((si < 32u ? m.x >> si : m.y >> (si - 32u)) & 1u) != 0u;
                    }
                }
            }
            vec3 tint = pc.viewMode == VIEW_CELLS ? vec3(0.3, 0.8, 1.0) : vec3(1.0, 0.7, 0.2);
            color = occupied ? mix(lit, tint, 0.35) : lit * 0.5;
            if (occupied && edge < 0.04) color = tint;
        }
    }
    color = pow(clamp(color, 0.0, 1.0), vec3(1.0 / 2.2));
    if (px.x < pc.overlayWidth && px.y < pc.overlayHeight) {
        uint i = px.y * pc.overlayWidth + px.x;
        float a = float((overlay[i >> 2u] >> ((i & 3u) * 8u)) & 0xFFu) / 255.0;
        color = mix(color * 0.45, vec3(1.0), a);  // darkened box behind the text
    }
    imageStore(outImage, ip, vec4(color, 1.0));
#endif
}
