// The only translation unit that includes tinygltf (its header is heavy).
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#include <tiny_gltf.h>

#include <stb/stb_image.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <set>

#include "assets/gltf_import.h"
#include "assets/mesh_processing.h"
#include "core/file_io.h"

namespace hybrid {

namespace {

struct Invalid {  // thrown inside the importer only
  std::string where, what;
};
[[noreturn]] void fail(const std::string& where, const std::string& what) { throw Invalid{where, what}; }
std::string at(const char* array, size_t i) { return std::string("/") + array + "/" + std::to_string(i); }

// Images decode through stb (libstb); KTX2 and WebP have no decoder here.
// `model`: the model being read, whose buffers and bufferViews are in place when its images are.
bool loadImage(tinygltf::Image* image, const int index, std::string* err, std::string*, int, int,
               const unsigned char* bytes, int size, void* model) {
  if (image->mimeType == "image/ktx2" || image->mimeType == "image/webp") {
    *err = "/images/" + std::to_string(index) + ": " + image->mimeType + " images are not supported (no decoder in this build)";
    return false;
  }
  // (tinygltf hands over an image's bufferView unchecked against its buffer: a fuzzed GLB's image
  // reached past it, and the decoder read beyond the heap block.)
  if (image->bufferView >= 0 && model) {
    const auto& m = *static_cast<const tinygltf::Model*>(model);
    const tinygltf::BufferView& v = m.bufferViews[size_t(image->bufferView)];
    const std::vector<unsigned char>& data = m.buffers[size_t(v.buffer)].data;
    if (v.byteOffset > data.size() || v.byteLength > data.size() - v.byteOffset) {
      *err = "/images/" + std::to_string(index) + ": its bufferView (bytes " + std::to_string(v.byteOffset) + " to " +
             std::to_string(v.byteOffset + v.byteLength) + ") reaches past its buffer of " + std::to_string(data.size()) + " bytes";
      return false;
    }
  }
  int w, h, n;
  unsigned char* data = stbi_load_from_memory(bytes, size, &w, &h, &n, 4);
  if (!data) {
    *err = "/images/" + std::to_string(index) + ": cannot decode image: " + stbi_failure_reason();
    return false;
  }
  image->width = w;
  image->height = h;
  image->component = 4;
  image->bits = 8;
  image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  image->image.assign(data, data + size_t(w) * h * 4);
  stbi_image_free(data);
  return true;
}

// External buffers and images: our reader, which refuses directories and unreadable files with a
// message instead of tinygltf's size -1 allocation.
bool readExternal(std::vector<unsigned char>* out, std::string* err, const std::string& path, void*) {
  auto bytes = readBinaryFile(path);
  if (!bytes) {
    *err += bytes.error().message();
    return false;
  }
  *out = std::move(*bytes);
  return true;
}

size_t componentSize(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT: case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_INT: case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
  }
}

int componentCount(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT2: return 4;
    case TINYGLTF_TYPE_MAT3: return 9;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
  }
}

// One component as a double; normalized integers map to [0, 1] or [-1, 1] (glTF 3.11).
double readComponent(const uint8_t* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, p, 4); return f; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? p[0] / 255.0 : p[0];
    case TINYGLTF_COMPONENT_TYPE_BYTE: { int8_t v = int8_t(p[0]); return normalized ? std::max(v / 127.0, -1.0) : v; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t v; std::memcpy(&v, p, 2); return normalized ? v / 65535.0 : v; }
    case TINYGLTF_COMPONENT_TYPE_SHORT: { int16_t v; std::memcpy(&v, p, 2); return normalized ? std::max(v / 32767.0, -1.0) : v; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t v; std::memcpy(&v, p, 4); return v; }
    default: return 0;
  }
}

class Importer {
 public:
  Importer(const tinygltf::Model& g, Model& m) : g_(g), m_(m) {}

  void run() {
    checkVersionAndExtensions();
    checkBuffersAndViews();
    for (size_t i = 0; i < g_.accessors.size(); ++i) checkAccessor(i);
    images();
    textures();
    materials();
    meshes();
    nodes();
    bounds();
  }

 private:
  const tinygltf::Model& g_;
  Model& m_;

  template <class T>
  void checkIndex(int index, const std::vector<T>& v, const std::string& where, const char* what) {
    if (index < 0 || size_t(index) >= v.size())
      fail(where, std::string("refers to ") + what + " " + std::to_string(index) + ", which does not exist (there are " +
                      std::to_string(v.size()) + ")");
  }

