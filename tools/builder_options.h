// The BuilderDesc every command builds from its --backend / --threads / --device / --vk-validation.
#pragma once
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include <brickvox/builder.h>

#include "args.h"

namespace bvxtool {

// The largest --device index taken (the library then names an index beyond the devices present).
inline constexpr unsigned long long kMaxDeviceIndex = 65535;

// --device N|NAME into `vk`: digits are an index (0..kMaxDeviceIndex), anything else a name
// substring. Returns an error message, empty when fine.
inline std::string applyDevice(const Args& args, bvx::VulkanDeviceDesc& vk) {
    if (!args.has("device")) return {};
    const std::string d = args.get("device");
    if (d.empty()) return "--device expects an index or a name, got ''";
    if (d.find_first_not_of("0123456789") == std::string::npos) {
        unsigned long long i = 0;
        if (!parseUnsigned(d, i) || i > kMaxDeviceIndex)
            return "--device index " + d + " is out of range (0.." + std::to_string(kMaxDeviceIndex) + ")";
        vk.deviceIndex = int(i);
    } else {
        vk.deviceName = d;
    }
    return {};
}

// `messages` counts Vulkan validation messages (printed to stderr); it must outlive the builder.
// A bad --device sets `error`.
inline bvx::BuilderDesc builderDesc(const Args& args, const std::string& backend, unsigned threads,
                                    std::shared_ptr<std::atomic<std::uint64_t>> messages, std::string& error) {
    bvx::BuilderDesc desc;
    desc.backend = backend == "vulkan" ? bvx::Backend::Vulkan : bvx::Backend::Cpu;
    desc.threads = threads;
    error = applyDevice(args, desc.vulkan);
    if (args.has("vk-validation")) {
        desc.vulkan.validation = true;
        desc.vulkan.onMessage = [messages](bvx::VulkanMessageSeverity, const char* m) {
            ++*messages;
            std::fprintf(stderr, "vulkan: %s\n", m);
        };
    }
    return desc;
}

}  // namespace bvxtool
