#pragma once
// An imported glTF model as the engine uses it: triangle lists with every attribute resolved
// (sparse, normalized, strided and interleaved data read; strips and fans expanded; normals and
// tangents computed where missing), PBR materials, decoded images, and the node hierarchy
// flattened into mesh instances with world matrices. Plain data, no Vulkan.
#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace hybrid {

struct TextureRef {
  int texture = -1;           // index into Model::textures, -1 = none
  int texCoord = 0;           // which UV set
  glm::mat3 transform{1.0f};  // KHR_texture_transform (uv' = transform * (uv, 1))
  float scale = 1;            // normal: scale; occlusion: strength
};

struct ModelMaterial {
  std::string name;
  glm::vec4 baseColor{1};
  float metallic = 1, roughness = 1;
  glm::vec3 emissive{0};  // factor times KHR_materials_emissive_strength
  TextureRef baseColorTexture, metallicRoughnessTexture, normalTexture, occlusionTexture, emissiveTexture;
  enum class Alpha { opaque, mask, blend } alpha = Alpha::opaque;
  float alphaCutoff = 0.5f;
  bool doubleSided = false;
};

struct ModelImage {
  std::string name;
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // 8-bit RGBA, as stored (base colour and emissive are sRGB)
};

struct ModelTexture {
  int image = -1;
  int magFilter = 0, minFilter = 0;  // glTF enums, 0 = unspecified
  int wrapS = 10497, wrapT = 10497;  // REPEAT
};

struct Primitive {
  std::string mode = "triangles";  // as the file has it (triangles, triangle_strip, ..., points)
  uint32_t fileVertices = 0;       // the POSITION accessor's count
  uint32_t fileIndices = 0;        // the index accessor's count, 0 when there is none
  int material = -1;
  std::vector<glm::vec3> positions, normals;
  std::vector<glm::vec4> tangents, colors;
  std::vector<glm::vec2> uv0, uv1;
  std::vector<uint32_t> indices;      // triangle list (empty for points and lines)
  std::vector<uint32_t> lineIndices;  // line list, of lines, line strips and line loops
  bool normalsComputed = false, tangentsComputed = false;
  // Points and lines without normals are drawn without lighting, as glTF asks: base colour plus
  // emissive (their normals are left 0, which the mesh passes take as the mark).
  bool unlit = false;
};

struct ModelMesh {
  std::string name;
  std::vector<Primitive> primitives;
};

struct ModelInstance {
  int mesh = -1;
  int node = -1;
  glm::mat4 world{1.0f};
};

struct ModelCamera {
  std::string name;
  bool perspective = true;
  float yfov = 0.8f, aspect = 0, znear = 0.1f, zfar = 0;  // zfar 0 = infinite
  glm::mat4 world{1.0f};
};

struct Model {
  std::string path;
  int nodes = 0;
  std::vector<ModelMesh> meshes;
  std::vector<ModelMaterial> materials;
  std::vector<ModelTexture> textures;
  std::vector<ModelImage> images;
  std::vector<ModelInstance> instances;  // of the default scene (or every root, when none is given)
  std::vector<ModelCamera> cameras;
  glm::vec3 boundsMin{0}, boundsMax{0};  // world space over the instances (local over meshes if none)
  std::vector<std::string> warnings;     // repaired problems, e.g. zero-length normals recomputed
};

}  // namespace hybrid
