// Vulkan context: own or external device, buffers, compute pipelines, one-shot submission.
#include "vulkan/context.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>

#if defined(__SANITIZE_ADDRESS__)
#include <dlfcn.h>
#include <link.h>
#endif

namespace bvx::vk {

namespace {

// A Vulkan info struct with sType (and pNext) set, the rest zero.
template <typename T>
T vkStruct(VkStructureType type, void* next = nullptr) {
    T v{};
    v.sType = type;
    v.pNext = next;
    return v;
}

constexpr std::uint64_t kFenceTimeoutNs = 120ull * 1000 * 1000 * 1000;  // 120 s (lavapipe is slow)
constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

Status deviceError(std::string msg) { return Status(ErrorCode::DeviceError, std::move(msg)); }

Status vkError(const char* what, VkResult r) { return vkStatus(r, std::string(what) + " failed"); }

std::string lower(std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

std::string versionString(std::uint32_t v) {
    return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
           std::to_string(VK_API_VERSION_PATCH(v));
}

const char* typeString(VkPhysicalDeviceType t) {
    switch (t) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
        default: return "other";
    }
}

int typeRank(VkPhysicalDeviceType t) {  // lower is preferred
    switch (t) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
        default: return 4;
    }
}

bool hasExtension(const std::vector<VkExtensionProperties>& exts, const char* name) {
    return std::any_of(exts.begin(), exts.end(),
                       [&](const VkExtensionProperties& e) { return std::strcmp(e.extensionName, name) == 0; });
}

std::vector<VkQueueFamilyProperties> queueFamilies(VkPhysicalDevice pd) {
    std::uint32_t n = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, nullptr);
    std::vector<VkQueueFamilyProperties> q(n);
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, q.data());
    q.resize(n);
    return q;
}

// Compute without graphics if there is one, else any compute family; UINT32_MAX if none.
std::uint32_t pickComputeFamily(VkPhysicalDevice pd) {
    auto q = queueFamilies(pd);
    std::uint32_t any = UINT32_MAX;
    for (std::uint32_t i = 0; i < q.size(); ++i) {
        if (q[i].queueCount == 0 || !(q[i].queueFlags & VK_QUEUE_COMPUTE_BIT)) continue;
        if (!(q[i].queueFlags & VK_QUEUE_GRAPHICS_BIT)) return i;
        if (any == UINT32_MAX) any = i;
    }
    return any;
}

struct Candidate {
    VkPhysicalDevice pd = VK_NULL_HANDLE;
    VkPhysicalDeviceProperties props{};
    std::uint32_t family = UINT32_MAX;
    std::string problem;  // empty: suitable
    bool portabilitySubset = false;
};

Candidate inspect(VkPhysicalDevice pd) {
    Candidate c;
    c.pd = pd;
    vkGetPhysicalDeviceProperties(pd, &c.props);
    std::vector<std::string> problems;
    if (c.props.apiVersion < VK_API_VERSION_1_2) {
        problems.push_back("Vulkan " + versionString(c.props.apiVersion) + " < 1.2");
    } else {
        auto f12 = vkStruct<VkPhysicalDeviceVulkan12Features>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES);
        auto f2 = vkStruct<VkPhysicalDeviceFeatures2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f12);
        vkGetPhysicalDeviceFeatures2(pd, &f2);
        if (!f2.features.shaderInt64) problems.push_back("no shaderInt64");
        if (!f12.scalarBlockLayout) problems.push_back("no scalarBlockLayout");
        if (!f12.hostQueryReset) problems.push_back("no hostQueryReset");
    }
    c.family = pickComputeFamily(pd);
    if (c.family == UINT32_MAX) problems.push_back("no compute queue");
    for (size_t i = 0; i < problems.size(); ++i) c.problem += (i ? ", " : "") + problems[i];

    std::uint32_t n = 0;
    if (vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, nullptr) == VK_SUCCESS) {
        std::vector<VkExtensionProperties> exts(n);
        if (vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, exts.data()) >= VK_SUCCESS) {
            exts.resize(n);
            c.portabilitySubset = hasExtension(exts, "VK_KHR_portability_subset");
        }
    }
    return c;
}

std::string describe(const std::vector<Candidate>& all) {
    std::string s;
    for (size_t i = 0; i < all.size(); ++i) {
        const auto& c = all[i];
        s += (i ? "; " : "") + std::string("[") + std::to_string(i) + "] " + c.props.deviceName + " (" +
             typeString(c.props.deviceType) + ", Vulkan " + versionString(c.props.apiVersion) + ")";
        if (!c.problem.empty()) s += " unsuitable: " + c.problem;
    }
    return s.empty() ? "no devices" : s;
}

// Best suitable device among `idx` by type preference (stable: enumeration order breaks ties); -1 if none.
int preferred(const std::vector<Candidate>& all, const std::vector<int>& idx) {
    int best = -1;
    for (int i : idx) {
        if (!all[i].problem.empty()) continue;
        if (best < 0 || typeRank(all[i].props.deviceType) < typeRank(all[best].props.deviceType)) best = i;
    }
    return best;
}