  void checkVersionAndExtensions() {
    const std::string& v = g_.asset.version;
    if (v.empty()) fail("/asset/version", "missing");
    if (v.rfind("2.", 0) != 0) {
      if (v.rfind("1.", 0) == 0 || v == "1") fail("/asset/version", "glTF 1.0 is not supported (version \"" + v + "\")");
      fail("/asset/version", "glTF version \"" + v + "\" is not supported (2.x is)");
    }
    static const std::set<std::string> supported = {"KHR_texture_transform", "KHR_materials_emissive_strength",
                                                     "KHR_mesh_quantization"};
    for (const std::string& e : g_.extensionsRequired) {
      if (e == "KHR_draco_mesh_compression")
        fail("/extensionsRequired", "Draco mesh compression (KHR_draco_mesh_compression) is not supported: this build has no Draco decoder");
      if (e == "KHR_texture_basisu") fail("/extensionsRequired", "KTX2/Basis textures (KHR_texture_basisu) are not supported");
      if (!supported.count(e)) fail("/extensionsRequired", "required extension " + e + " is not supported");
    }
  }

  void checkBuffersAndViews() {
    // An empty buffer is fine until a view reads from it.
    for (size_t i = 0; i < g_.bufferViews.size(); ++i) {
      const auto& v = g_.bufferViews[i];
      std::string w = at("bufferViews", i);
      checkIndex(v.buffer, g_.buffers, w + "/buffer", "buffer");
      uint64_t end = uint64_t(v.byteOffset) + uint64_t(v.byteLength);
      if (end > g_.buffers[v.buffer].data.size())
        fail(w, "reads bytes " + std::to_string(v.byteOffset) + ".." + std::to_string(end) + " of a buffer of " +
                    std::to_string(g_.buffers[v.buffer].data.size()) + " bytes");
      if (v.byteStride != 0 && (v.byteStride < 4 || v.byteStride > 252 || v.byteStride % 4 != 0))
        fail(w + "/byteStride", "must be a multiple of 4 in [4, 252]");
    }
  }

  // A view's bytes [offset, offset + need) must exist.
  void checkRange(int view, uint64_t offset, uint64_t need, const std::string& where) {
    checkIndex(view, g_.bufferViews, where + "/bufferView", "bufferView");
    if (offset + need > g_.bufferViews[view].byteLength)
      fail(where, "needs bytes up to " + std::to_string(offset + need) + " of a bufferView of " +
                      std::to_string(g_.bufferViews[view].byteLength));
  }

  void checkAccessor(size_t i) {
    const auto& a = g_.accessors[i];
    std::string w = at("accessors", i);
    size_t cs = componentSize(a.componentType);
    int cc = componentCount(a.type);
    if (!cs) fail(w + "/componentType", "invalid component type " + std::to_string(a.componentType));
    if (!cc) fail(w + "/type", "invalid type");
    if (a.count < 1) fail(w + "/count", "must be at least 1");
    if (a.count > (1u << 28)) fail(w + "/count", "too large (" + std::to_string(a.count) + ")");
    uint64_t elem = uint64_t(cs) * cc;
    if (a.bufferView >= 0) {
      checkIndex(a.bufferView, g_.bufferViews, w + "/bufferView", "bufferView");
      uint64_t stride = g_.bufferViews[a.bufferView].byteStride ? g_.bufferViews[a.bufferView].byteStride : elem;
      if (a.byteOffset % cs) fail(w + "/byteOffset", "is not a multiple of the component size");
      checkRange(a.bufferView, a.byteOffset, stride * (a.count - 1) + elem, w);
    }
    if (a.sparse.isSparse) {
      std::string s = w + "/sparse";
      if (a.sparse.count < 1 || size_t(a.sparse.count) > a.count) fail(s + "/count", "must be in [1, accessor count]");
      size_t ics = componentSize(a.sparse.indices.componentType);
      if (!ics || a.sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_BYTE ||
          a.sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_SHORT ||
          a.sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT)
        fail(s + "/indices/componentType", "must be an unsigned integer type");
      checkRange(a.sparse.indices.bufferView, uint64_t(a.sparse.indices.byteOffset), uint64_t(ics) * a.sparse.count, s + "/indices");
      checkRange(a.sparse.values.bufferView, uint64_t(a.sparse.values.byteOffset), elem * a.sparse.count, s + "/values");
    }
  }

