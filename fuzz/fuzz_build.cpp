// The CPU build (bvx::Builder, CPU backend) on arbitrary triangle soups and grids: meshes,
// indices (16/32-bit, strided, out of range), coordinates (NaN, Inf, huge), GridSpec (fitted,
// fixed, anchored, automatic, with absurd parameters) and 1 or 2 threads. The build must return
// an error or a brickmap that passes checkBrickmap.
#include <cstddef>
#include <cstdint>

#include "brickvox/builder.h"
#include "fuzz_frame.h"

namespace {

// A valid grid whose sub-cell lattice is this wide can make one triangle touch ~250K sub-cells,
// about a second under the sanitizers: legitimate work for a real frame, but it would drown the
// fuzzer (and -timeout). Larger valid grids are resolved (validation is fuzzed) but not built;
// automatic grids with a small budget are built whatever their size, as the budget bounds them.
constexpr std::uint32_t kMaxBuiltSubCellsPerAxis = 512;
constexpr std::uint64_t kMaxBuiltBudget = std::uint64_t(32) << 20;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    FuzzedDataProvider in(data, size);
    bvxfuzz::FuzzFrame f = bvxfuzz::makeFrame(in);

    bvxfuzz::printFrame(f);
    bvx::Result<bvx::FrameGrid> grid = bvx::resolveFrameGrid(f.spec, f.views);
    if (std::getenv("BVX_FUZZ_VERBOSE") && grid) {
        const bvx::GridDesc& g = grid->grid;
        std::fprintf(stderr, "resolved grid (%a %a %a) %a [%u %u %u]\n", g.origin.x, g.origin.y, g.origin.z, g.cellSize,
                     g.dims.x, g.dims.y, g.dims.z);
    }
    if (grid && !(f.spec.automatic() && f.spec.memoryBudget <= kMaxBuiltBudget)) {
        const auto& d = grid->grid.dims;
        if (std::max({d.x, d.y, d.z}) * std::uint64_t(bvx::kBrickDim) > kMaxBuiltSubCellsPerAxis) return 0;
    }
    bvx::BuilderDesc desc;
    desc.backend = bvx::Backend::Cpu;
    desc.threads = f.threads;
    bvx::Result<std::unique_ptr<bvx::Builder>> builder = bvx::Builder::create(desc);
    BVX_FUZZ_CHECK(builder.isOk(), builder.status().message());
    bvx::Status s = (*builder)->build(f.views, f.spec);
    if (!s) {
        BVX_FUZZ_CHECK(!s.message().empty(), "empty error message");
        BVX_FUZZ_CHECK(s.code() != bvx::ErrorCode::DeviceError, "the CPU build threw: " + s.message());
        return 0;
    }
    // A grid that resolveFrameGrid rejects cannot build (automatic grids resolve the same way).
    BVX_FUZZ_CHECK(grid.isOk(), "built a frame whose grid does not resolve: " + grid.status().message());
    const bvx::Brickmap& map = (*builder)->result();
    bvxfuzz::checkBrickmap(map, f.triangles);
    const bvx::GridDesc& a = map.grid;
    const bvx::GridDesc& b = grid->grid;
    BVX_FUZZ_CHECK(a.dims.x == b.dims.x && a.dims.y == b.dims.y && a.dims.z == b.dims.z && a.cellSize == b.cellSize &&
                       a.origin.x == b.origin.x && a.origin.y == b.origin.y && a.origin.z == b.origin.z,
                   "the built grid is the resolved one");
    return 0;
}
