#include "assets/mesh_processing.h"

#include <cmath>

namespace hybrid {

std::vector<uint32_t> stripToList(const std::vector<uint32_t>& s) {
  std::vector<uint32_t> out;
  for (size_t i = 2; i < s.size(); ++i) {
    if (i % 2 == 0) out.insert(out.end(), {s[i - 2], s[i - 1], s[i]});
    else out.insert(out.end(), {s[i - 1], s[i - 2], s[i]});  // keep the winding
  }
  return out;
}

std::vector<uint32_t> fanToList(const std::vector<uint32_t>& f) {
  std::vector<uint32_t> out;
  for (size_t i = 2; i < f.size(); ++i) out.insert(out.end(), {f[i - 1], f[i], f[0]});
  return out;
}

std::vector<uint32_t> stripToLines(const std::vector<uint32_t>& s, bool loop) {
  std::vector<uint32_t> out;
  for (size_t i = 1; i < s.size(); ++i) out.insert(out.end(), {s[i - 1], s[i]});
  if (loop && s.size() > 2) out.insert(out.end(), {s.back(), s.front()});
  return out;
}

static bool usable(const glm::vec3& n) {
  return std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z) && glm::dot(n, n) > 1e-12f;
}

size_t computeNormals(Primitive& p, bool onlyInvalid) {
  std::vector<glm::vec3> sum(p.positions.size(), glm::vec3(0));
  for (size_t i = 0; i + 2 < p.indices.size(); i += 3) {
    uint32_t a = p.indices[i], b = p.indices[i + 1], c = p.indices[i + 2];
    glm::vec3 n = glm::cross(p.positions[b] - p.positions[a], p.positions[c] - p.positions[a]);  // area-weighted
    sum[a] += n, sum[b] += n, sum[c] += n;
  }
  if (p.normals.size() != p.positions.size()) p.normals.assign(p.positions.size(), glm::vec3(0));
  size_t written = 0;
  for (size_t v = 0; v < p.positions.size(); ++v) {
    if (onlyInvalid && usable(p.normals[v])) {
      p.normals[v] = glm::normalize(p.normals[v]);
      continue;
    }
    p.normals[v] = usable(sum[v]) ? glm::normalize(sum[v]) : glm::vec3(0, 0, 1);
    ++written;
  }
  return written;
}

void computeTangents(Primitive& p) {
  size_t n = p.positions.size();
  std::vector<glm::vec3> tan(n, glm::vec3(0)), bit(n, glm::vec3(0));
  const std::vector<glm::vec2>& uv = p.uv0;
  for (size_t i = 0; i + 2 < p.indices.size() && uv.size() == n; i += 3) {
    uint32_t a = p.indices[i], b = p.indices[i + 1], c = p.indices[i + 2];
    glm::vec3 e1 = p.positions[b] - p.positions[a], e2 = p.positions[c] - p.positions[a];
    glm::vec2 d1 = uv[b] - uv[a], d2 = uv[c] - uv[a];
    float det = d1.x * d2.y - d2.x * d1.y;
    if (std::fabs(det) < 1e-20f) continue;
    float r = 1.0f / det;
    glm::vec3 t = (e1 * d2.y - e2 * d1.y) * r, s = (e2 * d1.x - e1 * d2.x) * r;
    for (uint32_t v : {a, b, c}) tan[v] += t, bit[v] += s;
  }
  p.tangents.resize(n);
  for (size_t v = 0; v < n; ++v) {
    glm::vec3 nn = p.normals[v];
    glm::vec3 t = tan[v] - nn * glm::dot(nn, tan[v]);  // Gram-Schmidt against the normal
    if (!usable(t)) t = std::fabs(nn.x) < 0.9f ? glm::cross(nn, glm::vec3(1, 0, 0)) : glm::cross(nn, glm::vec3(0, 1, 0));
    t = glm::normalize(t);
    float w = glm::dot(glm::cross(nn, t), bit[v]) < 0 ? -1.0f : 1.0f;
    p.tangents[v] = glm::vec4(t, w);
  }
  p.tangentsComputed = true;
}

}  // namespace hybrid
