// OBJ mesh loader on arbitrary bytes (written to a per-process temporary file: it reads a path).
#include <cstddef>
#include <cstdint>

#include "brickvox/io.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static bvxfuzz::TempFile file(".obj");
    const std::string& path = file.write(data, size);
    bvx::Result<bvx::Scene> scene = bvx::loadObj(path);
    if (!scene) {
        bvxfuzz::checkError(scene.status(), path);
        return 0;
    }
    BVX_FUZZ_CHECK(scene->meshes.size() <= 1, "one mesh per file");
    for (const bvx::Mesh& m : scene->meshes) {
        bvxfuzz::checkMesh(m);
        BVX_FUZZ_CHECK(!m.indices.empty(), "a mesh without faces is a warning, not a mesh");
    }
    return 0;
}
