// SubdivSurface: cage validation, OpenSubdiv uniform refinement and stencils, triangulation.
#include "brickvox/subdivision.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <new>
#include <string>
#include <unordered_map>
#include <vector>

#include <opensubdiv/far/error.h>
#include <opensubdiv/far/stencilTable.h>
#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

namespace bvx {

const char* toString(SubdivScheme s) {
    switch (s) {
        case SubdivScheme::CatmullClark: return "catmull-clark";
        case SubdivScheme::Loop: return "loop";
        case SubdivScheme::Bilinear: return "bilinear";
    }
    return "?";
}

namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

Status invalid(std::string msg) { return Status(ErrorCode::InvalidArgument, "subdivision cage: " + std::move(msg)); }

// Far reports through process-wide callbacks; while create() runs on this thread they go to its
// Status, otherwise to stderr as Far would print them.
thread_local std::string* tOsdMessages = nullptr;

void onOsdError(Far::ErrorType, const char* msg) {
    if (tOsdMessages) *tOsdMessages += std::string(tOsdMessages->empty() ? "" : "; ") + "error: " + msg;
    else std::fprintf(stderr, "OpenSubdiv error: %s\n", msg);
}
void onOsdWarning(const char* msg) {
    if (tOsdMessages) *tOsdMessages += std::string(tOsdMessages->empty() ? "" : "; ") + "warning: " + msg;
    else std::fprintf(stderr, "OpenSubdiv warning: %s\n", msg);
}

struct OsdCapture {
    std::string messages;
    OsdCapture() {
        Far::SetErrorCallback(&onOsdError);
        Far::SetWarningCallback(&onOsdWarning);
        tOsdMessages = &messages;
    }
    ~OsdCapture() { tOsdMessages = nullptr; }
};

std::uint64_t edgeKey(int a, int b) {
    return (std::uint64_t(std::uint32_t(std::min(a, b))) << 32) | std::uint32_t(std::max(a, b));
}
std::string edgeName(int a, int b) { return "edge " + std::to_string(a) + "-" + std::to_string(b); }

struct EdgeUse {
    int faces[3] = {-1, -1, -1};  // the first three faces, for the message
    int count = 0;
    int firstFrom = -1;  // start vertex of the first use (winding check)
};

// Everything that makes OpenSubdiv's result ill-defined or that we do not repair.
Status validateCage(const SubdivCage& cage) {
    const int n = int(cage.points.size());
    if (cage.points.size() > 0x7fffffffu) return invalid("too many points");
    for (int i = 0; i < n; ++i) {
        const glm::vec3& p = cage.points[i];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            return invalid("point " + std::to_string(i) + " is not finite");
    }
    if (cage.faceVertexCounts.empty()) return invalid("no faces");
    std::size_t total = 0;
    for (std::size_t f = 0; f < cage.faceVertexCounts.size(); ++f) {
        const int c = cage.faceVertexCounts[f];
        if (c < 3) return invalid("face " + std::to_string(f) + " has " + std::to_string(c) + " vertices (needs 3 or more)");
        if (cage.scheme == SubdivScheme::Loop && c != 3)
            return invalid("face " + std::to_string(f) + " has " + std::to_string(c) +
                           " vertices; the Loop scheme needs triangles only");
        total += std::size_t(c);
    }
    if (total != cage.faceVertexIndices.size())
        return invalid("face vertex counts sum to " + std::to_string(total) + " but there are " +
                       std::to_string(cage.faceVertexIndices.size()) + " face vertex indices");

    // The first offending edges in face order, so the message is deterministic.
    std::unordered_map<std::uint64_t, EdgeUse> edges;
    edges.reserve(total);
    std::uint64_t overused = ~0ull, sameWay = ~0ull;
    int sameWayFace = -1;
    for (std::size_t f = 0, k = 0; f < cage.faceVertexCounts.size(); k += std::size_t(cage.faceVertexCounts[f]), ++f) {
        const int c = cage.faceVertexCounts[f];
        const int* fv = cage.faceVertexIndices.data() + k;
        const std::string face = "face " + std::to_string(f);
        for (int i = 0; i < c; ++i) {
            if (fv[i] < 0 || fv[i] >= n)
                return invalid(face + " vertex " + std::to_string(fv[i]) + " out of range (" + std::to_string(n) + " points)");
            for (int j = 0; j < i; ++j)
                if (fv[j] == fv[i]) return invalid(face + " uses vertex " + std::to_string(fv[i]) + " twice (degenerate)");
        }
        for (int i = 0; i < c; ++i) {
            const int a = fv[i], b = fv[(i + 1) % c];
            const std::uint64_t key = edgeKey(a, b);
            EdgeUse& e = edges[key];
            if (e.count < 3) e.faces[e.count] = int(f);
            if (e.count == 0) e.firstFrom = a;
            if (e.count == 1 && e.firstFrom == a && sameWay == ~0ull) sameWay = key, sameWayFace = int(f);
            if (++e.count == 3 && overused == ~0ull) overused = key;
        }
    }
    auto keyName = [](std::uint64_t key) { return edgeName(int(key >> 32), int(key & 0xffffffffu)); };
    if (overused != ~0ull) {
        const EdgeUse& e = edges[overused];
        return invalid(keyName(overused) + " is shared by " + std::to_string(e.count) + " faces (" +
                       std::to_string(e.faces[0]) + ", " + std::to_string(e.faces[1]) + ", " + std::to_string(e.faces[2]) +
                       (e.count > 3 ? ", ..." : "") + "): non-manifold");
    }
    if (sameWay != ~0ull)
        return invalid(keyName(sameWay) + " runs the same way in faces " + std::to_string(edges[sameWay].faces[0]) +
                       " and " + std::to_string(sameWayFace) + " (inconsistent winding: non-manifold)");

    auto badSharpness = [](float s) { return !std::isfinite(s) || s < 0.0f; };
    for (std::size_t i = 0; i < cage.creases.size(); ++i) {
        const SubdivCrease& c = cage.creases[i];
        const std::string name = "crease " + std::to_string(i) + " (" + edgeName(c.v0, c.v1) + ")";
        if (c.v0 < 0 || c.v0 >= n || c.v1 < 0 || c.v1 >= n) return invalid(name + ": vertex out of range");
        if (c.v0 == c.v1 || !edges.count(edgeKey(c.v0, c.v1))) return invalid(name + " is not an edge of the cage");
        if (badSharpness(c.sharpness)) return invalid(name + ": sharpness " + std::to_string(c.sharpness) + " is not >= 0");
    }
    for (std::size_t i = 0; i < cage.corners.size(); ++i) {
        const SubdivCorner& c = cage.corners[i];
        const std::string name = "corner " + std::to_string(i) + " (vertex " + std::to_string(c.vertex) + ")";
        if (c.vertex < 0 || c.vertex >= n) return invalid(name + ": vertex out of range");
        if (badSharpness(c.sharpness)) return invalid(name + ": sharpness " + std::to_string(c.sharpness) + " is not >= 0");
    }
    return Status::ok();
}

Sdc::SchemeType sdcScheme(SubdivScheme s) {
    switch (s) {
        case SubdivScheme::Loop: return Sdc::SCHEME_LOOP;
        case SubdivScheme::Bilinear: return Sdc::SCHEME_BILINEAR;
        case SubdivScheme::CatmullClark: break;
    }
    return Sdc::SCHEME_CATMARK;
}

Sdc::Options sdcOptions(const SubdivCage& cage) {
    Sdc::Options o;
    switch (cage.boundary) {
        case SubdivBoundary::None: o.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_NONE); break;
        case SubdivBoundary::EdgeOnly: o.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY); break;
        case SubdivBoundary::EdgeAndCorner: o.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER); break;
    }
    o.SetCreasingMethod(cage.creasing == SubdivCreasing::Chaikin ? Sdc::Options::CREASE_CHAIKIN : Sdc::Options::CREASE_UNIFORM);
    o.SetTriangleSubdivision(cage.smoothTriangles ? Sdc::Options::TRI_SUB_SMOOTH : Sdc::Options::TRI_SUB_CATMARK);
    return o;
}

}  // namespace

