// Vulkan context: own device with validation, buffers, a compute dispatch, an external device,
// device selection errors. Runs on any Vulkan 1.2 device; lavapipe (Mesa, CPU) in CI.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "vulkan/context.h"
// glslangValidator output; it does not include <cstdint> itself.
#include "test_fill_spv.h"
#include "vk_test.h"

using namespace bvx;
using namespace bvx::vk;

namespace {

// A Vulkan info struct with sType (and pNext) set, the rest zero.
template <typename T>
T vkStruct(VkStructureType type, void* next = nullptr) {
    T v{};
    v.sType = type;
    v.pNext = next;
    return v;
}

struct MessageLog {
    std::mutex mutex;
    std::vector<std::string> messages;
    void add(VulkanMessageSeverity s, const char* m) {
        std::lock_guard<std::mutex> lock(mutex);
        static const char* names[] = {"verbose", "info", "warning", "error"};
        messages.push_back(std::string(names[static_cast<int>(s)]) + ": " + m);
    }
    std::string all() {
        std::lock_guard<std::mutex> lock(mutex);
        std::string s;
        for (auto& m : messages) s += m + "\n";
        return s;
    }
};

VulkanDeviceDesc validationDesc(const std::shared_ptr<MessageLog>& log) {
    VulkanDeviceDesc d;
    d.validation = true;
    d.onMessage = [log](VulkanMessageSeverity s, const char* m) { log->add(s, m); };
    return d;
}

// Restores an environment variable when it goes out of scope.
class EnvGuard {
public:
    explicit EnvGuard(const char* name) : mName(name) {
        if (const char* v = std::getenv(name)) mOld = v;
    }
    ~EnvGuard() {
        if (mOld) setenv(mName, mOld->c_str(), 1);
        else unsetenv(mName);
    }

private:
    const char* mName;
    std::optional<std::string> mOld;
};

}  // namespace

TEST(VulkanContext, OwnDeviceWithValidation) {
    auto log = std::make_shared<MessageLog>();
    auto ctx = Context::create(validationDesc(log));
    ASSERT_TRUE(ctx.isOk()) << ctx.status().message();
    auto& c = *ctx;
    EXPECT_TRUE(c->owned());
    EXPECT_FALSE(c->deviceName().empty());
    EXPECT_NE(c->instance(), VK_NULL_HANDLE);
    EXPECT_NE(c->physicalDevice(), VK_NULL_HANDLE);
    EXPECT_NE(c->device(), VK_NULL_HANDLE);
    EXPECT_NE(c->queue(), VK_NULL_HANDLE);
    EXPECT_GE(c->properties().apiVersion, VK_API_VERSION_1_2);
    EXPECT_GT(c->limits().maxComputeWorkGroupCount[0], 0u);
    std::printf("device: %s\n", c->deviceName().c_str());
    ASSERT_EQ(c->validationMessages(), 0u) << log->all();
}

TEST(VulkanContext, Buffers) {
    auto log = std::make_shared<MessageLog>();
    auto ctx = Context::create(validationDesc(log));
    ASSERT_TRUE(ctx.isOk()) << ctx.status().message();
    const Context& c = **ctx;

    auto host = createBuffer(c, 1024 * sizeof(std::uint32_t), MemoryKind::HostVisible);
    ASSERT_TRUE(host.isOk()) << host.status().message();
    ASSERT_NE(host->mapped, nullptr);
    EXPECT_EQ(host->size, 1024 * sizeof(std::uint32_t));
    auto* p = static_cast<std::uint32_t*>(host->mapped);
    for (std::uint32_t i = 0; i < 1024; ++i) p[i] = i * 7u + 1u;
    for (std::uint32_t i = 0; i < 1024; ++i) ASSERT_EQ(p[i], i * 7u + 1u);

    auto dev = createBuffer(c, 1 << 20, MemoryKind::Device, VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT);
    ASSERT_TRUE(dev.isOk()) << dev.status().message();
    EXPECT_NE(dev->buffer, VK_NULL_HANDLE);
    EXPECT_NE(dev->memory, VK_NULL_HANDLE);

    auto empty = createBuffer(c, 0, MemoryKind::Device);  // allocates at least 16 bytes
    ASSERT_TRUE(empty.isOk()) << empty.status().message();
    EXPECT_NE(empty->buffer, VK_NULL_HANDLE);
    auto emptyHost = createBuffer(c, 0, MemoryKind::HostVisible);
    ASSERT_TRUE(emptyHost.isOk()) << emptyHost.status().message();

    auto huge = createBuffer(c, VkDeviceSize(1) << 50, MemoryKind::Device);  // 1 PiB
    ASSERT_FALSE(huge.isOk());
    EXPECT_EQ(huge.status().code(), ErrorCode::OutOfMemory) << huge.status().message();
    EXPECT_FALSE(huge.status().message().empty());

    destroyBuffer(c, *host);
    EXPECT_EQ(host->buffer, VK_NULL_HANDLE);
    EXPECT_EQ(host->mapped, nullptr);
    destroyBuffer(c, *host);  // no-op on an empty buffer
    destroyBuffer(c, *dev);
    destroyBuffer(c, *empty);
    destroyBuffer(c, *emptyHost);
    Buffer none;
    destroyBuffer(c, none);
    ASSERT_EQ(c.validationMessages(), 0u) << log->all();
}

