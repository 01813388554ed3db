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

// `messages` counts Vulkan validation messages (printed to stderr); it must outlive the builder.
inline bvx::BuilderDesc builderDesc(const Args& args, const std::string& backend, unsigned threads,
                                    std::shared_ptr<std::atomic<std::uint64_t>> messages) {
    bvx::BuilderDesc desc;
    desc.backend = backend == "vulkan" ? bvx::Backend::Vulkan : bvx::Backend::Cpu;
    desc.threads = threads;
    if (args.has("device")) {
        const std::string d = args.get("device");
        if (!d.empty() && d.find_first_not_of("0123456789") == std::string::npos) desc.vulkan.deviceIndex = std::stoi(d);
        else desc.vulkan.deviceName = d;
    }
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
