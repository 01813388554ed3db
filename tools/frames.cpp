#include "frames.h"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "args.h"
#include "input_limits.h"

namespace bvxtool {

namespace {
// `s` with the file named in front, unless the library named it already.
bvx::Status named(const std::string& path, const bvx::Status& s) {
    return s.message().rfind(path, 0) == 0 ? s : bvx::Status(s.code(), path + ": " + s.message());
}
bool isObj(const std::string& p) { return p.size() > 4 && (p.substr(p.size() - 4) == ".obj" || p.substr(p.size() - 4) == ".OBJ"); }
}  // namespace

bvx::Result<std::unique_ptr<FrameSource>> FrameSource::create(const FrameOptions& opt, const bvx::BuilderDesc& desc) {
    using bvx::ErrorCode;
    using bvx::Status;
    if (std::string e = checkInputFile(opt.path); !e.empty()) return Status(ErrorCode::InvalidArgument, e);
    auto fs = std::unique_ptr<FrameSource>(new FrameSource);
    auto scene = bvx::DynamicScene::create(desc);
    if (!scene) return scene.status();
    fs->mScene = std::move(*scene);
    if (isObj(opt.path)) {
        if (opt.subdivLevel <= 0) return bvx::Status(bvx::ErrorCode::InvalidArgument, opt.path + ": --time on an OBJ needs --subdiv LEVEL");
        if (opt.subdivLevel > kMaxSubdivLevel)
            return Status(ErrorCode::InvalidArgument, opt.path + ": --subdiv " + std::to_string(opt.subdivLevel) + " is out of range (1.." +
                                                          std::to_string(kMaxSubdivLevel) + ")");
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
        auto in = fs->mScene->addInstance(*h, glm::mat4(1.0f));
        if (!in) return Status(in.status().code(), opt.path + ": " + in.status().message());
        fs->mInstances.push_back(*in);
        fs->mDescription = opt.path + " subdivided to level " + std::to_string(opt.subdivLevel) + " (" +
                           std::to_string(fs->mSurface->triangleCount()) + " triangles), waving";
        return fs;
    }
    auto model = bvx::loadAnimatedGltf(opt.path);
    if (!model) return model.status();
    fs->mModel = std::move(*model);
    // The bind pose must be finite (as loadScene requires of the static scene's world positions):
    // a non-finite vertex would make the copies' spacing, and so their placements, non-finite.
    for (const auto& p : fs->mModel.primitives)
        for (std::size_t v = 0; v < p.positions.size(); ++v)
            if (!std::isfinite(p.positions[v].x) || !std::isfinite(p.positions[v].y) || !std::isfinite(p.positions[v].z))
                return Status(ErrorCode::InvalidArgument, opt.path + ": mesh '" + p.name + "': vertex " + std::to_string(v) + " has a non-finite position");
    const unsigned copies = std::max(1u, opt.instances);
    const std::uint64_t triangles = std::uint64_t(fs->mModel.triangleCount()) * copies;
    if (triangles > kMaxFrameTriangles)
        return Status(ErrorCode::InvalidArgument,
                      opt.path + ": --instances " + std::to_string(copies) + " x " + std::to_string(fs->mModel.triangleCount()) + " triangles = " +
                          std::to_string(triangles) + " triangles, more than the " + std::to_string(kMaxFrameTriangles) + " a frame may have (--instances at most " +
                          std::to_string(kMaxFrameTriangles / std::max<std::size_t>(1, fs->mModel.triangleCount())) + " for this model)");
    if (std::string e = checkMemory(opt.path + ": --instances " + std::to_string(copies), triangles * 400); !e.empty())
        return Status(ErrorCode::InvalidArgument, e);
    bvx::AnimationSelect sel;
    if (!opt.animation.empty()) {
        if (opt.animation.find_first_not_of("0123456789") == std::string::npos) {
            unsigned long long i = 0;
            if (!parseUnsigned(opt.animation, i) || i >= fs->mModel.animations.size() + (fs->mModel.animations.empty() ? 1 : 0))
                return Status(ErrorCode::InvalidArgument, opt.path + ": --animation " + opt.animation + ": no animation with that index (the file has " +
                                                              std::to_string(fs->mModel.animations.size()) + ")");
            sel.index = int(i);
        } else {
            sel.name = opt.animation;
        }
    }
    auto anim = bvx::findAnimation(fs->mModel, sel);
    if (!anim) return named(opt.path, anim.status());
    fs->mAnimation = *anim;
    // Copies side by side along x, spaced by the model's rest-pose extent.
    bvx::Bounds b;
    for (const auto& p : fs->mModel.primitives)
        for (const auto& v : p.positions) b.extend(v);
    const double ext = b.empty() ? 1.0 : std::max({double(b.hi.x) - b.lo.x, double(b.hi.y) - b.lo.y, double(b.hi.z) - b.lo.z});
    const double dx = ext > 0 ? 1.2 * ext : 1.0;
    const unsigned side = opt.gridLayout ? unsigned(std::ceil(std::sqrt(double(copies)))) : copies;
    if (copies > 1 && !(dx * double(side) < 1e30))
        return Status(ErrorCode::InvalidArgument, opt.path + ": --instances " + std::to_string(copies) + ": the model's extent " + fmtNum(ext) +
                                                      " is too large to place the copies side by side (at most 1e30 in all)");
    bvx::Pose pose;
    bvx::evaluatePose(fs->mModel, fs->mAnimation, 0.0, bvx::TimeMode::Loop, pose);
    std::vector<glm::mat4> mats;
    for (unsigned c = 0; c < copies; ++c)
        fs->mPlacement.push_back(glm::translate(glm::mat4(1.0f), glm::vec3(float(dx * double(c % side)), 0.0f, float(dx * double(c / side)))));
    for (const auto& p : fs->mModel.primitives) {
        bvx::jointMatrices(fs->mModel, p, pose, mats);
        bvx::Result<bvx::MeshHandle> h = p.skin >= 0 ? fs->mScene->addSkinnedMesh(p.positions, p.joints, p.weights,
                                                                                   std::uint32_t(mats.size()), p.indices, p.name)
                                                     : fs->mScene->addMesh(p.positions, p.indices, p.name);
        if (!h) return bvx::Status(h.status().code(), opt.path + ": " + h.status().message());
        for (const auto& place : fs->mPlacement) {
            auto in = fs->mScene->addInstance(*h, place);
            if (!in) return Status(in.status().code(), opt.path + ": mesh '" + p.name + "': " + in.status().message());
            fs->mInstances.push_back(*in);
        }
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