Result<int> selectByIndex(const std::vector<Candidate>& all, long long index, const std::string& source) {
    if (index < 0 || index >= static_cast<long long>(all.size()))
        return deviceError(source + " " + std::to_string(index) + " is out of range; available devices: " + describe(all));
    if (!all[index].problem.empty())
        return deviceError(source + " " + std::to_string(index) + " (" + all[index].props.deviceName +
                           ") is unsuitable: " + all[index].problem + "; available devices: " + describe(all));
    return static_cast<int>(index);
}

Result<int> selectByName(const std::vector<Candidate>& all, const std::string& name, const std::string& source) {
    std::string needle = lower(name);
    std::vector<int> matches;
    for (size_t i = 0; i < all.size(); ++i)
        if (lower(all[i].props.deviceName).find(needle) != std::string::npos) matches.push_back(static_cast<int>(i));
    if (matches.empty())
        return deviceError(source + " \"" + name + "\" matches no device; available devices: " + describe(all));
    int best = preferred(all, matches);
    if (best < 0)
        return deviceError(source + " \"" + name + "\" matches only unsuitable devices; available devices: " +
                           describe(all));
    return best;
}

Result<int> selectDevice(const std::vector<Candidate>& all, const VulkanDeviceDesc& desc) {
    if (desc.deviceIndex >= 0) return selectByIndex(all, desc.deviceIndex, "deviceIndex");
    if (!desc.deviceName.empty()) return selectByName(all, desc.deviceName, "deviceName");
    if (const char* env = std::getenv("BRICKVOX_DEVICE"); env && *env) {
        std::string v(env);
        bool digits = std::all_of(v.begin(), v.end(), [](char c) { return c >= '0' && c <= '9'; });
        if (digits) {
            if (v.size() > 9) return selectByIndex(all, -1, "BRICKVOX_DEVICE=" + v + ": index");
            return selectByIndex(all, std::atoll(v.c_str()), "BRICKVOX_DEVICE index");
        }
        return selectByName(all, v, "BRICKVOX_DEVICE");
    }
    std::vector<int> idx(all.size());
    for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
    int best = preferred(all, idx);
    if (best < 0) return deviceError("no Vulkan 1.2 device with shaderInt64 found (" + describe(all) + ")");
    return best;
}

// Vulkan cannot be asked which features a device was created with, so the application states them
// (VulkanDeviceDesc::enabledFeatures); the message says whether the device could have had a
// missing feature or lacks it altogether.
Status checkEnabledFeatures(const VulkanDeviceDesc& desc, const std::string& name) {
    const std::string what = "external Vulkan device " + name + ": ";
    if (!desc.enabledFeatures)
        return Status(ErrorCode::InvalidArgument,
                      what + "VulkanDeviceDesc::enabledFeatures is not set (the VkPhysicalDeviceFeatures2 chain given to "
                             "vkCreateDevice; brickvox needs shaderInt64 and scalarBlockLayout enabled)");
    const auto* f2 = desc.enabledFeatures;
    if (f2->sType != VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2)
        return Status(ErrorCode::InvalidArgument, what + "enabledFeatures has sType " + std::to_string(int(f2->sType)) +
                                                      ", not VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2");
    bool scalar = false;
    int links = 0;
    for (auto* p = static_cast<const VkBaseInStructure*>(f2->pNext); p; p = p->pNext) {
        if (++links > 64)
            return Status(ErrorCode::InvalidArgument, what + "enabledFeatures' pNext chain has more than 64 links (a cycle?)");
        if (p->sType == VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES)
            scalar |= reinterpret_cast<const VkPhysicalDeviceVulkan12Features*>(p)->scalarBlockLayout == VK_TRUE;
        else if (p->sType == VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SCALAR_BLOCK_LAYOUT_FEATURES)
            scalar |= reinterpret_cast<const VkPhysicalDeviceScalarBlockLayoutFeatures*>(p)->scalarBlockLayout == VK_TRUE;
    }
    auto s12 = vkStruct<VkPhysicalDeviceVulkan12Features>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES);
    auto s2 = vkStruct<VkPhysicalDeviceFeatures2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &s12);
    vkGetPhysicalDeviceFeatures2(desc.physicalDevice, &s2);
    auto missing = [&](const char* feature, bool supported) {
        return Status(ErrorCode::InvalidArgument,
                      what + feature + " is not enabled (" +
                          (supported ? "the device supports it: enable it in vkCreateDevice" : "the device does not support it") + ")");
    };
    if (f2->features.shaderInt64 != VK_TRUE) return missing("shaderInt64", s2.features.shaderInt64);
    if (!scalar) return missing("scalarBlockLayout", s12.scalarBlockLayout);
    return Status::ok();
}

}  // namespace

