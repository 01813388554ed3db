// Pinhole camera rays and a default camera that frames a scene.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "brickvox/trace.h"

namespace bvx {

std::vector<Ray> generatePrimaryRays(const Camera& cam, std::uint32_t width, std::uint32_t height) {
    std::vector<Ray> rays(std::size_t(width) * height);
    const glm::vec3 fwd = cam.target - cam.eye;
    glm::vec3 right = glm::cross(fwd, cam.up);
    const bool ok = glm::length(fwd) > 0.0f && glm::length(right) > 1e-12f * glm::length(fwd) * glm::length(cam.up) &&
                    cam.fovYDegrees > 0.0f && cam.fovYDegrees < 180.0f;
    glm::vec3 f(0.0f), r(0.0f), u(0.0f);
    if (ok) {
        f = glm::normalize(fwd);
        r = glm::normalize(right);
        u = glm::cross(r, f);
    }
    const float tanY = std::tan(glm::radians(cam.fovYDegrees) * 0.5f);
    const float tanX = tanY * float(width) / float(std::max(height, 1u));
    for (std::uint32_t y = 0; y < height; ++y) {
        for (std::uint32_t x = 0; x < width; ++x) {
            const float sx = (2.0f * (float(x) + 0.5f) / float(width) - 1.0f) * tanX;
            const float sy = (1.0f - 2.0f * (float(y) + 0.5f) / float(height)) * tanY;
            Ray& ray = rays[std::size_t(y) * width + x];
            ray.origin = cam.eye;
            ray.dir = ok ? glm::normalize(f + sx * r + sy * u) : glm::vec3(0.0f);
            ray.tmin = 0.0f;
            ray.tmax = INFINITY;
        }
    }
    return rays;
}

Camera defaultCamera(const Bounds& b, float aspect) {
    Camera cam;
    if (b.empty()) return cam;
    const glm::vec3 centre = 0.5f * (b.lo + b.hi);
    const float radius = std::max(0.5f * glm::length(b.hi - b.lo), 1e-6f);
    // Half of the narrower field of view: fovY, or the horizontal one when the image is tall.
    const float halfY = glm::radians(cam.fovYDegrees) * 0.5f;
    const float halfX = std::atan(std::tan(halfY) * std::max(aspect, 1e-3f));
    const float half = std::min(halfY, halfX);
    const float dist = radius / std::sin(half) * 1.02f;
    cam.target = centre;
    cam.eye = centre + dist * glm::normalize(glm::vec3(0.55f, 0.4f, 1.0f));
    cam.up = glm::vec3(0.0f, 1.0f, 0.0f);
    return cam;
}

}  // namespace bvx
