// The SCENE argument of the tools: a .gltf/.glb/.obj file, `stadium` or `town` (bvx::loadStadiumScene,
// bvx::loadTownScene on the shared assets: $BRICKVOX_ASSETS, else ../shared/assets).
#pragma once
#include <cstdlib>
#include <string>

#include <brickvox/io.h>

#include "input_limits.h"

namespace bvxtool {

inline bvx::Result<bvx::Scene> loadSceneArgument(const std::string& arg) {
    if (arg == "stadium" || arg == "town") {
        const char* env = std::getenv("BRICKVOX_ASSETS");
        const std::string assets = env && *env ? env : "../shared/assets";
        return arg == "town" ? bvx::loadTownScene(assets) : bvx::loadStadiumScene(assets);
    }
    if (std::string e = checkInputFile(arg); !e.empty()) return bvx::Status(bvx::ErrorCode::InvalidArgument, e);
    return bvx::loadScene(arg);
}

}  // namespace bvxtool