Status vkStatus(VkResult r, const std::string& message) {
    const bool oom = r == VK_ERROR_OUT_OF_DEVICE_MEMORY || r == VK_ERROR_OUT_OF_HOST_MEMORY;
    return Status(oom ? ErrorCode::OutOfMemory : ErrorCode::DeviceError, message + ": " + resultString(r), std::int32_t(r));
}

std::string resultString(VkResult r) {
    switch (r) {
#define BVX_VK_CASE(x) \
    case x: return #x;
        BVX_VK_CASE(VK_SUCCESS)
        BVX_VK_CASE(VK_NOT_READY)
        BVX_VK_CASE(VK_TIMEOUT)
        BVX_VK_CASE(VK_EVENT_SET)
        BVX_VK_CASE(VK_EVENT_RESET)
        BVX_VK_CASE(VK_INCOMPLETE)
        BVX_VK_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
        BVX_VK_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
        BVX_VK_CASE(VK_ERROR_INITIALIZATION_FAILED)
        BVX_VK_CASE(VK_ERROR_DEVICE_LOST)
        BVX_VK_CASE(VK_ERROR_MEMORY_MAP_FAILED)
        BVX_VK_CASE(VK_ERROR_LAYER_NOT_PRESENT)
        BVX_VK_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
        BVX_VK_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
        BVX_VK_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
        BVX_VK_CASE(VK_ERROR_TOO_MANY_OBJECTS)
        BVX_VK_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
        BVX_VK_CASE(VK_ERROR_FRAGMENTED_POOL)
        BVX_VK_CASE(VK_ERROR_UNKNOWN)
        BVX_VK_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
        BVX_VK_CASE(VK_ERROR_INVALID_EXTERNAL_HANDLE)
        BVX_VK_CASE(VK_ERROR_FRAGMENTATION)
        BVX_VK_CASE(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
        BVX_VK_CASE(VK_PIPELINE_COMPILE_REQUIRED)
        BVX_VK_CASE(VK_ERROR_SURFACE_LOST_KHR)
        BVX_VK_CASE(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR)
        BVX_VK_CASE(VK_SUBOPTIMAL_KHR)
        BVX_VK_CASE(VK_ERROR_OUT_OF_DATE_KHR)
        BVX_VK_CASE(VK_ERROR_VALIDATION_FAILED_EXT)
        BVX_VK_CASE(VK_ERROR_INVALID_SHADER_NV)
#undef BVX_VK_CASE
        default: return "VkResult(" + std::to_string(static_cast<int>(r)) + ")";
    }
}

VKAPI_ATTR VkBool32 VKAPI_CALL Context::debugCallback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                      VkDebugUtilsMessageTypeFlagsEXT,
                                                      const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    auto* self = static_cast<Context*>(user);
    VulkanMessageSeverity sev = VulkanMessageSeverity::Verbose;
    if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT)
        sev = VulkanMessageSeverity::Error;
    else if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT)
        sev = VulkanMessageSeverity::Warning;
    else if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_INFO_BIT_EXT)
        sev = VulkanMessageSeverity::Info;
    const char* msg = data && data->pMessage ? data->pMessage : "(no message)";
    if (self) {
        if (sev == VulkanMessageSeverity::Warning || sev == VulkanMessageSeverity::Error) ++self->mMessages;
        if (self->mOnMessage) {
            self->mOnMessage(sev, msg);
            return VK_FALSE;
        }
    }
    static const char* names[] = {"verbose", "info", "warning", "error"};
    std::fprintf(stderr, "[brickvox vulkan %s] %s\n", names[static_cast<int>(sev)], msg);
    return VK_FALSE;
}

