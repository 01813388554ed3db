// The CPU reference backend behind the Builder interface.
#include <algorithm>
#include <chrono>
#include <exception>
#include <new>
#include <string>

#include "brickvox/builder.h"
#include "core/gather.h"
#include "core/grid_scan.h"
#include "core/guard.h"
#include "core/parallel.h"
#include "cpu/stages.h"
#include "cpu/static_layer.h"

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
    using clock = std::chrono::steady_clock;

    // Records each stage's wall time into the frame's statistics, from the end of the stage before.
    struct Laps {
        BuildStats& st;
        clock::time_point t0;
        void operator()(const char* stage) {
            const auto t1 = clock::now();
            st.stages.push_back({stage, std::chrono::duration<double, std::milli>(t1 - t0).count()});
            t0 = t1;
        }
    };

    // The frame's grid from its bounds (and, for an automatic grid, its edge histogram).
    Result<FrameGrid> frameGrid(const GridSpec& spec, const Bounds& bounds, const EdgeHistogram& edges, BuildStats& st) const {
        if (!spec.automatic()) return resolveFrameGrid(spec, bounds);
        Result<AutoGrid> a = autoGrid(bounds, edges, spec.memoryBudget);
        if (!a) return a.status();
        st.autoGrid = {true, a->medianBin, a->medianEdge, a->subCellSize, a->doublings, a->estimateBytes, spec.memoryBudget};
        return a->frame;
    }

    Status buildFrame(std::span<const MeshView> meshes, const GridSpec& spec) {
        const bool anyStatic = std::any_of(meshes.begin(), meshes.end(), [](const MeshView& m) { return m.staticRevision != 0; });
        if (anyStatic) {
            std::uint64_t total = 0;
            if (Status s = detail::checkMeshViews(meshes, total); !s) return s;
            Status s = buildLayered(meshes, spec);
            if (s || s.code() == ErrorCode::OutOfMemory) return s;
            // A bad static or dynamic mesh: the full build names it as it would without the layer.
            mStatic = StaticLayer{};
        }
        return buildFull(meshes, spec);
    }

    Status buildFull(std::span<const MeshView> meshes, const GridSpec& spec) {
        const auto start = clock::now();
        BuildStats st;
        Laps lap{st, start};
        // The frame's bounds (and for an automatic grid its edge histogram) in one parallel pass.
        Bounds bounds;
        EdgeHistogram edges;
        if (spec.automatic() || spec.fitted || spec.anchored()) detail::scanFrame(meshes, mThreads, bounds, spec.automatic() ? &edges : nullptr);
        Result<FrameGrid> grid = frameGrid(spec, bounds, edges, st);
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
        lap("coarse");
        if (Status s = finish(entries, map, lap); !s) return s;
        map.triangles.swap(tris.records);
        publish(st, tris.input, tris.rejected, tris.clipped, entries.outside, start);
        return Status::ok();
    }

    // With static meshes: the kept static layer (made again when its meshes or the grid changed), the
    // dynamic meshes built into a map of their own, and the two maps merged brick by brick.
    Status buildLayered(std::span<const MeshView> meshes, const GridSpec& spec) {
        const auto start = clock::now();
        BuildStats st;
        Laps lap{st, start};
        FrameParts& parts = mParts;
        parts.split(meshes);
        if (!mStatic.sameMeshes(meshes) || (spec.automatic() && !mStatic.hasEdges)) {
            parts.indexPart(1);
            mStatic.reset(meshes, parts, mThreads, spec.automatic());
        }
        // The frame's bounds and histogram: the static part's kept, the dynamic part's scanned.
        Bounds bounds = mStatic.bounds;
        EdgeHistogram edges = mStatic.hasEdges ? mStatic.edges : EdgeHistogram{};
        if (spec.automatic() || spec.fitted || spec.anchored()) {
            Bounds db;
            EdgeHistogram de;
            detail::scanFrame(parts.views[0], mThreads, db, spec.automatic() ? &de : nullptr);
            if (!db.empty()) {
                bounds.extend(db.lo);
                bounds.extend(db.hi);
            }
            for (int i = 0; i < 256; ++i) {
                edges.shortest[i] += de.shortest[i];
                edges.longest[i] += de.longest[i];
            }
            edges.total += de.total;
        }
        Result<FrameGrid> grid = frameGrid(spec, bounds, edges, st);
        if (!grid) return grid.status();
        const std::uint64_t staticBuilds = mStatic.builds;
        if (Status s = mStatic.ensureEntries(parts, *grid, mThreads); !s) return s;
        lap("static");  // ~0 where the layer was kept
        st.staticLayerBuilt = mStatic.builds != staticBuilds;
        for (const FrameParts::Run& r : parts.runs) st.staticTriangles += r.isStatic ? r.count : 0;
        parts.indexPart(0);
        FrameTriangles& tris = mTris;
        if (Status s = stageSetup(parts.views[0], *grid, mThreads, tris); !s) return s;
        lap("setup");
        if (Status s = stageCoarse(tris, grid->grid, mThreads, mDynamicEntries, parts.frameIndex[0].data(), parts.triangles); !s)
            return s;
        lap("coarse");
        mDynamicMap.grid = grid->grid;
        if (Status s = finish(mDynamicEntries, mDynamicMap, lap, &mDynamicKeys); !s) return s;
        Brickmap& map = mNext;
        map.grid = grid->grid;
        stageMerge(mStatic.map, mStatic.keys, mDynamicMap, mDynamicKeys, mThreads, map);
        lap("merge");
        // The records in frame order: each run of static or dynamic triangles copied from its part.
        map.triangles.resize(parts.triangles);
        std::vector<FrameParts::Run> pieces;  // the runs cut into pieces of 2^16 records, copied in parallel
        for (const FrameParts::Run& r : parts.runs)
            for (std::uint64_t k = 0; k < r.count; k += 65536)
                pieces.push_back({r.isStatic, r.first + k, std::min<std::uint64_t>(65536, r.count - k), r.partFirst + k});
        detail::parallelBlocks(pieces.size(), std::min<std::size_t>(pieces.size(), 64), mThreads, [&](std::size_t lo, std::size_t hi, std::size_t) {
            for (std::size_t p = lo; p < hi; ++p) {
                const FrameParts::Run& r = pieces[p];
                const std::vector<TriRecord>& from = r.isStatic ? mStatic.tris.records : tris.records;
                std::copy_n(from.begin() + std::ptrdiff_t(r.partFirst), r.count, map.triangles.begin() + std::ptrdiff_t(r.first));
            }
        });
        lap("records");
        publish(st, parts.triangles, mStatic.tris.rejected + tris.rejected, mStatic.tris.clipped + tris.clipped,
                mStatic.entries.outside + mDynamicEntries.outside, start);
        return Status::ok();
    }

    Status finish(const CoarseEntries& entries, Brickmap& map, Laps& lap, std::vector<std::uint64_t>* keys = nullptr) {
        stageBricks(entries, map, keys);
        lap("bricks");
        if (Status s = stageFine(entries, mThreads, map); !s) return s;
        lap("fine");
        return Status::ok();
    }

    void publish(BuildStats& st, std::uint64_t input, std::uint64_t rejected, std::uint64_t clipped, std::uint64_t outside,
                 clock::time_point start) {
        const Brickmap& map = mNext;
        st.inputTriangles = input;
        st.acceptedTriangles = input - rejected;
        st.rejectedTriangles = rejected;
        st.clippedTriangles = clipped;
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
    }

    unsigned mThreads;
    Brickmap mResult, mNext;
    FrameTriangles mTris;
    CoarseEntries mEntries;
    // The static layer (MeshView::staticRevision) and the frame's dynamic part.
    StaticLayer mStatic;
    FrameParts mParts;
    CoarseEntries mDynamicEntries;
    Brickmap mDynamicMap;
    std::vector<std::uint64_t> mDynamicKeys;
    BuildStats mStats;
};
}  // namespace

std::unique_ptr<Builder> createCpuBuilder(const BuilderDesc& d) { return std::make_unique<CpuBuilder>(d); }

}  // namespace bvx::cpu
