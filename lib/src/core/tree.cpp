#include "core/tree.h"

#include <bit>
#include <string>

#include "brickvox/brickmap.h"
#include "brickvox/grid.h"

namespace bvx {

namespace detail {

void buildTree(const GridDesc& g, std::span<const std::uint32_t> brickKeys, std::vector<std::uint32_t>& topNodes,
               std::vector<TreeNode>& nodes) {
    const std::uint32_t levels = layout::bvxTreeLevels(g.dims);
    const std::size_t bricks = brickKeys.size();
    nodes.clear();
    std::vector<std::uint32_t> below(bricks), here(bricks);
    for (std::size_t b = 0; b < bricks; ++b) below[b] = std::uint32_t(b);
    for (std::uint32_t k = 1; k <= levels; ++k) {
        for (std::size_t b = 0; b < bricks; ++b) {
            const std::uint32_t key = brickKeys[b];
            if (b == 0 || key >> 6 * k != brickKeys[b - 1] >> 6 * k) {
                here[b] = std::uint32_t(nodes.size());
                nodes.push_back({0, 0, below[b]});
            } else {
                here[b] = here[b - 1];
            }
            const std::uint32_t digit = key >> 6 * (k - 1) & 63;
            TreeNode& node = nodes[here[b]];
            (digit < 32 ? node.maskLo : node.maskHi) |= 1u << (digit & 31);
        }
        below.swap(here);
    }
    const layout::uvec3 top = layout::bvxTopDims(g.dims, levels);
    topNodes.assign(std::size_t(top.x) * top.y * top.z, kEmpty);
    for (std::size_t b = 0; b < bricks; ++b) topNodes[brickKeys[b] >> 6 * levels] = below[b];
}

}  // namespace detail

namespace {
Status bad(const std::string& s) { return Status(ErrorCode::InvalidArgument, "brickmap: " + s); }
layout::uvec3 cellOf(const GridDesc& g, std::uint64_t c) {
    return layout::uvec3(std::uint32_t(c % g.dims.x), std::uint32_t(c / g.dims.x % g.dims.y), std::uint32_t(c / (std::uint64_t(g.dims.x) * g.dims.y)));
}
}  // namespace

Status buildTopLevel(Brickmap& map) {
    if (Status s = validateGrid(map.grid); !s) return s;
    const GridDesc& g = map.grid;
    const std::uint32_t levels = layout::bvxTreeLevels(g.dims);
    std::vector<std::uint32_t> keys(map.brickCell.size());
    for (std::size_t b = 0; b < keys.size(); ++b) {
        if (map.brickCell[b] >= cellCount(g))
            return bad("brick " + std::to_string(b) + " names cell " + std::to_string(map.brickCell[b]) + " (out of range)");
        keys[b] = layout::bvxCellKey(cellOf(g, map.brickCell[b]), g.dims, levels);
        if (b > 0 && keys[b] <= keys[b - 1])
            return bad("brick " + std::to_string(b) + " (cell " + std::to_string(map.brickCell[b]) + ") is not in key order");
    }
    detail::buildTree(g, keys, map.topNodes, map.nodes);
    return Status::ok();
}

Status checkTopLevel(const Brickmap& map) {
    if (Status s = validateGrid(map.grid); !s) return s;
    const GridDesc& g = map.grid;
    const std::uint32_t levels = layout::bvxTreeLevels(g.dims);
    const layout::uvec3 top = layout::bvxTopDims(g.dims, levels);
    if (map.topNodes.size() != std::size_t(top.x) * top.y * top.z)
        return bad("topNodes has " + std::to_string(map.topNodes.size()) + " entries, the grid's top level " +
                   std::to_string(std::size_t(top.x) * top.y * top.z));
    // Every node reached once, children in range (a node reached twice would be shared).
    const std::size_t bricks = map.brickCell.size();
    std::vector<std::uint8_t> seen(map.nodes.size(), 0);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> stack;  // node, level
    for (std::uint32_t n : map.topNodes)
        if (n != kEmpty) stack.push_back({n, levels});
    while (!stack.empty()) {
        auto [n, k] = stack.back();
        stack.pop_back();
        if (n >= map.nodes.size()) return bad("node index " + std::to_string(n) + " out of range (" + std::to_string(map.nodes.size()) + " nodes)");
        if (seen[n]) return bad("node " + std::to_string(n) + " is reached twice");
        seen[n] = 1;
        const TreeNode& node = map.nodes[n];
        const std::uint32_t count = std::uint32_t(std::popcount(node.maskLo) + std::popcount(node.maskHi));
        const std::size_t limit = k == 1 ? bricks : map.nodes.size();
        if (std::uint64_t(node.child) + count > limit)
            return bad("node " + std::to_string(n) + ": children " + std::to_string(node.child) + ".." +
                       std::to_string(std::uint64_t(node.child) + count) + " out of range");
        if (k > 1)
            for (std::uint32_t i = 0; i < count; ++i) stack.push_back({node.child + i, k - 1});
    }
    for (std::size_t b = 0; b < bricks; ++b) {
        const std::uint32_t c = map.brickCell[b];
        if (c >= cellCount(g)) return bad("brick " + std::to_string(b) + " names cell " + std::to_string(c) + " (out of range)");
        const layout::uvec3 cc = cellOf(g, c);
        if (map.findBrick(cc.x, cc.y, cc.z) != b)
            return bad("brick " + std::to_string(b) + " names cell " + std::to_string(c) + " whose tree entry is not this brick");
    }
    return Status::ok();
}

}  // namespace bvx
