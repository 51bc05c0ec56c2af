#include "ui/editor.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <memory>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>

#include "core/command/command.h"
#include "core/project/project_io.h"
#include "imgui.h"
#include "imgui_impl_glfw.h"
#include "imgui_impl_vulkan.h"
#include "ui/renderer.h"
#include "ui/scene_mesh.h"

namespace kinevo::ui {
namespace {

constexpr float kPi = 3.14159265f;
constexpr float kRadToDeg = 180.0f / kPi;

struct Options {
  std::string project;
  std::string screenshot;
  int frames = 3;
  float time = 0.0f;
  std::string select;
  std::string clip;
  int width = 1280;
  int height = 720;
  bool curves = false;
  std::string script;
};

bool ParseOptions(int argc, char** argv, Options* o, std::string* error) {
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        *error = std::string(name) + " needs a value";
        return nullptr;
      }
      return argv[++i];
    };
    if (a == "--screenshot") {
      const char* v = value("--screenshot");
      if (!v) return false;
      o->screenshot = v;
    } else if (a == "--frames") {
      const char* v = value("--frames");
      if (!v) return false;
      o->frames = std::max(1, std::atoi(v));
    } else if (a == "--time") {
      const char* v = value("--time");
      if (!v) return false;
      o->time = static_cast<float>(std::atof(v));
    } else if (a == "--select") {
      const char* v = value("--select");
      if (!v) return false;
      o->select = v;
    } else if (a == "--clip") {
      const char* v = value("--clip");
      if (!v) return false;
      o->clip = v;
    } else if (a == "--size") {
      const char* v = value("--size");
      if (!v) return false;
      if (std::sscanf(v, "%dx%d", &o->width, &o->height) != 2 || o->width < 320 || o->height < 240) {
        *error = "--size expects WxH with W >= 320 and H >= 240, got '" + std::string(v) + "'";
        return false;
      }
    } else if (a == "--script") {
      const char* v = value("--script");
      if (!v) return false;
      o->script = v;
    } else if (a == "--curves") {
      o->curves = true;
    } else if (a == "--help" || a == "-h") {
      *error = "";
      return false;
    } else if (!a.empty() && a[0] == '-') {
      *error = "unknown option '" + a + "'";
      return false;
    } else {
      o->project = a;
    }
  }
  return true;
}

class Editor {
 public:
  Editor(GLFWwindow* window, Renderer* renderer) : window_(window), renderer_(renderer) {}

  void SetProject(core::Project project, std::string path) {
    project_ = std::move(project);
    path_ = std::move(path);
    undo_.Clear();
    saved_revision_ = undo_.revision();
    current_clip_ = -1;
    selection_ = {};
    overrides_.clear();
    time_ = TimeStart();
  }
  void Log(std::string message) {
    status_ = message;
    log_.push_back(std::move(message));
    if (log_.size() > 200) log_.pop_front();
  }
  bool Open(const std::string& path) {
    core::Expected<core::Project> p = core::LoadProject(path);
    if (!p) {
      Log("Open failed: " + p.message());
      return false;
    }
    SetProject(std::move(p).value(), path);
    Log("Opened " + path);
    return true;
  }
  bool SelectJointByName(const std::string& name) {
    for (size_t c = 0; c < project_.scene.characters.size(); ++c) {
      int j = project_.scene.characters[c].skeleton.FindJoint(name);
      if (j >= 0) {
        selection_ = {static_cast<int>(c), j};
        return true;
      }
    }
    return false;
  }
  bool SelectClipByName(const std::string& name) {
    current_clip_ = project_.FindClip(name);
    return current_clip_ >= 0;
  }
  void ShowCurves() { show_curves_ = true; }

