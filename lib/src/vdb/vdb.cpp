// brickvox::vdb — OpenVDB export and the independent occupancy check ("sandwich" test).
// This is the only translation unit of the library that includes OpenVDB (MeshToVolume is heavy).
//
// Facts about OpenVDB 10.0.1 that this file relies on (checked, and covered by test_openvdb):
// - tools::meshToUnsignedDistanceField takes world-space points and returns distances in WORLD
//   units (it computes squared index-space distances, then multiplies by the voxel size); the
//   background of the returned grid is the band width in world units. The band width argument
//   is in voxels.
// - Every voxel within sqrt(3)/2 voxel of a triangle gets that triangle's exact distance (a
//   26-connected flood from the first vertex), so values below the sandwich thresholds are
//   exact minima over all triangles (up to float rounding, ~1e-6 voxel).
// - Degenerate triangles (a point, two equal vertices, three distinct collinear vertices) are
//   NOT dropped: math::closestPointOnTriangleToPoint handles coincident vertices explicitly and
//   the edge regions of its region test cover collinear ones, so their distances are the exact
//   point/segment distances.
// validateOccupancy gives OpenVDB the triangles relative to the grid origin (computed in double,
// then rounded to float), with the sub-cell transform minus that origin: the same voxel lattice
// as the export's transform, without losing float precision to a far-away world origin.
#include "brickvox/vdb.h"

#include "brickvox/output_file.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <exception>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <new>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <openvdb/openvdb.h>
#include <openvdb/io/File.h>
#include <openvdb/tools/MeshToVolume.h>

#include "brickvox/grid.h"
#include "brickvox/layout.h"

