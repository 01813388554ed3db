// Wavefront OBJ loader: positions and faces only, one mesh per file.
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <new>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "brickvox/io.h"
#include "io/obj_parse.h"
#include "io/file_open.h"

namespace bvx {
namespace {

using namespace detail::obj;

Result<Scene> loadObjImpl(const std::string& path) {
    namespace fs = std::filesystem;
    std::ifstream in;
    if (Status s = detail::openRegularFile(path, in); !s) return s;

    Mesh mesh;
    mesh.name = fs::path(path).stem().string();
    Scene scene;
    scene.source = path;
    std::set<std::string> ignored;  // unknown keywords, warned about once each
    std::size_t skippedLines = 0, skippedPoints = 0;
    std::vector<std::uint32_t> face;
    std::string line;
    std::size_t lineNo = 0;
    while (std::getline(in, line)) {
        ++lineNo;
        try {
            std::vector<std::string_view> w = lineWords(line);
            if (w.empty()) continue;
            std::string_view key = w[0];
            if (key == "v") {
                if (w.size() < 4) throw LineError{"vertex needs 3 coordinates"};
                // A 4th value (w) or vertex colours may follow; they do not affect positions.
                for (std::size_t i = 4; i < w.size(); ++i) parseFloat(w[i]);
                mesh.positions.emplace_back(parseFloat(w[1]), parseFloat(w[2]), parseFloat(w[3]));
            } else if (key == "f") {
                if (w.size() < 4)
                    throw LineError{"face has " + std::to_string(w.size() - 1) + " vertices, needs at least 3"};
                face.clear();
                for (std::size_t i = 1; i < w.size(); ++i) face.push_back(parseVertexRef(w[i], mesh.positions.size()));
                for (std::size_t i = 1; i + 1 < face.size(); ++i)  // fan: fine for the convex cages here
                    mesh.indices.insert(mesh.indices.end(), {face[0], face[i], face[i + 1]});
            } else if (key == "l") {
                ++skippedLines;
            } else if (key == "p") {
                ++skippedPoints;
            } else if (key == "vt" || key == "vn" || key == "vp" || key == "t" || key == "s" || key == "o" ||
                       key == "g" || key == "usemtl" || key == "mtllib") {
                // Attributes, groups, materials and OpenSubdiv tags do not change the geometry.
            } else {
                ignored.insert(std::string(key));
            }
        } catch (const LineError& e) {
            return Status(ErrorCode::ParseError, path + ":" + std::to_string(lineNo) + ": " + e.message);
        }
    }
    if (in.bad()) return Status(ErrorCode::IoError, path + ": read failed");
    if (skippedLines) scene.warnings.push_back(path + ": " + std::to_string(skippedLines) + " 'l' line elements skipped");
    if (skippedPoints) scene.warnings.push_back(path + ": " + std::to_string(skippedPoints) + " 'p' point elements skipped");
    for (const std::string& k : ignored) scene.warnings.push_back(path + ": unknown keyword '" + k + "' ignored");
    if (mesh.indices.empty())
        scene.warnings.push_back(path + ": no faces");
    else
        scene.meshes.push_back(std::move(mesh));
    return scene;
}

}  // namespace

Result<Scene> loadObj(const std::string& path) {
    try {
        return loadObjImpl(path);
    } catch (const std::bad_alloc&) {
        return Status(ErrorCode::OutOfMemory, path + ": out of memory while loading");
    } catch (const std::exception& e) {
        return Status(ErrorCode::ParseError, path + ": " + e.what());
    }
}

}  // namespace bvx
