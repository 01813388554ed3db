#include "controls.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <GLFW/glfw3.h>
#include <glm/gtc/matrix_transform.hpp>

#include "options.h"
#include "scene_source.h"
#include "shaders/viewer_layout.h"

namespace viewer {

void Controls::init(const Options& opt, const SceneSource& source) {
    mSource = &source;
    time = opt.startTime;
    speed = opt.speed;
    overlay = opt.overlay;
    vsync = opt.vsync;
    view = opt.view;
    maxSteps = opt.maxSteps;
    aoSamples = opt.aoSamples;
    resolution = opt.resolution;
    if (!opt.animation.empty())
        if (auto a = source.findAnimation(opt.animation)) animation = *a;
    const bvx::Bounds& b = source.bounds();
    mTarget = 0.5f * (b.lo + b.hi);
    mRadius = std::max(1e-3f, 0.5f * glm::length(b.hi - b.lo));
    mDistance = source.framing() * mRadius;
    aoRadius = 0.12f * mRadius;
}

glm::vec3 Controls::eye() const {
    const glm::vec3 dir(std::cos(mPitch) * std::cos(mYaw), std::sin(mPitch), std::cos(mPitch) * std::sin(mYaw));
    return mTarget + mDistance * dir;
}

glm::mat4 Controls::viewProj(float aspect) const {
    glm::mat4 proj = glm::perspectiveRH_ZO(glm::radians(45.0f), aspect, 0.01f * mDistance, 10.0f * (mDistance + mRadius));
    proj[1][1] *= -1.0f;  // Vulkan's y points down
    return proj * glm::lookAt(eye(), mTarget, glm::vec3(0.0f, 1.0f, 0.0f));
}

std::string Controls::animationName() const {
    const auto names = mSource->animationNames();
    return animation >= 0 && std::size_t(animation) < names.size() ? names[std::size_t(animation)] : std::string("rest pose");
}

bool Controls::consumeResize() {
    const bool r = mResize;
    mResize = false;
    return r;
}

void Controls::advance(double dt) {
    const auto now = std::chrono::steady_clock::now();
    if (dt < 0) dt = std::min(0.25, std::chrono::duration<double>(now - mClock).count());
    mClock = now;
    if (playing || mStep) time += dt * speed;
    mStep = false;
}

void Controls::attach(GLFWwindow* w) {
    glfwSetWindowUserPointer(w, this);
    glfwSetKeyCallback(w, onKey);
    glfwSetMouseButtonCallback(w, onButton);
    glfwSetCursorPosCallback(w, onMove);
    glfwSetScrollCallback(w, onScroll);
    glfwSetFramebufferSizeCallback(w, onResize);
}

void Controls::poll() { glfwPollEvents(); }

void Controls::onKey(GLFWwindow* w, int key, int, int action, int) {
    if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
    Controls& c = *static_cast<Controls*>(glfwGetWindowUserPointer(w));
    const int animations = int(c.mSource->animationNames().size());
    switch (key) {
        case GLFW_KEY_ESCAPE:
        case GLFW_KEY_Q: c.quit = true; break;
        case GLFW_KEY_SPACE: c.playing = !c.playing; break;
        case GLFW_KEY_N: c.playing = false, c.mStep = true; break;
        case GLFW_KEY_A:
            if (animations > 0) c.animation = (c.animation + 1) % animations;
            break;
        case GLFW_KEY_LEFT_BRACKET: c.speed *= 0.5; break;
        case GLFW_KEY_RIGHT_BRACKET: c.speed *= 2.0; break;
        case GLFW_KEY_V: c.view = (c.view + 1) % VIEW_COUNT; break;
        case GLFW_KEY_UP: c.maxSteps = c.maxSteps ? std::min(1u << 24, c.maxSteps * 2) : 0; break;
        case GLFW_KEY_DOWN: c.maxSteps = c.maxSteps ? std::max(1u, c.maxSteps / 2) : 1u << 12; break;
        case GLFW_KEY_EQUAL:
        case GLFW_KEY_KP_ADD: c.resolution = c.resolution ? std::min(2048u, c.resolution * 2) : 512u; break;
        case GLFW_KEY_MINUS:
        case GLFW_KEY_KP_SUBTRACT: c.resolution = c.resolution ? std::max(16u, c.resolution / 2) : 128u; break;
        case GLFW_KEY_PAGE_UP: c.renderScale = std::min(1.0f, c.renderScale * 2.0f), c.mResize = true; break;
        case GLFW_KEY_PAGE_DOWN: c.renderScale = std::max(0.125f, c.renderScale * 0.5f), c.mResize = true; break;
        case GLFW_KEY_O: c.aoSamples = (c.aoSamples + 1) % (MAX_AO_SAMPLES + 1); break;
        case GLFW_KEY_Y: c.vsync = !c.vsync, c.mResize = true; break;
        case GLFW_KEY_P: c.screenshotRequested = true; break;
        case GLFW_KEY_TAB: c.overlay = !c.overlay; break;
        default:
            if (key >= GLFW_KEY_1 && key < GLFW_KEY_1 + int(VIEW_COUNT)) c.view = std::uint32_t(key - GLFW_KEY_1);
    }
}

void Controls::onButton(GLFWwindow* w, int button, int action, int) {
    Controls& c = *static_cast<Controls*>(glfwGetWindowUserPointer(w));
    c.mDrag = action == GLFW_PRESS ? button : -1;
    glfwGetCursorPos(w, &c.mMouseX, &c.mMouseY);
}

void Controls::onMove(GLFWwindow* w, double x, double y) {
    Controls& c = *static_cast<Controls*>(glfwGetWindowUserPointer(w));
    const float dx = float(x - c.mMouseX), dy = float(y - c.mMouseY);
    c.mMouseX = x;
    c.mMouseY = y;
    if (c.mDrag == GLFW_MOUSE_BUTTON_LEFT) {
        c.mYaw += 0.01f * dx;
        c.mPitch = std::clamp(c.mPitch + 0.01f * dy, -1.5f, 1.5f);
    } else if (c.mDrag == GLFW_MOUSE_BUTTON_RIGHT || c.mDrag == GLFW_MOUSE_BUTTON_MIDDLE) {
        const glm::vec3 fwd = glm::normalize(c.mTarget - c.eye());
        const glm::vec3 right = glm::normalize(glm::cross(fwd, glm::vec3(0, 1, 0)));
        const glm::vec3 up = glm::cross(right, fwd);
        c.mTarget += (-dx * right + dy * up) * (0.002f * c.mDistance);
    }
}

void Controls::onScroll(GLFWwindow* w, double, double dy) {
    Controls& c = *static_cast<Controls*>(glfwGetWindowUserPointer(w));
    c.mDistance = std::clamp(c.mDistance * std::pow(0.9f, float(dy)), 0.05f * c.mRadius, 50.0f * c.mRadius);
}

void Controls::onResize(GLFWwindow* w, int, int) { static_cast<Controls*>(glfwGetWindowUserPointer(w))->mResize = true; }

}  // namespace viewer
