#pragma once
// A frame of DESIGN.md: SDF pass, lighting, reflection resolve, tonemap; owns the targets, the
// uniform buffers and the scene pipelines, and swaps in new pipelines when a structural change has
// compiled (the old ones keep drawing meanwhile).
#include <future>
#include <array>
#include <memory>
#include <optional>

#include "core/image_io.h"
#include "gpu/timestamps.h"
#include "assets/mesh_operands.h"
#include "compile/sdf_program.h"
#include "render/cloud_volumes.h"
#include "render/gpu_meshes.h"
#include "render/mesh_passes.h"
#include "render/passes.h"
#include "render/sky_texture.h"
#include "render/splat_edits.h"
#include "scene/scene.h"

namespace hybrid {

struct FrameOutputs {
  Rgba8Image color;
  FloatImage linear;  // 3 channels: the lit linear colour before tonemapping (error measures)
  FloatImage depth;   // linear view depth along -Z, +inf where nothing was hit
  FloatImage layer;   // 0 sky, 1 mesh, 2 SDF, 3 splat
  FloatImage normal;  // 3 channels, world space
  FloatImage steps;   // primary-ray march steps
  FloatImage evals;   // primitive (shape) evaluations of the SDF pass: march, normal, material
  FloatImage transmittance;  // what the primary ray sees through the clouds (1 where none)
  FloatImage cloudReads;     // the clouds pass's density lookups per pixel (0 where none)
  FloatImage cloudVoxelReads;  // of those and its light map lookups, the ones that read a grid's values
};

class Frame {
 public:
  static Expected<std::unique_ptr<Frame>> create(Context& ctx, VkExtent2D extent);
  ~Frame();

  // Blocking: compiles when needed, then uploads the values. `bake` (one-shot renders, benches)
  // compiles the values in as constants; otherwise the live variant reads them from a buffer.
  Status setScene(const Scene& scene, bool bake = true);
  // Non-blocking, for editing: values upload at once into the live variant; a structural change
  // compiles it on a worker while the current pipelines keep drawing the last good scene.
  Status requestScene(const Scene& scene);
  // Once edits have settled: compiles the baked variant of the current scene in the background
  // and draws with it when ready (until the next edit).
  void settle();
  // Swaps in finished pipelines; returns the error of a failed compile (once).
  std::optional<Error> poll();
  bool compiling() const { return pending_.has_value(); }
  bool drawingBaked() const { return bakedFresh_; }
  // The last requestScene moved only dynamic nodes (SdfNode::dynamic): edits have not resumed.
  bool lastRequestMovedOnlyDynamicNodes() const { return dynamicOnly_; }
  double lastCompileMs() const { return lastCompileMs_; }
  int gltfImports() const { return models_.imports(); }  // glTF files imported so far

  // New targets at a new size; the pipelines do not depend on it and are kept.
  void resize(VkExtent2D extent);
  // Camera only: the frame uniforms, no program rebuild (the demo's fly camera, every frame).
  void setCamera(const Camera& camera);

  void record(VkCommandBuffer cmd);
  void renderOnce();  // record, submit, wait
  std::vector<std::pair<std::string, double>> passTimes() { return timestamps_.read(ctx_); }
  // Each of the tiled lighting's variant draws timed apart too, within "lighting" (bench
  // --lighting-variants): a diagnostic, since the draws then do not overlap.
  void timeLightingVariants(bool on) { timeLightingVariants_ = on; }
  FrameOutputs readback();
  const Targets& targets() const { return targets_; }
  const Sampling& sampling() const { return sampling_; }
  const Scene& scene() const { return scene_; }
  const GpuMeshes* meshes() const { return meshes_.get(); }

  // The clouds' light maps built since the frame was made (a sun's or a cloud's turn builds them).
  int cloudLightMapsBuilt() const { return cloudLightMapsBuilt_; }
  int meshLightMapsBuilt() const { return meshLightMapsBuilt_; }  // (mesh.light_map) since the frame was made
  size_t meshLightMapBytes() const;  // what the meshes' light maps take on the GPU
  int cloudSkyMapsDrawn() const { return cloudSkyMapsDrawn_; }
  // The last frame's lighting tiles (after it finished) drawn with each variant of the lighting
  // shader (LIGHTING_VARIANT_* bits; lighting.tiles); all 0 when the lighting was not tiled.
  std::array<uint32_t, LIGHTING_VARIANTS> lightingTiles() const;
  // The last frame's resolve tiles (after it finished): those blurred and those not (lib/resolve.glsl);
  // both 0 when the resolve was not tiled.
  std::array<uint32_t, 2> resolveTiles() const;
  // The last frame's temporal tiles (after it finished) per list, TILES_* mode - 1: the sky's, then
  // the surfaces' by TILES_STILL_BIT and TILES_NO_MESH_BIT; all 0 when the pass took no tiles
  // (converged, or at render scale 1).
  std::array<uint32_t, TEMPORAL_TILE_LISTS> temporalTiles() const;
  // Splat mode: the points of the last sampling (after the frame that sampled them finished), how
  // many did not fit the budget, and how many samplings the frame has run.
  size_t splatPoints() const { return splat_ ? splat_->points() : 0; }
  size_t splatPointsDropped() const { return splat_ ? splat_->counters().droppedPoints : 0; }
  size_t splatCellsDropped() const { return splat_ ? splat_->counters().droppedCells : 0; }  // (a level's list full)
  int splatSamplings() const { return splatSamplings_; }
  // The cells the last sampling read, and the points it kept from the one before (an edit's
  // resampling reads only the cells near what it touched and keeps the other points).
  size_t splatSampledCells() const { return splat_ ? splat_->counters().sampledCells : 0; }
  size_t splatKeptPoints() const { return splat_ ? splat_->counters().keptPoints : 0; }
  // The point slots up to the last one used that hold no point (the splat reads them too).
  size_t splatEmptySlots() const { return splat_ ? splat_->emptySlots() : 0; }

