// Vulkan device options for Backend::Vulkan, and the result buffers an engine binds.
#pragma once
#include <cstdint>
#include <functional>
#include <string>

#include <vulkan/vulkan.h>

namespace bvx {

enum class VulkanMessageSeverity { Verbose, Info, Warning, Error };
using VulkanMessageCallback = std::function<void(VulkanMessageSeverity, const char* message)>;

// Which device the Vulkan backend runs on.
// Own device (default): brickvox creates an instance and device, preferring a discrete GPU, then
// an integrated one, then a CPU implementation (lavapipe). `deviceIndex` >= 0 or a non-empty
// `deviceName` (case-insensitive substring) picks one instead; the environment variable
// BRICKVOX_DEVICE (an index or a name substring) does the same when both are unset.
// External device: set `instance`, `physicalDevice`, `device`, `queueFamily` and `queue`; brickvox
// uses them and never destroys them. The device must have been created with Vulkan 1.2, the
// features shaderInt64 and bufferDeviceAddress unused/optional, and a compute-capable queue.
struct VulkanDeviceDesc {
    int deviceIndex = -1;
    std::string deviceName;
    bool validation = false;           // enable VK_LAYER_KHRONOS_validation (own device only)
    VulkanMessageCallback onMessage;   // validation / debug-utils messages (own device only)

    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physicalDevice = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    std::uint32_t queueFamily = 0;
    VkQueue queue = VK_NULL_HANDLE;
};

}  // namespace bvx
