// Embree 3 as `brickvox bench` measures it (bench_peers.h). Built only when Embree 3 is found.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include <embree3/rtcore.h>
#if defined(__SSE__)
#include <xmmintrin.h>
#endif

#include "bench_peers.h"

namespace bvxtool {

namespace {

// Runs work(begin, end) over [0, n) in blocks on `threads` threads.
template <class F>
void parallelBlocks(std::size_t n, std::size_t block, unsigned threads, F&& work) {
    std::atomic<std::size_t> next{0};
    auto run = [&] {
        // Flush-to-zero and denormals-are-zero while Embree traces, as its API documentation asks
        // of every thread that calls rtcIntersect/rtcOccluded; restored after.
#if defined(__SSE__)
        const unsigned csr = _mm_getcsr();
        _mm_setcsr(csr | 0x8040u);
#endif
        for (std::size_t b; (b = next.fetch_add(block)) < n;) work(b, std::min(n, b + block));
#if defined(__SSE__)
        _mm_setcsr(csr);
#endif
    };
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < std::max(1u, threads); ++t) pool.emplace_back(run);
    run();
    for (auto& th : pool) th.join();
}

template <int W>
struct alignas(64) Packet;
template <>
struct alignas(64) Packet<8> {
    RTCRayHit8 rh;
    static void intersect(const int* valid, RTCScene s, RTCIntersectContext* c, Packet& p) { rtcIntersect8(valid, s, c, &p.rh); }
};
template <>
struct alignas(64) Packet<16> {
    RTCRayHit16 rh;
    static void intersect(const int* valid, RTCScene s, RTCIntersectContext* c, Packet& p) { rtcIntersect16(valid, s, c, &p.rh); }
};

class EmbreeImpl final : public EmbreePeer {
public:
    EmbreeImpl(Kind kind, std::span<const glm::vec3> verts, unsigned threads, std::string& error) {
        const std::string cfg = "threads=" + std::to_string(std::max(1u, threads));
        mDevice = rtcNewDevice(cfg.c_str());
        if (!mDevice) {
            error = "rtcNewDevice failed";
            return;
        }
        mScene = rtcNewScene(mDevice);
        if (kind != Kind::Sah) rtcSetSceneFlags(mScene, RTC_SCENE_FLAG_DYNAMIC);
        if (kind != Kind::Sah) rtcSetSceneBuildQuality(mScene, RTC_BUILD_QUALITY_LOW);
        mGeom = rtcNewGeometry(mDevice, RTC_GEOMETRY_TYPE_TRIANGLE);
        if (kind == Kind::Low) rtcSetGeometryBuildQuality(mGeom, RTC_BUILD_QUALITY_LOW);
        if (kind == Kind::Refit) rtcSetGeometryBuildQuality(mGeom, RTC_BUILD_QUALITY_REFIT);
        const std::size_t n = verts.size() / 3;
        // Embree reads 16 bytes at the last vertex: the caller's buffer has a spare vec3 after it.
        rtcSetSharedGeometryBuffer(mGeom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, verts.data(), 0, sizeof(glm::vec3), verts.size());
        auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(mGeom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), n));
        for (std::size_t i = 0; i < 3 * n; ++i) idx[i] = unsigned(i);
        rtcCommitGeometry(mGeom);
        rtcAttachGeometry(mScene, mGeom);
        if (rtcGetDeviceError(mDevice) != RTC_ERROR_NONE) error = "Embree could not create the scene";
    }
    ~EmbreeImpl() override {
        if (mGeom) rtcReleaseGeometry(mGeom);
        if (mScene) rtcReleaseScene(mScene);
        if (mDevice) rtcReleaseDevice(mDevice);
    }
    double commit() override {
        const auto t0 = std::chrono::steady_clock::now();
        if (mCommitted) {
            rtcUpdateGeometryBuffer(mGeom, RTC_BUFFER_TYPE_VERTEX, 0);
            rtcCommitGeometry(mGeom);
        }
        rtcCommitScene(mScene);
        mCommitted = true;
        return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    }
    void trace(std::span<const bvx::Ray> rays, std::span<bvx::Hit> out, bool anyHit, unsigned threads) const override {
        parallelBlocks(rays.size(), 256, threads, [&](std::size_t b, std::size_t e) {
            RTCIntersectContext ctx;
            rtcInitIntersectContext(&ctx);
            for (std::size_t i = b; i < e; ++i) {
                const bvx::Ray& r = rays[i];
                RTCRayHit rh;
                rh.ray.org_x = r.origin.x, rh.ray.org_y = r.origin.y, rh.ray.org_z = r.origin.z;
                rh.ray.dir_x = r.dir.x, rh.ray.dir_y = r.dir.y, rh.ray.dir_z = r.dir.z;
                rh.ray.tnear = r.tmin, rh.ray.tfar = r.tmax, rh.ray.time = 0.0f;
                rh.ray.mask = 0xFFFFFFFFu, rh.ray.id = 0, rh.ray.flags = 0;
                bvx::Hit h{};
                h.t = INFINITY, h.tri = bvx::kNoTriangle;
                if (anyHit) {
                    rtcOccluded1(mScene, &ctx, &rh.ray);
                    h.flags = rh.ray.tfar < 0.0f ? bvx::kHit : 0u;
                } else {
                    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                    rtcIntersect1(mScene, &ctx, &rh);
                    if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID)
                        h.flags = bvx::kHit, h.tri = rh.hit.primID, h.t = rh.ray.tfar, h.u = rh.hit.u, h.v = rh.hit.v;
                }
                out[i] = h;
            }
        });
    }
    void tracePackets(std::span<const bvx::Ray> rays, std::uint32_t w, std::uint32_t h, int width, std::span<bvx::Hit> out,
                      unsigned threads) const override {
        if (width == 16) packets<16>(rays, w, h, out, threads);
        else packets<8>(rays, w, h, out, threads);
    }

