// The built-in animated content: a skinned character (tubes of rings over a 15-joint skeleton,
// walk and wave keyframes) and a waving flag cage. Everything is computed in double and is
// deterministic, so two calls give bitwise equal models.
#include "brickvox/builtin_animated.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

namespace bvx {
namespace {

constexpr double kPi = std::numbers::pi;

// Skin joint indices; joint j is node j + 1 (node 0 is the mesh node "character").
enum Joint : std::uint32_t {
    kHips, kSpine, kChest, kNeck, kHead,
    kUpperArmL, kLowerArmL, kUpperArmR, kLowerArmR,
    kUpperLegL, kLowerLegL, kFootL, kUpperLegR, kLowerLegR, kFootR,
    kJointCount
};
constexpr std::uint32_t node(std::uint32_t joint) { return joint + 1; }

struct JointDef {
    const char* name;
    int parent;         // skin joint index, -1: the mesh node
    glm::dvec3 world;   // rest position in mesh space
};

// Rest positions (mesh space, ~metres; facing +z, the character's left at +x). Arms hang in a
// slight A-pose so that they clear the torso.
constexpr double kHipX = 0.095, kShoulderX = 0.19;
const std::array<JointDef, kJointCount> kJoints = {{
    {"hips", -1, {0.0, 0.95, 0.0}},
    {"spine", kHips, {0.0, 1.08, 0.0}},
    {"chest", kSpine, {0.0, 1.25, 0.0}},
    {"neck", kChest, {0.0, 1.45, 0.0}},
    {"head", kNeck, {0.0, 1.54, 0.0}},
    {"upperArm.L", kChest, {kShoulderX, 1.41, 0.0}},
    {"lowerArm.L", kUpperArmL, {0.235, 1.14, -0.01}},
    {"upperArm.R", kChest, {-kShoulderX, 1.41, 0.0}},
    {"lowerArm.R", kUpperArmR, {-0.235, 1.14, -0.01}},
    {"upperLeg.L", kHips, {kHipX, 0.91, 0.0}},
    {"lowerLeg.L", kUpperLegL, {kHipX, 0.50, 0.01}},
    {"foot.L", kLowerLegL, {kHipX, 0.09, -0.01}},
    {"upperLeg.R", kHips, {-kHipX, 0.91, 0.0}},
    {"lowerLeg.R", kUpperLegR, {-kHipX, 0.50, 0.01}},
    {"foot.R", kLowerLegR, {-kHipX, 0.09, -0.01}},
}};

// One ring of a body part: centre, and half-widths along the ring's side and front axes.
struct Knot {
    glm::dvec3 c;
    double side, front;
};

// The bones a part is skinned to: bone i runs from q[i] to q[i + 1] and moves with joints[i].
struct Chain {
    std::vector<std::uint32_t> joints;
    std::vector<glm::dvec3> q;  // joints.size() + 1 points
};

struct Influence {
    glm::uvec4 joints{0u};
    glm::vec4 weights{0.0f};
};

double smoothstep(double e0, double e1, double x) {
    const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

// Weights of a point along a chain: across each interior joint the two bones blend by a
// smoothstep over a window (up to 7 cm, less than half of either bone), so the surface bends
// smoothly instead of folding at the joint. The products form a partition of unity; the four
// largest are kept and renormalized (windows do not overlap here, so there are at most two).
Influence chainWeights(const Chain& chain, const glm::dvec3& p) {
    const std::size_t n = chain.joints.size();
    std::vector<double> w(n, 0.0);
    double carried = 1.0;  // the weight not yet given to a bone nearer the chain's start
    for (std::size_t i = 1; i < n; ++i) {
        const glm::dvec3 a = chain.q[i] - chain.q[i - 1], b = chain.q[i + 1] - chain.q[i];
        const double la = glm::length(a), lb = glm::length(b);
        const glm::dvec3 dir = glm::normalize(a / la + b / lb);
        const double window = std::min(0.07, 0.45 * std::min(la, lb));
        const double t = smoothstep(-window, window, glm::dot(p - chain.q[i], dir));
        w[i - 1] = carried * (1.0 - t);
        carried *= t;
    }
    w[n - 1] = carried;
    std::vector<std::size_t> idx(n);
    for (std::size_t i = 0; i < n; ++i) idx[i] = i;
    std::stable_sort(idx.begin(), idx.end(), [&](std::size_t x, std::size_t y) { return w[x] > w[y]; });
    Influence inf;
    double sum = 0.0;
    const std::size_t k = std::min<std::size_t>(4, n);
    for (std::size_t i = 0; i < k; ++i) sum += w[idx[i]];
    float rest = 1.0f;  // the largest weight takes the float rounding, so the sum is 1 in float
    for (std::size_t i = k; i-- > 1;) {
        const float wi = float(w[idx[i]] / sum);
        inf.joints[int(i)] = wi > 0.0f ? chain.joints[idx[i]] : 0u;
        inf.weights[int(i)] = wi;
        rest -= wi;
    }
    inf.joints[0] = chain.joints[idx[0]];
    inf.weights[0] = rest;
    return inf;
}

struct PartStyle {
    int sides = 12;
    double spacing = 0.03;  // ring spacing along the part, units
    int capRings = 4;        // rings of each end cap, the knot ring included, before its pole
    double capStart = 0.05, capEnd = 0.05;  // how far each cap reaches past its end knot
    glm::dvec3 refSide{1.0, 0.0, 0.0};      // the rings' side axis is this, made normal to the axis
    bool linearRadii = false;  // radii interpolate like the centres (keeps a flat sole flat)
};

// Appends a closed tube through `knots` (centres along a polyline; radii blended by smoothstep
// between knots unless linearRadii) with an ellipsoidal cap and a pole at each end, skinned along `chain`. Winding:
// the side axis s, front axis f = s x t and tangent t make (s, f, -t) right-handed, so quads
// (r,k), (r+1,k), (r+1,k+1), (r,k+1) face outward.
void addPart(AnimatedPrimitive& prim, const std::vector<Knot>& knots, const Chain& chain, const PartStyle& st) {
    struct Ring {
        glm::dvec3 c, t;
        double side, front;
    };
    const std::size_t nk = knots.size();
    std::vector<glm::dvec3> segDir(nk - 1), knotTan(nk);
    for (std::size_t k = 0; k + 1 < nk; ++k) segDir[k] = glm::normalize(knots[k + 1].c - knots[k].c);
    for (std::size_t k = 0; k < nk; ++k) {
        const glm::dvec3 a = segDir[k == 0 ? 0 : k - 1], b = segDir[std::min(k, nk - 2)];
        knotTan[k] = glm::normalize(a + b);
    }
    std::vector<Ring> body;
    for (std::size_t k = 0; k + 1 < nk; ++k) {
        const Knot &a = knots[k], &b = knots[k + 1];
        const int n = std::max(1, int(std::ceil(glm::length(b.c - a.c) / st.spacing)));
        for (int i = 0; i < n; ++i) {
            const double u = double(i) / n, s = st.linearRadii ? u : smoothstep(0.0, 1.0, u);
            body.push_back({glm::mix(a.c, b.c, u), glm::normalize(glm::mix(knotTan[k], knotTan[k + 1], u)),
                            a.side + (b.side - a.side) * s, a.front + (b.front - a.front) * s});
        }
    }
    body.push_back({knots.back().c, knotTan.back(), knots.back().side, knots.back().front});

    // Caps: quarter ellipses from the end rings to the poles.
    std::vector<Ring> rings;
    auto capRing = [&](const Ring& end, double dirSign, double len, int i) {
        const double th = 0.5 * kPi * i / st.capRings;
        return Ring{end.c + dirSign * len * std::sin(th) * end.t, end.t, end.side * std::cos(th), end.front * std::cos(th)};
    };
    for (int i = st.capRings - 1; i >= 1; --i) rings.push_back(capRing(body.front(), -1.0, st.capStart, i));
    rings.insert(rings.end(), body.begin(), body.end());
    for (int i = 1; i < st.capRings; ++i) rings.push_back(capRing(body.back(), 1.0, st.capEnd, i));

    const auto base = std::uint32_t(prim.positions.size());
    auto addVertex = [&](const glm::dvec3& p) {
        const Influence inf = chainWeights(chain, p);
        prim.positions.emplace_back(p);
        prim.joints.push_back(inf.joints);
        prim.weights.push_back(inf.weights);
    };
    // Weights are taken at the ring centre (the vertex's place along the bones), so a ring moves
    // as one and the tube does not shear across its width.
    addVertex(body.front().c - st.capStart * body.front().t);  // start pole: base
    for (const Ring& r : rings) {
        const glm::dvec3 side = glm::normalize(st.refSide - glm::dot(st.refSide, r.t) * r.t);
        const glm::dvec3 front = glm::cross(side, r.t);
        const Influence inf = chainWeights(chain, r.c);
        for (int k = 0; k < st.sides; ++k) {
            const double ph = 2.0 * kPi * k / st.sides;
            prim.positions.emplace_back(r.c + r.side * std::cos(ph) * side + r.front * std::sin(ph) * front);
            prim.joints.push_back(inf.joints);
            prim.weights.push_back(inf.weights);
        }
    }
    addVertex(body.back().c + st.capEnd * body.back().t);  // end pole
    const auto S = std::uint32_t(st.sides), R = std::uint32_t(rings.size());
    const std::uint32_t endPole = base + 1 + R * S;
    auto at = [&](std::uint32_t r, std::uint32_t k) { return base + 1 + r * S + k % S; };
    auto& ix = prim.indices;
    for (std::uint32_t k = 0; k < S; ++k) {
        ix.insert(ix.end(), {base, at(0, k), at(0, k + 1)});
        for (std::uint32_t r = 0; r + 1 < R; ++r)
            ix.insert(ix.end(), {at(r, k), at(r + 1, k), at(r + 1, k + 1), at(r, k), at(r + 1, k + 1), at(r, k + 1)});
        ix.insert(ix.end(), {endPole, at(R - 1, k + 1), at(R - 1, k)});
    }
}

glm::dvec3 J(std::uint32_t j) { return kJoints[j].world; }

void addBody(AnimatedPrimitive& prim) {
    // Torso, neck and head: one tube up the spine.
    PartStyle torso;
    torso.sides = 24;
    torso.spacing = 0.02;
    torso.capStart = 0.05;
    torso.capEnd = 0.07;
    const std::vector<Knot> torsoKnots = {
        {{0, 0.84, 0}, 0.14, 0.09},  {{0, 0.95, 0}, 0.145, 0.095}, {{0, 1.08, 0}, 0.13, 0.085},
        {{0, 1.25, 0}, 0.15, 0.095}, {{0, 1.38, 0}, 0.16, 0.09},   {{0, 1.44, 0}, 0.07, 0.06},
        {{0, 1.48, 0}, 0.045, 0.045}, {{0, 1.52, 0}, 0.05, 0.05},  {{0, 1.57, 0}, 0.085, 0.095},
        {{0, 1.64, 0}, 0.09, 0.10},
    };
    addPart(prim, torsoKnots, {{kHips, kSpine, kChest, kNeck, kHead}, {J(kHips), J(kSpine), J(kChest), J(kNeck), J(kHead), {0, 1.71, 0}}},
            torso);

    for (double sx : {1.0, -1.0}) {  // left (+x), then right
        const bool left = sx > 0;
        const glm::dvec3 m(sx, 1.0, 1.0);  // mirrors a left-side point to the side being built
        // Arm: shoulder to fingertips, the hand flattened (thin along x, wide along z).
        PartStyle arm;
        arm.capStart = 0.05;
        arm.capEnd = 0.04;
        const std::vector<Knot> armKnots = {
            {m * glm::dvec3(0.19, 1.41, 0), 0.05, 0.05},      {m * glm::dvec3(0.21, 1.28, -0.004), 0.045, 0.045},
            {m * glm::dvec3(0.235, 1.14, -0.01), 0.037, 0.037}, {m * glm::dvec3(0.25, 1.02, -0.005), 0.037, 0.035},
            {m * glm::dvec3(0.262, 0.90, 0), 0.028, 0.025},   {m * glm::dvec3(0.27, 0.84, 0), 0.022, 0.045},
        };
        const std::uint32_t ua = left ? kUpperArmL : kUpperArmR, la = left ? kLowerArmL : kLowerArmR;
        addPart(prim, armKnots, {{ua, la}, {J(ua), J(la), m * glm::dvec3(0.275, 0.80, 0)}}, arm);

        // Leg: hip to ankle; it blends into the foot joint at the ankle.
        PartStyle leg;
        leg.capStart = 0.06;
        leg.capEnd = 0.035;
        const std::vector<Knot> legKnots = {
            {m * glm::dvec3(kHipX, 0.97, 0), 0.08, 0.085},   {m * glm::dvec3(kHipX, 0.75, 0), 0.065, 0.07},
            {m * glm::dvec3(kHipX, 0.50, 0.01), 0.05, 0.052}, {m * glm::dvec3(kHipX, 0.36, 0), 0.05, 0.055},
            {m * glm::dvec3(kHipX, 0.10, -0.01), 0.035, 0.035},
        };
        const std::uint32_t ul = left ? kUpperLegL : kUpperLegR, ll = left ? kLowerLegL : kLowerLegR,
                            ft = left ? kFootL : kFootR;
        const glm::dvec3 toe = m * glm::dvec3(kHipX, 0.03, 0.16);
        addPart(prim, legKnots, {{ul, ll, ft}, {J(ul), J(ll), J(ft), toe}}, leg);

        // Foot: heel to toe along +z; its front axis is -y, and centre y = front radius (both
        // interpolated linearly) keeps the sole on y = 0.
        PartStyle foot;
        foot.linearRadii = true;
        foot.sides = 12;
        foot.spacing = 0.02;
        foot.capStart = 0.035;
        foot.capEnd = 0.03;
        const std::vector<Knot> footKnots = {
            {m * glm::dvec3(kHipX, 0.04, -0.05), 0.04, 0.04},
            {m * glm::dvec3(kHipX, 0.04, 0.06), 0.048, 0.04},
            {m * glm::dvec3(kHipX, 0.03, 0.14), 0.042, 0.03},
        };
        addPart(prim, footKnots, {{ft}, {J(ft), toe}}, foot);
    }
}

// Keyframe helpers: LINEAR samplers, one per animated node and path.
struct AnimBuilder {
    Animation anim;
    std::vector<float> times;

    AnimBuilder(std::string name, int keys, double duration) {
        anim.name = std::move(name);
        anim.duration = duration;
        for (int k = 0; k < keys; ++k) times.push_back(float(duration * k / (keys - 1)));
    }
    template <class F>  // f(time) -> glm::dquat
    void rotation(std::uint32_t joint, F f) {
        AnimSampler s;
        s.input = times;
        s.components = 4;
        for (float t : times) {
            const glm::dquat q = glm::normalize(f(double(t)));
            s.output.insert(s.output.end(), {float(q.x), float(q.y), float(q.z), float(q.w)});
        }
        add(joint, AnimPath::Rotation, std::move(s));
    }
    template <class F>  // f(time) -> glm::dvec3, the local translation
    void translation(std::uint32_t joint, F f) {
        AnimSampler s;
        s.input = times;
        s.components = 3;
        for (float t : times) {
            const glm::dvec3 v = f(double(t));
            s.output.insert(s.output.end(), {float(v.x), float(v.y), float(v.z)});
        }
        add(joint, AnimPath::Translation, std::move(s));
    }
    void add(std::uint32_t joint, AnimPath path, AnimSampler s) {
        anim.channels.push_back({node(joint), path, std::uint32_t(anim.samplers.size())});
        anim.samplers.push_back(std::move(s));
    }
};

glm::dquat rotX(double a) { return glm::angleAxis(a, glm::dvec3(1, 0, 0)); }
glm::dquat rotY(double a) { return glm::angleAxis(a, glm::dvec3(0, 1, 0)); }
glm::dquat rotZ(double a) { return glm::angleAxis(a, glm::dvec3(0, 0, 1)); }

// Walk in place, 1 s per cycle (two steps), 16 key intervals. Angles about x: for a limb hanging
// down, negative swings it forward (+z). Phase 0: legs passing each other, the left one in swing.
Animation walkAnimation() {
    constexpr double kDuration = 1.0;
    AnimBuilder b("walk", 17, kDuration);
    auto phase = [](double t) { return 2.0 * kPi * t / kDuration; };
    auto hip = [&](double t, double side) { return -side * 0.42 * std::sin(phase(t)); };
    // The knee bends most in mid-swing (the foot clears the ground), a little in stance.
    auto knee = [&](double t, double side) { return 0.08 + 0.75 * std::pow(std::max(0.0, side * std::cos(phase(t))), 2.0); };
    for (double side : {1.0, -1.0}) {
        const bool left = side > 0;
        b.rotation(left ? kUpperLegL : kUpperLegR, [=](double t) { return rotX(hip(t, side)); });
        b.rotation(left ? kLowerLegL : kLowerLegR, [=](double t) { return rotX(knee(t, side)); });
        // The foot stays near flat (undoing most of hip + knee), the toe dropping in swing.
        b.rotation(left ? kFootL : kFootR, [=](double t) {
            return rotX(-0.9 * (hip(t, side) + knee(t, side)) + 0.2 * std::pow(std::max(0.0, side * std::cos(phase(t))), 2.0));
        });
        // Arms swing against the legs, the elbow bending more as the arm comes forward.
        b.rotation(left ? kUpperArmL : kUpperArmR, [=](double t) { return rotX(side * 0.35 * std::sin(phase(t))); });
        b.rotation(left ? kLowerArmL : kLowerArmR, [=](double t) { return rotX(-0.3 + side * 0.12 * std::sin(phase(t))); });
    }
    // The pelvis turns with the forward leg, the chest against it, the head keeps looking ahead.
    b.rotation(kSpine, [](double) { return rotX(0.05); });
    b.rotation(kChest, [&](double t) { return rotY(0.14 * std::sin(phase(t))); });
    b.rotation(kNeck, [&](double t) { return rotY(-0.06 * std::sin(phase(t))) * rotX(-0.05); });
    // Hips: the turn, a slight sway over the stance leg; the height is set by groundWalk.
    b.rotation(kHips, [&](double t) { return rotY(-0.08 * std::sin(phase(t))); });
    b.translation(kHips, [&](double t) { return J(kHips) + glm::dvec3(0.012 * std::cos(phase(t)), 0.0, 0.0); });
    return std::move(b.anim);
}

// Wave with the right arm, 2 s: raise it sideways (0-0.45 s), wave the forearm 2.5 times a
// second, lower it (1.55-2 s); the head tilts toward it. Starts and ends at the rest pose.
Animation waveAnimation() {
    AnimBuilder b("wave", 81, 2.0);
    auto envelope = [](double t) { return smoothstep(0.0, 0.45, t) * (1.0 - smoothstep(1.55, 2.0, t)); };
    // About z, negative turns a hanging right arm (-x side) out and up.
    b.rotation(kUpperArmR, [&](double t) { return rotZ(-2.3 * envelope(t)) * rotX(-0.25 * envelope(t)); });
    b.rotation(kLowerArmR, [&](double t) {
        return rotZ(envelope(t) * (-0.7 + 0.5 * std::sin(2.0 * kPi * 2.5 * (t - 0.45))));
    });
    b.rotation(kNeck, [&](double t) { return rotZ(0.12 * envelope(t)); });
    b.rotation(kChest, [&](double t) { return rotZ(-0.04 * envelope(t)); });
    return std::move(b.anim);
}

// Sets the walk's hips height at every key so the lowest vertex of the skinned mesh touches
// y = 0: the bob follows from the legs' angles instead of being guessed. Exact at the keys; in
// between the keys interpolate (a few millimetres at most).
void groundWalk(AnimatedModel& model, std::size_t walk) {
    Animation& anim = model.animations[walk];
    AnimSampler* hips = nullptr;
    for (const AnimChannel& c : anim.channels)
        if (c.node == node(kHips) && c.path == AnimPath::Translation) hips = &anim.samplers[c.sampler];
    const AnimatedPrimitive& prim = model.primitives[0];
    Pose pose;
    std::vector<glm::mat4> mats;
    std::vector<glm::vec3> out(prim.positions.size());
    for (std::size_t k = 0; k < hips->input.size(); ++k) {
        evaluatePose(model, int(walk), double(hips->input[k]), TimeMode::Clamp, pose);
        jointMatrices(model, prim, pose, mats);
        skinCpu(prim.positions, prim.joints, prim.weights, mats, out);
        float lowest = out[0].y;
        for (const glm::vec3& p : out) lowest = std::min(lowest, p.y);
        hips->output[3 * k + 1] -= lowest;  // the hips are the skeleton's root: a uniform shift
    }
}

}  // namespace

AnimatedModel builtinCharacter() {
    AnimatedModel model;
    model.source = "builtin:character";
    model.nodes.push_back({"character", -1, {}});
    Skin skin;
    skin.name = "character_skin";
    skin.skeleton = int(node(kHips));
    for (std::uint32_t j = 0; j < kJointCount; ++j) {
        const JointDef& d = kJoints[j];
        AnimNode n;
        n.name = d.name;
        n.parent = d.parent < 0 ? 0 : int(node(std::uint32_t(d.parent)));
        n.rest.translation = d.parent < 0 ? d.world : d.world - kJoints[std::size_t(d.parent)].world;
        model.nodes.push_back(std::move(n));
        skin.joints.push_back(node(j));
        // Rest rotations are identity and the mesh node is at the origin: the rest world matrix
        // is a translation, its inverse the inverse bind matrix.
        skin.inverseBind.push_back(glm::mat4(glm::translate(glm::dmat4(1.0), -d.world)));
    }
    model.skins.push_back(std::move(skin));
    // Parents come before children in `nodes`, so breadth-first from the root (as the loader
    // orders) is a valid order; computed rather than assumed.
    model.order.push_back(0);
    for (std::size_t k = 0; k < model.order.size(); ++k)
        for (std::uint32_t i = 0; i < model.nodes.size(); ++i)
            if (model.nodes[i].parent == int(model.order[k])) model.order.push_back(i);

    AnimatedPrimitive prim;
    prim.name = "character#0";
    prim.node = 0;
    prim.skin = 0;
    addBody(prim);
    model.primitives.push_back(std::move(prim));

    model.animations.push_back(walkAnimation());
    model.animations.push_back(waveAnimation());
    groundWalk(model, 0);
    return model;
}

SubdivCage builtinFlagCage() {
    constexpr int nx = 8, ny = 5;
    SubdivCage cage;
    for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i)
            cage.points.emplace_back(kBuiltinFlagWidth * float(i) / nx, kBuiltinFlagBottom + kBuiltinFlagHeight * float(j) / ny, 0.0f);
    auto at = [](int i, int j) { return j * (nx + 1) + i; };
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            cage.faceVertexCounts.push_back(4);
            cage.faceVertexIndices.insert(cage.faceVertexIndices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    cage.scheme = SubdivScheme::CatmullClark;
    cage.boundary = SubdivBoundary::EdgeAndCorner;
    return cage;
}

void builtinFlagPoints(const SubdivCage& cage, double time, std::vector<glm::vec3>& out) {
    // The cycle's phase in [0, 1), taken first so large times keep their precision and the
    // motion repeats exactly with the period.
    const double cycles = time / kBuiltinFlagPeriod;
    const double tau = cycles - std::floor(cycles);
    out.resize(cage.points.size());
    for (std::size_t i = 0; i < cage.points.size(); ++i) {
        const glm::dvec3 p(cage.points[i]);
        const double u = std::clamp(p.x / kBuiltinFlagWidth, 0.0, 1.0);       // 0 at the pole
        const double v = std::clamp((p.y - kBuiltinFlagBottom) / kBuiltinFlagHeight, 0.0, 1.0);
        // About 1.25 wavelengths across the flag, running away from the pole, the top edge a little
        // ahead; the amplitude grows from 0 at the pole, where the cloth is held.
        const double phase = 2.0 * kPi * (1.25 * u - tau) + 0.6 * v;
        const double amp = 0.15 * u * (0.35 + 0.65 * u);
        const double dz = amp * std::sin(phase);
        const double dy = -0.02 * u * u * (1.0 + std::cos(phase));  // the free edge sags in the troughs
        out[i] = glm::vec3(p + glm::dvec3(0.0, dy, dz));
    }
}

}  // namespace bvx
