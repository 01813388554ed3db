// The CPU builder's static layer: the frame's static meshes (MeshView::staticRevision != 0) built
// once into a brickmap of their own, kept while they and the frame's grid stay the same. Each frame
// then builds only the dynamic meshes (into a second map, their triangles numbered as in the
// frame) and merges the two maps brick by brick (stageMerge): runs of bricks only one map has are
// copied, a brick both have gets its lists merged by triangle. The result is the full build's, bit
// for bit.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "brickvox/grid.h"
#include "brickvox/mesh.h"
#include "cpu/stages.h"

namespace bvx::cpu {

// The frame's meshes split into a static and a dynamic part, each with the frame index of its
// triangles, and the runs of frame triangles each part holds (in frame order).
struct FrameParts {
    struct Run {
        bool isStatic;
        std::uint64_t first, count;  // frame triangles [first, first + count); the part's from partFirst
        std::uint64_t partFirst;
    };
    std::vector<MeshView> views[2];           // [0] dynamic, [1] static
    std::vector<std::uint32_t> frameIndex[2]; // per part triangle: its frame index (indexPart)
    std::vector<Run> runs;
    std::uint64_t triangles = 0;
    // The views and runs (O(meshes)); frameIndex is left as it was. Precondition: the frame has
    // fewer than 2^32 triangles (checkMeshViews).
    void split(std::span<const MeshView> meshes);
    // frameIndex[part] from the runs (O(the part's triangles)).
    void indexPart(int part);
};

class StaticLayer {
public:
    // Whether `meshes`' static views, their places and the triangle counts before them are those
    // the layer was made from.
    bool sameMeshes(std::span<const MeshView> meshes) const;
    // Starts a layer for `meshes` (static part of `parts`): scans its bounds and, with `edges`, its
    // edge histogram (for the frame's grid); the entries follow with ensureEntries.
    void reset(std::span<const MeshView> meshes, const FrameParts& parts, unsigned threads, bool edges);
    // The static part set up and rasterized on `grid` (again only when the grid differs from the
    // last one's). Fails as the stages do; the layer is then empty.
    Status ensureEntries(const FrameParts& parts, const FrameGrid& grid, unsigned threads);

    Bounds bounds;
    EdgeHistogram edges;
    bool hasEdges = false;
    FrameTriangles tris;     // the static part's setup: its records (in part order) and counts
    CoarseEntries entries;   // its coarse stage's counts (the entries themselves are let go)
    Brickmap map;            // its bricks and lists (no `triangles`)
    std::vector<std::uint64_t> keys;  // its bricks' cell keys
    std::uint64_t builds = 0;  // times the entries were made (tests, statistics)

private:
    struct Key {
        bool isStatic;
        std::uint64_t triangles;
        MeshView view;  // static meshes only
    };
    std::vector<Key> mKeys;
    bool mEntriesValid = false;
    FrameGrid mGrid{};
};

// merge: the maps of two parts of one frame (bricks in key order with keys `ak`, `bk`; lists of frame
// triangle indices; the same grid) into `out`: bricks, lists and tree as the frame's full build
// makes them (out.triangles is left alone).
void stageMerge(const Brickmap& a, std::span<const std::uint64_t> ak, const Brickmap& b, std::span<const std::uint64_t> bk,
                unsigned threads, Brickmap& out);

}  // namespace bvx::cpu
