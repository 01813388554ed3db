// Subdivision surfaces (OpenSubdiv): a control cage, refined uniformly to a level by a stencil
// table that is built once, so each frame only the (animated) cage points are re-refined.
#pragma once
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "brickvox/status.h"

namespace bvx {

enum class SubdivScheme { CatmullClark, Loop, Bilinear };
const char* toString(SubdivScheme s);

// Boundary vertex rule (OpenSubdiv Sdc VTX_BOUNDARY_*; OBJ tag `interpolateboundary` 0/2/1).
enum class SubdivBoundary { None, EdgeOnly, EdgeAndCorner };
// Crease sharpness decay (`creasemethod normal|chaikin`).
enum class SubdivCreasing { Uniform, Chaikin };

struct SubdivCrease {
    int v0 = 0, v1 = 0;      // cage vertices of an existing edge
    float sharpness = 0.0f;  // >= 0; 10 or more is infinitely sharp
};
struct SubdivCorner {
    int vertex = 0;
    float sharpness = 0.0f;
};

// A control cage: polygons over `points`, with sharpness tags. Loop needs all triangles;
// Catmull-Clark and bilinear take any polygons (3+ vertices).
struct SubdivCage {
    std::vector<glm::vec3> points;
    std::vector<int> faceVertexCounts;   // one per face
    std::vector<int> faceVertexIndices;  // sum(faceVertexCounts) indices into points
    std::vector<SubdivCrease> creases;
    std::vector<SubdivCorner> corners;
    SubdivScheme scheme = SubdivScheme::CatmullClark;
    SubdivBoundary boundary = SubdivBoundary::EdgeOnly;  // OpenSubdiv's regression shapes default
    SubdivCreasing creasing = SubdivCreasing::Uniform;
    bool smoothTriangles = false;  // Catmull-Clark only: Sdc TRI_SUB_SMOOTH (`smoothtriangles smooth`)
    std::vector<std::string> warnings;  // loader: things it ignored, named
};

// Reads an OBJ cage in OpenSubdiv's regression-shape dialect: `v`, `f` (v, v/t, v//n, v/t/n,
// negative indices) and `t NAME nInts/nFloats/nStrings ints... floats... strings...` tags:
//   crease: vertex pairs (a b [c d ...]), 1 sharpness or 1 per pair;
//   corner: vertices, 1 sharpness or 1 per vertex;
//   interpolateboundary 0|1|2 (none | edge and corner | edge only); creasemethod normal|chaikin;
//   smoothtriangles catmark|smooth; facevarying* tags are ignored with a warning.
// Errors (ParseError) name the file and line: malformed tags, counts that do not match, unknown
// tags, `hole` (unsupported), vertices out of range, crease pairs that are not cage edges.
Result<SubdivCage> loadSubdivObj(const std::string& path, SubdivScheme scheme);

// Scheme from an OpenSubdiv shape file name prefix (catmark_, loop_, bilinear_); for tools.
std::optional<SubdivScheme> subdivSchemeFromFileName(const std::string& path);

// A cage refined uniformly to `level`: the stencil table (each refined point a weighted sum of
// cage points, OpenSubdiv Far::StencilTable factorized to the cage) and the triangles of the
// refined surface (quads split into 2 triangles with the quad's winding).
// Thread safety: immutable once created: any number of threads may call its const members (and
// build from it) at once; create() and loadSubdivObj() may run on several threads at once.
class SubdivSurface {
public:
    static constexpr int kMinLevel = 1, kMaxLevel = 4;

    // Validates and refines the cage's topology once. Errors (InvalidArgument) name the element:
    // level outside 1..4; a face with < 3 vertices or a repeated vertex; an index out of range;
    // an edge shared by more than two faces, or used twice in one direction (inconsistent
    // winding); a vertex where separate fans of faces meet; Loop with a non-triangle; a crease
    // that is not a cage edge; negative or non-finite sharpness; non-finite points. No repairs.
    // OpenSubdiv's own errors/warnings during the call are routed into the Status (the first call
    // installs brickvox's handlers as Far's process-wide error and warning callbacks, once;
    // outside create() they print to stderr as Far's defaults do).
    static Result<SubdivSurface> create(const SubdivCage& cage, int level);

    // The CPU oracle: refined[i] = sum_j weight_ij * cagePoints[index_ij].
    // Precondition: cagePoints.size() == cagePointCount() (else InvalidArgument, refined untouched).
    Status refineCpu(std::span<const glm::vec3> cagePoints, std::vector<glm::vec3>& refined) const;

    int level() const { return mLevel; }
    SubdivScheme scheme() const { return mScheme; }
    std::size_t cagePointCount() const { return mCagePoints; }
    std::size_t refinedPointCount() const { return mSizes.size(); }
    std::size_t triangleCount() const { return mTriangles.size() / 3; }
    std::span<const std::uint32_t> triangles() const { return mTriangles; }  // 3 per triangle

    // The stencil table in CSR form, as the GPU evaluator uploads it: stencil i uses
    // indices/weights [offsets[i], offsets[i] + sizes[i]).
    std::span<const std::uint32_t> stencilSizes() const { return mSizes; }
    std::span<const std::uint32_t> stencilOffsets() const { return mOffsets; }
    std::span<const std::uint32_t> stencilIndices() const { return mIndices; }
    std::span<const float> stencilWeights() const { return mWeights; }

private:
    SubdivSurface() = default;
    int mLevel = 0;
    SubdivScheme mScheme = SubdivScheme::CatmullClark;
    std::size_t mCagePoints = 0;
    std::vector<std::uint32_t> mSizes, mOffsets, mIndices;
    std::vector<float> mWeights;
    std::vector<std::uint32_t> mTriangles;
};

}  // namespace bvx
