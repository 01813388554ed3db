#include "core/tree.h"
#include "cpu/stages.h"

namespace bvx::cpu {

void stageBricks(CoarseEntries& entries, Brickmap& out) {
    const GridDesc& g = out.grid;
    const std::uint32_t levels = layout::bvxTreeLevels(g.dims);
    const std::size_t n = entries.keys.size();
    // Bricks: one per run of equal keys.
    std::vector<std::uint32_t> brickKey;
    out.brickCell.clear();
    out.cellTriBegin.clear();
    for (std::size_t e = 0; e < n; ++e)
        if (e == 0 || entries.keys[e] != entries.keys[e - 1]) {
            const layout::uvec3 c = layout::bvxKeyCell(entries.keys[e], g.dims, levels);
            brickKey.push_back(entries.keys[e]);
            out.brickCell.push_back(std::uint32_t(cellIndex64(g, c.x, c.y, c.z)));
            out.cellTriBegin.push_back(std::uint32_t(e));
        }
    out.cellTriBegin.push_back(std::uint32_t(n));
    out.cellTris = std::move(entries.tris);
    std::vector<std::uint32_t>().swap(entries.keys);

    detail::buildTree(g, brickKey, out.topNodes, out.nodes);
}

}  // namespace bvx::cpu
