// The viewer's state a person changes: camera (orbit, pan, zoom), playback, view mode, step cap,
// grid resolution, render scale; GLFW input feeds it in a window, fixed steps drive it headless.
#pragma once
#include <chrono>
#include <cstdint>
#include <string>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

struct GLFWwindow;

namespace viewer {

struct Options;
class SceneSource;

class Controls {
public:
    void init(const Options& opt, const SceneSource& source);
    void attach(GLFWwindow* window);  // installs the input callbacks
    void poll();                      // processes window events
    // Moves the clock: by `dt` seconds (headless), or by the wall time since the last call (dt < 0).
    void advance(double dt);

    glm::vec3 eye() const;
    glm::mat4 viewProj(float aspect) const;
    std::string animationName() const;
    bool consumeResize();
    void requestResize() { mResize = true; }

    int frame = 0;
    double time = 0, speed = 1;
    bool playing = true, overlay = true, quit = false, vsync = true, screenshotRequested = false;
    int animation = 0;
    std::uint32_t view = 0, maxSteps = 512, aoSamples = 2, resolution = 256;
    float renderScale = 1.0f, aoRadius = 0.5f;

private:
    static void onKey(GLFWwindow* w, int key, int scancode, int action, int mods);
    static void onButton(GLFWwindow* w, int button, int action, int mods);
    static void onMove(GLFWwindow* w, double x, double y);
    static void onScroll(GLFWwindow* w, double dx, double dy);
    static void onResize(GLFWwindow* w, int width, int height);

    const SceneSource* mSource = nullptr;
    glm::vec3 mTarget{0.0f};
    float mDistance = 5, mYaw = 0.8f, mPitch = 0.35f, mRadius = 1;
    int mDrag = -1;  // mouse button held
    double mMouseX = 0, mMouseY = 0;
    bool mResize = false, mStep = false;
    std::chrono::steady_clock::time_point mClock = std::chrono::steady_clock::now();
};

}  // namespace viewer