TEST(VulkanContext, ComputeDispatch) {
    auto log = std::make_shared<MessageLog>();
    auto ctxr = Context::create(validationDesc(log));
    ASSERT_TRUE(ctxr.isOk()) << ctxr.status().message();
    std::shared_ptr<Context> ctx = *ctxr;
    const Context& c = *ctx;
    VkDevice dev = c.device();

    const std::uint32_t n = 10000;  // not a multiple of the work-group size (64)
    auto pipe = createPipeline(c, std::span<const std::uint32_t>(test_fill_spv, sizeof(test_fill_spv) / 4), 1,
                               sizeof(std::uint32_t), "test_fill");
    ASSERT_TRUE(pipe.isOk()) << pipe.status().message();
    EXPECT_EQ(pipe->bindings, 1u);

    auto devBuf = createBuffer(c, (n + 64) * sizeof(std::uint32_t), MemoryKind::Device);
    auto hostBuf = createBuffer(c, (n + 64) * sizeof(std::uint32_t), MemoryKind::HostVisible);
    ASSERT_TRUE(devBuf.isOk()) << devBuf.status().message();
    ASSERT_TRUE(hostBuf.isOk()) << hostBuf.status().message();

    VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2};
    auto dpci = vkStruct<VkDescriptorPoolCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO);
    dpci.maxSets = 2;
    dpci.poolSizeCount = 1;
    dpci.pPoolSizes = &ps;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    ASSERT_EQ(vkCreateDescriptorPool(dev, &dpci, nullptr, &pool), VK_SUCCESS);
    VkDescriptorSetLayout layouts[2] = {pipe->setLayout, pipe->setLayout};
    auto dsai = vkStruct<VkDescriptorSetAllocateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO);
    dsai.descriptorPool = pool;
    dsai.descriptorSetCount = 2;
    dsai.pSetLayouts = layouts;
    VkDescriptorSet sets[2] = {};
    ASSERT_EQ(vkAllocateDescriptorSets(dev, &dsai, sets), VK_SUCCESS);
    VkDescriptorBufferInfo infos[2] = {{devBuf->buffer, 0, VK_WHOLE_SIZE}, {hostBuf->buffer, 0, VK_WHOLE_SIZE}};
    VkWriteDescriptorSet writes[2] = {};
    for (int i = 0; i < 2; ++i) {
        writes[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
        writes[i].dstSet = sets[i];
        writes[i].dstBinding = 0;
        writes[i].descriptorCount = 1;
        writes[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        writes[i].pBufferInfo = &infos[i];
    }
    vkUpdateDescriptorSets(dev, 2, writes, 0, nullptr);

    auto sub = Submitter::create(ctx);
    ASSERT_TRUE(sub.isOk()) << sub.status().message();

    auto* out = static_cast<std::uint32_t*>(hostBuf->mapped);
    const std::uint32_t sentinel = 0xDEADBEEFu;

    // 1) Dispatch straight into the host-visible buffer.
    for (std::uint32_t i = 0; i < n + 64; ++i) out[i] = sentinel;
    {
        VkCommandBuffer cmd = (*sub)->begin();
        ASSERT_NE(cmd, VK_NULL_HANDLE);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipe->pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipe->layout, 0, 1, &sets[1], 0, nullptr);
        vkCmdPushConstants(cmd, pipe->layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(n), &n);
        vkCmdDispatch(cmd, (n + 63) / 64, 1, 1);
        auto mb = vkStruct<VkMemoryBarrier>(VK_STRUCTURE_TYPE_MEMORY_BARRIER);
        mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
        mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr,
                             0, nullptr);
        Status s = (*sub)->submitAndWait();
        ASSERT_TRUE(s.isOk()) << s.message();
    }
    for (std::uint32_t i = 0; i < n; ++i) ASSERT_EQ(out[i], i * 3u) << "at " << i;
    for (std::uint32_t i = n; i < n + 64; ++i) ASSERT_EQ(out[i], sentinel) << "at " << i;

    // 2) Reuse the submitter: dispatch into the device buffer and copy it back.
    const std::uint32_t m = n / 2;
    for (std::uint32_t i = 0; i < n + 64; ++i) out[i] = sentinel;
    {
        VkCommandBuffer cmd = (*sub)->begin();
        ASSERT_NE(cmd, VK_NULL_HANDLE);
        vkCmdFillBuffer(cmd, devBuf->buffer, 0, VK_WHOLE_SIZE, 0);
        auto fillToShader = vkStruct<VkMemoryBarrier>(VK_STRUCTURE_TYPE_MEMORY_BARRIER);
        fillToShader.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
        fillToShader.dstAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_SHADER_READ_BIT;
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1,
                             &fillToShader, 0, nullptr, 0, nullptr);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipe->pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipe->layout, 0, 1, &sets[0], 0, nullptr);
        vkCmdPushConstants(cmd, pipe->layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(m), &m);
        vkCmdDispatch(cmd, (n + 63) / 64, 1, 1);
        auto shaderToCopy = vkStruct<VkMemoryBarrier>(VK_STRUCTURE_TYPE_MEMORY_BARRIER);
        shaderToCopy.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
        shaderToCopy.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 1,
                             &shaderToCopy, 0, nullptr, 0, nullptr);
        VkBufferCopy region{0, 0, (n + 64) * sizeof(std::uint32_t)};
        vkCmdCopyBuffer(cmd, devBuf->buffer, hostBuf->buffer, 1, &region);
        auto copyToHost = vkStruct<VkMemoryBarrier>(VK_STRUCTURE_TYPE_MEMORY_BARRIER);
        copyToHost.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
        copyToHost.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &copyToHost, 0,
                             nullptr, 0, nullptr);
        Status s = (*sub)->submitAndWait();
        ASSERT_TRUE(s.isOk()) << s.message();
    }
    for (std::uint32_t i = 0; i < m; ++i) ASSERT_EQ(out[i], i * 3u) << "at " << i;
    for (std::uint32_t i = m; i < n + 64; ++i) ASSERT_EQ(out[i], 0u) << "at " << i;

    sub->reset();
    vkDestroyDescriptorPool(dev, pool, nullptr);
    destroyBuffer(c, *devBuf);
    destroyBuffer(c, *hostBuf);
    destroyPipeline(c, *pipe);
    EXPECT_EQ(pipe->pipeline, VK_NULL_HANDLE);
    destroyPipeline(c, *pipe);  // no-op
    ASSERT_EQ(c.validationMessages(), 0u) << log->all();
}