Result<std::shared_ptr<Context>> Context::create(const VulkanDeviceDesc& desc) {
    std::shared_ptr<Context> ctx(new Context());

    // ---- External device: adopt, never destroy.
    if (desc.device != VK_NULL_HANDLE || desc.instance != VK_NULL_HANDLE || desc.physicalDevice != VK_NULL_HANDLE ||
        desc.queue != VK_NULL_HANDLE) {
        std::string missing;
        if (desc.instance == VK_NULL_HANDLE) missing += " instance";
        if (desc.physicalDevice == VK_NULL_HANDLE) missing += " physicalDevice";
        if (desc.device == VK_NULL_HANDLE) missing += " device";
        if (desc.queue == VK_NULL_HANDLE) missing += " queue";
        if (!missing.empty())
            return Status(ErrorCode::InvalidArgument, "external Vulkan device: missing handle(s):" + missing);
        vkGetPhysicalDeviceProperties(desc.physicalDevice, &ctx->mProps);
        std::string name = ctx->mProps.deviceName;
        if (ctx->mProps.apiVersion < VK_API_VERSION_1_2)
            return deviceError("external Vulkan device " + name + " has Vulkan " + versionString(ctx->mProps.apiVersion) +
                               "; brickvox needs 1.2");
        if (Status s = checkEnabledFeatures(desc, name); !s) return s;
        auto q = queueFamilies(desc.physicalDevice);
        if (desc.queueFamily >= q.size() || !(q[desc.queueFamily].queueFlags & VK_QUEUE_COMPUTE_BIT))
            return Status(ErrorCode::InvalidArgument, "external Vulkan device " + name + ": queue family " +
                                                          std::to_string(desc.queueFamily) + " is not compute-capable");
        ctx->mOwned = false;
        ctx->mInstance = desc.instance;
        ctx->mPhysical = desc.physicalDevice;
        ctx->mDevice = desc.device;
        ctx->mQueueFamily = desc.queueFamily;
        ctx->mQueue = desc.queue;
        return ctx;
    }

    // ---- Own device.
    ctx->mOwned = true;
    ctx->mOnMessage = desc.onMessage;

    std::uint32_t loaderVersion = VK_API_VERSION_1_0;
    if (vkEnumerateInstanceVersion(&loaderVersion) != VK_SUCCESS) loaderVersion = VK_API_VERSION_1_0;
    if (loaderVersion < VK_API_VERSION_1_1)
        return deviceError("no Vulkan 1.2 device with shaderInt64 found (the Vulkan loader is version " +
                           versionString(loaderVersion) + ")");

    std::vector<const char*> layers;
    if (desc.validation) {
        std::uint32_t n = 0;
        std::vector<VkLayerProperties> props;
        if (vkEnumerateInstanceLayerProperties(&n, nullptr) == VK_SUCCESS) {
            props.resize(n);
            if (vkEnumerateInstanceLayerProperties(&n, props.data()) >= VK_SUCCESS) props.resize(n);
            else props.clear();
        }
        bool found = std::any_of(props.begin(), props.end(),
                                 [](const VkLayerProperties& p) { return std::strcmp(p.layerName, kValidationLayer) == 0; });
        if (!found)
            return deviceError(std::string("Vulkan validation requested but the layer ") + kValidationLayer +
                               " is not installed (e.g. package vulkan-validationlayers)");
        layers.push_back(kValidationLayer);
    }

    std::vector<VkExtensionProperties> instExts;
    {
        auto collect = [&](const char* layer) {
            std::uint32_t n = 0;
            if (vkEnumerateInstanceExtensionProperties(layer, &n, nullptr) != VK_SUCCESS) return;
            std::vector<VkExtensionProperties> e(n);
            if (vkEnumerateInstanceExtensionProperties(layer, &n, e.data()) < VK_SUCCESS) return;
            e.resize(n);
            instExts.insert(instExts.end(), e.begin(), e.end());
        };
        collect(nullptr);
        for (const char* l : layers) collect(l);
    }
    std::vector<const char*> extensions;
    bool debugUtils = false;
    if (desc.validation) {
        if (!hasExtension(instExts, VK_EXT_DEBUG_UTILS_EXTENSION_NAME))
            return deviceError("Vulkan validation requested but VK_EXT_debug_utils is not available");
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        debugUtils = true;
    }
    VkInstanceCreateFlags instFlags = 0;
#ifdef VK_KHR_portability_enumeration
    if (hasExtension(instExts, VK_KHR_PORTABILITY_ENUMERATION_EXTENSION_NAME)) {
        extensions.push_back(VK_KHR_PORTABILITY_ENUMERATION_EXTENSION_NAME);
        instFlags |= VK_INSTANCE_CREATE_ENUMERATE_PORTABILITY_BIT_KHR;
    }
#endif

    auto messengerInfo = vkStruct<VkDebugUtilsMessengerCreateInfoEXT>(VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT);
    messengerInfo.messageSeverity =
        VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    messengerInfo.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                                VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    messengerInfo.pfnUserCallback = &Context::debugCallback;
    messengerInfo.pUserData = ctx.get();

    auto app = vkStruct<VkApplicationInfo>(VK_STRUCTURE_TYPE_APPLICATION_INFO);
    app.pApplicationName = "brickvox";
    app.pEngineName = "brickvox";
    app.apiVersion = VK_API_VERSION_1_2;
    // Synchronization validation (hazards between passes and frames), on request.
    const VkValidationFeatureEnableEXT syncEnable = VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
    auto features = vkStruct<VkValidationFeaturesEXT>(VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT);
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = &syncEnable;
    auto ici = vkStruct<VkInstanceCreateInfo>(VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO);
    ici.pNext = debugUtils ? &messengerInfo : nullptr;  // also catches vkCreateInstance/vkDestroyInstance messages
    if (desc.validation && desc.synchronizationValidation) {  // (messengerInfo is reused alone later: chain ahead of it)
        features.pNext = ici.pNext;
        ici.pNext = &features;
    }
    ici.flags = instFlags;
    ici.pApplicationInfo = &app;
    ici.enabledLayerCount = static_cast<std::uint32_t>(layers.size());
    ici.ppEnabledLayerNames = layers.data();
    ici.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
    ici.ppEnabledExtensionNames = extensions.data();
    VkResult r = vkCreateInstance(&ici, nullptr, &ctx->mInstance);
    if (r != VK_SUCCESS) {
        ctx->mInstance = VK_NULL_HANDLE;
        if (r == VK_ERROR_INCOMPATIBLE_DRIVER)
            return deviceError("no Vulkan 1.2 device with shaderInt64 found (the Vulkan loader found no driver: "
                               "vkCreateInstance returned VK_ERROR_INCOMPATIBLE_DRIVER)");
        return vkError("vkCreateInstance", r);
    }
    pinVulkanModules();

    if (debugUtils) {
        auto createMessenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(ctx->mInstance, "vkCreateDebugUtilsMessengerEXT"));
        if (!createMessenger) return deviceError("vkCreateDebugUtilsMessengerEXT is not available");
        r = createMessenger(ctx->mInstance, &messengerInfo, nullptr, &ctx->mMessenger);
        if (r != VK_SUCCESS) {
            ctx->mMessenger = VK_NULL_HANDLE;
            return vkError("vkCreateDebugUtilsMessengerEXT", r);
        }
    }

    std::uint32_t count = 0;
    r = vkEnumeratePhysicalDevices(ctx->mInstance, &count, nullptr);
    if (r != VK_SUCCESS && r != VK_INCOMPLETE) return vkError("vkEnumeratePhysicalDevices", r);
    std::vector<VkPhysicalDevice> pds(count);
    if (count) {
        r = vkEnumeratePhysicalDevices(ctx->mInstance, &count, pds.data());
        if (r != VK_SUCCESS && r != VK_INCOMPLETE) return vkError("vkEnumeratePhysicalDevices", r);
        pds.resize(count);
    }
    if (pds.empty()) return deviceError("no Vulkan 1.2 device with shaderInt64 found (no Vulkan devices)");
    std::vector<Candidate> all;
    for (VkPhysicalDevice pd : pds) all.push_back(inspect(pd));
    auto sel = selectDevice(all, desc);
    if (!sel) return sel.status();
    const Candidate& chosen = all[sel.value()];

    ctx->mPhysical = chosen.pd;
    ctx->mProps = chosen.props;
    ctx->mQueueFamily = chosen.family;

    float priority = 1.0f;
    auto qci = vkStruct<VkDeviceQueueCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO);
    qci.queueFamilyIndex = chosen.family;
    qci.queueCount = 1;
    qci.pQueuePriorities = &priority;

    auto f12 = vkStruct<VkPhysicalDeviceVulkan12Features>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES);
    f12.scalarBlockLayout = VK_TRUE;
    f12.hostQueryReset = VK_TRUE;
    f12.bufferDeviceAddress = VK_FALSE;
    auto f11 = vkStruct<VkPhysicalDeviceVulkan11Features>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES, &f12);
    auto f2 = vkStruct<VkPhysicalDeviceFeatures2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f11);
    f2.features.shaderInt64 = VK_TRUE;

    std::vector<const char*> devExts;
    if (chosen.portabilitySubset) devExts.push_back("VK_KHR_portability_subset");

    auto dci = vkStruct<VkDeviceCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &f2);
    dci.queueCreateInfoCount = 1;
    dci.pQueueCreateInfos = &qci;
    dci.enabledExtensionCount = static_cast<std::uint32_t>(devExts.size());
    dci.ppEnabledExtensionNames = devExts.data();
    r = vkCreateDevice(ctx->mPhysical, &dci, nullptr, &ctx->mDevice);
    if (r != VK_SUCCESS) {
        ctx->mDevice = VK_NULL_HANDLE;
        return vkStatus(r, std::string("vkCreateDevice failed on ") + chosen.props.deviceName);
    }
    vkGetDeviceQueue(ctx->mDevice, ctx->mQueueFamily, 0, &ctx->mQueue);
    return ctx;
}

