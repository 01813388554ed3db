// brickvox-viewer: the sample animation viewer. A hybrid renderer on the brickmap that brickvox
// rebuilds every frame: per frame, in the viewer's own command buffers with 2 frames in flight,
// animate -> deform -> record the build (DynamicScene::record) -> rasterize the G-buffer -> trace
// shadow, AO and reflection rays from it -> composite -> present (window) or copy out (headless).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <GLFW/glfw3.h>
#include <glm/gtc/matrix_transform.hpp>

#include <brickvox/dynamic_scene.h>
#include <brickvox/vulkan_frame.h>

#include "check.h"
#include "controls.h"
#include "gpu.h"
#include "image_io.h"
#include "options.h"
#include "overlay.h"
#include "renderer.h"
#include "report.h"
#include "scene_source.h"
#include "window.h"

namespace viewer {
namespace {

constexpr std::uint32_t kSlots = 2;  // frames in flight

struct FrameRecord {  // what the viewer keeps of a frame until its slot's fence
    int frame = -1;
    double time = 0;
    ViewPush push{};
    bool readback = false, check = false;
    std::string screenshot;  // windowed P key: where to write
    bvx::Brickmap cpu;       // the CPU twin's build of the same frame (--check)
};

bvx::GridSpec gridSpec(std::uint32_t resolution) {
    return resolution ? bvx::GridSpec::fit(resolution) : bvx::GridSpec::autoSized();
}

std::string fmtMs(double ms) {
    char b[32];
    std::snprintf(b, sizeof(b), "%.2f", ms);
    return b;
}

std::string withCommas(std::uint64_t v) {
    std::string s = std::to_string(v);
    for (int i = int(s.size()) - 3; i > 0; i -= 3) s.insert(std::size_t(i), ",");
    return s;
}

class App {
public:
    int run(const Options& opt);

private:
    bvx::Status setup();
    bvx::Status renderFrame(int f);
    void harvest(std::uint32_t slot);
    std::vector<std::string> overlayLines() const;
    int finish();
    void teardown();

