// Shared by the fuzz targets: invariant checks that abort (so libFuzzer records the input) and a
// per-process temporary file for the loaders that read a path.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "brickvox/mesh.h"
#include "brickvox/status.h"

namespace bvxfuzz {

// A broken contract is a finding: print it and abort, which libFuzzer reports as a crash.
[[noreturn]] inline void fail(const std::string& what) {
    std::fprintf(stderr, "brickvox fuzz invariant violated: %s\n", what.c_str());
    std::abort();
}
#define BVX_FUZZ_CHECK(cond, what) \
    do {                           \
        if (!(cond)) ::bvxfuzz::fail(std::string(#cond) + ": " + (what)); \
    } while (0)

// An error must say something, and name the file it was about (loaders prefix the path).
inline void checkError(const bvx::Status& s, const std::string& name) {
    BVX_FUZZ_CHECK(!s.isOk(), "error status expected");
    BVX_FUZZ_CHECK(!s.message().empty(), "empty error message");
    BVX_FUZZ_CHECK(s.message().find(name) != std::string::npos, "error does not name " + name + ": " + s.message());
}

// The loaders' contract: 3 indices per triangle, each in range; finite positions.
inline void checkMesh(const bvx::Mesh& m) {
    BVX_FUZZ_CHECK(m.indices.size() % 3 == 0, m.name);
    for (std::uint32_t i : m.indices) BVX_FUZZ_CHECK(i < m.positions.size(), m.name + ": index " + std::to_string(i));
    for (const auto& p : m.positions)
        BVX_FUZZ_CHECK(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z), m.name + ": non-finite position");
}

// The input written to one file per process (the OBJ loaders read paths), rewritten every run.
class TempFile {
public:
    explicit TempFile(const std::string& ext)
        : mPath((std::filesystem::temp_directory_path() /
                 ("brickvox_fuzz_" + std::to_string(::getpid()) + ext)).string()) {}
    ~TempFile() {
        std::error_code ec;
        std::filesystem::remove(mPath, ec);
    }
    const std::string& write(const std::uint8_t* data, std::size_t size) {
        std::ofstream out(mPath, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
        if (!out) fail("cannot write " + mPath);
        return mPath;
    }
    const std::string& path() const { return mPath; }

private:
    std::string mPath;
};

}  // namespace bvxfuzz