  // Every element of accessor i as `cc` doubles, sparse substitution applied.
  std::vector<double> read(int index, const std::string& where, int wantComponents = 0) {
    checkIndex(index, g_.accessors, where, "accessor");
    const auto& a = g_.accessors[index];
    int cc = componentCount(a.type);
    if (wantComponents && cc != wantComponents)
      fail(where, "accessor " + std::to_string(index) + " has " + std::to_string(cc) + " components, " +
                      std::to_string(wantComponents) + " expected");
    size_t cs = componentSize(a.componentType);
    std::vector<double> out(a.count * cc, 0.0);
    auto element = [&](const uint8_t* base, size_t stride, size_t e, double* dst) {
      for (int c = 0; c < cc; ++c) dst[c] = readComponent(base + e * stride + c * cs, a.componentType, a.normalized);
    };
    if (a.bufferView >= 0) {
      const auto& v = g_.bufferViews[a.bufferView];
      const uint8_t* base = g_.buffers[v.buffer].data.data() + v.byteOffset + a.byteOffset;
      size_t stride = v.byteStride ? v.byteStride : cs * cc;
      for (size_t e = 0; e < a.count; ++e) element(base, stride, e, &out[e * cc]);
    }
    if (a.sparse.isSparse) {
      const auto& iv = g_.bufferViews[a.sparse.indices.bufferView];
      const auto& vv = g_.bufferViews[a.sparse.values.bufferView];
      const uint8_t* ib = g_.buffers[iv.buffer].data.data() + iv.byteOffset + a.sparse.indices.byteOffset;
      const uint8_t* vb = g_.buffers[vv.buffer].data.data() + vv.byteOffset + a.sparse.values.byteOffset;
      size_t ics = componentSize(a.sparse.indices.componentType);
      for (int s = 0; s < a.sparse.count; ++s) {
        double target = readComponent(ib + s * ics, a.sparse.indices.componentType, false);
        if (target >= double(a.count)) fail(where + "/sparse", "index " + std::to_string(uint64_t(target)) + " is out of range");
        element(vb, cs * cc, s, &out[size_t(target) * cc]);
      }
    }
    return out;
  }

  template <int N>
  std::vector<glm::vec<N, float>> readVec(int index, const std::string& where, bool requireFinite) {
    std::vector<double> raw = read(index, where, N);
    std::vector<glm::vec<N, float>> out(raw.size() / N);
    for (size_t e = 0; e < out.size(); ++e)
      for (int c = 0; c < N; ++c) {
        double v = raw[e * N + c];
        if (requireFinite && !std::isfinite(v)) fail(where, "element " + std::to_string(e) + " is not a finite number");
        out[e][c] = float(v);
      }
    return out;
  }

  void images() {
    for (size_t i = 0; i < g_.images.size(); ++i) {
      const auto& im = g_.images[i];
      if (im.image.empty() || im.width <= 0 || im.height <= 0) fail(at("images", i), "has no decoded pixels");
      m_.images.push_back({im.name, im.width, im.height, im.image});
    }
  }

  void textures() {
    for (size_t i = 0; i < g_.textures.size(); ++i) {
      const auto& t = g_.textures[i];
      std::string w = at("textures", i);
      ModelTexture mt;
      if (t.source < 0) fail(w, "has no image source this build can decode");
      checkIndex(t.source, g_.images, w + "/source", "image");
      mt.image = t.source;
      if (t.sampler >= 0) {
        checkIndex(t.sampler, g_.samplers, w + "/sampler", "sampler");
        const auto& s = g_.samplers[t.sampler];
        mt.magFilter = s.magFilter > 0 ? s.magFilter : 0;
        mt.minFilter = s.minFilter > 0 ? s.minFilter : 0;
        mt.wrapS = s.wrapS, mt.wrapT = s.wrapT;
      }
      m_.textures.push_back(mt);
    }
  }

