// Stand-ins for the peers brickvox was built without (Embree 3 not found, or
// BRICKVOX_WITH_OPENVDB off): `brickvox bench` then reports them as unavailable.
#include "bench_peers.h"

namespace bvxtool {

#ifndef BRICKVOX_WITH_EMBREE
bool EmbreePeer::available() { return false; }
std::unique_ptr<EmbreePeer> EmbreePeer::create(Kind, std::span<const glm::vec3>, unsigned, std::string& error) {
    error = "built without Embree 3 (install libembree-dev and reconfigure)";
    return nullptr;
}
#endif

#ifndef BRICKVOX_WITH_OPENVDB
bool openvdbAvailable() { return false; }
VdbResult openvdbUdf(const bvx::layout::GridDesc&, std::span<const glm::vec3>, float, unsigned) {
    VdbResult r;
    r.error = "built without OpenVDB (BRICKVOX_WITH_OPENVDB=OFF)";
    return r;
}
#endif

}  // namespace bvxtool