TEST(VulkanContext, PipelineRejectsBadSpirv) {
    auto log = std::make_shared<MessageLog>();
    auto ctx = Context::create(validationDesc(log));
    ASSERT_TRUE(ctx.isOk()) << ctx.status().message();
    std::vector<std::uint32_t> junk = {1, 2, 3, 4};
    auto p = createPipeline(**ctx, junk, 1, 0, "junk");
    ASSERT_FALSE(p.isOk());
    EXPECT_NE(p.status().message().find("junk"), std::string::npos) << p.status().message();
    auto e = createPipeline(**ctx, std::span<const std::uint32_t>(), 1, 0, "empty");
    ASSERT_FALSE(e.isOk());
    ASSERT_EQ((*ctx)->validationMessages(), 0u) << log->all();
}

namespace {
std::atomic<int> gExternalMessages{0};
VKAPI_ATTR VkBool32 VKAPI_CALL externalCallback(VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
                                                const VkDebugUtilsMessengerCallbackDataEXT* data, void*) {
    ++gExternalMessages;
    std::fprintf(stderr, "[external device validation] %s\n", data->pMessage);
    return VK_FALSE;
}
}  // namespace

TEST(VulkanContext, ExternalDevice) {
    // The application's own instance and device, made with the raw API (validation on).
    auto app = vkStruct<VkApplicationInfo>(VK_STRUCTURE_TYPE_APPLICATION_INFO);
    app.apiVersion = VK_API_VERSION_1_2;
    const char* layer = "VK_LAYER_KHRONOS_validation";
    const char* ext = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
    auto ici = vkStruct<VkInstanceCreateInfo>(VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO);
    ici.pApplicationInfo = &app;
    ici.enabledLayerCount = 1;
    ici.ppEnabledLayerNames = &layer;
    ici.enabledExtensionCount = 1;
    ici.ppEnabledExtensionNames = &ext;
    VkInstance instance = VK_NULL_HANDLE;
    ASSERT_EQ(vkCreateInstance(&ici, nullptr, &instance), VK_SUCCESS);

    auto mci = vkStruct<VkDebugUtilsMessengerCreateInfoEXT>(VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT);
    mci.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    mci.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                      VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    mci.pfnUserCallback = externalCallback;
    auto createMessenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
    auto destroyMessenger = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
    ASSERT_NE(createMessenger, nullptr);
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    ASSERT_EQ(createMessenger(instance, &mci, nullptr, &messenger), VK_SUCCESS);

    std::uint32_t count = 0;
    ASSERT_EQ(vkEnumeratePhysicalDevices(instance, &count, nullptr), VK_SUCCESS);
    ASSERT_GT(count, 0u);
    std::vector<VkPhysicalDevice> pds(count);
    ASSERT_EQ(vkEnumeratePhysicalDevices(instance, &count, pds.data()), VK_SUCCESS);
    VkPhysicalDevice pd = VK_NULL_HANDLE;
    std::uint32_t family = UINT32_MAX;
    for (VkPhysicalDevice cand : pds) {
        VkPhysicalDeviceProperties props;
        vkGetPhysicalDeviceProperties(cand, &props);
        VkPhysicalDeviceFeatures f;
        vkGetPhysicalDeviceFeatures(cand, &f);
        if (props.apiVersion < VK_API_VERSION_1_2 || !f.shaderInt64) continue;
        std::uint32_t nq = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(cand, &nq, nullptr);
        std::vector<VkQueueFamilyProperties> q(nq);
        vkGetPhysicalDeviceQueueFamilyProperties(cand, &nq, q.data());
        for (std::uint32_t i = 0; i < nq && family == UINT32_MAX; ++i)
            if (q[i].queueFlags & VK_QUEUE_COMPUTE_BIT) family = i;
        if (family != UINT32_MAX) {
            pd = cand;
            break;
        }
    }
    ASSERT_NE(pd, VK_NULL_HANDLE);
    float prio = 1.0f;
    auto qci = vkStruct<VkDeviceQueueCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO);
    qci.queueFamilyIndex = family;
    qci.queueCount = 1;
    qci.pQueuePriorities = &prio;
    // Scalar block layout through the 1.2 core struct here; the test below also tries the KHR struct.
    auto f12 = vkStruct<VkPhysicalDeviceVulkan12Features>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES);
    f12.scalarBlockLayout = VK_TRUE;
    auto f2 = vkStruct<VkPhysicalDeviceFeatures2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f12);
    f2.features.shaderInt64 = VK_TRUE;
    auto dci = vkStruct<VkDeviceCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &f2);
    dci.queueCreateInfoCount = 1;
    dci.pQueueCreateInfos = &qci;
    VkDevice device = VK_NULL_HANDLE;
    ASSERT_EQ(vkCreateDevice(pd, &dci, nullptr, &device), VK_SUCCESS);
    VkQueue queue = VK_NULL_HANDLE;
    vkGetDeviceQueue(device, family, 0, &queue);

    {
        VulkanDeviceDesc d;
        d.instance = instance;
        d.physicalDevice = pd;
        d.device = device;
        d.queueFamily = family;
        d.queue = queue;
        d.enabledFeatures = &f2;
        auto ctx = Context::create(d);
        ASSERT_TRUE(ctx.isOk()) << ctx.status().message();
        EXPECT_FALSE((*ctx)->owned());
        EXPECT_EQ((*ctx)->device(), device);
        EXPECT_EQ((*ctx)->queue(), queue);
        EXPECT_EQ((*ctx)->queueFamily(), family);
        EXPECT_EQ((*ctx)->instance(), instance);
        EXPECT_FALSE((*ctx)->deviceName().empty());

        auto b = createBuffer(**ctx, 256, MemoryKind::HostVisible);
        ASSERT_TRUE(b.isOk()) << b.status().message();
        auto sub = Submitter::create(*ctx);
        ASSERT_TRUE(sub.isOk()) << sub.status().message();
        VkCommandBuffer cmd = (*sub)->begin();
        ASSERT_NE(cmd, VK_NULL_HANDLE);
        vkCmdFillBuffer(cmd, b->buffer, 0, VK_WHOLE_SIZE, 0x01020304u);
        auto mb = vkStruct<VkMemoryBarrier>(VK_STRUCTURE_TYPE_MEMORY_BARRIER);
        mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
        mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0,
                             nullptr);
        Status s = (*sub)->submitAndWait();
        ASSERT_TRUE(s.isOk()) << s.message();
        EXPECT_EQ(static_cast<std::uint32_t*>(b->mapped)[63], 0x01020304u);
        destroyBuffer(**ctx, *b);
        sub->reset();
    }  // Context destroyed here: it must leave the device alone.

    // The device still works.
    auto bci = vkStruct<VkBufferCreateInfo>(VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO);
    bci.size = 64;
    bci.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    VkBuffer buf = VK_NULL_HANDLE;
    EXPECT_EQ(vkCreateBuffer(device, &bci, nullptr, &buf), VK_SUCCESS);
    EXPECT_EQ(vkDeviceWaitIdle(device), VK_SUCCESS);
    vkDestroyBuffer(device, buf, nullptr);
    vkDestroyDevice(device, nullptr);
    destroyMessenger(instance, messenger, nullptr);
    vkDestroyInstance(instance, nullptr);
    EXPECT_EQ(gExternalMessages.load(), 0);
}

