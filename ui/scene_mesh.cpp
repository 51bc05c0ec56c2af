#include "ui/scene_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace kinevo::ui {
namespace {

constexpr float kPi = 3.14159265f;
// Ghosts fainter than this are drawn without joint spheres (limbs only):
// the spheres are 4/5 of a ghost's vertices, and far ghosts read as strokes.
constexpr float kGhostSphereAlpha = 0.35f;

// Appends a vertex and returns its index.
uint32_t Push(SceneGeometry& g, const glm::vec3& p, const glm::vec3& n, const glm::vec4& color) {
  g.triangles.push_back({p, n, color});
  return static_cast<uint32_t>(g.triangles.size() - 1);
}

void Tri(SceneGeometry& g, uint32_t a, uint32_t b, uint32_t c) {
  g.indices.push_back(a);
  g.indices.push_back(b);
  g.indices.push_back(c);
}

// Joint spheres are a few pixels across: 6 x 10 facets (100 triangles) look
// as round as 8 x 12 did there at half the triangles lavapipe must set up.
constexpr int kSphereRings = 6;
constexpr int kSphereSegments = 10;

// The unit sphere's points, computed once: every joint of every frame reuses
// them instead of calling sin/cos.
const std::vector<glm::vec3>& UnitSphere() {
  static const std::vector<glm::vec3> points = [] {
    std::vector<glm::vec3> p;
    for (int i = 0; i <= kSphereRings; ++i) {
      for (int j = 0; j <= kSphereSegments; ++j) {
        float th = kPi * i / kSphereRings;
        float ph = 2.0f * kPi * j / kSphereSegments;
        p.emplace_back(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
      }
    }
    return p;
  }();
  return points;
}

void AddSphere(SceneGeometry& g, const glm::vec3& center, float r, const glm::vec4& color) {
  const uint32_t base = static_cast<uint32_t>(g.triangles.size());
  for (const glm::vec3& p : UnitSphere()) g.triangles.push_back({center + r * p, p, color});
  constexpr uint32_t kRow = kSphereSegments + 1;
  for (uint32_t i = 0; i < kSphereRings; ++i) {
    for (uint32_t j = 0; j < kSphereSegments; ++j) {
      const uint32_t p00 = base + i * kRow + j, p01 = p00 + 1, p10 = p00 + kRow, p11 = p10 + 1;
      // The pole rows collapse to a point: skip their degenerate halves.
      if (i != 0) Tri(g, p00, p01, p11);
      if (i != kSphereRings - 1) Tri(g, p00, p11, p10);
    }
  }
}

// A limb from a to b: a tapered 10-sided tube, smooth-shaded, which with the
// joint spheres at both ends reads as a capsule.
void AddLimb(SceneGeometry& g, const glm::vec3& a, const glm::vec3& b, float ra, float rb,
             const glm::vec4& color) {
  glm::vec3 axis = b - a;
  float len = glm::length(axis);
  if (len < 1e-5f) return;
  glm::vec3 d = axis / len;
  glm::vec3 helper = std::abs(d.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  glm::vec3 u = glm::normalize(glm::cross(d, helper));
  glm::vec3 v = glm::cross(d, u);
  constexpr int kSides = 10;
  static const std::array<glm::vec2, kSides> kCircle = [] {
    std::array<glm::vec2, kSides> c{};
    for (int i = 0; i < kSides; ++i) {
      const float t = 2.0f * kPi * i / kSides;
      c[i] = {std::cos(t), std::sin(t)};
    }
    return c;
  }();
  const uint32_t base = static_cast<uint32_t>(g.triangles.size());
  for (int i = 0; i < kSides; ++i) {
    const glm::vec3 n = kCircle[i].x * u + kCircle[i].y * v;
    g.triangles.push_back({a + ra * n, n, color});
    g.triangles.push_back({b + rb * n, n, color});
  }
  for (uint32_t i = 0; i < kSides; ++i) {
    const uint32_t a0 = base + 2 * i, b0 = a0 + 1;
    const uint32_t a1 = base + 2 * ((i + 1) % kSides), b1 = a1 + 1;
    Tri(g, a0, b1, b0);
    Tri(g, a0, a1, b1);
  }
}

void AddBox(SceneGeometry& g, const glm::mat4& model, const glm::vec3& half,
            const glm::vec4& color) {
  static constexpr int kFaces[6][4] = {{1, 5, 7, 3}, {4, 0, 2, 6}, {2, 3, 7, 6},
                                       {4, 5, 1, 0}, {5, 4, 6, 7}, {0, 1, 3, 2}};
  static const glm::vec3 kNormals[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                        {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  glm::vec3 corners[8];
  for (int i = 0; i < 8; ++i) {
    glm::vec3 c((i & 1) ? half.x : -half.x, (i & 2) ? half.y : -half.y, (i & 4) ? half.z : -half.z);
    corners[i] = glm::vec3(model * glm::vec4(c, 1.0f));
  }
  glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(model)));
  for (int f = 0; f < 6; ++f) {
    glm::vec3 n = glm::normalize(normal_matrix * kNormals[f]);
    const int* q = kFaces[f];
    uint32_t v[4];
    for (int k = 0; k < 4; ++k) v[k] = Push(g, corners[q[k]], n, color);
    Tri(g, v[0], v[2], v[1]);
    Tri(g, v[0], v[3], v[2]);
  }
}

void AddLine(std::vector<Vertex>& out, const glm::vec3& a, const glm::vec3& b, const glm::vec4& c) {
  out.push_back({a, glm::vec3(0.0f), c});
  out.push_back({b, glm::vec3(0.0f), c});
}

}  // namespace

SceneGeometry BuildSceneGeometry(const core::Project& project,
                                 std::span<const std::vector<float>> poses, Selection selection) {
  SceneGeometry g;
  BuildSceneGeometry(project, poses, selection, &g);
  return g;
}

void BuildSceneGeometry(const core::Project& project, std::span<const std::vector<float>> poses,
                        Selection selection, SceneGeometry* out) {
  SceneGeometry& g = *out;
  g.triangles.clear();
  g.indices.clear();
  g.lines.clear();
  g.joints.clear();
  for (InstancedMesh& m : g.instanced) m.instances.clear();
  // Ground grid: 0.5 m cells over 20 m, brighter every metre, red x and blue z axes.
  constexpr int kHalfCells = 20;
  constexpr float kCell = 0.5f;
  const float extent = kHalfCells * kCell;
  for (int i = -kHalfCells; i <= kHalfCells; ++i) {
    float p = i * kCell;
    glm::vec4 c =
        (i % 2 == 0) ? glm::vec4(0.36f, 0.36f, 0.38f, 1.0f) : glm::vec4(0.27f, 0.27f, 0.29f, 1.0f);
    glm::vec4 cx = i == 0 ? glm::vec4(0.75f, 0.25f, 0.28f, 1.0f) : c;
    glm::vec4 cz = i == 0 ? glm::vec4(0.3f, 0.45f, 0.8f, 1.0f) : c;
    AddLine(g.lines, {-extent, 0, p}, {extent, 0, p}, cx);
    AddLine(g.lines, {p, 0, -extent}, {p, 0, extent}, cz);
  }

  const core::Scene& scene = project.scene;
  std::vector<glm::mat4> world = scene.WorldMatrices();
  static const glm::vec4 kCharacterColors[] = {
      {0.62f, 0.68f, 0.76f, 1.0f}, {0.55f, 0.72f, 0.58f, 1.0f}, {0.76f, 0.66f, 0.55f, 1.0f}};
  for (size_t c = 0; c < scene.characters.size() && c < poses.size(); ++c) {
    const core::Character& ch = scene.characters[c];
    if (ch.node < 0 || !scene.nodes[ch.node].visible) continue;
    const core::Skeleton& sk = ch.skeleton;
    if (static_cast<int>(poses[c].size()) != sk.DofCount()) continue;
    std::vector<glm::mat4> global = sk.Forward(poses[c]);
    const glm::mat4& base = world[ch.node];
    std::vector<glm::vec3> pos(global.size());
    for (size_t j = 0; j < global.size(); ++j) pos[j] = glm::vec3(base * global[j][3]);
    glm::vec4 body = kCharacterColors[c % 3];
    for (int j = 0; j < sk.JointCount(); ++j) {
      bool selected = selection.character == static_cast<int>(c) && selection.joint == j;
      int parent = sk.joint(j).parent;
      if (parent >= 0) {
        bool parent_selected =
            selection.character == static_cast<int>(c) && selection.joint == parent;
        glm::vec4 limb = parent_selected ? glm::mix(body, kSelectionColor, 0.55f) : body;
        AddLimb(g, pos[parent], pos[j], 0.042f, 0.03f, limb);
      }
      glm::vec4 jc = selected ? kSelectionColor : glm::vec4(0.86f, 0.86f, 0.9f, 1.0f);
      AddSphere(g, pos[j], selected ? 0.055f : 0.034f, jc);
      g.joints.push_back({static_cast<int>(c), j, pos[j]});
    }
  }
  for (const core::Prop& prop : scene.props) {
    if (prop.node < 0 || !scene.nodes[prop.node].visible) continue;
    const glm::mat4& m = world[prop.node];
    if (prop.kind == core::PropKind::kTarget) {
      glm::vec3 center(m[3]);
      AddSphere(g, center, std::max(prop.size.x, 0.02f), {0.85f, 0.3f, 0.35f, 1.0f});
      AddLine(g.lines, center, {center.x, 0.0f, center.z}, {0.85f, 0.3f, 0.35f, 1.0f});
    } else {
      AddBox(g, m, prop.size * 0.5f, {0.7f, 0.55f, 0.35f, 1.0f});
    }
  }
}

void AppendOverlays(const core::Project& project, const ViewportOverlays& overlays,
                    SceneGeometry* out) {
  SceneGeometry& g = *out;
  const core::Scene& scene = project.scene;
  if (!overlays.ghosts.empty()) {
    const std::vector<glm::mat4> world = scene.WorldMatrices();
    for (const Ghost& ghost : overlays.ghosts) {
      if (ghost.character < 0 || ghost.character >= static_cast<int>(scene.characters.size())) {
        continue;
      }
      const core::Character& ch = scene.characters[ghost.character];
      if (ch.node < 0 || !scene.nodes[ch.node].visible) continue;
      const core::Skeleton& sk = ch.skeleton;
      if (static_cast<int>(ghost.pose.size()) != sk.DofCount()) continue;
      const std::vector<glm::mat4> global = sk.Forward(ghost.pose);
      const glm::mat4& base = world[ch.node];
      const bool spheres = ghost.color.a >= kGhostSphereAlpha;
      for (int j = 0; j < sk.JointCount(); ++j) {
        const glm::vec3 p(base * global[j][3]);
        const int parent = sk.joint(j).parent;
        // About half the body's thickness: a ghost over the body (an in-place
        // walk) leaves the body's outline readable, and several ghosts read
        // as separate strokes.
        if (parent >= 0)
          AddLimb(g, glm::vec3(base * global[parent][3]), p, 0.026f, 0.018f, ghost.color);
        if (spheres) AddSphere(g, p, 0.02f, ghost.color);
      }
    }
  }
  for (const GroundStroke& st : overlays.ground) {
    const size_t n = std::min(st.points.size(), st.colors.size());
    if (n < 2) continue;
    const float half = 0.5f * st.width;
    for (size_t i = 0; i + (st.closed ? 0 : 1) < n; ++i) {
      const glm::vec3 a = st.points[i], b = st.points[(i + 1) % n];
      glm::vec2 d(b.x - a.x, b.z - a.z);
      const float len = glm::length(d);
      if (len < 1e-6f) continue;
      // Each segment a quad, grown by half the width at both ends so
      // neighbours overlap at the joints (no gaps at a corner).
      d /= len;
      const glm::vec3 along = glm::vec3(d.x, 0.0f, d.y) * half;
      const glm::vec3 side = glm::vec3(-d.y, 0.0f, d.x) * half;
      const glm::vec3 p0 = a - along, p1 = b + along;
      const uint32_t base = static_cast<uint32_t>(g.triangles.size());
      const glm::vec4 ca = st.colors[i], cb = st.colors[(i + 1) % n];
      g.triangles.push_back({p0 - side, glm::vec3(0.0f), ca});
      g.triangles.push_back({p0 + side, glm::vec3(0.0f), ca});
      g.triangles.push_back({p1 + side, glm::vec3(0.0f), cb});
      g.triangles.push_back({p1 - side, glm::vec3(0.0f), cb});
      // Counter-clockwise seen from above (+Y): the face points up.
      const glm::vec3 up = glm::cross(g.triangles[base + 1].position - g.triangles[base].position,
                                      g.triangles[base + 2].position - g.triangles[base].position);
      if (up.y >= 0.0f) {
        for (uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) g.indices.push_back(base + k);
      } else {
        for (uint32_t k : {0u, 2u, 1u, 0u, 3u, 2u}) g.indices.push_back(base + k);
      }
    }
  }
  for (const MotionPath& path : overlays.paths) {
    const size_t n = std::min(path.points.size(), path.colors.size());
    for (size_t i = 1; i < n; ++i)
      AddLine(g.lines, path.points[i - 1], path.points[i], path.colors[i]);
    if (path.ticks.size() == path.points.size()) {
      for (size_t i = 0; i < n; ++i) {
        const float h = path.ticks[i];
        if (!(h > 0.0f)) continue;
        const glm::vec3& p = path.points[i];
        for (int axis = 0; axis < 3; ++axis) {
          glm::vec3 d(0.0f);
          d[axis] = h;
          AddLine(g.lines, p - d, p + d, path.colors[i]);
        }
      }
    }
    for (int i : path.dots) {
      if (i < 0 || static_cast<size_t>(i) >= n) continue;
      AddSphere(g, path.points[i], path.dot_radius, glm::vec4(glm::vec3(path.colors[i]), 1.0f));
    }
  }
}

glm::vec3 OrbitCamera::Eye() const {
  glm::vec3 dir(std::cos(pitch) * std::sin(yaw), std::sin(pitch), std::cos(pitch) * std::cos(yaw));
  return target + distance * dir;
}

glm::mat4 OrbitCamera::View() const {
  return glm::lookAt(Eye(), target, glm::vec3(0, 1, 0));
}

glm::mat4 OrbitCamera::Projection(float aspect) const {
  glm::mat4 p = glm::perspectiveRH_ZO(fov_y, std::max(aspect, 1e-3f), 0.05f, 200.0f);
  p[1][1] *= -1.0f;
  return p;
}

void OrbitCamera::Orbit(float dx, float dy) {
  yaw -= dx * 0.008f;
  pitch = std::clamp(pitch + dy * 0.008f, -1.5f, 1.5f);
}

void OrbitCamera::Pan(float dx, float dy, float viewport_height) {
  glm::mat4 inv = glm::inverse(View());
  glm::vec3 right(inv[0]), up(inv[1]);
  float metres_per_pixel =
      2.0f * distance * std::tan(fov_y * 0.5f) / std::max(viewport_height, 1.0f);
  target += (-dx * right + dy * up) * metres_per_pixel;
}

void OrbitCamera::Zoom(float steps) {
  distance = std::clamp(distance * std::pow(0.88f, steps), 0.2f, 100.0f);
}

OrbitCamera FrameBounds(glm::vec3 lo, glm::vec3 hi, float aspect, OrbitCamera base, float margin) {
  if (lo.x > hi.x || lo.y > hi.y || lo.z > hi.z) return base;
  OrbitCamera cam = base;
  cam.target = 0.5f * (lo + hi);
  cam.distance = 1.0f;
  const glm::vec3 back = cam.Eye() - cam.target;  // unit vector towards the eye
  const glm::vec3 right = glm::normalize(glm::cross(glm::vec3(0, 1, 0), back));
  const glm::vec3 up = glm::cross(back, right);
  const float keep = std::clamp(1.0f - margin, 0.05f, 1.0f);
  const float tan_y = std::tan(cam.fov_y * 0.5f) * keep;
  const float tan_x = std::tan(cam.fov_y * 0.5f) * std::max(aspect, 1e-3f) * keep;
  // A corner at (x, y) across and z towards the eye from the target is in view
  // when |x| <= (d - z) tan_x and |y| <= (d - z) tan_y; take the largest d.
  float distance = 0.0f;
  for (int i = 0; i < 8; ++i) {
    glm::vec3 p((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z);
    p -= cam.target;
    const float x = glm::dot(p, right), y = glm::dot(p, up), z = glm::dot(p, back);
    distance = std::max({distance, z + std::abs(x) / tan_x, z + std::abs(y) / tan_y, z + 0.2f});
  }
  cam.distance = std::max(distance, 0.2f);
  return cam;
}

bool ProjectToViewport(const glm::mat4& view_proj, const glm::vec3& world, const glm::vec2& origin,
                       const glm::vec2& size, glm::vec2* pixel) {
  glm::vec4 clip = view_proj * glm::vec4(world, 1.0f);
  if (clip.w <= 1e-6f) return false;
  glm::vec2 ndc(clip.x / clip.w, clip.y / clip.w);  // y already points down (Vulkan)
  *pixel = origin + (ndc * 0.5f + 0.5f) * size;
  return true;
}

}  // namespace kinevo::ui
