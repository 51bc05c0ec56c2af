#include "ui/direct/direct_tool.h"

// Section index: reading the document; edits; drags; picking and the
// ground; the drawing.

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/command/command.h"
#include "ui/editor_state.h"
#include "ui/scene_mesh.h"

namespace kinevo::ui {

namespace cd = core::direct;

namespace {

// A click this close to a point of the same path would repeat it.
constexpr float kMinSpacing = 0.05f;

std::string Metres(glm::vec2 p) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "(%.2f, %.2f)", p.x, p.y);
  return buf;
}

// The gait a newly directed character walks: the first clip its timeline
// track plays, else the first clip made for it that a solve did not write.
std::string GaitClip(const EditorState& s, const std::string& name, const std::string& prefix) {
  for (const core::Track& t : s.project.timeline.tracks)
    if (t.character == name && !t.strips.empty()) return t.strips.front().clip;
  for (const core::Clip& c : s.project.clips)
    if (c.character == name && c.name.rfind(prefix, 0) != 0) return c.name;
  return {};
}

}  // namespace

// ---- reading the document ---------------------------------------------------------

std::optional<cd::DirectScene> DirectTool::Shown(const EditorState& s, std::string* error) const {
  if (drag_) return drag_->preview;
  auto it = s.project.extensions.find(cd::kExtensionName);
  if (it == s.project.extensions.end()) return cd::DirectScene{};
  auto scene = cd::ReadDirectScene(it->second, "direct");
  if (!scene.ok()) {
    if (error != nullptr) *error = scene.message();
    return std::nullopt;
  }
  return std::move(*scene);
}

int DirectTool::SelectedDirected(const EditorState& s) const {
  const int c = s.selection.character;
  if (c < 0 || c >= static_cast<int>(s.project.scene.characters.size())) return -1;
  auto scene = Shown(s);
  return scene ? scene->FindCharacter(s.project.scene.characters[c].name) : -1;
}

bool DirectTool::Commit(EditorState& s, const cd::DirectScene& scene, const std::string& label) {
  auto it = s.project.extensions.find(cd::kExtensionName);
  if (scene.characters.empty()) {
    // The document needs a directed character; with nothing else in it, it goes.
    if (!scene.props.empty() || !scene.collaborations.empty()) {
      s.LogError("Direct: " + label +
                 " refused: the props need a directed character; delete them first");
      return false;
    }
    if (it == s.project.extensions.end()) return false;
    return s.Execute(
        core::SetExtensionCommand(cd::kExtensionName, std::nullopt, "Direct: " + label));
  }
  const std::string text = cd::WriteDirectScene(scene);
  auto check = cd::ReadDirectScene(text, "direct");
  if (!check.ok()) {
    s.LogError("Direct: " + label + " refused: " + check.message());
    return false;
  }
  if (it != s.project.extensions.end() && it->second == text) return false;
  return s.Execute(core::SetExtensionCommand(cd::kExtensionName, text, "Direct: " + label));
}

// ---- edits ------------------------------------------------------------------------

bool DirectTool::AddPoint(EditorState& s, glm::vec2 xz) {
  auto scene = Shown(s);
  if (!scene) {
    s.LogError("Direct: the \"direct\" document does not read; fix it first");
    return false;
  }
  const int c = s.selection.character;
  if (c < 0 || c >= static_cast<int>(s.project.scene.characters.size())) {
    s.Log(
        "Direct: select a character (click it or pick it in the outliner), then click the ground");
    return false;
  }
  const std::string& name = s.project.scene.characters[static_cast<size_t>(c)].name;
  const int d = scene->FindCharacter(name);
  if (d >= 0) {
    cd::DirectedCharacter& ch = scene->characters[static_cast<size_t>(d)];
    if (glm::distance(ch.path.back().xz, xz) < kMinSpacing) return false;
    ch.path.push_back({xz, -1.0f});
    selected = {DirectPick::Kind::kPoint, d, static_cast<int>(ch.path.size()) - 1};
    return Commit(s, *scene, "add a path point for " + name);
  }
  if (!pending_ || pending_character_ != c) {
    pending_ = xz;
    pending_character_ = c;
    s.Log("Direct: " + name + "'s path starts at " + Metres(xz) + "; click where it goes next");
    return false;
  }
  if (glm::distance(*pending_, xz) < kMinSpacing) return false;
  const std::string clip = GaitClip(s, name, scene->clip_prefix);
  if (clip.empty()) {
    s.LogError("Direct: " + name + " has no clip to walk with; import or key a walk first");
    pending_.reset();
    return false;
  }
  cd::DirectedCharacter ch;
  ch.character = name;
  ch.clip = clip;
  ch.path = {{*pending_, -1.0f}, {xz, -1.0f}};
  scene->characters.push_back(std::move(ch));
  pending_.reset();
  selected = {DirectPick::Kind::kPoint, static_cast<int>(scene->characters.size()) - 1, 1};
  return Commit(s, *scene, "path for " + name);
}

