#include "ui/script/ui_script.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <algorithm>
#include <chrono>
#include <csignal>
#include <thread>

#include <OpenImageIO/imageio.h>

#include "core/curve/curve.h"
#include "core/curve/curve_names.h"
#include "core/direct/direct_scene.h"
#include "core/project/project_io.h"
#include "session/evolution/evolution_document.h"
#include "ui/edit/rules_edits.h"
#include "ui/backend/key_input.h"
#include "ui/crowd/crowd_player.h"
#include "ui/mogen/mogen_workspace.h"
#include "ui/script/monkey.h"
#include "ui/view/view_overlays.h"

namespace kinevo::ui {

namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// "left" / "right" / "middle" -> ImGui button index; -1 otherwise.
int ButtonIndex(const std::string& name) {
  if (name == "left") return 0;
  if (name == "right") return 1;
  if (name == "middle") return 2;
  return -1;
}

}  // namespace

core::Status ParseKeyChord(const std::string& text, KeyChord* chord, bool modifiers_only) {
  *chord = {};
  std::string rest = Lower(text);
  while (!rest.empty()) {
    const size_t plus = rest.find('+', 1);
    const std::string part = rest.substr(0, plus);
    rest = plus == std::string::npos ? "" : rest.substr(plus + 1);
    if (part == "ctrl" || part == "control") {
      chord->ctrl = true;
    } else if (part == "shift") {
      chord->shift = true;
    } else if (part == "alt") {
      chord->alt = true;
    } else if (chord->key != Key::kNone || !rest.empty() || modifiers_only) {
      return core::Status::Error("'" + text + "': '" + part +
                                 (modifiers_only
                                      ? "' is not a modifier (ctrl, shift, alt)"
                                      : "' must be the last part, after ctrl / shift / alt"));
    } else {
      const std::optional<Key> key = KeyFromScriptName(part);
      if (key) chord->key = *key;
      if (!key) {
        return core::Status::Error("'" + text + "': unknown key '" + part +
                                   "' (a-z, 0-9, f1-f12, home, end, delete, backspace, escape, "
                                   "enter, space, tab, left, right, up, down, pageup, pagedown)");
      }
    }
  }
  if (chord->key == Key::kNone && !modifiers_only)
    return core::Status::Error("'" + text + "' names no key");
  return core::Status::Ok();
}

std::vector<std::string> NearAnchors(const std::map<std::string, glm::vec2>& anchors,
                                     const std::string& name, size_t count) {
  std::vector<std::pair<std::pair<long, size_t>, std::string>> scored;
  for (const auto& [a, p] : anchors) {
    (void)p;
    size_t prefix = 0;
    while (prefix < a.size() && prefix < name.size() && a[prefix] == name[prefix]) ++prefix;
    scored.push_back({{-static_cast<long>(prefix), EditDistance(a, name)}, a});
  }
  std::sort(scored.begin(), scored.end());
  std::vector<std::string> out;
  for (size_t i = 0; i < scored.size() && i < count; ++i) out.push_back(scored[i].second);
  return out;
}

UiScript::UiScript() = default;
UiScript::~UiScript() = default;

namespace {

// Where two project texts first differ, with a little context, for
// `assert_project` and the monkey's autosave check.
std::string FirstDifference(const std::string& a, const std::string& b) {
  size_t i = 0;
  while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
  const size_t from = i < 40 ? 0 : i - 40;
  return "they differ at character " + std::to_string(i) + ": '" + a.substr(from, 80) + "' vs '" +
         b.substr(from, 80) + "'";
}

}  // namespace

core::Status UiScript::MonkeyStep(EditorState& s) {
  const std::string where =
      "monkey seed " + std::to_string(monkey_seed_) + " step " + std::to_string(monkey_done_);
  if (monkey_done_ > 0) {
    if (core::Status ok = s.CheckInvariants(); !ok) {
      return core::Status::Error(where + " (after '" + monkey_last_ + "'): " + ok.message());
    }
    // Every 500 steps: the autosave of this state must load back as it is.
    if (monkey_done_ % 500 == 0) {
      const std::string file = (std::filesystem::temp_directory_path() /
                                ("kinevo-monkey-" + std::to_string(monkey_seed_) + ".kinevo"))
                                   .string();
      const std::string recovery = core::RecoveryPathFor(file);
      core::Status saved = core::SaveRecovery(s.project, file);
      core::Expected<core::Project> back =
          saved ? core::LoadProject(recovery) : core::Expected<core::Project>(saved);
      std::error_code ec;
      std::filesystem::remove(recovery, ec);
      if (!back)
        return core::Status::Error(where + ": the autosave does not load: " + back.message());
      const std::string now = core::ProjectToJson(s.project), loaded = core::ProjectToJson(*back);
      if (now != loaded) {
        return core::Status::Error(
            where + ": the autosave loads as another project: " + FirstDifference(now, loaded));
      }
    }
  }
  if (monkey_done_ == monkey_steps_) {
    std::printf("monkey: seed %llu, %lld steps, every invariant held\n",
                static_cast<unsigned long long>(monkey_seed_),
                static_cast<long long>(monkey_done_));
    std::fflush(stdout);
    monkey_.reset();
    s.monkey_active = false;
    return core::Status::Ok();
  }
  const ImVec2 size = ImGui::GetIO().DisplaySize;
  MonkeyAction action = monkey_->Next(glm::vec2(size.x, size.y), s.anchors);
  monkey_last_ = std::move(action.description);
  for (InputFrame& f : action.frames) pending_.push_back(std::move(f));
  owns_mouse_ = true;
  ++monkey_done_;
  if (monkey_done_ % 1000 == 0) {
    std::printf("monkey: %lld / %lld steps\n", static_cast<long long>(monkey_done_),
                static_cast<long long>(monkey_steps_));
    std::fflush(stdout);
  }
  return core::Status::Ok();
}

core::Status UiScript::Load(const std::string& file) {
  std::ifstream in(file);
  if (!in) return core::Status::Error("cannot read the script '" + file + "'");
  file_ = file;
  lines_.clear();
  for (std::string line; std::getline(in, line);) lines_.push_back(line);
  next_ = 0;
  return core::Status::Ok();
}

core::Status UiScript::Step(EditorState& s, std::string* screenshot) {
  has_current_ = false;
  if (!wait_anchor_.empty()) {
    if (s.anchors.count(wait_anchor_) != 0) {
      wait_anchor_.clear();
      return core::Status::Ok();
    }
    if (std::chrono::steady_clock::now() < wait_deadline_) return core::Status::Ok();
    glm::vec2 p;
    const std::string name = wait_anchor_;
    wait_anchor_.clear();
    char seconds[32];
    std::snprintf(seconds, sizeof(seconds), "%g", wait_seconds_);
    return core::Status::Error("wait_anchor: still waiting after " + std::string(seconds) + " s; " +
                               ResolveAnchor(s, name, &p).message());
  }
  if (pending_.empty() && monkey_) {
    if (core::Status st = MonkeyStep(s); !st) {
      monkey_.reset();
      s.monkey_active = false;
      return st;
    }
    if (pending_.empty()) return core::Status::Ok();  // it just finished
  }
  if (pending_.empty()) {
    if (next_ >= lines_.size()) return core::Status::Ok();
    const std::string& line = lines_[next_++];
    core::Status st = RunLine(s, line, screenshot);
    if (!st || pending_.empty()) return st;
  }
  // An input command in progress: this frame's input. Anchors resolve now,
  // from the frame just drawn, so a click follows a menu that moved.
  current_ = pending_.front();
  pending_.pop_front();
  if (!current_.anchor.empty()) {
    if (core::Status st = ResolveAnchor(s, current_.anchor, &current_.mouse); !st) {
      pending_.clear();
      return st;
    }
  }
  if (current_.move) mouse_ = current_.mouse;
  has_current_ = true;
  return core::Status::Ok();
}

