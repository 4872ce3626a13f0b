#include "scene/camera.h"

#include <cmath>

namespace hybrid {

CameraBasis cameraBasis(const Camera& c, int width, int height) {
  CameraBasis b;
  b.position = glm::dvec3(c.position);
  b.forward = glm::normalize(glm::dvec3(c.target) - b.position);
  b.right = glm::normalize(glm::cross(b.forward, glm::dvec3(c.up)));
  b.up = glm::cross(b.right, b.forward);
  b.tanHalfFov = std::tan(glm::radians(double(c.fovYDeg)) * 0.5);
  b.aspect = double(width) / double(height);
  b.near = c.near;
  b.far = c.far;
  return b;
}

glm::dvec3 renderOrigin(const Camera& c) {
  const double cell = 1024;
  return glm::floor(c.position / cell + 0.5) * cell;
}

glm::dvec3 pixelRay(const CameraBasis& b, int i, int j, int width, int height) {
  double x = (2.0 * (i + 0.5) / width - 1.0) * b.aspect * b.tanHalfFov;
  double y = (1.0 - 2.0 * (j + 0.5) / height) * b.tanHalfFov;
  return x * b.right + y * b.up + b.forward;
}

glm::dmat4 projectionReversedZ(const CameraBasis& b) {
  double n = b.near, f = b.far;
  glm::dmat4 p(0.0);
  p[0][0] = 1.0 / (b.aspect * b.tanHalfFov);
  p[1][1] = -1.0 / b.tanHalfFov;  // Vulkan NDC y points down
  p[2][2] = n / (f - n);          // clip.z = n z / (f - n) + n f / (f - n), clip.w = -z
  p[3][2] = n * f / (f - n);
  p[2][3] = -1.0;
  return p;
}

glm::dmat4 viewRotation(const CameraBasis& b) {
  glm::dmat4 v(1.0);
  for (int k = 0; k < 3; ++k) {
    v[k][0] = b.right[k];
    v[k][1] = b.up[k];
    v[k][2] = -b.forward[k];
  }
  return v;
}

double depthOfViewDistance(const CameraBasis& b, double z) {
  return (b.near * b.far / (b.far - b.near) - b.near / (b.far - b.near) * z) / z;
}

glm::dmat4 previousViewProjection(const Camera& previous, const Camera& current, int width, int height) {
  CameraBasis b = cameraBasis(previous, width, height);
  glm::dmat4 move(1.0);
  move[3] = glm::dvec4(current.position - previous.position, 1.0);
  return projectionReversedZ(b) * viewRotation(b) * move;
}

bool sameCamera(const Camera& a, const Camera& b) {
  return a.position == b.position && a.target == b.target && a.up == b.up && a.fovYDeg == b.fovYDeg &&
         a.near == b.near && a.far == b.far;
}

glm::ivec2 samplePhase(int i, int k) {
  // The Bayer matrix's value at (x, y): M(2n) = [4M(n) 4M(n)+2; 4M(n)+3 4M(n)+1], so the
  // outermost 2x2 block is the fastest-changing digit.
  auto bayer = [](int x, int y, int k) {
    int v = 0, digit = 1;
    for (int size = k; size > 1; size /= 2, digit *= 4) {
      int h = size / 2, bx = x / h % 2, by = y / h % 2;
      v += digit * (bx == by ? (bx ? 1 : 0) : (bx ? 2 : 3));
      x %= h, y %= h;
    }
    return v;
  };
  for (int y = 0; y < k; ++y)
    for (int x = 0; x < k; ++x)
      if (bayer(x, y, k) == i) return {x, y};
  return {0, 0};
}

}  // namespace hybrid
