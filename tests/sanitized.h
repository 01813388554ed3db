// Whether this test binary runs under a sanitizer (BRICKVOX_SANITIZE). The sanitized suite is for
// memory and threading errors on every path, not for repeating the long sweeps: those run in full
// in the normal build, and a sanitized run samples them (fewer break points, fewer soak frames).
#pragma once

namespace bvxtest {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif

// `full` in the normal build, `sampled` under a sanitizer.
inline constexpr int sweepCount(int full, int sampled) { return kSanitized ? sampled : full; }

}  // namespace bvxtest