// Vulkan cannot report a device's enabled features: the chain the application passes is checked,
// and each missing feature is named. The checks come before the device is used.
TEST(VulkanContext, ExternalDeviceFeaturesChecked) {
    bvxtest::ExternalDevice dev;
    ASSERT_TRUE(dev.create());
    auto tryWith = [&](const VkPhysicalDeviceFeatures2* features) {
        VulkanDeviceDesc d = dev.desc().vulkan;
        d.enabledFeatures = features;
        return Context::create(d).status();
    };
    auto expectNamed = [](const Status& s, ErrorCode code, const char* what) {
        EXPECT_EQ(s.code(), code) << s.message();
        EXPECT_NE(s.message().find(what), std::string::npos) << s.message();
        EXPECT_NE(s.message().find("external Vulkan device"), std::string::npos) << s.message();
    };
    expectNamed(tryWith(nullptr), ErrorCode::InvalidArgument, "enabledFeatures is not set");

    auto f12 = vkStruct<VkPhysicalDeviceVulkan12Features>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES);
    auto f2 = vkStruct<VkPhysicalDeviceFeatures2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f12);
    expectNamed(tryWith(&f2), ErrorCode::InvalidArgument, "shaderInt64 is not enabled");
    f2.features.shaderInt64 = VK_TRUE;
    expectNamed(tryWith(&f2), ErrorCode::InvalidArgument, "scalarBlockLayout is not enabled");
    // lavapipe supports both, so the message tells the application to enable it.
    expectNamed(tryWith(&f2), ErrorCode::InvalidArgument, "the device supports it");
    f12.scalarBlockLayout = VK_TRUE;
    EXPECT_TRUE(tryWith(&f2).isOk()) << tryWith(&f2).message();

    // The extension struct counts as well, anywhere in the chain.
    auto khr = vkStruct<VkPhysicalDeviceScalarBlockLayoutFeatures>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SCALAR_BLOCK_LAYOUT_FEATURES);
    khr.scalarBlockLayout = VK_TRUE;
    auto other = vkStruct<VkPhysicalDeviceVulkan11Features>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES, &khr);
    f2.pNext = &other;
    EXPECT_TRUE(tryWith(&f2).isOk()) << tryWith(&f2).message();

    auto wrong = f2;
    wrong.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES;
    expectNamed(tryWith(&wrong), ErrorCode::InvalidArgument, "not VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2");
    dev.destroy();
}

