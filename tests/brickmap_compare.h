// Comparing two brickmaps buffer by buffer, bit for bit (GPU = CPU tests).
#pragma once
#include <cstring>
#include <string>

#include "brickvox/brickmap.h"

namespace bvxtest {

// Empty when equal; else the first buffer that differs and where.
inline std::string firstDifference(const bvx::Brickmap& a, const bvx::Brickmap& b) {
    auto cmp = [](const auto& x, const auto& y, const char* name) -> std::string {
        if (x.size() != y.size()) return std::string(name) + ": size " + std::to_string(x.size()) + " vs " + std::to_string(y.size());
        for (size_t i = 0; i < x.size(); ++i)
            if (std::memcmp(&x[i], &y[i], sizeof x[i]) != 0) return std::string(name) + ": first difference at " + std::to_string(i);
        return {};
    };
    for (auto s : {cmp(a.topNodes, b.topNodes, "topNodes"), cmp(a.nodes, b.nodes, "nodes"), cmp(a.cellTriBegin, b.cellTriBegin, "cellTriBegin"),
                   cmp(a.cellTris, b.cellTris, "cellTris"), cmp(a.brickCell, b.brickCell, "brickCell"),
                   cmp(a.brickMask, b.brickMask, "brickMask"), cmp(a.brickSubBegin, b.brickSubBegin, "brickSubBegin"), cmp(a.subTriBegin, b.subTriBegin, "subTriBegin"),
                   cmp(a.brickTris, b.brickTris, "brickTris"), cmp(a.triangles, b.triangles, "triangles")})
        if (!s.empty()) return s;
    return {};
}

}  // namespace bvxtest
