#include "gpu.h"

#include <cstdio>
#include <cstring>

namespace viewer {

bvx::Status vkError(const char* what, VkResult r) {
    return bvx::Status(bvx::ErrorCode::DeviceError, std::string(what) + " failed (VkResult " + std::to_string(int(r)) + ")");
}

namespace {

VKAPI_ATTR VkBool32 VKAPI_CALL onMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT,
                                         const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
        ++static_cast<Gpu*>(user)->validationMessages;
        std::fprintf(stderr, "[validation] %s\n", data->pMessage);
    }
    return VK_FALSE;
}

bool hasLayer(const char* name) {
    std::uint32_t n = 0;
    vkEnumerateInstanceLayerProperties(&n, nullptr);
    std::vector<VkLayerProperties> layers(n);
    vkEnumerateInstanceLayerProperties(&n, layers.data());
    for (auto& l : layers)
        if (std::strcmp(l.layerName, name) == 0) return true;
    return false;
}

int deviceRank(VkPhysicalDeviceType t) {
    switch (t) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
        default: return 4;
    }
}

}  // namespace

Gpu::~Gpu() { destroy(); }

bvx::Status Gpu::create(const GpuDesc& desc) {
    std::vector<const char*> exts = desc.instanceExtensions;
    std::vector<const char*> layers;
    if (desc.validation) {
        if (!hasLayer("VK_LAYER_KHRONOS_validation"))
            return bvx::Status(bvx::ErrorCode::Unsupported, "--vk-validation: VK_LAYER_KHRONOS_validation is not installed "
                                                             "(Debian: vulkan-validationlayers)");
        layers.push_back("VK_LAYER_KHRONOS_validation");
        exts.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    }
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "brickvox-viewer";
    app.apiVersion = VK_API_VERSION_1_2;
    VkDebugUtilsMessengerCreateInfoEXT mci{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    mci.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    mci.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                      VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    mci.pfnUserCallback = onMessage;
    mci.pUserData = this;
    // With validation, its synchronization checks too: hazards between the frames in flight.
    const VkValidationFeatureEnableEXT syncCheck = VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    features.pNext = &mci;
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = &syncCheck;
    VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ici.pNext = desc.validation ? &features : nullptr;
    ici.pApplicationInfo = &app;
    ici.enabledLayerCount = std::uint32_t(layers.size());
    ici.ppEnabledLayerNames = layers.data();
    ici.enabledExtensionCount = std::uint32_t(exts.size());
    ici.ppEnabledExtensionNames = exts.data();
    if (VkResult r = vkCreateInstance(&ici, nullptr, &instance); r != VK_SUCCESS) return vkError("vkCreateInstance", r);
    bvx::pinVulkanModules();  // ASan builds: LeakSanitizer can name the drivers' frames
    if (desc.validation) {
        auto fn = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
        if (!fn || fn(instance, &mci, nullptr, &mMessenger) != VK_SUCCESS)
            return bvx::Status(bvx::ErrorCode::DeviceError, "cannot create the validation messenger");
    }
    return bvx::Status::ok();
}

bvx::Status Gpu::createDevice(const GpuDesc& desc) {
    std::uint32_t n = 0;
    vkEnumeratePhysicalDevices(instance, &n, nullptr);
    std::vector<VkPhysicalDevice> pds(n);
    vkEnumeratePhysicalDevices(instance, &n, pds.data());
    if (pds.empty()) return bvx::Status(bvx::ErrorCode::Unsupported, "no Vulkan device (install mesa-vulkan-drivers for lavapipe)");
    // The best device that has everything; otherwise the first one's missing feature is the error.
    std::string why;
    int best = -1, bestRank = 99;
    std::uint32_t bestFamily = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
        if (desc.deviceIndex >= 0 && int(i) != desc.deviceIndex) continue;
        VkPhysicalDeviceProperties p;
        vkGetPhysicalDeviceProperties(pds[i], &p);
        VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
        VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f12};
        vkGetPhysicalDeviceFeatures2(pds[i], &f2);
        std::string missing;
        if (p.apiVersion < VK_API_VERSION_1_2) missing = "Vulkan 1.2";
        else if (!f2.features.shaderInt64) missing = "shaderInt64";
        else if (!f12.scalarBlockLayout) missing = "scalarBlockLayout";
        else if (!f12.hostQueryReset) missing = "hostQueryReset";
        std::uint32_t nq = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(pds[i], &nq, nullptr);
        std::vector<VkQueueFamilyProperties> q(nq);
        vkGetPhysicalDeviceQueueFamilyProperties(pds[i], &nq, q.data());
        int fam = -1;
        for (std::uint32_t k = 0; k < nq && fam < 0; ++k) {
            const VkQueueFlags want = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
            if ((q[k].queueFlags & want) != want) continue;
            VkBool32 present = VK_TRUE;
            if (surface) vkGetPhysicalDeviceSurfaceSupportKHR(pds[i], k, surface, &present);
            if (present) fam = int(k);
        }
        if (missing.empty() && fam < 0) missing = surface ? "a graphics+compute queue that can present" : "a graphics+compute queue";
        if (!missing.empty()) {
            if (why.empty()) why = std::string(p.deviceName) + " lacks " + missing;
            continue;
        }
        if (deviceRank(p.deviceType) < bestRank) best = int(i), bestRank = deviceRank(p.deviceType), bestFamily = std::uint32_t(fam);
    }
    if (best < 0)
        return bvx::Status(bvx::ErrorCode::Unsupported,
                           why.empty() ? "device " + std::to_string(desc.deviceIndex) + " does not exist" : "no usable Vulkan device: " + why);
    physical = pds[best];
    family = bestFamily;
    vkGetPhysicalDeviceProperties(physical, &props);

    float prio = 1.0f;
    VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qci.queueFamilyIndex = family;
    qci.queueCount = 1;
    qci.pQueuePriorities = &prio;
    f12 = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    f12.scalarBlockLayout = VK_TRUE;
    f12.hostQueryReset = VK_TRUE;
    f2 = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f12};
    f2.features.shaderInt64 = VK_TRUE;
    std::vector<const char*> exts;
    if (desc.swapchain) exts.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
    VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    dci.pNext = &f2;
    dci.queueCreateInfoCount = 1;
    dci.pQueueCreateInfos = &qci;
    dci.enabledExtensionCount = std::uint32_t(exts.size());
    dci.ppEnabledExtensionNames = exts.data();
    if (VkResult r = vkCreateDevice(physical, &dci, nullptr, &device); r != VK_SUCCESS) return vkError("vkCreateDevice", r);
    vkGetDeviceQueue(device, family, 0, &queue);
    return bvx::Status::ok();
}