TEST(VulkanContext, ExternalDeviceMissingHandles) {
    VulkanDeviceDesc d;
    d.device = reinterpret_cast<VkDevice>(std::uintptr_t(1));  // never dereferenced: the check comes first
    auto ctx = Context::create(d);
    ASSERT_FALSE(ctx.isOk());
    EXPECT_NE(ctx.status().message().find("instance"), std::string::npos) << ctx.status().message();
    EXPECT_NE(ctx.status().message().find("queue"), std::string::npos) << ctx.status().message();
}

TEST(VulkanContext, BadDeviceIndexListsDevices) {
    auto log = std::make_shared<MessageLog>();
    std::string name;
    {
        auto ctx = Context::create(validationDesc(log));
        ASSERT_TRUE(ctx.isOk()) << ctx.status().message();
        name = (*ctx)->deviceName();
    }
    auto d = validationDesc(log);
    d.deviceIndex = 99;
    auto bad = Context::create(d);
    ASSERT_FALSE(bad.isOk());
    EXPECT_EQ(bad.status().code(), ErrorCode::DeviceError);
    const std::string msg = bad.status().message();
    EXPECT_NE(msg.find("99"), std::string::npos) << msg;
    EXPECT_NE(msg.find("[0]"), std::string::npos) << msg;
    EXPECT_NE(msg.find(name), std::string::npos) << msg;
    EXPECT_TRUE(log->messages.empty()) << log->all();
}

