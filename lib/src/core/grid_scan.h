// The frame's bounds and edge histogram in one parallel pass (the CPU builder's grid resolution).
#pragma once
#include <span>
#include <string>

#include "brickvox/grid.h"

namespace bvx::detail {

// The bounds of the frame's finite triangles and, when `edges` is not null, their edge histogram,
// on `threads` threads; the result does not depend on the split (min/max and counts).
// computeBounds, edgeHistogram and autoGrid(meshes, ...) are this pass on one thread.
void scanFrame(std::span<const MeshView> meshes, unsigned threads, Bounds& bounds, EdgeHistogram* edges);

// The snap's range along an axis for errors, on both backends: "the snap's range: at most N cells,
// 4N sub-cells, N * cellSize units at cell size cellSize" (N: 16384 for an exact snap, else 512).
std::string snapRangeText(float cellSize, bool exact);

}  // namespace bvx::detail
