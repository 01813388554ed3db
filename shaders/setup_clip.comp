#version 450
#extension GL_GOOGLE_include_directive : require
// Stage `setup`, second pass: the triangles setup listed as reaching past the clip box, clipped
// (snapTriangle's float-float clip) into at most MAX_PIECES pieces stored in clipPieces; their
// SnapRec then names the pieces (v[0] = index in clipList, v[1] = count). One thread per listed
// triangle (indirect over FrameInfo::clipArgs). More than pc.clipCap: the frame is incomplete
// (BVX_STATUS_CLIPPED) and the extra triangles are treated as outside (nothing written past).
// The workgroup size comes first: frame.glsl reads gl_WorkGroupSize.
layout(local_size_x = 64) in;
#include "frame.glsl"
#include "frame_snap.glsl"

void main() {
    const uint i = linearThread();
    if (i >= info.clipCount) return;
    const uint t = clipList[i];
    InTri it = inTris[t];
    vec3 p[3] = vec3[3](it.p0, it.p1, it.p2);
    SnappedTri pieces[MAX_PIECES];
    int count;
    uint flag = snapTriangle(frameSnapParams(), p, pieces, count);
    if (flag == SNAP_CLIPPED)
        for (int k = 0; k < count; ++k)
            if (!extentFits(pieces[k])) flag = SNAP_OUTSIDE;
    if (flag == SNAP_CLIPPED && i >= pc.clipCap) {
        atomicOr(info.status, BVX_STATUS_CLIPPED);
        flag = SNAP_OUTSIDE;
    }
    SnapRec s;
    for (int k = 0; k < 9; ++k) s.v[k] = 0;
    if (flag == SNAP_CLIPPED) {
        s.v[0] = int(i);
        s.v[1] = count;
        for (int k = 0; k < count; ++k) {
            ClipPiece c;
            for (int j = 0; j < 3; ++j)
                for (int a = 0; a < 3; ++a) c.v[3 * j + a] = int(pieces[k].v[j][a]);
            clipPieces[i * uint(MAX_PIECES) + uint(k)] = c;
        }
        atomicAdd(info.clipped, 1u);
    }
    s.flag = flag;
    s.pad0 = 0u;
    s.pad1 = 0u;
    snapped[t] = s;
}