TEST(VulkanContext, SelectByName) {
    auto log = std::make_shared<MessageLog>();
    std::string name;
    {
        auto ctx = Context::create(validationDesc(log));
        ASSERT_TRUE(ctx.isOk()) << ctx.status().message();
        name = (*ctx)->deviceName();
    }
    // Case-insensitive substring of the default device's name.
    std::string needle = name.substr(0, std::min<size_t>(name.size(), 6));
    for (char& ch : needle) ch = static_cast<char>(std::isupper(static_cast<unsigned char>(ch)) ? std::tolower(ch)
                                                                                                 : std::toupper(ch));
    auto d = validationDesc(log);
    d.deviceName = needle;
    auto byName = Context::create(d);
    ASSERT_TRUE(byName.isOk()) << byName.status().message();
    auto lower = [](std::string v) {
        for (char& ch : v) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        return v;
    };
    EXPECT_NE(lower((*byName)->deviceName()).find(lower(needle)), std::string::npos);
    EXPECT_EQ((*byName)->validationMessages(), 0u) << log->all();

    d.deviceName = "no-such-device-xyz";
    auto bad = Context::create(d);
    ASSERT_FALSE(bad.isOk());
    EXPECT_NE(bad.status().message().find("no-such-device-xyz"), std::string::npos) << bad.status().message();
    EXPECT_NE(bad.status().message().find(name), std::string::npos) << bad.status().message();
}

TEST(VulkanContext, SelectByEnvironment) {
    EnvGuard guard("BRICKVOX_DEVICE");
    auto log = std::make_shared<MessageLog>();
    setenv("BRICKVOX_DEVICE", "0", 1);
    {
        auto ctx = Context::create(validationDesc(log));
        ASSERT_TRUE(ctx.isOk()) << ctx.status().message();
    }
    setenv("BRICKVOX_DEVICE", "4242", 1);
    auto bad = Context::create(validationDesc(log));
    ASSERT_FALSE(bad.isOk());
    EXPECT_NE(bad.status().message().find("BRICKVOX_DEVICE"), std::string::npos) << bad.status().message();
    EXPECT_NE(bad.status().message().find("[0]"), std::string::npos) << bad.status().message();
    setenv("BRICKVOX_DEVICE", "no-such-device-xyz", 1);
    auto badName = Context::create(validationDesc(log));
    ASSERT_FALSE(badName.isOk());
    EXPECT_NE(badName.status().message().find("no-such-device-xyz"), std::string::npos) << badName.status().message();
    // An explicit index wins over the environment.
    auto d = validationDesc(log);
    d.deviceIndex = 0;
    auto explicitIdx = Context::create(d);
    ASSERT_TRUE(explicitIdx.isOk()) << explicitIdx.status().message();
    EXPECT_TRUE(log->messages.empty()) << log->all();
}

