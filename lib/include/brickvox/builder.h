// The engine-facing entry point: a builder kept across frames.
#pragma once
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "brickvox/brickmap.h"
#include "brickvox/grid.h"
#include "brickvox/mesh.h"
#include "brickvox/stats.h"
#include "brickvox/status.h"

namespace bvx {

enum class Backend { Cpu, Vulkan };
const char* toString(Backend b);

struct BuilderDesc {
    Backend backend = Backend::Cpu;
    unsigned threads = 0;  // CPU backend worker threads; 0 = hardware concurrency
};

// Builds one brickmap per frame.
// Usage: auto b = Builder::create(desc); per frame: b->build(meshes, spec); b->result().
// A failed build returns its Status and leaves the previous result intact.
class Builder {
public:
    static Result<std::unique_ptr<Builder>> create(const BuilderDesc& desc = {});
    virtual ~Builder() = default;

    // Builds the frame. Triangles with a NaN/Inf coordinate are rejected and counted; triangles
    // wholly outside the grid are counted as outside; an index >= vertexCount fails the build.
    virtual Status build(std::span<const MeshView> meshes, const GridSpec& spec) = 0;
    virtual const Brickmap& result() const = 0;
    virtual const BuildStats& stats() const = 0;
    virtual Backend backend() const = 0;
};

}  // namespace bvx
