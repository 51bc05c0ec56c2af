#include "ui/script/ui_script.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace kinevo::ui {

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
  if (Done()) return core::Status::Ok();
  const std::string& line = lines_[next_++];
  return RunLine(s, line, screenshot);
}

void UiScript::ApplyInput(ImGuiIO& io) {
  (void)io;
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
  } else {
    return core::Status::Error("unknown command '" + cmd + "'");
  }
  return core::Status::Ok();
}

}  // namespace kinevo::ui