 private:
  explicit Frame(Context& ctx) : ctx_(ctx) {}
  struct Pending {
    std::future<Expected<std::unique_ptr<ScenePipelines>>> result;
    Scene scene;
    bool baked;
    uint64_t edit;  // the edit it was started for: a baked build of an older edit is stale
    std::string key;
  };
  Status uploadValues(const Scene& scene, const SdfProgram& program, const GeneratedMap& map);
  void prepareSampling();
  void updateSampling();
  void finishFrame();
  VkPipeline temporalPipeline(int mode, bool surfaceDepth, int stride, int motion, int tiles);
  bool blends() const;  // the scene has alpha-blended meshes
  bool hasClouds() const;  // the scene has cloud volumes (the clouds pass runs)
  // The scene's sky is a cubemap (the static shaders' SKY_CUBE specialisation).
  bool cubeSky() const { return scene_.sky.type == Sky::Type::cubemap; }
  CloudsDispatch cloudsDispatch();  // this frame's clouds pass (and the next one's history)
  void prepareCloudPipelines();
  int cloudVariant() const {  // (PassResources' clouds pipelines)
    return (sampling_.cloudLightMap ? 1 : 0) + (scene_.settings.cloudLayout == "nanovdb" ? 2 : 0);
  }
  bool overHistory() const;
  void writeObjectMotion();  // below render scale 1, something draws over a copy of the history
  int meshInstanceCount() const;  // the lighting's mesh-field instances
  void sampledOutputs(FrameOutputs& out);
  void readTransmittance(FrameOutputs& out);
  Status prepareSky(const Scene& scene);
  Status prepareMeshes(const Scene& scene, const SdfProgram& program);
  Status prepareVolumes(const Scene& scene);
  void startBuild(const Scene& scene, SceneShaderSources sources, bool baked);
  void waitPending();
  void replace(std::unique_ptr<ScenePipelines>& slot, std::unique_ptr<ScenePipelines> pipelines);
  void writeDescriptors();
  glm::vec4 splatRoot() const;  // the sampler's root cell
  std::optional<VkRect2D> glassRect(VkExtent2D extent) const;  // the glass pass's pixels
  std::vector<glm::vec4> glassSpheres_;  // the transmissive top-level nodes' bounds (render-origin relative)
  Status modeSupported(const Scene& scene) const;
  bool upload(Buffer& buffer, const void* data, size_t bytes, VkFormat format);
  const ScenePipelines* active() const;