bool DirectTool::DeleteSelected(EditorState& s) {
  auto scene = Shown(s);
  if (!scene) return false;
  if (selected.kind == DirectPick::Kind::kPoint && selected.character >= 0 &&
      selected.character < static_cast<int>(scene->characters.size())) {
    auto& chars = scene->characters;
    cd::DirectedCharacter& ch = chars[static_cast<size_t>(selected.character)];
    if (selected.index < 0 || selected.index >= static_cast<int>(ch.path.size())) return false;
    const std::string name = ch.character;
    if (ch.path.size() <= 2) {
      // A path needs two points: deleting one of the last two undirects the
      // character (and its handshakes, which would name a missing character).
      chars.erase(chars.begin() + selected.character);
      std::erase_if(scene->collaborations,
                    [&](const cd::Collaboration& h) { return h.a == name || h.b == name; });
      selected = {};
      return Commit(s, *scene, "remove " + name + "'s path");
    }
    ch.path.erase(ch.path.begin() + selected.index);
    selected.index = std::min(selected.index, static_cast<int>(ch.path.size()) - 1);
    return Commit(s, *scene, "delete a path point of " + name);
  }
  if (selected.kind == DirectPick::Kind::kProp && selected.index >= 0 &&
      selected.index < static_cast<int>(scene->props.size())) {
    const std::string name = scene->props[static_cast<size_t>(selected.index)].name;
    scene->props.erase(scene->props.begin() + selected.index);
    selected = {};
    return Commit(s, *scene, "delete " + name);
  }
  if (selected.kind == DirectPick::Kind::kHandshake && selected.index >= 0 &&
      selected.index < static_cast<int>(scene->collaborations.size())) {
    const cd::Collaboration h = scene->collaborations[static_cast<size_t>(selected.index)];
    scene->collaborations.erase(scene->collaborations.begin() + selected.index);
    selected = {};
    return Commit(s, *scene, "delete the handshake of " + h.a + " and " + h.b);
  }
  return false;
}

bool DirectTool::SetPointTime(EditorState& s, int character, int point, float time) {
  auto scene = Shown(s);
  if (!scene || character < 0 || character >= static_cast<int>(scene->characters.size()))
    return false;
  auto& path = scene->characters[static_cast<size_t>(character)].path;
  if (point < 0 || point >= static_cast<int>(path.size())) return false;
  path[static_cast<size_t>(point)].time = time < 0.0f ? -1.0f : time;
  return Commit(s, *scene, "time of a path point");
}

bool DirectTool::SetSpeed(EditorState& s, int character, float speed) {
  auto scene = Shown(s);
  if (!scene || character < 0 || character >= static_cast<int>(scene->characters.size()))
    return false;
  scene->characters[static_cast<size_t>(character)].speed = speed;
  return Commit(s, *scene,
                "speed of " + scene->characters[static_cast<size_t>(character)].character);
}

bool DirectTool::SetAvoidance(EditorState& s, int character, cd::Avoidance avoidance) {
  auto scene = Shown(s);
  if (!scene || character < 0 || character >= static_cast<int>(scene->characters.size()))
    return false;
  cd::DirectedCharacter& c = scene->characters[static_cast<size_t>(character)];
  c.avoidance = avoidance;
  return Commit(s, *scene, c.character + " avoids by " + cd::AvoidanceName(avoidance));
}

