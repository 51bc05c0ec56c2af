#pragma once

// The viewport's Direct tool (headless; drawn by ui/panels/viewport.cpp and
// ui/panels/direct_panel.cpp): the animator edits the "direct" document
// (core/direct/direct_scene.h, docs/DIRECTING.md) on the ground. Click adds a
// path point for the selected character, dragging a point or a prop moves
// it, Delete removes the selected one; the Direct window edits a point's
// time, a prop's size and plans a path by A* (core/direct/grid_planner.h).
//
// Every edit is ONE undo step (core::SetExtensionCommand on "direct"): a drag
// moves a preview the tool owns and commits once on release, so Edit > Undo
// after a drag puts the point back where the press found it. An edit whose
// result ReadDirectScene refuses (a repeated point, times that do not
// increase) changes nothing and logs why.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "core/direct/direct_scene.h"
#include "core/direct/grid_planner.h"
#include "core/direct/planner.h"
#include "core/direct/solver.h"

namespace kinevo::ui {

class EditorState;

enum class DirectEditMode {
  kPath,       // clicks add path points to the selected character
  kProp,       // clicks place a prop of `new_prop`
  kPlan,       // the next click is the goal of an A* path from the path's start
  kHandshake,  // a click places a handshake of handshake_a and handshake_b there
};

// What the pointer is over: a path point (character index into the
// document, point index) or a prop.
struct DirectPick {
  enum class Kind { kNone, kPoint, kProp, kHandshake } kind = Kind::kNone;
  int character = -1;  // index into DirectScene::characters (kPoint)
  int index = -1;      // point, prop or collaboration index
  bool operator==(const DirectPick&) const = default;
};

// What the last Solve decided, kept for the mode strip and the collision
// circles while the document is the one that was solved.
struct DirectSolved {
  std::string document;  // the "direct" text that was solved
  core::direct::Plan plan;
  core::direct::SolveReport report;
  std::vector<float> heights;  // per directed character, metres (d_max = half)
};

class DirectTool {
 public:
  bool active = false;              // the viewport's Direct tool is on (the viewport sets it)
  bool activate_requested = false;  // the Direct window asks the viewport to turn it on
  DirectEditMode mode = DirectEditMode::kPath;
  core::direct::PropKind new_prop = core::direct::PropKind::kBarrier;
  DirectPick selected;  // the highlighted point, prop or handshake
  // Who shakes hands in a handshake the next kHandshake click places
  // (directed characters' names; the Direct window picks them).
  std::string handshake_a, handshake_b;
  std::shared_ptr<const DirectSolved> solved;

  // The document as the viewport shows it: the drag's preview while one
  // runs, else the project's "direct" (an empty scene when there is none;
  // nullopt when it does not read, with the reason in *error).
  std::optional<core::direct::DirectScene> Shown(const EditorState& s,
                                                 std::string* error = nullptr) const;
  // The document character the selected scene character directs, or -1.
  int SelectedDirected(const EditorState& s) const;

  // ---- edits: one undo step each; false (and a log line) when refused ----
  // Appends a point to the selected character's path. A character not yet
  // directed gets its first point held here (a path needs two) and joins the
  // document with the second click, walking the clip on its track.
  bool AddPoint(EditorState& s, glm::vec2 xz);
  // Removes the selected point (a two-point path removes the character from
  // the document) or the selected prop.
  bool DeleteSelected(EditorState& s);
  // time < 0: the point is walked at the character's speed.
  bool SetPointTime(EditorState& s, int character, int point, float time);
  bool SetSpeed(EditorState& s, int character, float speed);
  bool SetAvoidance(EditorState& s, int character, core::direct::Avoidance avoidance);
  bool SetPriority(EditorState& s, int character, int priority);
  bool AddProp(EditorState& s, glm::vec2 xz);
  bool SetPropSize(EditorState& s, int prop, float width, float depth, float height, float yaw);
  // The mode table (paper 002's δ and the hold times): one entry, one hold,
  // or back to the paper's figure 2. Refused entries (ModeTable::Refusal)
  // change nothing and log why.
  bool SetTableEntry(EditorState& s, core::direct::Mode from, core::direct::Input input,
                     core::direct::Mode to);
  bool SetHold(EditorState& s, core::direct::Mode mode, float seconds);
  bool ResetTable(EditorState& s);
  // Passive collaborations: handshake_a and handshake_b shake hands at `xz`
  // for 1.5 s (refused unless both are directed and distinct).
  bool AddHandshake(EditorState& s, glm::vec2 xz);
  // Replaces collaboration `index` (who, where, how long).
  bool SetHandshake(EditorState& s, int index, const core::direct::Collaboration& h);
  // A* from the selected character's path start (or its root) to `goal`;
  // the planned points replace its path.
  bool PlanTo(EditorState& s, glm::vec2 goal, const core::direct::GridPlanOptions& options = {});

