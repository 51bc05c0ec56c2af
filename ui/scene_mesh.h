#pragma once

// Triangle and line geometry of a scene at one pose, built on the CPU each
// frame (a few thousand vertices) so the renderer stays a single pipeline and
// never needs per-character GPU state.

#include <span>
#include <vector>

#include "core/math/transform.h"
#include "core/project/project.h"

namespace kinevo::ui {

struct Vertex {
  glm::vec3 position;
  glm::vec3 normal;  // zero for unlit lines
  glm::vec4 color;
};

struct JointMarker {
  int character = -1;
  int joint = -1;
  glm::vec3 world{0.0f};
};

// One copy of a mesh drawn at many places in one instanced draw (the crowd's
// limbs): world = rows * (local, 1), normals by the same rows' 3x3 then
// normalised (the meshes' normals are radial, so a scale along them keeps
// their direction right).
struct MeshInstance {
  glm::vec4 rows[3];  // the affine transform's three rows (x, y, z, translation)
  glm::vec4 color;
};

struct InstancedMesh {
  std::vector<Vertex> vertices;   // the mesh in its own space
  std::vector<uint32_t> indices;  // 3 per triangle, counter-clockwise from outside
  std::vector<MeshInstance> instances;
};

struct SceneGeometry {
  // Indexed triangle list: shared vertices keep the count (and so the
  // per-frame build, upload and vertex shading) about five times lower than
  // an unindexed list.
  std::vector<Vertex> triangles;
  // 3 per triangle, into `triangles`; counter-clockwise seen from outside
  // (the renderer culls back faces).
  std::vector<uint32_t> indices;
  std::vector<Vertex> lines;  // pairs of vertices
  std::vector<JointMarker> joints;
  // Drawn with one instanced draw per entry (BuildSceneGeometry empties
  // their instance lists; the crowd fills them).
  std::vector<InstancedMesh> instanced;
};

struct Selection {
  int character = -1;
  int joint = -1;
  bool operator==(const Selection&) const = default;
};

inline constexpr glm::vec4 kSelectionColor{1.0f, 0.55f, 0.1f, 1.0f};

// A character drawn at another pose than the one it has now, in one colour
// and translucent (alpha < 1): onion skinning of a clip, MoGen's draw-ahead
// prediction. Ghosts are drawn, never picked.
struct Ghost {
  int character = -1;       // index into scene.characters
  std::vector<float> pose;  // its DOF values; a size that does not match is skipped
  glm::vec4 color{0.4f, 0.8f, 1.0f, 0.35f};
};

// A polyline in world space (a joint's motion path), one colour per point so
// the past and the future can fade differently.
struct MotionPath {
  std::vector<glm::vec3> points;
  std::vector<glm::vec4> colors;  // as many as points
  // Optional frame ticks: empty, or as many as points, each the half-size in
  // metres of a small cross drawn at its point (0: none).
  std::vector<float> ticks;
  // Optional: indices of points marked with a dot of dot_radius metres in
  // their colour, opaque (keyed frames). Indices out of range are skipped.
  std::vector<int> dots;
  float dot_radius = 0.014f;
};

// A line on the ground drawn as a flat ribbon `width` metres wide in the
// scene's depth-tested triangles (unlit), so what stands on it hides it: the
// Direct tool's paths, mode strips and circles.
struct GroundStroke {
  std::vector<glm::vec3> points;  // y = the lift over the ground
  std::vector<glm::vec4> colors;  // as many as points
  float width = 0.03f;            // metres
  bool closed = false;
};

// What the viewport draws over the scene this frame. The producers (View >
// Onion skin, motion paths, the MoGen mode) fill it after the poses are
// evaluated; the editor clears it at the start of every frame.
struct ViewportOverlays {
  std::vector<Ghost> ghosts;
  std::vector<MotionPath> paths;
  std::vector<GroundStroke> ground;
  void Clear() {
    ghosts.clear();
    paths.clear();
    ground.clear();
  }
};

// poses[c] holds the DOF values of scene.characters[c].
SceneGeometry BuildSceneGeometry(const core::Project& project,
                                 std::span<const std::vector<float>> poses, Selection selection);
// The same into `out`, reusing its vectors' capacity: per frame, the editor
// then allocates nothing once the first frame has sized them.
void BuildSceneGeometry(const core::Project& project, std::span<const std::vector<float>> poses,
                        Selection selection, SceneGeometry* out);

// Appends the overlays' ghosts (limbs and joints in the ghost's colour) and
// motion paths (lines, ticks, dots) to geometry built by BuildSceneGeometry.
// Ground strokes become ribbons facing up (culled from below the ground).
// Ghosts are drawn thinner than the body, and faint ones (alpha < 0.35)
// without joint spheres, so a stack of them reads as strokes, not a crowd.
void AppendOverlays(const core::Project& project, const ViewportOverlays& overlays,
                    SceneGeometry* out);

// Blender-like orbit camera around a target; y is up.
struct OrbitCamera {
  glm::vec3 target{0.7f, 0.8f, 0.3f};
  float yaw = 0.5f;     // radians about +y, 0 looks along -z
  float pitch = 0.22f;  // radians above the horizon
  float distance = 3.9f;
  float fov_y = 0.75f;

  glm::vec3 Eye() const;
  glm::mat4 View() const;
  // Vulkan clip space: y down, depth in [0, 1].
  glm::mat4 Projection(float aspect) const;
  void Orbit(float dx_pixels, float dy_pixels);
  void Pan(float dx_pixels, float dy_pixels, float viewport_height);
  void Zoom(float wheel_steps);
};

// Automatic framing (View > Frame all, Home, kinevo-cli render): `base`'s
// yaw, pitch and field of view, aimed at the centre of the box [lo, hi] and
// backed off just far enough that all eight corners lie inside the view of
// the given aspect, leaving `margin` of the half-width and half-height free
// on every side. An empty box (lo > hi on any axis) returns `base` unchanged.
OrbitCamera FrameBounds(glm::vec3 lo, glm::vec3 hi, float aspect, OrbitCamera base,
                        float margin = 0.08f);

// Pixel position of a world point inside a viewport rectangle; false when
// behind the camera.
bool ProjectToViewport(const glm::mat4& view_proj, const glm::vec3& world, const glm::vec2& origin,
                       const glm::vec2& size, glm::vec2* pixel);

}  // namespace kinevo::ui
