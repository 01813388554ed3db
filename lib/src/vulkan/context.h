// The Vulkan device a builder runs on (own or external) and small helpers: buffers, compute
// pipelines from embedded SPIR-V, one-shot command submission, timestamps.
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "brickvox/status.h"
#include "brickvox/vulkan.h"

namespace bvx::vk {

std::string resultString(VkResult r);

// A failed Vulkan call as a Status carrying r (Status::vkResult): OutOfMemory for the out-of-memory
// results, else DeviceError; the message is `message` + ": " + the result's name.
Status vkStatus(VkResult r, const std::string& message);

class Context {
public:
    // Creates (or adopts, for an external device) the device. Requires Vulkan 1.2 and shaderInt64.
    static Result<std::shared_ptr<Context>> create(const VulkanDeviceDesc& desc);
    ~Context();  // destroys only what it created
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    VkInstance instance() const { return mInstance; }
    VkPhysicalDevice physicalDevice() const { return mPhysical; }
    VkDevice device() const { return mDevice; }
    VkQueue queue() const { return mQueue; }
    std::uint32_t queueFamily() const { return mQueueFamily; }
    const VkPhysicalDeviceProperties& properties() const { return mProps; }
    const VkPhysicalDeviceLimits& limits() const { return mProps.limits; }
    std::string deviceName() const { return mProps.deviceName; }
    bool owned() const { return mOwned; }
    // Number of validation messages of severity warning or error seen so far (own device).
    std::uint64_t validationMessages() const { return mMessages.load(); }

    // Memory type with all `required` flags among `typeBits`; UINT32_MAX if none.
    std::uint32_t findMemoryType(std::uint32_t typeBits, VkMemoryPropertyFlags required) const;

private:
    Context() = default;
    static VKAPI_ATTR VkBool32 VKAPI_CALL debugCallback(VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
                                                        const VkDebugUtilsMessengerCallbackDataEXT*, void*);
    bool mOwned = false;
    VkInstance mInstance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT mMessenger = VK_NULL_HANDLE;
    VkPhysicalDevice mPhysical = VK_NULL_HANDLE;
    VkDevice mDevice = VK_NULL_HANDLE;
    VkQueue mQueue = VK_NULL_HANDLE;
    std::uint32_t mQueueFamily = 0;
    VkPhysicalDeviceProperties mProps{};
    VulkanMessageCallback mOnMessage;
    std::atomic<std::uint64_t> mMessages{0};
};

// A storage buffer with its own memory: device-local, or host-visible + coherent and mapped.
struct Buffer {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkDeviceSize size = 0;
    void* mapped = nullptr;
};
enum class MemoryKind { Device, HostVisible };
// Usage always includes STORAGE_BUFFER, TRANSFER_SRC, TRANSFER_DST (plus `extraUsage`).
Result<Buffer> createBuffer(const Context& ctx, VkDeviceSize size, MemoryKind kind, VkBufferUsageFlags extraUsage = 0);
void destroyBuffer(const Context& ctx, Buffer& b);  // resets b; no-op on an empty buffer

// One global memory barrier (no buffer or image barriers): what every pass here needs.
void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags src, VkAccessFlags srcAccess, VkPipelineStageFlags dst,
                   VkAccessFlags dstAccess);

// A compute pipeline with one descriptor set of `bindings` storage buffers (binding 0..n-1) and a
// push-constant block of `pushBytes` bytes.
struct Pipeline {
    VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkPipeline pipeline = VK_NULL_HANDLE;
    std::uint32_t bindings = 0;
};
Result<Pipeline> createPipeline(const Context& ctx, std::span<const std::uint32_t> spirv, std::uint32_t bindings,
                                std::uint32_t pushBytes, const char* name);
void destroyPipeline(const Context& ctx, Pipeline& p);

// A command pool + one primary command buffer + fence, for record-submit-wait cycles.
class Submitter {
public:
    static Result<std::unique_ptr<Submitter>> create(std::shared_ptr<Context> ctx);
    ~Submitter();
    VkCommandBuffer begin();           // resets and begins the command buffer
    Status submitAndWait();            // ends, submits, waits on the fence (error on device loss)
private:
    std::shared_ptr<Context> mCtx;
    VkCommandPool mPool = VK_NULL_HANDLE;
    VkCommandBuffer mCmd = VK_NULL_HANDLE;
    VkFence mFence = VK_NULL_HANDLE;
};

}  // namespace bvx::vk
