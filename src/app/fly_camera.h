#pragma once
// A game-style fly camera: WASD to move, Q/E down and up, Shift faster, right mouse button to look.
#include <GLFW/glfw3.h>

#include "scene/scene.h"

namespace hybrid {

class FlyCamera {
 public:
  explicit FlyCamera(const Camera& camera);
  // Returns true when the camera moved. `keyboard`/`mouse`: false while the UI wants them.
  bool update(GLFWwindow* window, double dt, bool keyboard, bool mouse);
  const Camera& camera() const { return camera_; }

 private:
  Camera camera_;
  double yaw_ = 0, pitch_ = 0;  // radians; yaw 0 looks down -Z
  double lastX_ = 0, lastY_ = 0;
  bool looking_ = false;
  double speed_;
};

}  // namespace hybrid
