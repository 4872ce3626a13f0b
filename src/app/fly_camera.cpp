#include "app/fly_camera.h"

#include <algorithm>
#include <cmath>

namespace hybrid {

FlyCamera::FlyCamera(const Camera& camera) : camera_(camera) {
  glm::dvec3 f = glm::normalize(camera.target - camera.position);
  yaw_ = std::atan2(f.x, -f.z);
  pitch_ = std::asin(std::clamp(f.y, -1.0, 1.0));
  speed_ = std::max(1.0, glm::length(camera.target - camera.position));
  camera_.up = {0, 1, 0};
}

bool FlyCamera::update(GLFWwindow* window, double dt, bool keyboard, bool mouse) {
  bool moved = false;
  double x, y;
  glfwGetCursorPos(window, &x, &y);
  bool right = mouse && glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
  if (right && looking_ && (x != lastX_ || y != lastY_)) {
    yaw_ += (x - lastX_) * 0.004;
    pitch_ = std::clamp(pitch_ - (y - lastY_) * 0.004, -1.5, 1.5);
    moved = true;
  }
  looking_ = right;
  lastX_ = x, lastY_ = y;
  glm::dvec3 forward(std::sin(yaw_) * std::cos(pitch_), std::sin(pitch_), -std::cos(yaw_) * std::cos(pitch_));
  glm::dvec3 rightDir = glm::normalize(glm::cross(forward, glm::dvec3(0, 1, 0)));
  glm::dvec3 move(0);
  if (keyboard) {
    auto down = [&](int key) { return glfwGetKey(window, key) == GLFW_PRESS; };
    if (down(GLFW_KEY_W)) move += forward;
    if (down(GLFW_KEY_S)) move -= forward;
    if (down(GLFW_KEY_D)) move += rightDir;
    if (down(GLFW_KEY_A)) move -= rightDir;
    if (down(GLFW_KEY_E)) move.y += 1;
    if (down(GLFW_KEY_Q)) move.y -= 1;
    if (down(GLFW_KEY_LEFT_SHIFT)) move *= 4.0;
  }
  if (glm::length(move) > 0) {
    camera_.position += move * (speed_ * 0.5 * dt);
    moved = true;
  }
  camera_.target = camera_.position + forward;
  return moved;
}

}  // namespace hybrid
