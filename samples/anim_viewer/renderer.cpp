#include "renderer.h"

#include <cstring>

#include "gbuffer_frag_spv.h"
#include "gbuffer_vert_spv.h"
#include "rays_ao_spv.h"
#include "rays_composite_spv.h"
#include "rays_reflect_spv.h"
#include "rays_shadow_spv.h"

namespace viewer {
namespace {

constexpr VkFormat kPosFormat = VK_FORMAT_R32G32B32A32_SFLOAT;
constexpr VkFormat kNormalFormat = VK_FORMAT_R32G32B32A32_SFLOAT;
constexpr VkFormat kAlbedoFormat = VK_FORMAT_R8G8B8A8_UNORM;
constexpr VkFormat kTriFormat = VK_FORMAT_R32_UINT;
constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
constexpr VkFormat kOutputFormat = VK_FORMAT_R8G8B8A8_UNORM;
constexpr std::uint32_t kQueries = 6;  // raster begin, then the end of raster, shadow, ao, reflect, composite

#define VK_TRY(call, what)                                  \
    do {                                                    \
        if (VkResult r_ = (call); r_ != VK_SUCCESS) return vkError(what, r_); \
    } while (0)

void imageBarrier(VkCommandBuffer cmd, VkImage image, VkImageLayout from, VkImageLayout to, VkPipelineStageFlags srcStage,
                  VkAccessFlags srcAccess, VkPipelineStageFlags dstStage, VkAccessFlags dstAccess) {
    VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    b.srcAccessMask = srcAccess;
    b.dstAccessMask = dstAccess;
    b.oldLayout = from;
    b.newLayout = to;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = image;
    b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vkCmdPipelineBarrier(cmd, srcStage, dstStage, 0, 0, nullptr, 0, nullptr, 1, &b);
}

void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags srcStage, VkAccessFlags srcAccess, VkPipelineStageFlags dstStage,
                   VkAccessFlags dstAccess) {
    VkMemoryBarrier b{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    b.srcAccessMask = srcAccess;
    b.dstAccessMask = dstAccess;
    vkCmdPipelineBarrier(cmd, srcStage, dstStage, 0, 1, &b, 0, nullptr, 0, nullptr);
}

VkDescriptorBufferInfo bufferInfo(const bvx::VulkanBufferRange& r) {
    return {r.buffer, r.offset, r.size};  // the builder's ranges are never empty
}

}  // namespace

Renderer::~Renderer() {
    VkDevice d = mGpu.device;
    if (!d) return;
    vkDeviceWaitIdle(d);
    destroyTargets();
    for (Slot& s : mSlots) {
        mGpu.destroyBuffer(s.overlay);
        mGpu.destroyBuffer(s.counters);
        if (s.queries) vkDestroyQueryPool(d, s.queries, nullptr);
    }
    for (VkPipeline p : mCompute)
        if (p) vkDestroyPipeline(d, p, nullptr);
    if (mRaster) vkDestroyPipeline(d, mRaster, nullptr);
    if (mRenderPass) vkDestroyRenderPass(d, mRenderPass, nullptr);
    if (mPool) vkDestroyDescriptorPool(d, mPool, nullptr);
    if (mGraphicsPipeLayout) vkDestroyPipelineLayout(d, mGraphicsPipeLayout, nullptr);
    if (mComputePipeLayout) vkDestroyPipelineLayout(d, mComputePipeLayout, nullptr);
    if (mGraphicsLayout) vkDestroyDescriptorSetLayout(d, mGraphicsLayout, nullptr);
    if (mComputeLayout) vkDestroyDescriptorSetLayout(d, mComputeLayout, nullptr);
}

bvx::Status Renderer::create(std::uint32_t slots, bool gbufferReadback) {
    VkDevice d = mGpu.device;
    mGbufferReadback = gbufferReadback;
    mTimestampMs = double(mGpu.props.limits.timestampPeriod) * 1e-6;
    // Set layouts: the raster reads the TriRecords; the compute passes read everything.
    VkDescriptorSetLayoutBinding gb{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT};
    VkDescriptorSetLayoutCreateInfo li{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    li.bindingCount = 1;
    li.pBindings = &gb;
    VK_TRY(vkCreateDescriptorSetLayout(d, &li, nullptr, &mGraphicsLayout), "vkCreateDescriptorSetLayout");
    std::vector<VkDescriptorSetLayoutBinding> cb;
    for (std::uint32_t i = 0; i < VB_BINDINGS; ++i) {
        const bool image = i == VB_GPOS || i == VB_GNORMAL || i == VB_GALBEDO || i == VB_GTRI || i == VB_OUTPUT;
        cb.push_back({i, image ? VK_DESCRIPTOR_TYPE_STORAGE_IMAGE : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT});
    }
    li.bindingCount = std::uint32_t(cb.size());
    li.pBindings = cb.data();
    VK_TRY(vkCreateDescriptorSetLayout(d, &li, nullptr, &mComputeLayout), "vkCreateDescriptorSetLayout");

    VkPushConstantRange pr{VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof(RasterPush)};
    VkPipelineLayoutCreateInfo pli{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    pli.setLayoutCount = 1;
    pli.pSetLayouts = &mGraphicsLayout;
    pli.pushConstantRangeCount = 1;
    pli.pPushConstantRanges = &pr;
    VK_TRY(vkCreatePipelineLayout(d, &pli, nullptr, &mGraphicsPipeLayout), "vkCreatePipelineLayout");
    pr = {VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(ViewPush)};
    pli.pSetLayouts = &mComputeLayout;
    VK_TRY(vkCreatePipelineLayout(d, &pli, nullptr, &mComputePipeLayout), "vkCreatePipelineLayout");

    VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, slots * (VB_BINDINGS + 1)},
                                     {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, slots * 5}};
    VkDescriptorPoolCreateInfo dpi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dpi.maxSets = 2 * slots;
    dpi.poolSizeCount = 2;
    dpi.pPoolSizes = sizes;
    VK_TRY(vkCreateDescriptorPool(d, &dpi, nullptr, &mPool), "vkCreateDescriptorPool");

    mSlots.resize(slots);
    for (Slot& s : mSlots) {
        VkDescriptorSetLayout layouts[2] = {mGraphicsLayout, mComputeLayout};
        VkDescriptorSet sets[2];
        VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
        ai.descriptorPool = mPool;
        ai.descriptorSetCount = 2;
        ai.pSetLayouts = layouts;
        VK_TRY(vkAllocateDescriptorSets(d, &ai, sets), "vkAllocateDescriptorSets");
        s.graphicsSet = sets[0];
        s.computeSet = sets[1];
        VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
        qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
        qi.queryCount = kQueries;
        VK_TRY(vkCreateQueryPool(d, &qi, nullptr, &s.queries), "vkCreateQueryPool");
        if (auto st = mGpu.createBuffer(sizeof(RayCounters), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, true,
                                        s.counters);
            !st)
            return st;
    }
    return createPipelines();
}

bvx::Status Renderer::createPipelines() {
    VkDevice d = mGpu.device;
    // The G-buffer render pass: four colour targets and depth, left in GENERAL for the compute passes.
    VkAttachmentDescription att[5]{};
    const VkFormat formats[5] = {kPosFormat, kNormalFormat, kAlbedoFormat, kTriFormat, kDepthFormat};
    for (int i = 0; i < 5; ++i) {
        att[i].format = formats[i];
        att[i].samples = VK_SAMPLE_COUNT_1_BIT;
        att[i].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        att[i].storeOp = i < 4 ? VK_ATTACHMENT_STORE_OP_STORE : VK_ATTACHMENT_STORE_OP_DONT_CARE;
        att[i].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
        att[i].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        att[i].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
        att[i].finalLayout = i < 4 ? VK_IMAGE_LAYOUT_GENERAL : VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
    }
    VkAttachmentReference colour[4] = {{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL},
                                       {1, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL},
                                       {2, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL},
                                       {3, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL}};
    VkAttachmentReference depth{4, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
    VkSubpassDescription sub{};
    sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    sub.colorAttachmentCount = 4;
    sub.pColorAttachments = colour;
    sub.pDepthStencilAttachment = &depth;
    // In: the previous frame's compute and transfer reads of the targets are done (WAR), and the
    // depth target's last writes. Out: the targets are read by the compute passes and transfers.
    VkSubpassDependency deps[2]{};
    deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
    deps[0].dstSubpass = 0;
    deps[0].srcStageMask = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT |
                           VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    deps[0].srcAccessMask = VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    deps[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
                           VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
    deps[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT |
                            VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT;
    deps[1].srcSubpass = 0;
    deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
    deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    deps[1].dstStageMask = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
    deps[1].dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT;
    VkRenderPassCreateInfo rpi{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    rpi.attachmentCount = 5;
    rpi.pAttachments = att;
    rpi.subpassCount = 1;
    rpi.pSubpasses = &sub;
    rpi.dependencyCount = 2;
    rpi.pDependencies = deps;
    VK_TRY(vkCreateRenderPass(d, &rpi, nullptr, &mRenderPass), "vkCreateRenderPass");

    VkShaderModule vs, fs;
    if (auto s = mGpu.createShader(gbuffer_vert_spv, sizeof(gbuffer_vert_spv), vs); !s) return s;
    if (auto s = mGpu.createShader(gbuffer_frag_spv, sizeof(gbuffer_frag_spv), fs); !s) return s;
    VkPipelineShaderStageCreateInfo stages[2]{};
    stages[0] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_VERTEX_BIT, vs, "main"};
    stages[1] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_FRAGMENT_BIT, fs, "main"};
    VkPipelineVertexInputStateCreateInfo vin{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    vp.viewportCount = 1;
    vp.scissorCount = 1;
    VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    rs.polygonMode = VK_POLYGON_MODE_FILL;
    rs.cullMode = VK_CULL_MODE_NONE;  // open meshes and flags are seen from both sides
    rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    rs.lineWidth = 1.0f;
    VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    ds.depthTestEnable = VK_TRUE;
    ds.depthWriteEnable = VK_TRUE;
    ds.depthCompareOp = VK_COMPARE_OP_LESS;
    VkPipelineColorBlendAttachmentState blend[4]{};
    for (auto& b : blend) b.colorWriteMask = 0xF;  // identical for all: independentBlend is not required
    VkPipelineColorBlendStateCreateInfo cbs{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    cbs.attachmentCount = 4;
    cbs.pAttachments = blend;
    VkDynamicState dyn[2] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    VkPipelineDynamicStateCreateInfo dsi{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dsi.dynamicStateCount = 2;
    dsi.pDynamicStates = dyn;
    VkGraphicsPipelineCreateInfo gpi{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    gpi.stageCount = 2;
    gpi.pStages = stages;
    gpi.pVertexInputState = &vin;
    gpi.pInputAssemblyState = &ia;
    gpi.pViewportState = &vp;
    gpi.pRasterizationState = &rs;
    gpi.pMultisampleState = &ms;
    gpi.pDepthStencilState = &ds;
    gpi.pColorBlendState = &cbs;
    gpi.pDynamicState = &dsi;
    gpi.layout = mGraphicsPipeLayout;
    gpi.renderPass = mRenderPass;
    VkResult r = vkCreateGraphicsPipelines(d, VK_NULL_HANDLE, 1, &gpi, nullptr, &mRaster);
    vkDestroyShaderModule(d, vs, nullptr);
    vkDestroyShaderModule(d, fs, nullptr);
    if (r != VK_SUCCESS) return vkError("vkCreateGraphicsPipelines", r);

    const std::uint32_t* code[4] = {rays_shadow_spv, rays_ao_spv, rays_reflect_spv, rays_composite_spv};
    const std::size_t bytes[4] = {sizeof(rays_shadow_spv), sizeof(rays_ao_spv), sizeof(rays_reflect_spv), sizeof(rays_composite_spv)};
    for (int i = 0; i < 4; ++i) {
        VkShaderModule m;
        if (auto s = mGpu.createShader(code[i], bytes[i], m); !s) return s;
        VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
        ci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT, m, "main"};
        ci.layout = mComputePipeLayout;
        r = vkCreateComputePipelines(d, VK_NULL_HANDLE, 1, &ci, nullptr, &mCompute[i]);
        vkDestroyShaderModule(d, m, nullptr);
        if (r != VK_SUCCESS) return vkError("vkCreateComputePipelines", r);
    }
    return bvx::Status::ok();
}

void Renderer::destroyTargets() {
    VkDevice d = mGpu.device;
    if (mFramebuffer) vkDestroyFramebuffer(d, mFramebuffer, nullptr);
    mFramebuffer = VK_NULL_HANDLE;
    for (Image* i : {&mPos, &mNormal, &mAlbedo, &mTri, &mDepth, &mOutput}) mGpu.destroyImage(*i);
    mGpu.destroyBuffer(mPixels);
    for (Slot& s : mSlots) {
        mGpu.destroyBuffer(s.image);
        mGpu.destroyBuffer(s.gbuffer);
    }
}

bvx::Status Renderer::resize(std::uint32_t width, std::uint32_t height) {
    if (width == mWidth && height == mHeight && mFramebuffer) return bvx::Status::ok();
    const VkPhysicalDeviceLimits& lim = mGpu.props.limits;
    const std::uint64_t pixelBytes = std::uint64_t(width) * height * sizeof(PixelRays);
    if (width > lim.maxImageDimension2D || height > lim.maxImageDimension2D || width > lim.maxFramebufferWidth ||
        height > lim.maxFramebufferHeight)
        return bvx::Status(bvx::ErrorCode::InvalidArgument, "image size " + std::to_string(width) + "x" + std::to_string(height) +
                                                                " exceeds the device's limit of " + std::to_string(lim.maxImageDimension2D) +
                                                                " pixels per side");
    if (pixelBytes > lim.maxStorageBufferRange)
        return bvx::Status(bvx::ErrorCode::InvalidArgument, "image size " + std::to_string(width) + "x" + std::to_string(height) + " needs " +
                                                                std::to_string(pixelBytes) + " bytes of per-pixel ray records, over the device's "
                                                                "maxStorageBufferRange of " + std::to_string(lim.maxStorageBufferRange));
    if (mFramebuffer) vkDeviceWaitIdle(mGpu.device);
    destroyTargets();
    mWidth = width;
    mHeight = height;
    return createTargets();
}

bvx::Status Renderer::createTargets() {
    const VkImageUsageFlags target = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    struct {
        Image* img;
        VkFormat f;
        VkImageUsageFlags u;
        VkImageAspectFlags a;
    } list[] = {{&mPos, kPosFormat, target, VK_IMAGE_ASPECT_COLOR_BIT},
                {&mNormal, kNormalFormat, target, VK_IMAGE_ASPECT_COLOR_BIT},
                {&mAlbedo, kAlbedoFormat, target, VK_IMAGE_ASPECT_COLOR_BIT},
                {&mTri, kTriFormat, target, VK_IMAGE_ASPECT_COLOR_BIT},
                {&mDepth, kDepthFormat, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, VK_IMAGE_ASPECT_DEPTH_BIT},
                {&mOutput, kOutputFormat, VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, VK_IMAGE_ASPECT_COLOR_BIT}};
    for (auto& e : list)
        if (auto s = mGpu.createImage(mWidth, mHeight, e.f, e.u, e.a, *e.img); !s) return s;
    const VkDeviceSize pixels = VkDeviceSize(mWidth) * mHeight;
    if (auto s = mGpu.createBuffer(pixels * sizeof(PixelRays), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, false,
                                   mPixels);
        !s)
        return s;
    for (Slot& sl : mSlots) {
        if (auto s = mGpu.createBuffer(pixels * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, sl.image); !s) return s;
        if (mGbufferReadback)
            if (auto s = mGpu.createBuffer(pixels * (16 + 16 + 4 + sizeof(PixelRays)) + sizeof(bvx::layout::FrameInfo), VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, sl.gbuffer);
                !s)
                return s;
        mGpu.destroyBuffer(sl.overlay);
        if (auto s = mGpu.createBuffer(pixels + 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true, sl.overlay); !s) return s;
        sl.used = false;
    }
    VkImageView views[5] = {mPos.view, mNormal.view, mAlbedo.view, mTri.view, mDepth.view};
    VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    fi.renderPass = mRenderPass;
    fi.attachmentCount = 5;
    fi.pAttachments = views;
    fi.width = mWidth;
    fi.height = mHeight;
    fi.layers = 1;
    VK_TRY(vkCreateFramebuffer(mGpu.device, &fi, nullptr, &mFramebuffer), "vkCreateFramebuffer");
    return bvx::Status::ok();
}

void Renderer::writeSets(Slot& s, const bvx::VulkanBrickmapBuffers& map) {
    std::vector<VkDescriptorBufferInfo> buffers;
    buffers.reserve(VB_BINDINGS + 1);
    const bvx::VulkanBufferRange* ranges[VB_MAP_BINDINGS] = {&map.topNodes,  &map.cellTriBegin, &map.cellTris,
                                                             &map.brickCell, &map.brickMask,    &map.brickSubBegin,
                                                             &map.brickTris, &map.triangleRecords, &map.subTriBegin,
                                                             &map.nodeRecords};
    std::vector<VkWriteDescriptorSet> writes;
    auto addBuffer = [&](VkDescriptorSet set, std::uint32_t binding, VkDescriptorBufferInfo info) {
        buffers.push_back(info);
        VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        w.dstSet = set;
        w.dstBinding = binding;
        w.descriptorCount = 1;
        w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        w.pBufferInfo = &buffers.back();
        writes.push_back(w);
    };
    for (std::uint32_t i = 0; i < VB_MAP_BINDINGS; ++i) addBuffer(s.computeSet, i, bufferInfo(*ranges[i]));
    addBuffer(s.computeSet, VB_FRAME_INFO, bufferInfo(map.frameInfo));
    addBuffer(s.computeSet, VB_PIXELS, {mPixels.buffer, 0, VK_WHOLE_SIZE});
    addBuffer(s.computeSet, VB_OVERLAY, {s.overlay.buffer, 0, VK_WHOLE_SIZE});
    addBuffer(s.computeSet, VB_COUNTERS, {s.counters.buffer, 0, VK_WHOLE_SIZE});
    addBuffer(s.graphicsSet, 0, bufferInfo(map.triangleRecords));
    VkDescriptorImageInfo images[5] = {{VK_NULL_HANDLE, mPos.view, VK_IMAGE_LAYOUT_GENERAL},
                                       {VK_NULL_HANDLE, mNormal.view, VK_IMAGE_LAYOUT_GENERAL},
                                       {VK_NULL_HANDLE, mAlbedo.view, VK_IMAGE_LAYOUT_GENERAL},
                                       {VK_NULL_HANDLE, mTri.view, VK_IMAGE_LAYOUT_GENERAL},
                                       {VK_NULL_HANDLE, mOutput.view, VK_IMAGE_LAYOUT_GENERAL}};
    const std::uint32_t imageBindings[5] = {VB_GPOS, VB_GNORMAL, VB_GALBEDO, VB_GTRI, VB_OUTPUT};
    for (int i = 0; i < 5; ++i) {
        VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        w.dstSet = s.computeSet;
        w.dstBinding = imageBindings[i];
        w.descriptorCount = 1;
        w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
        w.pImageInfo = &images[i];
        writes.push_back(w);
    }
    vkUpdateDescriptorSets(mGpu.device, std::uint32_t(writes.size()), writes.data(), 0, nullptr);
}

bvx::Status Renderer::record(VkCommandBuffer cmd, std::uint32_t slot, const bvx::VulkanBrickmapBuffers& map, const FrameParams& params,
                             const std::vector<std::uint8_t>& overlay, bool readback, bool gbuffer) {
    Slot& s = mSlots.at(slot);
    writeSets(s, map);
    std::memset(s.overlay.mapped, 0, std::size_t(s.overlay.size));
    std::memcpy(s.overlay.mapped, overlay.data(), std::min<std::size_t>(overlay.size(), std::size_t(s.overlay.size)));
    vkCmdResetQueryPool(cmd, s.queries, 0, kQueries);
    vkCmdFillBuffer(cmd, s.counters.buffer, 0, VK_WHOLE_SIZE, 0);
    // The counters' reset before the passes' atomics; the previous frame's reads of the pixel
    // records before this frame's writes.
    memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                  VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                  VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
    vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, s.queries, 0);  // after the recorded build

    // G-buffer.
    VkClearValue clears[5]{};
    clears[4].depthStencil = {1.0f, 0};
    VkRenderPassBeginInfo rb{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    rb.renderPass = mRenderPass;
    rb.framebuffer = mFramebuffer;
    rb.renderArea = {{0, 0}, {mWidth, mHeight}};
    rb.clearValueCount = 5;
    rb.pClearValues = clears;
    vkCmdBeginRenderPass(cmd, &rb, VK_SUBPASS_CONTENTS_INLINE);
    VkViewport viewport{0, 0, float(mWidth), float(mHeight), 0, 1};
    VkRect2D scissor{{0, 0}, {mWidth, mHeight}};
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, mRaster);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, mGraphicsPipeLayout, 0, 1, &s.graphicsSet, 0, nullptr);
    RasterPush rp{params.viewProj};
    vkCmdPushConstants(cmd, mGraphicsPipeLayout, VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof(rp), &rp);
    if (params.triangles) vkCmdDraw(cmd, 3 * params.triangles, 1, 0, 0);
    vkCmdEndRenderPass(cmd);
    vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, s.queries, 1);

    // The output image: the previous frame's copy out of it is done before the composite writes.
    imageBarrier(cmd, mOutput.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_TRANSFER_BIT, 0,
                 VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT);
    // Shadow, AO, reflection, composite: each reads what the one before wrote.
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, mComputePipeLayout, 0, 1, &s.computeSet, 0, nullptr);
    vkCmdPushConstants(cmd, mComputePipeLayout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(ViewPush), &params.push);
    for (std::uint32_t pass = 0; pass < 4; ++pass) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, mCompute[pass]);
        vkCmdDispatch(cmd, (mWidth + 7) / 8, (mHeight + 7) / 8, 1);
        vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, s.queries, 2 + pass);
        if (pass < 3)
            memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                          VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
    }
    imageBarrier(cmd, mOutput.image, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                 VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
    s.used = true;
    if (readback) {
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {mWidth, mHeight, 1};
        vkCmdCopyImageToBuffer(cmd, mOutput.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, s.image.buffer, 1, &region);
        if (gbuffer && s.gbuffer.buffer) {
            memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                          VK_ACCESS_TRANSFER_READ_BIT);
            // The G-buffer targets go to TRANSFER_SRC for the copy (the next render pass starts them from UNDEFINED).
            const VkDeviceSize px = VkDeviceSize(mWidth) * mHeight;
            const Image* targets[3] = {&mPos, &mNormal, &mTri};
            for (int i = 0; i < 3; ++i) {
                imageBarrier(cmd, targets[i]->image, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                             VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
                region.bufferOffset = VkDeviceSize(16 * i) * px;
                vkCmdCopyImageToBuffer(cmd, targets[i]->image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, s.gbuffer.buffer, 1, &region);
            }
            VkBufferCopy bc{0, 36 * px, px * sizeof(PixelRays)};
            vkCmdCopyBuffer(cmd, mPixels.buffer, s.gbuffer.buffer, 1, &bc);
            bc = {map.frameInfo.offset, (36 + sizeof(PixelRays)) * px, sizeof(bvx::layout::FrameInfo)};
            vkCmdCopyBuffer(cmd, map.frameInfo.buffer, s.gbuffer.buffer, 1, &bc);
        }
    }
    // The host reads the slot's counters (shader atomics) and copies after its fence: a fence
    // alone does not make device writes visible to the host.
    memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                  VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
    return bvx::Status::ok();
}

