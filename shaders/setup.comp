#version 450
#extension GL_GOOGLE_include_directive : require
// Stage `setup`: triangle records and lattice snap, one thread per triangle. Triangles reaching
// past the clip box are listed for setup_clip.comp (the clip is kept out of this shader).
// The workgroup size comes first: frame.glsl reads gl_WorkGroupSize.
layout(local_size_x = 64) in;
#include "frame.glsl"
#include "frame_snap.glsl"

void main() {
    uint t = linearThread();
    if (t >= pc.triCount) return;
    InTri it = inTris[t];
    bool finite = true;
    for (int i = 0; i < 3; ++i)
        finite = finite && !isnan(it.p0[i]) && !isinf(it.p0[i]) && !isnan(it.p1[i]) && !isinf(it.p1[i]) &&
                 !isnan(it.p2[i]) && !isinf(it.p2[i]);
    if (!finite) {  // rejected: canonical NaN record, listed nowhere (detail::rejectedRecord)
        const float nan = uintBitsToFloat(0x7fc00000u);
        TriRecord r;
        r.v0 = r.v1 = r.v2 = vec3(nan);
        r.meshId = it.meshId;
        r.primId = it.primId;
        r.instanceId = it.instanceId;
        triangles[t] = r;
        SnapRec s;
        for (int k = 0; k < 9; ++k) s.v[k] = 0;
        s.flag = SNAP_REJECTED;
        s.pad0 = 0u;
        s.pad1 = 0u;
        snapped[t] = s;
        atomicAdd(info.rejected, 1u);
        return;
    }
    TriRecord r;
    r.v0 = it.p0;
    r.v1 = it.p1;
    r.v2 = it.p2;
    r.meshId = it.meshId;
    r.primId = it.primId;
    r.instanceId = it.instanceId;
    triangles[t] = r;
    vec3 p[3] = vec3[3](it.p0, it.p1, it.p2);
    SnappedTri piece;
    uint flag = snapFast(frameSnapParams(), p, piece);
    if (flag == SNAP_INSIDE && !extentFits(piece)) flag = SNAP_OUTSIDE;
    SnapRec s;
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i) s.v[3 * k + i] = flag == SNAP_INSIDE ? int(piece.v[k][i]) : 0;
    if (flag == SNAP_CLIPPED) {
        flag = SNAP_PENDING;
        uint i = atomicAdd(info.clipCount, 1u);
        clipList[i] = t;
        BVX_GROW_DISPATCH(info.clipArgs, i / 64u + 1u);  // setup_clip: 64 threads per group
    }
    s.flag = flag;
    s.pad0 = 0u;
    s.pad1 = 0u;
    snapped[t] = s;
}
