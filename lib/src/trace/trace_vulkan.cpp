// Stage `trace` on Vulkan: shaders/trace.comp (the walk of brickvox_trace.glsl) over the builder's result buffers (bound in place),
// a host path (upload, dispatch, download) and a device path that records into an engine's
// command buffer.
#include "brickvox/trace_vulkan.h"

#include <algorithm>
#include <cstring>

#include "trace_spv.h"
#include "vulkan/builder_context.h"
#include "vulkan/context.h"

namespace bvx {

namespace {

// Push constants of shaders/trace.comp (`Trace`, scalar layout).
struct TracePush {
    float origin[3];
    float cellSize;
    std::uint32_t dims[3];
    std::uint32_t rayCount, flags, maxSteps, bricks, triangles;
    float invSub;
    std::uint32_t nodes;
};
static_assert(sizeof(TracePush) == 56);
constexpr std::uint32_t kAnyHit = 1u, kWriteCosts = 2u;  // TRACE_* of the shader

constexpr std::uint32_t kMapBindings = 10;  // the brickmap buffers (VulkanBrickmapBuffers order), then rays, hits, costs
constexpr std::uint32_t kBindings = kMapBindings + 3;
constexpr std::uint32_t kRingSets = VulkanTracer::kRecordSlots;  // descriptor sets record() rotates through
constexpr std::uint32_t kGroup = 64;      // local_size_x of the shader
constexpr std::uint32_t kMaxGroups = 65535;

Status bad(const std::string& m) { return Status(ErrorCode::InvalidArgument, "VulkanTracer: " + m); }
Status device(const std::string& m) { return Status(ErrorCode::DeviceError, "VulkanTracer: " + m); }

}  // namespace

struct VulkanTracer::Impl {
    const Builder* builder = nullptr;
    std::shared_ptr<vk::Context> ctx;
    std::unique_ptr<vk::Submitter> submitter;
    vk::Pipeline pipeline;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    VkDescriptorSet ring[kRingSets] = {};
    VkDescriptorSet hostSet = VK_NULL_HANDLE;
    std::uint32_t next = 0;
    vk::Buffer rays, hits, costs, dummy;  // host path buffers (host-visible) and a stand-in for no costs
    VkQueryPool queries = VK_NULL_HANDLE;
    double lastMs = 0.0;

    ~Impl() {
        if (!ctx) return;
        VkDevice dev = ctx->device();
        submitter.reset();  // waits for its last submission
        for (vk::Buffer* b : {&rays, &hits, &costs, &dummy}) vk::destroyBuffer(*ctx, *b);
        if (queries) vkDestroyQueryPool(dev, queries, nullptr);
        if (pool) vkDestroyDescriptorPool(dev, pool, nullptr);
        vk::destroyPipeline(*ctx, pipeline);
    }

    Status init() {
        VkDevice dev = ctx->device();
        auto sub = vk::Submitter::create(ctx);
        if (!sub) return sub.status();
        submitter = std::move(*sub);
        auto p = vk::createPipeline(*ctx, trace_spv, kBindings, sizeof(TracePush), "trace");
        if (!p) return p.status();
        pipeline = *p;
        VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, (kRingSets + 1) * kBindings};
        VkDescriptorPoolCreateInfo pi{};
        pi.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
        pi.maxSets = kRingSets + 1;
        pi.poolSizeCount = 1;
        pi.pPoolSizes = &ps;
        if (VkResult r = vkCreateDescriptorPool(dev, &pi, nullptr, &pool); r != VK_SUCCESS)
            return vk::vkStatus(r, "VulkanTracer: vkCreateDescriptorPool");
        VkDescriptorSetLayout layouts[kRingSets + 1];
        std::fill(std::begin(layouts), std::end(layouts), pipeline.setLayout);
        VkDescriptorSet sets[kRingSets + 1];
        VkDescriptorSetAllocateInfo ai{};
        ai.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
        ai.descriptorPool = pool;
        ai.descriptorSetCount = kRingSets + 1;
        ai.pSetLayouts = layouts;
        if (VkResult r = vkAllocateDescriptorSets(dev, &ai, sets); r != VK_SUCCESS)
            return vk::vkStatus(r, "VulkanTracer: vkAllocateDescriptorSets");
        std::copy(sets, sets + kRingSets, ring);
        hostSet = sets[kRingSets];
        auto d = vk::createBuffer(*ctx, 16, vk::MemoryKind::Device);
        if (!d) return d.status();
        dummy = *d;
        // Timestamps around the host path's dispatch, where the queue family has them.
        std::uint32_t n = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(ctx->physicalDevice(), &n, nullptr);
        std::vector<VkQueueFamilyProperties> fp(n);
        vkGetPhysicalDeviceQueueFamilyProperties(ctx->physicalDevice(), &n, fp.data());
        if (ctx->queueFamily() < n && fp[ctx->queueFamily()].timestampValidBits > 0) {
            VkQueryPoolCreateInfo qi{};
            qi.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
            qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
            qi.queryCount = 2;
            if (vkCreateQueryPool(dev, &qi, nullptr, &queries) != VK_SUCCESS) queries = VK_NULL_HANDLE;
        }
        return Status::ok();
    }