void Gpu::destroy() {
    if (device) vkDestroyDevice(device, nullptr);
    device = VK_NULL_HANDLE;
    if (surface) vkDestroySurfaceKHR(instance, surface, nullptr);
    surface = VK_NULL_HANDLE;
    if (mMessenger) {
        auto fn = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
        if (fn) fn(instance, mMessenger, nullptr);
        mMessenger = VK_NULL_HANDLE;
    }
    if (instance) vkDestroyInstance(instance, nullptr);
    instance = VK_NULL_HANDLE;
}

bvx::VulkanDeviceDesc Gpu::externalDesc() const {
    bvx::VulkanDeviceDesc d;
    d.instance = instance;
    d.physicalDevice = physical;
    d.device = device;
    d.queueFamily = family;
    d.queue = queue;
    d.enabledFeatures = &f2;
    return d;
}

std::uint32_t Gpu::memoryType(std::uint32_t bits, VkMemoryPropertyFlags want) const {
    VkPhysicalDeviceMemoryProperties mp;
    vkGetPhysicalDeviceMemoryProperties(physical, &mp);
    for (std::uint32_t i = 0; i < mp.memoryTypeCount; ++i)
        if ((bits & (1u << i)) && (mp.memoryTypes[i].propertyFlags & want) == want) return i;
    return UINT32_MAX;
}