  TextureRef textureRef(int index, int texCoord, const tinygltf::ExtensionMap& ext, const std::string& where, double scale) {
    TextureRef r;
    if (index < 0) return r;
    checkIndex(index, g_.textures, where + "/index", "texture");
    if (texCoord < 0 || texCoord > 1) fail(where + "/texCoord", "only TEXCOORD_0 and TEXCOORD_1 are supported");
    r.texture = index;
    r.texCoord = texCoord;
    r.scale = float(scale);
    auto it = ext.find("KHR_texture_transform");
    if (it != ext.end() && it->second.IsObject()) {
      const tinygltf::Value& t = it->second;
      glm::vec2 offset(0), scl(1);
      float rotation = 0;
      auto num = [](const tinygltf::Value& v) { return v.IsNumber() ? float(v.GetNumberAsDouble()) : 0.0f; };
      if (t.Has("offset") && t.Get("offset").ArrayLen() == 2) offset = {num(t.Get("offset").Get(0)), num(t.Get("offset").Get(1))};
      if (t.Has("scale") && t.Get("scale").ArrayLen() == 2) scl = {num(t.Get("scale").Get(0)), num(t.Get("scale").Get(1))};
      if (t.Has("rotation")) rotation = num(t.Get("rotation"));
      if (t.Has("texCoord") && t.Get("texCoord").IsInt()) r.texCoord = std::clamp(t.Get("texCoord").Get<int>(), 0, 1);
      // T * R * S, as the extension's specification composes them.
      glm::mat3 T(1, 0, 0, 0, 1, 0, offset.x, offset.y, 1);
      glm::mat3 R(std::cos(rotation), -std::sin(rotation), 0, std::sin(rotation), std::cos(rotation), 0, 0, 0, 1);
      glm::mat3 S(scl.x, 0, 0, 0, scl.y, 0, 0, 0, 1);
      r.transform = T * R * S;
    }
    return r;
  }

  void materials() {
    for (size_t i = 0; i < g_.materials.size(); ++i) {
      const auto& mat = g_.materials[i];
      std::string w = at("materials", i);
      ModelMaterial m;
      m.name = mat.name;
      const auto& pbr = mat.pbrMetallicRoughness;
      if (pbr.baseColorFactor.size() == 4)
        m.baseColor = {pbr.baseColorFactor[0], pbr.baseColorFactor[1], pbr.baseColorFactor[2], pbr.baseColorFactor[3]};
      m.metallic = float(pbr.metallicFactor);
      m.roughness = float(pbr.roughnessFactor);
      if (mat.emissiveFactor.size() == 3) m.emissive = {mat.emissiveFactor[0], mat.emissiveFactor[1], mat.emissiveFactor[2]};
      auto strength = mat.extensions.find("KHR_materials_emissive_strength");
      if (strength != mat.extensions.end() && strength->second.Has("emissiveStrength"))
        m.emissive *= float(strength->second.Get("emissiveStrength").GetNumberAsDouble());
      for (float v : {m.baseColor.x, m.baseColor.y, m.baseColor.z, m.baseColor.w, m.metallic, m.roughness, m.emissive.x,
                      m.emissive.y, m.emissive.z})
        if (!std::isfinite(v)) fail(w, "has a non-finite factor");
      m.baseColorTexture = textureRef(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                                      pbr.baseColorTexture.extensions, w + "/pbrMetallicRoughness/baseColorTexture", 1);
      m.metallicRoughnessTexture =
          textureRef(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
                     pbr.metallicRoughnessTexture.extensions, w + "/pbrMetallicRoughness/metallicRoughnessTexture", 1);
      m.normalTexture = textureRef(mat.normalTexture.index, mat.normalTexture.texCoord, mat.normalTexture.extensions,
                                   w + "/normalTexture", mat.normalTexture.scale);
      m.occlusionTexture = textureRef(mat.occlusionTexture.index, mat.occlusionTexture.texCoord,
                                      mat.occlusionTexture.extensions, w + "/occlusionTexture", mat.occlusionTexture.strength);
      m.emissiveTexture = textureRef(mat.emissiveTexture.index, mat.emissiveTexture.texCoord,
                                     mat.emissiveTexture.extensions, w + "/emissiveTexture", 1);
      if (mat.alphaMode == "MASK") m.alpha = ModelMaterial::Alpha::mask;
      else if (mat.alphaMode == "BLEND") m.alpha = ModelMaterial::Alpha::blend;
      else if (mat.alphaMode != "OPAQUE" && !mat.alphaMode.empty()) fail(w + "/alphaMode", "must be OPAQUE, MASK or BLEND");
      m.alphaCutoff = float(mat.alphaCutoff);
      m.doubleSided = mat.doubleSided;
      m_.materials.push_back(m);
    }
  }