Context::~Context() {
    if (!mOwned) return;
    if (mDevice != VK_NULL_HANDLE) {
        vkDeviceWaitIdle(mDevice);
        vkDestroyDevice(mDevice, nullptr);
    }
    if (mMessenger != VK_NULL_HANDLE) {
        auto destroyMessenger = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(mInstance, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroyMessenger) destroyMessenger(mInstance, mMessenger, nullptr);
    }
    if (mInstance != VK_NULL_HANDLE) vkDestroyInstance(mInstance, nullptr);
}

std::uint32_t Context::findMemoryType(std::uint32_t typeBits, VkMemoryPropertyFlags required) const {
    VkPhysicalDeviceMemoryProperties mp{};
    vkGetPhysicalDeviceMemoryProperties(mPhysical, &mp);
    for (std::uint32_t i = 0; i < mp.memoryTypeCount; ++i)
        if ((typeBits & (1u << i)) && (mp.memoryTypes[i].propertyFlags & required) == required) return i;
    return UINT32_MAX;
}

// ---- Buffers

Result<Buffer> createBuffer(const Context& ctx, VkDeviceSize size, MemoryKind kind, VkBufferUsageFlags extraUsage) {
    const char* kindName = kind == MemoryKind::HostVisible ? "host-visible" : "device";
    VkDeviceSize allocSize = std::max<VkDeviceSize>(size, 16);

    auto m3 = vkStruct<VkPhysicalDeviceMaintenance3Properties>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES);
    auto p2 = vkStruct<VkPhysicalDeviceProperties2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &m3);
    vkGetPhysicalDeviceProperties2(ctx.physicalDevice(), &p2);
    if (m3.maxMemoryAllocationSize != 0 && allocSize > m3.maxMemoryAllocationSize)
        return Status(ErrorCode::OutOfMemory, std::string("Vulkan ") + kindName + " buffer of " + std::to_string(size) +
                                                  " bytes exceeds maxMemoryAllocationSize (" +
                                                  std::to_string(m3.maxMemoryAllocationSize) + " bytes) of " +
                                                  ctx.deviceName());

    Buffer b;
    auto bci = vkStruct<VkBufferCreateInfo>(VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO);
    bci.size = allocSize;
    bci.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT |
                extraUsage;
    bci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    VkResult r = vkCreateBuffer(ctx.device(), &bci, nullptr, &b.buffer);
    if (r != VK_SUCCESS) return vkStatus(r, std::string("vkCreateBuffer (") + std::to_string(size) + " bytes) failed");

    VkMemoryRequirements req{};
    vkGetBufferMemoryRequirements(ctx.device(), b.buffer, &req);
    if (m3.maxMemoryAllocationSize != 0 && req.size > m3.maxMemoryAllocationSize) {
        vkDestroyBuffer(ctx.device(), b.buffer, nullptr);
        return Status(ErrorCode::OutOfMemory, std::string("Vulkan ") + kindName + " buffer of " + std::to_string(size) +
                                                  " bytes exceeds maxMemoryAllocationSize (" +
                                                  std::to_string(m3.maxMemoryAllocationSize) + " bytes)");
    }
    std::uint32_t type = UINT32_MAX;
    if (kind == MemoryKind::HostVisible) {
        const VkMemoryPropertyFlags hv = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
        type = ctx.findMemoryType(req.memoryTypeBits, hv | VK_MEMORY_PROPERTY_HOST_CACHED_BIT);  // fast readback
        if (type == UINT32_MAX) type = ctx.findMemoryType(req.memoryTypeBits, hv);
    } else {
        type = ctx.findMemoryType(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
        if (type == UINT32_MAX) type = ctx.findMemoryType(req.memoryTypeBits, 0);
    }
    if (type == UINT32_MAX) {
        vkDestroyBuffer(ctx.device(), b.buffer, nullptr);
        return deviceError(std::string("no ") + kindName + " memory type for a storage buffer on " + ctx.deviceName());
    }
    VkPhysicalDeviceMemoryProperties mp{};
    vkGetPhysicalDeviceMemoryProperties(ctx.physicalDevice(), &mp);
    VkDeviceSize heapSize = mp.memoryHeaps[mp.memoryTypes[type].heapIndex].size;
    if (req.size > heapSize) {
        vkDestroyBuffer(ctx.device(), b.buffer, nullptr);
        return Status(ErrorCode::OutOfMemory, std::string("Vulkan ") + kindName + " buffer of " + std::to_string(size) +
                                                  " bytes exceeds its memory heap (" + std::to_string(heapSize) +
                                                  " bytes) on " + ctx.deviceName());
    }

    auto mai = vkStruct<VkMemoryAllocateInfo>(VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO);
    mai.allocationSize = req.size;
    mai.memoryTypeIndex = type;
    r = vkAllocateMemory(ctx.device(), &mai, nullptr, &b.memory);
    if (r != VK_SUCCESS) {
        vkDestroyBuffer(ctx.device(), b.buffer, nullptr);
        return vkStatus(r, std::string("vkAllocateMemory (") + kindName + ", " + std::to_string(req.size) + " bytes) failed");
    }
    r = vkBindBufferMemory(ctx.device(), b.buffer, b.memory, 0);
    if (r == VK_SUCCESS && kind == MemoryKind::HostVisible) {
        r = vkMapMemory(ctx.device(), b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped);
        if (r != VK_SUCCESS) b.mapped = nullptr;
    }
    if (r != VK_SUCCESS) {
        destroyBuffer(ctx, b);
        return vkError("vkBindBufferMemory/vkMapMemory", r);
    }
    b.size = size;
    return b;
}

