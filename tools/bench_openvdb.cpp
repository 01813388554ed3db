// OpenVDB's unsigned distance field as `brickvox bench` measures it (bench_peers.h): what a VDB
// user gets for a mesh. The only tool file that includes MeshToVolume (a heavy translation unit).
#include <chrono>
#include <exception>

#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>
#include <tbb/global_control.h>

#include "bench_peers.h"

namespace bvxtool {

bool openvdbAvailable() { return true; }

VdbResult openvdbUdf(const bvx::layout::GridDesc& grid, std::span<const glm::vec3> verts, float bandVoxels, unsigned threads) {
    VdbResult r;
    try {
        openvdb::initialize();
        const double h = double(grid.cellSize) / 4.0;
        // Points relative to the grid origin (as brickvox's own validation does), voxel centres on
        // the sub-cell centres: the same voxels as brickvox's sub-cells.
        std::vector<openvdb::Vec3s> points(verts.size());
        std::vector<openvdb::Vec3I> tris(verts.size() / 3);
        const std::vector<openvdb::Vec4I> quads;
        for (std::size_t i = 0; i < verts.size(); ++i)
            points[i] = openvdb::Vec3s(float(double(verts[i].x) - double(grid.origin.x)), float(double(verts[i].y) - double(grid.origin.y)),
                                       float(double(verts[i].z) - double(grid.origin.z)));
        for (std::size_t t = 0; t < tris.size(); ++t) tris[t] = openvdb::Vec3I(unsigned(3 * t), unsigned(3 * t + 1), unsigned(3 * t + 2));
        openvdb::math::Transform::Ptr xf = openvdb::math::Transform::createLinearTransform(h);
        xf->postTranslate(openvdb::Vec3d(0.5 * h));
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::max(1u, threads));
        const auto t0 = std::chrono::steady_clock::now();
        openvdb::FloatGrid::Ptr udf = openvdb::tools::meshToUnsignedDistanceField<openvdb::FloatGrid>(*xf, points, tris, quads, bandVoxels);
        r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        r.activeVoxels = udf->activeVoxelCount();
    } catch (const std::exception& e) {
        r.error = std::string("OpenVDB: ") + e.what();
    }
    return r;
}

}  // namespace bvxtool
