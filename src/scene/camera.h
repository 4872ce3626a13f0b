#pragma once
// The camera conventions of DESIGN.md, in double precision: tests build their analytic references
// from these, and the GPU uniforms are filled from them.
#include <glm/glm.hpp>

#include "scene/scene.h"

namespace hybrid {

struct CameraBasis {
  glm::dvec3 position, right, up, forward;  // orthonormal; the camera looks along forward (-Z)
  double tanHalfFov, aspect, near, far;
};

CameraBasis cameraBasis(const Camera& camera, int width, int height);
// The origin the GPU's coordinates are relative to (positions reach it in double precision): the
// camera's position snapped to a 1 km grid, so float coordinates near the camera keep ~0.1 mm
// however far the scene is from the world origin, and the camera can move without re-uploading.
glm::dvec3 renderOrigin(const Camera& camera);
// Direction through pixel (i, j)'s centre with unit forward component (view depth = t along it).
glm::dvec3 pixelRay(const CameraBasis& basis, int i, int j, int width, int height);
// Reversed-Z projection for Vulkan (near -> 1, far -> 0, y down in NDC).
glm::dmat4 projectionReversedZ(const CameraBasis& basis);
// Camera-relative world -> view (rotation only; the translation is applied in camera-relative space).
glm::dmat4 viewRotation(const CameraBasis& basis);
// Reversed-Z depth of a point at view depth z (> 0 in front of the camera).
double depthOfViewDistance(const CameraBasis& basis, double z);

// The last frame's camera seen from this frame's: positions relative to `current`'s camera go to
// `previous`'s clip space (the reprojection of temporal reuse), composed in double precision.
glm::dmat4 previousViewProjection(const Camera& previous, const Camera& current, int width, int height);
bool sameCamera(const Camera& a, const Camera& b);
// Phase `i` (0 <= i < k*k) of a k x k block, k a power of two: the ordered-dither (Bayer) order,
// so that each frame's samples are spread as evenly as the frames before allow.
glm::ivec2 samplePhase(int i, int k);

}  // namespace hybrid