void destroyBuffer(const Context& ctx, Buffer& b) {
    if (b.mapped && b.memory != VK_NULL_HANDLE) vkUnmapMemory(ctx.device(), b.memory);
    if (b.buffer != VK_NULL_HANDLE) vkDestroyBuffer(ctx.device(), b.buffer, nullptr);
    if (b.memory != VK_NULL_HANDLE) vkFreeMemory(ctx.device(), b.memory, nullptr);
    b = Buffer{};
}

// ---- Pipelines

Result<Pipeline> createPipeline(const Context& ctx, std::span<const std::uint32_t> spirv, std::uint32_t bindings,
                                std::uint32_t pushBytes, const char* name) {
    std::string label = name ? name : "(unnamed)";
    if (spirv.empty() || spirv[0] != 0x07230203u)
        return Status(ErrorCode::InvalidArgument, "compute pipeline " + label + ": not SPIR-V");
    if (pushBytes > ctx.limits().maxPushConstantsSize)
        return Status(ErrorCode::InvalidArgument, "compute pipeline " + label + ": " + std::to_string(pushBytes) +
                                                      " push-constant bytes exceed the device limit " +
                                                      std::to_string(ctx.limits().maxPushConstantsSize));
    VkDevice dev = ctx.device();
    Pipeline p;
    p.bindings = bindings;

    auto smci = vkStruct<VkShaderModuleCreateInfo>(VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO);
    smci.codeSize = spirv.size_bytes();
    smci.pCode = spirv.data();
    VkShaderModule module = VK_NULL_HANDLE;
    VkResult r = vkCreateShaderModule(dev, &smci, nullptr, &module);
    if (r != VK_SUCCESS) return vkStatus(r, "vkCreateShaderModule (" + label + ") failed");

    std::vector<VkDescriptorSetLayoutBinding> lb(bindings);
    for (std::uint32_t i = 0; i < bindings; ++i) {
        lb[i] = {};
        lb[i].binding = i;
        lb[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        lb[i].descriptorCount = 1;
        lb[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
    }
    auto dslci = vkStruct<VkDescriptorSetLayoutCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO);
    dslci.bindingCount = bindings;
    dslci.pBindings = lb.data();
    r = vkCreateDescriptorSetLayout(dev, &dslci, nullptr, &p.setLayout);
    if (r == VK_SUCCESS) {
        VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, pushBytes};
        auto plci = vkStruct<VkPipelineLayoutCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO);
        plci.setLayoutCount = 1;
        plci.pSetLayouts = &p.setLayout;
        plci.pushConstantRangeCount = pushBytes > 0 ? 1 : 0;
        plci.pPushConstantRanges = pushBytes > 0 ? &range : nullptr;
        r = vkCreatePipelineLayout(dev, &plci, nullptr, &p.layout);
        if (r != VK_SUCCESS) p.layout = VK_NULL_HANDLE;
    } else {
        p.setLayout = VK_NULL_HANDLE;
    }
    if (r == VK_SUCCESS) {
        auto cpci = vkStruct<VkComputePipelineCreateInfo>(VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO);
        cpci.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
        cpci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
        cpci.stage.module = module;
        cpci.stage.pName = "main";
        cpci.layout = p.layout;
        r = vkCreateComputePipelines(dev, VK_NULL_HANDLE, 1, &cpci, nullptr, &p.pipeline);
        if (r != VK_SUCCESS) p.pipeline = VK_NULL_HANDLE;
    }
    vkDestroyShaderModule(dev, module, nullptr);
    if (r != VK_SUCCESS) {
        destroyPipeline(ctx, p);
        return vkStatus(r, "creating compute pipeline " + label + " failed");
    }
    return p;
}