bool DirectTool::SetPriority(EditorState& s, int character, int priority) {
  auto scene = Shown(s);
  if (!scene || character < 0 || character >= static_cast<int>(scene->characters.size()))
    return false;
  cd::DirectedCharacter& c = scene->characters[static_cast<size_t>(character)];
  c.priority = priority;
  return Commit(s, *scene, "priority of " + c.character);
}

bool DirectTool::AddProp(EditorState& s, glm::vec2 xz) {
  auto scene = Shown(s);
  if (!scene) return false;
  if (scene->characters.empty()) {
    s.Log("Direct: draw a character's path first (Path, then click the ground twice)");
    return false;
  }
  cd::DirectProp p;
  p.kind = new_prop;
  p.xz = xz;
  // Sizes an animator would start from (metres): a knee-high barrier, a
  // door a head too low, a gap one stride can span, a bridge for one.
  switch (new_prop) {
    case cd::PropKind::kBarrier:
      p.width = 1.6f, p.depth = 0.2f, p.height = 0.35f;
      break;
    case cd::PropKind::kDoor:
      p.width = 1.6f, p.depth = 0.25f, p.height = 1.55f;
      break;
    case cd::PropKind::kTunnel:
      p.width = 1.6f, p.depth = 1.5f, p.height = 1.5f;
      break;
    case cd::PropKind::kTrap:
      p.width = 1.6f, p.depth = 0.4f, p.height = 0.0f;
      break;
    case cd::PropKind::kBridge:
      p.width = 1.0f, p.depth = 3.0f, p.height = 0.1f;
      break;
  }
  std::vector<std::string> names;
  for (const cd::DirectProp& q : scene->props) names.push_back(q.name);
  const std::string base = cd::PropKindName(new_prop);
  p.name = base;
  for (int k = 2; std::find(names.begin(), names.end(), p.name) != names.end(); ++k)
    p.name = base + std::to_string(k);
  const std::string label = "place " + p.name;
  scene->props.push_back(std::move(p));
  selected = {DirectPick::Kind::kProp, -1, static_cast<int>(scene->props.size()) - 1};
  return Commit(s, *scene, label);
}

bool DirectTool::SetPropSize(EditorState& s, int prop, float width, float depth, float height,
                             float yaw) {
  auto scene = Shown(s);
  if (!scene || prop < 0 || prop >= static_cast<int>(scene->props.size())) return false;
  cd::DirectProp& p = scene->props[static_cast<size_t>(prop)];
  p.width = width;
  p.depth = depth;
  p.height = height;
  p.yaw = yaw;
  return Commit(s, *scene, "size of " + p.name);
}

bool DirectTool::SetTableEntry(EditorState& s, cd::Mode from, cd::Input input, cd::Mode to) {
  auto scene = Shown(s);
  if (!scene || scene->characters.empty()) return false;
  const std::string what = std::string("when ") + cd::ModeName(from) + " sees " +
                           cd::InputName(input) + ", " + cd::ModeName(to);
  if (const char* why = cd::ModeTable::Refusal(from, input, to)) {
    s.LogError("Direct: " + what + " refused: " + why);
    return false;
  }
  scene->table.next[static_cast<int>(from)][static_cast<int>(input)] = to;
  return Commit(s, *scene, "mode table: " + what);
}

bool DirectTool::SetHold(EditorState& s, cd::Mode mode, float seconds) {
  auto scene = Shown(s);
  if (!scene || scene->characters.empty()) return false;
  char what[96];
  std::snprintf(what, sizeof(what), "hold %s %.2f s", cd::ModeName(mode), seconds);
  if (const char* why = cd::ModeTable::RefuseHold(seconds)) {
    s.LogError(std::string("Direct: ") + what + " refused: " + why);
    return false;
  }
  scene->table.hold[static_cast<int>(mode)] = seconds;
  return Commit(s, *scene, std::string("mode table: ") + what);
}

bool DirectTool::ResetTable(EditorState& s) {
  auto scene = Shown(s);
  if (!scene || scene->characters.empty()) return false;
  scene->table = cd::ModeTable::Default();
  return Commit(s, *scene, "mode table: reset to the paper's figure 2");
}