  // One line of a UI script (see docs/EDITOR.md). Fails with a message on an
  // unknown command or a failed assertion; `screenshot` asks the caller to
  // capture the next frame into *screenshot.
  core::Status RunScriptLine(const std::string& line, std::string* screenshot) {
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
      if (end == v.c_str() || *end != '\0') return core::Status::Error("'" + v + "' is not a number");
      return core::Status::Ok();
    };
    auto dof_of = [&](const std::string& name, int* dof) {
      if (selection_.character < 0) return core::Status::Error("no joint is selected");
      *dof = project_.scene.characters[selection_.character].skeleton.FindDof(name);
      if (*dof < 0) return core::Status::Error("the selected character has no DOF '" + name + "'");
      return core::Status::Ok();
    };
    core::Status s;
    float v = 0.0f;
    int dof = -1;
    if (cmd == "select") {
      if (!(s = need(a, "a joint name"))) return s;
      if (!SelectJointByName(a)) return core::Status::Error("no joint '" + a + "'");
    } else if (cmd == "clip") {
      if (!(s = need(a, "a clip name or -"))) return s;
      int c = a == "-" ? -1 : project_.FindClip(a);
      if (a != "-" && c < 0) return core::Status::Error("no clip '" + a + "'");
      SwitchClip(c);
    } else if (cmd == "time" || cmd == "frame") {
      if (!(s = need(a, "a number")) || !(s = number(a, &v))) return s;
      ChangeTime(cmd == "time" ? v : TimeStart() + v / FrameRate());
    } else if (cmd == "set") {
      if (!(s = need(a, "a DOF name")) || !(s = need(b, "a value")) || !(s = number(b, &v)) || !(s = dof_of(a, &dof))) return s;
      const core::Dof& d = project_.scene.characters[selection_.character].skeleton.dof(dof);
      overrides_[{selection_.character, dof}] = d.Clamp(core::IsRotation(d.kind) ? v / kRadToDeg : v);
      EvaluatePoses();
    } else if (cmd == "key") {
      EvaluatePoses();
      size_t before = undo_.size();
      uint64_t rev = undo_.revision();
      if (in >> a) {
        if (!(s = dof_of(a, &dof))) return s;
        KeyDof(dof);
      } else {
        KeySelectedJoint();
      }
      if (undo_.revision() == rev && undo_.size() == before) return core::Status::Error("no key was inserted: " + status_);
    } else if (cmd == "delete") {
      uint64_t rev = undo_.revision();
      DeleteKeysAtFrame();
      if (undo_.revision() == rev) return core::Status::Error("no key was deleted: " + status_);
    } else if (cmd == "undo") {
      if (!undo_.CanUndo()) return core::Status::Error("nothing to undo");
      Undo();
    } else if (cmd == "redo") {
      if (!undo_.CanRedo()) return core::Status::Error("nothing to redo");
      Redo();
    } else if (cmd == "play") {
      if (!(s = need(a, "a frame count")) || !(s = number(a, &v))) return s;
      for (int i = 0; i < static_cast<int>(v); ++i) Advance(1.0f / FrameRate());
    } else if (cmd == "save" || cmd == "open") {
      if (!(s = need(a, "a path"))) return s;
      if (!(cmd == "save" ? Save(a) : Open(a))) return core::Status::Error(status_);
    } else if (cmd == "screenshot") {
      if (!(s = need(a, "a path"))) return s;
      *screenshot = a;
    } else if (cmd == "assert_keys") {
      if (!(s = need(a, "a DOF name")) || !(s = need(b, "a count")) || !(s = number(b, &v)) || !(s = dof_of(a, &dof))) return s;
      const core::Clip* clip = CurrentClip();
      int ch = clip ? clip->FindChannel(a) : -1;
      int n = ch >= 0 ? static_cast<int>(clip->channels[ch].curve.keys().size()) : 0;
      if (n != static_cast<int>(v)) {
        return core::Status::Error("assert_keys " + a + ": " + std::to_string(n) + " keys, expected " + b);
      }
    } else if (cmd == "assert_value") {
      if (!(s = need(a, "a DOF name")) || !(s = need(b, "a value")) || !(s = number(b, &v)) || !(s = dof_of(a, &dof))) return s;
      float tol = 0.01f;
      std::string t;
      if (in >> t && !(s = number(t, &tol))) return s;
      EvaluatePoses();
      const core::Dof& d = project_.scene.characters[selection_.character].skeleton.dof(dof);
      float actual = poses_[selection_.character][dof] * (core::IsRotation(d.kind) ? kRadToDeg : 1.0f);
      if (std::abs(actual - v) > tol) {
        return core::Status::Error("assert_value " + a + ": " + std::to_string(actual) + ", expected " + b);
      }
    } else {
      return core::Status::Error("unknown command '" + cmd + "'");
    }
    return core::Status::Ok();
  }
  void SetTime(float t) { time_ = std::clamp(t, TimeStart(), TimeEnd()); }

  // One UI frame: input, panels, pose, render.
  core::Status Frame(float dt, Rgba8Image* capture, glm::vec2* selected_pixel) {
    if (playing_) Advance(dt);
    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    ComputeLayout();
    EvaluatePoses();
    HandleShortcuts();
    DrawMenu();
    DrawOutliner();
    DrawInspector();
    DrawTimeline();
    DrawStatusBar();
    DrawPopups();

    SceneGeometry geometry = BuildSceneGeometry(project_, poses_, selection_);
    const float aspect = view_size_.x / std::max(view_size_.y, 1.0f);
    const glm::mat4 view_proj = camera_.Projection(aspect) * camera_.View();
    HandleViewportInput(geometry, view_proj);
    DrawViewportOverlay(geometry, view_proj, selected_pixel);
    ImGui::Render();

    ImGuiIO& io = ImGui::GetIO();
    ViewportRect rect{view_pos_.x * io.DisplayFramebufferScale.x, view_pos_.y * io.DisplayFramebufferScale.y,
                      view_size_.x * io.DisplayFramebufferScale.x, view_size_.y * io.DisplayFramebufferScale.y};
    core::Status s = renderer_->DrawFrame(geometry, view_proj, camera_.Eye(), rect, ImGui::GetDrawData(), capture);
    frame_ms_.push_back(dt * 1000.0f);
    if (frame_ms_.size() > 120) frame_ms_.pop_front();
    return s;
  }

 private:
  // ---- time and pose -------------------------------------------------------
  const core::Clip* CurrentClip() const {
    return current_clip_ >= 0 && current_clip_ < static_cast<int>(project_.clips.size())
               ? &project_.clips[current_clip_]
               : nullptr;
  }
  float TimeStart() const { return CurrentClip() ? 0.0f : project_.timeline.start; }
  float TimeEnd() const { return CurrentClip() ? CurrentClip()->duration : project_.timeline.end; }
  float FrameRate() const { return CurrentClip() ? CurrentClip()->frame_rate : project_.timeline.frame_rate; }
  int Frame() const { return static_cast<int>(std::lround((time_ - TimeStart()) * FrameRate())); }
  int FrameCount() const { return std::max(1, static_cast<int>(std::lround((TimeEnd() - TimeStart()) * FrameRate()))); }
  float SnapTime(float t) const { return TimeStart() + std::round((t - TimeStart()) * FrameRate()) / FrameRate(); }

  void Advance(float dt) {
    float t = time_ + dt;
    const float start = TimeStart(), end = TimeEnd();
    if (t > end) {
      if (loop_) {
        t = start + std::fmod(t - start, std::max(end - start, 1e-3f));
      } else {
        t = end;
        playing_ = false;
      }
    }
    ChangeTime(t);
  }
  void ChangeTime(float t) {
    t = std::clamp(t, TimeStart(), TimeEnd());
    if (t != time_) overrides_.clear();  // unkeyed slider edits last until the frame changes, as in Blender
    time_ = t;
  }

  void EvaluatePoses() {
    const auto& chars = project_.scene.characters;
    poses_.resize(chars.size());
    for (size_t c = 0; c < chars.size(); ++c) {
      const core::Skeleton& sk = chars[c].skeleton;
      poses_[c] = sk.DefaultPose();
      const core::Clip* clip = CurrentClip();
      if (clip != nullptr && clip->character == chars[c].name) {
        std::vector<int> map = core::ResolveDofChannels(*clip, sk);
        core::SamplePose(*clip, map, sk, time_, poses_[c]);
      } else {
        core::EvaluateTimeline(project_.timeline, project_.clips, chars[c].name, sk, time_, poses_[c]);
      }
      for (const auto& [key, value] : overrides_) {
        if (key.first == static_cast<int>(c) && key.second < sk.DofCount()) poses_[c][key.second] = value;
      }
    }
  }

  // ---- edits (all through core commands) -----------------------------------
  void Execute(std::unique_ptr<core::Command> command) {
    std::string label = command->Label();
    core::Status s = undo_.Execute(project_, std::move(command));
    if (!s) {
      Log(s.message());
    } else {
      Log(label);
    }
  }
  void Undo() {
    std::string label = undo_.UndoLabel();
    // Unkeyed slider edits are dropped: after an undo the view shows the project.
    overrides_.clear();
    if (undo_.Undo(project_)) Log("Undo " + label);
  }
  void Redo() {
    std::string label = undo_.RedoLabel();
    overrides_.clear();
    if (undo_.Redo(project_)) Log("Redo " + label);
  }
  // The clip keys go into: the current clip when it animates the selected
  // character; otherwise none (the user picks a clip in the timeline panel).
  int KeyClip() {
    const core::Clip* clip = CurrentClip();
    if (selection_.character < 0) return -1;
    const std::string& name = project_.scene.characters[selection_.character].name;
    if (clip == nullptr || clip->character != name) {
      Log("Choose a clip of '" + name + "' in the timeline panel to insert keys");
      return -1;
    }
    return current_clip_;
  }
  std::unique_ptr<core::Command> KeyCommand(int clip, int dof) {
    const core::Skeleton& sk = project_.scene.characters[selection_.character].skeleton;
    core::Key key = core::MakeKey(SnapTime(time_), poses_[selection_.character][dof]);
    return core::InsertKeyCommand(clip, sk.dof(dof).name, core::ChannelKind::kDof, key);
  }
  std::vector<int> SelectedDofs() const {
    std::vector<int> dofs;
    if (selection_.character < 0) return dofs;
    const core::Joint& j = project_.scene.characters[selection_.character].skeleton.joint(selection_.joint);
    for (int d : j.translation_dof) if (d >= 0) dofs.push_back(d);
    for (int d : j.rotation_dof) if (d >= 0) dofs.push_back(d);
    return dofs;
  }
  void KeyDof(int dof) {
    int clip = KeyClip();
    if (clip < 0) return;
    Execute(KeyCommand(clip, dof));
    overrides_.erase({selection_.character, dof});
  }
  void KeySelectedJoint() {
    if (selection_.character < 0) {
      Log("Select a joint to insert keys");
      return;
    }
    int clip = KeyClip();
    if (clip < 0) return;
    std::vector<std::unique_ptr<core::Command>> commands;
    for (int d : SelectedDofs()) commands.push_back(KeyCommand(clip, d));
    if (commands.empty()) return;
    const std::string& joint = project_.scene.characters[selection_.character].skeleton.joint(selection_.joint).name;
    Execute(core::MacroCommand("Insert keys on " + joint, std::move(commands)));
    for (int d : SelectedDofs()) overrides_.erase({selection_.character, d});
  }
  // Deletes the keys at the current frame on the selected joint's DOFs.
  void DeleteKeysAtFrame() {
    const core::Clip* clip = CurrentClip();
    if (clip == nullptr || selection_.character < 0) return;
    const core::Skeleton& sk = project_.scene.characters[selection_.character].skeleton;
    std::vector<std::unique_ptr<core::Command>> commands;
    for (int d : SelectedDofs()) {
      int ch = clip->FindChannel(sk.dof(d).name);
      if (ch < 0) continue;
      const auto& keys = clip->channels[ch].curve.keys();
      for (int k = 0; k < static_cast<int>(keys.size()); ++k) {
        if (std::abs(keys[k].time - time_) < 0.5f / FrameRate()) {
          commands.push_back(core::RemoveKeyCommand(current_clip_, ch, k));
          break;
        }
      }
    }
    if (commands.empty()) {
      Log("No keys at this frame on " + sk.joint(selection_.joint).name);
      return;
    }
    Execute(core::MacroCommand("Delete keys on " + sk.joint(selection_.joint).name, std::move(commands)));
  }
  bool Save(const std::string& path) {
    core::Status s = core::SaveProject(project_, path);
    if (!s) {
      Log("Save failed: " + s.message());
      return false;
    }
    path_ = path;
    saved_revision_ = undo_.revision();
    Log("Saved " + path);
    return true;
  }

  // ---- layout ----------------------------------------------------------------
  void ComputeLayout() {
    ImGuiIO& io = ImGui::GetIO();
    const float w = io.DisplaySize.x, h = io.DisplaySize.y;
    menu_h_ = ImGui::GetFrameHeight();
    status_h_ = ImGui::GetFrameHeight() + 4.0f;
    left_w_ = std::round(std::clamp(w * 0.19f, 200.0f, 300.0f));
    right_w_ = std::round(std::clamp(w * 0.23f, 240.0f, 360.0f));
    timeline_h_ = std::round(std::clamp(h * 0.26f, 150.0f, 260.0f));
    view_pos_ = {left_w_, menu_h_};
    view_size_ = {std::max(w - left_w_ - right_w_, 1.0f), std::max(h - menu_h_ - timeline_h_ - status_h_, 1.0f)};
  }
  static constexpr ImGuiWindowFlags kPanelFlags =
      ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
      ImGuiWindowFlags_NoBringToFrontOnFocus;
  void BeginPanel(const char* name, ImVec2 pos, ImVec2 size, ImGuiWindowFlags extra = 0) {
    ImGui::SetNextWindowPos(pos);
    ImGui::SetNextWindowSize(size);
    ImGui::Begin(name, nullptr, kPanelFlags | extra);
  }

  // ---- panels ----------------------------------------------------------------
  void DrawMenu() {
    if (!ImGui::BeginMainMenuBar()) return;
    if (ImGui::BeginMenu("File")) {
      if (ImGui::MenuItem("Open...", "Ctrl+O")) OpenPathPopup(false);
      if (ImGui::MenuItem("Save", "Ctrl+S", false, !path_.empty())) Save(path_);
      if (ImGui::MenuItem("Save As...")) OpenPathPopup(true);
      ImGui::Separator();
      if (ImGui::MenuItem("Quit", "Ctrl+Q")) glfwSetWindowShouldClose(window_, GLFW_TRUE);
      ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Edit")) {
      std::string undo = "Undo " + undo_.UndoLabel(), redo = "Redo " + undo_.RedoLabel();
      if (ImGui::MenuItem(undo.c_str(), "Ctrl+Z", false, undo_.CanUndo())) Undo();
      if (ImGui::MenuItem(redo.c_str(), "Ctrl+Shift+Z", false, undo_.CanRedo())) Redo();
      ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("View")) {
      if (ImGui::MenuItem("Frame scene")) camera_ = OrbitCamera{};
      ImGui::EndMenu();
    }
    std::string title = project_.name + (path_.empty() ? "" : "  —  " + path_) +
                        (undo_.revision() != saved_revision_ ? "  *" : "");
    ImGui::SameLine(ImGui::GetWindowWidth() * 0.5f - ImGui::CalcTextSize(title.c_str()).x * 0.5f);
    ImGui::TextDisabled("%s", title.c_str());
    ImGui::EndMainMenuBar();
  }

  void JointTree(int c, int j) {
    const core::Skeleton& sk = project_.scene.characters[c].skeleton;
    std::vector<int> children = sk.Children(j);
    ImGuiTreeNodeFlags flags = ImGuiTreeNodeFlags_OpenOnArrow | ImGuiTreeNodeFlags_SpanAvailWidth |
                               ImGuiTreeNodeFlags_DefaultOpen;
    if (children.empty()) flags |= ImGuiTreeNodeFlags_Leaf | ImGuiTreeNodeFlags_NoTreePushOnOpen;
    if (selection_ == Selection{c, j}) flags |= ImGuiTreeNodeFlags_Selected;
    ImGui::PushID(j);
    bool open = ImGui::TreeNodeEx("joint", flags, "%s", sk.joint(j).name.c_str());
    if (ImGui::IsItemClicked() && !ImGui::IsItemToggledOpen()) selection_ = {c, j};
    if (selection_ == Selection{c, j} && scroll_to_selection_) {
      ImGui::SetScrollHereY();
      scroll_to_selection_ = false;
    }
    if (open && !children.empty()) {
      for (int child : children) JointTree(c, child);
      ImGui::TreePop();
    }
    ImGui::PopID();
  }

  void DrawOutliner() {
    ImGuiIO& io = ImGui::GetIO();
    BeginPanel("Outliner", {0, menu_h_}, {left_w_, io.DisplaySize.y - menu_h_ - status_h_});
    const core::Scene& scene = project_.scene;
    for (size_t c = 0; c < scene.characters.size(); ++c) {
      const core::Character& ch = scene.characters[c];
      ImGui::PushID(static_cast<int>(c));
      ImGui::SetNextItemOpen(true, ImGuiCond_Once);
      if (ImGui::TreeNodeEx("character", ImGuiTreeNodeFlags_SpanAvailWidth, "%s  (%d DOF)", ch.name.c_str(),
                            ch.skeleton.DofCount())) {
        for (int j = 0; j < ch.skeleton.JointCount(); ++j) {
          if (ch.skeleton.joint(j).parent < 0) JointTree(static_cast<int>(c), j);
        }
        ImGui::TreePop();
      }
      ImGui::PopID();
    }
    if (!scene.props.empty() && ImGui::TreeNodeEx("Props", ImGuiTreeNodeFlags_DefaultOpen)) {
      for (const core::Prop& p : scene.props) ImGui::BulletText("%s", p.name.c_str());
      ImGui::TreePop();
    }
    if (!scene.cameras.empty() && ImGui::TreeNodeEx("Cameras", ImGuiTreeNodeFlags_DefaultOpen)) {
      for (const core::Camera& cam : scene.cameras) ImGui::BulletText("%s", cam.name.c_str());
      ImGui::TreePop();
    }
    ImGui::End();
  }

  bool HasKeyAt(int dof) const {
    const core::Clip* clip = CurrentClip();
    if (clip == nullptr || selection_.character < 0) return false;
    const core::Skeleton& sk = project_.scene.characters[selection_.character].skeleton;
    int ch = clip->FindChannel(sk.dof(dof).name);
    if (ch < 0) return false;
    for (const core::Key& k : clip->channels[ch].curve.keys()) {
      if (std::abs(k.time - time_) < 0.5f / FrameRate()) return true;
    }
    return false;
  }

  void DrawInspector() {
    ImGuiIO& io = ImGui::GetIO();
    BeginPanel("Inspector", {io.DisplaySize.x - right_w_, menu_h_},
               {right_w_, io.DisplaySize.y - menu_h_ - timeline_h_ - status_h_});
    if (selection_.character < 0) {
      ImGui::TextDisabled("Select a joint in the outliner or the viewport.");
    } else {
      const core::Character& ch = project_.scene.characters[selection_.character];
      const core::Skeleton& sk = ch.skeleton;
      const core::Joint& joint = sk.joint(selection_.joint);
      ImGui::TextColored(ImVec4(kSelectionColor.r, kSelectionColor.g, kSelectionColor.b, 1.0f), "%s",
                         joint.name.c_str());
      ImGui::SameLine();
      ImGui::TextDisabled("on %s%s", ch.name.c_str(),
                          joint.parent >= 0 ? (", child of " + sk.joint(joint.parent).name).c_str() : "");
      ImGui::Separator();
      std::vector<int> dofs = SelectedDofs();
      if (dofs.empty()) ImGui::TextDisabled("This joint has no degrees of freedom.");
      if (!dofs.empty() && ImGui::Button("Key all (I)")) KeySelectedJoint();
      for (int d : dofs) {
        const core::Dof& dof = sk.dof(d);
        ImGui::PushID(d);
        const bool rot = core::IsRotation(dof.kind);
        const bool keyed = HasKeyAt(d);
        const bool overridden = overrides_.count({selection_.character, d}) > 0;
        ImGui::PushStyleColor(ImGuiCol_Button, keyed ? ImVec4(0.85f, 0.7f, 0.2f, 1.0f)
                                                     : ImVec4(0.3f, 0.3f, 0.33f, 1.0f));
        if (ImGui::Button(keyed ? "K" : "k", ImVec2(ImGui::GetFrameHeight(), 0))) KeyDof(d);
        ImGui::PopStyleColor();
        if (ImGui::IsItemActivated()) curve_dof_ = d;
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("Insert a key on %s at frame %d", dof.name.c_str(), Frame());
        ImGui::SameLine();
        float scale = rot ? kRadToDeg : 1.0f;
        float v = poses_[selection_.character][d] * scale;
        ImGui::SetNextItemWidth(-70.0f);
        if (overridden) ImGui::PushStyleColor(ImGuiCol_FrameBg, ImVec4(0.45f, 0.32f, 0.15f, 1.0f));
        if (ImGui::SliderFloat("##v", &v, dof.min * scale, dof.max * scale, rot ? "%.1f°" : "%.3f m")) {
          overrides_[{selection_.character, d}] = dof.Clamp(v / scale);
        }
        if (ImGui::IsItemActivated()) curve_dof_ = d;
        if (overridden) ImGui::PopStyleColor();
        ImGui::SameLine();
        ImGui::TextUnformatted(core::DofKindSuffix(dof.kind));
        ImGui::PopID();
      }
      if (!overrides_.empty()) ImGui::TextDisabled("Brown sliders are unkeyed edits: press I to keep them.");
    }
    ImGui::Spacing();
    if (const core::Clip* clip = CurrentClip()) {
      ImGui::Separator();
      ImGui::Text("%s  (%s)", clip->name.c_str(), clip->character.c_str());
      float duration = clip->duration, rate = clip->frame_rate;
      bool loop = clip->loop;
      bool commit = false;
      ImGui::SetNextItemWidth(100);
      ImGui::InputFloat("Duration (s)", &duration, 0, 0, "%.2f");
      commit |= ImGui::IsItemDeactivatedAfterEdit();
      ImGui::SetNextItemWidth(100);
      ImGui::InputFloat("Frame rate", &rate, 0, 0, "%.1f");
      commit |= ImGui::IsItemDeactivatedAfterEdit();
      commit |= ImGui::Checkbox("Cycle", &loop);
      ImGui::Text("%zu channels", clip->channels.size());
      if (commit) Execute(core::SetClipPropertiesCommand(current_clip_, clip->name, duration, rate, loop));
    }
    ImGui::End();
  }

  void DrawTimeline() {
    ImGuiIO& io = ImGui::GetIO();
    BeginPanel("Timeline", {left_w_, io.DisplaySize.y - timeline_h_ - status_h_},
               {io.DisplaySize.x - left_w_, timeline_h_});
    if (ImGui::Button("|<")) ChangeTime(TimeStart());
    ImGui::SameLine();
    if (ImGui::Button("<")) ChangeTime(time_ - 1.0f / FrameRate());
    ImGui::SameLine();
    if (ImGui::Button(playing_ ? "Pause" : "Play", ImVec2(56, 0))) playing_ = !playing_;
    ImGui::SameLine();
    if (ImGui::Button(">")) ChangeTime(time_ + 1.0f / FrameRate());
    ImGui::SameLine();
    if (ImGui::Button(">|")) ChangeTime(TimeEnd());
    ImGui::SameLine();
    ImGui::Checkbox("Loop", &loop_);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(170);
    const char* preview = CurrentClip() ? CurrentClip()->name.c_str() : "Timeline (all tracks)";
    if (ImGui::BeginCombo("##clip", preview)) {
      if (ImGui::Selectable("Timeline (all tracks)", current_clip_ < 0)) SwitchClip(-1);
      for (size_t i = 0; i < project_.clips.size(); ++i) {
        std::string label = project_.clips[i].name + "  (" + project_.clips[i].character + ")";
        if (ImGui::Selectable(label.c_str(), current_clip_ == static_cast<int>(i))) SwitchClip(static_cast<int>(i));
      }
      ImGui::EndCombo();
    }
    ImGui::SameLine();
    int frame = Frame();
    ImGui::SetNextItemWidth(80);
    if (ImGui::InputInt("##frame", &frame, 0, 0)) ChangeTime(TimeStart() + frame / FrameRate());
    ImGui::SameLine();
    ImGui::Text("/ %d   %.2f s   %.0f fps", FrameCount(), time_, FrameRate());

    if (ImGui::BeginTabBar("##views")) {
      if (ImGui::BeginTabItem("Dope sheet")) {
        DrawDopeSheet();
        ImGui::EndTabItem();
      }
      ImGuiTabItemFlags curves_flags = show_curves_ ? ImGuiTabItemFlags_SetSelected : 0;
      show_curves_ = false;
      if (ImGui::BeginTabItem("Curves", nullptr, curves_flags)) {
        DrawCurveEditor();
        ImGui::EndTabItem();
      }
      if (ImGui::BeginTabItem("Log")) {
        ImGui::BeginChild("##log");
        for (const std::string& line : log_) {
          const bool bad = line.find("failed") != std::string::npos || line.find("Choose") == 0;
          ImGui::TextColored(bad ? ImVec4(1.0f, 0.55f, 0.5f, 1.0f) : ImVec4(0.8f, 0.8f, 0.84f, 1.0f), "%s", line.c_str());
        }
        if (ImGui::GetScrollY() >= ImGui::GetScrollMaxY()) ImGui::SetScrollHereY(1.0f);
        ImGui::EndChild();
        ImGui::EndTabItem();
      }
      ImGui::EndTabBar();
    }
    ImGui::End();
  }

  void DrawDopeSheet() {
    ImGuiIO& io = ImGui::GetIO();
    // Dope strip: a frame ruler, one row per DOF of the selected joint with
    // its keys in the current clip, and the playhead; click or drag to scrub.
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const float label_w = 90.0f;
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const float x0 = origin.x + label_w, x1 = origin.x + avail.x - 8.0f;
    const float ruler_h = 20.0f, row_h = 16.0f;
    const float y_end = origin.y + avail.y;
    auto time_to_x = [&](float t) { return x0 + (t - TimeStart()) / std::max(TimeEnd() - TimeStart(), 1e-3f) * (x1 - x0); };
    dl->AddRectFilled(ImVec2(origin.x, origin.y), ImVec2(x1 + 8, y_end), IM_COL32(34, 35, 38, 255));
    dl->AddRectFilled(ImVec2(x0, origin.y), ImVec2(x1, origin.y + ruler_h), IM_COL32(48, 49, 53, 255));
    const int frames = FrameCount();
    const int step = frames > 200 ? 20 : frames > 60 ? 10 : 5;
    for (int f = 0; f <= frames; ++f) {
      float x = time_to_x(TimeStart() + f / FrameRate());
      bool major = f % step == 0;
      dl->AddLine(ImVec2(x, origin.y + (major ? 4.0f : 13.0f)), ImVec2(x, origin.y + ruler_h), IM_COL32(120, 120, 128, 255));
      if (major) {
        char buf[16];
        std::snprintf(buf, sizeof(buf), "%d", f);
        dl->AddText(ImVec2(x + 3, origin.y + 2), IM_COL32(170, 170, 178, 255), buf);
        dl->AddLine(ImVec2(x, origin.y + ruler_h), ImVec2(x, y_end), IM_COL32(44, 45, 49, 255));
      }
    }
    float y = origin.y + ruler_h + 4.0f;
    const core::Clip* clip = CurrentClip();
    if (selection_.character >= 0) {
      const core::Skeleton& sk = project_.scene.characters[selection_.character].skeleton;
      for (int d : SelectedDofs()) {
        if (y + row_h > y_end) break;
        dl->AddText(ImVec2(origin.x + 6, y), IM_COL32(190, 190, 196, 255), sk.dof(d).name.c_str());
        int ch = clip ? clip->FindChannel(sk.dof(d).name) : -1;
        if (ch >= 0) {
          for (const core::Key& k : clip->channels[ch].curve.keys()) {
            float x = time_to_x(k.time), cy = y + row_h * 0.5f;
            dl->AddQuadFilled(ImVec2(x, cy - 5), ImVec2(x + 5, cy), ImVec2(x, cy + 5), ImVec2(x - 5, cy),
                              IM_COL32(230, 200, 90, 255));
          }
        }
        y += row_h;
      }
      if (clip == nullptr) {
        dl->AddText(ImVec2(x0 + 6, y + 2), IM_COL32(140, 140, 148, 255),
                    "Pick a clip above to see and edit its keys.");
      }
    } else {
      dl->AddText(ImVec2(x0 + 6, y + 2), IM_COL32(140, 140, 148, 255), "Select a joint to see its keys.");
    }
    float px = time_to_x(time_);
    dl->AddLine(ImVec2(px, origin.y), ImVec2(px, y_end), IM_COL32(90, 150, 255, 255), 2.0f);
    dl->AddRectFilled(ImVec2(px - 4, origin.y), ImVec2(px + 4, origin.y + 8), IM_COL32(90, 150, 255, 255));
    ImGui::SetCursorScreenPos(ImVec2(x0, origin.y));
    ImGui::InvisibleButton("scrub", ImVec2(std::max(x1 - x0, 1.0f), std::max(y_end - origin.y, 1.0f)));
    if (ImGui::IsItemActive()) {
      float t = TimeStart() + (io.MousePos.x - x0) / std::max(x1 - x0, 1.0f) * (TimeEnd() - TimeStart());
      ChangeTime(SnapTime(t));
    }
  }

  // The DOF shown in the curve editor: the last one touched in the
  // inspector, else the selected joint's first.
  int CurveDof() const {
    std::vector<int> dofs = SelectedDofs();
    if (dofs.empty()) return -1;
    return std::find(dofs.begin(), dofs.end(), curve_dof_) != dofs.end() ? curve_dof_ : dofs.front();
  }

  // Curve editor: the selected DOF's curve over the time range, keys as
  // points with their bezier handles; drag a key to move it in time and value
  // (one MoveKeysCommand on release, so one undo step).
  void DrawCurveEditor() {
    ImGuiIO& io = ImGui::GetIO();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const ImVec2 end(origin.x + avail.x, origin.y + avail.y);
    dl->AddRectFilled(origin, end, IM_COL32(30, 31, 34, 255));
    const core::Clip* clip = CurrentClip();
    const int dof = CurveDof();
    if (clip == nullptr || dof < 0) {
      dl->AddText(ImVec2(origin.x + 8, origin.y + 6), IM_COL32(140, 140, 148, 255),
                  "Select a joint and pick a clip to edit its curves.");
      return;
    }
    const core::Skeleton& sk = project_.scene.characters[selection_.character].skeleton;
    const core::Dof& d = sk.dof(dof);
    const int channel = clip->FindChannel(d.name);
    const float scale = core::IsRotation(d.kind) ? kRadToDeg : 1.0f;
    const core::Curve* curve = channel >= 0 ? &clip->channels[channel].curve : nullptr;
    // Value range: the keys, handles and samples, padded; at least 10 units.
    float lo = 1e30f, hi = -1e30f;
    auto grow = [&](float v) { lo = std::min(lo, v * scale); hi = std::max(hi, v * scale); };
    grow(poses_[selection_.character][dof]);
    if (curve) {
      for (const core::Key& k : curve->keys()) grow(k.value);
      for (int i = 0; i <= 64; ++i) grow(curve->Evaluate(TimeStart() + (TimeEnd() - TimeStart()) * i / 64.0f));
    }
    if (hi - lo < 10.0f * (scale > 1.0f ? 1.0f : 0.01f)) {
      float mid = 0.5f * (hi + lo), half = scale > 1.0f ? 5.0f : 0.05f;
      lo = mid - half;
      hi = mid + half;
    }
    const float pad = 0.12f * (hi - lo);
    lo -= pad;
    hi += pad;
    const float x0 = origin.x + 56, x1 = end.x - 10, y0 = origin.y + 8, y1 = end.y - 8;
    auto tx = [&](float t) { return x0 + (t - TimeStart()) / std::max(TimeEnd() - TimeStart(), 1e-3f) * (x1 - x0); };
    auto vy = [&](float v) { return y1 - (v * scale - lo) / (hi - lo) * (y1 - y0); };
    for (int i = 0; i <= 4; ++i) {
      float v = lo + (hi - lo) * i / 4.0f;
      float y = y1 - (y1 - y0) * i / 4.0f;
      dl->AddLine(ImVec2(x0, y), ImVec2(x1, y), IM_COL32(46, 47, 52, 255));
      char buf[24];
      std::snprintf(buf, sizeof(buf), scale > 1.0f ? "%.0f°" : "%.2f", v);
      dl->AddText(ImVec2(origin.x + 6, y - 8), IM_COL32(130, 130, 138, 255), buf);
    }
    dl->AddText(ImVec2(x0 + 6, y0), IM_COL32(200, 200, 206, 255), d.name.c_str());
    if (curve != nullptr && !curve->keys().empty()) {
      std::vector<ImVec2> pts;
      for (int i = 0; i <= 200; ++i) {
        float t = TimeStart() + (TimeEnd() - TimeStart()) * i / 200.0f;
        pts.push_back(ImVec2(tx(t), vy(curve->Evaluate(t))));
      }
      dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), IM_COL32(110, 170, 255, 255), 0, 2.0f);
      const auto& keys = curve->keys();
      int hovered = -1;
      for (int k = 0; k < static_cast<int>(keys.size()); ++k) {
        ImVec2 p(tx(keys[k].time), vy(keys[k].value));
        if (drag_key_ == k) p = ImVec2(p.x + io.MousePos.x - drag_start_.x, p.y + io.MousePos.y - drag_start_.y);
        if (keys[k].interpolation == core::Interpolation::kBezier) {
          for (glm::vec2 h : {keys[k].left_handle, keys[k].right_handle}) {
            ImVec2 hp(tx(h.x), vy(h.y));
            if (drag_key_ == k) hp = ImVec2(hp.x + io.MousePos.x - drag_start_.x, hp.y + io.MousePos.y - drag_start_.y);
            dl->AddLine(p, hp, IM_COL32(120, 120, 128, 200));
            dl->AddCircleFilled(hp, 2.5f, IM_COL32(170, 170, 178, 255));
          }
        }
        float dx = io.MousePos.x - p.x, dy = io.MousePos.y - p.y;
        if (dx * dx + dy * dy < 36.0f) hovered = k;
        dl->AddRectFilled(ImVec2(p.x - 4, p.y - 4), ImVec2(p.x + 4, p.y + 4),
                          hovered == k || drag_key_ == k ? IM_COL32(255, 170, 60, 255) : IM_COL32(235, 235, 240, 255));
      }
      ImGui::SetCursorScreenPos(origin);
      ImGui::InvisibleButton("curve", ImVec2(std::max(avail.x, 1.0f), std::max(avail.y, 1.0f)));
      if (ImGui::IsItemActivated() && hovered >= 0) {
        drag_key_ = hovered;
        drag_start_ = io.MousePos;
      }
      if (drag_key_ >= 0 && ImGui::IsItemDeactivated()) {
        float dt = (io.MousePos.x - drag_start_.x) / (x1 - x0) * (TimeEnd() - TimeStart());
        float dv = -(io.MousePos.y - drag_start_.y) / (y1 - y0) * (hi - lo) / scale;
        dt = std::round(dt * FrameRate()) / FrameRate();
        if (dt != 0.0f || dv != 0.0f) {
          Execute(core::MoveKeysCommand(current_clip_, {core::KeyRef{channel, drag_key_}}, dt, dv));
        }
        drag_key_ = -1;
      }
    } else {
      dl->AddText(ImVec2(x0 + 6, y0 + 20), IM_COL32(140, 140, 148, 255), "No keys yet: press I to key this joint.");
    }
    float px = tx(time_);
    dl->AddLine(ImVec2(px, origin.y), ImVec2(px, end.y), IM_COL32(90, 150, 255, 160), 1.5f);
  }
  void SwitchClip(int clip) {
    current_clip_ = clip;
    overrides_.clear();
    time_ = std::clamp(time_, TimeStart(), TimeEnd());
  }

  void DrawStatusBar() {
    ImGuiIO& io = ImGui::GetIO();
    BeginPanel("##status", {0, io.DisplaySize.y - status_h_}, {io.DisplaySize.x, status_h_},
               ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar);
    float avg = 0.0f;
    for (float ms : frame_ms_) avg += ms;
    avg = frame_ms_.empty() ? 0.0f : avg / frame_ms_.size();
    ImGui::Text("%.1f ms  (%.0f fps)", avg, avg > 0 ? 1000.0f / avg : 0.0f);
    ImGui::SameLine(150);
    ImGui::TextDisabled("%s", renderer_->DeviceName().c_str());
    ImGui::SameLine(400);
    ImGui::TextUnformatted(status_.c_str());
    ImGui::End();
  }

  void OpenPathPopup(bool save_as) {
    popup_save_as_ = save_as;
    std::snprintf(path_buffer_, sizeof(path_buffer_), "%s", path_.c_str());
    popup_error_.clear();
    open_popup_ = true;
  }
  void DrawPopups() {
    if (open_popup_) {
      ImGui::OpenPopup("Path");
      open_popup_ = false;
    }
    if (ImGui::BeginPopupModal("Path", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
      ImGui::TextUnformatted(popup_save_as_ ? "Save the project as (.kinevo):" : "Open a project (.kinevo):");
      ImGui::SetNextItemWidth(480);
      bool enter = ImGui::InputText("##path", path_buffer_, sizeof(path_buffer_), ImGuiInputTextFlags_EnterReturnsTrue);
      if (!popup_error_.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%s", popup_error_.c_str());
      if (ImGui::Button(popup_save_as_ ? "Save" : "Open") || enter) {
        std::string p = path_buffer_;
        bool ok = popup_save_as_ ? Save(p) : Open(p);
        if (ok) {
          ImGui::CloseCurrentPopup();
        } else {
          popup_error_ = status_;
        }
      }
      ImGui::SameLine();
      if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
      ImGui::EndPopup();
    }
  }

  // ---- input -----------------------------------------------------------------
  void HandleShortcuts() {
    ImGuiIO& io = ImGui::GetIO();
    if (io.WantTextInput) return;
    const bool ctrl = io.KeyCtrl, shift = io.KeyShift;
    if (ImGui::IsKeyPressed(GLFW_KEY_SPACE, false)) playing_ = !playing_;
    if (ImGui::IsKeyPressed(GLFW_KEY_I, false) && !ctrl) KeySelectedJoint();
    if (ImGui::IsKeyPressed(GLFW_KEY_DELETE, false) || ImGui::IsKeyPressed(GLFW_KEY_X, false)) DeleteKeysAtFrame();
    if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_Z, false)) shift ? Redo() : Undo();
    if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_S, false) && !path_.empty()) Save(path_);
    if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_O, false)) OpenPathPopup(false);
    if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_Q, false)) glfwSetWindowShouldClose(window_, GLFW_TRUE);
    if (ImGui::IsKeyPressed(GLFW_KEY_LEFT)) ChangeTime(time_ - 1.0f / FrameRate());
    if (ImGui::IsKeyPressed(GLFW_KEY_RIGHT)) ChangeTime(time_ + 1.0f / FrameRate());
    if (ImGui::IsKeyPressed(GLFW_KEY_HOME, false)) camera_ = OrbitCamera{};
  }

  bool MouseInViewport() const {
    ImVec2 m = ImGui::GetIO().MousePos;
    return m.x >= view_pos_.x && m.y >= view_pos_.y && m.x < view_pos_.x + view_size_.x &&
           m.y < view_pos_.y + view_size_.y;
  }

  void HandleViewportInput(const SceneGeometry& geometry, const glm::mat4& view_proj) {
    ImGuiIO& io = ImGui::GetIO();
    const bool hovered = MouseInViewport() && !ImGui::IsWindowHovered(ImGuiHoveredFlags_AnyWindow) &&
                         !ImGui::IsAnyItemActive();
    if (hovered && (ImGui::IsMouseClicked(ImGuiMouseButton_Middle) ||
                    (io.KeyAlt && ImGui::IsMouseClicked(ImGuiMouseButton_Left)))) {
      dragging_camera_ = true;
    }
    if (!ImGui::IsMouseDown(ImGuiMouseButton_Middle) && !ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      dragging_camera_ = false;
    }
    if (dragging_camera_) {
      if (io.KeyShift) {
        camera_.Pan(io.MouseDelta.x, io.MouseDelta.y, view_size_.y);
      } else if (io.KeyCtrl) {
        camera_.Zoom(-io.MouseDelta.y * 0.05f);
      } else {
        camera_.Orbit(io.MouseDelta.x, io.MouseDelta.y);
      }
    }
    if (hovered && io.MouseWheel != 0.0f) camera_.Zoom(io.MouseWheel);
    if (hovered && !io.KeyAlt && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
      // Pick the joint nearest the cursor on screen, within 14 px.
      float best = 14.0f * 14.0f;
      Selection picked;
      for (const JointMarker& m : geometry.joints) {
        glm::vec2 p;
        if (!ProjectToViewport(view_proj, m.world, {view_pos_.x, view_pos_.y}, {view_size_.x, view_size_.y}, &p)) continue;
        glm::vec2 d = p - glm::vec2(io.MousePos.x, io.MousePos.y);
        if (glm::dot(d, d) < best) {
          best = glm::dot(d, d);
          picked = {m.character, m.joint};
        }
      }
      // Pressing on the already selected joint starts a rotate drag.
      rotating_joint_ = picked.character >= 0 && picked == selection_;
      selection_ = picked;
      scroll_to_selection_ = picked.character >= 0;
    }
    if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) rotating_joint_ = false;
    if (rotating_joint_ && selection_.character >= 0 && (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f)) {
      // Drag rotates: horizontal motion drives the joint's first rotational
      // DOF, vertical motion its second, 0.5 degree per pixel, within limits.
      // The result is an unkeyed edit until keyed with I, as a slider edit.
      const core::Skeleton& sk = project_.scene.characters[selection_.character].skeleton;
      const core::Joint& j = sk.joint(selection_.joint);
      std::vector<int> rot;
      for (int d : j.rotation_dof) if (d >= 0) rot.push_back(d);
      const float deltas[2] = {io.MouseDelta.x, io.MouseDelta.y};
      for (size_t i = 0; i < rot.size() && i < 2; ++i) {
        const int d = rot[i];
        float v = poses_[selection_.character][d] + deltas[i] * 0.5f / kRadToDeg;
        overrides_[{selection_.character, d}] = sk.dof(d).Clamp(v);
      }
    }
  }

  void DrawViewportOverlay(const SceneGeometry& geometry, const glm::mat4& view_proj, glm::vec2* selected_pixel) {
    ImDrawList* dl = ImGui::GetBackgroundDrawList();
    const ImVec2 p(view_pos_.x + 10, view_pos_.y + 8);
    dl->AddText(p, IM_COL32(210, 210, 215, 255), "User Perspective");
    std::string mode = CurrentClip() ? "Clip: " + CurrentClip()->name : "Timeline";
    if (playing_) mode += "   > playing";
    dl->AddText(ImVec2(p.x, p.y + 18), IM_COL32(150, 150, 158, 255), mode.c_str());
    char frame[48];
    std::snprintf(frame, sizeof(frame), "Frame %d", Frame());
    ImVec2 fs = ImGui::CalcTextSize(frame);
    dl->AddText(ImVec2(view_pos_.x + view_size_.x - fs.x - 12, p.y), IM_COL32(210, 210, 215, 255), frame);
    // Axis gizmo in the lower-left corner.
    const glm::mat4 view = camera_.View();
    const ImVec2 c(view_pos_.x + 40, view_pos_.y + view_size_.y - 40);
    const glm::vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const ImU32 colors[3] = {IM_COL32(220, 80, 90, 255), IM_COL32(120, 200, 90, 255), IM_COL32(80, 130, 230, 255)};
    const char* names[3] = {"X", "Y", "Z"};
    for (int i = 0; i < 3; ++i) {
      glm::vec3 v = glm::mat3(view) * axes[i];
      ImVec2 e(c.x + v.x * 24, c.y - v.y * 24);
      dl->AddLine(c, e, colors[i], 2.0f);
      dl->AddText(ImVec2(e.x - 3, e.y - 7), colors[i], names[i]);
    }
    if (selection_.character >= 0) {
      for (const JointMarker& m : geometry.joints) {
        if (m.character != selection_.character || m.joint != selection_.joint) continue;
        glm::vec2 px;
        if (ProjectToViewport(view_proj, m.world, {view_pos_.x, view_pos_.y}, {view_size_.x, view_size_.y}, &px)) {
          const std::string& name = project_.scene.characters[m.character].skeleton.joint(m.joint).name;
          dl->AddText(ImVec2(px.x + 10, px.y - 18), IM_COL32(255, 170, 60, 255), name.c_str());
          if (selected_pixel != nullptr) *selected_pixel = px;
        }
      }
    }
  }

  GLFWwindow* window_;
  Renderer* renderer_;
  core::Project project_;
  std::string path_;
  core::UndoStack undo_;
  uint64_t saved_revision_ = 0;
  int current_clip_ = -1;
  float time_ = 0.0f;
  bool playing_ = false;
  bool loop_ = true;
  Selection selection_;
  bool scroll_to_selection_ = false;
  std::map<std::pair<int, int>, float> overrides_;
  std::vector<std::vector<float>> poses_;
  OrbitCamera camera_;
  bool dragging_camera_ = false;
  bool rotating_joint_ = false;
  int curve_dof_ = -1;
  bool show_curves_ = false;
  int drag_key_ = -1;
  ImVec2 drag_start_{0, 0};
  std::deque<std::string> log_;
  std::string status_ = "Ready";
  std::deque<float> frame_ms_;
  float menu_h_ = 20, status_h_ = 24, left_w_ = 240, right_w_ = 300, timeline_h_ = 180;
  ImVec2 view_pos_{0, 0}, view_size_{1, 1};
  bool open_popup_ = false;
  bool popup_save_as_ = false;
  char path_buffer_[1024] = {};
  std::string popup_error_;
};

