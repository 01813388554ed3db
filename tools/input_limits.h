// What the command-line tools refuse before they allocate or touch a file: the size limits of a
// request (named in the error), input paths that are not regular files (a FIFO or a device would
// block or never end), and output paths whose replacement would destroy something that is not a
// regular file (a device node, a directory, a FIFO). Each check returns an error message, empty
// when fine; the message names the path or option and the problem.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>
#include <system_error>

#include <unistd.h>

namespace bvxtool {

// Triangles of one frame made of --instances copies (bench's crowd too): a few hundred bytes of
// host memory each in the build (measured ~250 B on CesiumMan at resolution 256).
inline constexpr std::uint64_t kMaxFrameTriangles = std::uint64_t(1) << 24;
// Pixels of `brickvox trace` (each about 190 bytes of host memory: ray, hit, cost, shading).
inline constexpr std::uint64_t kMaxTracePixels = std::uint64_t(1) << 24;
inline constexpr std::uint64_t kTraceBytesPerPixel = 190;
// AO rays of `brickvox trace --mode ao` (W*H*ao-rays): minutes of tracing at the limit.
inline constexpr std::uint64_t kMaxTraceAoRays = std::uint64_t(1) << 28;
// Rays of `brickvox bench --scene`: W*H primary + as many shadow + W*H*ao AO rays, each with its
// hits for every peer (about 160 bytes).
inline constexpr std::uint64_t kMaxBenchRays = std::uint64_t(1) << 26;
inline constexpr std::uint64_t kBenchBytesPerRay = 160;
// Frames of --frames A:B:STEP.
inline constexpr std::uint64_t kMaxFrames = 100000;
// The smallest voxel an OpenVDB transform takes: its scale map refuses a voxel whose cube is
// below 3e-15 ("Non-zero scale values required"), i.e. voxels under about 1.4423e-5.
inline const double kMinVdbVoxel = std::cbrt(3e-15) * (1 + 1e-12);

// A number for a message: %g with `digits` significant digits.
inline std::string fmtNum(double v, int digits = 6) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return buf;
}

// Physical memory of this machine in bytes (0 when unknown).
inline std::uint64_t physicalMemory() {
    const long pages = ::sysconf(_SC_PHYS_PAGES), size = ::sysconf(_SC_PAGE_SIZE);
    return pages > 0 && size > 0 ? std::uint64_t(pages) * std::uint64_t(size) : 0;
}

// Refuses a request whose estimated host memory exceeds this machine's physical memory.
inline std::string checkMemory(const std::string& what, std::uint64_t bytes) {
    const std::uint64_t have = physicalMemory();
    if (have == 0 || bytes <= have) return {};
    return what + " needs about " + std::to_string(bytes >> 20) + " MiB of memory, more than this machine's " + std::to_string(have >> 20) +
           " MiB";
}

inline const char* fileKind(std::filesystem::file_type t) {
    using std::filesystem::file_type;
    switch (t) {
        case file_type::directory: return "a directory";
        case file_type::character: return "a character device";
        case file_type::block: return "a block device";
        case file_type::fifo: return "a FIFO";
        case file_type::socket: return "a socket";
        case file_type::symlink: return "a symbolic link";
        default: return "not a regular file";
    }
}

// An input file: must exist (the loaders name a missing file themselves) and be a regular file,
// symbolic links followed: a FIFO would block, a device never end.
inline std::string checkInputFile(const std::string& path) {
    std::error_code ec;
    const auto st = std::filesystem::status(path, ec);
    if (ec || st.type() == std::filesystem::file_type::not_found) return {};  // the loader says "not found"
    if (st.type() != std::filesystem::file_type::regular) return path + ": is " + std::string(fileKind(st.type())) + ", not a regular file";
    return {};
}

// An output file of `option`: written to a fresh temporary beside it and renamed over it
// (bvx::OutputFile), so it must be a regular file if it exists (a symbolic link is what gets
// replaced, but a link to a device is refused as the device), and its directory must exist.
// An output that is the same file as one of `others` (inputs of the run, or its other outputs: the
// option or role and the path of each): the message refusing it, else empty. Existing files are
// compared by identity (a link or another spelling of the same file counts), others by path.
inline std::string checkOutputDistinct(const std::string& option, const std::string& path,
                                       const std::vector<std::pair<std::string, std::string>>& others) {
    namespace fs = std::filesystem;
    for (const auto& [what, other] : others) {
        if (other.empty()) continue;
        std::error_code ec;
        const bool same = fs::exists(path, ec) && fs::exists(other, ec) ? fs::equivalent(path, other, ec)
                                                                         : fs::weakly_canonical(path, ec) == fs::weakly_canonical(other, ec);
        if (same && !ec) return option + " " + path + ": is the same file as " + what + " " + other + "; refusing to replace it";
    }
    return {};
}

inline std::string checkOutputFile(const std::string& option, const std::string& path) {
    namespace fs = std::filesystem;
    if (path.empty()) return option + " needs a file name, got ''";
    std::error_code ec;
    const auto st = fs::status(path, ec);
    if (!ec && st.type() != fs::file_type::not_found && st.type() != fs::file_type::regular)
        return option + " " + path + ": is " + std::string(fileKind(st.type())) + "; only a regular file is replaced";
    // (The temporary is a fresh, random name made with O_EXCL | O_NOFOLLOW: bvx::OutputFile.)
    const fs::path parent = fs::path(path).parent_path();
    if (!parent.empty()) {
        const auto ps = fs::status(parent, ec);
        if (ec || ps.type() == fs::file_type::not_found) return option + " " + path + ": directory " + parent.string() + " does not exist";
        if (ps.type() != fs::file_type::directory) return option + " " + path + ": " + parent.string() + " is not a directory";
    }
    return {};
}

}  // namespace bvxtool
