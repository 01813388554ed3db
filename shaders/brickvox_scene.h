// brickvox_scene.h — what DynamicScene's Vulkan path (lib/src/scene/scene_vulkan.cpp) and its
// deformation shaders (deform.comp, assemble.comp) share: the per-frame job tables. Each frame's
// skinning and instancing are one dispatch each, whatever the number of instances: a thread finds
// its job by binary search over the jobs' `first` thread.
// C++: #include "brickvox_scene.h" (namespace bvx::layout). GLSL: after brickvox_layout.h.
#ifndef BRICKVOX_SCENE_H
#define BRICKVOX_SCENE_H

#include "brickvox_layout.h"

#ifdef __cplusplus
#include <glm/vec4.hpp>
namespace bvx::layout {
using vec4 = glm::vec4;
#endif

// One skinned instance to deform: bind-pose vertices bindBase.. (with their joints and weights at
// the same index) through its joint matrices matrixBase.. into skinned positions outBase..
struct DeformJob {
    uint bindBase;
    uint vertexCount;
    uint matrixBase;
    uint outBase;
    uint first;  // its first thread: the vertices of the jobs before it
    uint pad0, pad1, pad2;
};

// One instance to assemble: triCount triangles over indices indexBase.. into points pointBase..
// (of the skinned positions when skinned != 0, else of the mesh points: static positions or
// refined subdivision points), through the affine transform `row`, into the build's input
// records firstTri...
struct AssembleJob {
    vec4 row0, row1, row2;  // rows of the transform
    uint firstTri;
    uint triCount;
    uint meshId;
    uint instanceId;
    uint pointBase;
    uint indexBase;
    uint skinned;
    uint first;  // its first thread: the triangles of the jobs before it
};

// Push constants of both passes.
struct ScenePush {
    uint jobCount;
    uint threads;  // total over the jobs
};

#ifdef __cplusplus
static_assert(sizeof(DeformJob) == 32 && sizeof(AssembleJob) == 80 && sizeof(ScenePush) == 8);
}  // namespace bvx::layout
#endif
#endif