namespace bvx {

namespace {

using D3 = std::array<double, 3>;

// The sub-cell index transform in a frame whose origin is grid.origin: voxel (i,j,k) has its
// center at (i+0.5, j+0.5, k+0.5) * voxel. `worldOrigin` adds the grid origin back (export).
openvdb::math::Transform::Ptr voxelTransform(double voxel, const glm::vec3& worldOrigin, bool world) {
    openvdb::math::Transform::Ptr xf = openvdb::math::Transform::createLinearTransform(voxel);
    openvdb::Vec3d t(0.5 * voxel);
    if (world) t += openvdb::Vec3d(double(worldOrigin.x), double(worldOrigin.y), double(worldOrigin.z));
    xf->postTranslate(t);
    return xf;
}

// Checks that the brickmap's buffers are consistent with its grid.
Status checkMap(const Brickmap& map) {
    if (Status s = validateGrid(map.grid); !s) return s;
    if (map.brickMask.size() != map.brickCell.size())
        return Status(ErrorCode::InvalidArgument, "brickmap: " + std::to_string(map.brickCell.size()) + " bricks but " +
                                                      std::to_string(map.brickMask.size()) + " brick masks");
    return checkTopLevel(map);
}

// Calls f(i, j, k) for every occupied sub-cell of the whole grid.
template <typename F>
void forEachOccupied(const Brickmap& map, F&& f) {
    const GridDesc& g = map.grid;
    for (std::size_t b = 0; b < map.brickCell.size(); ++b) {
        std::uint64_t m = map.brickMask[b];
        if (!m) continue;
        const layout::uvec3 cc = cellCoord(g, map.brickCell[b]);
        const std::int32_t cx = std::int32_t(cc.x), cy = std::int32_t(cc.y), cz = std::int32_t(cc.z);
        while (m) {
            const std::uint32_t s = std::uint32_t(std::countr_zero(m));
            m &= m - 1;
            const layout::uvec3 sc = layout::bvxSubCoord(s);
            f(4 * cx + std::int32_t(sc.x), 4 * cy + std::int32_t(sc.y), 4 * cz + std::int32_t(sc.z));
        }
    }
}

// Sutherland–Hodgman against one axis-aligned plane: keeps sign * (x[axis] - plane) <= 0.
void clipPlane(const std::vector<D3>& in, std::vector<D3>& out, int axis, double plane, double sign) {
    out.clear();
    const std::size_t n = in.size();
    for (std::size_t i = 0; i < n; ++i) {
        const D3& a = in[i];
        const D3& b = in[(i + 1) % n];
        const double da = sign * (a[axis] - plane), db = sign * (b[axis] - plane);
        const bool ina = da <= 0, inb = db <= 0;
        if (ina) out.push_back(a);
        if (ina != inb) {
            const double t = da / (da - db);
            D3 x;
            for (int j = 0; j < 3; ++j) x[j] = a[j] + t * (b[j] - a[j]);
            x[axis] = plane;
            out.push_back(x);
        }
    }
}

// The mesh given to OpenVDB: map.triangles in the grid-origin frame, restricted to the grid box
// grown by `margin` (world units). Clipping changes no distance below `margin` from a voxel
// center inside the grid (such a closest point lies in the grown box), so it is exact for the
// band that the test uses, and it bounds the work for triangles much larger than the grid.
void buildMesh(const Brickmap& map, double margin, std::vector<openvdb::Vec3s>& points,
               std::vector<openvdb::Vec3I>& tris) {
    const GridDesc& g = map.grid;
    const D3 org{double(g.origin.x), double(g.origin.y), double(g.origin.z)};
    const D3 hi{double(g.cellSize) * g.dims.x, double(g.cellSize) * g.dims.y, double(g.cellSize) * g.dims.z};
    std::vector<D3> poly, tmp;
    auto addPoint = [&](const D3& p) {
        points.emplace_back(float(p[0]), float(p[1]), float(p[2]));
        return openvdb::Index32(points.size() - 1);
    };
    for (const TriRecord& t : map.triangles) {
        D3 v[3];
        for (int i = 0; i < 3; ++i) {
            v[0][i] = double(t.v0[i]) - org[i];
            v[1][i] = double(t.v1[i]) - org[i];
            v[2][i] = double(t.v2[i]) - org[i];
        }
        bool finite = true, inside = true, outside = false;
        for (int i = 0; i < 3; ++i) {
            const double lo = std::min({v[0][i], v[1][i], v[2][i]}), up = std::max({v[0][i], v[1][i], v[2][i]});
            finite = finite && std::isfinite(lo) && std::isfinite(up);
            inside = inside && lo >= -margin && up <= hi[i] + margin;
            outside = outside || up < -margin || lo > hi[i] + margin;
        }
        if (!finite || outside) continue;
        if (inside) {
            const openvdb::Index32 a = addPoint(v[0]), b = addPoint(v[1]), c = addPoint(v[2]);
            tris.emplace_back(a, b, c);
            continue;
        }
        poly.assign(v, v + 3);
        for (int i = 0; i < 3 && !poly.empty(); ++i) {
            clipPlane(poly, tmp, i, -margin, -1.0);
            clipPlane(tmp, poly, i, hi[i] + margin, 1.0);
        }
        if (poly.size() < 3) continue;
        const openvdb::Index32 a = addPoint(poly[0]);
        openvdb::Index32 prev = addPoint(poly[1]);
        for (std::size_t k = 2; k < poly.size(); ++k) {
            const openvdb::Index32 cur = addPoint(poly[k]);
            tris.emplace_back(a, prev, cur);
            prev = cur;
        }
    }
}

std::string describe(const std::exception& e) {
    const std::string what = e.what();
    return what.empty() ? std::string("unknown error") : what;
}

}  // namespace

Status exportVdb(const Brickmap& map, const std::string& path, const VdbExportOptions& opts) {
    if (path.empty()) return Status(ErrorCode::InvalidArgument, "exportVdb: empty path");
    if (Status s = checkMap(map); !s) return s.prefixed(path + ": ");
    // Written by OpenVDB (by name) into a fresh temporary, read back whole (its stream's write errors,
    // a full disk, would otherwise pass unseen), then renamed over `path` (OutputFile).
    auto out = OutputFile::create(path);
    if (!out) return out.status();
    const std::string tmp = out->temporaryPath();
    try {
        openvdb::initialize();
        const GridDesc& g = map.grid;
        const double cell = double(g.cellSize);
        const double h = cell / double(kBrickDim);

        openvdb::BoolGrid::Ptr occ = openvdb::BoolGrid::create(false);
        occ->setName("occupancy");
        occ->setTransform(voxelTransform(h, g.origin, true));
        occ->setGridClass(openvdb::GRID_UNKNOWN);
        occ->setCreator("brickvox");
        {
            openvdb::BoolGrid::Accessor acc = occ->getAccessor();
            forEachOccupied(map, [&](std::int32_t i, std::int32_t j, std::int32_t k) {
                acc.setValueOn(openvdb::Coord(i, j, k), true);
            });
        }
        auto addMeta = [&](openvdb::GridBase& grid) {
            grid.insertMeta("brickvox_cell_size", openvdb::FloatMetadata(g.cellSize));
            grid.insertMeta("brickvox_sub_cell_size", openvdb::FloatMetadata(subCellSize(g)));
            grid.insertMeta("brickvox_origin", openvdb::Vec3SMetadata(openvdb::Vec3s(g.origin.x, g.origin.y, g.origin.z)));
            grid.insertMeta("brickvox_dims", openvdb::Vec3IMetadata(openvdb::Vec3i(int(g.dims.x), int(g.dims.y), int(g.dims.z))));
            grid.insertMeta("brickvox_bricks", openvdb::Int64Metadata(openvdb::Int64(map.brickCount())));
            grid.insertMeta("brickvox_occupied_sub_cells", openvdb::Int64Metadata(openvdb::Int64(map.occupiedSubCells())));
            grid.insertMeta("brickvox_triangles", openvdb::Int64Metadata(openvdb::Int64(map.triangles.size())));
        };
        addMeta(*occ);

        openvdb::GridPtrVec grids;
        grids.push_back(occ);
        if (opts.coarseCells) {
            openvdb::BoolGrid::Ptr cells = openvdb::BoolGrid::create(false);
            cells->setName("cells");
            cells->setTransform(voxelTransform(cell, g.origin, true));
            cells->setGridClass(openvdb::GRID_UNKNOWN);
            cells->setCreator("brickvox");
            openvdb::BoolGrid::Accessor acc = cells->getAccessor();
            for (std::uint64_t c : map.brickCell) {
                const layout::uvec3 cc = cellCoord(g, c);
                acc.setValueOn(openvdb::Coord(std::int32_t(cc.x), std::int32_t(cc.y), std::int32_t(cc.z)), true);
            }
            addMeta(*cells);
            grids.push_back(cells);
        }

        openvdb::MetaMap fileMeta;
        fileMeta.insertMeta("creator", openvdb::StringMetadata("brickvox"));
        {
            openvdb::io::File file(tmp);
            file.write(grids, fileMeta);
            file.close();
        }
        {
            openvdb::io::File check(tmp);
            check.open(false);
            const auto back = check.getGrids();
            check.close();
            if (!back || back->size() != grids.size())
                return Status(ErrorCode::IoError, path + ": the VDB file read back has " + std::to_string(back ? back->size() : 0) +
                                                      " grids, not " + std::to_string(grids.size()) + " (a write failed)");
        }
    } catch (const std::bad_alloc&) {
        return Status(ErrorCode::OutOfMemory, path + ": out of memory while writing the VDB file");
    } catch (const std::exception& e) {
        return Status(ErrorCode::IoError, path + ": " + describe(e) + " (writing or reading back the VDB file)");
    } catch (...) {
        return Status(ErrorCode::IoError, path + ": unknown error while writing the VDB file");
    }
    return out->commit();
}

Result<ValidationCounts> validateOccupancy(const Brickmap& map) {
    if (Status s = checkMap(map); !s) return s;
    try {
        openvdb::initialize();
        const GridDesc& g = map.grid;
        const double h = double(g.cellSize) / double(kBrickDim);
        constexpr float kBandVoxels = 3.0f;
        const double missBelow = (0.5 - kMissTolerance) * h;
        const double spuriousAbove = (std::sqrt(3.0) / 2.0 + kSpuriousTolerance) * h;
        const std::int32_t nx = std::int32_t(g.dims.x * kBrickDim), ny = std::int32_t(g.dims.y * kBrickDim),
                           nz = std::int32_t(g.dims.z * kBrickDim);

        std::vector<openvdb::Vec3s> points;
        std::vector<openvdb::Vec3I> tris;
        const std::vector<openvdb::Vec4I> quads;
        buildMesh(map, (double(kBandVoxels) + 1.0) * h, points, tris);

        const openvdb::math::Transform::Ptr xf = voxelTransform(h, g.origin, false);
        openvdb::FloatGrid::Ptr udf;
        if (!tris.empty())
            udf = openvdb::tools::meshToUnsignedDistanceField<openvdb::FloatGrid>(*xf, points, tris, quads, kBandVoxels);
        else
            udf = openvdb::FloatGrid::create(float(kBandVoxels * h));

        ValidationCounts out;
        // Band voxels inside the grid: nothing closer than h/2 may be empty.
        for (openvdb::FloatGrid::ValueOnCIter it = udf->cbeginValueOn(); it; ++it) {
            if (it.isTileValue()) continue;  // a UDF has no active tiles; be safe anyway
            const openvdb::Coord q = it.getCoord();
            if (q.x() < 0 || q.y() < 0 || q.z() < 0 || q.x() >= nx || q.y() >= ny || q.z() >= nz) continue;
            ++out.checked;
            if (double(*it) < missBelow && !map.subCellOccupied(std::uint32_t(q.x()), std::uint32_t(q.y()), std::uint32_t(q.z())))
                ++out.missed;
        }
        // Occupied voxels: none may be farther than sqrt(3)/2 h; outside the band counts as far.
        openvdb::FloatGrid::ConstAccessor acc = udf->getConstAccessor();
        forEachOccupied(map, [&](std::int32_t i, std::int32_t j, std::int32_t k) {
            float d = 0.0f;
            const bool active = acc.probeValue(openvdb::Coord(i, j, k), d);
            if (!active) {
                ++out.checked;
                d = std::numeric_limits<float>::infinity();
            }
            if (!(double(d) <= spuriousAbove)) ++out.spurious;
        });
        return out;
    } catch (const std::bad_alloc&) {
        return Status(ErrorCode::OutOfMemory, "validateOccupancy: out of memory in OpenVDB");
    } catch (const std::exception& e) {
        return Status(ErrorCode::DeviceError, "validateOccupancy: OpenVDB failed: " + describe(e));
    } catch (...) {
        return Status(ErrorCode::DeviceError, "validateOccupancy: OpenVDB failed with an unknown exception");
    }
}

// Test hook, deliberately not in the public header: reads a .vdb file back with
// openvdb::io::File::getGrids() and describes it as text, so that tests can check an export
// without including or linking OpenVDB themselves (brickvox_vdb links it privately and, because
// FindOpenVDB turns BUILD_SHARED_LIBS on, is a shared library). One line per item:
//   grid NAME VALUETYPE ACTIVEVOXELS
//   meta KEY VALUE                        (the grid's metadata, as MetaMap::str would write it)
//   world I J K X Y Z                     (index-to-world of (0,0,0), (1,0,0), (0,1,0), (0,0,1))
//   voxel I J K VALUE                     (every active voxel; VALUE as written by operator<<)
namespace vdb_testing {
Result<std::string> dumpVdbFile(const std::string& path) {
    try {
        openvdb::initialize();
        openvdb::io::File file(path);
        file.open();
        openvdb::GridPtrVecPtr grids = file.getGrids();
        file.close();
        std::ostringstream os;
        os << std::setprecision(17);
        for (const openvdb::GridBase::Ptr& g : *grids) {
            os << "grid " << g->getName() << ' ' << g->valueType() << ' ' << g->activeVoxelCount() << '\n';
            for (auto it = g->beginMeta(); it != g->endMeta(); ++it)
                os << "meta " << it->first << ' ' << it->second->str() << '\n';
            for (const openvdb::Coord c : {openvdb::Coord(0, 0, 0), openvdb::Coord(1, 0, 0), openvdb::Coord(0, 1, 0),
                                           openvdb::Coord(0, 0, 1)}) {
                const openvdb::Vec3d w = g->indexToWorld(c);
                os << "world " << c.x() << ' ' << c.y() << ' ' << c.z() << ' ' << w.x() << ' ' << w.y() << ' ' << w.z() << '\n';
            }
            if (openvdb::BoolGrid::Ptr b = openvdb::gridPtrCast<openvdb::BoolGrid>(g)) {
                for (auto it = b->cbeginValueOn(); it; ++it) {
                    if (it.isTileValue()) {
                        openvdb::CoordBBox box;
                        it.getBoundingBox(box);
                        for (auto c = box.begin(); c; ++c)
                            os << "voxel " << (*c).x() << ' ' << (*c).y() << ' ' << (*c).z() << ' ' << *it << '\n';
                    } else {
                        const openvdb::Coord c = it.getCoord();
                        os << "voxel " << c.x() << ' ' << c.y() << ' ' << c.z() << ' ' << *it << '\n';
                    }
                }
            }
        }
        return os.str();
    } catch (const std::exception& e) {
        return Status(ErrorCode::IoError, path + ": " + describe(e));
    }
}
}  // namespace vdb_testing

}  // namespace bvx