    Options mOpt;
    std::unique_ptr<Window> mWindow;
    Gpu mGpu;
    std::unique_ptr<SceneSource> mSource;
    std::string mLoadError;
    std::unique_ptr<bvx::DynamicScene> mScene, mCpuScene;
    std::unique_ptr<Renderer> mRenderer;
    Controls mControls;
    VkCommandPool mPool = VK_NULL_HANDLE;
    VkCommandBuffer mCmds[kSlots]{}, mPresentCmds[kSlots]{};  // per slot: the frame, and the blit into the swapchain image
    VkFence mFences[kSlots]{};
    FrameRecord mRecords[kSlots];
    std::map<int, FrameReport> mReports;              // by viewer frame; windowed: until printed
    std::map<std::uint64_t, int> mBuilderToViewer;    // builder frame index -> viewer frame (recent ones)
    std::vector<Rgba8Image> mThumbs;                  // headless: the contact sheet's thumbnails
    Rgba8Image mLastImage;
    std::vector<vec4> mLastPositions;                 // --check: the previous frame's G-buffer positions
    PassTimes mLatestPasses;  // of the newest completed frame (the overlay shows them)
    bvx::BuildStats mLatestBuild;
    int mLatestBuildFrame = -1;  // the viewer frame mLatestBuild is of (-1: the load-time build)
    double mFps = 0;
    std::chrono::steady_clock::time_point mLastFrameClock;
    bool mFailed = false;
    int mScreenshots = 0;
};

bvx::Status App::setup() {
    mControls.init(mOpt, *mSource);
    if (!mOpt.headless) {
        auto w = Window::open(mOpt.width, mOpt.height, "brickvox viewer");
        if (!w) return w.status();
        mWindow = std::move(*w);
    }
    GpuDesc gd;
    gd.validation = mOpt.validation;
    gd.deviceIndex = mOpt.device;
    gd.swapchain = mWindow != nullptr;
    if (mWindow) gd.instanceExtensions = mWindow->instanceExtensions();
    if (auto s = mGpu.create(gd); !s) return s;
    if (mWindow)
        if (auto s = mWindow->createSurface(mGpu); !s) return s;
    if (auto s = mGpu.createDevice(gd); !s) return s;

    bvx::BuilderDesc desc;
    desc.backend = bvx::Backend::Vulkan;
    desc.vulkan = mGpu.externalDesc();
    desc.framesInFlight = kSlots;
    auto scene = bvx::DynamicScene::create(desc);
    if (!scene) return scene.status();
    mScene = std::move(*scene);
    if (auto s = mSource->populate(*mScene); !s) return s;
    if (mOpt.check) {
        bvx::BuilderDesc cd;
        cd.backend = bvx::Backend::Cpu;
        auto cpu = bvx::DynamicScene::create(cd);
        if (!cpu) return cpu.status();
        mCpuScene = std::move(*cpu);
        if (auto s = mSource->populate(*mCpuScene); !s) return s;
    }
    // One build at load time (submitted and waited for, before any frame is recorded) sizes the
    // buffers, so the recorded frames start complete; later growth happens a ring's length late.
    if (auto s = mSource->update(mOpt.startTime, mControls.animation); !s) return s;
    if (auto s = mScene->build(gridSpec(mOpt.resolution)); !s) return s;
    mLatestBuild = mScene->builder().stats();
    mRenderer = std::make_unique<Renderer>(mGpu);
    if (auto s = mRenderer->create(kSlots, mOpt.check); !s) return s;
    if (mWindow) {
        if (auto s = mWindow->createSwapchain(mGpu, mOpt.vsync, kSlots); !s) return s;
    }
    const VkExtent2D size = mWindow ? mWindow->extent() : VkExtent2D{mOpt.width, mOpt.height};
    if (auto s = mRenderer->resize(size.width, size.height); !s) return s;

    VkCommandPoolCreateInfo pi{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pi.queueFamilyIndex = mGpu.family;
    if (VkResult r = vkCreateCommandPool(mGpu.device, &pi, nullptr, &mPool); r != VK_SUCCESS) return vkError("vkCreateCommandPool", r);
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = mPool;
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = kSlots;
    if (VkResult r = vkAllocateCommandBuffers(mGpu.device, &ai, mCmds); r != VK_SUCCESS) return vkError("vkAllocateCommandBuffers", r);
    if (VkResult r = vkAllocateCommandBuffers(mGpu.device, &ai, mPresentCmds); r != VK_SUCCESS) return vkError("vkAllocateCommandBuffers", r);
    for (VkFence& f : mFences) {
        VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        fi.flags = VK_FENCE_CREATE_SIGNALED_BIT;
        if (VkResult r = vkCreateFence(mGpu.device, &fi, nullptr, &f); r != VK_SUCCESS) return vkError("vkCreateFence", r);
    }
    if (mWindow) mControls.attach(mWindow->handle());
    return bvx::Status::ok();
}

std::vector<std::string> App::overlayLines() const {
    std::vector<std::string> l;
    char b[400];
    const Controls& c = mControls;
    std::snprintf(b, sizeof(b), "brickvox viewer  %s  on %s  %ux%u  frame %d  %.1f fps  t %.2f s  %s x%.2g%s", mSource->name().c_str(),
                  mGpu.props.deviceName, mRenderer->width(), mRenderer->height(), c.frame, mFps, c.time, c.animationName().c_str(),
                  c.speed, c.playing ? "" : " [paused]");
    l.push_back(b);
    const bvx::BuildStats& st = mLatestBuild;
    std::string stages;
    for (const auto& s : st.stages) stages += " " + s.stage + " " + fmtMs(s.ms);
    const std::string of = mLatestBuildFrame < 0 ? std::string("load-time build") : "frame " + std::to_string(mLatestBuildFrame);
    std::snprintf(b, sizeof(b), "build (GPU, %s%s): %s ms =%s", of.c_str(),
                  st.complete ? "" : ", INCOMPLETE: buffers grow", fmtMs(st.totalMs).c_str(), stages.c_str());
    l.push_back(b);
    const PassTimes& p = mLatestPasses;
    std::snprintf(b, sizeof(b), "render: G-buffer %s  shadow %s  AO %s  reflect %s  composite %s ms", fmtMs(p.raster).c_str(),
                  fmtMs(p.shadow).c_str(), fmtMs(p.ao).c_str(), fmtMs(p.reflect).c_str(), fmtMs(p.composite).c_str());
    l.push_back(b);
    const std::string grid = c.resolution ? std::to_string(c.resolution) : "auto, sub-cell " + std::to_string(st.autoGrid.subCellSize);
    std::snprintf(b, sizeof(b), "%s triangles  %s cells  %s bricks  %s list entries  %.1f MB  grid %s", withCommas(mScene->triangleCount()).c_str(),
                  withCommas(st.occupiedCells).c_str(), withCommas(st.bricks).c_str(), withCommas(st.cellEntries + st.subCellEntries).c_str(),
                  double(st.bytes) / 1e6, grid.c_str());
    l.push_back(b);
    const RayCounters& r = p.rays;
    const std::uint64_t rays = std::uint64_t(r.shadowRays) + r.aoRays + r.reflectRays;
    const std::uint64_t capped = std::uint64_t(r.shadowCapped) + r.aoCapped + r.reflectCapped;
    const double rayMs = p.shadow + p.ao + p.reflect;
    std::snprintf(b, sizeof(b), "rays %s (%.1f Mrays/s)  capped %s  step cap %u  AO %u spp  view %s%s", withCommas(rays).c_str(),
                  rayMs > 0 ? double(rays) / rayMs * 1e-3 : 0.0, withCommas(capped).c_str(), c.maxSteps, c.aoSamples, viewName(c.view),
                  mWindow ? (mWindow->vsync() ? "  vsync" : "  no vsync") : "");
    l.push_back(b);
    if (!mLoadError.empty()) l.push_back("ERROR: " + mLoadError);
    return l;
}

// Renders frame f into slot f % kSlots.
bvx::Status App::renderFrame(int f) {
    const std::uint32_t slot = std::uint32_t(f) % kSlots;
    if (mRecords[slot].frame >= 0) {  // only a submitted slot has a fence to wait for
        if (VkResult r = vkWaitForFences(mGpu.device, 1, &mFences[slot], VK_TRUE, UINT64_MAX); r != VK_SUCCESS)
            return vkError("vkWaitForFences", r);
        harvest(slot);
    }

    // Windowed: the render size follows the window; a new size waits for the other frame first
    // (its images are about to be replaced), and takes its results.
    if (mWindow) {
        if (mControls.consumeResize())
            if (auto s = mWindow->createSwapchain(mGpu, mControls.vsync, kSlots); !s) return s;
        const VkExtent2D e = mWindow->extent();
        const std::uint32_t w = std::max(16u, std::uint32_t(float(e.width) * mControls.renderScale)),
                            h = std::max(16u, std::uint32_t(float(e.height) * mControls.renderScale));
        if (w != mRenderer->width() || h != mRenderer->height()) {
            vkDeviceWaitIdle(mGpu.device);
            harvest(1 - slot);
            if (auto s = mRenderer->resize(w, h); !s) return s;
            if (f > 0 && !mOpt.json) std::printf("frame %d: render size %ux%u (window %ux%u)\n", f, w, h, e.width, e.height);
        }
    }

    // Animate and deform: the same poses for the GPU scene and its CPU twin.
    FrameRecord rec;
    rec.frame = f;
    rec.time = mControls.time;
    if (auto s = mSource->update(mControls.time, mControls.animation); !s) return s;
    const bvx::GridSpec spec = gridSpec(mControls.resolution);
    if (mCpuScene) {
        if (auto s = mCpuScene->build(spec); !s) return s;
        rec.cpu = mCpuScene->builder().result();
        rec.check = true;
    }

    VkCommandBuffer cmd = mCmds[slot];
    vkResetCommandBuffer(cmd, 0);
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    if (VkResult r = vkBeginCommandBuffer(cmd, &bi); r != VK_SUCCESS) return vkError("vkBeginCommandBuffer", r);
    auto recorded = mScene->record(cmd, spec);
    if (!recorded) return recorded.status();
    // Statistics of an older frame arrive with each record (no wait).
    const bvx::BuildStats& st = mScene->builder().stats();
    if (auto it = mBuilderToViewer.find(st.frameIndex); it != mBuilderToViewer.end()) {
        mLatestBuild = st;
        mLatestBuildFrame = it->second;
        if (auto r = mReports.find(it->second); r != mReports.end()) r->second.build = st, r->second.haveBuild = true;
    }

    FrameParams params;
    const float aspect = float(mRenderer->width()) / float(mRenderer->height());
    params.viewProj = mControls.viewProj(aspect);
    params.triangles = std::uint32_t(mScene->triangleCount());
    ViewPush& push = params.push;
    push.eye = mControls.eye();
    push.width = mRenderer->width();
    push.height = mRenderer->height();
    push.lightDir = glm::normalize(glm::vec3(0.45f, 1.0f, 0.3f));
    push.frame = std::uint32_t(f);
    push.maxSteps = mControls.maxSteps;
    push.aoSamples = mControls.aoSamples;
    push.viewMode = mControls.view;
    push.aoRadius = mControls.aoRadius;
    push.reflectivity = 0.25f;
    OverlayMask overlay;
    if (mControls.overlay) overlay = renderOverlay(overlayLines(), push.width, push.height, push.width >= 1000 ? 2 : 1);
    push.overlayWidth = overlay.width;
    push.overlayHeight = overlay.height;
    rec.push = push;
    rec.readback = mOpt.headless || mControls.screenshotRequested;
    if (auto s = mRenderer->record(cmd, slot, *mScene->builder().vulkanBuffers(), params, overlay.coverage, rec.readback, rec.check); !s)
        return s;
    if (VkResult r = vkEndCommandBuffer(cmd); r != VK_SUCCESS) return vkError("vkEndCommandBuffer", r);

    // The swapchain image only now: the frame's own work does not wait for it. Should the
    // swapchain stay out of date even after recreating it (an interactive resize), the frame is
    // still submitted (the builder's ring expects every recorded frame to run) but not presented.
    std::uint32_t image = 0;
    bool presenting = false;
    VkCommandBuffer present = mPresentCmds[slot];
    if (mWindow) {
        bvx::Status st2;
        presenting = mWindow->acquire(mGpu, slot, image, st2);
        if (!presenting && st2) {
            if (auto s = mWindow->createSwapchain(mGpu, mControls.vsync, kSlots); !s) return s;
            presenting = mWindow->acquire(mGpu, slot, image, st2);
        }
        if (!st2) return st2;
        if (!presenting) mControls.requestResize();
    }
    if (presenting) {
        vkResetCommandBuffer(present, 0);
        if (VkResult r = vkBeginCommandBuffer(present, &bi); r != VK_SUCCESS) return vkError("vkBeginCommandBuffer", r);
        mWindow->recordPresentCopy(present, mRenderer->outputImage(), mRenderer->width(), mRenderer->height(), image);
        if (VkResult r = vkEndCommandBuffer(present); r != VK_SUCCESS) return vkError("vkEndCommandBuffer", r);
    }

    // One submission, two batches: the frame, then (windowed) the blit that waits for the image.
    VkSubmitInfo si[2]{{VK_STRUCTURE_TYPE_SUBMIT_INFO}, {VK_STRUCTURE_TYPE_SUBMIT_INFO}};
    si[0].commandBufferCount = 1;
    si[0].pCommandBuffers = &cmd;
    VkPipelineStageFlags waitStage = VK_PIPELINE_STAGE_TRANSFER_BIT;
    VkSemaphore wait = VK_NULL_HANDLE, signal = VK_NULL_HANDLE;
    if (presenting) {
        wait = mWindow->acquired(slot);
        signal = mWindow->rendered(image);
        si[1].waitSemaphoreCount = 1;
        si[1].pWaitSemaphores = &wait;
        si[1].pWaitDstStageMask = &waitStage;
        si[1].commandBufferCount = 1;
        si[1].pCommandBuffers = &present;
        si[1].signalSemaphoreCount = 1;
        si[1].pSignalSemaphores = &signal;
    }
    vkResetFences(mGpu.device, 1, &mFences[slot]);
    if (VkResult r = vkQueueSubmit(mGpu.queue, presenting ? 2 : 1, si, mFences[slot]); r != VK_SUCCESS) return vkError("vkQueueSubmit", r);
    if (mControls.screenshotRequested) {
        rec.screenshot = (mOpt.out.empty() ? std::string(".") : mOpt.out) + "/screenshot_" + std::to_string(mScreenshots++) + ".png";
        mControls.screenshotRequested = false;
    }
    mRecords[slot] = std::move(rec);  // submitted: harvested after its fence
    mBuilderToViewer[recorded->frameIndex] = f;
    while (mBuilderToViewer.size() > 4 * kSlots) mBuilderToViewer.erase(mBuilderToViewer.begin());
    FrameReport& rep = mReports[f];
    rep.frame = f;
    rep.time = mRecords[slot].time;
    if (presenting && !mWindow->present(mGpu, image)) mControls.requestResize();
    return bvx::Status::ok();
}

// The slot's frame has completed (its fence signalled): its timings, its image, its check.
void App::harvest(std::uint32_t slot) {
    FrameRecord& rec = mRecords[slot];
    if (rec.frame < 0) return;
    FrameReport& rep = mReports[rec.frame];
    rep.passes = mRenderer->times(slot);
    mLatestPasses = rep.passes;
    const auto now = std::chrono::steady_clock::now();
    const double dt = std::chrono::duration<double>(now - mLastFrameClock).count();
    mLastFrameClock = now;
    if (dt > 0) mFps = mFps == 0 ? 1.0 / dt : 0.9 * mFps + 0.1 / dt;
    if (rec.readback) {
        Rgba8Image img;
        img.width = mRenderer->width();
        img.height = mRenderer->height();
        mRenderer->image(slot, img.pixels);
        rep.stddev = luminanceStdDev(img);
        if (mLastImage.pixels.size() == img.pixels.size()) rep.change = meanAbsDifference(mLastImage, img);
        std::string path = rec.screenshot;
        if (path.empty() && mOpt.headless) {
            char name[32];
            std::snprintf(name, sizeof(name), "/frame_%04d.png", rec.frame);
            path = mOpt.out + name;
        }
        if (!path.empty()) {
            if (auto s = writePng(path, img); !s) {
                std::fprintf(stderr, "brickvox-viewer: %s\n", s.message().c_str());
                mFailed = true;
            } else {
                rep.png = path;
                if (!mOpt.headless) std::printf("screenshot: %s\n", path.c_str());
            }
        }
        if (mOpt.headless && mThumbs.size() < 64) mThumbs.push_back(thumbnail(img, 320));
        mLastImage = std::move(img);
    }
    if (rec.check) {
        FrameReadback rb;
        mRenderer->readback(slot, rb);
        rep.check = checkFrame(rb, rec.cpu, rec.push);
        rep.checked = true;
        rep.geometry = rb.triangle.empty() ? 0.0 : double(rep.check.pixels) / double(rb.triangle.size());
        // Motion from the G-buffer itself: the overlay and the AO seeds change every frame anyway.
        if (mLastPositions.size() == rb.position.size()) {
            std::size_t moved = 0;
            for (std::size_t i = 0; i < rb.position.size(); ++i) moved += rb.position[i] != mLastPositions[i];
            rep.moved = double(moved) / double(rb.position.size());
        }
        mLastPositions = std::move(rb.position);
    }
    if (!mOpt.json && (mOpt.headless || rec.frame % 30 == 0 || (mOpt.frames && rec.frame + 1 >= mOpt.frames))) printFrameLine(rep);
    if (!mOpt.headless) mReports.erase(rec.frame);  // a window keeps nothing per frame
    rec.frame = -1;
}

int App::finish() {
    if (mGpu.device) {  // the last frames, in frame order
        const std::uint32_t first = mRecords[0].frame >= 0 && (mRecords[1].frame < 0 || mRecords[0].frame < mRecords[1].frame) ? 0 : 1;
        for (std::uint32_t slot : {first, 1 - first})
            if (mRecords[slot].frame >= 0) {
                vkWaitForFences(mGpu.device, 1, &mFences[slot], VK_TRUE, UINT64_MAX);
                harvest(slot);
            }
    }
    int rc = mFailed ? 1 : 0;
    if (!mOpt.headless) return rc;
    const std::string sheetPath = mOpt.out + "/contact_sheet.png";
    if (auto s = writePng(sheetPath, contactSheet(mThumbs, 4)); !s) {
        std::fprintf(stderr, "brickvox-viewer: %s\n", s.message().c_str());
        rc = 1;
    }
    const std::string failures = mOpt.check ? checkFailures(mReports, mOpt.checkMin) : "";
    if (mOpt.json) {
        RunInfo info{mSource->name(), mGpu.props.deviceName, sheetPath, mRenderer->width(), mRenderer->height(), mScene->triangleCount()};
        printJson(info, mReports, mOpt.check, failures);
    } else {
        std::printf("%zu frames in %s, contact sheet %s\n", mReports.size(), mOpt.out.c_str(), sheetPath.c_str());
    }
    if (mOpt.check) {
        if (failures.empty()) {
            std::fprintf(stderr, "check passed: %zu frames show geometry, move, and their shadow and AO decisions are >= %.2f%% equal "
                                 "to the CPU tracer's\n", mReports.size(), 100 * mOpt.checkMin);
        } else {
            std::fprintf(stderr, "check FAILED: %s\n", failures.c_str());
            rc = 1;
        }
    }
    return rc;
}

// Everything Vulkan in reverse order of creation; the window last (its surface goes with the Gpu).
void App::teardown() {
    if (mGpu.device) {
        vkDeviceWaitIdle(mGpu.device);
        for (VkFence& f : mFences)
            if (f) vkDestroyFence(mGpu.device, f, nullptr), f = VK_NULL_HANDLE;
        if (mPool) vkDestroyCommandPool(mGpu.device, mPool, nullptr);
        mPool = VK_NULL_HANDLE;
    }
    mRenderer.reset();
    mScene.reset();
    mCpuScene.reset();
    if (mWindow) mWindow->destroySwapchain(mGpu);
    mGpu.destroy();
    mWindow.reset();
}

int App::run(const Options& opt) {
    mOpt = opt;
    auto src = SceneSource::load(opt.scene);
    if (!src) {
        std::fprintf(stderr, "brickvox-viewer: %s\n", src.status().message().c_str());
        if (opt.headless) return 2;
        // Windowed: show the error in the overlay over the built-in scene.
        mLoadError = src.status().message() + " (showing the built-in scene)";
        src = SceneSource::load("");
        if (!src) return 2;
    }
    mSource = std::move(*src);
    if (!opt.animation.empty()) {
        auto a = mSource->findAnimation(opt.animation);
        if (!a) {
            std::fprintf(stderr, "brickvox-viewer: %s\n", a.status().message().c_str());
            return 2;
        }
    }
    if (opt.headless) {
        std::error_code ec;
        std::filesystem::create_directories(opt.out, ec);
        if (ec || !std::filesystem::is_directory(opt.out)) {
            std::fprintf(stderr, "brickvox-viewer: --out %s: cannot create the directory (%s)\n", opt.out.c_str(),
                         ec ? ec.message().c_str() : "not a directory");
            return 2;
        }
    }
    if (auto s = setup(); !s) {
        std::fprintf(stderr, "brickvox-viewer: %s\n", s.message().c_str());
        teardown();
        return s.code() == bvx::ErrorCode::Unsupported || s.code() == bvx::ErrorCode::InvalidArgument ? 2 : 1;
    }
    std::fprintf(mOpt.json ? stderr : stdout, "%s: %llu triangles on %s, %ux%u, %s\n", mSource->name().c_str(),
                 (unsigned long long)mScene->triangleCount(), mGpu.props.deviceName, mRenderer->width(), mRenderer->height(),
                 mOpt.headless ? "headless" : "windowed");
    mLastFrameClock = std::chrono::steady_clock::now();
    for (int f = 0; !mOpt.frames || f < mOpt.frames; ++f) {
        if (mWindow) {
            mControls.poll();
            if (mWindow->shouldClose() || mControls.quit) break;
        }
        mControls.frame = f;
        if (mWindow && mOpt.resizeEvery && f > 0 && f % mOpt.resizeEvery == 0) {
            const bool wide = (f / mOpt.resizeEvery) % 2 == 1;
            glfwSetWindowSize(mWindow->handle(), int(wide ? mOpt.width * 3 / 2 : mOpt.width), int(wide ? mOpt.height * 3 / 4 : mOpt.height));
        }
        if (auto s = renderFrame(f); !s) {
            std::fprintf(stderr, "brickvox-viewer: frame %d: %s\n", f, s.message().c_str());
            mFailed = true;
            break;
        }
        mControls.advance(mOpt.headless ? 1.0 / mOpt.fps : -1.0);
    }
    int rc = finish();
    teardown();  // validation messages of the teardown count too
    if (mOpt.validation && mGpu.validationMessages > 0) {
        std::fprintf(stderr, "brickvox-viewer: %d validation message(s)\n", int(mGpu.validationMessages));
        rc = 3;
    }
    return rc;
}

}  // namespace
}  // namespace viewer

int main(int argc, char** argv) {
    viewer::Options opt;
    std::string error;
    bool help = false;
    if (!viewer::parseOptions(argc, argv, opt, error, help)) {
        std::fprintf(stderr, "brickvox-viewer: %s (see --help)\n", error.c_str());
        return 2;
    }
    if (help) {
        std::puts(viewer::usage());
        return 0;
    }
    viewer::App app;
    const int rc = app.run(opt);
    // The report (--json) must have reached stdout: a full disk or a closed pipe is an error.
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
        std::fprintf(stderr, "brickvox-viewer: cannot write to standard output: %s\n", std::strerror(errno));
        return rc == 0 ? 1 : rc;
    }
    return rc;
}
