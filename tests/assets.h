// Locating ../shared/assets from tests. Under CI=true a missing asset is a failure, never a skip.
#pragma once
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace bvxtest {

inline std::filesystem::path assetDir() {
    const char* env = std::getenv("BRICKVOX_ASSETS");
    return env && *env ? std::filesystem::path(env) : std::filesystem::path(BRICKVOX_ASSETS);
}

inline bool inCI() {
    const char* ci = std::getenv("CI");
    return ci && std::string(ci) == "true";
}

// Full path of an asset relative to the assets folder, e.g. "gltf/Box/Box.glb".
inline std::string asset(const std::string& rel) { return (assetDir() / rel).string(); }

// A gtest parameter name for a model path: every non-alphanumeric character becomes '_'
// (INSTANTIATE_TEST_SUITE_P(..., ValuesIn(kAllModels), bvxtest::modelParamName)).
inline std::string modelParamName(const ::testing::TestParamInfo<const char*>& info) {
    std::string n = info.param;
    for (char& c : n)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return n;
}

}  // namespace bvxtest

// Use at the top of a test: fails under CI=true, skips elsewhere, when the asset is missing.
#define BVX_REQUIRE_ASSET(path)                                                        \
    do {                                                                               \
        if (!std::filesystem::exists(path)) {                                          \
            if (bvxtest::inCI()) FAIL() << "missing test asset (CI=true): " << (path); \
            GTEST_SKIP() << "missing test asset: " << (path);                          \
        }                                                                              \
    } while (0)

// The models every occupancy test runs on: all glTF files and OBJ cages under the assets folder.
inline const char* const kAllModels[] = {
    "gltf/Box/Box.glb",
    "gltf/BoxAnimated/BoxAnimated.glb",
    "gltf/CesiumMan/CesiumMan.glb",
    "gltf/RiggedFigure/RiggedFigure.glb",
    "gltf/RiggedSimple/RiggedSimple.glb",
    "gltf/SimpleSkin/SimpleSkin.gltf",
    "gltf/Suzanne/Suzanne.gltf",
    "opensubdiv/bilinear_cube.obj",
    "opensubdiv/catmark_cube.obj",
    "opensubdiv/catmark_cube_creases0.obj",
    "opensubdiv/catmark_helmet.obj",
    "opensubdiv/catmark_pawn.obj",
    "opensubdiv/catmark_pyramid.obj",
    "opensubdiv/catmark_torus.obj",
    "opensubdiv/loop_cube.obj",
    "opensubdiv/loop_icosahedron.obj",
};
