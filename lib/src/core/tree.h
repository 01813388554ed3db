// The sparse top level (brickvox_layout.h: TreeNode) built from the bricks' keys.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "brickvox/layout.h"

namespace bvx::detail {

// The tree over bricks with keys `brickKeys` (strictly increasing; brick b has key brickKeys[b]),
// bottom-up, one pass over the bricks per level (as shaders/tree.comp): a level-k node starts at
// each brick whose key >> 6k differs from the previous brick's; its child is the level-(k-1) node
// (k = 1: the brick) of its first brick, its mask the level-k digits of its bricks.
// Level L goes to the dense top (topNodes, one node per top cell), levels 1 .. L - 1 to `nodes`.
void buildTree(const GridDesc& grid, std::span<const std::uint64_t> brickKeys, std::vector<TreeNode>& topNodes,
               std::vector<TreeNode>& nodes);

}  // namespace bvx::detail