  void meshes() {
    static const char* modes[] = {"points", "lines", "line_loop", "line_strip", "triangles", "triangle_strip", "triangle_fan"};
    for (size_t mi = 0; mi < g_.meshes.size(); ++mi) {
      const auto& mesh = g_.meshes[mi];
      ModelMesh out;
      out.name = mesh.name;
      for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
        const auto& prim = mesh.primitives[pi];
        std::string w = at("meshes", mi) + "/primitives/" + std::to_string(pi);
        Primitive p;
        int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
        if (mode > 6) fail(w + "/mode", "invalid primitive mode " + std::to_string(mode));
        p.mode = modes[mode];
        if (prim.material >= 0) checkIndex(prim.material, g_.materials, w + "/material", "material");
        p.material = prim.material;
        auto attr = [&](const char* name) {
          auto it = prim.attributes.find(name);
          return it == prim.attributes.end() ? -1 : it->second;
        };
        int position = attr("POSITION");
        if (position < 0) fail(w + "/attributes", "has no POSITION");
        std::string aw = w + "/attributes/";
        p.positions = readVec<3>(position, aw + "POSITION", true);
        size_t n = p.positions.size();
        p.fileVertices = uint32_t(n);
        auto sameCount = [&](size_t count, const char* name) {
          if (count != n) fail(aw + name, "has " + std::to_string(count) + " elements, POSITION has " + std::to_string(n));
        };
        if (attr("NORMAL") >= 0) p.normals = readVec<3>(attr("NORMAL"), aw + "NORMAL", false), sameCount(p.normals.size(), "NORMAL");
        if (attr("TANGENT") >= 0) p.tangents = readVec<4>(attr("TANGENT"), aw + "TANGENT", false), sameCount(p.tangents.size(), "TANGENT");
        if (attr("TEXCOORD_0") >= 0) p.uv0 = readVec<2>(attr("TEXCOORD_0"), aw + "TEXCOORD_0", false), sameCount(p.uv0.size(), "TEXCOORD_0");
        if (attr("TEXCOORD_1") >= 0) p.uv1 = readVec<2>(attr("TEXCOORD_1"), aw + "TEXCOORD_1", false), sameCount(p.uv1.size(), "TEXCOORD_1");
        if (int c = attr("COLOR_0"); c >= 0) {
          checkIndex(c, g_.accessors, aw + "COLOR_0", "accessor");
          if (g_.accessors[c].type == TINYGLTF_TYPE_VEC3) {
            for (glm::vec3 v : readVec<3>(c, aw + "COLOR_0", false)) p.colors.push_back(glm::vec4(v, 1));
          } else {
            p.colors = readVec<4>(c, aw + "COLOR_0", false);
          }
          sameCount(p.colors.size(), "COLOR_0");
        }
        // Morph targets in their rest pose: the mesh's default weights applied to positions.
        for (size_t t = 0; t < prim.targets.size() && t < mesh.weights.size(); ++t) {
          auto it = prim.targets[t].find("POSITION");
          if (it == prim.targets[t].end() || mesh.weights[t] == 0) continue;
          auto delta = readVec<3>(it->second, w + "/targets/" + std::to_string(t) + "/POSITION", true);
          sameCount(delta.size(), "POSITION (morph target)");
          for (size_t v = 0; v < n; ++v) p.positions[v] += float(mesh.weights[t]) * delta[v];
        }

        std::vector<uint32_t> idx;
        if (prim.indices >= 0) {
          checkIndex(prim.indices, g_.accessors, w + "/indices", "accessor");
          const auto& ia = g_.accessors[prim.indices];
          if (ia.type != TINYGLTF_TYPE_SCALAR ||
              (ia.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ia.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
               ia.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
            fail(w + "/indices", "must be a scalar accessor of unsigned bytes, shorts or ints");
          for (double v : read(prim.indices, w + "/indices", 1)) {
            if (v >= double(n)) fail(w + "/indices", "index " + std::to_string(uint64_t(v)) + " is out of range (" + std::to_string(n) + " vertices)");
            idx.push_back(uint32_t(v));
          }
          p.fileIndices = uint32_t(idx.size());
        } else {
          idx.resize(n);
          for (size_t v = 0; v < n; ++v) idx[v] = uint32_t(v);
        }
        if (mode == TINYGLTF_MODE_TRIANGLES) p.indices = std::vector<uint32_t>(idx.begin(), idx.end() - idx.size() % 3);
        else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) p.indices = stripToList(idx);
        else if (mode == TINYGLTF_MODE_TRIANGLE_FAN) p.indices = fanToList(idx);
        else if (mode == TINYGLTF_MODE_LINE) p.lineIndices = std::vector<uint32_t>(idx.begin(), idx.end() - idx.size() % 2);
        else if (mode == TINYGLTF_MODE_LINE_STRIP || mode == TINYGLTF_MODE_LINE_LOOP)
          p.lineIndices = stripToLines(idx, mode == TINYGLTF_MODE_LINE_LOOP);

        bool pointsOrLines = mode < TINYGLTF_MODE_TRIANGLES;
        if (p.normals.empty() && pointsOrLines) {
          p.normals.assign(n, glm::vec3(0));
          p.unlit = true;
        } else if (p.normals.empty()) {
          computeNormals(p, false);
          p.normalsComputed = true;
        } else if (size_t bad = computeNormals(p, true)) {
          m_.warnings.push_back(w + "/attributes/NORMAL: " + std::to_string(bad) + " zero-length or non-finite normals recomputed");
        }
        bool normalMapped = p.material >= 0 && m_.materials[p.material].normalTexture.texture >= 0;
        if (p.tangents.empty() && normalMapped) computeTangents(p);
        out.primitives.push_back(std::move(p));
      }
      m_.meshes.push_back(std::move(out));
    }
  }

