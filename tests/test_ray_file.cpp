// The ray and hit files of `brickvox trace --rays/--hits` (tools/ray_file.h): exact round trips,
// invalid rays passed through, and every malformed file rejected with the file and the problem named.
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <brickvox/builder.h>
#include <brickvox/io.h>
#include <brickvox/trace.h>

#include "ray_file.h"

namespace {

std::string tmpPath(const std::string& name) { return (std::filesystem::temp_directory_path() / ("bvx_test_" + name)).string(); }

std::vector<unsigned char> bytesOf(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<unsigned char>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
void writeBytes(const std::string& path, const std::vector<unsigned char>& b) {
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
}

TEST(RayFile, RoundTripIsExactAndLittleEndian) {
    std::vector<bvx::Ray> rays = {{{1.5f, -2.0f, 3.25f}, 0.0f, {0.0f, 0.0f, -1.0f}, INFINITY},
                                  {{0.1f, 0.2f, 0.3f}, 1e-3f, {1.0f, 2.0f, 3.0f}, 7.0f},
                                  {{NAN, 0.0f, 0.0f}, 0.0f, {0.0f, 0.0f, 0.0f}, NAN}};  // invalid, passed through
    const std::string p = tmpPath("rays.bin");
    ASSERT_TRUE(bvxtool::writeRayFile(p, rays));
    const auto b = bytesOf(p);
    ASSERT_EQ(b.size(), 16u + 32u * rays.size());
    EXPECT_EQ(std::string(b.begin(), b.begin() + 4), "BVXR");
    EXPECT_EQ(b[4], 1u);  // version 1, little-endian
    EXPECT_EQ(b[8], 3u);  // count
    auto back = bvxtool::readRayFile(p);
    ASSERT_TRUE(back) << back.status().message();
    ASSERT_EQ(back->size(), rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i)
        EXPECT_EQ(std::memcmp(&(*back)[i], &rays[i], sizeof(bvx::Ray)), 0) << "ray " << i;
    std::filesystem::remove(p);
}

TEST(RayFile, HitsOfTracedRaysRoundTrip) {
    const bvx::Scene scene = bvx::builtinScene();
    const auto views = scene.views();
    auto b = bvx::Builder::create({});
    ASSERT_TRUE(b);
    ASSERT_TRUE((*b)->build(views, bvx::GridSpec::fit(64)));
    std::vector<bvx::Ray> rays = bvx::generatePrimaryRays(bvx::defaultCamera(bvx::computeBounds(views), 1.0f), 32, 32);
    rays.push_back({{NAN, 0, 0}, 0, {0, 0, 1}, INFINITY});
    std::vector<bvx::Hit> hits(rays.size());
    EXPECT_TRUE(bvx::traceRays((*b)->result(), rays, hits, {}).isOk());
    const std::string p = tmpPath("hits.bin");
    ASSERT_TRUE(bvxtool::writeHitFile(p, hits));
    EXPECT_EQ(bytesOf(p).size(), 16u + 20u * hits.size());
    auto back = bvxtool::readHitFile(p);
    ASSERT_TRUE(back) << back.status().message();
    std::size_t nHits = 0;
    for (std::size_t i = 0; i < hits.size(); ++i) {
        const bvx::Hit &a = hits[i], &r = (*back)[i];
        EXPECT_EQ(r.flags, a.flags);
        if (a.flags & bvx::kHit) {
            ++nHits;
            EXPECT_EQ(r.t, a.t);
            EXPECT_EQ(r.tri, a.tri);
            EXPECT_EQ(r.u, a.u);
            EXPECT_EQ(r.v, a.v);
        } else {
            EXPECT_TRUE(std::isinf(r.t));
            EXPECT_EQ(r.tri, bvx::kNoTriangle);
        }
    }
    EXPECT_GT(nHits, 0u);
    EXPECT_EQ(back->back().flags, bvx::kInvalid);
    std::filesystem::remove(p);
}

TEST(RayFile, BadFilesNameTheFileAndTheProblem) {
    const std::string good = tmpPath("good.bin"), bad = tmpPath("bad.bin");
    ASSERT_TRUE(bvxtool::writeRayFile(good, std::vector<bvx::Ray>(4, bvx::Ray{{0, 0, 0}, 0, {1, 0, 0}, 1})));
    const auto g = bytesOf(good);
    auto expectError = [&](const std::vector<unsigned char>& bytes, const std::string& what) {
        writeBytes(bad, bytes);
        auto r = bvxtool::readRayFile(bad);
        ASSERT_FALSE(r) << what;
        EXPECT_NE(r.status().message().find(bad), std::string::npos) << r.status().message();
        EXPECT_NE(r.status().message().find(what), std::string::npos) << r.status().message();
    };
    expectError(std::vector<unsigned char>(g.begin(), g.begin() + 10), "truncated header");
    auto magic = g;
    magic[0] = 'X';
    expectError(magic, "not a brickvox ray file");
    auto version = g;
    version[4] = 2;
    expectError(version, "unsupported version 2");
    expectError(std::vector<unsigned char>(g.begin(), g.end() - 1), "truncated");
    auto trailing = g;
    trailing.push_back(0);
    expectError(trailing, "count mismatch");
    auto huge = g;
    huge[15] = 0x80;  // a count of 2^63: no allocation, just the error
    expectError(huge, "truncated");
    auto missing = bvxtool::readRayFile(tmpPath("does_not_exist.bin"));
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.status().message().find("cannot open"), std::string::npos);
    std::filesystem::remove(good);
    std::filesystem::remove(bad);
}

}  // namespace
