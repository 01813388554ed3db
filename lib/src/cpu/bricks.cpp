#include "core/tree.h"
#include "cpu/stages.h"

namespace bvx::cpu {

void stageBricks(const CoarseEntries& entries, Brickmap& out, std::vector<std::uint64_t>* keys) {
    const GridDesc& g = out.grid;
    const std::uint32_t levels = layout::bvxTreeLevels(g.dims);
    const std::vector<CoarseEntry>& e = entries.sorted;
    const std::size_t n = e.size();
    // Bricks: one per run of equal keys.
    std::vector<std::uint64_t> brickKey;
    out.brickCell.clear();
    out.cellTriBegin.clear();
    out.cellTris.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint64_t key = entries.key(e[i]);
        out.cellTris[i] = entries.tri(e[i]);
        if (i == 0 || key != entries.key(e[i - 1])) {
            const layout::uvec3 c = layout::bvxKeyCell(key, g.dims, levels);
            brickKey.push_back(key);
            out.brickCell.push_back(cellIndex64(g, c.x, c.y, c.z));
            out.cellTriBegin.push_back(std::uint32_t(i));
        }
    }
    out.cellTriBegin.push_back(std::uint32_t(n));

    detail::buildTree(g, brickKey, out.topNodes, out.nodes);
    if (keys) keys->swap(brickKey);
}

}  // namespace bvx::cpu