  glm::mat4 localMatrix(const tinygltf::Node& node, const std::string& w) {
    if (node.matrix.size() == 16) {
      glm::mat4 m;
      for (int i = 0; i < 16; ++i) {
        if (!std::isfinite(node.matrix[i])) fail(w + "/matrix", "is not finite");
        m[i / 4][i % 4] = float(node.matrix[i]);  // column-major, as glTF stores it
      }
      return m;
    }
    glm::vec3 t(0), s(1);
    glm::quat r(1, 0, 0, 0);
    for (double v : node.translation) if (!std::isfinite(v)) fail(w + "/translation", "is not finite");
    for (double v : node.rotation) if (!std::isfinite(v)) fail(w + "/rotation", "is not finite");
    for (double v : node.scale) if (!std::isfinite(v)) fail(w + "/scale", "is not finite");
    if (node.translation.size() == 3) t = {node.translation[0], node.translation[1], node.translation[2]};
    if (node.rotation.size() == 4) {
      r = glm::quat(float(node.rotation[3]), float(node.rotation[0]), float(node.rotation[1]), float(node.rotation[2]));
      if (glm::length(r) < 1e-6f) fail(w + "/rotation", "is not a unit quaternion");
      r = glm::normalize(r);
    }
    if (node.scale.size() == 3) s = {node.scale[0], node.scale[1], node.scale[2]};
    return glm::translate(glm::mat4(1), t) * glm::mat4_cast(r) * glm::scale(glm::mat4(1), s);
  }

  void nodes() {
    m_.nodes = int(g_.nodes.size());
    std::vector<int> parent(g_.nodes.size(), -1);
    for (size_t i = 0; i < g_.nodes.size(); ++i) {
      const auto& node = g_.nodes[i];
      std::string w = at("nodes", i);
      if (node.mesh >= 0) checkIndex(node.mesh, g_.meshes, w + "/mesh", "mesh");
      if (node.camera >= 0) checkIndex(node.camera, g_.cameras, w + "/camera", "camera");
      if (node.skin >= 0) checkIndex(node.skin, g_.skins, w + "/skin", "skin");
      for (size_t c = 0; c < node.children.size(); ++c) {
        int child = node.children[c];
        checkIndex(child, g_.nodes, w + "/children/" + std::to_string(c), "node");
        if (child == int(i)) fail(w + "/children/" + std::to_string(c), "a node cannot be its own child");
        if (parent[child] >= 0) fail(at("nodes", child), "has two parents (" + std::to_string(parent[child]) + " and " + std::to_string(i) + ")");
        parent[child] = int(i);
      }
    }
    // With one parent each, a cycle is a loop of parents: walk up from every node.
    for (size_t i = 0; i < g_.nodes.size(); ++i) {
      size_t steps = 0;
      for (int p = parent[i]; p >= 0; p = parent[p])
        if (++steps > g_.nodes.size()) fail(at("nodes", i), "is part of a cycle in the node hierarchy");
    }
    std::vector<int> roots;
    int sceneIndex = g_.defaultScene >= 0 ? g_.defaultScene : (g_.scenes.empty() ? -1 : 0);
    if (sceneIndex >= 0) {
      checkIndex(sceneIndex, g_.scenes, "/scene", "scene");
      const auto& sc = g_.scenes[sceneIndex];
      for (size_t k = 0; k < sc.nodes.size(); ++k) {
        checkIndex(sc.nodes[k], g_.nodes, at("scenes", sceneIndex) + "/nodes/" + std::to_string(k), "node");
        roots.push_back(sc.nodes[k]);
      }
    } else {
      for (size_t i = 0; i < g_.nodes.size(); ++i)
        if (parent[i] < 0) roots.push_back(int(i));
    }
    std::function<void(int, const glm::mat4&)> walk = [&](int i, const glm::mat4& up) {
      const auto& node = g_.nodes[i];
      glm::mat4 world = up * localMatrix(node, at("nodes", i));
      if (node.mesh >= 0) m_.instances.push_back({node.mesh, i, world});
      if (node.camera >= 0) camera(node.camera, world);
      for (int c : node.children) walk(c, world);
    };
    for (int r : roots) walk(r, glm::mat4(1));
  }