bool DirectTool::AddHandshake(EditorState& s, glm::vec2 xz) {
  auto scene = Shown(s);
  if (!scene) return false;
  if (scene->FindCharacter(handshake_a) < 0 || scene->FindCharacter(handshake_b) < 0 ||
      handshake_a == handshake_b) {
    s.LogError(
        "Direct: a handshake needs two different directed characters; pick them in the "
        "Direct window");
    return false;
  }
  cd::Collaboration h;
  h.a = handshake_a;
  h.b = handshake_b;
  h.xz = xz;
  scene->collaborations.push_back(h);
  selected = {DirectPick::Kind::kHandshake, -1, static_cast<int>(scene->collaborations.size()) - 1};
  return Commit(s, *scene, h.a + " shakes hands with " + h.b + " at " + Metres(xz));
}

bool DirectTool::SetHandshake(EditorState& s, int index, const cd::Collaboration& h) {
  auto scene = Shown(s);
  if (!scene || index < 0 || index >= static_cast<int>(scene->collaborations.size())) return false;
  scene->collaborations[static_cast<size_t>(index)] = h;
  return Commit(s, *scene, "handshake of " + h.a + " and " + h.b);
}

bool DirectTool::PlanTo(EditorState& s, glm::vec2 goal, const cd::GridPlanOptions& options) {
  auto scene = Shown(s);
  if (!scene) return false;
  const int c = s.selection.character;
  if (c < 0 || c >= static_cast<int>(s.project.scene.characters.size())) {
    s.Log("Direct: select a character to plan its path");
    return false;
  }
  const core::Character& character = s.project.scene.characters[static_cast<size_t>(c)];
  const int d = scene->FindCharacter(character.name);
  glm::vec2 start;
  if (d >= 0) {
    start = scene->characters[static_cast<size_t>(d)].path.front().xz;
  } else if (pending_ && pending_character_ == c) {
    start = *pending_;
  } else {
    const glm::mat4 m =
        character.node >= 0 ? s.project.scene.WorldMatrices()[character.node] : glm::mat4(1.0f);
    start = {m[3].x, m[3].z};
  }
  auto plan = cd::PlanGridPath(scene->props, start, goal, options);
  if (!plan.ok()) {
    s.LogError("Direct: " + plan.message());
    return false;
  }
  std::vector<cd::PathPoint> points;
  for (glm::vec2 p : plan->points) points.push_back({p, -1.0f});
  if (d >= 0) {
    scene->characters[static_cast<size_t>(d)].path = std::move(points);
  } else {
    const std::string clip = GaitClip(s, character.name, scene->clip_prefix);
    if (clip.empty()) {
      s.LogError("Direct: " + character.name +
                 " has no clip to walk with; import or key a walk first");
      return false;
    }
    cd::DirectedCharacter ch;
    ch.character = character.name;
    ch.clip = clip;
    ch.path = std::move(points);
    scene->characters.push_back(std::move(ch));
  }
  pending_.reset();
  char label[160];
  std::snprintf(label, sizeof(label), "plan %s's path (%zu points, %.1f m, cells of %.2f m)",
                character.name.c_str(), plan->points.size(), plan->length, options.cell);
  mode = DirectEditMode::kPath;
  return Commit(s, *scene, label);
}

// ---- drags ------------------------------------------------------------------------

bool DirectTool::BeginDrag(const EditorState& s, DirectPick pick, glm::vec2 ground) {
  auto scene = Shown(s);
  if (!scene || pick.kind == DirectPick::Kind::kNone) return false;
  glm::vec2 at;
  if (pick.kind == DirectPick::Kind::kPoint) {
    if (pick.character < 0 || pick.character >= static_cast<int>(scene->characters.size()))
      return false;
    const auto& path = scene->characters[static_cast<size_t>(pick.character)].path;
    if (pick.index < 0 || pick.index >= static_cast<int>(path.size())) return false;
    at = path[static_cast<size_t>(pick.index)].xz;
  } else if (pick.kind == DirectPick::Kind::kHandshake) {
    if (pick.index < 0 || pick.index >= static_cast<int>(scene->collaborations.size()))
      return false;
    at = scene->collaborations[static_cast<size_t>(pick.index)].xz;
  } else {
    if (pick.index < 0 || pick.index >= static_cast<int>(scene->props.size())) return false;
    at = scene->props[static_cast<size_t>(pick.index)].xz;
  }
  selected = pick;
  drag_ = Drag{pick, at - ground, at, std::move(*scene), false};
  return true;
}