// The messenger is wired: an injected error and a real validation error reach the callback and
// are counted; info messages are not counted.
TEST(VulkanContext, MessengerCountsMessages) {
    auto log = std::make_shared<MessageLog>();
    auto ctx = Context::create(validationDesc(log));
    ASSERT_TRUE(ctx.isOk()) << ctx.status().message();
    auto submit = reinterpret_cast<PFN_vkSubmitDebugUtilsMessageEXT>(
        vkGetInstanceProcAddr((*ctx)->instance(), "vkSubmitDebugUtilsMessageEXT"));
    ASSERT_NE(submit, nullptr);
    auto data = vkStruct<VkDebugUtilsMessengerCallbackDataEXT>(VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CALLBACK_DATA_EXT);
    data.pMessage = "brickvox test message";
    submit((*ctx)->instance(), VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT, VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT,
           &data);
    EXPECT_EQ((*ctx)->validationMessages(), 1u);
    ASSERT_EQ(log->messages.size(), 1u);
    EXPECT_NE(log->messages[0].find("brickvox test message"), std::string::npos);
    EXPECT_NE(log->messages[0].find("error"), std::string::npos);

    // A real validation error: a buffer with no usage flags.
    auto bci = vkStruct<VkBufferCreateInfo>(VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO);
    bci.size = 64;
    bci.usage = 0;
    VkBuffer buf = VK_NULL_HANDLE;
    vkCreateBuffer((*ctx)->device(), &bci, nullptr, &buf);
    if (buf != VK_NULL_HANDLE) vkDestroyBuffer((*ctx)->device(), buf, nullptr);
    EXPECT_GE((*ctx)->validationMessages(), 2u) << log->all();
    EXPECT_NE(log->all().find("VkBufferCreateInfo"), std::string::npos) << log->all();
}

TEST(VulkanContext, MessagesGoToStderrWithoutCallback) {
    VulkanDeviceDesc d;
    d.validation = true;
    auto ctx = Context::create(d);
    ASSERT_TRUE(ctx.isOk()) << ctx.status().message();
    auto submit = reinterpret_cast<PFN_vkSubmitDebugUtilsMessageEXT>(
        vkGetInstanceProcAddr((*ctx)->instance(), "vkSubmitDebugUtilsMessageEXT"));
    ASSERT_NE(submit, nullptr);
    auto data = vkStruct<VkDebugUtilsMessengerCallbackDataEXT>(VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CALLBACK_DATA_EXT);
    data.pMessage = "brickvox stderr message";
    testing::internal::CaptureStderr();
    submit((*ctx)->instance(), VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT,
           VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT, &data);
    std::string err = testing::internal::GetCapturedStderr();
    EXPECT_NE(err.find("brickvox stderr message"), std::string::npos) << err;
    EXPECT_EQ((*ctx)->validationMessages(), 1u);
}

TEST(VulkanContext, WithoutValidation) {
    auto ctx = Context::create(VulkanDeviceDesc{});
    ASSERT_TRUE(ctx.isOk()) << ctx.status().message();
    auto b = createBuffer(**ctx, 100, MemoryKind::HostVisible);
    ASSERT_TRUE(b.isOk()) << b.status().message();
    destroyBuffer(**ctx, *b);
    EXPECT_EQ((*ctx)->validationMessages(), 0u);
}

TEST(VulkanContext, ResultString) {
    EXPECT_EQ(resultString(VK_SUCCESS), "VK_SUCCESS");
    EXPECT_EQ(resultString(VK_ERROR_DEVICE_LOST), "VK_ERROR_DEVICE_LOST");
    EXPECT_EQ(resultString(VK_TIMEOUT), "VK_TIMEOUT");
    EXPECT_EQ(resultString(VK_ERROR_OUT_OF_DEVICE_MEMORY), "VK_ERROR_OUT_OF_DEVICE_MEMORY");
    EXPECT_NE(resultString(static_cast<VkResult>(-12345)).find("-12345"), std::string::npos);
}
