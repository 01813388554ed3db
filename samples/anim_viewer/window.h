// The window: GLFW, a Vulkan surface and swapchain (recreated on resize or a vsync change), and
// the present of the renderer's output image (a blit into the acquired swapchain image).
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include <vulkan/vulkan.h>

#include "gpu.h"

struct GLFWwindow;

namespace viewer {

class Window {
public:
    // Fails with a message that suggests --headless when no display can be opened.
    static bvx::Result<std::unique_ptr<Window>> open(std::uint32_t width, std::uint32_t height, const char* title);
    ~Window();

    std::vector<const char*> instanceExtensions() const;  // what the surface needs
    bvx::Status createSurface(Gpu& gpu);
    // (Re)creates the swapchain at the framebuffer's size; vsync: FIFO, else MAILBOX/IMMEDIATE.
    bvx::Status createSwapchain(Gpu& gpu, bool vsync, std::uint32_t slots);
    void destroySwapchain(Gpu& gpu);

    // Acquires the next image for frame slot `slot` (its semaphore). false: the swapchain is out
    // of date (recreate it), or an error in `status`.
    bool acquire(Gpu& gpu, std::uint32_t slot, std::uint32_t& image, bvx::Status& status);
    // Records the blit of `src` (TRANSFER_SRC_OPTIMAL, width x height) into swapchain image `image`.
    void recordPresentCopy(VkCommandBuffer cmd, VkImage src, std::uint32_t width, std::uint32_t height, std::uint32_t image);
    // The submit's wait and signal semaphores for this slot / image.
    VkSemaphore acquired(std::uint32_t slot) const { return mAcquired[slot]; }
    VkSemaphore rendered(std::uint32_t image) const { return mRendered[image]; }
    // Presents; false when the swapchain must be recreated.
    bool present(Gpu& gpu, std::uint32_t image);

    GLFWwindow* handle() const { return mWindow; }
    VkExtent2D extent() const { return mExtent; }
    bool shouldClose() const;
    bool vsync() const { return mVsync; }
    const char* presentModeName() const;

private:
    GLFWwindow* mWindow = nullptr;
    VkSwapchainKHR mSwapchain = VK_NULL_HANDLE;
    VkExtent2D mExtent{};
    VkFormat mFormat = VK_FORMAT_UNDEFINED;
    VkPresentModeKHR mMode = VK_PRESENT_MODE_FIFO_KHR;
    bool mVsync = true;
    std::vector<VkImage> mImages;
    std::vector<VkSemaphore> mAcquired, mRendered;
    Gpu* mGpu = nullptr;
};

}  // namespace viewer
