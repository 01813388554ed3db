#include "cpu/stages.h"

namespace bvx::cpu {

void stageBricks(Brickmap& out) {
    const std::uint64_t cells = out.cellTriBegin.size() - 1;
    out.cellBrick.assign(cells, kEmpty);
    out.brickCell.clear();
    for (std::uint64_t c = 0; c < cells; ++c)
        if (out.cellTriBegin[c + 1] > out.cellTriBegin[c]) {
            out.cellBrick[c] = std::uint32_t(out.brickCell.size());
            out.brickCell.push_back(std::uint32_t(c));
        }
}

}  // namespace bvx::cpu