void DirectTool::MoveDrag(glm::vec2 ground) {
  if (!drag_) return;
  const glm::vec2 to = ground + drag_->grab;
  if (glm::distance(to, drag_->start) > 1e-4f) drag_->moved = true;
  if (drag_->pick.kind == DirectPick::Kind::kPoint) {
    drag_->preview.characters[static_cast<size_t>(drag_->pick.character)]
        .path[static_cast<size_t>(drag_->pick.index)]
        .xz = to;
  } else if (drag_->pick.kind == DirectPick::Kind::kHandshake) {
    drag_->preview.collaborations[static_cast<size_t>(drag_->pick.index)].xz = to;
  } else {
    drag_->preview.props[static_cast<size_t>(drag_->pick.index)].xz = to;
  }
}

bool DirectTool::EndDrag(EditorState& s) {
  if (!drag_) return false;
  Drag d = std::move(*drag_);
  drag_.reset();
  if (!d.moved) return false;
  std::string label;
  if (d.pick.kind == DirectPick::Kind::kPoint) {
    label = "move a path point of " +
            d.preview.characters[static_cast<size_t>(d.pick.character)].character;
  } else if (d.pick.kind == DirectPick::Kind::kHandshake) {
    const cd::Collaboration& h = d.preview.collaborations[static_cast<size_t>(d.pick.index)];
    label = "move the handshake of " + h.a + " and " + h.b;
  } else {
    label = "move " + d.preview.props[static_cast<size_t>(d.pick.index)].name;
  }
  return Commit(s, d.preview, label);
}

// ---- picking and the ground -------------------------------------------------------

bool GroundUnderPixel(const glm::mat4& view_proj, glm::vec2 origin, glm::vec2 size, glm::vec2 pixel,
                      glm::vec2* xz) {
  const glm::vec2 ndc = (pixel - origin) / glm::max(size, glm::vec2(1.0f)) * 2.0f - 1.0f;
  const glm::mat4 inv = glm::inverse(view_proj);
  const glm::vec4 n = inv * glm::vec4(ndc, 0.0f, 1.0f), f = inv * glm::vec4(ndc, 1.0f, 1.0f);
  const glm::vec3 a = glm::vec3(n) / n.w, b = glm::vec3(f) / f.w;
  const float dy = b.y - a.y;
  if (std::abs(dy) < 1e-9f) return false;
  const float t = -a.y / dy;
  if (!(t >= 0.0f)) return false;
  const glm::vec3 p = a + t * (b - a);
  if (!(std::abs(p.x) <= cd::kMaxCoordinate && std::abs(p.z) <= cd::kMaxCoordinate)) return false;
  *xz = {p.x, p.z};
  return true;
}

DirectPick DirectTool::Pick(const EditorState& s, const glm::mat4& view_proj, glm::vec2 origin,
                            glm::vec2 size, glm::vec2 pixel, float radius_px) const {
  auto scene = Shown(s);
  if (!scene) return {};
  DirectPick best;
  float best_d = radius_px * radius_px;
  auto consider = [&](glm::vec2 xz, DirectPick pick) {
    glm::vec2 p;
    if (!ProjectToViewport(view_proj, glm::vec3(xz.x, 0.0f, xz.y), origin, size, &p)) return;
    const float d = glm::dot(p - pixel, p - pixel);
    if (d < best_d) best_d = d, best = pick;
  };
  for (size_t c = 0; c < scene->characters.size(); ++c)
    for (size_t i = 0; i < scene->characters[c].path.size(); ++i)
      consider(scene->characters[c].path[i].xz,
               {DirectPick::Kind::kPoint, static_cast<int>(c), static_cast<int>(i)});
  if (best.kind != DirectPick::Kind::kNone) return best;
  best_d = 4.0f * radius_px * radius_px;  // a prop's centre is a bigger target
  for (size_t i = 0; i < scene->collaborations.size(); ++i)
    consider(scene->collaborations[i].xz, {DirectPick::Kind::kHandshake, -1, static_cast<int>(i)});
  if (best.kind != DirectPick::Kind::kNone) return best;
  for (size_t i = 0; i < scene->props.size(); ++i)
    consider(scene->props[i].xz, {DirectPick::Kind::kProp, -1, static_cast<int>(i)});
  return best;
}

