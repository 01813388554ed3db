// The hybrid renderer on the per-frame brickmap: primary visibility rasterized into a G-buffer
// (position, normal, albedo, triangle id) from the brickmap's own triangles, then secondary rays
// traced from it through the brickmap in compute passes (shadows, ambient occlusion, one-bounce
// reflections, each with a step cap), then a composite with the overlay. Everything is recorded
// into the caller's command buffer after the frame's build; nothing here submits or waits.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include <brickvox/vulkan.h>
#include <brickvox_frame.h>

#include "gpu.h"
#include "shaders/viewer_layout.h"

namespace viewer {

struct FrameParams {
    mat4 viewProj{1.0f};
    ViewPush push{};
    std::uint32_t triangles = 0;  // triangles of the frame (TriRecords to rasterize)
};

// GPU time of the viewer's passes of one frame, in ms, and the ray totals.
struct PassTimes {
    double raster = 0, shadow = 0, ao = 0, reflect = 0, composite = 0;
    RayCounters rays{};
    bool valid = false;
};

// What the check reads back for one frame: the G-buffer samples and the GPU's ray results.
struct FrameReadback {
    std::vector<vec4> position, normal;
    std::vector<std::uint32_t> triangle;  // id + 1, 0 = background
    std::vector<PixelRays> pixels;
    std::uint8_t frameInfo[sizeof(bvx::layout::FrameInfo)]{};
};

class Renderer {
public:
    explicit Renderer(Gpu& gpu) : mGpu(gpu) {}
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // Pipelines and per-slot objects for `slots` frames in flight; `gbufferReadback`: room to copy
    // the G-buffer and ray results out (the check).
    bvx::Status create(std::uint32_t slots, bool gbufferReadback);
    // (Re)creates the size-dependent images; waits for the device when they exist already. A size
    // beyond the device's limits (image dimensions, storage buffer range) is an error naming the limit.
    bvx::Status resize(std::uint32_t width, std::uint32_t height);
    std::uint32_t width() const { return mWidth; }
    std::uint32_t height() const { return mHeight; }

    // Records the frame's passes into `cmd` (outside a render pass, after the brickmap's recorded
    // build, whose final barrier makes `map` readable), reading `map` (this frame's buffers).
    // The overlay text coverage (overlayWidth x overlayHeight bytes) is copied into the slot's
    // host-visible buffer now. Afterwards the output image is in TRANSFER_SRC_OPTIMAL.
    // `readback`: also copy the image (and, with `gbuffer`, the G-buffer and ray results) into
    // the slot's host buffers, to be read with image()/readback() after the slot's fence.
    bvx::Status record(VkCommandBuffer cmd, std::uint32_t slot, const bvx::VulkanBrickmapBuffers& map, const FrameParams& params,
                       const std::vector<std::uint8_t>& overlay, bool readback, bool gbuffer);
    VkImage outputImage() const { return mOutput.image; }

    // After the slot's fence has signalled (its frame done): timings and counters of that frame,
    // its image as RGBA8 rows, and the check data.
    PassTimes times(std::uint32_t slot);
    void image(std::uint32_t slot, std::vector<std::uint8_t>& rgba) const;
    void readback(std::uint32_t slot, FrameReadback& out) const;

private:
    struct Slot {
        VkDescriptorSet graphicsSet = VK_NULL_HANDLE, computeSet = VK_NULL_HANDLE;
        VkQueryPool queries = VK_NULL_HANDLE;
        Buffer overlay, counters, image, gbuffer;
        bool used = false;
    };
    bvx::Status createPipelines();
    bvx::Status createTargets();
    void destroyTargets();
    void writeSets(Slot& s, const bvx::VulkanBrickmapBuffers& map);

    Gpu& mGpu;
    std::uint32_t mWidth = 0, mHeight = 0;
    std::vector<Slot> mSlots;
    VkDescriptorSetLayout mGraphicsLayout = VK_NULL_HANDLE, mComputeLayout = VK_NULL_HANDLE;
    VkPipelineLayout mGraphicsPipeLayout = VK_NULL_HANDLE, mComputePipeLayout = VK_NULL_HANDLE;
    VkDescriptorPool mPool = VK_NULL_HANDLE;
    VkRenderPass mRenderPass = VK_NULL_HANDLE;
    VkPipeline mRaster = VK_NULL_HANDLE;
    std::array<VkPipeline, 4> mCompute{};  // shadow, ao, reflect, composite
    Image mPos, mNormal, mAlbedo, mTri, mDepth, mOutput;
    Buffer mPixels;
    VkFramebuffer mFramebuffer = VK_NULL_HANDLE;
    double mTimestampMs = 0;
    bool mGbufferReadback = false;
};

}  // namespace viewer
