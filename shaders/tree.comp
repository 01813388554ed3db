#version 450
#extension GL_GOOGLE_include_directive : require
// Stage `bricks`, the tree over the bricks (brickvox_layout.h: TreeNode), bottom-up, one level per
// round: the twin of bvx::detail::buildTree (lib/src/core/tree.cpp). One thread per brick, indirect
// over FrameInfo::brickArgs; the brick's key is its first entry's. pc.mode = 2 * k + phase, k the
// level (levels past this frame's treeLevels() do nothing):
// phase 0 `flags`: runFlags[b] = 1 where a level-k node starts (key >> 6k differs from the previous
// brick's), scanned into runScan (total: FrameInfo::levelNodes); and this level's node slots cleared;
// phase 1 `nodes`: brick b lies in node n = FrameInfo::nodes (the lower levels' nodes) + its inclusive
// scan - 1: sets its level-k digit in n's mask; the first brick of n also writes n's child, the
// brick itself (k = 1) or its level-(k-1) node (brickNode[b], from the round before).
// brickNode[b] = n for the next round. The args pass then adds levelNodes to FrameInfo::nodes.
// The top level (k = L) goes to the dense topNodes instead (cleared by the host each frame): node
// key >> 6L, no flags to count (phase 0 writes runFlags = 0).
// The workgroup size comes first: frame.glsl reads gl_WorkGroupSize.
layout(local_size_x = 64) in;
#include "frame.glsl"

uint brickKey(uint b) { return entryKey[cellTriBegin[b]]; }

void main() {
    uint b = linearThread();
    uint k = pc.mode >> 1u;
    uint levels = treeLevels();
    if (b >= brickCount()) return;
    if (k > levels) {  // no such level this frame: nothing to count
        if ((pc.mode & 1u) == 0u) runFlags[b] = 0u;
        return;
    }
    uint key = brickKey(b);
    bool start = b == 0u || (key >> (6u * k)) != (brickKey(b - 1u) >> (6u * k));
    uint digit = (key >> (6u * (k - 1u))) & 63u;
    if (k == levels) {  // the dense top
        if ((pc.mode & 1u) == 0u) {
            runFlags[b] = 0u;
            return;
        }
        uint t = key >> (6u * levels);
        if (digit < 32u) atomicOr(topNodes[t].maskLo, 1u << digit);
        else atomicOr(topNodes[t].maskHi, 1u << (digit - 32u));
        if (start) topNodes[t].child = k == 1u ? b : brickNode[b];
        return;
    }
    if ((pc.mode & 1u) == 0u) {
        runFlags[b] = start ? 1u : 0u;
        uint slot = info.nodes + b;  // a level has at most one node per brick
        if (slot < pc.nodeCap) nodes[slot] = TreeNode(0u, 0u, 0u);
        return;
    }
    uint n = info.nodes + runScan[b] + runFlags[b] - 1u;
    uint below = k == 1u ? b : brickNode[b];
    brickNode[b] = n;
    if (n >= pc.nodeCap) return;
    if (digit < 32u) atomicOr(nodes[n].maskLo, 1u << digit);
    else atomicOr(nodes[n].maskHi, 1u << (digit - 32u));
    if (start) nodes[n].child = below;
}
