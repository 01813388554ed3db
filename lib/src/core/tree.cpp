#include "core/tree.h"

#include <bit>
#include <string>

#include "brickvox/brickmap.h"
#include "brickvox/grid.h"

namespace bvx {

namespace detail {

void buildTree(const GridDesc& g, std::span<const std::uint64_t> brickKeys, std::vector<TreeNode>& topNodes,
               std::vector<TreeNode>& nodes) {
    const std::uint32_t levels = layout::bvxTreeLevels(g.dims);
    const std::size_t bricks = brickKeys.size();
    const layout::uvec3 top = layout::bvxTopDims(g.dims, levels);
    nodes.clear();
    topNodes.assign(std::size_t(top.x) * top.y * top.z, TreeNode{0, 0, 0});
    std::vector<std::uint32_t> below(bricks), here(bricks);
    for (std::size_t b = 0; b < bricks; ++b) below[b] = std::uint32_t(b);
    for (std::uint32_t k = 1; k <= levels; ++k) {
        for (std::size_t b = 0; b < bricks; ++b) {
            const std::uint64_t key = brickKeys[b];
            const bool start = b == 0 || key >> 6 * k != brickKeys[b - 1] >> 6 * k;
            TreeNode* node;
            if (k == levels) {  // the dense top: the node of top cell key >> 6L
                node = &topNodes[key >> 6 * k];
                if (start) node->child = below[b];
            } else {
                if (start) {
                    here[b] = std::uint32_t(nodes.size());
                    nodes.push_back({0, 0, below[b]});
                } else {
                    here[b] = here[b - 1];
                }
                node = &nodes[here[b]];
            }
            const std::uint32_t digit = std::uint32_t(key >> 6 * (k - 1) & 63);
            (digit < 32 ? node->maskLo : node->maskHi) |= 1u << (digit & 31);
        }
        below.swap(here);
    }
}

}  // namespace detail

namespace {
Status bad(const std::string& s) { return Status(ErrorCode::InvalidArgument, "brickmap: " + s); }
}  // namespace

Status buildTopLevel(Brickmap& map) {
    if (Status s = validateGrid(map.grid); !s) return s;
    const GridDesc& g = map.grid;
    const std::uint32_t levels = layout::bvxTreeLevels(g.dims);
    std::vector<std::uint64_t> keys(map.brickCell.size());
    for (std::size_t b = 0; b < keys.size(); ++b) {
        if (map.brickCell[b] >= cellCount(g))
            return bad("brick " + std::to_string(b) + " names cell " + std::to_string(map.brickCell[b]) + " (out of range)");
        keys[b] = layout::bvxCellKey(cellCoord(g, map.brickCell[b]), g.dims, levels);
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
    std::vector<std::pair<const TreeNode*, std::uint32_t>> stack;  // node, level
    for (const TreeNode& t : map.topNodes) stack.push_back({&t, levels});
    while (!stack.empty()) {
        auto [node, k] = stack.back();
        stack.pop_back();
        const std::uint32_t count = std::uint32_t(std::popcount(node->maskLo) + std::popcount(node->maskHi));
        const std::size_t limit = k == 1 ? bricks : map.nodes.size();
        const std::string name = k == levels ? "top node " + std::to_string(node - map.topNodes.data())
                                             : "node " + std::to_string(node - map.nodes.data());
        if (std::uint64_t(node->child) + count > limit)
            return bad(name + ": children " + std::to_string(node->child) + ".." + std::to_string(std::uint64_t(node->child) + count) +
                       " out of range");
        if (k == 1) continue;
        for (std::uint32_t i = 0; i < count; ++i) {
            const std::uint32_t n = node->child + i;
            if (seen[n]) return bad("node " + std::to_string(n) + " is reached twice");
            seen[n] = 1;
            stack.push_back({&map.nodes[n], k - 1});
        }
    }
    for (std::size_t b = 0; b < bricks; ++b) {
        const std::uint64_t c = map.brickCell[b];
        if (c >= cellCount(g)) return bad("brick " + std::to_string(b) + " names cell " + std::to_string(c) + " (out of range)");
        const layout::uvec3 cc = cellCoord(g, c);
        if (map.findBrick(cc.x, cc.y, cc.z) != b)
            return bad("brick " + std::to_string(b) + " names cell " + std::to_string(c) + " whose tree entry is not this brick");
    }
    return Status::ok();
}

}  // namespace bvx
