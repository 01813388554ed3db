// Rays as data: the ray and hit files of `brickvox trace SCENE --rays IN --hits OUT`, so the same
// rays can be replayed through another tracer (Embree, a later brickvox) and the hits diffed
// outside the process. Little-endian on every host.
//
// Ray file:  bytes 0-3   magic "BVXR"
//            bytes 4-7   uint32 version = 1
//            bytes 8-15  uint64 count
//            then count records of 32 bytes, float32 each: origin x y z, direction x y z, tmin, tmax
//            (hits are accepted for tmin <= t <= tmax; t is in units of |direction|, which need not
//            be 1). The file size must be exactly 16 + 32 * count. A ray with a non-finite or zero
//            direction, a non-finite origin or a NaN tmin/tmax is not an error: it is traced as
//            invalid (hit flags 4).
// Hit file:  bytes 0-3   magic "BVXH"
//            bytes 4-7   uint32 version = 1
//            bytes 8-15  uint64 count (= the ray file's)
//            then count records of 20 bytes, one per ray in ray order: float32 t, uint32 triangle
//            (the index into the brickmap's triangles: meshes in order, triangles in order within
//            each), float32 u, float32 v (barycentrics of the 2nd and 3rd vertex), uint32 flags:
//            1 hit, 2 capped (stopped at --max-steps), 4 invalid ray. A miss has flags 0,
//            t = +inf, triangle = 0xFFFFFFFF, u = v = 0. With --any-hit, t/triangle/u/v are those of
//            the first hit found, not necessarily the closest.
#pragma once
#include <string>
#include <vector>

#include <brickvox/status.h>
#include <brickvox/trace.h>

namespace bvxtool {

inline constexpr std::uint32_t kRayFileVersion = 1;
inline constexpr std::size_t kRayFileHeader = 16, kRayRecord = 32, kHitRecord = 20;

// Reads a ray file. Errors (IoError / InvalidArgument) name the file and the problem: cannot open,
// short header, wrong magic, unsupported version, truncated or trailing bytes (count mismatch).
bvx::Result<std::vector<bvx::Ray>> readRayFile(const std::string& path);
bvx::Status writeRayFile(const std::string& path, const std::vector<bvx::Ray>& rays);

bvx::Status writeHitFile(const std::string& path, const std::vector<bvx::Hit>& hits);
bvx::Result<std::vector<bvx::Hit>> readHitFile(const std::string& path);  // t, tri, u, v, flags (no normal)

}  // namespace bvxtool
