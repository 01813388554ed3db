// The viewer's Vulkan device, made the way an engine makes its own: one graphics+compute queue,
// the features brickvox needs (Vulkan 1.2, shaderInt64, scalarBlockLayout, hostQueryReset), a
// swapchain extension when there is a window, and the validation layer on request. brickvox gets
// it as an external device (VulkanDeviceDesc).
#pragma once
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include <brickvox/status.h>
#include <brickvox/vulkan.h>

namespace viewer {

struct Buffer {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkDeviceSize size = 0;
    void* mapped = nullptr;  // host-visible buffers only
};

struct Image {
    VkImage image = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
    VkFormat format = VK_FORMAT_UNDEFINED;
};

struct GpuDesc {
    bool validation = false;  // the Khronos layer with its synchronization checks; messages are counted
    std::vector<const char*> instanceExtensions;  // e.g. glfwGetRequiredInstanceExtensions()
    bool swapchain = false;
    int deviceIndex = -1;  // -1: prefer a discrete GPU, then integrated, then a CPU device
};

class Gpu {
public:
    Gpu() = default;
    Gpu(const Gpu&) = delete;
    Gpu& operator=(const Gpu&) = delete;
    ~Gpu();

    // The instance (and the validation messenger); then, once a window has set `surface` (or
    // without one), createDevice picks a device whose queue can present to it.
    bvx::Status create(const GpuDesc& desc);
    VkSurfaceKHR surface = VK_NULL_HANDLE;  // destroyed with the Gpu
    bvx::Status createDevice(const GpuDesc& desc);
    void destroy();

    bvx::VulkanDeviceDesc externalDesc() const;  // for bvx::BuilderDesc::vulkan

    bvx::Status createBuffer(VkDeviceSize size, VkBufferUsageFlags usage, bool hostVisible, Buffer& out) const;
    void destroyBuffer(Buffer& b) const;
    bvx::Status createImage(std::uint32_t w, std::uint32_t h, VkFormat format, VkImageUsageFlags usage,
                            VkImageAspectFlags aspect, Image& out) const;
    void destroyImage(Image& img) const;
    bvx::Status createShader(const std::uint32_t* code, std::size_t bytes, VkShaderModule& out) const;

    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    std::uint32_t family = 0;
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};  // as given to vkCreateDevice (externalDesc)
    VkPhysicalDeviceProperties props{};
    std::atomic<int> validationMessages{0};

private:
    VkDebugUtilsMessengerEXT mMessenger = VK_NULL_HANDLE;
    std::uint32_t memoryType(std::uint32_t bits, VkMemoryPropertyFlags want) const;
    bvx::Status allocate(const VkMemoryRequirements& req, VkMemoryPropertyFlags want, const char* what, VkDeviceMemory& out) const;
};

bvx::Status vkError(const char* what, VkResult r);

}  // namespace viewer
