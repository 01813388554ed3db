#include "frames.h"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace bvxtool {

namespace {
bool isObj(const std::string& p) { return p.size() > 4 && (p.substr(p.size() - 4) == ".obj" || p.substr(p.size() - 4) == ".OBJ"); }
}  // namespace

bvx::Result<std::unique_ptr<FrameSource>> FrameSource::create(const FrameOptions& opt, const bvx::BuilderDesc& desc) {
    auto fs = std::unique_ptr<FrameSource>(new FrameSource);
    auto scene = bvx::DynamicScene::create(desc);
    if (!scene) return scene.status();
    fs->mScene = std::move(*scene);
    if (isObj(opt.path)) {
        if (opt.subdivLevel <= 0) return bvx::Status(bvx::ErrorCode::InvalidArgument, opt.path + ": --time on an OBJ needs --subdiv LEVEL");
        auto scheme = bvx::subdivSchemeFromFileName(opt.path).value_or(bvx::SubdivScheme::CatmullClark);
        auto cage = bvx::loadSubdivObj(opt.path, scheme);
        if (!cage) return cage.status();
        fs->mCage = std::move(*cage);
        auto surface = bvx::SubdivSurface::create(fs->mCage, opt.subdivLevel);
        if (!surface) return bvx::Status(surface.status().code(), opt.path + ": " + surface.status().message());
        fs->mSurface = std::make_unique<bvx::SubdivSurface>(std::move(*surface));
        auto h = fs->mScene->addSubdivMesh(*fs->mSurface, fs->mCage.points, opt.path);
        if (!h) return h.status();
        fs->mCageMesh = *h;
        fs->mInstances.push_back(*fs->mScene->addInstance(*h, glm::mat4(1.0f)));
        fs->mDescription = opt.path + " subdivided to level " + std::to_string(opt.subdivLevel) + " (" +
                           std::to_string(fs->mSurface->triangleCount()) + " triangles), waving";
        return fs;
    }
    auto model = bvx::loadAnimatedGltf(opt.path);
    if (!model) return model.status();
    fs->mModel = std::move(*model);
    bvx::AnimationSelect sel;
    if (!opt.animation.empty()) {
        if (opt.animation.find_first_not_of("0123456789") == std::string::npos) sel.index = std::stoi(opt.animation);
        else sel.name = opt.animation;
    }
    auto anim = bvx::findAnimation(fs->mModel, sel);
    if (!anim) return anim.status();
    fs->mAnimation = *anim;
    // Copies side by side along x, spaced by the model's rest-pose extent.
    bvx::Bounds b;
    for (const auto& p : fs->mModel.primitives)
        for (const auto& v : p.positions) b.extend(v);
    const float dx = b.empty() ? 1.0f : 1.2f * std::max({b.hi.x - b.lo.x, b.hi.y - b.lo.y, b.hi.z - b.lo.z});
    bvx::Pose pose;
    bvx::evaluatePose(fs->mModel, fs->mAnimation, 0.0, bvx::TimeMode::Loop, pose);
    std::vector<glm::mat4> mats;
    const unsigned copies = std::max(1u, opt.instances);
    const unsigned side = opt.gridLayout ? unsigned(std::ceil(std::sqrt(double(copies)))) : copies;
    for (unsigned c = 0; c < copies; ++c)
        fs->mPlacement.push_back(glm::translate(glm::mat4(1.0f), glm::vec3(dx * float(c % side), 0.0f, dx * float(c / side))));
    for (const auto& p : fs->mModel.primitives) {
        bvx::jointMatrices(fs->mModel, p, pose, mats);
        bvx::Result<bvx::MeshHandle> h = p.skin >= 0 ? fs->mScene->addSkinnedMesh(p.positions, p.joints, p.weights,
                                                                                   std::uint32_t(mats.size()), p.indices, p.name)
                                                     : fs->mScene->addMesh(p.positions, p.indices, p.name);
        if (!h) return bvx::Status(h.status().code(), opt.path + ": " + h.status().message());
        for (const auto& place : fs->mPlacement) fs->mInstances.push_back(*fs->mScene->addInstance(*h, place));
    }
    fs->mDescription = opt.path + (fs->mAnimation >= 0 ? " animation " + (fs->mModel.animations[fs->mAnimation].name.empty() ? "#" + std::to_string(fs->mAnimation) : "'" + fs->mModel.animations[fs->mAnimation].name + "'") : " rest pose") +
                       ", " + std::to_string(fs->mPlacement.size()) + " instance(s)";
    return fs;
}

bvx::Status FrameSource::setTime(double t) {
    if (!std::isfinite(t)) return bvx::Status(bvx::ErrorCode::InvalidArgument, "time is not finite");
    if (mSurface) {
        // A travelling wave on the cage; the scene refines it (on Vulkan by the GPU stencil pass).
        std::vector<glm::vec3> cage = mCage.points;
        bvx::Bounds b;
        for (const auto& p : cage) b.extend(p);
        const float ext = std::max({b.hi.x - b.lo.x, b.hi.y - b.lo.y, b.hi.z - b.lo.z, 1e-6f});
        for (auto& p : cage) p.y += 0.1f * ext * std::sin(6.2831853f * (p.x / ext + 0.5f * float(t)));
        return mScene->setCagePoints(mCageMesh, cage);
    }
    bvx::Pose pose;
    std::vector<glm::mat4> mats;
    std::size_t k = 0;
    for (const auto& p : mModel.primitives) {
        for (std::size_t c = 0; c < mPlacement.size(); ++c, ++k) {
            // Each copy plays the animation a little later, so a crowd is not in lockstep.
            bvx::evaluatePose(mModel, mAnimation, t + 0.37 * double(c), bvx::TimeMode::Loop, pose);
            bvx::jointMatrices(mModel, p, pose, mats);
            if (p.skin >= 0) {
                if (bvx::Status s = mScene->setJointMatrices(mInstances[k], mats); !s) return s;
                if (bvx::Status s = mScene->setTransform(mInstances[k], mPlacement[c]); !s) return s;
            } else {
                if (bvx::Status s = mScene->setTransform(mInstances[k], mPlacement[c] * mats[0]); !s) return s;
            }
        }
    }
    return bvx::Status::ok();
}

}  // namespace bvxtool