void UiScript::ApplyInput(ImGuiIO& io) {
  if (held_key_ >= 0) io.KeysDown[held_key_] = false;
  held_key_ = -1;
  const KeyChord none;
  const KeyChord& chord = has_current_ ? current_.key : none;
  if (chord.ctrl || chord.shift || chord.alt || chord.key != Key::kNone) owns_keys_ = true;
  if (owns_keys_) {
    io.KeysDown[ImGuiKeyIndex(Key::kLeftCtrl)] = io.KeyCtrl = chord.ctrl;
    io.KeysDown[ImGuiKeyIndex(Key::kLeftShift)] = io.KeyShift = chord.shift;
    io.KeysDown[ImGuiKeyIndex(Key::kLeftAlt)] = io.KeyAlt = chord.alt;
    if (chord.key != Key::kNone) {
      held_key_ = ImGuiKeyIndex(chord.key);
      io.KeysDown[held_key_] = true;
    }
  }
  if (owns_mouse_) {
    io.MousePos = ImVec2(mouse_.x, mouse_.y);
    for (int b = 0; b < 3; ++b) io.MouseDown[b] = has_current_ && current_.buttons[b];
  }
  if (has_current_) {
    for (char c : current_.text) io.AddInputCharacter(static_cast<unsigned char>(c));
  }
  if (has_current_) io.MouseWheel += current_.wheel;
  has_current_ = false;
}

core::Status UiScript::ResolveAnchor(const EditorState& s, const std::string& name,
                                     glm::vec2* p) const {
  auto it = s.anchors.find(name);
  if (it != s.anchors.end()) {
    *p = it->second;
    return core::Status::Ok();
  }
  std::string near;
  for (const std::string& a : NearAnchors(s.anchors, name)) near += (near.empty() ? "" : ", ") + a;
  return core::Status::Error(
      "no anchor '" + name + "' on screen" +
      (near.empty() ? std::string(" (none published)") : " (nearest: " + near + ")"));
}

core::Status UiScript::ReadPoint(const EditorState& s, std::istream& in, glm::vec2* p,
                                 std::string* anchor) const {
  std::string a;
  if (!(in >> a)) return core::Status::Error("needs a point: X Y or @anchor");
  if (a.rfind("@ground:", 0) == 0) {
    // direct (pathui): a ground point X,Z in metres, where the viewport's
    // camera shows it now (not re-read while the input runs).
    glm::vec2 g;
    char comma = 0;
    std::istringstream xz(a.substr(8));
    if (!(xz >> g.x >> comma >> g.y) || comma != ',')
      return core::Status::Error("'" + a + "' is not @ground:X,Z");
    const EditorLayout& l = s.layout;
    const glm::mat4 vp =
        s.camera.Projection(l.view_size.x / std::max(l.view_size.y, 1.0f)) * s.camera.View();
    if (!ProjectToViewport(vp, glm::vec3(g.x, 0.0f, g.y), l.view_pos, l.view_size, p))
      return core::Status::Error("'" + a + "' is behind the camera");
    if (anchor) anchor->clear();
    return core::Status::Ok();
  }
  if (a[0] == '@') {
    if (anchor) *anchor = a.substr(1);
    return ResolveAnchor(s, a.substr(1), p);
  }
  std::string b;
  char* end = nullptr;
  p->x = std::strtof(a.c_str(), &end);
  if (end == a.c_str() || *end != '\0')
    return core::Status::Error("'" + a + "' is not X Y or @anchor");
  if (!(in >> b)) return core::Status::Error("'" + a + "' needs a Y after it");
  p->y = std::strtof(b.c_str(), &end);
  if (end == b.c_str() || *end != '\0') return core::Status::Error("'" + b + "' is not a number");
  if (anchor) anchor->clear();
  return core::Status::Ok();
}

