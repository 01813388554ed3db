// The measurements of `brickvox bench --scene`: per frame, brickvox's deform + build and every
// peer's build on the same triangles; then the same rays through brickvox and Embree. Medians of
// the frames after the warm-up.
#pragma once
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include <brickvox/builder.h>
#include <brickvox/trace.h>

#include "bench_peers.h"
#include "bench_scenes.h"
#include "progress.h"

namespace bvxtool {

double median(std::vector<double> v);

struct BenchPeers {
    bool embree = true;       // LOW/LOW rebuild
    bool embreeRefit = true;  // refit and the SAH reference
    bool openvdb = true;
    bool naive = true;
};

// Medians over the timed frames, in ms. A peer that was not run or failed has a negative time.
struct BuildMedians {
    std::uint64_t triangles = 0;
    bvx::GridDesc grid{};
    double brickvox = -1, deform = -1;  // brickvox: the build; deform: the rest of the frame (animation, skinning)
    std::map<std::string, double> stages;
    double embreeLow = -1, embreeRefit = -1, embreeSah = -1, openvdb = -1, naive = -1;
    std::uint64_t occupiedSubCells = 0, naiveOccupied = 0, naiveDiffers = 0, vdbActiveVoxels = 0;
    std::string embreeError, openvdbError;
};

// What the frames leave for tracing: the last frame's triangles and its Embree scenes.
struct LastFrame {
    std::vector<glm::vec3> vertices;  // 3 per triangle, plus one spare (Embree reads past the last)
    std::unique_ptr<EmbreePeer> low, refit, sah;
};

struct FrameLoop {
    unsigned warmup = 1, repeat = 5, threads = 0;
    float vdbBand = 3.0f;
    BenchPeers peers;
    const char* label = "";  // progress line prefix
};

// Frames 0 .. warmup + repeat - 1 at 0.1 s apart: brickvox, then each peer, on the frame's triangles.
bvx::Status measureBuilds(BenchScene& scene, const bvx::GridSpec& spec, const FrameLoop& loop, Progress& progress, BuildMedians& out,
                          LastFrame& last);

// One ray set through brickvox (CPU) and Embree: median ms of `repeat` runs after a warm-up.
struct TraceTimes {
    std::size_t rays = 0;
    double brickvox = -1, embree = -1, embreeSah = -1, embreePacket8 = -1, embreePacket16 = -1;
    double agreement = -1;  // fraction of rays where brickvox and Embree (LOW) agree (hit/miss; same triangle or t within 1e-4)
};
struct RaySets {
    std::uint32_t width = 0, height = 0;
    std::vector<bvx::Ray> primary, shadow, ao;
};
// Primary rays from defaultCamera over the last frame's triangles; shadow and AO rays from
// brickvox's primary hits.
RaySets makeRays(const bvx::Brickmap& map, const std::vector<glm::vec3>& vertices, std::uint32_t width, std::uint32_t height,
                 unsigned ao, unsigned threads);
TraceTimes measureTrace(const bvx::Brickmap& map, const LastFrame& last, const std::vector<bvx::Ray>& rays, bool anyHit,
                        std::uint32_t packetWidth, std::uint32_t packetHeight, unsigned repeat, unsigned threads);

}  // namespace bvxtool
