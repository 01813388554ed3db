// The frame's bounds and edge histogram in one parallel pass (the CPU builder's grid resolution).
#pragma once
#include <span>

#include "brickvox/grid.h"

namespace bvx::detail {

// bounds = computeBounds(meshes) and, when `edges` is not null, *edges = edgeHistogram(meshes),
// equal to them bit for bit (min/max and counts do not depend on the split), on `threads` threads.
void scanFrame(std::span<const MeshView> meshes, unsigned threads, Bounds& bounds, EdgeHistogram* edges);

}  // namespace bvx::detail
