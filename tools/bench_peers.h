// The peers `brickvox bench --scene` measures brickvox against, on the same triangles and rays:
// Embree 3 (bench_embree.cpp, when built with it) and OpenVDB's unsigned distance field
// (bench_openvdb.cpp). The naive voxelizer is in naive_voxelizer.h.
#pragma once
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include <brickvox/layout.h>
#include <brickvox/trace.h>

namespace bvxtool {

// One Embree scene over a triangle soup that the caller updates in place between commits (the
// vertex buffer is shared, not copied, as an engine would share its skinned vertices).
class EmbreePeer {
public:
    enum class Kind {
        Low,    // RTC_SCENE_FLAG_DYNAMIC, scene and geometry build quality LOW: a full rebuild per commit
        Refit,  // RTC_SCENE_FLAG_DYNAMIC, geometry quality REFIT: the first commit builds, later ones refit
        Sah,    // default flags and quality (MEDIUM, a SAH build): the reference
    };
    static bool available();  // false when brickvox was built without Embree 3
    // `vertices`: 3 per triangle; must stay alive and unmoved while the peer lives.
    static std::unique_ptr<EmbreePeer> create(Kind kind, std::span<const glm::vec3> vertices, unsigned threads, std::string& error);
    virtual ~EmbreePeer() = default;
    // The vertices changed: commit (rebuild or refit) and return its wall time in ms.
    virtual double commit() = 0;
    // One ray per rtcIntersect1 (closest; Hit t, tri, u, v, flags) or rtcOccluded1 (anyHit: flags).
    virtual void trace(std::span<const bvx::Ray> rays, std::span<bvx::Hit> out, bool anyHit, unsigned threads) const = 0;
    // Coherent primaries in packets of `width` (8 or 16) rays, 4x2 or 4x4 pixel tiles of a
    // row-major `imageWidth` x `imageHeight` image (rtcIntersect8 / rtcIntersect16).
    virtual void tracePackets(std::span<const bvx::Ray> rays, std::uint32_t imageWidth, std::uint32_t imageHeight, int width,
                              std::span<bvx::Hit> out, unsigned threads) const = 0;
};

struct VdbResult {
    double ms = 0;                 // wall time of meshToUnsignedDistanceField alone
    std::uint64_t activeVoxels = 0;
    std::string error;             // set when OpenVDB is not built in or failed
};
bool openvdbAvailable();
// openvdb::tools::meshToUnsignedDistanceField at voxel size = the grid's sub-cell, voxel centres on
// the sub-cell centres, band `bandVoxels` (OpenVDB's default half width is 3), on `threads`.
VdbResult openvdbUdf(const bvx::layout::GridDesc& grid, std::span<const glm::vec3> vertices, float bandVoxels, unsigned threads);

}  // namespace bvxtool
