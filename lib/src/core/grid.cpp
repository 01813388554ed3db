#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include <glm/common.hpp>

#include "brickvox/grid.h"
#include "core/mesh_read.h"
#include "core/grid_scan.h"
#include "core/parallel.h"

namespace bvx {

void Bounds::extend(const glm::vec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
}

namespace {
// A float in messages: %g keeps small and huge sizes readable (std::to_string prints 2^-38 as 0.000000).
std::string numberString(float v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", double(v));
    return buf;
}

// Calls f(p0, p1, p2) for every triangle whose indices are in range and whose vertices are finite:
// the triangles the bounds and the automatic grid's histograms count (the GPU's bounds pass too).
// Only the triangles whose frame index (mesh by mesh, in order) lies in [lo, hi).
template <typename F>
void forEachFiniteTriangleIn(std::span<const MeshView> meshes, std::uint64_t lo, std::uint64_t hi, F&& f) {
    std::uint64_t base = 0;
    for (std::size_t k = 0; k < meshes.size() && base < hi; base += meshes[k].triangleCount, ++k) {
        const MeshView& m = meshes[k];
        if (!m.positions || base + m.triangleCount <= lo) continue;
        const std::size_t first = lo > base ? std::size_t(lo - base) : 0;
        const std::size_t last = std::size_t(std::min<std::uint64_t>(m.triangleCount, hi - base));
        detail::forEachIndexTriple(m, first, last, [&](std::size_t, std::uint32_t i0, std::uint32_t i1, std::uint32_t i2) {
            if (i0 >= m.vertexCount || i1 >= m.vertexCount || i2 >= m.vertexCount) return true;
            const glm::vec3 p0 = detail::readPosition(m, i0), p1 = detail::readPosition(m, i1), p2 = detail::readPosition(m, i2);
            if (detail::finite(p0) && detail::finite(p1) && detail::finite(p2)) f(p0, p1, p2);
            return true;
        });
    }
}
}  // namespace

namespace detail {
void scanFrame(std::span<const MeshView> meshes, unsigned threads, Bounds& bounds, EdgeHistogram* edges) {
    std::uint64_t n = 0;
    for (const MeshView& m : meshes) n += m.triangleCount;
    const std::size_t blocks = std::max<std::size_t>(1, std::min<std::size_t>(n / 8192, 32));
    std::vector<Bounds> b(blocks);
    std::vector<EdgeHistogram> h(edges ? blocks : 0);
    parallelBlocks(n, blocks, threads, [&](std::size_t lo, std::size_t hi, std::size_t k) {
        Bounds local;  // min/max: the same whatever the split
        if (edges) {
            EdgeHistogram hist;
            forEachFiniteTriangleIn(meshes, lo, hi, [&](const glm::vec3& p0, const glm::vec3& p1, const glm::vec3& p2) {
                local.extend(p0);
                local.extend(p1);
                local.extend(p2);
                hist.add(p0, p1, p2);
            });
            h[k] = hist;
        } else {
            forEachFiniteTriangleIn(meshes, lo, hi, [&](const glm::vec3& p0, const glm::vec3& p1, const glm::vec3& p2) {
                local.extend(p0);
                local.extend(p1);
                local.extend(p2);
            });
        }
        b[k] = local;
    });
    bounds = Bounds{};
    for (const Bounds& x : b)
        if (!x.empty()) {
            bounds.extend(x.lo);
            bounds.extend(x.hi);
        }
    if (edges) {
        *edges = EdgeHistogram{};
        for (const EdgeHistogram& x : h) {
            for (int i = 0; i < 256; ++i) {
                edges->shortest[i] += x.shortest[i];
                edges->longest[i] += x.longest[i];
            }
            edges->total += x.total;
        }
    }
}
}  // namespace detail

Bounds computeBounds(std::span<const MeshView> meshes) {
    Bounds b;
    detail::scanFrame(meshes, 1, b, nullptr);
    return b;
}

std::string detail::snapRangeText(float cellSize, bool exact) {
    const std::uint32_t maxDim = (exact ? layout::BVX_MAX_SUBCELLS_PER_AXIS : layout::BVX_MAX_SUBCELLS_INEXACT) / kBrickDim;
    return "the snap's range: at most " + std::to_string(maxDim) + " cells, " + std::to_string(maxDim * kBrickDim) + " sub-cells, " +
           numberString(float(maxDim) * cellSize) + " units at cell size " + numberString(cellSize);
}

Status validateGrid(const GridDesc& g) {
    auto bad = [](const std::string& s) { return Status(ErrorCode::InvalidArgument, "grid: " + s); };
    if (!std::isfinite(g.origin.x) || !std::isfinite(g.origin.y) || !std::isfinite(g.origin.z))
        return bad("origin is not finite");
    if (!(g.cellSize > 0) || !std::isfinite(g.cellSize)) return bad("cellSize must be positive and finite");
    const std::uint32_t maxDim = layout::BVX_MAX_SUBCELLS_PER_AXIS / kBrickDim;
    for (int i = 0; i < 3; ++i)
        if (g.dims[i] < 1 || g.dims[i] > maxDim)
            return bad("dims " + std::to_string(g.dims.x) + "x" + std::to_string(g.dims.y) + "x" + std::to_string(g.dims.z) +
                       ": each must be 1.." + std::to_string(maxDim) + " coarse cells");
    // The lattice must resolve the origin: snapping subtracts it in float.
    // The snap's float-float clip supports lattice scales 2^-52..2^48, i.e. cell sizes 2^-38..2^62
    // (the same bounds as shaders/grid.comp).
    if (!(g.cellSize >= 0x1p-38f)) return bad("cellSize " + numberString(g.cellSize) + " is too small (at least 2^-38)");
    if (!(g.cellSize <= 0x1p62f)) return bad("cellSize " + numberString(g.cellSize) + " is too large (at most 2^62)");
    return Status::ok();
}

bool exactSnap(float cellSize, const glm::vec3& anchor) {
    int e = 0;
    return std::frexp(cellSize, &e) == 0.5f && anchor == glm::vec3(0.0f);
}

Status checkSnapRange(const GridDesc& g, const glm::vec3& anchor) {
    if (exactSnap(g.cellSize, anchor)) return Status::ok();
    const std::uint32_t maxDim = layout::BVX_MAX_SUBCELLS_INEXACT / kBrickDim;
    for (int i = 0; i < 3; ++i)
        if (g.dims[i] > maxDim)
            return Status(ErrorCode::InvalidArgument,
                          "grid: " + std::to_string(g.dims[i]) + " cells along axis " + std::to_string(i) + "; at most " +
                              std::to_string(maxDim) +
                              " unless the cell size is a power of two on a lattice anchored at the world origin "
                              "(the float snap's precision; automatic grids and GridSpec::anchoredAt(2^k) are)");
    return Status::ok();
}

namespace {
// a / b for finite a and positive normal b (IEEE, correctly rounded: shaders' fdivRn); tiny |a| gives 0.
float sdiv(float a, float b) {
    if (std::fabs(a) < 1e-30f) return 0.0f;
    const float q = std::fabs(a) / b;
    return a < 0 ? -q : q;
}
}  // namespace

// fp32 only, with the operation order of shaders/grid.comp (this file is built with -ffp-contract=off).
Result<GridDesc> fitGrid(const Bounds& b, std::uint32_t resolution) {
    const std::uint32_t maxRes = layout::BVX_MAX_SUBCELLS_INEXACT;  // a fitted grid's snap is not exact
    if (resolution < kBrickDim || resolution > maxRes)
        return Status(ErrorCode::InvalidArgument, "resolution " + std::to_string(resolution) + " is out of range: it must be " +
                                                      std::to_string(kBrickDim) + ".." + std::to_string(maxRes) +
                                                      " sub-cells along the longest axis");
    resolution = (resolution + kBrickDim - 1) / kBrickDim * kBrickDim;
    GridDesc g{};
    if (b.empty()) {
        g.origin = glm::vec3(0.0f);
        g.cellSize = 1.0f;
        g.dims = glm::uvec3(1);
        return g;
    }
    const glm::vec3 lo = b.lo, hi = b.hi, ext = hi - lo;
    float e = std::max({ext.x, ext.y, ext.z});
    if (!std::isfinite(e)) {
        char msg[160];
        std::snprintf(msg, sizeof msg, "scene bounds are too large for a fitted grid: their extent overflows float (coordinates from %g to %g)",
                      double(std::min({lo.x, lo.y, lo.z})), double(std::max({hi.x, hi.y, hi.z})));
        return Status(ErrorCode::InvalidArgument, msg);
    }
    if (!(e > 1e-30f)) e = std::max(1e-3f, std::max(std::fabs(lo.x), std::max(std::fabs(lo.y), std::fabs(lo.z)))) * 1e-3f;
    // resolution sub-cells cover the extent plus half a sub-cell of padding on each side.
    const float h = e / float(resolution - 1);
    const float cell = h * 4.0f;
    for (int i = 0; i < 3; ++i) {
        const float span = ext[i] + h;
        const float q = std::isinf(span) ? 1e30f : span / cell;
        if (!(q < 1e6f)) return Status(ErrorCode::InvalidArgument, "scene bounds are too large for a fitted grid");
        g.dims[i] = std::max(1u, std::uint32_t(std::ceil(q)));
        const float center = (lo[i] + hi[i]) * 0.5f;
        const float half = 0.5f * float(g.dims[i]);
        const float off = half * cell;
        g.origin[i] = center - off;
    }
    g.cellSize = cell;
    if (!(cell <= 0x1p62f)) {  // validateGrid would name only the cell size
        char msg[240];
        std::snprintf(msg, sizeof msg,
                      "scene bounds are too large for a fitted grid: an extent of %g needs cells of %g, more than the "
                      "largest a grid has (2^62 = %g; %u sub-cells span at most %g)",
                      double(e), double(cell), 0x1p62, resolution, 0x1p60 * double(resolution - 1));
        return Status(ErrorCode::InvalidArgument, msg);
    }
    if (Status s = validateGrid(g); !s) return s;
    return g;
}

Result<FrameGrid> anchorGrid(const Bounds& b, float H, const glm::vec3& anchor) {
    if (!(H > 1e-30f) || !std::isfinite(H)) return Status(ErrorCode::InvalidArgument, "grid: anchored cell size must be positive and finite");
    if (!std::isfinite(anchor.x) || !std::isfinite(anchor.y) || !std::isfinite(anchor.z))
        return Status(ErrorCode::InvalidArgument, "grid: anchor is not finite");
    FrameGrid f;
    f.anchor = anchor;
    glm::ivec3 k(0), khi(0);
    if (!b.empty()) {
        const float pad = H * 0.125f;
        for (int i = 0; i < 3; ++i) {
            const float a = b.lo[i] - pad, da = a - anchor[i];
            const float c = b.hi[i] + pad, dc = c - anchor[i];
            const float qa = std::floor(sdiv(da, H)), qc = std::floor(sdiv(dc, H));
            if (!(std::fabs(qa) < 1073741824.0f && std::fabs(qc) < 1073741824.0f))
                return Status(ErrorCode::InvalidArgument, "grid: the scene is too far from the anchor for cell size " + numberString(H));
            k[i] = int(qa);
            khi[i] = int(qc);
        }
    }
    const std::int64_t maxDim = (exactSnap(H, anchor) ? layout::BVX_MAX_SUBCELLS_PER_AXIS : layout::BVX_MAX_SUBCELLS_INEXACT) / kBrickDim;
    for (int i = 0; i < 3; ++i) {
        const std::int64_t d = std::int64_t(khi[i]) - k[i] + 1;
        if (d > maxDim)
            return Status(ErrorCode::InvalidArgument, "grid: the anchored grid needs " + std::to_string(d) + " cells along axis " +
                                                          std::to_string(i) + " (" + detail::snapRangeText(H, exactSnap(H, anchor)) +
                                                          "): use a larger cell size");
        f.grid.dims[i] = std::uint32_t(d);
        const float off = float(k[i]) * H;
        f.grid.origin[i] = anchor[i] + off;
    }
    f.grid.cellSize = H;
    f.anchorCells = k;
    if (Status s = validateGrid(f.grid); !s) return s;
    return f;
}

void EdgeHistogram::add(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    auto len2 = [](const glm::vec3& p, const glm::vec3& q) {
        const float dx = q.x - p.x, dy = q.y - p.y, dz = q.z - p.z;
        const float xx = dx * dx, yy = dy * dy, zz = dz * dz;
        return (xx + yy) + zz;
    };
    const float e0 = len2(a, b), e1 = len2(b, c), e2 = len2(c, a);
    auto bin = [](float m) {
        std::uint32_t bits;
        std::memcpy(&bits, &m, 4);
        return (bits >> 23) & 0xFFu;
    };
    ++shortest[bin(std::min(std::min(e0, e1), e2))];
    ++longest[bin(std::max(std::max(e0, e1), e2))];
    ++total;
}

int EdgeHistogram::medianBin() const {
    if (total == 0) return -1;
    std::uint64_t sum = 0;
    for (int i = 0; i < 256; ++i)
        if ((sum += shortest[i]) * 2 >= total) return i;
    return 255;
}

EdgeHistogram edgeHistogram(std::span<const MeshView> meshes) {
    Bounds b;
    EdgeHistogram h;
    detail::scanFrame(meshes, 1, b, &h);
    return h;
}

float estimateGridBytes(std::uint64_t cells, const EdgeHistogram& edges, int cellExp) {
    // Per longest-edge bin b: edges shorter than 2^j, j = ceil((b - 126) / 2); x = 2^j / H.
    float coarse = 0, fine = 0;
    for (int b = 0; b < 256; ++b) {
        if (edges.longest[b] == 0) continue;
        const int j = (b - 126 + 1) >> 1;
        const float x = std::ldexp(1.0f, std::clamp(j - cellExp, -60, 60));
        const float n = float(edges.longest[b]);
        const float c = x + 1.0f, f = x * 4.0f + 1.0f;
        const float cc = c * c, ff = f * f;
        const float nc = n * cc, nf = n * ff;
        coarse = coarse + nc;
        fine = fine + nf;
    }
    const float fcells = float(cells);
    const float bricks = std::min(fcells, coarse), subs = std::min(fcells * 64.0f, fine);
    const float tris = float(edges.total) * 176.0f;
    const float lists = coarse * 40.0f + fine * 16.0f, perBrick = bricks * 548.0f, perSub = subs * 4.0f;
    return ((tris + lists) + perBrick) + perSub;
}

Status autoGridBudgetError(std::uint64_t budget, std::uint64_t triangles) {
    return Status(ErrorCode::OutOfMemory, "automatic grid: no cell size fits the memory budget of " + std::to_string(budget) +
                                              " bytes: for " + std::to_string(triangles) +
                                              " triangles every grid's estimate (176 bytes a triangle, plus its bricks and lists: "
                                              "estimateGridBytes) is larger; raise the budget");
}

namespace {
// The origin-anchored grid of cell size 2^h over `b`, as anchorGrid computes it without its
// errors: false when an axis needs more than `maxDim` cells or lies 2^30 cells or more from the
// origin, or the cell keys reach 2^32.
bool anchoredFits(const Bounds& b, int h, std::uint64_t& cells) {
    const std::int64_t maxDim = layout::BVX_MAX_SUBCELLS_PER_AXIS / kBrickDim;  // the snap is exact
    const float H = std::ldexp(1.0f, h);
    cells = 1;
    if (!b.empty()) {
        const float pad = H * 0.125f;
        for (int i = 0; i < 3; ++i) {
            const float qa = std::floor(sdiv(b.lo[i] - pad, H)), qc = std::floor(sdiv(b.hi[i] + pad, H));
            if (!(std::fabs(qa) < 1073741824.0f && std::fabs(qc) < 1073741824.0f)) return false;
            const std::int64_t d = std::int64_t(qc) - std::int64_t(qa) + 1;
            if (d > maxDim) return false;
            cells *= std::uint64_t(d);
        }
    }
    return true;  // any such grid has its cell keys (64-bit)
}
}  // namespace

Status autoGridError(const Bounds& b, std::uint64_t budget, std::uint64_t triangles) {
    std::uint64_t cells = 0;
    for (int h = -38; h <= 62; ++h)
        if (anchoredFits(b, h, cells)) return autoGridBudgetError(budget, triangles);
    // No cell size places the scene, whatever the budget: say so, with the range a grid holds.
    char msg[400];
    std::snprintf(msg, sizeof msg,
                  "automatic grid: no grid can hold the scene (bounds (%g, %g, %g) to (%g, %g, %g)): a grid has cells of "
                  "at most 2^62 (%g), at most %u along an axis, within 2^30 cells of the origin, so it holds coordinates "
                  "within +-2^92 (%g) spanning at most %g along an axis; scale or move the scene",
                  double(b.lo.x), double(b.lo.y), double(b.lo.z), double(b.hi.x), double(b.hi.y), double(b.hi.z), 0x1p62,
                  unsigned(layout::BVX_MAX_SUBCELLS_PER_AXIS / kBrickDim), 0x1p92,
                  0x1p62 * double(layout::BVX_MAX_SUBCELLS_PER_AXIS / kBrickDim));
    return Status(ErrorCode::InvalidArgument, msg);
}

Result<AutoGrid> autoGrid(const Bounds& b, const EdgeHistogram& edges, std::uint64_t budget) {
    AutoGrid a;
    a.medianBin = edges.medianBin();
    // k = floor((bin - 127) / 2): L = 2^k <= the median shortest edge < 2^(k+1). Zero-length
    // edges (bin 0) start from the smallest cell size and double up.
    int k = a.medianBin < 0 ? 0 : (a.medianBin - 127) >> 1;
    k = std::max(k, -39);
    a.medianEdge = std::ldexp(1.0f, k);
    int h = k + 1;  // H = 2^h = 2L: sub-cells of L / 2
    for (;; ++h, ++a.doublings) {
        if (h > 62) return autoGridError(b, budget, edges.total);
        std::uint64_t cells = 1;
        if (h < -38 || !anchoredFits(b, h, cells)) continue;
        const float est = estimateGridBytes(cells, edges, h);
        a.estimateBytes = est < 1.8e19f ? std::uint64_t(est) : UINT64_MAX;
        if (est <= float(budget)) break;
    }
    const float H = std::ldexp(1.0f, h);
    a.subCellSize = H * 0.25f;
    Result<FrameGrid> f = anchorGrid(b, H, glm::vec3(0.0f));
    if (!f) return f.status();
    a.frame = *f;
    return a;
}

Result<AutoGrid> autoGrid(std::span<const MeshView> meshes, std::uint64_t budget) {
    Bounds b;
    EdgeHistogram h;
    detail::scanFrame(meshes, 1, b, &h);
    return autoGrid(b, h, budget);
}

Result<FrameGrid> resolveFrameGrid(const GridSpec& spec, const Bounds& b) {
    if (spec.automatic())
        return Status(ErrorCode::InvalidArgument, "grid: an automatic grid needs the triangles, not only the bounds");
    if (spec.anchored()) return anchorGrid(b, spec.cellSize, spec.anchor);
    Result<GridDesc> g = spec.fitted ? fitGrid(b, spec.resolution) : Result<GridDesc>(spec.explicitGrid);
    if (!g) return g.status();
    if (!spec.fitted) {
        if (Status s = validateGrid(*g); !s) return s;
        if (Status s = checkSnapRange(*g, g->origin); !s) return s;
    }
    FrameGrid f;
    f.grid = *g;
    f.anchor = g->origin;
    return f;
}

Result<FrameGrid> resolveFrameGrid(const GridSpec& spec, std::span<const MeshView> meshes) {
    if (spec.automatic()) {
        Result<AutoGrid> a = autoGrid(meshes, spec.memoryBudget);
        if (!a) return a.status();
        return a->frame;
    }
    if (!spec.fitted && !spec.anchored()) return resolveFrameGrid(spec, Bounds{});
    return resolveFrameGrid(spec, computeBounds(meshes));
}

}  // namespace bvx
