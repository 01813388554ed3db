// GLSL twin of lib/src/core/snap.cpp (snapTriangle): lattice snapping, and the double-precision
// clip of triangles that reach past the clip box, with the same operation order as the CPU.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_explicit_arithmetic_types_float64 : require

const uint SNAP_INSIDE = 0u, SNAP_CLIPPED = 1u, SNAP_OUTSIDE = 2u, SNAP_REJECTED = 3u;
const int MAX_PIECES = 7;

struct SnapParams {
    vec3 origin;
    float scale;
    int64_t clipLo;
    i64vec3 clipHi;
};

SnapParams snapParams(vec3 origin, float cellSize, uvec3 dims, float scale) {
    SnapParams sp;
    sp.origin = origin;
    sp.scale = scale;  // float(4 * BVX_LATTICE / double(cellSize)), computed by the host
    sp.clipLo = -int64_t(BVX_LATTICE);
    sp.clipHi = i64vec3(dims) * int64_t(4 * BVX_LATTICE) + int64_t(BVX_LATTICE);
    return sp;
}

// Clips polygon `inp` (n vertices) by sign*(x[axis] - plane) <= 0 into `outp`; returns its size.
int clipPlane(dvec3 inp[10], int n, out dvec3 outp[10], int axis, double plane, double sign) {
    int o = 0;
    for (int i = 0; i < n; ++i) {
        dvec3 a = inp[i];
        dvec3 b = inp[(i + 1) % n];
        precise double da = sign * (a[axis] - plane);
        precise double db = sign * (b[axis] - plane);
        bool ina = da <= 0.0, inb = db <= 0.0;
        if (ina) outp[o++] = a;
        if (ina != inb) {
            dvec3 k = ina ? a : b;
            dvec3 f = ina ? b : a;
            double dk = ina ? da : db, df = ina ? db : da;
            precise double t = dk / (dk - df);
            dvec3 x;
            for (int j = 0; j < 3; ++j) {
                precise double dj = f[j] - k[j];
                precise double sj = t * dj;
                precise double xj = k[j] + sj;
                x[j] = xj;
            }
            x[axis] = plane;
            outp[o++] = x;
        }
    }
    return o;
}

i64vec3 snapD(dvec3 x, SnapParams sp) {
    i64vec3 r;
    for (int i = 0; i < 3; ++i) r[i] = clamp(int64_t(roundEven(x[i])), sp.clipLo, sp.clipHi[i]);
    return r;
}

// Fills pieces[0..count-1]; returns SNAP_INSIDE / SNAP_CLIPPED / SNAP_OUTSIDE.
uint snapTriangle(SnapParams sp, vec3 p[3], out SnappedTri pieces[MAX_PIECES], out int count) {
    count = 0;
    float f[3][3];
    bool inside = true;
    vec3 fmin = vec3(1e38), fmax = vec3(-1e38);
    for (int k = 0; k < 3; ++k) {
        for (int i = 0; i < 3; ++i) {
            precise float d = p[k][i] - sp.origin[i];
            precise float fi = d * sp.scale;
            f[k][i] = fi;
            inside = inside && fi >= float(sp.clipLo) && fi <= float(sp.clipHi[i]);
            fmin[i] = min(fmin[i], fi);
            fmax[i] = max(fmax[i], fi);
        }
    }
    if (inside) {
        for (int k = 0; k < 3; ++k)
            for (int i = 0; i < 3; ++i) pieces[0].v[k][i] = int64_t(roundEven(f[k][i]));
        count = 1;
        return SNAP_INSIDE;
    }
    const float halfCell = 0.5 * float(BVX_LATTICE);
    for (int i = 0; i < 3; ++i)
        if (fmax[i] < -halfCell || fmin[i] > float(sp.clipHi[i] - int64_t(BVX_LATTICE)) + halfCell) return SNAP_OUTSIDE;
    dvec3 poly[10], tmp[10];
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i) {
            precise double d = double(p[k][i]) - double(sp.origin[i]);
            precise double x = d * double(sp.scale);
            poly[k][i] = x;
        }
    int n = 3;
    for (int i = 0; i < 3 && n > 0; ++i) {
        n = clipPlane(poly, n, tmp, i, double(sp.clipLo), -1.0);
        n = clipPlane(tmp, n, poly, i, double(sp.clipHi[i]), 1.0);
    }
    if (n < 3) return SNAP_OUTSIDE;
    i64vec3 a = snapD(poly[0], sp);
    for (int k = 1; k + 1 < n; ++k) {
        pieces[count].v[0] = a;
        pieces[count].v[1] = snapD(poly[k], sp);
        pieces[count].v[2] = snapD(poly[k + 1], sp);
        ++count;
    }
    return SNAP_CLIPPED;
}
