// GLSL twin of lib/src/core/raster_impl.h: the same exact integer (int64) tests, so the GPU marks
// exactly the cells the CPU marks (the float snap that feeds it is snap.glsl).
// The including shader defines `void emitCell(i64vec3 c)` after including this file.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require

struct SnappedTri {
    i64vec3 v[3];
};

int64_t floorDiv(int64_t a, int64_t b) {  // b > 0, whatever the rounding of '/'
    int64_t q = a / b;
    if (q * b > a) q -= 1;
    if ((q + 1) * b <= a) q += 1;
    return q;
}
int64_t ceilDiv(int64_t a, int64_t b) { return -floorDiv(-a, b); }

struct EdgeAxis {
    i64vec3 a;
    int64_t lo, hi;
};

EdgeAxis makeAxis(SnappedTri t, i64vec3 a) {
    int64_t p0 = a.x * t.v[0].x + a.y * t.v[0].y + a.z * t.v[0].z;
    int64_t p1 = a.x * t.v[1].x + a.y * t.v[1].y + a.z * t.v[1].z;
    int64_t p2 = a.x * t.v[2].x + a.y * t.v[2].y + a.z * t.v[2].z;
    EdgeAxis e;
    e.a = a;
    e.lo = min(p0, min(p1, p2));
    e.hi = max(p0, max(p1, p2));
    return e;
}

// Separation of the box [blo, bhi] on axis e, counting only components i0 and i1.
bool axisSeparates(EdgeAxis e, i64vec3 blo, i64vec3 bhi, int i0, int i1) {
    int64_t x0 = e.a[i0] * blo[i0], y0 = e.a[i0] * bhi[i0];
    int64_t x1 = e.a[i1] * blo[i1], y1 = e.a[i1] * bhi[i1];
    int64_t lo = min(x0, y0) + min(x1, y1), hi = max(x0, y0) + max(x1, y1);
    return e.hi < lo || e.lo > hi;
}

bool separatedFull(SnappedTri t, i64vec3 a, i64vec3 blo, i64vec3 bhi) {
    EdgeAxis e = makeAxis(t, a);
    int64_t lo = 0, hi = 0;
    for (int i = 0; i < 3; ++i) {
        int64_t x = a[i] * blo[i], y = a[i] * bhi[i];
        lo += min(x, y);
        hi += max(x, y);
    }
    return e.hi < lo || e.lo > hi;
}

// The exact 13-axis test (overlapsExact on the CPU).
bool overlapsExact(SnappedTri t, i64vec3 blo, i64vec3 bhi) {
    for (int i = 0; i < 3; ++i) {
        i64vec3 a = i64vec3(0);
        a[i] = 1;
        if (separatedFull(t, a, blo, bhi)) return false;
    }
    // The boxes overlap: relative to the first vertex, the products below depend on the
    // extents only, not on where they lie in a large grid.
    i64vec3 o = t.v[0];
    for (int k = 0; k < 3; ++k) t.v[k] -= o;
    blo -= o;
    bhi -= o;
    i64vec3 e[3];
    for (int k = 0; k < 3; ++k) e[k] = t.v[(k + 1) % 3] - t.v[k];
    i64vec3 n = i64vec3(e[0].y * e[1].z - e[0].z * e[1].y, e[0].z * e[1].x - e[0].x * e[1].z, e[0].x * e[1].y - e[0].y * e[1].x);
    if (separatedFull(t, n, blo, bhi)) return false;
    for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j) {
            i64vec3 a = i64vec3(0);
            a[(j + 1) % 3] = e[k][(j + 2) % 3];
            a[(j + 2) % 3] = -e[k][(j + 1) % 3];
            if (separatedFull(t, a, blo, bhi)) return false;
        }
    return true;
}

void cellBoxOf(i64vec3 c, int64_t C, out i64vec3 blo, out i64vec3 bhi) {
    blo = c * C - int64_t(BVX_MARGIN);
    bhi = (c + 1) * C + int64_t(BVX_MARGIN);
}

// Per-triangle state of the dominant-axis rasterizer. Relative to the cell of the triangle's lower
// corner (`base`, in cells; raster_impl.h's rasterize): lo, hi and the columns are local cell
// indices, emitCell gets global ones; the products depend on the triangle's extent only.
struct Raster {
    SnappedTri t;
    int64_t C;
    i64vec3 base;
    i64vec3 lo, hi;  // cell range (clamped, local); empty when any lo > hi
    int u, v, w;
    int64_t nu, nv, nw, d;
    EdgeAxis axW[3], axU[3], axV[3];
};

void edgeAxes(SnappedTri t, int j, out EdgeAxis o[3]) {
    int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
    for (int k = 0; k < 3; ++k) {
        i64vec3 e = t.v[(k + 1) % 3] - t.v[k];
        i64vec3 a;
        a[j] = 0;
        a[j1] = e[j2];
        a[j2] = -e[j1];
        o[k] = makeAxis(t, a);
    }
}