void ApplyTheme() {
  ImGui::StyleColorsDark();
  ImGuiStyle& s = ImGui::GetStyle();
  s.WindowRounding = 0.0f;
  s.FrameRounding = 3.0f;
  s.GrabRounding = 3.0f;
  s.WindowBorderSize = 1.0f;
  s.FramePadding = ImVec2(6, 3);
  s.ItemSpacing = ImVec2(6, 4);
  s.WindowPadding = ImVec2(8, 6);
  s.IndentSpacing = 13.0f;
  ImVec4* c = s.Colors;
  c[ImGuiCol_WindowBg] = ImVec4(0.155f, 0.16f, 0.172f, 1.0f);
  c[ImGuiCol_PopupBg] = ImVec4(0.13f, 0.135f, 0.145f, 0.98f);
  c[ImGuiCol_MenuBarBg] = ImVec4(0.12f, 0.125f, 0.135f, 1.0f);
  c[ImGuiCol_TitleBg] = ImVec4(0.12f, 0.125f, 0.135f, 1.0f);
  c[ImGuiCol_TitleBgActive] = ImVec4(0.14f, 0.145f, 0.16f, 1.0f);
  c[ImGuiCol_Border] = ImVec4(0.07f, 0.07f, 0.08f, 1.0f);
  c[ImGuiCol_FrameBg] = ImVec4(0.24f, 0.245f, 0.265f, 1.0f);
  c[ImGuiCol_FrameBgHovered] = ImVec4(0.3f, 0.31f, 0.34f, 1.0f);
  c[ImGuiCol_FrameBgActive] = ImVec4(0.34f, 0.36f, 0.4f, 1.0f);
  c[ImGuiCol_Button] = ImVec4(0.27f, 0.28f, 0.30f, 1.0f);
  c[ImGuiCol_ButtonHovered] = ImVec4(0.33f, 0.35f, 0.39f, 1.0f);
  c[ImGuiCol_ButtonActive] = ImVec4(0.28f, 0.44f, 0.7f, 1.0f);
  c[ImGuiCol_Header] = ImVec4(0.26f, 0.40f, 0.62f, 0.75f);
  c[ImGuiCol_HeaderHovered] = ImVec4(0.30f, 0.45f, 0.68f, 0.8f);
  c[ImGuiCol_HeaderActive] = ImVec4(0.32f, 0.48f, 0.72f, 1.0f);
  c[ImGuiCol_SliderGrab] = ImVec4(0.40f, 0.58f, 0.86f, 1.0f);
  c[ImGuiCol_SliderGrabActive] = ImVec4(0.50f, 0.66f, 0.92f, 1.0f);
  c[ImGuiCol_CheckMark] = ImVec4(0.55f, 0.72f, 0.98f, 1.0f);
  c[ImGuiCol_Text] = ImVec4(0.88f, 0.88f, 0.9f, 1.0f);
  c[ImGuiCol_TextDisabled] = ImVec4(0.52f, 0.52f, 0.56f, 1.0f);

  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // the layout is fixed; nothing to remember between runs
  const char* fonts[] = {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"};
  for (const char* f : fonts) {
    if (std::filesystem::exists(f)) {
      static const ImWchar kRanges[] = {0x0020, 0x00FF, 0x2014, 0x2014, 0};
      if (io.Fonts->AddFontFromFileTTF(f, 15.0f, nullptr, kRanges) != nullptr) return;
    }
  }
  io.Fonts->AddFontDefault();
}

bool WritePng(const Rgba8Image& image, const std::string& path, std::string* error) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) {
    *error = "cannot write '" + path + "': " + OIIO::geterror();
    return false;
  }
  // RGB: the window has no meaningful alpha.
  std::vector<uint8_t> rgb(static_cast<size_t>(image.width) * image.height * 3);
  for (size_t i = 0, n = static_cast<size_t>(image.width) * image.height; i < n; ++i) {
    std::memcpy(&rgb[i * 3], &image.pixels[i * 4], 3);
  }
  OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
  if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::UINT8, rgb.data()) || !out->close()) {
    *error = "cannot write '" + path + "': " + out->geterror();
    return false;
  }
  return true;
}

