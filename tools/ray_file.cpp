#include "ray_file.h"

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <brickvox/output_file.h>

#include "input_limits.h"

namespace bvxtool {

namespace {

// Explicit little-endian encoding: the files are the same whatever the host.
void put32(std::vector<unsigned char>& b, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b.push_back(static_cast<unsigned char>(v >> (8 * i)));
}
void putF(std::vector<unsigned char>& b, float f) { put32(b, std::bit_cast<std::uint32_t>(f)); }
std::uint32_t get32(const unsigned char* p) { return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24; }
float getF(const unsigned char* p) { return std::bit_cast<float>(get32(p)); }

std::vector<unsigned char> header(const char magic[4], std::uint64_t count) {
    std::vector<unsigned char> b(magic, magic + 4);
    put32(b, kRayFileVersion);
    put32(b, std::uint32_t(count));
    put32(b, std::uint32_t(count >> 32));
    return b;
}

bvx::Status writeAll(const std::string& path, const std::vector<unsigned char>& bytes) {
    if (std::string e = checkOutputFile("output", path); !e.empty()) return bvx::Status(bvx::ErrorCode::InvalidArgument, e);
    return bvx::writeFileAtomically(path, bytes);  // whole or not at all
}

// Reads `path` and checks its header against `magic` and the record size; returns the records' bytes.
bvx::Result<std::vector<unsigned char>> readChecked(const std::string& path, const char magic[4], std::size_t record, const char* what,
                                                    std::uint64_t& count) {
    if (std::string e = checkInputFile(path); !e.empty()) return bvx::Status(bvx::ErrorCode::InvalidArgument, e);
    std::ifstream in(path, std::ios::binary);
    if (!in) return bvx::Status(bvx::ErrorCode::IoError, path + ": cannot open: " + std::strerror(errno));
    std::vector<unsigned char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string kind = std::string("a brickvox ") + what + " file";
    if (b.size() < kRayFileHeader)
        return bvx::Status(bvx::ErrorCode::InvalidArgument, path + ": truncated header (" + std::to_string(b.size()) + " bytes; " + kind +
                                                                " starts with a 16-byte header)");
    if (std::memcmp(b.data(), magic, 4) != 0) {
        std::string got;
        for (int i = 0; i < 4; ++i) got += std::isprint(b[i]) ? char(b[i]) : '?';
        return bvx::Status(bvx::ErrorCode::InvalidArgument, path + ": not " + kind + " (magic '" + got + "', expected '" + std::string(magic, 4) + "')");
    }
    if (const std::uint32_t v = get32(b.data() + 4); v != kRayFileVersion)
        return bvx::Status(bvx::ErrorCode::InvalidArgument, path + ": unsupported version " + std::to_string(v) + " (this brickvox reads version " +
                                                                std::to_string(kRayFileVersion) + ")");
    count = std::uint64_t(get32(b.data() + 8)) | std::uint64_t(get32(b.data() + 12)) << 32;
    const std::uint64_t have = b.size() - kRayFileHeader;
    if (count > have / record || have != count * record) {
        const std::string says = "the header says " + std::to_string(count) + " " + what + (count == 1 ? "" : "s") + " but the file holds " +
                                 std::to_string(have) + " bytes of records (" + std::to_string(record) + " each)";
        return bvx::Status(bvx::ErrorCode::InvalidArgument, path + ": " + (count > have / record ? "truncated: " : "count mismatch: ") + says);
    }
    return b;
}

}  // namespace

bvx::Result<std::vector<bvx::Ray>> readRayFile(const std::string& path) {
    std::uint64_t n = 0;
    auto b = readChecked(path, "BVXR", kRayRecord, "ray", n);
    if (!b) return b.status();
    std::vector<bvx::Ray> rays(n);
    const unsigned char* p = b->data() + kRayFileHeader;
    for (std::uint64_t i = 0; i < n; ++i, p += kRayRecord)
        rays[i] = {{getF(p), getF(p + 4), getF(p + 8)}, getF(p + 24), {getF(p + 12), getF(p + 16), getF(p + 20)}, getF(p + 28)};
    return rays;
}

bvx::Status writeRayFile(const std::string& path, const std::vector<bvx::Ray>& rays) {
    std::vector<unsigned char> b = header("BVXR", rays.size());
    b.reserve(kRayFileHeader + kRayRecord * rays.size());
    for (const bvx::Ray& r : rays)
        for (float f : {r.origin.x, r.origin.y, r.origin.z, r.dir.x, r.dir.y, r.dir.z, r.tmin, r.tmax}) putF(b, f);
    return writeAll(path, b);
}

bvx::Status writeHitFile(const std::string& path, const std::vector<bvx::Hit>& hits) {
    std::vector<unsigned char> b = header("BVXH", hits.size());
    b.reserve(kRayFileHeader + kHitRecord * hits.size());
    for (const bvx::Hit& h : hits) {
        const bool hit = h.flags & bvx::kHit;
        putF(b, hit ? h.t : INFINITY);
        put32(b, hit ? h.tri : bvx::kNoTriangle);
        putF(b, hit ? h.u : 0.0f);
        putF(b, hit ? h.v : 0.0f);
        put32(b, h.flags);
    }
    return writeAll(path, b);
}

bvx::Result<std::vector<bvx::Hit>> readHitFile(const std::string& path) {
    std::uint64_t n = 0;
    auto b = readChecked(path, "BVXH", kHitRecord, "hit", n);
    if (!b) return b.status();
    std::vector<bvx::Hit> hits(n);
    const unsigned char* p = b->data() + kRayFileHeader;
    for (std::uint64_t i = 0; i < n; ++i, p += kHitRecord) {
        hits[i] = bvx::Hit{};
        hits[i].t = getF(p), hits[i].tri = get32(p + 4), hits[i].u = getF(p + 8), hits[i].v = getF(p + 12), hits[i].flags = get32(p + 16);
    }
    return hits;
}

}  // namespace bvxtool
