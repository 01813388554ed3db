#include "window.h"

#include <algorithm>
#include <string>

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

namespace viewer {

bvx::Result<std::unique_ptr<Window>> Window::open(std::uint32_t width, std::uint32_t height, const char* title) {
    if (!glfwInit()) {
        const char* why = nullptr;
        glfwGetError(&why);
        return bvx::Status(bvx::ErrorCode::Unsupported, std::string("cannot open a window (") + (why ? why : "no display") +
                                                            "); use --headless to render PNG frames without a display, or run under xvfb-run");
    }
    if (!glfwVulkanSupported()) {
        glfwTerminate();
        return bvx::Status(bvx::ErrorCode::Unsupported, "GLFW finds no Vulkan loader for windows; use --headless");
    }
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
    auto w = std::unique_ptr<Window>(new Window());
    w->mWindow = glfwCreateWindow(int(width), int(height), title, nullptr, nullptr);
    if (!w->mWindow) {
        glfwTerminate();
        return bvx::Status(bvx::ErrorCode::Unsupported, "cannot create a window; use --headless");
    }
    return w;
}

Window::~Window() {
    if (mGpu) destroySwapchain(*mGpu);
    if (mWindow) glfwDestroyWindow(mWindow);
    glfwTerminate();
}

std::vector<const char*> Window::instanceExtensions() const {
    std::uint32_t n = 0;
    const char** e = glfwGetRequiredInstanceExtensions(&n);
    return std::vector<const char*>(e, e + n);
}

bvx::Status Window::createSurface(Gpu& gpu) {
    if (VkResult r = glfwCreateWindowSurface(gpu.instance, mWindow, nullptr, &gpu.surface); r != VK_SUCCESS)
        return vkError("glfwCreateWindowSurface", r);
    return bvx::Status::ok();
}

bool Window::shouldClose() const { return glfwWindowShouldClose(mWindow); }

const char* Window::presentModeName() const {
    switch (mMode) {
        case VK_PRESENT_MODE_IMMEDIATE_KHR: return "immediate";
        case VK_PRESENT_MODE_MAILBOX_KHR: return "mailbox";
        case VK_PRESENT_MODE_FIFO_RELAXED_KHR: return "fifo-relaxed";
        default: return "fifo (vsync)";
    }
}

void Window::destroySwapchain(Gpu& gpu) {
    if (!gpu.device) return;
    vkDeviceWaitIdle(gpu.device);
    for (VkSemaphore s : mAcquired) vkDestroySemaphore(gpu.device, s, nullptr);
    for (VkSemaphore s : mRendered) vkDestroySemaphore(gpu.device, s, nullptr);
    mAcquired.clear();
    mRendered.clear();
    if (mSwapchain) vkDestroySwapchainKHR(gpu.device, mSwapchain, nullptr);
    mSwapchain = VK_NULL_HANDLE;
}

bvx::Status Window::createSwapchain(Gpu& gpu, bool vsync, std::uint32_t slots) {
    mGpu = &gpu;
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(mWindow, &fw, &fh);
    while ((fw == 0 || fh == 0) && !glfwWindowShouldClose(mWindow)) {  // minimized: wait
        glfwWaitEvents();
        glfwGetFramebufferSize(mWindow, &fw, &fh);
    }
    VkSurfaceCapabilitiesKHR caps;
    vkGetPhysicalDeviceSurfaceCapabilitiesKHR(gpu.physical, gpu.surface, &caps);
    std::uint32_t n = 0;
    vkGetPhysicalDeviceSurfaceFormatsKHR(gpu.physical, gpu.surface, &n, nullptr);
    std::vector<VkSurfaceFormatKHR> formats(n);
    vkGetPhysicalDeviceSurfaceFormatsKHR(gpu.physical, gpu.surface, &n, formats.data());
    if (formats.empty()) return bvx::Status(bvx::ErrorCode::Unsupported, "the window surface offers no formats");
    // The output image is sRGB-encoded already: a UNORM swapchain format takes it unchanged.
    VkSurfaceFormatKHR chosen = formats[0];
    for (auto f : formats)
        if (f.format == VK_FORMAT_B8G8R8A8_UNORM || f.format == VK_FORMAT_R8G8B8A8_UNORM) chosen = f;
    vkGetPhysicalDeviceSurfacePresentModesKHR(gpu.physical, gpu.surface, &n, nullptr);
    std::vector<VkPresentModeKHR> modes(n);
    vkGetPhysicalDeviceSurfacePresentModesKHR(gpu.physical, gpu.surface, &n, modes.data());
    mMode = VK_PRESENT_MODE_FIFO_KHR;
    if (!vsync)
        for (VkPresentModeKHR want : {VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_IMMEDIATE_KHR})
            if (mMode == VK_PRESENT_MODE_FIFO_KHR && std::find(modes.begin(), modes.end(), want) != modes.end()) mMode = want;
    mVsync = mMode == VK_PRESENT_MODE_FIFO_KHR;
    if (fw == 0 || fh == 0) fw = fh = 16;  // closed while minimized: any valid size
    mExtent = caps.currentExtent.width != UINT32_MAX ? caps.currentExtent : VkExtent2D{std::uint32_t(fw), std::uint32_t(fh)};
    mExtent.width = std::clamp(mExtent.width, caps.minImageExtent.width, caps.maxImageExtent.width);
    mExtent.height = std::clamp(mExtent.height, caps.minImageExtent.height, caps.maxImageExtent.height);
    if (!(caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_DST_BIT))
        return bvx::Status(bvx::ErrorCode::Unsupported, "the window's swapchain images cannot be transfer destinations");

    VkSwapchainKHR old = mSwapchain;
    VkSwapchainCreateInfoKHR ci{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
    ci.surface = gpu.surface;
    ci.minImageCount = std::max(caps.minImageCount, 2u);
    if (caps.maxImageCount) ci.minImageCount = std::min(ci.minImageCount + 1, caps.maxImageCount);
    ci.imageFormat = chosen.format;
    ci.imageColorSpace = chosen.colorSpace;
    ci.imageExtent = mExtent;
    ci.imageArrayLayers = 1;
    ci.imageUsage = VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    ci.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
    ci.preTransform = caps.currentTransform;
    ci.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
    for (VkCompositeAlphaFlagBitsKHR a : {VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR, VK_COMPOSITE_ALPHA_INHERIT_BIT_KHR,
                                          VK_COMPOSITE_ALPHA_PRE_MULTIPLIED_BIT_KHR, VK_COMPOSITE_ALPHA_POST_MULTIPLIED_BIT_KHR})
        if (caps.supportedCompositeAlpha & a) {
            ci.compositeAlpha = a;
            break;
        }
    ci.presentMode = mMode;
    ci.clipped = VK_TRUE;
    ci.oldSwapchain = old;
    VkSwapchainKHR sc;
    if (VkResult r = vkCreateSwapchainKHR(gpu.device, &ci, nullptr, &sc); r != VK_SUCCESS) return vkError("vkCreateSwapchainKHR", r);
    destroySwapchain(gpu);
    mSwapchain = sc;
    mFormat = chosen.format;
    vkGetSwapchainImagesKHR(gpu.device, mSwapchain, &n, nullptr);
    mImages.resize(n);
    vkGetSwapchainImagesKHR(gpu.device, mSwapchain, &n, mImages.data());
    VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    mAcquired.resize(slots);
    for (auto& s : mAcquired) vkCreateSemaphore(gpu.device, &si, nullptr, &s);
    mRendered.resize(n);
    for (auto& s : mRendered) vkCreateSemaphore(gpu.device, &si, nullptr, &s);
    return bvx::Status::ok();
}

bool Window::acquire(Gpu& gpu, std::uint32_t slot, std::uint32_t& image, bvx::Status& status) {
    VkResult r = vkAcquireNextImageKHR(gpu.device, mSwapchain, UINT64_MAX, mAcquired[slot], VK_NULL_HANDLE, &image);
    if (r == VK_ERROR_OUT_OF_DATE_KHR) return false;
    if (r != VK_SUCCESS && r != VK_SUBOPTIMAL_KHR) {
        status = vkError("vkAcquireNextImageKHR", r);
        return false;
    }
    return true;
}

void Window::recordPresentCopy(VkCommandBuffer cmd, VkImage src, std::uint32_t width, std::uint32_t height, std::uint32_t image) {
    VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    b.srcAccessMask = 0;
    b.dstAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    b.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    b.newLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = mImages[image];
    b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    // The acquire semaphore is waited at the transfer stage.
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0, nullptr, 1, &b);
    VkImageBlit blit{};
    blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    blit.srcOffsets[1] = {int(width), int(height), 1};
    blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    blit.dstOffsets[1] = {int(mExtent.width), int(mExtent.height), 1};
    vkCmdBlitImage(cmd, src, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, mImages[image], VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit,
                   VK_FILTER_LINEAR);
    b.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    b.dstAccessMask = 0;
    b.oldLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    b.newLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, 0, 0, nullptr, 0, nullptr, 1, &b);
}

bool Window::present(Gpu& gpu, std::uint32_t image) {
    VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    pi.waitSemaphoreCount = 1;
    pi.pWaitSemaphores = &mRendered[image];
    pi.swapchainCount = 1;
    pi.pSwapchains = &mSwapchain;
    pi.pImageIndices = &image;
    VkResult r = vkQueuePresentKHR(gpu.queue, &pi);
    return r == VK_SUCCESS;
}

}  // namespace viewer