    // Checks a range holds `bytes` from its offset (as far as the range says) and is aligned.
    Status checkRange(const VulkanBufferRange& r, VkDeviceSize bytes, const char* name, bool required) const {
        if (r.buffer == VK_NULL_HANDLE) return required ? bad(std::string(name) + " buffer is VK_NULL_HANDLE") : Status::ok();
        if (r.offset % std::max<VkDeviceSize>(ctx->limits().minStorageBufferOffsetAlignment, 1) != 0)
            return bad(std::string(name) + " offset " + std::to_string(r.offset) + " is not a multiple of minStorageBufferOffsetAlignment");
        if (r.size != VK_WHOLE_SIZE && r.size < bytes)
            return bad(std::string(name) + " range holds " + std::to_string(r.size) + " bytes, needs " + std::to_string(bytes));
        return Status::ok();
    }

    Status recordInto(VkCommandBuffer cmd, VkDescriptorSet set, const VulkanBrickmapBuffers& map, const VulkanBufferRange& rayR,
                      const VulkanBufferRange& hitR, std::uint32_t n, const TraceOptions& o, const VulkanBufferRange* costR) {
        if (cmd == VK_NULL_HANDLE) return bad("command buffer is VK_NULL_HANDLE");
        if (Status s = validateGrid(map.grid); !s) return bad("brickmap grid: " + s.message());
        const VulkanBufferRange* parts[kMapBindings] = {&map.topNodes,  &map.cellTriBegin, &map.cellTris,
                                                        &map.brickCell, &map.brickMask,    &map.brickSubBegin,
                                                        &map.brickTris, &map.triangleRecords, &map.subTriBegin,
                                                        &map.nodeRecords};
        const char* names[kMapBindings] = {"topNodes", "cellTriBegin", "cellTris", "brickCell", "brickMask",
                                           "brickSubBegin", "brickTris", "triangles", "subTriBegin", "nodes"};
        const layout::uvec3 top = layout::bvxTopDims(map.grid.dims, layout::bvxTreeLevels(map.grid.dims));
        const VkDeviceSize need[kMapBindings] = {VkDeviceSize(top.x) * top.y * top.z * sizeof(TreeNode), (VkDeviceSize(map.bricks) + 1) * 4,
                                                 VkDeviceSize(map.cellEntries) * 4,
                                                 VkDeviceSize(map.bricks) * 8, VkDeviceSize(map.bricks) * 8,
                                                 (VkDeviceSize(map.bricks) + 1) * 4, VkDeviceSize(map.subCellEntries) * 4,
                                                 VkDeviceSize(map.triangles) * sizeof(TriRecord),
                                                 (VkDeviceSize(map.occupiedSubCells) + 1) * 4, VkDeviceSize(map.nodes) * sizeof(TreeNode)};
        for (std::uint32_t i = 0; i < kMapBindings; ++i)
            if (Status s = checkRange(*parts[i], need[i], names[i], true); !s) return s;
        if (Status s = checkRange(rayR, VkDeviceSize(n) * sizeof(Ray), "rays", true); !s) return s;
        if (Status s = checkRange(hitR, VkDeviceSize(n) * sizeof(Hit), "hits", true); !s) return s;
        const bool withCosts = costR && costR->buffer != VK_NULL_HANDLE;
        if (withCosts)
            if (Status s = checkRange(*costR, VkDeviceSize(n) * sizeof(RayCost), "costs", false); !s) return s;

        VkDescriptorBufferInfo info[kBindings];
        auto put = [&](std::uint32_t i, const VulkanBufferRange& r) {
            // An empty list is still bound (the shader never reads it): bind the buffer whole.
            info[i] = {r.buffer, r.offset, r.size == 0 ? VK_WHOLE_SIZE : r.size};
        };
        for (std::uint32_t i = 0; i < kMapBindings; ++i) put(i, *parts[i]);
        put(kMapBindings, rayR);
        put(kMapBindings + 1, hitR);
        put(kMapBindings + 2, withCosts ? *costR : VulkanBufferRange{dummy.buffer, 0, VK_WHOLE_SIZE});
        VkWriteDescriptorSet w[kBindings];
        for (std::uint32_t i = 0; i < kBindings; ++i) {
            w[i] = {};
            w[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
            w[i].dstSet = set;
            w[i].dstBinding = i;
            w[i].descriptorCount = 1;
            w[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
            w[i].pBufferInfo = &info[i];
        }
        vkUpdateDescriptorSets(ctx->device(), kBindings, w, 0, nullptr);

        TracePush push{};
        for (int a = 0; a < 3; ++a) {
            push.origin[a] = map.grid.origin[a];
            push.dims[a] = map.grid.dims[a];
        }
        push.cellSize = map.grid.cellSize;
        push.rayCount = n;
        push.flags = (o.anyHit ? kAnyHit : 0u) | (withCosts ? kWriteCosts : 0u);
        push.maxSteps = o.maxSteps;
        push.bricks = map.bricks;
        push.triangles = map.triangles;
        push.invSub = 4.0f / map.grid.cellSize;  // = the CPU tracer's Walk::invH
        push.nodes = map.nodes;
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.layout, 0, 1, &set, 0, nullptr);
        vkCmdPushConstants(cmd, pipeline.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
        const std::uint64_t groups = (std::uint64_t(n) + kGroup - 1) / kGroup;
        if (groups > 0) {
            const std::uint32_t x = std::uint32_t(std::min<std::uint64_t>(groups, kMaxGroups));
            vkCmdDispatch(cmd, x, std::uint32_t((groups + x - 1) / x), 1);
        }
        return Status::ok();
    }

    // Makes `b` hold at least `bytes` (host-visible), keeping it when large enough.
    Status ensure(vk::Buffer& b, VkDeviceSize bytes) {
        if (b.buffer && b.size >= bytes) return Status::ok();
        vk::destroyBuffer(*ctx, b);
        auto r = vk::createBuffer(*ctx, std::max<VkDeviceSize>(bytes + bytes / 4, 4096), vk::MemoryKind::HostVisible);
        if (!r) return r.status();
        b = *r;
        return Status::ok();
    }
};

VulkanTracer::VulkanTracer(std::unique_ptr<Impl> impl) : mImpl(std::move(impl)) {}
VulkanTracer::~VulkanTracer() = default;

Result<std::unique_ptr<VulkanTracer>> VulkanTracer::create(const Builder& builder) {
    auto impl = std::make_unique<Impl>();
    impl->builder = &builder;
    impl->ctx = vk::builderContext(builder);
    if (!impl->ctx) return bad(std::string("needs a builder with Backend::Vulkan, got ") + toString(builder.backend()));
    if (Status s = impl->init(); !s) return s;
    return std::unique_ptr<VulkanTracer>(new VulkanTracer(std::move(impl)));
}

Status VulkanTracer::trace(std::span<const Ray> rays, std::span<Hit> out, const TraceOptions& options, TraceStats* stats,
                           std::span<RayCost> costs) {
    Impl& m = *mImpl;
    const VulkanBrickmapBuffers* map = m.builder->vulkanBuffers();
    if (!map) return bad("the builder has no result yet (build() first)");
    if (out.size() < rays.size()) return bad("out holds " + std::to_string(out.size()) + " hits for " + std::to_string(rays.size()) + " rays");
    if (!costs.empty() && costs.size() < rays.size()) return bad("costs holds fewer records than rays");
    if (rays.size() > 0xFFFFFFFFull / sizeof(Ray)) return bad("too many rays for one dispatch");
    const std::uint32_t n = std::uint32_t(rays.size());
    m.lastMs = 0.0;
    if (n == 0) return Status::ok();
    const bool wantCosts = !costs.empty() || stats;
    if (Status s = m.ensure(m.rays, VkDeviceSize(n) * sizeof(Ray)); !s) return s;
    if (Status s = m.ensure(m.hits, VkDeviceSize(n) * sizeof(Hit)); !s) return s;
    if (wantCosts)
        if (Status s = m.ensure(m.costs, VkDeviceSize(n) * sizeof(RayCost)); !s) return s;
    std::memcpy(m.rays.mapped, rays.data(), rays.size_bytes());

    VkCommandBuffer cmd = m.submitter->begin();
    if (cmd == VK_NULL_HANDLE) return device("could not begin a command buffer");
    if (m.queries) {
        vkCmdResetQueryPool(cmd, m.queries, 0, 2);
        vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, m.queries, 0);
    }
    const VulkanBufferRange rr{m.rays.buffer, 0, VkDeviceSize(n) * sizeof(Ray)}, hr{m.hits.buffer, 0, VkDeviceSize(n) * sizeof(Hit)};
    const VulkanBufferRange cr{m.costs.buffer, 0, VkDeviceSize(n) * sizeof(RayCost)};
    Status rs = m.recordInto(cmd, m.hostSet, *map, rr, hr, n, options, wantCosts ? &cr : nullptr);
    if (m.queries) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, m.queries, 1);
    VkMemoryBarrier hb{};
    hb.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
    hb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    hb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &hb, 0, nullptr, 0, nullptr);
    // Submit even after a recording error: the command buffer must leave the recording state.
    Status ss = m.submitter->submitAndWait();
    if (!rs) return rs;
    if (!ss) return ss;
    std::memcpy(out.data(), m.hits.mapped, std::size_t(n) * sizeof(Hit));
    const auto* cost = static_cast<const RayCost*>(m.costs.mapped);
    if (!costs.empty()) std::memcpy(costs.data(), cost, std::size_t(n) * sizeof(RayCost));
    if (stats) accumulateTraceStats(out.first(n), std::span<const RayCost>(cost, n), *stats);
    if (m.queries) {
        std::uint64_t ts[2];
        if (vkGetQueryPoolResults(m.ctx->device(), m.queries, 0, 2, sizeof ts, ts, sizeof ts[0],
                                  VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT) == VK_SUCCESS)
            m.lastMs = double(ts[1] - ts[0]) * m.ctx->limits().timestampPeriod * 1e-6;
    }
    return Status::ok();
}

Status VulkanTracer::record(VkCommandBuffer cmd, const VulkanBrickmapBuffers& map, const VulkanBufferRange& rays,
                            const VulkanBufferRange& hits, std::uint32_t rayCount, const TraceOptions& options,
                            const VulkanBufferRange* costs) {
    Impl& m = *mImpl;
    // Validate before taking a ring slot, so a failed call leaves the ring alone.
    VkDescriptorSet set = m.ring[m.next];
    Status s = m.recordInto(cmd, set, map, rays, hits, rayCount, options, costs);
    if (s) m.next = (m.next + 1) % kRingSets;
    return s;
}

double VulkanTracer::lastDispatchMs() const { return mImpl->lastMs; }
std::string VulkanTracer::deviceName() const { return mImpl->ctx->deviceName(); }

}  // namespace bvx
