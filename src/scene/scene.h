#pragma once
// The scene as plain data: loaded from and saved to JSON, never touches Vulkan.
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

#include "scene/sdf_node.h"
#include "scene/settings.h"

namespace hybrid {

struct Camera {
  glm::dvec3 position{0, 1.5, 6};  // double: positions far from the origin keep their precision
  glm::dvec3 target{0, 0.5, 0};
  glm::vec3 up{0, 1, 0};
  float fovYDeg = 50;
  float near = 0.05f;
  float far = 500;
};

struct Light {
  enum class Type { directional, point } type = Type::directional;
  glm::vec3 direction{-0.4f, -1, -0.3f};  // directional: the way the light travels
  glm::dvec3 position{0, 4, 0};            // point
  glm::vec3 color{1};
  float intensity = 3;
  float radius = 0.1f;  // point: emitter size, sets the penumbra
};

struct Sky {
  enum class Type { gradient, cubemap } type = Type::gradient;
  glm::vec3 zenith{0.2f, 0.4f, 0.8f};
  glm::vec3 horizon{0.8f, 0.9f, 1.0f};
  glm::vec3 ground{0.35f, 0.32f, 0.3f};
  std::string faces[6];  // cubemap: +x -x +y -y +z -z, resolved paths
  float intensity = 1;
};

struct Material {
  std::string name;
  glm::vec3 color{0.8f};
  float metallic = 0;
  float roughness = 0.5f;
  glm::vec3 emissive{0};
  // Glass: the share of light that passes through (refracted in, through the shape and out, for
  // SDF shapes), and the index of refraction.
  float transmission = 0;
  float ior = 1.5f;
};

struct MeshInstance {
  std::string file;  // resolved path
  glm::dvec3 position{0};
  glm::vec3 rotationDeg{0};
  float scale = 1;
};

// A cloud: a density grid of a .vdb file placed in the world (DESIGN.md's volumes keys). Its grid's
// own index-to-world transform comes first, then scale, rotation and position.
struct VolumeInstance {
  std::string file, grid;  // grid "": the file's only float grid
  glm::dvec3 position{0};
  glm::vec3 rotationDeg{0};
  float scale = 1;
  float density = 1;   // extinction per metre = density x the grid's value
  float albedo = 0.9f; // scattering / extinction
  float phaseG = 0.5f; // Henyey-Greenstein anisotropy of the forward lobe
};

// The game of `hybrid demo` (the scene key "game", src/game): a marble to roll from its start to
// the goal, past checkpoints (where a fall respawns it), lost below fall_y.
struct GameSpec {
  struct Sphere {
    glm::dvec3 position{0.0};
    float radius = 1;
  };
  glm::dvec3 marbleStart{0, 1, 0};
  float marbleRadius = 0.25f;
  int marbleMaterial = -1;  // into Scene::materials; -1: the game's own glass
  Sphere goal;
  std::vector<Sphere> checkpoints;
  double fallY = -10;
  float parTimeS = 0;  // the course's time to beat (0: none), shown beside the timer
};

struct Scene {
  std::string path;  // the file it came from ("" when built in code)
  Camera camera;
  std::vector<Light> lights;
  Sky sky;
  std::vector<Material> materials;  // [0] is the default material
  std::vector<SdfNode> sdf;         // a union at the top level
  std::vector<MeshInstance> meshes;
  std::vector<VolumeInstance> volumes;
  RenderSettings settings;
  std::optional<GameSpec> game;
};

}  // namespace hybrid
