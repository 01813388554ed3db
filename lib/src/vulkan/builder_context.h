// Access to the device of a Vulkan builder, for code that shares it (the Vulkan tracer).
#pragma once
#include <memory>

#include "brickvox/builder.h"
#include "vulkan/context.h"

namespace bvx::vk {

// The Context of a builder created with Backend::Vulkan; nullptr for any other builder.
std::shared_ptr<Context> builderContext(const Builder& builder);

}  // namespace bvx::vk
