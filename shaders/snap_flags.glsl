// Outcomes of the lattice snap of a triangle (SnapRec::flag; detail::SnapOutcome on the CPU), and
// the most pieces a clipped triangle is cut into.
#ifndef BVX_SNAP_FLAGS_GLSL
#define BVX_SNAP_FLAGS_GLSL
const uint SNAP_INSIDE = 0u, SNAP_CLIPPED = 1u, SNAP_OUTSIDE = 2u, SNAP_REJECTED = 3u;
const uint SNAP_PENDING = 4u;  // setup: reaches past the clip box, clipped by setup_clip.comp
const int MAX_PIECES = 7;
#endif
