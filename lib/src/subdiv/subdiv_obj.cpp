// OBJ subdivision cages with OpenSubdiv's `t` tags (regression-shape dialect).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <new>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "brickvox/subdivision.h"
#include "io/obj_parse.h"
#include "io/file_open.h"

namespace bvx {
namespace {

// Thrown inside this file only; turned into a Status naming file and line.
using namespace detail::obj;

long long parseInt(std::string_view w, const char* what) {
    long long v = 0;
    auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
    if (w.empty() || ec != std::errc() || end != w.data() + w.size())
        throw LineError{std::string("cannot parse ") + what + " '" + std::string(w) + "'"};
    return v;
}

float parseSharpness(std::string_view w) {
    float s = parseFloat(w);
    if (s < 0.0f) throw LineError{"negative sharpness " + std::string(w)};
    return s;
}

// A parsed `t` line: name, int/float/string arguments.
struct Tag {
    std::string_view name;
    std::vector<long long> ints;
    std::vector<std::string_view> floats, strings;
};

Tag parseTag(const std::vector<std::string_view>& w) {
    if (w.size() < 3) throw LineError{"tag needs a name and nInts/nFloats/nStrings counts"};
    Tag t;
    t.name = w[1];
    long long counts[3];
    std::string_view c = w[2];
    for (int i = 0; i < 3; ++i) {
        std::size_t slash = i < 2 ? c.find('/') : c.size();
        if (slash == std::string_view::npos)
            throw LineError{"tag '" + std::string(t.name) + "': counts '" + std::string(w[2]) + "' are not nInts/nFloats/nStrings"};
        counts[i] = parseInt(c.substr(0, slash), "tag count");
        if (counts[i] < 0) throw LineError{"tag '" + std::string(t.name) + "': negative count in '" + std::string(w[2]) + "'"};
        c = slash < c.size() ? c.substr(slash + 1) : std::string_view();
    }
    // Each count is checked against the line first, so that the sum cannot overflow (counts come
    // from the file: 9223372036854775807/1/0 overflowed `3 + counts...`).
    const unsigned long long args = w.size() - 3;
    const bool fits = (unsigned long long)counts[0] <= args && (unsigned long long)counts[1] <= args &&
                      (unsigned long long)counts[2] <= args;
    const unsigned long long needed = fits ? (unsigned long long)(counts[0] + counts[1] + counts[2]) : 0;
    if (!fits || needed != args)
        throw LineError{"tag '" + std::string(t.name) + "' " + std::string(w[2]) + " needs " +
                        (fits ? std::to_string(needed) : "more than " + std::to_string(args)) + " arguments, has " +
                        std::to_string(args)};
    std::size_t k = 3;
    for (long long i = 0; i < counts[0]; ++i) t.ints.push_back(parseInt(w[k++], "tag integer"));
    for (long long i = 0; i < counts[1]; ++i) t.floats.push_back(w[k++]);
    for (long long i = 0; i < counts[2]; ++i) t.strings.push_back(w[k++]);
    return t;
}

void expectCounts(const Tag& t, std::size_t ints, std::size_t floats, std::size_t strings) {
    if (t.ints.size() != ints || t.floats.size() != floats || t.strings.size() != strings)
        throw LineError{"tag '" + std::string(t.name) + "' takes " + std::to_string(ints) + "/" + std::to_string(floats) +
                        "/" + std::to_string(strings) + " arguments, has " + std::to_string(t.ints.size()) + "/" +
                        std::to_string(t.floats.size()) + "/" + std::to_string(t.strings.size())};
}

int vertexArg(long long v) {
    if (v < 0 || v > 0x7fffffff) throw LineError{"vertex " + std::to_string(v) + " out of range"};
    return int(v);
}

// Creases and corners wait for the end of the file (vertices may follow); lines kept for errors.
struct Pending {
    std::vector<std::size_t> creaseLines, cornerLines;
};

void applyTag(const Tag& t, SubdivCage& cage, Pending& pending, std::size_t lineNo, const std::string& where) {
    const std::string name(t.name);
    if (name == "crease") {
        // Vertex pairs as in OpenSubdiv's regression shapes (not a RenderMan edge chain).
        if (t.ints.size() < 2 || t.ints.size() % 2 || !t.strings.empty() ||
            (t.floats.size() != 1 && t.floats.size() != t.ints.size() / 2))
            throw LineError{"tag 'crease' takes vertex pairs and 1 sharpness or 1 per pair (has " +
                            std::to_string(t.ints.size()) + "/" + std::to_string(t.floats.size()) + "/" +
                            std::to_string(t.strings.size()) + ")"};
        for (std::size_t j = 0; j < t.ints.size(); j += 2) {
            float s = parseSharpness(t.floats.size() == 1 ? t.floats[0] : t.floats[j / 2]);
            cage.creases.push_back({vertexArg(t.ints[j]), vertexArg(t.ints[j + 1]), s});
            pending.creaseLines.push_back(lineNo);
        }
    } else if (name == "corner") {
        if (t.ints.empty() || !t.strings.empty() || (t.floats.size() != 1 && t.floats.size() != t.ints.size()))
            throw LineError{"tag 'corner' takes vertices and 1 sharpness or 1 per vertex"};
        for (std::size_t j = 0; j < t.ints.size(); ++j) {
            float s = parseSharpness(t.floats.size() == 1 ? t.floats[0] : t.floats[j]);
            cage.corners.push_back({vertexArg(t.ints[j]), s});
            pending.cornerLines.push_back(lineNo);
        }
    } else if (name == "interpolateboundary") {
        expectCounts(t, 1, 0, 0);
        switch (t.ints[0]) {
            case 0: cage.boundary = SubdivBoundary::None; break;
            case 1: cage.boundary = SubdivBoundary::EdgeAndCorner; break;
            case 2: cage.boundary = SubdivBoundary::EdgeOnly; break;
            default: throw LineError{"interpolateboundary " + std::to_string(t.ints[0]) + " is not 0, 1 or 2"};
        }
    } else if (name == "creasemethod") {
        expectCounts(t, 0, 0, 1);
        if (t.strings[0] == "normal") cage.creasing = SubdivCreasing::Uniform;
        else if (t.strings[0] == "chaikin") cage.creasing = SubdivCreasing::Chaikin;
        else throw LineError{"creasemethod '" + std::string(t.strings[0]) + "' is not normal or chaikin"};
    } else if (name == "smoothtriangles") {
        expectCounts(t, 0, 0, 1);
        if (t.strings[0] != "catmark" && t.strings[0] != "smooth")
            throw LineError{"smoothtriangles '" + std::string(t.strings[0]) + "' is not catmark or smooth"};
        if (cage.scheme == SubdivScheme::CatmullClark) cage.smoothTriangles = t.strings[0] == "smooth";
        else cage.warnings.push_back(where + ": smoothtriangles ignored (Catmull-Clark only)");
    } else if (name == "facevaryinginterpolateboundary" || name == "facevaryingpropagatecorners") {
        cage.warnings.push_back(where + ": tag '" + name + "' ignored (no face-varying data)");
    } else if (name == "hole") {
        throw LineError{"tag 'hole' is not supported", ErrorCode::Unsupported};
    } else {
        throw LineError{"unknown tag '" + name + "'"};
    }
}

// Crease and corner tags against the whole file's vertices and faces.
Status checkTags(const SubdivCage& cage, const Pending& pending, const std::string& path) {
    auto at = [&](std::size_t line) { return path + ":" + std::to_string(line) + ": "; };
    const int n = int(cage.points.size());
    std::set<std::pair<int, int>> edges;
    for (std::size_t f = 0, k = 0; f < cage.faceVertexCounts.size(); ++f) {
        const int c = cage.faceVertexCounts[f];
        for (int i = 0; i < c; ++i) {
            int a = cage.faceVertexIndices[k + i], b = cage.faceVertexIndices[k + (i + 1) % c];
            edges.insert({std::min(a, b), std::max(a, b)});
        }
        k += std::size_t(c);
    }
    for (std::size_t i = 0; i < cage.creases.size(); ++i) {
        const SubdivCrease& e = cage.creases[i];
        for (int v : {e.v0, e.v1})
            if (v >= n)
                return Status(ErrorCode::ParseError, at(pending.creaseLines[i]) + "crease vertex " + std::to_string(v) +
                                                         " out of range (" + std::to_string(n) + " vertices)");
        if (!edges.count({std::min(e.v0, e.v1), std::max(e.v0, e.v1)}))
            return Status(ErrorCode::ParseError, at(pending.creaseLines[i]) + "crease " + std::to_string(e.v0) + "-" +
                                                     std::to_string(e.v1) + " is not an edge of the cage");
    }
    for (std::size_t i = 0; i < cage.corners.size(); ++i)
        if (cage.corners[i].vertex >= n)
            return Status(ErrorCode::ParseError, at(pending.cornerLines[i]) + "corner vertex " +
                                                     std::to_string(cage.corners[i].vertex) + " out of range (" +
                                                     std::to_string(n) + " vertices)");
    return Status::ok();
}

Result<SubdivCage> loadImpl(const std::string& path, SubdivScheme scheme) {
    std::ifstream in;
    if (Status s = detail::openRegularFile(path, in); !s) return s;

    SubdivCage cage;
    cage.scheme = scheme;
    Pending pending;
    std::set<std::string> ignored;
    std::string line;
    std::size_t lineNo = 0;
    while (std::getline(in, line)) {
        ++lineNo;
        const std::string where = path + ":" + std::to_string(lineNo);
        try {
            std::vector<std::string_view> w = lineWords(line);
            if (w.empty()) continue;
            std::string_view key = w[0];
            if (key == "v") {
                if (w.size() < 4) throw LineError{"vertex needs 3 coordinates"};
                for (std::size_t i = 4; i < w.size(); ++i) parseFloat(w[i]);  // w / colours: checked, unused
                cage.points.emplace_back(parseFloat(w[1]), parseFloat(w[2]), parseFloat(w[3]));
            } else if (key == "f") {
                if (w.size() < 4)
                    throw LineError{"face has " + std::to_string(w.size() - 1) + " vertices, needs at least 3"};
                for (std::size_t i = 1; i < w.size(); ++i)
                    cage.faceVertexIndices.push_back(int(parseVertexRef(w[i], cage.points.size())));
                cage.faceVertexCounts.push_back(int(w.size() - 1));
            } else if (key == "t") {
                applyTag(parseTag(w), cage, pending, lineNo, where);
            } else if (key == "vt" || key == "vn" || key == "vp" || key == "s" || key == "o" || key == "g" ||
                       key == "usemtl" || key == "mtllib") {
                // Attributes, groups and materials do not change the surface.
            } else {
                ignored.insert(std::string(key));
            }
        } catch (const LineError& e) {
            return Status(e.code, where + ": " + e.message);
        }
    }
    if (in.bad()) return Status(ErrorCode::IoError, path + ": read failed");
    if (cage.faceVertexCounts.empty()) return Status(ErrorCode::ParseError, path + ": no faces");
    if (Status s = checkTags(cage, pending, path); !s) return s;
    for (const std::string& k : ignored) cage.warnings.push_back(path + ": keyword '" + k + "' ignored");
    return cage;
}

}  // namespace

Result<SubdivCage> loadSubdivObj(const std::string& path, SubdivScheme scheme) {
    try {
        return loadImpl(path, scheme);
    } catch (const std::bad_alloc&) {
        return Status(ErrorCode::OutOfMemory, path + ": out of memory while loading");
    } catch (const std::exception& e) {
        return Status(ErrorCode::ParseError, path + ": " + e.what());
    }
}

std::optional<SubdivScheme> subdivSchemeFromFileName(const std::string& path) {
    const std::string stem = std::filesystem::path(path).stem().string();
    auto starts = [&](const char* p) { return stem.rfind(p, 0) == 0; };
    if (starts("catmark")) return SubdivScheme::CatmullClark;
    if (starts("loop")) return SubdivScheme::Loop;
    if (starts("bilinear")) return SubdivScheme::Bilinear;
    return std::nullopt;
}

}  // namespace bvx
