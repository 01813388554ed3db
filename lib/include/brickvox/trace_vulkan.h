// The 3D-DDA tracer on the GPU (shaders/trace.comp over the public brickvox_trace.glsl): same walk and same answers as traceRays(),
// reading the Vulkan builder's result buffers in place.
#pragma once
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include <vulkan/vulkan.h>

#include "brickvox/builder.h"
#include "brickvox/status.h"
#include "brickvox/trace.h"
#include "brickvox/vulkan.h"

namespace bvx {

// Thread safety: one thread at a time per tracer, and not while its builder builds (they share the
// builder's VkQueue); tracers of distinct builders may run concurrently.
class VulkanTracer {
public:
    // Creates a tracer on the device and queue of `builder`, which must have Backend::Vulkan and
    // must outlive the tracer. Fails with InvalidArgument for another backend.
    static Result<std::unique_ptr<VulkanTracer>> create(const Builder& builder);
    ~VulkanTracer();
    VulkanTracer(const VulkanTracer&) = delete;
    VulkanTracer& operator=(const VulkanTracer&) = delete;

    // Host path: uploads `rays`, traces them through the builder's current result, waits, and
    // downloads out[i] for rays[i] (and the per-ray costs when `costs` is not empty). Same
    // preconditions and results as traceRays(); options.threads is ignored.
    // Fails (out untouched) when the builder has no result, out.size() < rays.size(),
    // costs is neither empty nor >= rays.size(), or the device fails.
    // Submits on the builder's queue: not concurrently with build() or another trace() (VkQueue
    // access is externally synchronized).
    Status trace(std::span<const Ray> rays, std::span<Hit> out, const TraceOptions& options, TraceStats* stats = nullptr,
                 std::span<RayCost> costs = {});

    // Device path, for engines: records into `cmd` (a compute-capable command buffer of the
    // builder's queue family, in the recording state) one dispatch that traces `rayCount` Rays from
    // `rays` into Hits in `hits` (and RayCosts into `costs` when costs->buffer is set) through the
    // brickmap `map` (normally *builder.vulkanBuffers()). No copies, no submission, no barriers:
    //  - before: writes to `rays` must be made visible to VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT /
    //    VK_ACCESS_SHADER_READ_BIT (e.g. a pipeline barrier after the pass that fills them), and
    //    earlier reads/writes of `hits`/`costs` must be ordered before this shader's writes;
    //  - the brickmap: build() has returned (its last compute barrier covers later submissions on
    //    its queue), and the next-but-one build() must not start before this dispatch completes
    //    (the builder double-buffers); another queue family needs an ownership transfer;
    //  - after: a barrier from COMPUTE_SHADER / SHADER_WRITE to the stage that reads the hits.
    // Buffers need VK_BUFFER_USAGE_STORAGE_BUFFER_BIT and hold rayCount records from their offsets
    // (offsets aligned to minStorageBufferOffsetAlignment).
    // Descriptor sets: each call writes the next of kRecordSlots descriptor sets in rotation. The
    // command buffer recorded by a call stays valid (and may be submitted again) until kRecordSlots
    // further record() calls, and its last submission must have completed by then: per-frame
    // recording with a few calls per frame and a few frames in flight fits easily. Not thread-safe
    // (neither is trace()). Fails without recording, and without taking a slot, on bad arguments.
    Status record(VkCommandBuffer cmd, const VulkanBrickmapBuffers& map, const VulkanBufferRange& rays,
                  const VulkanBufferRange& hits, std::uint32_t rayCount, const TraceOptions& options,
                  const VulkanBufferRange* costs = nullptr);
    static constexpr std::uint32_t kRecordSlots = 64;

    // GPU time of the last host-path dispatch from timestamps, in ms (0 when the queue has none).
    double lastDispatchMs() const;
    std::string deviceName() const;

    struct Impl;

private:
    explicit VulkanTracer(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> mImpl;
};

}  // namespace bvx
