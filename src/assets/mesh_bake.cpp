// OpenVDB's mesh-to-volume headers are heavy: this is the only file that includes them.
#include "assets/mesh_bake.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>

#include "core/file_io.h"
#include "core/hash.h"

namespace hybrid {
namespace {

constexpr uint64_t kBakeVersion = 3;  // bump when the bake's output changes

// Reports OpenVDB's progress checks as a fraction (it asks now and then, from its worker threads,
// with no percentage: the fraction only creeps towards 1).
struct Progress : openvdb::util::NullInterrupter {
  const std::function<void(float)>* report = nullptr;
  std::atomic<int> calls{0};
  std::mutex lock;
  bool wasInterrupted(int percent = -1) override {
    int n = ++calls;
    if (*report && n % 64 == 0) {
      std::lock_guard<std::mutex> hold(lock);
      (*report)(percent >= 0 ? percent / 100.0f : 1.0f - 1.0f / (1.0f + 0.002f * float(n)));
    }
    return false;
  }
};

bool isClosed(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices) {
  std::map<std::tuple<float, float, float>, uint32_t> weld;
  std::vector<uint32_t> id(positions.size());
  for (size_t i = 0; i < positions.size(); ++i)
    id[i] = weld.emplace(std::make_tuple(positions[i].x, positions[i].y, positions[i].z), uint32_t(weld.size())).first->second;
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (size_t t = 0; t + 2 < indices.size(); t += 3)
    for (int e = 0; e < 3; ++e) {
      uint32_t a = id[indices[t + e]], b = id[indices[t + (e + 1) % 3]];
      if (a != b) ++edges[{std::min(a, b), std::max(a, b)}];
    }
  if (edges.empty()) return false;
  for (auto& [edge, count] : edges)
    if (count != 2) return false;
  return true;
}

}  // namespace

Expected<MeshSdf> bakeMeshSdf(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices,
                              const MeshSdfSettings& settings, const std::function<void(float)>& progress) {
  auto start = std::chrono::steady_clock::now();
  if (indices.size() < 3 || indices.size() % 3) return Error{"", "", "a mesh distance field needs triangles"};
  for (uint32_t i : indices)
    if (i >= positions.size()) return Error{"", "", "triangle index out of range"};
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  for (uint32_t i : indices) lo = glm::min(lo, positions[i]), hi = glm::max(hi, positions[i]);
  float extent = glm::max(hi.x - lo.x, glm::max(hi.y - lo.y, hi.z - lo.z));
  if (!(extent > 0) || !std::isfinite(extent)) return Error{"", "", "the mesh has no extent (or non-finite positions)"};
  if (settings.resolution < 4 || settings.resolution > 2048) return Error{"", "", "resolution must be in [4, 2048]"};
  static std::once_flag registered;
  std::call_once(registered, [] { openvdb::initialize(); });

  MeshSdf out;
  out.triangles = indices.size() / 3;
  out.closed = isClosed(positions, indices);
  float voxel = extent / float(settings.resolution);
  openvdb::math::Transform::Ptr xform = openvdb::math::Transform::createLinearTransform(voxel);
  // The adapter takes index-space points (voxel centres at integers).
  std::vector<openvdb::Vec3s> points(positions.size());
  for (size_t i = 0; i < positions.size(); ++i)
    points[i] = openvdb::Vec3s(positions[i].x / voxel, positions[i].y / voxel, positions[i].z / voxel);
  std::vector<openvdb::Vec3I> triangles(out.triangles);
  for (size_t t = 0; t < out.triangles; ++t) triangles[t] = openvdb::Vec3I(indices[3 * t], indices[3 * t + 1], indices[3 * t + 2]);
  openvdb::tools::QuadAndTriangleDataAdapter<openvdb::Vec3s, openvdb::Vec3I> mesh(points, triangles);
  float inner = settings.bandVoxels;
  float outer = std::max(settings.bandVoxels, settings.outerBandFraction * float(settings.resolution));
  Progress interrupter;
  interrupter.report = &progress;
  openvdb::FloatGrid::Ptr grid;
  float shell = 0;
  try {
    if (out.closed) {
      grid = openvdb::tools::meshToVolume<openvdb::FloatGrid>(interrupter, mesh, *xform, outer, inner);
    } else {
      shell = 0.5f * voxel;
      grid = openvdb::tools::meshToVolume<openvdb::FloatGrid>(interrupter, mesh, *xform, outer + 0.5f, outer + 0.5f,
                                                              openvdb::tools::UNSIGNED_DISTANCE_FIELD);
      inner = outer;  // no inside
    }
  } catch (const std::exception& e) {
    return Error{"", "", std::string("OpenVDB could not bake it: ") + e.what()};
  }
  std::vector<glm::ivec3> origins;
  for (auto leaf = grid->tree().cbeginLeaf(); leaf; ++leaf) {
    openvdb::Coord o = leaf->origin();
    origins.emplace_back(o.x(), o.y(), o.z());
  }
  openvdb::FloatGrid::ConstAccessor access = grid->getConstAccessor();
  out.volume = packBricks(
      origins, [&](glm::ivec3 c) { return access.getValue(openvdb::Coord(c.x, c.y, c.z)) - shell; }, voxel,
      outer * voxel, inner * voxel);
  if (progress) progress(1.0f);
  out.bakeMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

Expected<MeshSdf> bakeMeshSdfCached(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices,
                                    const MeshSdfSettings& settings, const std::string& cacheDir,
                                    const std::function<void(float)>& progress) {
  if (cacheDir.empty()) return bakeMeshSdf(positions, indices, settings, progress);
  uint64_t key = hash64(std::string_view(reinterpret_cast<const char*>(positions.data()), positions.size() * sizeof(glm::vec3)));
  key = hash64(std::string_view(reinterpret_cast<const char*>(indices.data()), indices.size() * 4), key);
  std::string config = std::to_string(settings.resolution) + "/" + std::to_string(settings.bandVoxels) + "/" +
                       std::to_string(settings.outerBandFraction) + "/" + std::to_string(kBakeVersion);
  key = hash64(config, key);
  char name[64];
  std::snprintf(name, sizeof name, "mesh-sdf-%016llx.bin", (unsigned long long)key);
  std::string path = (std::filesystem::path(cacheDir) / name).string();
  if (auto bytes = readTextFile(path)) {
    // First byte: closed; then the triangle count; then the volume.
    if (bytes->size() > 9) {
      auto volume = deserializeBrickVolume(bytes->substr(9), path);
      if (volume) {
        MeshSdf out;
        out.closed = (*bytes)[0] != 0;
        std::memcpy(&out.triangles, bytes->data() + 1, 8);
        out.volume = std::move(*volume);
        out.fromCache = true;
        if (out.triangles == indices.size() / 3) return out;
      }
    }
  }
  auto baked = bakeMeshSdf(positions, indices, settings, progress);
  if (!baked) return baked;
  std::error_code ec;
  std::filesystem::create_directories(cacheDir, ec);
  std::string bytes(1, char(baked->closed));
  uint64_t triangles = baked->triangles;
  bytes.append(reinterpret_cast<const char*>(&triangles), 8);
  bytes += serializeBrickVolume(baked->volume);
  writeFileAtomic(path, bytes.data(), bytes.size());  // a cache that cannot be written only costs a bake
  return baked;
}

void solidTriangles(const Model& model, int mesh, std::vector<glm::vec3>& positions, std::vector<uint32_t>& indices) {
  for (const Primitive& p : model.meshes[mesh].primitives) {
    if (p.material >= 0 && model.materials[p.material].alpha != ModelMaterial::Alpha::opaque) continue;
    uint32_t base = uint32_t(positions.size());
    positions.insert(positions.end(), p.positions.begin(), p.positions.end());
    for (uint32_t k : p.indices) indices.push_back(base + k);
  }
}

std::string defaultCacheDir() {
  if (const char* d = std::getenv("HYBRID_CACHE_DIR")) return d;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/hybrid";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/hybrid";
  return "";
}

}  // namespace hybrid