  Context& ctx_;
  Targets targets_;
  Targets sampled_;   // the sampled grid's, below render scale 1 (else 1x1, unused)
  History history_;   // below render scale 1: the output's last frames (else 1x1, unused)
  Sampling sampling_;
  gpu::FrameUniforms uniforms_{};  // written to frameUniforms_ when a frame is recorded
  Camera prevCamera_;              // the last recorded frame's
  bool historyValid_ = false;      // the history holds the last frame of this scene's structure
  bool valuesChanged_ = false;     // scene values changed since the last frame
  uint32_t epoch_ = 0;             // frames since the camera or a value last changed share it
  int framesInEpoch_ = 0;          // frames recorded in it: from stride^2 on, every pixel was shaded in it
  int historyMode_ = 0;            // HISTORY_*: this frame's variant of the temporal pass
  int motionMode_ = 0;             // MOTION_*: how it carries the objects that moved since the last frame
  uint64_t frameIndex_ = 0;        // sampled frames recorded: the phase
  int historyIndex_ = 0, lastWritten_ = 0;  // the history image this frame writes, and the last written
  glm::ivec2 phase_{0}, lastPhase_{0};     // this frame's phase of the sampled grid, and the last frame's
  PassResources passes_;
  Buffer frameUniforms_, sceneParams_;
  Buffer cullParams_, cullLists_;  // texel buffers: grid header + the parameters, and the grid's lists
  // Per-object motion: each object's world-from-local (the top-level SDF nodes, then the mesh
  // instances) now and when the last frame was recorded, and the texel buffer of their moves
  // (BINDING_OBJECT_MOTION).
  std::vector<glm::dmat4> rootWorld_, rootWorldLastFrame_;
  bool meshMoved_ = false;  // a mesh instance moved since the last frame (writeObjectMotion)
  SceneExtent sceneExtent_;  // where the map's surfaces can be (FrameUniforms.sceneSphere)
  Buffer objectMotion_;
  Buffer temporalTiles_;  // the temporal pass's two indirect dispatches and their tiles (render/targets.h)
  SkyTexture sky_;
  MeshPipelines meshPipelines_;
  std::unique_ptr<GpuMeshes> meshes_;
  EmptyMeshFields noMeshFields_;  // bound when the scene has no mesh fields
  ModelCache models_;              // the glTF files of the meshes and mesh shapes, imported once
  MeshOperandCache meshOperands_;  // the fields of the SDF tree's mesh shapes
  std::string meshKey_ = "\x01";  // none loaded yet
  std::string volumeKey_;         // the volumes last read (files and grids)
  int cloudLightMapsBuilt_ = 0, cloudSkyMapsDrawn_ = 0, meshLightMapsBuilt_ = 0;
  const Targets* tiledLighting_ = nullptr;  // the targets whose lighting the last frame tiled (none: null)
  const Targets* tiledResolve_ = nullptr;   // and whose resolve it tiled
  bool temporalTiled_ = false;  // the last frame's temporal pass sorted its tiles
  bool cloudReuse_ = false;          // this frame's clouds' grid takes the last one's as history
  glm::ivec4 cloudPreviousGrid_{0};  // the last frame's grid rectangle
  int cloudGridStride_ = 0, cloudGridIndex_ = 0;
  Image cloudSky_;  // the clouds seen from the camera (clouds.sky_map), always GENERAL
  // The camera position it was drawn from (none: to be drawn), its view of the clouds, and what it
  // shows (cloudSkyKey). It holds until the camera moves 3 % of the clouds' distance from
  // there (the lighting reads it with the parallax of that eye) or what it shows changes: it depends
  // on neither the view's direction nor the frame, nor on any node's move.
  std::optional<glm::dvec3> cloudSkyEye_;
  glm::dvec4 cloudSkyBounds_{0.0};
  double cloudSkyRadius_ = 0;
  std::string cloudSkyShows_;
  std::string cloudSkyKey() const;
  bool cloudSkyStale_ = true;  // this frame draws it
  std::unique_ptr<CloudVolumes> clouds_, noClouds_;
  // Splat mode's points (placeholders in march mode), kept until the camera or a value changes.
  std::unique_ptr<MeshPoints> meshPoints_;  // glTF point clouds (no points: placeholders to bind)
  bool meshPointsWarned_ = false;           // that this device cannot draw them
  std::unique_ptr<SplatPoints> splat_;
  bool splatStale_ = true;  // to be sampled afresh
  Camera splatCamera_;  // the camera they were sampled for
  glm::vec4 splatSampledRoot_{0.0f};  // and the root cell
  gpu::FrameUniforms splatUniforms_{};  // the uniforms of that camera
  SplatSource splatSource_;                  // the scene they were sampled from (its last values)
  SplatDirtyBoxes splatDirty_;  // edits since: the boxes to sample again
  void noteSplatEdit(const SdfProgram& program, const GeneratedMap& map);
  bool placeMeshPoints(const Scene& scene);
  int splatSamplings_ = 0;
  // The budget holds the view: a sampling whose points did not all fit makes the level of detail
  // coarser for the next (splat.lod times this), which follows at once (a frame with holes is
  // drawn again in renderOnce). Back to 1 when a value changes.
  float splatLodScale_ = 1;
  bool splatSampled_ = false;  // the last recorded frame sampled the points
  bool splatOverflowed();      // that sampling's points did not fit; coarsens the level of detail  // the scene's clouds (none: null), and an empty set to bind
  std::unique_ptr<ScenePipelines> live_, baked_;
  bool bakedFresh_ = false;  // baked_ holds the current values: draw with it
  std::optional<Pending> pending_;
  uint64_t edit_ = 0;
  std::string liveKey_;  // the live structure the current scene needs
  std::string staticKey_;     // and with it the values but the dynamic nodes' (requestScene)
  std::string shaderInputs_;  // what staticKey_'s text was made of (shaderInputsKey)
  bool dynamicOnly_ = false;  // the last request changed nothing else
  static std::string staticValuesKey(const std::string& liveKey, const SdfProgram& program);
  std::string shaderInputsKey(const Scene& scene, const SdfProgram& program, const GeneratedMap& map) const;
  double lastCompileMs_ = 0;
  bool timeLightingVariants_ = false;
  Scene scene_;
  Timestamps timestamps_;
};

}  // namespace hybrid
