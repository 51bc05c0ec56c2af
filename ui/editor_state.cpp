#include "ui/editor_state.h"

#include <algorithm>
#include <cmath>

#include "core/project/project_io.h"

namespace kinevo::ui {

void EditorState::SetProject(core::Project p, std::string from_path) {
  project = std::move(p);
  path = std::move(from_path);
  ++project_serial;
  undo.Clear();
  saved_revision = undo.revision();
  current_clip = -1;
  selection = {};
  selected_node = -1;
  frame_all_requested = true;
  selected_keys.clear();
  overrides.clear();
  live_drive.clear();
  blend_preview.clear();
  pad_drive = PadDrive();  // the new project's characters are not the old one's
  time = TimeStart();
  EvaluatePoses();
}

bool EditorState::Open(const std::string& file) {
  core::Expected<core::Project> p = core::LoadProject(file);
  if (!p) {
    LogError("Open failed: " + p.message());
    return false;
  }
  SetProject(std::move(p).value(), file);
  Log("Opened " + file);
  return true;
}

bool EditorState::Save(const std::string& file) {
  core::Status s = core::SaveProject(project, file);
  if (!s) {
    LogError("Save failed: " + s.message());
    return false;
  }
  path = file;
  saved_revision = undo.revision();
  Log("Saved " + file);
  return true;
}

void EditorState::Log(std::string message) {
  status = message;
  log.push_back({std::move(message), false});
  if (log.size() > 500) log.pop_front();
}

void EditorState::LogError(std::string message) {
  status = message;
  log.push_back({std::move(message), true});
  if (log.size() > 500) log.pop_front();
}

bool EditorState::SelectJointByName(const std::string& name) {
  for (size_t c = 0; c < project.scene.characters.size(); ++c) {
    int j = project.scene.characters[c].skeleton.FindJoint(name);
    if (j >= 0) {
      selection = {static_cast<int>(c), j};
      scroll_to_selection = true;
      return true;
    }
  }
  return false;
}

bool EditorState::SelectClipByName(const std::string& name) {
  int c = project.FindClip(name);
  if (c < 0) return false;
  SwitchClip(c);
  return true;
}

void EditorState::SwitchClip(int clip) {
  if (clip != current_clip) selected_keys.clear();
  current_clip = clip;
  overrides.clear();
  time = std::clamp(time, TimeStart(), TimeEnd());
}

std::vector<int> EditorState::SelectedDofs() const {
  std::vector<int> dofs;
  if (selection.character < 0) return dofs;
  const core::Joint& j =
      project.scene.characters[selection.character].skeleton.joint(selection.joint);
  for (int d : j.translation_dof) {
    if (d >= 0) dofs.push_back(d);
  }
  for (int d : j.rotation_dof) {
    if (d >= 0) dofs.push_back(d);
  }
  return dofs;
}

void EditorState::ValidateKeySelection() {
  const core::Clip* clip = CurrentClip();
  if (clip == nullptr) {
    selected_keys.clear();
    return;
  }
  std::erase_if(selected_keys, [&](const core::KeyRef& r) {
    return r.channel < 0 || r.channel >= static_cast<int>(clip->channels.size()) || r.key < 0 ||
           r.key >= clip->channels[r.channel].curve.KeyCount();
  });
}

core::Status EditorState::CheckInvariants() const {
  if (core::Status valid = project.Validate(); !valid) {
    return core::Status::Error("the project does not validate: " + valid.message());
  }
  const auto& characters = project.scene.characters;
  if (current_clip < -1 || current_clip >= static_cast<int>(project.clips.size())) {
    return core::Status::Error("current_clip " + std::to_string(current_clip) +
                               " is out of range (" + std::to_string(project.clips.size()) +
                               " clips)");
  }
  if (selection.character >= static_cast<int>(characters.size()) ||
      (selection.character >= 0 &&
       (selection.joint < 0 ||
        selection.joint >= characters[selection.character].skeleton.JointCount()))) {
    return core::Status::Error("the selection (character " + std::to_string(selection.character) +
                               ", joint " + std::to_string(selection.joint) + ") is out of range");
  }
  if (selected_node >= static_cast<int>(project.scene.nodes.size())) {
    return core::Status::Error("selected_node " + std::to_string(selected_node) +
                               " is out of range");
  }
  if (const core::Clip* clip = CurrentClip()) {
    for (const core::KeyRef& r : selected_keys) {
      if (r.channel < 0 || r.channel >= static_cast<int>(clip->channels.size()) || r.key < 0 ||
          r.key >= clip->channels[r.channel].curve.KeyCount()) {
        return core::Status::Error("a selected key (channel " + std::to_string(r.channel) +
                                   ", key " + std::to_string(r.key) + ") is not in clip '" +
                                   clip->name + "'");
      }
    }
  } else if (!selected_keys.empty()) {
    return core::Status::Error(std::to_string(selected_keys.size()) +
                               " keys are selected with no current clip");
  }
  if (!(time >= TimeStart() - 1e-4f && time <= TimeEnd() + 1e-4f)) {
    return core::Status::Error("the playhead " + std::to_string(time) + " s is outside [" +
                               std::to_string(TimeStart()) + ", " + std::to_string(TimeEnd()) +
                               "]");
  }
  return core::Status::Ok();
}

const core::Clip* EditorState::CurrentClip() const {
  return current_clip >= 0 && current_clip < static_cast<int>(project.clips.size())
             ? &project.clips[current_clip]
             : nullptr;
}
float EditorState::TimeStart() const {
  return CurrentClip() ? 0.0f : project.timeline.start;
}
float EditorState::TimeEnd() const {
  return CurrentClip() ? CurrentClip()->duration : project.timeline.end;
}
float EditorState::FrameRate() const {
  return CurrentClip() ? CurrentClip()->frame_rate : project.timeline.frame_rate;
}
int EditorState::Frame() const {
  return static_cast<int>(std::lround((time - TimeStart()) * FrameRate()));
}
int EditorState::FrameCount() const {
  return std::max(1, static_cast<int>(std::lround((TimeEnd() - TimeStart()) * FrameRate())));
}
float EditorState::SnapTime(float t) const {
  return TimeStart() + std::round((t - TimeStart()) * FrameRate()) / FrameRate();
}

void EditorState::Advance(float dt) {
  float t = time + dt;
  const float start = TimeStart(), end = TimeEnd();
  if (t > end) {
    if (loop) {
      t = start + std::fmod(t - start, std::max(end - start, 1e-3f));
    } else {
      t = end;
      playing = false;
    }
  }
  ChangeTime(t);
}

void EditorState::ChangeTime(float t) {
  t = std::clamp(t, TimeStart(), TimeEnd());
  if (t != time) overrides.clear();  // unkeyed edits last until the frame changes, as in Blender
  time = t;
}

void EditorState::EvaluatePoses() {
  const auto& chars = project.scene.characters;
  poses.resize(chars.size());
  pose_stages.resize(chars.size());
  pose_pipelines.resize(chars.size());
  live_springs.resize(chars.size());
  const core::Clip* clip = CurrentClip();
  for (size_t c = 0; c < chars.size(); ++c) {
    const int character = static_cast<int>(c);
    std::vector<DofValue> driven = OverridesFor(live_drive, character);
    if (!blend_preview.empty()) {
      const std::vector<DofValue> mix = OverridesFor(blend_preview, character);
      driven.insert(driven.end(), mix.begin(), mix.end());
    }
    const PoseResult& r =
        pose_pipelines[c].Evaluate(chars[c].skeleton, SourceFor(project, clip, character),
                                   {OverridesFor(overrides, character), std::move(driven)}, time);
    poses[c] = r.pose;
    pose_stages[c] = r.stage;
    if (springs_live)
      live_springs[c].Apply(project, character, SourceFor(project, clip, character),
                            {undo.revision(), project_serial, current_clip}, time, poses[c],
                            pose_stages[c]);
  }
}

bool EditorState::Execute(std::unique_ptr<core::Command> command, bool merge) {
  std::string label = command->Label();
  core::Status s = undo.Execute(project, std::move(command), merge);
  ValidateKeySelection();
  if (!s) {
    LogError(s.message());
    return false;
  }
  Log(label);
  return true;
}

void EditorState::Undo() {
  std::string label = undo.UndoLabel();
  // Unkeyed edits are dropped: after an undo the view shows the project.
  overrides.clear();
  if (undo.Undo(project)) Log("Undo " + label);
  ValidateKeySelection();
}

void EditorState::Redo() {
  std::string label = undo.RedoLabel();
  overrides.clear();
  if (undo.Redo(project)) Log("Redo " + label);
  ValidateKeySelection();
}

int EditorState::KeyClip() {
  const core::Clip* clip = CurrentClip();
  if (selection.character < 0) return -1;
  const std::string& name = project.scene.characters[selection.character].name;
  if (clip == nullptr || clip->character != name) {
    LogError("Choose a clip of '" + name + "' in the timeline panel to insert keys");
    return -1;
  }
  return current_clip;
}

bool EditorState::HasKeyAt(int dof) const {
  const core::Clip* clip = CurrentClip();
  if (clip == nullptr || selection.character < 0) return false;
  const core::Skeleton& sk = project.scene.characters[selection.character].skeleton;
  int ch = clip->FindChannel(sk.dof(dof).name);
  if (ch < 0) return false;
  // The keys nearest the playhead, found by the curve's own search (a
  // capture's sampled channel builds no key vector).
  const core::Curve& curve = clip->channels[ch].curve;
  const int n = curve.KeyCount();
  if (n == 0) return false;
  const int s = std::max(curve.FindSegment(time), 0);
  for (int k = s; k <= std::min(s + 1, n - 1); ++k) {
    if (std::abs(curve.KeyTime(k) - time) < 0.5f / FrameRate()) return true;
  }
  return false;
}

namespace {

std::unique_ptr<core::Command> KeyCommand(const EditorState& s, int clip, int dof) {
  const core::Skeleton& sk = s.project.scene.characters[s.selection.character].skeleton;
  core::Key key = core::MakeKey(s.SnapTime(s.time), s.poses[s.selection.character][dof]);
  return core::InsertKeyCommand(clip, sk.dof(dof).name, core::ChannelKind::kDof, key);
}

}  // namespace

void EditorState::KeyDof(int dof) {
  int clip = KeyClip();
  if (clip < 0) return;
  EvaluatePoses();
  Execute(KeyCommand(*this, clip, dof));
  overrides.erase({selection.character, dof});
}

void EditorState::KeySelectedJoint() {
  if (selection.character < 0) {
    LogError("Select a joint to insert keys");
    return;
  }
  int clip = KeyClip();
  if (clip < 0) return;
  EvaluatePoses();
  std::vector<std::unique_ptr<core::Command>> commands;
  for (int d : SelectedDofs()) commands.push_back(KeyCommand(*this, clip, d));
  if (commands.empty()) return;
  const std::string& joint =
      project.scene.characters[selection.character].skeleton.joint(selection.joint).name;
  Execute(core::MacroCommand("Insert keys on " + joint, std::move(commands)));
  for (int d : SelectedDofs()) overrides.erase({selection.character, d});
}

void EditorState::DeleteKeysAtFrame() {
  const core::Clip* clip = CurrentClip();
  if (clip == nullptr || selection.character < 0) return;
  const core::Skeleton& sk = project.scene.characters[selection.character].skeleton;
  std::vector<std::unique_ptr<core::Command>> commands;
  for (int d : SelectedDofs()) {
    int ch = clip->FindChannel(sk.dof(d).name);
    if (ch < 0) continue;
    const core::Curve& curve = clip->channels[ch].curve;
    for (int k = 0; k < curve.KeyCount(); ++k) {
      if (std::abs(curve.KeyTime(k) - time) < 0.5f / FrameRate()) {
        commands.push_back(core::RemoveKeyCommand(current_clip, ch, k));
        break;
      }
    }
  }
  if (commands.empty()) {
    LogError("No keys at this frame on " + sk.joint(selection.joint).name);
    return;
  }
  Execute(
      core::MacroCommand("Delete keys on " + sk.joint(selection.joint).name, std::move(commands)));
}

}  // namespace kinevo::ui

#include "ui/crowd/crowd_player.h"
#include "ui/evolve/evolve_workspace.h"
#include "ui/mogen/mogen_workspace.h"
#include "ui/direct/direct_tool.h"

namespace kinevo::ui {

CrowdPlayer& EditorState::crowd() {
  if (crowd_ == nullptr) crowd_ = std::make_shared<CrowdPlayer>();
  return *crowd_;
}

EvolveWorkspace& EditorState::evolve() {
  if (evolve_ == nullptr) evolve_ = std::make_shared<EvolveWorkspace>();
  return *evolve_;
}

DirectTool& EditorState::direct_tool() {
  if (direct_tool_ == nullptr) direct_tool_ = std::make_shared<DirectTool>();
  return *direct_tool_;
}

MogenWorkspace& EditorState::mogen() {
  if (mogen_ == nullptr) mogen_ = std::make_shared<MogenWorkspace>();
  return *mogen_;
}

}  // namespace kinevo::ui
