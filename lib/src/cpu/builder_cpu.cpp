// The CPU reference backend behind the Builder interface.
#include <chrono>
#include <exception>
#include <new>
#include <string>

#include "brickvox/builder.h"
#include "core/grid_scan.h"
#include "core/guard.h"
#include "core/parallel.h"
#include "cpu/stages.h"

namespace bvx::cpu {

namespace {
class CpuBuilder final : public Builder {
public:
    explicit CpuBuilder(const BuilderDesc& d) : mThreads(detail::resolveThreads(d.threads)) {}

    // A frame that runs out of host memory fails with OutOfMemory and leaves the previous result
    // as it was (the frame is built into mNext); no exception leaves the library.
    Status build(std::span<const MeshView> meshes, const GridSpec& spec) override {
        return detail::guarded("CPU build", "; the previous result is kept", [&] { return buildFrame(meshes, spec); });
    }
    const Brickmap& result() const override { return mResult; }
    const BuildStats& stats() const override { return mStats; }
    Backend backend() const override { return Backend::Cpu; }

private:
    Status buildFrame(std::span<const MeshView> meshes, const GridSpec& spec) {
        using clock = std::chrono::steady_clock;
        const auto start = clock::now();
        auto t0 = start;
        BuildStats st;
        auto lap = [&](const char* stage) {
            auto t1 = clock::now();
            st.stages.push_back({stage, std::chrono::duration<double, std::milli>(t1 - t0).count()});
            t0 = t1;
        };
        Result<FrameGrid> grid = FrameGrid{};
        // The frame's bounds (and for an automatic grid its edge histogram) in one parallel pass.
        Bounds bounds;
        if (spec.automatic()) {
            EdgeHistogram edges;
            detail::scanFrame(meshes, mThreads, bounds, &edges);
            Result<AutoGrid> a = autoGrid(bounds, edges, spec.memoryBudget);
            if (!a) return a.status();
            grid = a->frame;
            st.autoGrid = {true, a->medianBin, a->medianEdge, a->subCellSize, a->doublings, a->estimateBytes, spec.memoryBudget};
        } else {
            if (spec.fitted || spec.anchored()) detail::scanFrame(meshes, mThreads, bounds, nullptr);
            grid = resolveFrameGrid(spec, bounds);
        }
        if (!grid) return grid.status();
        // Built into mNext (the result before last, whose buffers are reused), swapped in on success; the
        // stages' buffers are kept, so a frame like the last one allocates nothing.
        Brickmap& map = mNext;
        map.grid = grid->grid;
        FrameTriangles& tris = mTris;
        tris.records.swap(map.triangles);  // the records go into mNext's own buffer (swapped back below)
        if (Status s = stageSetup(meshes, *grid, mThreads, tris); !s) return s;
        lap("setup");
        CoarseEntries& entries = mEntries;
        if (Status s = stageCoarse(tris, map.grid, mThreads, entries); !s) return s;
        const std::uint64_t outside = entries.outside;
        lap("coarse");
        stageBricks(entries, map);
        lap("bricks");
        if (Status s = stageFine(entries, mThreads, map); !s) return s;
        lap("fine");
        map.triangles.swap(tris.records);

        st.inputTriangles = tris.input;
        st.acceptedTriangles = tris.input - tris.rejected;
        st.rejectedTriangles = tris.rejected;
        st.clippedTriangles = tris.clipped;
        st.outsideTriangles = outside;
        st.occupiedCells = map.brickCount();
        st.bricks = map.brickCount();
        st.occupiedSubCells = map.occupiedSubCells();
        st.cellEntries = map.cellTris.size();
        st.subCellEntries = map.brickTris.size();
        st.bytes = map.byteSize();
        for (const auto& s : st.stages) st.totalMs += s.ms;
        st.hostMs = std::chrono::duration<double, std::milli>(clock::now() - start).count();
        std::swap(mResult, mNext);
        mStats = std::move(st);
        return Status::ok();
    }

    unsigned mThreads;
    Brickmap mResult, mNext;
    FrameTriangles mTris;
    CoarseEntries mEntries;
    BuildStats mStats;
};
}  // namespace

std::unique_ptr<Builder> createCpuBuilder(const BuilderDesc& d) { return std::make_unique<CpuBuilder>(d); }

}  // namespace bvx::cpu