  // ---- drags ----
  // Starts moving `pick` (the pointer at `ground`); false when nothing is there.
  bool BeginDrag(const EditorState& s, DirectPick pick, glm::vec2 ground);
  void MoveDrag(glm::vec2 ground);  // only the preview changes
  bool EndDrag(EditorState& s);     // commits one step if it moved
  void CancelDrag() { drag_.reset(); }
  bool dragging() const { return drag_.has_value(); }

  // The pending first point of a character not yet directed.
  const std::optional<glm::vec2>& pending() const { return pending_; }

  // The point or prop whose screen position lies within `radius_px` of
  // `pixel` (points first, then props by their centre).
  DirectPick Pick(const EditorState& s, const glm::mat4& view_proj, glm::vec2 origin,
                  glm::vec2 size, glm::vec2 pixel, float radius_px = 10.0f) const;

 private:
  // Validates `scene` by reading its text back, then executes it.
  bool Commit(EditorState& s, const core::direct::DirectScene& scene, const std::string& label);

  struct Drag {
    DirectPick pick;
    glm::vec2 grab{0.0f};  // the thing's position minus the pointer's at the press
    glm::vec2 start{0.0f};
    core::direct::DirectScene preview;
    bool moved = false;
  };
  std::optional<Drag> drag_;
  std::optional<glm::vec2> pending_;
  int pending_character_ = -1;  // scene character index of pending_
};

// The point on the ground (y = 0) under a viewport pixel; false when the ray
// through it does not meet the ground in front of the camera.
bool GroundUnderPixel(const glm::mat4& view_proj, glm::vec2 origin, glm::vec2 size, glm::vec2 pixel,
                      glm::vec2* xz);

// One colour per motion mode (walk green, run orange, ...), RGBA in [0, 1].
glm::vec4 ModeColor(core::direct::Mode m);

// What the viewport draws for the Direct tool, in world space (the viewport
// projects it): the paths as lines with their points (the selected point
// larger, in the selection colour), the props' outlines, after a solve the
// mode strip along each character's planned root track (coloured per mode)
// and the predicted collisions as circles of d_max / 2 where they were
// predicted, labelled with who yielded and how.
struct DirectDrawing {
  struct Stroke {
    std::vector<glm::vec3> points;
    std::vector<glm::vec4> colors;  // one per point
    float width = 2.0f;             // pixels
    bool closed = false;
  };
  struct Dot {
    glm::vec3 at{0.0f};
    glm::vec4 color{1.0f};
    float radius = 4.0f;  // pixels
  };
  struct Label {
    glm::vec3 at{0.0f};
    glm::vec4 color{1.0f};
    std::string text;
  };
  std::vector<Stroke> strokes;
  std::vector<Dot> dots;
  std::vector<Label> labels;
};
DirectDrawing BuildDirectDrawing(const core::direct::DirectScene& scene, const DirectTool& tool,
                                 bool solved_current);

// Each frame before the scene geometry is built (while the tool is on or the
// Direct window open): the drawing's strokes into s.overlays.ground, a pixel
// of a stroke's width as 1.5 cm on the ground (the mode strip 10 cm, a path
// 3 cm), so they are depth-tested against the characters; the viewport
// draws the points and labels on top.
void AddDirectOverlays(EditorState& s);

}  // namespace kinevo::ui