core::Status UiScript::RunLine(EditorState& s, const std::string& line, std::string* screenshot) {
  std::istringstream in(line);
  std::string cmd;
  if (!(in >> cmd) || cmd[0] == '#') return core::Status::Ok();
  std::string a, b;
  auto need = [&](std::string& v, const char* what) {
    if (!(in >> v)) return core::Status::Error("'" + cmd + "' needs " + what);
    return core::Status::Ok();
  };
  auto number = [&](const std::string& v, float* out) {
    char* end = nullptr;
    *out = std::strtof(v.c_str(), &end);
    if (end == v.c_str() || *end != '\0') {
      return core::Status::Error("'" + v + "' is not a number");
    }
    return core::Status::Ok();
  };
  auto dof_of = [&](const std::string& name, int* dof) {
    if (s.selection.character < 0) return core::Status::Error("no joint is selected");
    *dof = s.project.scene.characters[s.selection.character].skeleton.FindDof(name);
    if (*dof < 0) {
      return core::Status::Error("the selected character has no DOF '" + name + "'");
    }
    return core::Status::Ok();
  };
  core::Status st;
  float v = 0.0f;
  int dof = -1;
  // Reads `DOF K` into a, b and dof: key K (0-based) of DOF's curve in the
  // current clip, for the assert_* commands on one key.
  // Curve::key returns a copy (a sampled capture holds no Key objects): the
  // assert_* commands read this one.
  core::Key key_value;
  auto key_of = [&](const core::Key** key) {
    core::Status r;
    if (!(r = need(a, "a DOF name")) || !(r = need(b, "a key index (0-based)")) ||
        !(r = number(b, &v)) || !(r = dof_of(a, &dof))) {
      return r;
    }
    const core::Clip* clip = s.CurrentClip();
    const int ch = clip ? clip->FindChannel(a) : -1;
    const int count = ch < 0 ? 0 : clip->channels[ch].curve.KeyCount();
    const int k = static_cast<int>(v);
    if (k < 0 || k >= count) {
      return core::Status::Error(cmd + " " + a + ": no key " + b + " (the channel has " +
                                 std::to_string(count) + " keys)");
    }
    key_value = clip->channels[ch].curve.key(k);
    *key = &key_value;
    return core::Status::Ok();
  };
  if (cmd == "select") {
    if (!(st = need(a, "a joint name"))) return st;
    if (!s.SelectJointByName(a)) return core::Status::Error("no joint '" + a + "'");
  } else if (cmd == "clip") {
    if (!(st = need(a, "a clip name or -"))) return st;
    int c = a == "-" ? -1 : s.project.FindClip(a);
    if (a != "-" && c < 0) return core::Status::Error("no clip '" + a + "'");
    s.SwitchClip(c);
  } else if (cmd == "time" || cmd == "frame") {
    if (!(st = need(a, "a number")) || !(st = number(a, &v))) return st;
    s.ChangeTime(cmd == "time" ? v : s.TimeStart() + v / s.FrameRate());
  } else if (cmd == "set") {
    if (!(st = need(a, "a DOF name")) || !(st = need(b, "a value")) || !(st = number(b, &v)) ||
        !(st = dof_of(a, &dof))) {
      return st;
    }
    const core::Dof& d = s.project.scene.characters[s.selection.character].skeleton.dof(dof);
    s.overrides[{s.selection.character, dof}] =
        d.Clamp(core::IsRotation(d.kind) ? v / kRadToDeg : v);
    s.EvaluatePoses();
  } else if (cmd == "key") {
    s.EvaluatePoses();
    size_t before = s.undo.size();
    uint64_t rev = s.undo.revision();
    if (in >> a) {
      if (!(st = dof_of(a, &dof))) return st;
      s.KeyDof(dof);
    } else {
      s.KeySelectedJoint();
    }
    if (s.undo.revision() == rev && s.undo.size() == before) {
      return core::Status::Error("no key was inserted: " + s.status);
    }
  } else if (cmd == "delete") {
    uint64_t rev = s.undo.revision();
    s.DeleteKeysAtFrame();
    if (s.undo.revision() == rev) return core::Status::Error("no key was deleted: " + s.status);
  } else if (cmd == "undo") {
    if (!s.undo.CanUndo()) return core::Status::Error("nothing to undo");
    s.Undo();
  } else if (cmd == "redo") {
    if (!s.undo.CanRedo()) return core::Status::Error("nothing to redo");
    s.Redo();
  } else if (cmd == "play") {
    if (!(st = need(a, "a frame count")) || !(st = number(a, &v))) return st;
    for (int i = 0; i < static_cast<int>(v); ++i) s.Advance(1.0f / s.FrameRate());
  } else if (cmd == "save" || cmd == "open") {
    if (!(st = need(a, "a path"))) return st;
    if (!(cmd == "save" ? s.Save(a) : s.Open(a))) return core::Status::Error(s.status);
  } else if (cmd == "screenshot") {
    if (!(st = need(a, "a path"))) return st;
    *screenshot = a;
    last_screenshot_ = a;
  } else if (cmd == "assert_keys") {
    if (!(st = need(a, "a DOF name")) || !(st = need(b, "a count")) || !(st = number(b, &v)) ||
        !(st = dof_of(a, &dof))) {
      return st;
    }
    const core::Clip* clip = s.CurrentClip();
    int ch = clip ? clip->FindChannel(a) : -1;
    int n = ch >= 0 ? static_cast<int>(clip->channels[ch].curve.keys().size()) : 0;
    if (n != static_cast<int>(v)) {
      return core::Status::Error("assert_keys " + a + ": " + std::to_string(n) +
                                 " keys, expected " + b);
    }
  } else if (cmd == "assert_swing") {  // secondary: DOF's curve spans at least MIN (degrees / m)
    if (!(st = need(a, "a DOF name")) || !(st = need(b, "a minimum")) || !(st = number(b, &v)) ||
        !(st = dof_of(a, &dof))) {
      return st;
    }
    const core::Clip* clip = s.CurrentClip();
    const int ch = clip ? clip->FindChannel(a) : -1;
    if (ch < 0) return core::Status::Error("assert_swing " + a + ": the clip has no such channel");
    const core::Dof& d = s.project.scene.characters[s.selection.character].skeleton.dof(dof);
    float lo = 1e30f, hi = -1e30f;
    for (int f = 0; f < clip->FrameCount(); ++f) {
      const float t = std::min(f / clip->frame_rate, clip->duration);
      const float x = core::EvaluateChannel(clip->channels[ch], clip->frame_rate, t) *
                      (core::IsRotation(d.kind) ? kRadToDeg : 1.0f);
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    if (!(hi - lo >= v)) {
      return core::Status::Error("assert_swing " + a + ": spans " + std::to_string(hi - lo) +
                                 ", expected at least " + b);
    }
  } else if (cmd == "assert_modifiers") {  // modifiers: DOF's channel has N modifiers
    if (!(st = need(a, "a DOF name")) || !(st = need(b, "a count")) || !(st = number(b, &v)) ||
        !(st = dof_of(a, &dof))) {
      return st;
    }
    const core::Clip* clip = s.CurrentClip();
    const int ch = clip ? clip->FindChannel(a) : -1;
    const int n = ch >= 0 ? static_cast<int>(clip->channels[ch].modifiers.size()) : 0;
    if (n != static_cast<int>(v)) {
      return core::Status::Error("assert_modifiers " + a + ": " + std::to_string(n) +
                                 " modifiers, expected " + b);
    }
  } else if (cmd == "curve_snapshot" || cmd == "assert_curve_changed") {
    // modifiers: remember DOF's curve as it plays (keys, then modifiers) at
    // every frame of the clip; it differs (1) / not (0) from that now.
    if (!(st = need(a, "a DOF name")) || !(st = dof_of(a, &dof))) return st;
    if (cmd == "assert_curve_changed" && !(st = need(b, "0 or 1"))) return st;
    const core::Clip* clip = s.CurrentClip();
    const int ch = clip ? clip->FindChannel(a) : -1;
    if (ch < 0) return core::Status::Error(cmd + " " + a + ": the clip has no such channel");
    std::vector<float> values;
    for (int f = 0; f < clip->FrameCount(); ++f) {
      const float t = std::min(f / clip->frame_rate, clip->duration);
      values.push_back(core::EvaluateChannel(clip->channels[ch], clip->frame_rate, t));
    }
    if (cmd == "curve_snapshot") {
      curve_snapshot_ = std::move(values);
    } else {
      if (curve_snapshot_.empty()) {
        return core::Status::Error("assert_curve_changed: no curve_snapshot");
      }
      float moved = values.size() == curve_snapshot_.size() ? 0.0f : 1e9f;
      for (size_t i = 0; i < values.size() && i < curve_snapshot_.size(); ++i) {
        moved = std::max(moved, std::fabs(values[i] - curve_snapshot_[i]));
      }
      // 2e-4: above a bake's tolerance (1e-4), far below a modifier's change.
      if ((moved > 2e-4f) != (b != "0")) {
        char buf[120];
        std::snprintf(buf, sizeof(buf), "assert_curve_changed %s: moved by %.5f at most", a.c_str(),
                      moved);
        return core::Status::Error(buf);
      }
    }
  } else if (cmd == "assert_direct_points") {
    // direct (pathui): CHARACTER N: its path in the "direct" document has N
    // points (0: it is not directed).
    if (!(st = need(a, "a character")) || !(st = need(b, "a count")) || !(st = number(b, &v)))
      return st;
    size_t n = 0;
    auto it = s.project.extensions.find(core::direct::kExtensionName);
    if (it != s.project.extensions.end()) {
      auto scene = core::direct::ReadDirectScene(it->second, "direct");
      if (!scene.ok()) return core::Status::Error("assert_direct_points: " + scene.message());
      const int d = scene->FindCharacter(a);
      if (d >= 0) n = scene->characters[static_cast<size_t>(d)].path.size();
    }
    if (n != static_cast<size_t>(v)) {
      return core::Status::Error("assert_direct_points " + a + ": " + std::to_string(n) +
                                 " points, expected " + b);
    }
  } else if (cmd == "assert_direct_table") {
    // directui: MODE INPUT NEXT: the "direct" document's mode table sends a
    // character in MODE that perceives INPUT to NEXT.
    std::string c;
    if (!(st = need(a, "a motion mode")) || !(st = need(b, "an input")) ||
        !(st = need(c, "the next mode")))
      return st;
    auto from = core::direct::ParseMode(a);
    auto input = core::direct::ParseInput(b);
    auto to = core::direct::ParseMode(c);
    if (!from || !input || !to)
      return core::Status::Error("assert_direct_table: unknown mode or input in '" + a + " " + b +
                                 " " + c + "'");
    core::direct::ModeTable table = core::direct::ModeTable::Default();
    auto it = s.project.extensions.find(core::direct::kExtensionName);
    if (it != s.project.extensions.end()) {
      auto scene = core::direct::ReadDirectScene(it->second, "direct");
      if (!scene.ok()) return core::Status::Error("assert_direct_table: " + scene.message());
      table = scene->table;
    }
    if (table.Next(*from, *input) != *to)
      return core::Status::Error("assert_direct_table: " + a + " seeing " + b + " goes to " +
                                 core::direct::ModeName(table.Next(*from, *input)) + ", expected " +
                                 c);
  } else if (cmd == "assert_direct_handshakes") {
    // directui: N: the "direct" document has N handshakes.
    if (!(st = need(a, "a count")) || !(st = number(a, &v))) return st;
    size_t n = 0;
    auto it = s.project.extensions.find(core::direct::kExtensionName);
    if (it != s.project.extensions.end()) {
      auto scene = core::direct::ReadDirectScene(it->second, "direct");
      if (!scene.ok()) return core::Status::Error("assert_direct_handshakes: " + scene.message());
      n = scene->collaborations.size();
    }
    if (n != static_cast<size_t>(v))
      return core::Status::Error("assert_direct_handshakes: " + std::to_string(n) +
                                 " handshakes, expected " + a);
  } else if (cmd == "assert_direct_root") {
    // direct (pathui): CHARACTER TOL: at the end of its solved clip the
    // character's root is within TOL m (on the ground) of its path's last point.
    if (!(st = need(a, "a directed character")) || !(st = need(b, "a tolerance in metres")) ||
        !(st = number(b, &v))) {
      return st;
    }
    auto it = s.project.extensions.find(core::direct::kExtensionName);
    if (it == s.project.extensions.end())
      return core::Status::Error("assert_direct_root: the project directs nothing");
    auto scene = core::direct::ReadDirectScene(it->second, "direct");
    if (!scene.ok()) return core::Status::Error("assert_direct_root: " + scene.message());
    const int d = scene->FindCharacter(a);
    if (d < 0) return core::Status::Error("assert_direct_root: " + a + " is not directed");
    const std::string clip_name = scene->clip_prefix + a;
    const int k = s.project.FindClip(clip_name);
    if (k < 0) return core::Status::Error("assert_direct_root: no clip " + clip_name + " (Solve)");
    int c = -1;
    for (size_t i = 0; i < s.project.scene.characters.size(); ++i)
      if (s.project.scene.characters[i].name == a) c = static_cast<int>(i);
    if (c < 0) return core::Status::Error("assert_direct_root: no character " + a);
    // Half a frame before the end: a looping timeline would wrap the end to 0.
    s.ChangeTime(s.project.clips[static_cast<size_t>(k)].duration - 0.5f / s.FrameRate());
    s.EvaluatePoses();
    const core::Character& ch = s.project.scene.characters[static_cast<size_t>(c)];
    std::vector<glm::mat4> model(static_cast<size_t>(ch.skeleton.JointCount()));
    ch.skeleton.Forward(s.poses[static_cast<size_t>(c)], model);
    const glm::mat4 node = ch.node >= 0
                               ? s.project.scene.WorldMatrices()[static_cast<size_t>(ch.node)]
                               : glm::mat4(1.0f);
    const glm::vec3 root = glm::vec3(node * model[0][3]);
    const glm::vec2 end = scene->characters[static_cast<size_t>(d)].path.back().xz;
    const float miss = glm::distance(glm::vec2(root.x, root.z), end);
    std::printf("direct root %s at %.2f s: (%.3f, %.3f), %.3f m from its last point (%.2f, %.2f)\n",
                a.c_str(), s.time, root.x, root.z, miss, end.x, end.y);
    std::fflush(stdout);
    if (!(miss <= v)) {
      char buf[200];
      std::snprintf(buf, sizeof(buf),
                    "assert_direct_root %s: the root ends %.3f m from the path's last point "
                    "(%.2f, %.2f), over %s m",
                    a.c_str(), miss, end.x, end.y, b.c_str());
      return core::Status::Error(buf);
    }
  } else if (cmd == "assert_clip" || cmd == "assert_no_clip") {  // evolve: a kept clip
    if (!(st = need(a, "a clip name"))) return st;
    const auto it = std::find_if(s.project.clips.begin(), s.project.clips.end(),
                                 [&](const core::Clip& c) { return c.name == a; });
    if (cmd == "assert_no_clip") {
      if (it != s.project.clips.end())
        return core::Status::Error("assert_no_clip: '" + a + "' exists");
    } else {
      if (it == s.project.clips.end())
        return core::Status::Error("assert_clip: no clip '" + a + "'");
      size_t keys = 0;
      for (const core::Channel& c : it->channels) keys += c.curve.keys().size();
      // assert_clip NAME [MIN_KEYS]: at least that many keys over its channels (1).
      float min_keys = 1;
      if (in >> b && !(st = number(b, &min_keys))) return st;
      if (b.empty()) b = "1";
      if (keys < static_cast<size_t>(min_keys)) {
        return core::Status::Error("assert_clip " + a + ": " + std::to_string(keys) +
                                   " keys, expected at least " + b);
      }
    }
  } else if (cmd == "assert_crowd") {
    // assert_crowd AGENTS MIN_TRAVEL MIN_GAP: the crowd plays AGENTS agents
    // that have walked MIN_TRAVEL metres from their spawn on average, and no
    // two centres are closer than MIN_GAP metres.
    std::string c;
    float agents = 0, travel = 0, gap = 0;
    if (!(st = need(a, "an agent count")) || !(st = number(a, &agents))) return st;
    if (!(st = need(b, "a mean travel in metres")) || !(st = number(b, &travel))) return st;
    if (!(st = need(c, "a minimum gap in metres")) || !(st = number(c, &gap))) return st;
    const CrowdPlayer& crowd = s.crowd();
    if (!crowd.has_crowd())
      return core::Status::Error("assert_crowd: no crowd plays" +
                                 (crowd.error().empty() ? "" : " (" + crowd.error() + ")"));
    const CrowdStats st2 = crowd.Stats();
    char text[200];
    std::snprintf(text, sizeof text, "%d agents, mean travel %.2f m, closest pair %.3f m",
                  st2.agents, st2.mean_travel, st2.min_distance);
    if (st2.agents != static_cast<int>(agents) || st2.mean_travel < travel ||
        st2.min_distance < gap) {
      return core::Status::Error("assert_crowd: " + std::string(text) + "; expected " + a +
                                 " agents, travel >= " + b + " m, gap >= " + c + " m");
    }
    s.Log(std::string("assert_crowd: ") + text);
  } else if (cmd == "assert_evolution") {
    // assert_evolution GENERATION RANKED: the evolution saved in the project
    // (extensions "evolution") shows that GA generation with that many
    // candidates ranked by the user.
    if (!(st = need(a, "a generation")) || !(st = need(b, "a ranking size"))) return st;
    float generation = 0, ranked = 0;
    if (!(st = number(a, &generation)) || !(st = number(b, &ranked))) return st;
    const auto it = s.project.extensions.find("evolution");
    if (it == s.project.extensions.end()) {
      return core::Status::Error("assert_evolution: the project has no evolution session");
    }
    core::Expected<session::EvolutionDocument> doc =
        session::EvolutionDocumentFromText(it->second, "extensions/evolution");
    if (!doc) return doc.status();
    if (doc->current < 0 || doc->current >= static_cast<int>(doc->records.size())) {
      return core::Status::Error("assert_evolution: no current generation");
    }
    const session::EvolutionRecord& r = doc->records[doc->current];
    if (r.generation != static_cast<int>(generation) ||
        r.ranking.size() != static_cast<size_t>(ranked)) {
      return core::Status::Error("assert_evolution: generation " + std::to_string(r.generation) +
                                 " with " + std::to_string(r.ranking.size()) +
                                 " ranked, expected " + a + " with " + b);
    }
  } else if (cmd == "assert_workspace") {  // layout, evolve or mogen
    if (!(st = need(a, "layout, evolve or mogen"))) return st;
    const std::string now = s.workspace == Workspace::kEvolve  ? "evolve"
                            : s.workspace == Workspace::kMogen ? "mogen"
                                                               : "layout";
    if (now != a) return core::Status::Error("assert_workspace: " + now + ", expected " + a);
  } else if (cmd == "assert_mogen") {  // mogen: the mode is MODE [with at least N run steps]
    if (!(st = need(a, "idle, train, supervise or autopilot"))) return st;
    MogenWorkspace& ws = s.mogen();
    ws.Sync(s);
    if (a != MogenModeName(ws.mode())) {
      return core::Status::Error("assert_mogen: " + std::string(MogenModeName(ws.mode())) +
                                 ", expected " + a +
                                 (ws.error().empty() ? "" : " (" + ws.error() + ")"));
    }
    if (in >> b) {
      if (!(st = number(b, &v))) return st;
      if (ws.run_steps() < static_cast<int64_t>(v)) {
        return core::Status::Error("assert_mogen " + a + ": " + std::to_string(ws.run_steps()) +
                                   " steps, expected at least " + b);
      }
    }
    std::printf("mogen %s %lld steps, %d recorded, %zu ghosts\n", MogenModeName(ws.mode()),
                static_cast<long long>(ws.run_steps()), ws.recorded_steps(),
                s.overlays.ghosts.size());
    std::fflush(stdout);
  } else if (cmd == "assert_mogen_memory") {  // mogen: at least N steps learned
    if (!(st = need(a, "a step count")) || !(st = number(a, &v))) return st;
    MogenWorkspace& ws = s.mogen();
    ws.Sync(s);
    if (ws.trained_steps() < static_cast<int64_t>(v)) {
      return core::Status::Error("assert_mogen_memory: " + std::to_string(ws.trained_steps()) +
                                 " steps learned, expected at least " + a);
    }
  } else if (cmd == "assert_mogen_driven") {  // mogen: DOF is driven (1) or completed (0)
    if (!(st = need(a, "a DOF name")) || !(st = need(b, "0 or 1"))) return st;
    MogenWorkspace& ws = s.mogen();
    ws.Sync(s);
    if (ws.character() < 0) return core::Status::Error("assert_mogen_driven: no character");
    const int d =
        s.project.scene.characters[static_cast<size_t>(ws.character())].skeleton.FindDof(a);
    if (d < 0) return core::Status::Error("assert_mogen_driven: no DOF " + a);
    const bool driven = ws.driven()[static_cast<size_t>(d)] != 0;
    if (driven != (b != "0")) {
      return core::Status::Error("assert_mogen_driven " + a + ": " +
                                 (driven ? "driven" : "completed") + ", expected " +
                                 (b != "0" ? "driven" : "completed"));
    }
  } else if (cmd == "assert_mogen_ghosts") {  // mogen: at least N ghosts drawn last frame
    if (!(st = need(a, "a count")) || !(st = number(a, &v))) return st;
    if (s.overlays.ghosts.size() < static_cast<size_t>(v)) {
      return core::Status::Error(
          "assert_mogen_ghosts: " + std::to_string(s.overlays.ghosts.size()) +
          " ghosts, expected at least " + a);
    }
  } else if (cmd == "assert_mogen_record") {  // mogen: CLIP holds the last run, key for key
    if (!(st = need(a, "a clip name"))) return st;
    MogenWorkspace& ws = s.mogen();
    const int k = s.project.FindClip(a);
    if (k < 0) return core::Status::Error("assert_mogen_record: no clip " + a);
    const core::Clip& clip = s.project.clips[static_cast<size_t>(k)];
    if (ws.character() < 0) return core::Status::Error("assert_mogen_record: no character");
    const core::Skeleton& sk =
        s.project.scene.characters[static_cast<size_t>(ws.character())].skeleton;
    const int steps = ws.recorded_steps();
    if (static_cast<int>(clip.channels.size()) != sk.DofCount()) {
      return core::Status::Error("assert_mogen_record " + a + ": " +
                                 std::to_string(clip.channels.size()) + " channels, expected " +
                                 std::to_string(sk.DofCount()));
    }
    for (const core::Channel& ch : clip.channels) {
      const int d = sk.FindDof(ch.target);
      const auto& keys = ch.curve.keys();
      if (d < 0 || static_cast<int>(keys.size()) != steps) {
        return core::Status::Error("assert_mogen_record " + a + " " + ch.target + ": " +
                                   std::to_string(keys.size()) + " keys, expected " +
                                   std::to_string(steps) + " (one per step)");
      }
      for (int i = 0; i < steps; ++i) {
        if (keys[static_cast<size_t>(i)].value != ws.recorded_pose(i)[static_cast<size_t>(d)]) {
          return core::Status::Error("assert_mogen_record " + a + " " + ch.target + ": key " +
                                     std::to_string(i) + " is not step " + std::to_string(i));
        }
      }
    }
    std::printf("mogen record %s: %d keys on each of %d DOFs\n", a.c_str(), steps, sk.DofCount());
    std::fflush(stdout);
  } else if (cmd == "assert_value") {
    if (!(st = need(a, "a DOF name")) || !(st = need(b, "a value")) || !(st = number(b, &v)) ||
        !(st = dof_of(a, &dof))) {
      return st;
    }
    float tol = 0.01f;
    std::string t;
    if (in >> t && !(st = number(t, &tol))) return st;
    s.EvaluatePoses();
    const core::Dof& d = s.project.scene.characters[s.selection.character].skeleton.dof(dof);
    float actual =
        s.poses[s.selection.character][dof] * (core::IsRotation(d.kind) ? kRadToDeg : 1.0f);
    if (std::abs(actual - v) > tol) {
      return core::Status::Error("assert_value " + a + ": " + std::to_string(actual) +
                                 ", expected " + b);
    }
  } else if (cmd == "sleep") {  // files (helper E): wait real time, e.g. past an autosave
    if (!(st = need(a, "seconds")) || !(st = number(a, &v))) return st;
    std::this_thread::sleep_for(std::chrono::duration<float>(std::clamp(v, 0.0f, 30.0f)));
  } else if (cmd == "crash") {  // files: die like a crash (no cleanup) to test recovery
    std::raise(SIGKILL);
  } else if (cmd == "recovery") {  // files: answer "Recover unsaved changes?"
    if (!(st = need(a, "recover or discard"))) return st;
    if (s.recovery_offer.empty()) return core::Status::Error("no recovery is offered");
    if (a != "recover" && a != "discard") return core::Status::Error("recovery recover|discard");
    s.recovery_answer = a == "recover" ? 1 : -1;
  } else if (cmd == "assert_dirty") {  // files: 1 with unsaved changes, 0 without
    if (!(st = need(a, "0 or 1")) || !(st = number(a, &v))) return st;
    if (s.Dirty() != (v != 0.0f)) {
      return core::Status::Error(std::string("assert_dirty: the project is ") +
                                 (s.Dirty() ? "dirty" : "clean"));
    }
  } else if (cmd == "assert_extension") {  // learn: 1 when project.extensions has NAME, 0 when not
    if (!(st = need(a, "an extension name")) || !(st = need(b, "0 or 1"))) return st;
    const bool has = s.project.extensions.count(a) > 0;
    if (has != (b != "0")) {
      return core::Status::Error("assert_extension " + a + ": the project " +
                                 (has ? "has" : "has no") + " \"" + a + "\" extension");
    }
  } else if (cmd ==
             "assert_rules") {  // rules: the Life board is at GENERATION with POPULATION alive
    if (!(st = need(a, "a generation")) || !(st = need(b, "a population"))) return st;
    float generation = 0, population = 0;
    if (!(st = number(a, &generation)) || !(st = number(b, &population))) return st;
    core::Expected<core::rules::RulesDocument> doc = ProjectRules(s.project);
    if (!doc.ok()) return doc.status();
    if (doc->life.generation != static_cast<int>(generation) ||
        doc->life.grid.Population() != static_cast<int>(population)) {
      return core::Status::Error(
          "assert_rules: generation " + std::to_string(doc->life.generation) + " with " +
          std::to_string(doc->life.grid.Population()) + " alive, expected " + a + " with " + b);
    }
  } else if (cmd == "assert_clip_label") {  // learn: CLIP's label is LABEL (- for none)
    if (!(st = need(a, "a clip")) || !(st = need(b, "a label or -"))) return st;
    const int k = s.project.FindClip(a);
    if (k < 0) return core::Status::Error("assert_clip_label: no clip " + a);
    const std::string& got = s.project.clips[static_cast<size_t>(k)].label;
    const std::string want = b == "-" ? "" : b;
    if (got != want) {
      return core::Status::Error("assert_clip_label " + a + ": '" + got + "', expected '" + want +
                                 "'");
    }
  } else if (cmd == "frame_times") {  // learn: print the last 120 frames' median and longest
    std::vector<float> ms(s.frame_ms.begin(), s.frame_ms.end());
    if (ms.empty()) return core::Status::Error("frame_times: no frames yet");
    std::sort(ms.begin(), ms.end());
    std::printf("frame_times %zu median %.1f ms p95 %.1f ms max %.1f ms\n", ms.size(),
                ms[ms.size() / 2], ms[std::min(ms.size() - 1, ms.size() * 95 / 100)], ms.back());
    std::fflush(stdout);
  } else if (cmd == "assert_view") {  // onion: View > Onion Skin / Motion Paths is on (1) or off
    if (!(st = need(a, "onion or paths")) || !(st = need(b, "0 or 1"))) return st;
    if (a != "onion" && a != "paths") return core::Status::Error("assert_view onion|paths 0|1");
    const ViewOptions& view = s.preferences.view;
    const bool on = a == "onion" ? view.onion.enabled : view.paths.enabled;
    if (on != (b != "0")) {
      return core::Status::Error("assert_view " + a + ": " + (on ? "on" : "off") + ", expected " +
                                 (b != "0" ? "on" : "off"));
    }
  } else if (cmd == "assert_ghosts") {  // onion: the last frame drew N ghosts
    if (!(st = need(a, "a count")) || !(st = number(a, &v))) return st;
    const size_t n = s.overlays.ghosts.size();
    if (n != static_cast<size_t>(v)) {
      return core::Status::Error("assert_ghosts: " + std::to_string(n) + " ghosts, expected " + a);
    }
  } else if (cmd == "path_snapshot") {  // onion: remember the selected joint's motion path
    UpdateMotionPath(s);
    if (s.motion_paths.points().empty()) {
      return core::Status::Error("path_snapshot: no motion path (select a joint)");
    }
    path_snapshot_.assign(s.motion_paths.points().begin(), s.motion_paths.points().end());
  } else if (cmd ==
             "assert_path_changed") {  // onion: the path differs (1) / not (0) from the snapshot
    if (!(st = need(a, "0 or 1"))) return st;
    if (path_snapshot_.empty()) return core::Status::Error("assert_path_changed: no path_snapshot");
    UpdateMotionPath(s);
    const std::span<const glm::vec3> now = s.motion_paths.points();
    float moved = now.size() == path_snapshot_.size() ? 0.0f : 1e9f;
    for (size_t i = 0; i < now.size() && i < path_snapshot_.size(); ++i) {
      moved = std::max(moved, glm::length(now[i] - path_snapshot_[i]));
    }
    // 0.1 mm: float noise is far below, a moved key far above.
    const bool changed = moved > 1e-4f;
    if (changed != (a != "0")) {
      char buf[96];
      std::snprintf(buf, sizeof(buf), "assert_path_changed: the path moved by %.4f m at most",
                    moved);
      return core::Status::Error(buf);
    }
  } else if (cmd == "gamepad") {  // gamepad LX LY: the left stick, until `gamepad off`
    if (!(st = need(a, "LX LY or off"))) return st;
    if (a == "off") {
      s.gamepad = {};
    } else {
      float lx = 0.0f, ly = 0.0f;
      std::string b;
      if (!(st = number(a, &lx)) || !(in >> b) || !(st = number(b, &ly))) {
        return core::Status::Error("gamepad: expected LX LY in [-1, 1] or 'off'");
      }
      s.gamepad.connected = true;
      s.gamepad.scripted = true;
      s.gamepad.left = glm::clamp(glm::vec2(lx, ly), glm::vec2(-1.0f), glm::vec2(1.0f));
    }
  } else if (cmd == "learn") {  // learn: open (1) or close (0) the Learn window
    if (!(st = need(a, "0 or 1")) || !(st = number(a, &v))) return st;
    s.learn_panel_open = v != 0.0f;
  } else if (cmd == "click" || cmd == "move") {
    InputFrame f;
    if (!(st = ReadPoint(s, in, &f.mouse, &f.anchor))) {
      return core::Status::Error("'" + cmd + "' " + st.message());
    }
    int button = 0;
    for (std::string t; in >> t;) {
      if (cmd == "click" && ButtonIndex(t) >= 0) {
        button = ButtonIndex(t);
      } else if (!(st = ParseKeyChord(t, &f.key, true))) {
        return st;
      }
    }
    // Hover first, then press and release where the pointer is.
    f.move = true;
    owns_mouse_ = true;
    pending_.push_back(f);
    if (cmd == "click") {
      f.buttons[button] = true;
      pending_.push_back(f);
      f.buttons[button] = false;
      pending_.push_back(f);
    }
  } else if (cmd == "drag") {
    // drag A B, or drag A by DX DY (B relative to A).
    glm::vec2 from, to;
    st = ReadPoint(s, in, &from, nullptr);
    std::streampos mark = in.tellg();
    std::string by;
    if (st && in >> by && by == "by") {
      std::string dx, dy;
      glm::vec2 d;
      if (!(st = need(dx, "DX DY after 'by'")) || !(st = need(dy, "DX DY after 'by'")) ||
          !(st = number(dx, &d.x)) || !(st = number(dy, &d.y))) {
        return st;
      }
      to = from + d;
    } else if (st) {
      in.clear();
      in.seekg(mark);
      st = ReadPoint(s, in, &to, nullptr);
    }
    if (!st) {
      return core::Status::Error("'drag' " + st.message() +
                                 " (drag A B|by DX DY [FRAMES] [BUTTON] [MODS])");
    }
    int frames = 10, button = 0;
    InputFrame f;
    for (std::string t; in >> t;) {
      if (ButtonIndex(t) >= 0) {
        button = ButtonIndex(t);
      } else if (std::isdigit(static_cast<unsigned char>(t[0]))) {
        if (!(st = number(t, &v))) return st;
        frames = std::max(1, static_cast<int>(v));
      } else if (!(st = ParseKeyChord(t, &f.key, true))) {
        return st;
      }
    }
    owns_mouse_ = true;
    f.move = true;
    f.mouse = from;
    pending_.push_back(f);
    f.buttons[button] = true;
    pending_.push_back(f);
    for (int i = 1; i <= frames; ++i) {
      f.mouse = from + (to - from) * (static_cast<float>(i) / frames);
      pending_.push_back(f);
    }
    f.buttons[button] = false;
    pending_.push_back(f);
  } else if (cmd == "drag_press") {
    // Drag A to B with the left button, press KEY (or `right`: the right
    // button) while it is still held, then release: Esc / right-click
    // cancelling a drag (tests/ui/gizmo.script).
    glm::vec2 from, to;
    if (!(st = ReadPoint(s, in, &from, nullptr)) || !(st = ReadPoint(s, in, &to, nullptr))) {
      return core::Status::Error("'drag_press' " + st.message() + " (drag_press A B KEY [FRAMES])");
    }
    InputFrame f, interrupt;
    if (!(st = need(a, "a key or `right` after A B"))) return st;
    if (a == "right") {
      interrupt.buttons[1] = true;
    } else if (!(st = ParseKeyChord(a, &interrupt.key))) {
      return st;
    }
    int frames = 10;
    if (in >> b) {
      if (!(st = number(b, &v))) return st;
      frames = std::max(1, static_cast<int>(v));
    }
    owns_mouse_ = f.move = interrupt.move = true;
    f.mouse = from;
    pending_.push_back(f);
    f.buttons[0] = true;
    for (int i = 0; i <= frames; ++i) {
      f.mouse = from + (to - from) * (static_cast<float>(i) / frames);
      pending_.push_back(f);
    }
    interrupt.mouse = to;
    interrupt.buttons[0] = true;
    pending_.push_back(interrupt);
    pending_.push_back(f);  // the key / right button goes up, the left stays down
    f.buttons[0] = false;
    pending_.push_back(f);
  } else if (cmd == "monkey") {  // monkey SEED STEPS: random input with invariants (monkey.h)
    float seed = 0.0f, steps = 0.0f;
    if (!(st = need(a, "a seed")) || !(st = need(b, "a step count")) || !(st = number(a, &seed)) ||
        !(st = number(b, &steps))) {
      return st;
    }
    if (!(seed >= 0.0f) || !(steps >= 1.0f) || steps > 1e7f) {
      return core::Status::Error("monkey: expected a seed >= 0 and 1 to 10000000 steps");
    }
    monkey_seed_ = static_cast<uint64_t>(seed);
    monkey_steps_ = static_cast<int64_t>(steps);
    monkey_done_ = 0;
    monkey_ = std::make_unique<Monkey>(monkey_seed_);
    s.monkey_active = true;
    // Keep every step, so undo can walk all the way back (a fresh document's
    // history is empty, so nothing is lost by replacing it).
    if (!s.undo.CanUndo() && !s.undo.CanRedo()) {
      const bool clean = !s.Dirty();
      s.undo = core::UndoStack(size_t{1} << 40);
      if (clean) s.saved_revision = s.undo.revision();
    }
  } else if (cmd == "undo_all") {  // undo until nothing is left to undo; prints the count
    int n = 0;
    while (s.undo.CanUndo()) {
      s.Undo();
      ++n;
    }
    std::printf("undo_all: %d steps undone\n", n);
  } else if (cmd == "assert_project") {  // the project equals the one in PATH, as saved
    if (!(st = need(a, "a project file"))) return st;
    core::Expected<core::Project> file = core::LoadProject(a);
    if (!file) return core::Status::Error("assert_project: " + file.message());
    const std::string want = core::ProjectToJson(*file), now = core::ProjectToJson(s.project);
    if (want != now) {
      return core::Status::Error("assert_project: the project is not '" + a +
                                 "': " + FirstDifference(now, want));
    }
  } else if (cmd == "assert_undo") {  // the undo stack holds N steps (undo and redo)
    if (!(st = need(a, "a step count")) || !(st = number(a, &v))) return st;
    if (s.undo.size() != static_cast<size_t>(v)) {
      return core::Status::Error("assert_undo: " + std::to_string(s.undo.size()) +
                                 " steps, expected " + a);
    }
  } else if (cmd == "start_screen") {  // show the start screen (ui/panels/start_screen.h)
    s.start_screen_requested = true;
  } else if (cmd == "assert_start_screen") {  // 1: the start screen is up, 0: it is not
    if (!(st = need(a, "0 or 1")) || !(st = number(a, &v))) return st;
    if (s.start_screen_open != (v != 0.0f)) {
      return core::Status::Error(std::string("assert_start_screen: the start screen is ") +
                                 (s.start_screen_open ? "open" : "closed"));
    }
  } else if (cmd == "assert_joints") {  // N joints over every character of the scene
    if (!(st = need(a, "a joint count")) || !(st = number(a, &v))) return st;
    int n = 0;
    for (const core::Character& c : s.project.scene.characters) n += c.skeleton.JointCount();
    if (n != static_cast<int>(v)) {
      return core::Status::Error("assert_joints: " + std::to_string(n) + " joints, expected " + a);
    }
  } else if (cmd == "assert_selected") {  // the selected JOINT, CHARACTER/JOINT or NODE; - for none
    if (!(st = need(a, "a joint or node name, or -"))) return st;
    const core::Scene& scene = s.project.scene;
    std::string selected = "-";
    if (s.selection.character >= 0) {
      const core::Character& c = scene.characters[s.selection.character];
      selected = c.skeleton.joint(s.selection.joint).name;
      if (a.find('/') != std::string::npos) selected = c.name + "/" + selected;
    } else if (s.selected_node >= 0 && s.selected_node < static_cast<int>(scene.nodes.size())) {
      selected = scene.nodes[s.selected_node].name;
    }
    if (selected != a) {
      return core::Status::Error("assert_selected: " + selected + " is selected, expected " + a);
    }
  } else if (cmd == "press") {
    InputFrame f;
    if (!(st = need(a, "a key, e.g. t, home, ctrl+z, shift+ctrl+z")) ||
        !(st = ParseKeyChord(a, &f.key))) {
      return st;
    }
    pending_.push_back(f);
    pending_.push_back(InputFrame{});  // released on the next frame
  } else if (cmd == "wheel") {
    InputFrame f;
    if (!(st = need(a, "a step count (positive zooms in)")) || !(st = number(a, &f.wheel))) {
      return st;
    }
    if (in >> b && !(st = ParseKeyChord(b, &f.key, true))) return st;
    owns_mouse_ = true;
    pending_.push_back(f);
  } else if (cmd == "wait_anchor") {  // render dialog (H2): wait for a background job's result
    if (!(st = need(a, "an anchor name")) || !(st = need(b, "a timeout in seconds")) ||
        !(st = number(b, &v))) {
      return st;
    }
    if (!(v > 0.0f)) return core::Status::Error("wait_anchor: the timeout must be positive");
    wait_anchor_ = a[0] == '@' ? a.substr(1) : a;
    wait_seconds_ = std::min(v, 600.0f);
    wait_deadline_ = std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                         std::chrono::duration<double>(wait_seconds_));
  } else if (cmd == "use_image") {  // render dialog (H2): assert_pixel reads this file next
    if (!(st = need(a, "a PNG path"))) return st;
    if (!std::filesystem::exists(a)) return core::Status::Error("use_image: no file '" + a + "'");
    last_screenshot_ = a;
  } else if (cmd == "wait") {
    if (!(st = need(a, "a frame count")) || !(st = number(a, &v))) return st;
    for (int i = 0; i < static_cast<int>(v); ++i) pending_.push_back(InputFrame{});
  } else if (cmd == "type") {
    // The rest of the line, as typed characters, into the focused text field.
    InputFrame f;
    std::getline(in >> std::ws, f.text);
    if (f.text.empty()) return core::Status::Error("'type' needs text, e.g. type 25");
    pending_.push_back(f);
    pending_.push_back(InputFrame{});
  } else if (cmd == "assert_interpolation" || cmd == "assert_easing") {
    std::string name;
    const core::Key* key = nullptr;
    if (!(st = key_of(&key)) || !(st = need(name, "an expected name"))) return st;
    const std::string actual =
        cmd == "assert_interpolation" || key->interpolation != core::Interpolation::kEasing
            ? std::string(core::InterpolationName(key->interpolation))
            : core::EasingName(key->easing);
    std::string expected = name;
    if (cmd == "assert_easing") {
      std::optional<core::Easing> e = core::ParseEasing(name);
      if (!e) return core::Status::Error("assert_easing: '" + name + "' is not an easing name");
      expected = core::EasingName(*e);
    }
    if (actual != expected) {
      return core::Status::Error(cmd + " " + a + " " + b + ": " + actual + ", expected " +
                                 expected);
    }
  } else if (cmd == "assert_key_frame") {
    std::string f;
    float frame = 0.0f;
    const core::Key* key = nullptr;
    if (!(st = key_of(&key)) || !(st = need(f, "a frame")) || !(st = number(f, &frame))) {
      return st;
    }
    const float actual = (key->time - s.TimeStart()) * s.FrameRate();
    if (std::abs(actual - frame) > 0.01f) {
      return core::Status::Error("assert_key_frame " + a + " " + b + ": frame " +
                                 std::to_string(actual) + ", expected " + f);
    }
  } else if (cmd == "assert_key_value") {
    // In display units: degrees for rotations, metres for translations.
    std::string t;
    float expected = 0.0f, tol = 0.01f;
    const core::Key* key = nullptr;
    if (!(st = key_of(&key)) || !(st = need(t, "a value")) || !(st = number(t, &expected))) {
      return st;
    }
    std::string tol_text;
    if (in >> tol_text && !(st = number(tol_text, &tol))) return st;
    const core::Dof& d = s.project.scene.characters[s.selection.character].skeleton.dof(dof);
    const float actual = key->value * (core::IsRotation(d.kind) ? kRadToDeg : 1.0f);
    if (std::abs(actual - expected) > tol) {
      return core::Status::Error("assert_key_value " + a + " " + b + ": " + std::to_string(actual) +
                                 ", expected " + t);
    }
  } else if (cmd == "assert_handles" || cmd == "assert_handle_type") {
    // assert_handles DOF K TYPE: both handles; assert_handle_type DOF K left|right TYPE.
    std::string side = "both", type;
    const core::Key* key = nullptr;
    if (!(st = key_of(&key))) return st;
    if (cmd == "assert_handle_type" && !(st = need(side, "left or right"))) return st;
    if (side != "left" && side != "right" && side != "both") {
      return core::Status::Error(cmd + ": '" + side + "' is not left or right");
    }
    if (!(st = need(type, "free|aligned|vector|auto|auto_clamped"))) return st;
    if (!core::ParseHandleType(type)) {
      return core::Status::Error(cmd + ": '" + type + "' is not a handle type (free, aligned, " +
                                 "vector, auto, auto_clamped)");
    }
    const std::string left(core::HandleTypeName(key->left_type));
    const std::string right(core::HandleTypeName(key->right_type));
    const bool ok = (side == "right" || left == type) && (side == "left" || right == type);
    if (!ok) {
      return core::Status::Error(cmd + " " + a + " " + b + ": " + left + " / " + right +
                                 ", expected " + (side == "both" ? "" : side + " ") + type);
    }
  } else if (cmd == "assert_handle") {
    // assert_handle DOF K left|right DFRAMES VALUE [TOL]: the handle's frame
    // offset from its key and its value (degrees / metres), as the inspector shows them.
    std::string side, df, hv;
    float frames = 0.0f, value = 0.0f, tol = 0.01f;
    const core::Key* key = nullptr;
    if (!(st = key_of(&key)) || !(st = need(side, "left or right")) ||
        !(st = need(df, "a frame offset")) || !(st = number(df, &frames)) ||
        !(st = need(hv, "a value")) || !(st = number(hv, &value))) {
      return st;
    }
    if (side != "left" && side != "right") {
      return core::Status::Error("assert_handle: '" + side + "' is not left or right");
    }
    std::string tol_text;
    if (in >> tol_text && !(st = number(tol_text, &tol))) return st;
    const core::Dof& d = s.project.scene.characters[s.selection.character].skeleton.dof(dof);
    const glm::vec2 h = side == "left" ? key->left_handle : key->right_handle;
    const float actual_frames = (h.x - key->time) * s.FrameRate();
    const float actual_value = h.y * (core::IsRotation(d.kind) ? kRadToDeg : 1.0f);
    if (std::abs(actual_frames - frames) > tol || std::abs(actual_value - value) > tol) {
      return core::Status::Error("assert_handle " + a + " " + b + " " + side + ": " +
                                 std::to_string(actual_frames) + " frames, " +
                                 std::to_string(actual_value) + ", expected " + df + " " + hv);
    }
  } else if (cmd == "assert_log") {
    // One of the last 5 log lines contains the rest of the line.
    std::string text;
    std::getline(in >> std::ws, text);
    if (text.empty()) return core::Status::Error("'assert_log' needs text");
    const size_t from = s.log.size() > 5 ? s.log.size() - 5 : 0;
    for (size_t i = from; i < s.log.size(); ++i) {
      if (s.log[i].text.find(text) != std::string::npos) return core::Status::Ok();
    }
    return core::Status::Error("assert_log: no recent log line contains '" + text + "' (last: '" +
                               (s.log.empty() ? "" : s.log.back().text) + "')");
  } else if (cmd == "assert_selected_keys") {
    if (!(st = need(a, "a count")) || !(st = number(a, &v))) return st;
    if (static_cast<int>(s.selected_keys.size()) != static_cast<int>(v)) {
      return core::Status::Error("assert_selected_keys: " + std::to_string(s.selected_keys.size()) +
                                 " keys selected, expected " + a);
    }
  } else if (cmd == "assert_anchor") {
    glm::vec2 p;
    if (!(st = need(a, "an anchor name")) ||
        !(st = ResolveAnchor(s, a[0] == '@' ? a.substr(1) : a, &p))) {
      return st;
    }
  } else if (cmd == "assert_no_anchor") {
    glm::vec2 p;
    if (!(st = need(a, "an anchor name"))) return st;
    const std::string name = a[0] == '@' ? a.substr(1) : a;
    if (ResolveAnchor(s, name, &p).ok()) {
      return core::Status::Error("'assert_no_anchor " + name + "': the anchor is on screen");
    }
  } else if (cmd == "assert_pixel") {
    // In the last screenshot: some pixel within RADIUS of the point has the
    // colour within TOL on every channel.
    glm::vec2 p;
    if (!(st = ReadPoint(s, in, &p, nullptr)))
      return core::Status::Error("'assert_pixel' " + st.message());
    float rgb[3], tol = 0.0f, radius = 0.0f;
    for (float* f : {&rgb[0], &rgb[1], &rgb[2], &tol}) {
      if (!(st = need(a, "R G B TOL")) || !(st = number(a, f))) return st;
    }
    if (in >> a && !(st = number(a, &radius))) return st;
    if (last_screenshot_.empty())
      return core::Status::Error("assert_pixel: no screenshot taken yet");
    auto image = OIIO::ImageInput::open(last_screenshot_);
    if (!image) return core::Status::Error("assert_pixel: cannot read '" + last_screenshot_ + "'");
    const OIIO::ImageSpec spec = image->spec();
    std::vector<unsigned char> px(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
    if (spec.nchannels < 3 ||
        !image->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, px.data())) {
      return core::Status::Error("assert_pixel: cannot read the pixels of '" + last_screenshot_ +
                                 "'");
    }
    float best = 1e9f;
    unsigned char found[3] = {0, 0, 0};
    const int r = static_cast<int>(radius);
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        const int x = static_cast<int>(std::lround(p.x)) + dx,
                  y = static_cast<int>(std::lround(p.y)) + dy;
        if (dx * dx + dy * dy > r * r || x < 0 || y < 0 || x >= spec.width || y >= spec.height)
          continue;
        const unsigned char* c = &px[(static_cast<size_t>(y) * spec.width + x) * spec.nchannels];
        float d = 0.0f;
        for (int i = 0; i < 3; ++i) d = std::max(d, std::abs(c[i] - rgb[i]));
        if (d < best) {
          best = d;
          std::copy(c, c + 3, found);
        }
      }
    }
    if (best > tol) {
      return core::Status::Error("assert_pixel at " + std::to_string(static_cast<int>(p.x)) + "," +
                                 std::to_string(static_cast<int>(p.y)) + ": closest colour " +
                                 std::to_string(found[0]) + " " + std::to_string(found[1]) + " " +
                                 std::to_string(found[2]) + " is " +
                                 std::to_string(static_cast<int>(best)) + " off (tolerance " +
                                 std::to_string(static_cast<int>(tol)) + ")");
    }
  } else {
    return core::Status::Error("unknown command '" + cmd + "'");
  }
  return core::Status::Ok();
}

}  // namespace kinevo::ui