  void camera(int index, const glm::mat4& world) {
    const auto& c = g_.cameras[index];
    ModelCamera mc;
    mc.name = c.name;
    mc.world = world;
    if (c.type == "orthographic") {
      mc.perspective = false;
      mc.znear = float(c.orthographic.znear), mc.zfar = float(c.orthographic.zfar);
    } else {
      mc.yfov = float(c.perspective.yfov), mc.aspect = float(c.perspective.aspectRatio);
      mc.znear = float(c.perspective.znear), mc.zfar = float(c.perspective.zfar);
      if (!(mc.yfov > 0 && mc.yfov < 3.14159f)) fail(at("cameras", index) + "/perspective/yfov", "must be in (0, pi)");
      if (!(mc.znear > 0)) fail(at("cameras", index) + "/perspective/znear", "must be positive");
    }
    m_.cameras.push_back(mc);
  }

  void bounds() {
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    auto add = [&](const Primitive& p, const glm::mat4& m) {
      for (const glm::vec3& v : p.positions) {
        glm::vec3 w = glm::vec3(m * glm::vec4(v, 1));
        lo = glm::min(lo, w), hi = glm::max(hi, w);
      }
    };
    if (!m_.instances.empty()) {
      for (const ModelInstance& inst : m_.instances)
        for (const Primitive& p : m_.meshes[inst.mesh].primitives) add(p, inst.world);
    } else {
      for (const ModelMesh& mesh : m_.meshes)
        for (const Primitive& p : mesh.primitives) add(p, glm::mat4(1));
    }
    if (lo.x <= hi.x) m_.boundsMin = lo, m_.boundsMax = hi;
  }
};

Expected<Model> finish(bool ok, tinygltf::Model& g, const std::string& err, const std::string& name) {
  if (!ok || !err.empty()) {
    std::string what = err.empty() ? "tinygltf could not parse the file" : err;
    while (!what.empty() && (what.back() == '\n' || what.back() == ' ')) what.pop_back();
    for (char& c : what) if (c == '\n') c = ' ';
    if (what.rfind("[json.exception.", 0) == 0 && what.find("] ") != std::string::npos)
      what = "invalid JSON: " + what.substr(what.find("] ") + 2);
    if (what.rfind("/images/", 0) == 0) {  // our image loader's own message, already with its path
      size_t colon = what.find(": ");
      return Error{name, what.substr(0, colon), what.substr(colon + 2)};
    }
    return Error{name, "", what};
  }
  Model model;
  model.path = name;
  try {
    Importer(g, model).run();
  } catch (const Invalid& e) {
    return Error{name, e.where, e.what};
  } catch (const std::exception& e) {
    return Error{name, "", std::string("cannot import: ") + e.what()};
  }
  return model;
}

bool isGlb(const uint8_t* data, size_t size) { return size >= 4 && std::memcmp(data, "glTF", 4) == 0; }

uint32_t le32(const uint8_t* p) { return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24; }
void put32(std::vector<uint8_t>& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(uint8_t(v >> (8 * i)));
}

// A pass over the JSON before tinygltf: the version and required extensions get clear errors
// first, and what is drawn in its rest pose (animations, skins) is removed, since tinygltf 2.7
// refuses some valid files over them (an old channel target, a skin without inverseBindMatrices).
// Files whose JSON or container does not parse go to tinygltf as they are, for its message.
struct Prepared {
  std::vector<uint8_t> bytes;
  std::vector<std::string> warnings;
};

