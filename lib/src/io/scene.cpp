// Picks a loader by file extension.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

#include "brickvox/io.h"

namespace bvx {

Result<Scene> loadScene(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (ext != ".gltf" && ext != ".glb" && ext != ".obj")
        return Status(ErrorCode::Unsupported,
                      path + ": unsupported file extension '" + ext + "' (expected .gltf, .glb or .obj)");
    Result<Scene> r = ext == ".obj" ? loadObj(path) : loadGltf(path);
    if (r) r->source = path;
    return r;
}

}  // namespace bvx
