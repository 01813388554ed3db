#version 450
#extension GL_GOOGLE_include_directive : require
// Stage `bricks`, the tree over the bricks (brickvox_layout.h: TreeNode), every level at once: the
// twin of bvx::detail::buildTree (lib/src/core/tree.cpp). One thread per brick, indirect over
// FrameInfo::brickArgs; the brick's key is its first entry's. L = treeLevels(), B = the bricks.
// mode 0 `flags`: for each level k in 1 .. L - 1, treeFlags[(k - 1) * B + b] = 1 where a level-k
//   node starts (key >> 6k differs from the previous brick's), and node slot (k - 1) * B + b
//   cleared (a level has at most one node per brick, so the slots cover every node). The flags of
//   all levels, level-major, are one scan (FrameInfo::treeFlags elements) into treeScan: its
//   inclusive value - 1 is the node's index in `nodes` (level 1 first, each level in key order,
//   as on the CPU), its total the node count (FrameInfo::nodes).
// mode 1 `nodes`: brick b sets its level-k digit in the mask of its level-k node for every k; the
//   first brick of a node also writes the node's child, the brick itself (k = 1) or its level-(k-1)
//   node. The top level (k = L) goes to the dense topNodes (cleared by the host each frame).
// The workgroup size comes first: frame.glsl reads gl_WorkGroupSize.
layout(local_size_x = 64) in;
#include "frame.glsl"

uint64_t brickKey(uint b) { return entryKeyAt(cellTriBegin[b]); }

void main() {
    uint b = linearThread();
    uint levels = treeLevels();
    uint bricks = brickCount();
    if (b >= bricks) return;
    uint64_t key = brickKey(b);
    uint64_t prev = b == 0u ? 0ul : brickKey(b - 1u);
    if (pc.mode == 0u) {
        for (uint k = 1u; k < levels; ++k) {
            uint i = (k - 1u) * bricks + b;
            treeFlags[i] = b == 0u || (key >> (6u * k)) != (prev >> (6u * k)) ? 1u : 0u;
            if (i < pc.nodeCap) nodes[i] = TreeNode(0u, 0u, 0u);
        }
        return;
    }
    uint below = b;  // the child a node starting at this brick names: this brick, then its node
    for (uint k = 1u; k <= levels; ++k) {
        bool start = b == 0u || (key >> (6u * k)) != (prev >> (6u * k));
        uint digit = uint(key >> (6u * (k - 1u))) & 63u;
        if (k == levels) {  // the dense top
            uint t = uint(key >> (6u * levels));
            if (digit < 32u) atomicOr(topNodes[t].maskLo, 1u << digit);
            else atomicOr(topNodes[t].maskHi, 1u << (digit - 32u));
            if (start) topNodes[t].child = below;
            return;
        }
        uint i = (k - 1u) * bricks + b;
        uint n = treeScan[i] + treeFlags[i] - 1u;
        if (n < pc.nodeCap) {
            if (digit < 32u) atomicOr(nodes[n].maskLo, 1u << digit);
            else atomicOr(nodes[n].maskHi, 1u << (digit - 32u));
            if (start) nodes[n].child = below;
        }
        below = n;
    }
}