Expected<Prepared> prepare(const uint8_t* data, size_t size, const std::string& name) {
  Prepared out{std::vector<uint8_t>(data, data + size), {}};
  size_t jsonOffset = 0, jsonLength = size;
  bool glb = isGlb(data, size);
  if (glb) {
    if (size < 20) return out;
    uint32_t version = le32(data + 4);
    if (version == 1) return Error{name, "", "glTF 1.0 is not supported (binary glTF version 1)"};
    jsonLength = le32(data + 12);
    if (le32(data + 16) != 0x4E4F534A || jsonLength > size - 20) return out;  // "JSON"
    jsonOffset = 20;
    // The binary chunk must lie inside the file: tinygltf 2.7 copies a buffer's bytes from it
    // without checking (a heap overflow, found by fuzz_gltf).
    size_t binOffset = 20 + size_t(jsonLength);
    if (size - binOffset >= 8) {
      uint64_t binLength = le32(data + binOffset);
      if (binOffset + 8 + binLength > size)
        return Error{name, "", "the binary chunk (" + std::to_string(binLength) + " bytes) runs past the end of the file (" +
                                   std::to_string(size) + " bytes)"};
    }
  }
  auto j = nlohmann::json::parse(data + jsonOffset, data + jsonOffset + jsonLength, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return out;
  auto asset = j.find("asset");
  if (asset != j.end() && asset->is_object()) {
    auto v = asset->find("version");
    if (v != asset->end() && v->is_string()) {
      std::string version = *v;
      if (version.rfind("1.", 0) == 0) return Error{name, "/asset/version", "glTF 1.0 is not supported (version \"" + version + "\")"};
    }
  }
  auto required = j.find("extensionsRequired");
  if (required != j.end() && required->is_array())
    for (const auto& e : *required)
      if (e == "KHR_draco_mesh_compression")
        return Error{name, "/extensionsRequired",
                     "Draco mesh compression (KHR_draco_mesh_compression) is not supported: this build has no Draco decoder"};
  bool changed = false;
  if (j.contains("animations")) {
    j.erase("animations");
    out.warnings.push_back("/animations: not played; the model is shown in its rest pose");
    changed = true;
  }
  if (j.contains("skins")) {
    j.erase("skins");
    auto nodes = j.find("nodes");
    if (nodes != j.end() && nodes->is_array())
      for (auto& n : *nodes)
        if (n.is_object()) n.erase("skin");
    out.warnings.push_back("/skins: not applied; skinned meshes are shown in their rest pose");
    changed = true;
  }
  if (!changed) return out;
  std::string text = j.dump();
  if (!glb) {
    out.bytes.assign(text.begin(), text.end());
    return out;
  }
  while (text.size() % 4) text += ' ';  // chunks are 4-byte aligned, JSON padded with spaces
  std::vector<uint8_t> rebuilt(data, data + 8);
  size_t rest = 20 + size_t(jsonLength);
  rest += (4 - rest % 4) % 4;
  rest = std::min(rest, size);
  put32(rebuilt, uint32_t(12 + 8 + text.size() + (size - rest)));
  put32(rebuilt, uint32_t(text.size()));
  put32(rebuilt, 0x4E4F534A);
  rebuilt.insert(rebuilt.end(), text.begin(), text.end());
  rebuilt.insert(rebuilt.end(), data + rest, data + size);
  out.bytes = std::move(rebuilt);
  return out;
}

}  // namespace

Expected<Model> importGltfFromMemory(const uint8_t* data, size_t size, const std::string& name, const std::string& baseDir) {
  if (size > 0xffffffffu) return Error{name, "", "file too large"};
  auto prepared = prepare(data, size, name);
  if (!prepared) return prepared.error();
  const std::vector<uint8_t>& bytes = prepared->bytes;
  tinygltf::TinyGLTF loader;
  tinygltf::Model g;
  loader.SetImageLoader(loadImage, &g);
  loader.SetStoreOriginalJSONForExtrasAndExtensions(false);
  loader.SetFsCallbacks({tinygltf::FileExists, tinygltf::ExpandFilePath, readExternal, tinygltf::WriteWholeFile, nullptr});
  std::string err, warn;
  bool ok = false;
  try {  // tinygltf throws (std::bad_alloc, nlohmann exceptions) on some malformed files
    if (isGlb(bytes.data(), bytes.size()))
      ok = loader.LoadBinaryFromMemory(&g, &err, &warn, bytes.data(), unsigned(bytes.size()), baseDir);
    else
      ok = loader.LoadASCIIFromString(&g, &err, &warn, reinterpret_cast<const char*>(bytes.data()), unsigned(bytes.size()), baseDir);
  } catch (const std::exception& e) {
    return Error{name, "", std::string("cannot parse: ") + e.what()};
  }
  auto model = finish(ok, g, err, name);
  if (model) model->warnings.insert(model->warnings.begin(), prepared->warnings.begin(), prepared->warnings.end());
  return model;
}

Expected<Model> importGltf(const std::string& path) {
  auto bytes = readBinaryFile(path);
  if (!bytes) return bytes.error();
  std::string dir = std::filesystem::path(path).parent_path().string();
  return importGltfFromMemory(bytes->data(), bytes->size(), path, dir.empty() ? "." : dir);
}

}  // namespace hybrid