void destroyPipeline(const Context& ctx, Pipeline& p) {
    VkDevice dev = ctx.device();
    if (p.pipeline != VK_NULL_HANDLE) vkDestroyPipeline(dev, p.pipeline, nullptr);
    if (p.layout != VK_NULL_HANDLE) vkDestroyPipelineLayout(dev, p.layout, nullptr);
    if (p.setLayout != VK_NULL_HANDLE) vkDestroyDescriptorSetLayout(dev, p.setLayout, nullptr);
    p = Pipeline{};
}

// ---- Submitter
// The fence is created signaled and is unsignaled only while a submission is in flight, so the
// destructor and begin() can wait for work that a timed-out submitAndWait left behind.

Result<std::unique_ptr<Submitter>> Submitter::create(std::shared_ptr<Context> ctx) {
    if (!ctx) return Status(ErrorCode::InvalidArgument, "Submitter: no Vulkan context");
    std::unique_ptr<Submitter> s(new Submitter());
    s->mCtx = std::move(ctx);
    VkDevice dev = s->mCtx->device();
    auto cpci = vkStruct<VkCommandPoolCreateInfo>(VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO);
    cpci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    cpci.queueFamilyIndex = s->mCtx->queueFamily();
    VkResult r = vkCreateCommandPool(dev, &cpci, nullptr, &s->mPool);
    if (r != VK_SUCCESS) {
        s->mPool = VK_NULL_HANDLE;
        return vkError("vkCreateCommandPool", r);
    }
    auto cbai = vkStruct<VkCommandBufferAllocateInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO);
    cbai.commandPool = s->mPool;
    cbai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    cbai.commandBufferCount = 1;
    r = vkAllocateCommandBuffers(dev, &cbai, &s->mCmd);
    if (r != VK_SUCCESS) {
        s->mCmd = VK_NULL_HANDLE;
        return vkError("vkAllocateCommandBuffers", r);
    }
    auto fci = vkStruct<VkFenceCreateInfo>(VK_STRUCTURE_TYPE_FENCE_CREATE_INFO);
    fci.flags = VK_FENCE_CREATE_SIGNALED_BIT;
    r = vkCreateFence(dev, &fci, nullptr, &s->mFence);
    if (r != VK_SUCCESS) {
        s->mFence = VK_NULL_HANDLE;
        return vkError("vkCreateFence", r);
    }
    return s;
}

