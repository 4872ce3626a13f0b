#pragma once
// A frame of DESIGN.md: SDF pass, lighting, reflection resolve, tonemap; owns the targets, the
// uniform buffers and the scene pipelines, and swaps in new pipelines when a structural change has
// compiled (the old ones keep drawing meanwhile).
#include <future>
#include <memory>
#include <optional>

#include "core/image_io.h"
#include "gpu/timestamps.h"
#include "render/passes.h"
#include "scene/scene.h"

namespace hybrid {

struct FrameOutputs {
  Rgba8Image color;
  FloatImage depth;   // linear view depth along -Z, +inf where nothing was hit
  FloatImage layer;   // 0 sky, 1 mesh, 2 SDF, 3 splat
  FloatImage normal;  // 3 channels, world space
  FloatImage steps;   // primary-ray march steps
};

class Frame {
 public:
  static Expected<std::unique_ptr<Frame>> create(Context& ctx, VkExtent2D extent);
  ~Frame();

  // Blocking: compiles when the structure differs from what is loaded, then uploads the values.
  Status setScene(const Scene& scene);
  // Non-blocking: values upload at once when the structure is unchanged; otherwise a worker
  // compiles and the current pipelines keep drawing the last good scene.
  Status requestScene(const Scene& scene);
  // Swaps in finished pipelines; returns the error of a failed compile (once).
  std::optional<Error> poll();
  bool compiling() const { return pending_.valid(); }
  double lastCompileMs() const { return pipelines_ ? pipelines_->compileMs : 0; }

  // New targets at a new size; the pipelines do not depend on it and are kept.
  void resize(VkExtent2D extent);
  // Camera only: the frame uniforms, no program rebuild (the demo's fly camera, every frame).
  void setCamera(const Camera& camera);

  void record(VkCommandBuffer cmd);
  void renderOnce();  // record, submit, wait
  std::vector<std::pair<std::string, double>> passTimes() { return timestamps_.read(ctx_); }
  FrameOutputs readback();
  const Targets& targets() const { return targets_; }
  const Scene& scene() const { return scene_; }

 private:
  explicit Frame(Context& ctx) : ctx_(ctx) {}
  Status uploadValues(const Scene& scene);
  void adopt(std::unique_ptr<ScenePipelines> pipelines);
  void writeDescriptors();

  Context& ctx_;
  Targets targets_;
  PassResources passes_;
  Buffer frameUniforms_, sceneParams_;
  std::unique_ptr<ScenePipelines> pipelines_;
  std::future<Expected<std::unique_ptr<ScenePipelines>>> pending_;
  Scene pendingScene_;
  Scene scene_;
  Timestamps timestamps_;
};

}  // namespace hybrid
