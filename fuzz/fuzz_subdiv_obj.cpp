// OBJ subdivision-cage loader (OpenSubdiv `t` tags) on arbitrary bytes, then what a caller does
// with a cage it accepted: SubdivSurface::create (topology checks, OpenSubdiv refinement) and the
// CPU refinement. The first byte picks the scheme and the level; the rest is the file.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "brickvox/subdivision.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const bvx::SubdivScheme scheme = bvx::SubdivScheme(data[0] % 3);
    const int level = 1 + (data[0] >> 2) % 2;  // 1 or 2: each level multiplies the faces by ~4
    static bvxfuzz::TempFile file(".obj");
    const std::string& path = file.write(data + 1, size - 1);

    bvx::Result<bvx::SubdivCage> cage = bvx::loadSubdivObj(path, scheme);
    if (!cage) {
        bvxfuzz::checkError(cage.status(), path);
        return 0;
    }
    // The loader's contract: counts match the index list, every index in range.
    std::size_t total = 0;
    for (int c : cage->faceVertexCounts) {
        BVX_FUZZ_CHECK(c >= 3, "face with fewer than 3 vertices");
        total += std::size_t(c);
    }
    BVX_FUZZ_CHECK(total == cage->faceVertexIndices.size(), "face counts vs indices");
    for (int i : cage->faceVertexIndices) BVX_FUZZ_CHECK(i >= 0 && std::size_t(i) < cage->points.size(), "face index");
    for (const auto& e : cage->creases)
        BVX_FUZZ_CHECK(e.v0 >= 0 && std::size_t(e.v0) < cage->points.size() && e.v1 >= 0 &&
                           std::size_t(e.v1) < cage->points.size(), "crease vertex");
    for (const auto& c : cage->corners)
        BVX_FUZZ_CHECK(c.vertex >= 0 && std::size_t(c.vertex) < cage->points.size(), "corner vertex");

    bvx::Result<bvx::SubdivSurface> surf = bvx::SubdivSurface::create(*cage, level);
    if (!surf) {
        BVX_FUZZ_CHECK(!surf.status().message().empty(), "empty error message");
        return 0;
    }
    std::vector<glm::vec3> refined;
    bvx::Status s = surf->refineCpu(cage->points, refined);
    BVX_FUZZ_CHECK(s.isOk(), s.message());
    BVX_FUZZ_CHECK(refined.size() == surf->refinedPointCount(), "refined point count");
    for (std::uint32_t i : surf->triangles()) BVX_FUZZ_CHECK(i < refined.size(), "refined triangle index");
    const auto sizes = surf->stencilSizes(), offsets = surf->stencilOffsets();
    for (std::size_t i = 0; i < sizes.size(); ++i) {
        BVX_FUZZ_CHECK(std::uint64_t(offsets[i]) + sizes[i] <= surf->stencilIndices().size(), "stencil range");
    }
    for (std::uint32_t i : surf->stencilIndices()) BVX_FUZZ_CHECK(i < cage->points.size(), "stencil index");
    return 0;
}