// ---- the drawing ------------------------------------------------------------------

glm::vec4 ModeColor(cd::Mode m) {
  switch (m) {
    case cd::Mode::kWalk:
      return {0.35f, 0.80f, 0.40f, 1.0f};
    case cd::Mode::kRun:
      return {1.00f, 0.55f, 0.15f, 1.0f};
    case cd::Mode::kSkip:
      return {0.95f, 0.85f, 0.25f, 1.0f};
    case cd::Mode::kSpan:
      return {0.30f, 0.65f, 1.00f, 1.0f};
    case cd::Mode::kDuck:
      return {0.70f, 0.45f, 1.00f, 1.0f};
    case cd::Mode::kNod:
      return {0.30f, 0.90f, 0.90f, 1.0f};
    case cd::Mode::kHandshake:
      return {1.00f, 0.45f, 0.75f, 1.0f};
    case cd::Mode::kWait:
      return {0.60f, 0.60f, 0.62f, 1.0f};
  }
  return glm::vec4(1.0f);
}

DirectDrawing BuildDirectDrawing(const cd::DirectScene& scene, const DirectTool& tool,
                                 bool solved_current) {
  DirectDrawing out;
  const glm::vec4 kPathColor{0.92f, 0.92f, 0.95f, 0.9f};
  const glm::vec4 kSelected = kSelectionColor;
  // Lifted over the ground grid so the lines are not hidden in it.
  auto on_ground = [](glm::vec2 p, float lift = 0.01f) { return glm::vec3(p.x, lift, p.y); };

  // The mode strip first, so the editable path and its points lie on top.
  if (solved_current && tool.solved) {
    const DirectSolved& sv = *tool.solved;
    const cd::Plan& plan = sv.plan;
    for (size_t c = 0; c < plan.states.size() && c < plan.paths.size(); ++c) {
      DirectDrawing::Stroke strip;
      strip.width = 7.0f;
      for (const cd::AgentState& st : plan.states[c]) {
        strip.points.push_back(on_ground(plan.Root(static_cast<int>(c), st), 0.005f));
        strip.colors.push_back(ModeColor(st.mode));
      }
      if (strip.points.size() >= 2) out.strokes.push_back(std::move(strip));
    }
    for (const cd::CollisionEvent& e : sv.report.collisions) {
      float h = 1.75f;
      for (int k : {e.a, e.b})
        if (k >= 0 && k < static_cast<int>(sv.heights.size())) h = std::max(h, sv.heights[k]);
      const float r = 0.25f * h;  // the pair's roots within d_max = h / 2: a circle of d_max / 2
      DirectDrawing::Stroke circle;
      circle.width = 3.0f;
      circle.closed = true;
      for (int k = 0; k < 48; ++k) {
        const float a = 6.2831853f * k / 48.0f;
        circle.points.push_back(
            on_ground(e.where + r * glm::vec2(std::cos(a), std::sin(a)), 0.02f));
        circle.colors.push_back({1.0f, 0.3f, 0.25f, 1.0f});
      }
      out.strokes.push_back(std::move(circle));
      const bool ok_a = e.a >= 0 && e.a < static_cast<int>(scene.characters.size());
      const bool ok_y = e.yielder >= 0 && e.yielder < static_cast<int>(scene.characters.size());
      if (ok_a && ok_y) {
        char buf[160];
        std::snprintf(buf, sizeof(buf), "collision at %.1f s: %s yielded (%s)", e.predicted,
                      scene.characters[static_cast<size_t>(e.yielder)].character.c_str(),
                      cd::AvoidanceName(e.strategy));
        out.labels.push_back(
            {on_ground(e.where + glm::vec2(r, 0.0f), 0.02f), {1.0f, 0.55f, 0.5f, 1.0f}, buf});
      }
    }
  }

  for (size_t i = 0; i < scene.props.size(); ++i) {
    const cd::DirectProp& p = scene.props[i];
    const bool sel =
        tool.selected.kind == DirectPick::Kind::kProp && tool.selected.index == static_cast<int>(i);
    const float c = std::cos(p.yaw), s = std::sin(p.yaw);
    // Local X = (cos, -sin), local Z = (sin, cos), as DirectProp::Contains.
    const glm::vec2 ax(c, -s), az(s, c);
    DirectDrawing::Stroke box;
    box.width = sel ? 3.0f : 2.0f;
    box.closed = true;
    const glm::vec4 color = sel ? kSelected : glm::vec4(0.95f, 0.8f, 0.35f, 1.0f);
    for (glm::vec2 k : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)}) {
      box.points.push_back(
          on_ground(p.xz + 0.5f * k.x * p.width * ax + 0.5f * k.y * p.depth * az, 0.015f));
      box.colors.push_back(color);
    }
    out.strokes.push_back(std::move(box));
    out.dots.push_back({on_ground(p.xz), color, sel ? 6.0f : 4.0f});
    out.labels.push_back({on_ground(p.xz), color, p.name});
  }

  for (size_t c = 0; c < scene.characters.size(); ++c) {
    const cd::DirectedCharacter& ch = scene.characters[c];
    DirectDrawing::Stroke line;
    line.width = 2.0f;
    for (const cd::PathPoint& p : ch.path) {
      line.points.push_back(on_ground(p.xz, 0.02f));
      line.colors.push_back(kPathColor);
    }
    out.strokes.push_back(std::move(line));
    for (size_t i = 0; i < ch.path.size(); ++i) {
      const bool sel = tool.selected.kind == DirectPick::Kind::kPoint &&
                       tool.selected.character == static_cast<int>(c) &&
                       tool.selected.index == static_cast<int>(i);
      out.dots.push_back({on_ground(ch.path[i].xz, 0.02f), sel ? kSelected : kPathColor,
                          sel ? 7.0f : (i == 0 ? 5.0f : 4.0f)});
    }
    out.labels.push_back({on_ground(ch.path.front().xz, 0.02f), kPathColor, ch.character});
  }
  // Each handshake: a ring where the pair meets, a dot to drag, who and how long.
  for (size_t i = 0; i < scene.collaborations.size(); ++i) {
    const cd::Collaboration& h = scene.collaborations[i];
    const bool sel = tool.selected.kind == DirectPick::Kind::kHandshake &&
                     tool.selected.index == static_cast<int>(i);
    const glm::vec4 color = sel ? kSelected : ModeColor(cd::Mode::kHandshake);
    DirectDrawing::Stroke ring;
    ring.width = sel ? 3.0f : 2.0f;
    ring.closed = true;
    for (int k = 0; k < 32; ++k) {
      const float a = 6.2831853f * k / 32.0f;
      ring.points.push_back(on_ground(h.xz + 0.35f * glm::vec2(std::cos(a), std::sin(a)), 0.02f));
      ring.colors.push_back(color);
    }
    out.strokes.push_back(std::move(ring));
    out.dots.push_back({on_ground(h.xz, 0.02f), color, sel ? 7.0f : 5.0f});
    char buf[160];
    std::snprintf(buf, sizeof(buf), "%s + %s shake hands (%.1f s)", h.a.c_str(), h.b.c_str(),
                  h.duration);
    out.labels.push_back({on_ground(h.xz + glm::vec2(0.35f, 0.0f), 0.02f), color, buf});
  }
  if (tool.pending()) out.dots.push_back({on_ground(*tool.pending(), 0.02f), kSelected, 6.0f});
  return out;
}

void AddDirectOverlays(EditorState& s) {
  DirectTool& tool = s.direct_tool();
  if (!tool.active && !s.direct_open) return;
  auto scene = tool.Shown(s);
  if (!scene) return;
  auto it = s.project.extensions.find(cd::kExtensionName);
  const bool current = tool.solved != nullptr && it != s.project.extensions.end() &&
                       it->second == tool.solved->document && !tool.dragging();
  DirectDrawing d = BuildDirectDrawing(*scene, tool, current);
  for (DirectDrawing::Stroke& st : d.strokes) {
    GroundStroke g;
    g.points = std::move(st.points);
    g.colors = std::move(st.colors);
    g.width = 0.015f * st.width;
    g.closed = st.closed;
    s.overlays.ground.push_back(std::move(g));
  }
}

}  // namespace kinevo::ui