void GlfwError(int code, const char* message) { std::fprintf(stderr, "GLFW error %d: %s\n", code, message); }

}  // namespace

int RunEditor(int argc, char** argv) {
  Options options;
  std::string error;
  if (!ParseOptions(argc, argv, &options, &error)) {
    if (!error.empty()) std::fprintf(stderr, "kinevo: %s\n", error.c_str());
    std::fprintf(stderr,
                 "usage: kinevo [PROJECT.kinevo] [--screenshot OUT.png] [--frames N] [--time T]\n"
                 "              [--select JOINT] [--clip NAME] [--size WxH] [--curves]\n"
                 "              [--script FILE]\n");
    return error.empty() ? 0 : 2;
  }
  core::Project project;
  if (!options.project.empty()) {
    core::Expected<core::Project> loaded = core::LoadProject(options.project);
    if (!loaded) {
      std::fprintf(stderr, "kinevo: %s\n", loaded.message().c_str());
      return 1;
    }
    project = std::move(loaded).value();
  }

  glfwSetErrorCallback(GlfwError);
  if (!glfwInit()) {
    std::fprintf(stderr, "kinevo: cannot open a window (no display? run under xvfb-run)\n");
    return 1;
  }
  if (!glfwVulkanSupported()) {
    std::fprintf(stderr, "kinevo: no Vulkan loader/ICD found (install mesa-vulkan-drivers)\n");
    glfwTerminate();
    return 1;
  }
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  GLFWwindow* window = glfwCreateWindow(options.width, options.height, "Kinevo", nullptr, nullptr);
  if (window == nullptr) {
    glfwTerminate();
    return 1;
  }
  int exit_code = 0;
  {
    auto renderer_owner = std::make_unique<Renderer>();
    Renderer& renderer = *renderer_owner;
    core::Status s = renderer.Init(window);
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ApplyTheme();
    ImGui_ImplGlfw_InitForVulkan(window, true);
    if (s) s = renderer.InitImGui();
    if (!s) {
      std::fprintf(stderr, "kinevo: %s\n", s.message().c_str());
      exit_code = 1;
    } else {
      Editor editor(window, &renderer);
      editor.SetProject(std::move(project), options.project);
      if (!options.clip.empty() && !editor.SelectClipByName(options.clip)) {
        std::fprintf(stderr, "kinevo: the project has no clip '%s'\n", options.clip.c_str());
        exit_code = 2;
      }
      if (!options.select.empty() && !editor.SelectJointByName(options.select)) {
        std::fprintf(stderr, "kinevo: no character in the project has a joint '%s'\n", options.select.c_str());
        exit_code = 2;
      }
      editor.SetTime(options.time);
      if (options.curves) editor.ShowCurves();
      const bool screenshot = !options.screenshot.empty();
      std::vector<std::string> script;
      size_t script_line = 0;
      if (!options.script.empty()) {
        std::ifstream file(options.script);
        if (!file) {
          std::fprintf(stderr, "kinevo: cannot read the script '%s'\n", options.script.c_str());
          exit_code = 2;
        }
        for (std::string line; std::getline(file, line);) script.push_back(line);
      }
      int frame = 0;
      auto last = std::chrono::steady_clock::now();
      while (exit_code == 0 && !glfwWindowShouldClose(window)) {
        glfwPollEvents();
        auto now = std::chrono::steady_clock::now();
        float dt = std::chrono::duration<float>(now - last).count();
        last = now;
        std::string script_shot;
        if (!options.script.empty()) {
          // One script line per frame, so the window shows every step.
          if (script_line >= script.size()) break;
          core::Status line = editor.RunScriptLine(script[script_line], &script_shot);
          ++script_line;
          if (!line) {
            std::fprintf(stderr, "kinevo: %s:%zu: %s\n", options.script.c_str(), script_line, line.message().c_str());
            exit_code = 1;
            break;
          }
        }
        const bool capture_now = (screenshot && frame + 1 >= options.frames) || !script_shot.empty();
        Rgba8Image image;
        glm::vec2 selected_pixel(-1.0f);
        s = editor.Frame(std::min(dt, 0.1f), capture_now ? &image : nullptr, &selected_pixel);
        if (!s) {
          std::fprintf(stderr, "kinevo: %s\n", s.message().c_str());
          exit_code = 1;
          break;
        }
        ++frame;
        if (capture_now) {
          const std::string& out = script_shot.empty() ? options.screenshot : script_shot;
          if (image.width == 0 || !WritePng(image, out, &error)) {
            std::fprintf(stderr, "kinevo: %s\n", image.width == 0 ? "nothing was rendered" : error.c_str());
            exit_code = 1;
          } else {
            // A machine-readable line for tests: where the selected joint projects.
            std::printf("screenshot %s %dx%d selected_pixel %.1f %.1f\n", out.c_str(), image.width,
                        image.height, selected_pixel.x, selected_pixel.y);
          }
          if (script_shot.empty() || exit_code != 0) break;
        }
      }
      renderer.WaitIdle();
    }
    ImGui_ImplGlfw_Shutdown();
    // The renderer shuts the ImGui Vulkan backend down in its destructor,
    // before the context goes away.
    renderer_owner.reset();
    ImGui::DestroyContext();
  }
  glfwDestroyWindow(window);
  glfwTerminate();
  return exit_code;
}

}  // namespace kinevo::ui