Submitter::~Submitter() {
    if (!mCtx) return;
    VkDevice dev = mCtx->device();
    if (mFence != VK_NULL_HANDLE) {
        if (vkGetFenceStatus(dev, mFence) == VK_NOT_READY) vkWaitForFences(dev, 1, &mFence, VK_TRUE, kFenceTimeoutNs);
        vkDestroyFence(dev, mFence, nullptr);
    }
    if (mPool != VK_NULL_HANDLE) vkDestroyCommandPool(dev, mPool, nullptr);  // frees mCmd
}

VkCommandBuffer Submitter::begin() {
    VkDevice dev = mCtx->device();
    if (vkGetFenceStatus(dev, mFence) == VK_NOT_READY &&
        vkWaitForFences(dev, 1, &mFence, VK_TRUE, kFenceTimeoutNs) != VK_SUCCESS)
        return VK_NULL_HANDLE;  // previous submission still running (device hung)
    if (vkResetCommandBuffer(mCmd, 0) != VK_SUCCESS) return VK_NULL_HANDLE;
    auto bi = vkStruct<VkCommandBufferBeginInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO);
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    if (vkBeginCommandBuffer(mCmd, &bi) != VK_SUCCESS) return VK_NULL_HANDLE;
    return mCmd;
}

Status Submitter::submitAndWait() {
    VkDevice dev = mCtx->device();
    VkResult r = vkEndCommandBuffer(mCmd);
    if (r != VK_SUCCESS) return vkError("vkEndCommandBuffer", r);
    r = vkResetFences(dev, 1, &mFence);
    if (r != VK_SUCCESS) return vkError("vkResetFences", r);
    auto si = vkStruct<VkSubmitInfo>(VK_STRUCTURE_TYPE_SUBMIT_INFO);
    si.commandBufferCount = 1;
    si.pCommandBuffers = &mCmd;
    r = vkQueueSubmit(mCtx->queue(), 1, &si, mFence);
    if (r != VK_SUCCESS) {
        vkQueueSubmit(mCtx->queue(), 0, nullptr, mFence);  // keep "unsignaled = in flight" true
        return vkError("vkQueueSubmit", r);
    }
    r = vkWaitForFences(dev, 1, &mFence, VK_TRUE, kFenceTimeoutNs);
    if (r == VK_TIMEOUT)
        return Status(ErrorCode::DeviceError,
                      "Vulkan submission timeout: the GPU did not finish within " + std::to_string(kFenceTimeoutNs / 1000000000ull) +
                          " s on " + mCtx->deviceName() + " (vkWaitForFences: VK_TIMEOUT)",
                      std::int32_t(VK_TIMEOUT));
    if (r != VK_SUCCESS) return vkError("vkWaitForFences", r);
    return Status::ok();
}

void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags src, VkAccessFlags srcAccess, VkPipelineStageFlags dst,
                   VkAccessFlags dstAccess) {
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    mb.srcAccessMask = srcAccess;
    mb.dstAccessMask = dstAccess;
    vkCmdPipelineBarrier(cmd, src, dst, 0, 1, &mb, 0, nullptr, 0, nullptr);
}

}  // namespace bvx::vk

namespace bvx {

// ASan builds (BRICKVOX_SANITIZE): LeakSanitizer runs at exit, after vkDestroyInstance unloaded the
// ICDs and layers; what their globals still pointed to then looks leaked, and their frames print
// as "<unknown module>", which no suppression can name. Pinned (RTLD_NODELETE) they stay loaded:
// their globals stay roots, and their own leaks keep their names (cmake/sanitizers/lsan.supp).
void pinVulkanModules() {
#if defined(__SANITIZE_ADDRESS__)
    std::vector<std::string> names;
    dl_iterate_phdr(
        [](dl_phdr_info* info, std::size_t, void* out) {
            const char* name = info->dlpi_name;
            if (name && (std::strstr(name, "/libvulkan_") || std::strstr(name, "/libVkLayer_")))
                static_cast<std::vector<std::string>*>(out)->push_back(name);
            return 0;
        },
        &names);
    for (const auto& n : names) (void)dlopen(n.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);  // after the walk: no dlopen under its lock
#endif
}

}  // namespace bvx
