// Vulkan test helpers: builders with the validation layer on that count every message, and an
// application-made ("external") instance and device.
#pragma once
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include <gtest/gtest.h>
#include <vulkan/vulkan.h>

#include "brickvox/builder.h"

namespace bvxtest {

// Counts validation messages of every builder made by vulkanDesc(); tests assert it stays 0.
inline std::atomic<int>& validationMessages() {
    static std::atomic<int> n{0};
    return n;
}

// BRICKVOX_TEST_SYNC_VALIDATION=1 adds the synchronization checks to every such builder (slow on
// lavapipe: bench/gpu-check.sh sets it on a GPU; test_vulkan_record turns it on for some frames).
inline bvx::BuilderDesc vulkanDesc() {
    bvx::BuilderDesc d;
    d.backend = bvx::Backend::Vulkan;
    d.vulkan.validation = true;
    const char* sync = std::getenv("BRICKVOX_TEST_SYNC_VALIDATION");
    d.vulkan.synchronizationValidation = sync && sync[0] == '1';
    d.vulkan.onMessage = [](bvx::VulkanMessageSeverity, const char* msg) {
        ++validationMessages();
        std::fprintf(stderr, "[validation] %s\n", msg);
    };
    return d;
}

inline std::unique_ptr<bvx::Builder> makeBuilder(const bvx::BuilderDesc& d) {
    auto b = bvx::Builder::create(d);
    if (!b) ADD_FAILURE() << b.status().message();
    return b ? std::move(b.value()) : nullptr;
}

// An instance + device created by "the application", with what brickvox needs enabled (no shaderFloat64).
struct ExternalDevice {
    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    std::uint32_t family = 0;
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};  // as given to vkCreateDevice

    ExternalDevice() = default;
    ExternalDevice(const ExternalDevice&) = delete;  // f2 points into this object
    ExternalDevice& operator=(const ExternalDevice&) = delete;
    bool create() {
        VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
        app.apiVersion = VK_API_VERSION_1_2;
        VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
        ici.pApplicationInfo = &app;
        if (vkCreateInstance(&ici, nullptr, &instance) != VK_SUCCESS) return false;
        std::uint32_t n = 0;
        vkEnumeratePhysicalDevices(instance, &n, nullptr);
        std::vector<VkPhysicalDevice> pds(n);
        vkEnumeratePhysicalDevices(instance, &n, pds.data());
        if (pds.empty()) return false;
        physical = pds[0];
        std::uint32_t nq = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(physical, &nq, nullptr);
        std::vector<VkQueueFamilyProperties> q(nq);
        vkGetPhysicalDeviceQueueFamilyProperties(physical, &nq, q.data());
        for (family = 0; family < nq && !(q[family].queueFlags & VK_QUEUE_COMPUTE_BIT); ++family) {
        }
        float prio = 1.0f;
        VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
        qci.queueFamilyIndex = family;
        qci.queueCount = 1;
        qci.pQueuePriorities = &prio;
        f12.scalarBlockLayout = VK_TRUE;
        f12.hostQueryReset = VK_TRUE;
        f2.pNext = &f12;
        f2.features.shaderInt64 = VK_TRUE;
        VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
        dci.pNext = &f2;
        dci.queueCreateInfoCount = 1;
        dci.pQueueCreateInfos = &qci;
        if (vkCreateDevice(physical, &dci, nullptr, &device) != VK_SUCCESS) return false;
        vkGetDeviceQueue(device, family, 0, &queue);
        return true;
    }
    // A Vulkan builder description that uses this device.
    bvx::BuilderDesc desc() const {
        bvx::BuilderDesc d;
        d.backend = bvx::Backend::Vulkan;
        d.vulkan.instance = instance;
        d.vulkan.physicalDevice = physical;
        d.vulkan.device = device;
        d.vulkan.queueFamily = family;
        d.vulkan.queue = queue;
        d.vulkan.enabledFeatures = &f2;
        return d;
    }
    void destroy() {
        if (device) vkDestroyDevice(device, nullptr);
        if (instance) vkDestroyInstance(instance, nullptr);
        device = VK_NULL_HANDLE;
        instance = VK_NULL_HANDLE;
    }
};

}  // namespace bvxtest