bool rasterSetup(SnappedTri t, int64_t C, i64vec3 rangeLo, i64vec3 rangeHi, out Raster r) {
    const int64_t m = int64_t(BVX_MARGIN);
    for (int i = 0; i < 3; ++i) {
        r.base[i] = floorDiv(min(t.v[0][i], min(t.v[1][i], t.v[2][i])), C);
        for (int k = 0; k < 3; ++k) t.v[k][i] -= r.base[i] * C;
    }
    rangeLo -= r.base;
    rangeHi -= r.base;
    r.t = t;
    r.C = C;
    for (int i = 0; i < 3; ++i) {
        int64_t tmin = min(t.v[0][i], min(t.v[1][i], t.v[2][i]));
        int64_t tmax = max(t.v[0][i], max(t.v[1][i], t.v[2][i]));
        r.lo[i] = max(rangeLo[i], ceilDiv(tmin - m - C, C));
        r.hi[i] = min(rangeHi[i], floorDiv(tmax + m, C));
    }
    if (any(greaterThan(r.lo, r.hi))) return false;
    i64vec3 e1 = t.v[1] - t.v[0], e2 = t.v[2] - t.v[0];
    i64vec3 n = i64vec3(e1.y * e2.z - e1.z * e2.y, e1.z * e2.x - e1.x * e2.z, e1.x * e2.y - e1.y * e2.x);
    int w = 0;
    for (int i = 1; i < 3; ++i)
        if (abs(n[i]) > abs(n[w])) w = i;
    r.w = w;
    r.u = (w + 1) % 3;
    r.v = (w + 2) % 3;
    int64_t s = n[w] < 0 ? -1 : 1;
    r.nu = s * n[r.u];
    r.nv = s * n[r.v];
    r.nw = s * n[w];
    r.d = r.nu * t.v[0][r.u] + r.nv * t.v[0][r.v] + r.nw * t.v[0][w];
    edgeAxes(t, w, r.axW);
    edgeAxes(t, r.u, r.axU);
    edgeAxes(t, r.v, r.axV);
    return true;
}

void emitCell(i64vec3 c);

// One footprint column (cu, cv) of the rasterizer: emits its cells.
void rasterColumn(Raster r, int64_t cu, int64_t cv) {
    const int64_t m = int64_t(BVX_MARGIN);
    const int u = r.u, v = r.v, w = r.w;
    i64vec3 blo, bhi;
    blo[u] = cu * r.C - m;
    bhi[u] = (cu + 1) * r.C + m;
    blo[v] = cv * r.C - m;
    bhi[v] = (cv + 1) * r.C + m;
    blo[w] = 0;
    bhi[w] = 0;
    if (axisSeparates(r.axW[0], blo, bhi, u, v) || axisSeparates(r.axW[1], blo, bhi, u, v) ||
        axisSeparates(r.axW[2], blo, bhi, u, v))
        return;
    int64_t k0 = r.lo[w], k1 = r.hi[w];
    if (r.nw != 0) {
        int64_t aMin = min(r.nu * blo[u], r.nu * bhi[u]) + min(r.nv * blo[v], r.nv * bhi[v]);
        int64_t aMax = max(r.nu * blo[u], r.nu * bhi[u]) + max(r.nv * blo[v], r.nv * bhi[v]);
        k1 = min(k1, floorDiv(floorDiv(r.d - aMin, r.nw) + m, r.C));
        k0 = max(k0, ceilDiv(ceilDiv(r.d - aMax, r.nw) - m - r.C, r.C));
    }
    for (int64_t cw = k0; cw <= k1; ++cw) {
        blo[w] = cw * r.C - m;
        bhi[w] = (cw + 1) * r.C + m;
        if (axisSeparates(r.axU[0], blo, bhi, v, w) || axisSeparates(r.axU[1], blo, bhi, v, w) ||
            axisSeparates(r.axU[2], blo, bhi, v, w) || axisSeparates(r.axV[0], blo, bhi, w, u) ||
            axisSeparates(r.axV[1], blo, bhi, w, u) || axisSeparates(r.axV[2], blo, bhi, w, u))
            continue;
        i64vec3 c;
        c[u] = cu;
        c[v] = cv;
        c[w] = cw;
        emitCell(c + r.base);
    }
}

// Number of footprint columns of a set-up raster (work estimate for load balancing).
int64_t rasterColumns(Raster r) { return (r.hi[r.u] - r.lo[r.u] + 1) * (r.hi[r.v] - r.lo[r.v] + 1); }

void rasterize(SnappedTri t, int64_t C, i64vec3 rangeLo, i64vec3 rangeHi) {
    Raster r;
    if (!rasterSetup(t, C, rangeLo, rangeHi, r)) return;
    for (int64_t cu = r.lo[r.u]; cu <= r.hi[r.u]; ++cu)
        for (int64_t cv = r.lo[r.v]; cv <= r.hi[r.v]; ++cv) rasterColumn(r, cu, cv);
}
