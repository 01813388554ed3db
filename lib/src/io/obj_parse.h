// Tokens of OBJ lines, shared by the mesh loader (io/obj.cpp) and the subdivision cage loader
// (subdiv/subdiv_obj.cpp).
#pragma once
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "brickvox/status.h"

namespace bvx::detail::obj {

// Thrown inside the OBJ readers only; each turns it into a Status naming file and line.
struct LineError {
    std::string message;
    ErrorCode code = ErrorCode::ParseError;
};

inline std::vector<std::string_view> splitWords(std::string_view s) {
    std::vector<std::string_view> words;
    std::size_t i = 0;
    while (i < s.size()) {
        while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
        std::size_t j = i;
        while (j < s.size() && s[j] != ' ' && s[j] != '\t') ++j;
        if (j > i) words.push_back(s.substr(i, j - i));
        i = j;
    }
    return words;
}

// The words of one line, without its comment (from '#') and a trailing CR.
inline std::vector<std::string_view> lineWords(std::string_view line) {
    if (auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return splitWords(line);
}

inline float parseFloat(std::string_view w) {
    std::string_view s = w;
    if (!s.empty() && s[0] == '+') s.remove_prefix(1);  // from_chars rejects a leading '+'
    float v = 0.0f;
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec == std::errc::result_out_of_range && end == s.data() + s.size())
        throw LineError{"number '" + std::string(w) + "' is out of float range"};
    if (s.empty() || ec != std::errc() || end != s.data() + s.size())
        throw LineError{"cannot parse number '" + std::string(w) + "'"};
    if (!std::isfinite(v)) throw LineError{"non-finite number '" + std::string(w) + "'"};
    return v;
}

// One `a`, `a/b`, `a//c` or `a/b/c` reference: only the position index matters here, but the
// others must still be integers (or empty) for the line to be well-formed.
inline std::uint32_t parseVertexRef(std::string_view w, std::size_t vertexCount) {
    long long idx[3] = {0, 0, 0};
    std::size_t part = 0, start = 0;
    for (std::size_t i = 0; i <= w.size(); ++i) {
        if (i < w.size() && w[i] != '/') continue;
        if (part >= 3) throw LineError{"bad face vertex '" + std::string(w) + "'"};
        std::string_view s = w.substr(start, i - start);
        if (!s.empty()) {
            auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), idx[part]);
            if (ec != std::errc() || end != s.data() + s.size())
                throw LineError{"cannot parse face index '" + std::string(w) + "'"};
        } else if (part == 0) {
            throw LineError{"face vertex '" + std::string(w) + "' has no position index"};
        }
        ++part;
        start = i + 1;
    }
    long long v = idx[0];
    if (v == 0) throw LineError{"face index 0 (OBJ indices start at 1)"};
    long long resolved = v > 0 ? v - 1 : (long long)vertexCount + v;  // negative: relative to the end
    if (resolved < 0 || resolved >= (long long)vertexCount)
        throw LineError{"face index " + std::to_string(v) + " out of range (" + std::to_string(vertexCount) +
                        " vertices so far)"};
    return std::uint32_t(resolved);
}

}  // namespace bvx::detail::obj