Result<SubdivSurface> SubdivSurface::create(const SubdivCage& cage, int level) {
    if (level < kMinLevel || level > kMaxLevel)
        return Status(ErrorCode::InvalidArgument, "subdivision level " + std::to_string(level) + " is outside " +
                                                      std::to_string(kMinLevel) + ".." + std::to_string(kMaxLevel));
    if (Status s = validateCage(cage); !s) return s;
    try {
        OsdCapture capture;
        auto failed = [&](const std::string& what) {
            return Status(ErrorCode::InvalidArgument,
                          "subdivision cage: " + what + (capture.messages.empty() ? "" : " (OpenSubdiv: " + capture.messages + ")"));
        };

        std::vector<int> creasePairs;
        std::vector<float> creaseWeights;
        for (const SubdivCrease& c : cage.creases) {
            creasePairs.insert(creasePairs.end(), {c.v0, c.v1});
            creaseWeights.push_back(c.sharpness);
        }
        std::vector<int> cornerVerts;
        std::vector<float> cornerWeights;
        for (const SubdivCorner& c : cage.corners) {
            cornerVerts.push_back(c.vertex);
            cornerWeights.push_back(c.sharpness);
        }
        Far::TopologyDescriptor desc;
        desc.numVertices = int(cage.points.size());
        desc.numFaces = int(cage.faceVertexCounts.size());
        desc.numVertsPerFace = cage.faceVertexCounts.data();
        desc.vertIndicesPerFace = cage.faceVertexIndices.data();
        desc.numCreases = int(cage.creases.size());
        desc.creaseVertexIndexPairs = creasePairs.data();
        desc.creaseWeights = creaseWeights.data();
        desc.numCorners = int(cage.corners.size());
        desc.cornerVertexIndices = cornerVerts.data();
        desc.cornerWeights = cornerWeights.data();

        using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
        std::unique_ptr<Far::TopologyRefiner> refiner(
            Factory::Create(desc, Factory::Options(sdcScheme(cage.scheme), sdcOptions(cage))));
        if (!refiner) return failed("OpenSubdiv rejected the topology");

        // Bow-ties: a vertex whose faces form separate fans (edges were checked above).
        const Far::TopologyLevel& base = refiner->GetLevel(0);
        for (int v = 0; v < base.GetNumVertices(); ++v)
            if (base.GetVertexFaces(v).size() > 0 && base.IsVertexNonManifold(v))
                return invalid("vertex " + std::to_string(v) + " is non-manifold (its " +
                               std::to_string(base.GetVertexFaces(v).size()) + " faces do not form one fan)");

        refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(level));

        // The float factory itself, not its Far::StencilTableFactory wrapper: that one downcasts the
        // StencilTableReal<float> it creates to StencilTable, an object it is not (undefined
        // behaviour, reported by UBSan's vptr check on every cage).
        using StencilFactory = Far::StencilTableFactoryReal<float>;
        StencilFactory::Options so;
        so.interpolationMode = StencilFactory::INTERPOLATE_VERTEX;
        so.generateOffsets = true;
        so.generateControlVerts = false;
        so.generateIntermediateLevels = false;  // only the last level, ...
        so.factorizeIntermediateLevels = true;  // ... each stencil over cage points
        so.maxLevel = unsigned(level);
        std::unique_ptr<const Far::StencilTableReal<float>> table(StencilFactory::Create(*refiner, so));
        const Far::TopologyLevel& last = refiner->GetLevel(level);
        if (!table || table->GetNumStencils() != last.GetNumVertices())
            return failed("stencil table does not cover the refined vertices");
        if (!capture.messages.empty() && capture.messages.find("error:") != std::string::npos)
            return failed("refinement reported errors");

        SubdivSurface s;
        s.mLevel = level;
        s.mScheme = cage.scheme;
        s.mCagePoints = cage.points.size();
        const auto& sizes = table->GetSizes();
        const auto& offsets = table->GetOffsets();
        const auto& indices = table->GetControlIndices();
        const auto& weights = table->GetWeights();
        s.mSizes.assign(sizes.begin(), sizes.end());
        s.mOffsets.assign(offsets.begin(), offsets.end());
        s.mIndices.reserve(indices.size());
        for (int i : indices) {
            if (i < 0 || std::size_t(i) >= s.mCagePoints) return failed("stencil index out of range");
            s.mIndices.push_back(std::uint32_t(i));
        }
        s.mWeights.assign(weights.begin(), weights.end());

        // Refined faces keep their parent's orientation; fan them (quads: 0-1-2, 0-2-3).
        s.mTriangles.reserve(std::size_t(last.GetNumFaces()) * 6);
        for (int f = 0; f < last.GetNumFaces(); ++f) {
            Far::ConstIndexArray fv = last.GetFaceVertices(f);
            for (int i = 1; i + 1 < fv.size(); ++i)
                s.mTriangles.insert(s.mTriangles.end(), {std::uint32_t(fv[0]), std::uint32_t(fv[i]), std::uint32_t(fv[i + 1])});
        }
        return s;
    } catch (const std::bad_alloc&) {
        return Status(ErrorCode::OutOfMemory, "subdivision: out of memory at level " + std::to_string(level));
    } catch (const std::exception& e) {
        return Status(ErrorCode::InvalidArgument, std::string("subdivision: ") + e.what());
    }
}

Status SubdivSurface::refineCpu(std::span<const glm::vec3> cagePoints, std::vector<glm::vec3>& refined) const {
    if (cagePoints.size() != mCagePoints)
        return Status(ErrorCode::InvalidArgument, "subdivision: " + std::to_string(cagePoints.size()) +
                                                      " cage points given, the surface was created with " +
                                                      std::to_string(mCagePoints) + " (the cage topology is fixed)");
    refined.resize(mSizes.size());
    for (std::size_t i = 0; i < mSizes.size(); ++i) {
        glm::vec3 p(0.0f);
        const std::uint32_t end = mOffsets[i] + mSizes[i];
        for (std::uint32_t k = mOffsets[i]; k < end; ++k) p += mWeights[k] * cagePoints[mIndices[k]];
        refined[i] = p;
    }
    return Status::ok();
}

}  // namespace bvx
