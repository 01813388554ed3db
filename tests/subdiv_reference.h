// Subdivision test helpers: OpenSubdiv's own level-by-level refinement (Far::PrimvarRefiner) as
// the reference, the shapes under ../shared/assets/opensubdiv, and an animated cage.
#pragma once
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <glm/common.hpp>
#include <glm/vec3.hpp>

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include "brickvox/subdivision.h"

namespace bvxtest {

inline const char* const kSubdivShapes[] = {
    "bilinear_cube", "catmark_cube", "catmark_cube_creases0", "catmark_helmet", "catmark_pawn",
    "catmark_pyramid", "catmark_torus", "loop_cube", "loop_icosahedron",
};

// A primvar for PrimvarRefiner::Interpolate.
struct RefVertex {
    glm::vec3 p{0.0f};
    void Clear(void* = nullptr) { p = glm::vec3(0.0f); }
    void AddWithWeight(const RefVertex& src, float w) { p += w * src.p; }
};

// The last level's points of `cage` refined uniformly to `level` by PrimvarRefiner, one level at a
// time; written here from the cage without brickvox's conversion code. Empty on failure.
inline std::vector<glm::vec3> referenceRefine(const bvx::SubdivCage& cage, int level) {
    namespace Far = OpenSubdiv::Far;
    namespace Sdc = OpenSubdiv::Sdc;
    Sdc::SchemeType type = cage.scheme == bvx::SubdivScheme::Loop       ? Sdc::SCHEME_LOOP
                           : cage.scheme == bvx::SubdivScheme::Bilinear ? Sdc::SCHEME_BILINEAR
                                                                        : Sdc::SCHEME_CATMARK;
    Sdc::Options opts;
    opts.SetVtxBoundaryInterpolation(cage.boundary == bvx::SubdivBoundary::None       ? Sdc::Options::VTX_BOUNDARY_NONE
                                     : cage.boundary == bvx::SubdivBoundary::EdgeOnly ? Sdc::Options::VTX_BOUNDARY_EDGE_ONLY
                                                                                      : Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
    opts.SetCreasingMethod(cage.creasing == bvx::SubdivCreasing::Chaikin ? Sdc::Options::CREASE_CHAIKIN
                                                                         : Sdc::Options::CREASE_UNIFORM);
    opts.SetTriangleSubdivision(cage.smoothTriangles ? Sdc::Options::TRI_SUB_SMOOTH : Sdc::Options::TRI_SUB_CATMARK);
    std::vector<int> pairs, corners;
    std::vector<float> creaseW, cornerW;
    for (const auto& c : cage.creases) pairs.push_back(c.v0), pairs.push_back(c.v1), creaseW.push_back(c.sharpness);
    for (const auto& c : cage.corners) corners.push_back(c.vertex), cornerW.push_back(c.sharpness);
    Far::TopologyDescriptor d;
    d.numVertices = int(cage.points.size());
    d.numFaces = int(cage.faceVertexCounts.size());
    d.numVertsPerFace = cage.faceVertexCounts.data();
    d.vertIndicesPerFace = cage.faceVertexIndices.data();
    d.numCreases = int(creaseW.size());
    d.creaseVertexIndexPairs = pairs.data();
    d.creaseWeights = creaseW.data();
    d.numCorners = int(cornerW.size());
    d.cornerVertexIndices = corners.data();
    d.cornerWeights = cornerW.data();
    using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    std::unique_ptr<Far::TopologyRefiner> refiner(Factory::Create(d, Factory::Options(type, opts)));
    if (!refiner) return {};
    refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(level));
    std::vector<RefVertex> src(cage.points.size());
    for (std::size_t i = 0; i < src.size(); ++i) src[i].p = cage.points[i];
    Far::PrimvarRefiner primvar(*refiner);
    for (int l = 1; l <= level; ++l) {
        std::vector<RefVertex> dst(std::size_t(refiner->GetLevel(l).GetNumVertices()));
        RefVertex* in = src.data();
        RefVertex* out = dst.data();
        primvar.Interpolate(l, in, out);
        src.swap(dst);
    }
    std::vector<glm::vec3> out(src.size());
    for (std::size_t i = 0; i < src.size(); ++i) out[i] = src[i].p;
    return out;
}

// Largest bounding-box edge of the points (the scale of the 1e-5 tolerance).
inline float extentOf(const std::vector<glm::vec3>& pts) {
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const glm::vec3& p : pts) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const glm::vec3 e = hi - lo;
    return std::max({e.x, e.y, e.z});
}

inline float maxDifference(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
    float d = a.size() == b.size() ? 0.0f : INFINITY;
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
        const glm::vec3 v = glm::abs(a[i] - b[i]);
        d = std::max({d, v.x, v.y, v.z});
    }
    return d;
}

// The cage displaced by a travelling sine wave at time t (amplitude 5% of the extent).
inline std::vector<glm::vec3> waveCage(const std::vector<glm::vec3>& pts, float t) {
    const float ext = extentOf(pts);
    std::vector<glm::vec3> out(pts);
    for (glm::vec3& p : out) {
        const float phase = 6.2831853f * (p.x / ext) * 1.5f + 2.0f * t;
        p += 0.05f * ext * glm::vec3(0.3f * std::cos(phase), std::sin(phase), 0.5f * std::sin(phase + p.z / ext));
    }
    return out;
}

}  // namespace bvxtest
