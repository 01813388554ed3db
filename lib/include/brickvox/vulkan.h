// Vulkan device options for Backend::Vulkan, and the result buffers an engine binds.
#pragma once
#include <cstdint>
#include <functional>
#include <string>

#include <vulkan/vulkan.h>

#include "brickvox/layout.h"

namespace bvx {

enum class VulkanMessageSeverity { Verbose, Info, Warning, Error };
using VulkanMessageCallback = std::function<void(VulkanMessageSeverity, const char* message)>;

// Which device the Vulkan backend runs on.
// Own device (default): brickvox creates an instance and device, preferring a discrete GPU, then
// an integrated one, then a CPU implementation (lavapipe). `deviceIndex` >= 0 or a non-empty
// `deviceName` (case-insensitive substring) picks one instead; the environment variable
// BRICKVOX_DEVICE (an index or a name substring) does the same when both are unset.
// External device: set `instance`, `physicalDevice`, `device`, `queueFamily` and `queue`; brickvox
// uses them and never destroys them. The device must be Vulkan 1.2 with the features shaderInt64
// and scalarBlockLayout enabled, and `queueFamily` must support compute.
// Thread safety: onMessage is called on whichever thread is in a Vulkan call of the builder's
// device (with distinct builders, possibly at once): a callback shared by them must be thread-safe.
struct VulkanDeviceDesc {
    int deviceIndex = -1;
    std::string deviceName;
    bool validation = false;           // enable VK_LAYER_KHRONOS_validation (own device only)
    bool synchronizationValidation = false;  // with validation: also its synchronization (hazard) checks
    VulkanMessageCallback onMessage;   // validation / debug-utils messages (own device only)

    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physicalDevice = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    std::uint32_t queueFamily = 0;
    VkQueue queue = VK_NULL_HANDLE;
    // External device: the features it was created with, as the VkPhysicalDeviceFeatures2 chain given
    // to vkCreateDevice (shaderInt64 in `features`; scalarBlockLayout in a chained
    // VkPhysicalDeviceVulkan12Features or VkPhysicalDeviceScalarBlockLayoutFeatures). Required: Vulkan
    // cannot be asked which features a device has enabled, so brickvox checks this chain and names a
    // missing feature. Read during Builder::create only.
    const VkPhysicalDeviceFeatures2* enabledFeatures = nullptr;
};

// Sanitizer builds (BRICKVOX_SANITIZE=address): keeps the Vulkan drivers and layers loaded in this
// process after vkDestroyInstance (RTLD_NODELETE), so that LeakSanitizer, which runs at exit, still
// sees their globals and can name their frames. Call it after vkCreateInstance when the application
// makes its own instance (brickvox does so for its own). A no-op in other builds. Thread-safe.
void pinVulkanModules();

}  // namespace bvx

namespace bvx {

// One result buffer of the Vulkan backend: bind [offset, offset + size) of `buffer` as a storage
// buffer; its elements are as in brickvox_layout.h / Brickmap. The builder's ranges are never empty,
// so each binds as it is: a list with no elements (a one-level tree's nodeRecords, an empty frame's
// lists) spans 16 bytes that hold nothing; its count (VulkanBrickmapBuffers) is 0.
struct VulkanBufferRange {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceSize offset = 0;
    VkDeviceSize size = 0;
};

// The brickmap on the device. After build(): exact ranges, valid until the builder's ring comes
// round to this slot again (framesInFlight - 1 more builds; a failed build writes another slot, so
// this one stays intact) or the builder's destruction; build() waited for its GPU work. After
// recordBuild() (vulkan_frame.h): this frame's buffers at their capacity (`exact` false, counts 0,
// `grid` unset) — the exact counts and grid are in `frameInfo` (layout::FrameInfo, written on the
// GPU), and the buffers hold the result once the engine's submission has executed. The buffers are
// owned by brickvox's queue family (VK_SHARING_MODE_EXCLUSIVE); an engine reading them from another
// family does a queue family ownership transfer.
// The ten ranges are Brickmap's buffers, in this order (brickvox_trace.glsl binds them at ten
// consecutive bindings): topNodes, cellTriBegin (bricks + 1), cellTris, brickCell (uint64 each), brickMask,
// brickSubBegin (bricks + 1: the first occupied sub-cell of each brick), brickTris,
// triangleRecords (TriRecord), subTriBegin (occupiedSubCells + 1: CSR offsets into brickTris per
// occupied sub-cell), nodeRecords (TreeNode; topNodes and nodeRecords are two ranges of one buffer,
// nodeRecords at offset 12 * BVX_TOP_MAX = 196608).
struct VulkanBrickmapBuffers {
    GridDesc grid{};
    std::uint32_t bricks = 0, cellEntries = 0, subCellEntries = 0, occupiedSubCells = 0, triangles = 0, nodes = 0;
    VulkanBufferRange topNodes, cellTriBegin, cellTris, brickCell, brickMask, brickSubBegin, brickTris, triangleRecords, subTriBegin,
        nodeRecords;
    VulkanBufferRange frameInfo;   // layout::FrameInfo of the frame (brickvox_frame.h)
    std::uint64_t frameIndex = 0;  // the builder frame these buffers hold
    bool exact = false;            // ranges and counts are exact (the frame's statistics were read)
};

}  // namespace bvx