bvx::Status Gpu::allocate(const VkMemoryRequirements& req, VkMemoryPropertyFlags want, const char* what, VkDeviceMemory& out) const {
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = memoryType(req.memoryTypeBits, want);
    if (ai.memoryTypeIndex == UINT32_MAX) return bvx::Status(bvx::ErrorCode::DeviceError, std::string("no suitable memory type for ") + what);
    if (VkResult r = vkAllocateMemory(device, &ai, nullptr, &out); r != VK_SUCCESS) return vkError("vkAllocateMemory", r);
    return bvx::Status::ok();
}

bvx::Status Gpu::createBuffer(VkDeviceSize size, VkBufferUsageFlags usage, bool hostVisible, Buffer& out) const {
    out = {};
    VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bi.size = size;
    bi.usage = usage;
    if (VkResult r = vkCreateBuffer(device, &bi, nullptr, &out.buffer); r != VK_SUCCESS) return vkError("vkCreateBuffer", r);
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(device, out.buffer, &req);
    const VkMemoryPropertyFlags want = hostVisible ? VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT
                                                   : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
    if (auto s = allocate(req, want, "a buffer", out.memory); !s) return s;
    vkBindBufferMemory(device, out.buffer, out.memory, 0);
    out.size = size;
    if (hostVisible)
        if (VkResult r = vkMapMemory(device, out.memory, 0, VK_WHOLE_SIZE, 0, &out.mapped); r != VK_SUCCESS) return vkError("vkMapMemory", r);
    return bvx::Status::ok();
}

void Gpu::destroyBuffer(Buffer& b) const {
    if (b.buffer) vkDestroyBuffer(device, b.buffer, nullptr);
    if (b.memory) vkFreeMemory(device, b.memory, nullptr);
    b = {};
}

bvx::Status Gpu::createImage(std::uint32_t w, std::uint32_t h, VkFormat format, VkImageUsageFlags usage, VkImageAspectFlags aspect,
                             Image& out) const {
    out = {};
    out.format = format;
    VkImageCreateInfo ii{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ii.imageType = VK_IMAGE_TYPE_2D;
    ii.format = format;
    ii.extent = {w, h, 1};
    ii.mipLevels = 1;
    ii.arrayLayers = 1;
    ii.samples = VK_SAMPLE_COUNT_1_BIT;
    ii.tiling = VK_IMAGE_TILING_OPTIMAL;
    ii.usage = usage;
    ii.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    if (VkResult r = vkCreateImage(device, &ii, nullptr, &out.image); r != VK_SUCCESS) return vkError("vkCreateImage", r);
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(device, out.image, &req);
    if (auto s = allocate(req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, "an image", out.memory); !s) return s;
    vkBindImageMemory(device, out.image, out.memory, 0);
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = out.image;
    vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vi.format = format;
    vi.subresourceRange = {aspect, 0, 1, 0, 1};
    if (VkResult r = vkCreateImageView(device, &vi, nullptr, &out.view); r != VK_SUCCESS) return vkError("vkCreateImageView", r);
    return bvx::Status::ok();
}

void Gpu::destroyImage(Image& img) const {
    if (img.view) vkDestroyImageView(device, img.view, nullptr);
    if (img.image) vkDestroyImage(device, img.image, nullptr);
    if (img.memory) vkFreeMemory(device, img.memory, nullptr);
    img = {};
}

bvx::Status Gpu::createShader(const std::uint32_t* code, std::size_t bytes, VkShaderModule& out) const {
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    ci.codeSize = bytes;
    ci.pCode = code;
    if (VkResult r = vkCreateShaderModule(device, &ci, nullptr, &out); r != VK_SUCCESS) return vkError("vkCreateShaderModule", r);
    return bvx::Status::ok();
}

}  // namespace viewer