PassTimes Renderer::times(std::uint32_t slot) {
    PassTimes t;
    Slot& s = mSlots.at(slot);
    if (!s.used) return t;
    std::uint64_t q[kQueries];
    if (vkGetQueryPoolResults(mGpu.device, s.queries, 0, kQueries, sizeof(q), q, 8, VK_QUERY_RESULT_64_BIT) != VK_SUCCESS) return t;
    auto ms = [&](int a, int b) { return double(q[b] - q[a]) * mTimestampMs; };
    t.raster = ms(0, 1);
    t.shadow = ms(1, 2);
    t.ao = ms(2, 3);
    t.reflect = ms(3, 4);
    t.composite = ms(4, 5);
    std::memcpy(&t.rays, s.counters.mapped, sizeof(RayCounters));
    t.valid = true;
    return t;
}

void Renderer::image(std::uint32_t slot, std::vector<std::uint8_t>& rgba) const {
    const Slot& s = mSlots.at(slot);
    rgba.resize(std::size_t(mWidth) * mHeight * 4);
    std::memcpy(rgba.data(), s.image.mapped, rgba.size());
}

void Renderer::readback(std::uint32_t slot, FrameReadback& out) const {
    const Slot& s = mSlots.at(slot);
    const std::size_t px = std::size_t(mWidth) * mHeight;
    const auto* base = static_cast<const std::uint8_t*>(s.gbuffer.mapped);
    out.position.resize(px);
    out.normal.resize(px);
    out.triangle.resize(px);
    out.pixels.resize(px);
    std::memcpy(out.position.data(), base, 16 * px);
    std::memcpy(out.normal.data(), base + 16 * px, 16 * px);
    std::memcpy(out.triangle.data(), base + 32 * px, 4 * px);
    std::memcpy(out.pixels.data(), base + 36 * px, sizeof(PixelRays) * px);
    std::memcpy(out.frameInfo, base + (36 + sizeof(PixelRays)) * px, sizeof(out.frameInfo));
}

}  // namespace viewer