private:
    template <int W>
    void packets(std::span<const bvx::Ray> rays, std::uint32_t w, std::uint32_t h, std::span<bvx::Hit> out, unsigned threads) const {
        constexpr std::uint32_t tw = 4, th = W / 4;
        const std::uint32_t tilesX = (w + tw - 1) / tw, tilesY = (h + th - 1) / th;
        parallelBlocks(std::size_t(tilesX) * tilesY, 64, threads, [&](std::size_t b, std::size_t e) {
            RTCIntersectContext ctx;
            rtcInitIntersectContext(&ctx);
            ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
            Packet<W> p;
            int valid[W];
            std::size_t index[W];
            for (std::size_t tile = b; tile < e; ++tile) {
                const std::uint32_t x0 = std::uint32_t(tile % tilesX) * tw, y0 = std::uint32_t(tile / tilesX) * th;
                for (int k = 0; k < W; ++k) {
                    const std::uint32_t x = x0 + std::uint32_t(k) % tw, y = y0 + std::uint32_t(k) / tw;
                    valid[k] = x < w && y < h ? -1 : 0;
                    index[k] = valid[k] ? std::size_t(y) * w + x : 0;
                    const bvx::Ray& r = rays[index[k]];
                    p.rh.ray.org_x[k] = r.origin.x, p.rh.ray.org_y[k] = r.origin.y, p.rh.ray.org_z[k] = r.origin.z;
                    p.rh.ray.dir_x[k] = r.dir.x, p.rh.ray.dir_y[k] = r.dir.y, p.rh.ray.dir_z[k] = r.dir.z;
                    p.rh.ray.tnear[k] = r.tmin, p.rh.ray.tfar[k] = r.tmax, p.rh.ray.time[k] = 0.0f;
                    p.rh.ray.mask[k] = 0xFFFFFFFFu, p.rh.ray.id[k] = 0, p.rh.ray.flags[k] = 0;
                    p.rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
                }
                Packet<W>::intersect(valid, mScene, &ctx, p);
                for (int k = 0; k < W; ++k) {
                    if (!valid[k]) continue;
                    bvx::Hit hit{};
                    hit.t = INFINITY, hit.tri = bvx::kNoTriangle;
                    if (p.rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID)
                        hit.flags = bvx::kHit, hit.tri = p.rh.hit.primID[k], hit.t = p.rh.ray.tfar[k], hit.u = p.rh.hit.u[k], hit.v = p.rh.hit.v[k];
                    out[index[k]] = hit;
                }
            }
        });
    }

    RTCDevice mDevice = nullptr;
    RTCScene mScene = nullptr;
    RTCGeometry mGeom = nullptr;
    bool mCommitted = false;
};

}  // namespace

bool EmbreePeer::available() { return true; }

std::unique_ptr<EmbreePeer> EmbreePeer::create(Kind kind, std::span<const glm::vec3> vertices, unsigned threads, std::string& error) {
    auto p = std::make_unique<EmbreeImpl>(kind, vertices, threads, error);
    if (!error.empty()) return nullptr;
    return p;
}

}  // namespace bvxtool
