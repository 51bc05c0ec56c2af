#include "core/io/gltf/figure_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace kinevo::core {
namespace {

constexpr float kMinBone = 1e-4f;

// Appends a box with the 8 given corners: bit 0 of the index selects +u,
// bit 1 +v, bit 2 the far end (+d). Faces get flat outward normals.
void AddBox(const std::array<glm::vec3, 8>& c, uint16_t joint, FigureMesh* mesh) {
  // Each face as 4 corner indices in order around the face.
  static constexpr std::array<std::array<int, 4>, 6> kFaces = {{
      {0, 2, 3, 1},  // near end
      {4, 5, 7, 6},  // far end
      {0, 1, 5, 4},  // -v side
      {2, 6, 7, 3},  // +v side
      {0, 4, 6, 2},  // -u side
      {1, 3, 7, 5},  // +u side
  }};
  glm::vec3 centre(0.0f);
  for (const glm::vec3& p : c) centre += p;
  centre /= 8.0f;
  for (const auto& f : kFaces) {
    std::array<glm::vec3, 4> p = {c[f[0]], c[f[1]], c[f[2]], c[f[3]]};
    glm::vec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
    const glm::vec3 face_centre = 0.25f * (p[0] + p[1] + p[2] + p[3]);
    if (glm::dot(n, face_centre - centre) < 0.0f) {
      std::swap(p[1], p[3]);
      n = -n;
    }
    const float len = glm::length(n);
    if (!(len > 0.0f)) continue;
    n /= len;
    const uint32_t base = static_cast<uint32_t>(mesh->positions.size());
    for (const glm::vec3& q : p) {
      mesh->positions.push_back(q);
      mesh->normals.push_back(n);
      mesh->joints.push_back(joint);
    }
    for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) mesh->indices.push_back(base + i);
  }
}

// Two unit vectors perpendicular to d and to each other.
void Basis(const glm::vec3& d, glm::vec3* u, glm::vec3* v) {
  const glm::vec3 a = std::abs(d.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  *u = glm::normalize(glm::cross(d, a));
  *v = glm::cross(d, *u);
}

}  // namespace

FigureMesh BuildFigureMesh(const Skeleton& skeleton, std::span<const glm::mat4> bind) {
  FigureMesh mesh;
  const int n = skeleton.JointCount();
  std::vector<int> child_count(n, 0);
  for (int j = 1; j < n; ++j) {
    const int p = skeleton.joint(j).parent;
    ++child_count[p];
    const glm::vec3 a(bind[p][3]);
    const glm::vec3 b(bind[j][3]);
    const float len = glm::length(b - a);
    if (len < kMinBone) continue;
    const glm::vec3 d = (b - a) / len;
    glm::vec3 u, v;
    Basis(d, &u, &v);
    const float w = std::clamp(0.12f * len, 0.01f, 0.06f);
    // Inset the ends a little so neighbouring boxes read as separate limbs.
    const glm::vec3 a0 = a + d * (0.06f * len);
    const glm::vec3 b0 = b - d * (0.06f * len);
    std::array<glm::vec3, 8> c;
    for (int i = 0; i < 8; ++i) {
      const glm::vec3 base = (i & 4) ? b0 : a0;
      c[i] = base + ((i & 1) ? w : -w) * u + ((i & 2) ? w : -w) * v;
    }
    AddBox(c, static_cast<uint16_t>(p), &mesh);
  }
  // Leaves (hands, feet, head) get a cube sized from the bone leading to them.
  for (int j = 0; j < n; ++j) {
    if (child_count[j] > 0) continue;
    const int p = skeleton.joint(j).parent;
    float len = p >= 0 ? glm::length(glm::vec3(bind[j][3]) - glm::vec3(bind[p][3])) : 0.1f;
    const float h = std::clamp(0.25f * len, 0.02f, 0.08f);
    const glm::mat3 r(bind[j]);
    glm::vec3 axes[3];
    for (int i = 0; i < 3; ++i) {
      const float l = glm::length(r[i]);
      axes[i] = l > 0.0f ? r[i] / l : glm::vec3(i == 0, i == 1, i == 2);
    }
    const glm::vec3 o(bind[j][3]);
    std::array<glm::vec3, 8> c;
    for (int i = 0; i < 8; ++i) {
      c[i] = o + ((i & 1) ? h : -h) * axes[0] + ((i & 2) ? h : -h) * axes[1] +
             ((i & 4) ? h : -h) * axes[2];
    }
    AddBox(c, static_cast<uint16_t>(j), &mesh);
  }
  return mesh;
}

}  // namespace kinevo::core
