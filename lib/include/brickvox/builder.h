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
#include "brickvox/vulkan.h"

namespace bvx {

enum class Backend { Cpu, Vulkan };
const char* toString(Backend b);

// Plain data (as are the other structs of these headers: share them read-only, or copy).
struct BuilderDesc {
    Backend backend = Backend::Cpu;
    unsigned threads = 0;  // CPU backend worker threads; 0 = hardware concurrency
    VulkanDeviceDesc vulkan;  // Vulkan backend: which device, validation

    // Vulkan backend capacities (0 = sized from the first frame). Lists and bricks are counted on
    // the GPU and checked against their buffers there: an overflowing frame is marked incomplete
    // (BuildStats::complete), never written out of bounds, and the buffers grow for a later frame.
    // build() then grows and builds the frame again (rebuildOnOverflow) or fails with the previous
    // result intact; BuildStats::capacityRebuilds says how often. On the record path
    // (vulkan_frame.h) the growth happens when the overflowing frame's statistics arrive.
    std::uint32_t initialCellEntries = 0;
    std::uint32_t initialBricks = 0;
    std::uint32_t initialSubCellEntries = 0;
    bool rebuildOnOverflow = true;
    // Vulkan backend: the ring of frame sets (at least 2). An engine may have this many recorded
    // frames in flight; the result of frame k stays valid until frame k + framesInFlight is
    // recorded. build() alternates between them, so a failed build keeps the previous result.
    std::uint32_t framesInFlight = 2;
};

// Builds one brickmap per frame.
// Usage: auto b = Builder::create(desc); per frame: b->build(meshes, spec); b->result().
// A failed build returns its Status and leaves the previous result intact.
// Thread safety: one thread at a time per Builder, const members included (a Vulkan result()
// downloads on its first call); the CPU backend's worker threads are internal. Distinct Builders
// may run concurrently (Vulkan ones sharing an external VkQueue not: its access is externally
// synchronized).
class Builder {
public:
    static Result<std::unique_ptr<Builder>> create(const BuilderDesc& desc = {});
    virtual ~Builder() = default;

    // Builds the frame. Triangles with a NaN/Inf coordinate are rejected and counted; triangles
    // wholly outside the grid are counted as outside; an index >= vertexCount fails the build.
    virtual Status build(std::span<const MeshView> meshes, const GridSpec& spec) = 0;
    // The last good result on the host. Vulkan: downloaded from the device on the first call after
    // a build (one copy of the result buffers); should that copy fail (device lost), an empty
    // brickmap. Engines that only bind vulkanBuffers() never pay for it.
    virtual const Brickmap& result() const = 0;
    virtual const BuildStats& stats() const = 0;
    virtual Backend backend() const = 0;
    // Vulkan backend: the device-side result buffers for an engine's own shaders; nullptr on CPU.
    virtual const VulkanBrickmapBuffers* vulkanBuffers() const { return nullptr; }
    // Name of the device the builder runs on ("cpu" for the CPU backend).
    virtual std::string deviceName() const { return "cpu"; }
};

}  // namespace bvx
