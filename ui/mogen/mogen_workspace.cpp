#include "ui/mogen/mogen_workspace.h"

// Section index: names and presets; the document (Sync, Load, Commit);
// setup; modes; the step loop (Update, Advance, StepOnce, Show); the
// draw-ahead prediction; record; what the panel shows.

#include <algorithm>
#include <cmath>
#include <set>

#include <nlohmann/json.hpp>

#include "core/base/json_reader.h"
#include "core/base/status_try.h"
#include "core/base/unique_name.h"
#include "core/clip/clip.h"
#include "core/command/command.h"
#include "learn/mogen/evaluation.h"
#include "learn/mogen/memory_file.h"
#include "session/learning/project_training.h"
#include "ui/editor_state.h"

namespace kinevo::ui {

namespace lm = learn::mogen;

namespace {

constexpr const char* kFormat = "kinevo-mogen-mode";
// A root step longer than this (m per ΔT, 15 m/s) is a jump of the input —
// the driving clip looping, a scrub — not motion: it counts as standing still.
constexpr float kMaxRootStep = 0.5f;
// The ghosts ahead: every 6th predicted step (0.2 s apart) over the second.
constexpr int kAheadEvery = 6;
// The trail behind: steps ago.
constexpr int kTrail[] = {6, 12, 18};

// The classifier's sections of the character, then "other" for the DOFs no
// section reads (the root's ground-plane position and heading), so every
// DOF has a row in the driven / completed tree.
std::vector<MogenWorkspace::Section> SectionsOf(const core::Skeleton& skeleton,
                                                const std::string& character) {
  std::vector<MogenWorkspace::Section> out;
  std::vector<uint8_t> covered(static_cast<size_t>(skeleton.DofCount()), 0);
  for (const learn::Section& s : session::CharacterSections(skeleton, character)) {
    MogenWorkspace::Section section{s.name, {}};
    for (int d : s.dofs) {
      if (d < 0 || d >= skeleton.DofCount() || covered[static_cast<size_t>(d)] != 0) continue;
      covered[static_cast<size_t>(d)] = 1;
      section.dofs.push_back(d);
    }
    if (!section.dofs.empty()) out.push_back(std::move(section));
  }
  MogenWorkspace::Section other{"other", {}};
  for (int d = 0; d < skeleton.DofCount(); ++d) {
    if (covered[static_cast<size_t>(d)] == 0) other.dofs.push_back(d);
  }
  if (!other.dofs.empty()) out.push_back(std::move(other));
  return out;
}

std::vector<std::string> DofNames(const core::Skeleton& skeleton) {
  std::vector<std::string> names;
  for (const core::Dof& d : skeleton.Dofs()) names.push_back(d.name);
  return names;
}

}  // namespace

const char* MogenModeName(MogenMode mode) {
  switch (mode) {
    case MogenMode::kIdle:
      return "idle";
    case MogenMode::kTrain:
      return "train";
    case MogenMode::kSupervise:
      return "supervise";
    case MogenMode::kAutopilot:
      return "autopilot";
  }
  return "idle";
}

std::vector<std::string> MogenWorkspace::CompleterNames() {
  return {"mogen", "mogen-paper", "hold", "linear", "nearest"};
}

std::vector<std::string> MogenWorkspace::PresetNames() {
  return {"hips", "hips + right arm", "legs", "everything", "nothing"};
}

MogenWorkspace::MogenWorkspace() = default;

MogenWorkspace::~MogenWorkspace() {
  predict_job_.Wait();
}

bool MogenWorkspace::Fail(EditorState& state, std::string message) {
  error_ = message;
  state.LogError(std::move(message));
  return false;
}

// ---- the document -----------------------------------------------------------

void MogenWorkspace::ResetSetup(EditorState& state, int character) {
  const auto& characters = state.project.scene.characters;
  character_ = characters.empty() ? -1 : 0;
  if (character >= 0 && character < static_cast<int>(characters.size())) {
    character_ = character;
  } else {
    // The character the first clip animates: the one an animator trains.
    for (size_t c = 0; !state.project.clips.empty() && c < characters.size(); ++c) {
      if (characters[c].name == state.project.clips.front().character) {
        character_ = static_cast<int>(c);
      }
    }
  }
  completer_ = "mogen";
  trained_.reset();
  memory_text_.clear();
  training_frames_.clear();
  driven_.clear();
  sections_.clear();
  layout_ = {};
  dof_names_.clear();
  character_name_.clear();
  pen_only_ = false;
  SetEnv(0);
  if (character_ < 0) return;
  const core::Character& ch = characters[static_cast<size_t>(character_)];
  character_name_ = ch.name;
  layout_ = lm::ChannelsFor(ch.skeleton);
  SetEnv(0);
  dof_names_ = DofNames(ch.skeleton);
  driven_.assign(static_cast<size_t>(ch.skeleton.DofCount()), 0);
  sections_ = SectionsOf(ch.skeleton, ch.name);
  // By default the user drives the hips (the paper's §4.1 experiment).
  if (!ch.skeleton.Joints().empty()) {
    for (int d = 0; d < ch.skeleton.DofCount(); ++d) {
      if (ch.skeleton.dof(d).joint == 0) driven_[static_cast<size_t>(d)] = 1;
    }
  }
}

void MogenWorkspace::Sync(EditorState& state) {
  // Every frame: compared in place (the memory makes the text large), copied
  // only when it changed.
  static const std::string kAbsent;
  const auto it = state.project.extensions.find(kExtension);
  const std::string& now = it == state.project.extensions.end() ? kAbsent : it->second;
  if (synced_once_ && synced_serial_ == state.project_serial && now == synced_text_) {
    // The character may have lost DOFs under us (an edit of the skeleton).
    if (character_ >= 0 &&
        (character_ >= static_cast<int>(state.project.scene.characters.size()) ||
         state.project.scene.characters[static_cast<size_t>(character_)].skeleton.DofCount() !=
             static_cast<int>(driven_.size()))) {
      synced_once_ = false;
    } else {
      return;
    }
  }
  // Another document (undo, redo, Open): a run of the old one ends here,
  // without committing anything.
  predict_job_.Wait();
  predict_copy_.reset();
  mode_ = MogenMode::kIdle;
  run_.reset();
  ahead_.clear();
  if (synced_serial_ != state.project_serial) recorded_.clear();
  synced_once_ = true;
  synced_serial_ = state.project_serial;
  synced_text_ = now;
  error_.clear();
  ResetSetup(state, -1);
  if (now.empty()) return;
  if (core::Status s = Load(state, now); !s) {
    ResetSetup(state, -1);
    error_ = s.message();
    state.LogError(s.message());
  }
}

core::Status MogenWorkspace::Load(EditorState& state, const std::string& text) {
  const std::string file = state.path.empty() ? state.project.name : state.path;
  auto parsed = core::ParseJson(text, file + " /extensions/mogen");
  if (!parsed) return parsed.status();
  const core::JsonCursor root(*parsed, file, "/extensions/mogen");
  KINEVO_TRY(root.ExpectObject());
  auto format = root.StringAt("format");
  if (!format) return format.status();
  if (*format != kFormat) {
    return root.ErrorAt("format",
                        "expected \"" + std::string(kFormat) + "\", got \"" + *format + "\"");
  }
  auto version = root.IntegerAt("version", 1, 1);
  if (!version) return version.status();
  auto name = root.StringAt("character");
  if (!name) return name.status();
  const auto& characters = state.project.scene.characters;
  int c = -1;
  for (size_t i = 0; i < characters.size(); ++i) {
    if (characters[i].name == *name) c = static_cast<int>(i);
  }
  if (c < 0) return root.ErrorAt("character", "no character \"" + *name + "\" in the scene");
  const core::Skeleton& skeleton = characters[static_cast<size_t>(c)].skeleton;
  auto completer = root.StringAt("completer");
  if (!completer) return completer.status();
  const std::vector<std::string> names = CompleterNames();
  if (std::find(names.begin(), names.end(), *completer) == names.end()) {
    return root.ErrorAt("completer", "unknown completer \"" + *completer +
                                         "\" (mogen, mogen-paper, hold, linear, nearest)");
  }
  auto driven = root.Member("driven");
  if (!driven) return driven.status();
  KINEVO_TRY(driven->ExpectArray());
  if (driven->size() > static_cast<size_t>(skeleton.DofCount())) {
    return driven->Error("expected at most " + std::to_string(skeleton.DofCount()) +
                         " DOF names, got " + std::to_string(driven->size()));
  }
  std::vector<uint8_t> mask(static_cast<size_t>(skeleton.DofCount()), 0);
  for (size_t i = 0; i < driven->size(); ++i) {
    const core::JsonCursor e = driven->Element(i);
    auto dof = e.String();
    if (!dof) return dof.status();
    const int d = skeleton.FindDof(*dof);
    if (d < 0) return e.Error("no DOF \"" + *dof + "\" on character \"" + *name + "\"");
    mask[static_cast<size_t>(d)] = 1;
  }
  bool pen_only = false;
  if (root.Find("pen")) {
    auto pen = root.StringAt("pen");
    if (!pen) return pen.status();
    if (*pen != "ik" && *pen != "relation") {
      return root.ErrorAt("pen", "expected \"ik\" or \"relation\", got \"" + *pen + "\"");
    }
    pen_only = *pen == "relation";
  }
  std::shared_ptr<lm::Generator> trained;
  std::string memory_text;
  int env = 0;
  const lm::PoseChannels layout = lm::ChannelsFor(skeleton);
  if (auto memory = root.Find("memory")) {
    memory_text = memory->value().dump();
    const std::string source = file + " /extensions/mogen/memory";
    auto g = lm::MemoryFromJson(memory_text, source);
    if (!g) {
      // MemoryFromJson names "<source> <pointer>": join the two paths.
      std::string why = g.status().message();
      if (why.rfind(source + " /", 0) == 0) why.erase(source.size(), 1);
      return core::Status::Error(why);
    }
    // The DOFs' channels, then perhaps the pen's two (a memory from before
    // the pen channels has none).
    std::vector<lm::DimChannel> dofs = (*g)->channels();
    const size_t n = layout.channels.size();
    if (dofs.size() == n + 2 && dofs[n].name == kPadX && dofs[n + 1].name == kPadY) {
      env = 2;
      dofs.resize(n);
    }
    if (core::Status s = lm::CheckChannels(layout, dofs); !s) {
      return memory->ErrorAt("channels", s.message());
    }
    trained = std::shared_ptr<lm::Generator>(std::move(*g));
  }
  character_ = c;
  character_name_ = *name;
  layout_ = layout;
  SetEnv(env);
  pen_only_ = pen_only && env == 2;
  dof_names_ = DofNames(skeleton);
  driven_ = std::move(mask);
  completer_ = *completer;
  trained_ = std::move(trained);
  memory_text_ = std::move(memory_text);
  sections_ = SectionsOf(skeleton, *name);
  return core::Status::Ok();
}

std::string MogenWorkspace::DocumentText(bool with_new_memory) const {
  nlohmann::json doc = nlohmann::json::object();
  doc["format"] = kFormat;
  doc["version"] = 1;
  doc["character"] = character_name_;
  doc["completer"] = completer_;
  nlohmann::json driven = nlohmann::json::array();
  for (size_t d = 0; d < driven_.size(); ++d) {
    if (driven_[d] != 0) driven.push_back(dof_names_[d]);
  }
  doc["driven"] = std::move(driven);
  if (pen_only_) doc["pen"] = "relation";
  if (with_new_memory && trained_ != nullptr) {
    doc["memory"] = nlohmann::json::parse(lm::MemoryToJson(*trained_));
  } else if (!memory_text_.empty()) {
    doc["memory"] = nlohmann::json::parse(memory_text_);
  }
  return doc.dump();
}

bool MogenWorkspace::Commit(EditorState& state, std::string label, bool with_new_memory) {
  std::string text = DocumentText(with_new_memory);
  std::string memory;
  if (with_new_memory && trained_ != nullptr) {
    memory = nlohmann::json::parse(text)["memory"].dump();
  }
  if (!state.Execute(core::SetExtensionCommand(kExtension, text, std::move(label)))) return false;
  synced_text_ = std::move(text);
  synced_once_ = true;
  synced_serial_ = state.project_serial;
  if (with_new_memory) memory_text_ = std::move(memory);
  error_.clear();
  return true;
}

// ---- setup --------------------------------------------------------------------

bool MogenWorkspace::SetCharacter(EditorState& state, int character) {
  Sync(state);
  const auto& characters = state.project.scene.characters;
  if (character < 0 || character >= static_cast<int>(characters.size())) {
    return Fail(state, "MoGen: no character " + std::to_string(character));
  }
  if (character == character_) return true;
  Stop(state);
  // A new character starts over: its own channels, no memory.
  const std::string completer = completer_;
  ResetSetup(state, character);
  completer_ = completer;
  return Commit(state, "MoGen character " + character_name_, false);
}

bool MogenWorkspace::SetDriven(EditorState& state, const std::vector<int>& dofs, bool drive,
                               const std::string& label) {
  Sync(state);
  if (character_ < 0) return Fail(state, "MoGen: the scene has no character");
  bool changed = false;
  for (int d : dofs) {
    if (d < 0 || d >= static_cast<int>(driven_.size())) continue;
    const uint8_t v = drive ? 1 : 0;
    if (driven_[static_cast<size_t>(d)] != v) changed = true;
    driven_[static_cast<size_t>(d)] = v;
  }
  if (!changed) return true;
  return Commit(state, label, false);
}

bool MogenWorkspace::ApplyPreset(EditorState& state, const std::string& preset) {
  Sync(state);
  if (character_ < 0) return Fail(state, "MoGen: the scene has no character");
  const core::Skeleton& skeleton =
      state.project.scene.characters[static_cast<size_t>(character_)].skeleton;
  std::vector<uint8_t> mask(driven_.size(), 0);
  auto joint_dofs = [&](const std::vector<std::string>& prefixes) {
    for (int d = 0; d < skeleton.DofCount(); ++d) {
      const std::string& joint = skeleton.joint(skeleton.dof(d).joint).name;
      for (const std::string& p : prefixes) {
        if (joint.rfind(p, 0) == 0) mask[static_cast<size_t>(d)] = 1;
      }
    }
  };
  const std::string root = skeleton.Joints().empty() ? "" : skeleton.joint(0).name;
  if (preset == "hips") {
    joint_dofs({root});
  } else if (preset == "hips + right arm") {
    joint_dofs({root, "r_shoulder", "r_upper_arm", "r_elbow", "r_forearm", "r_hand", "r_wrist"});
  } else if (preset == "legs") {
    joint_dofs({"l_thigh", "l_knee", "l_ankle", "l_toe", "r_thigh", "r_knee", "r_ankle", "r_toe",
                "l_hip", "r_hip", "l_foot", "r_foot"});
  } else if (preset == "everything") {
    std::fill(mask.begin(), mask.end(), 1);
  } else if (preset != "nothing") {
    return Fail(state, "MoGen: no preset \"" + preset + "\"");
  }
  if (mask == driven_) return true;
  driven_ = std::move(mask);
  return Commit(state, "MoGen drives " + preset, false);
}

bool MogenWorkspace::SetCompleter(EditorState& state, const std::string& name) {
  Sync(state);
  const std::vector<std::string> names = CompleterNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    return Fail(state, "MoGen: no completer \"" + name + "\"");
  }
  if (character_ < 0) return Fail(state, "MoGen: the scene has no character");
  if (name == completer_) return true;
  const MogenMode was = mode_;
  Stop(state);
  completer_ = name;
  if (!Commit(state, "MoGen completer " + name, false)) return false;
  if (was == MogenMode::kSupervise || was == MogenMode::kAutopilot) Start(state, was);
  return true;
}

// ---- modes ----------------------------------------------------------------------

std::unique_ptr<lm::Completer> MogenWorkspace::MakeRunCompleter(std::string* why) const {
  if (completer_ == "mogen" || completer_ == "mogen-paper") {
    if (!has_memory()) {
      *why = "train first: the memory is empty";
      return nullptr;
    }
    if (completer_ == "mogen") return std::make_unique<lm::Generator>(*trained_);
    auto g = std::make_unique<lm::Generator>(trained_->channels(), lm::PaperSettings());
    g->LoadState(trained_->SaveState());
    return g;
  }
  std::unique_ptr<lm::Completer> c = lm::MakeCompleter(completer_, dim_layout_);
  if (c == nullptr) {
    *why = "no completer \"" + completer_ + "\"";
    return nullptr;
  }
  if (completer_ == "nearest") {
    if (training_frames_.empty()) {
      *why = "train first: nearest matches against this session's training frames";
      return nullptr;
    }
    const std::vector<uint8_t> all(static_cast<size_t>(dim_layout_.size()), 1);
    for (const std::vector<float>& f : training_frames_) {
      c->Observe(f, all);
      c->Step();
    }
  }
  return c;
}

bool MogenWorkspace::Start(EditorState& state, MogenMode mode) {
  Sync(state);
  Stop(state);
  error_.clear();
  if (mode == MogenMode::kIdle) return true;
  if (character_ < 0) return Fail(state, "MoGen: the scene has no character");
  if (mode == MogenMode::kSupervise &&
      std::find(driven_.begin(), driven_.end(), 0) == driven_.end()) {
    return Fail(state, "no DOF is completed: release one (uncheck it) to supervise");
  }
  if (mode == MogenMode::kTrain) {
    if (trained_ == nullptr) {
      // A first training while the pad drives here learns the pen too.
      SetEnv(PadDrivesCharacter(state) ? 2 : 0);
      trained_ = std::make_shared<lm::Generator>(dim_layout_.channels, lm::GeneratorSettings{});
    }
    // A clip of the character plays while the generator watches.
    const core::Clip* clip = state.CurrentClip();
    if (clip != nullptr && clip->character == character_name_) state.playing = true;
  } else {
    std::string why;
    run_ = MakeRunCompleter(&why);
    if (run_ == nullptr) return Fail(state, why);
    recorded_.clear();
    // A baseline starts from the pose shown now (the generator from what it
    // learned last): one step with every DOF driven.
    if (run_->name() != "mogen" && character_ < static_cast<int>(state.poses.size()) &&
        state.poses[static_cast<size_t>(character_)].size() == driven_.size()) {
      pen_ = state.drive_point;
      DimFrame(state.poses[static_cast<size_t>(character_)], {}, dim_);
      run_->Observe(dim_, std::vector<uint8_t>(dim_.size(), 1));
      run_->Step();
    }
  }
  mode_ = mode;
  run_steps_ = 0;
  accumulator_ = 0.0;
  last_in_.clear();
  ahead_.clear();
  // Continue from the pose shown now: the completed DOFs start where the
  // character stands, not at zero.
  if (character_ < static_cast<int>(state.poses.size())) {
    last_out_ = state.poses[static_cast<size_t>(character_)];
  } else {
    last_out_.clear();
  }
  prev_out_ = last_out_;
  state.Log(std::string("MoGen: ") + MogenModeName(mode));
  return true;
}

void MogenWorkspace::Stop(EditorState& state) {
  predict_job_.Wait();
  predict_copy_.reset();
  const MogenMode was = mode_;
  const int64_t steps = run_steps_;
  mode_ = MogenMode::kIdle;
  run_.reset();
  ahead_.clear();
  if (was == MogenMode::kTrain && steps > 0) {
    Commit(state, "Train MoGen (" + std::to_string(steps) + " steps)", true);
  }
}

bool MogenWorkspace::TrainOnClip(EditorState& state, int clip, int loops) {
  Sync(state);
  Stop(state);
  if (character_ < 0) return Fail(state, "MoGen: the scene has no character");
  if (clip < 0 || clip >= static_cast<int>(state.project.clips.size())) {
    return Fail(state, "MoGen: pick a clip to train on");
  }
  if (loops < 1 || loops > 50) {
    return Fail(state, "MoGen: loops must be 1 to 50, got " + std::to_string(loops));
  }
  const core::Clip& c = state.project.clips[static_cast<size_t>(clip)];
  if (c.character != character_name_) {
    return Fail(state, "MoGen: clip \"" + c.name + "\" animates \"" + c.character + "\", not \"" +
                           character_name_ + "\"");
  }
  const core::Skeleton& skeleton =
      state.project.scene.characters[static_cast<size_t>(character_)].skeleton;
  auto baked = core::Bake(c, skeleton);
  if (!baked) return Fail(state, "MoGen: clip \"" + c.name + "\": " + baked.status().message());
  const std::vector<float> frames = lm::DimFrames(layout_, *baked, kStep);
  const int n = lm::DimFrameCount(layout_, frames);
  if (n < 2) return Fail(state, "MoGen: clip \"" + c.name + "\" is shorter than two steps");
  if (trained_ == nullptr) {
    SetEnv(PadDrivesCharacter(state) ? 2 : 0);
    trained_ = std::make_shared<lm::Generator>(dim_layout_.channels, lm::GeneratorSettings{});
  }
  const size_t ch = static_cast<size_t>(layout_.size());
  const size_t dim = static_cast<size_t>(dim_layout_.size());
  const std::vector<uint8_t> all(dim, 1);
  // The pen holds where it is while a clip teaches the DOFs.
  std::vector<float> f(dim);
  const glm::vec2 pen = state.drive_point;
  // A looping clip's last frame is its first: skip it on every loop but the
  // last so the cycle has no doubled frame.
  const int per_loop = c.loop && loops > 1 ? n - 1 : n;
  for (int l = 0; l < loops; ++l) {
    for (int k = 0; k < (l + 1 == loops ? n : per_loop); ++k) {
      std::copy_n(frames.data() + static_cast<size_t>(k) * ch, ch, f.begin());
      if (dim == ch + 2) {
        f[ch] = pen.x;
        f[ch + 1] = pen.y;
      }
      trained_->Observe(f, all);
      trained_->Step();
      if (training_frames_.size() < static_cast<size_t>(kMaxTrainingFrames)) {
        training_frames_.push_back(f);
      }
    }
  }
  const int steps = (loops - 1) * per_loop + n;
  return Commit(state,
                "Train MoGen on " + c.name + " (" + std::to_string(loops) + " loops, " +
                    std::to_string(steps) + " steps)",
                true);
}

bool MogenWorkspace::ClearMemory(EditorState& state) {
  Sync(state);
  Stop(state);
  if (trained_ == nullptr && memory_text_.empty()) return true;
  trained_.reset();
  memory_text_.clear();
  training_frames_.clear();
  // The next training decides again whether the pen is a channel.
  SetEnv(0);
  pen_only_ = false;
  return Commit(state, "Forget MoGen memory", false);
}

// ---- the step loop ----------------------------------------------------------------

void MogenWorkspace::DimFrame(const std::vector<float>& pose, const std::vector<float>& before,
                              std::vector<float>& out) const {
  const size_t n = static_cast<size_t>(layout_.size());
  out.resize(static_cast<size_t>(dim_layout_.size()));
  for (size_t i = 0; i < n; ++i) {
    if (layout_.velocity[i] == 0) {
      out[i] = pose[i];
      continue;
    }
    const float v = before.size() == n ? pose[i] - before[i] : 0.0f;
    out[i] = std::abs(v) > kMaxRootStep ? 0.0f : v;
  }
  if (env_ == 2) {
    out[n] = pen_.x;
    out[n + 1] = pen_.y;
  }
}

void MogenWorkspace::SetEnv(int env) {
  env_ = env;
  dim_layout_ = layout_;
  if (env_ != 2) return;
  // Canvas units: 0.002 is about a pixel of a 500-pixel pad.
  for (const char* name : {kPadX, kPadY}) {
    dim_layout_.channels.push_back({name, 0.002f});
    dim_layout_.velocity.push_back(0);
    dim_layout_.rotation.push_back(0);
  }
}

std::vector<uint8_t> MogenWorkspace::DimMask(const std::vector<uint8_t>& dofs, bool env) const {
  std::vector<uint8_t> mask = dofs;
  mask.resize(static_cast<size_t>(dim_layout_.size()), env ? 1 : 0);
  return mask;
}

std::string MogenWorkspace::ChannelName(int channel) const {
  if (channel >= 0 && channel < dim_layout_.size()) {
    return dim_layout_.channels[static_cast<size_t>(channel)].name;
  }
  return "?";
}

bool MogenWorkspace::PadDrivesCharacter(const EditorState& state) const {
  return character_ >= 0 && state.pad_drive.target() != PadTarget::kNone &&
         state.pad_drive.character() == character_;
}

bool MogenWorkspace::SetPenOnly(EditorState& state, bool on) {
  Sync(state);
  if (character_ < 0) return Fail(state, "MoGen: the scene has no character");
  if (on == pen_only_) return true;
  if (on && env_ != 2) {
    return Fail(state,
                "MoGen: the memory has no pen channels: forget it and train with the pad driving "
                "the character");
  }
  if (!PadDrivesCharacter(state)) {
    return Fail(state, "MoGen: the pad drives nothing on " + character_name_ +
                           ": choose a hand or the hips in the pad's Drive combo");
  }
  const MogenMode was = mode_;
  Stop(state);
  // Pen only releases what the pad moves; off drives it again (through IK).
  for (int d : state.pad_drive.dofs()) {
    if (d >= 0 && d < static_cast<int>(driven_.size()))
      driven_[static_cast<size_t>(d)] = on ? 0 : 1;
  }
  pen_only_ = on;
  if (!Commit(state, on ? "MoGen: the pen only" : "MoGen: the pen through IK", false)) return false;
  if (was == MogenMode::kSupervise || was == MogenMode::kAutopilot) Start(state, was);
  return true;
}

void MogenWorkspace::Update(EditorState& state, float dt) {
  Sync(state);
  if (mode_ == MogenMode::kIdle) return;
  if (character_ < 0 || character_ >= static_cast<int>(state.poses.size()) ||
      state.poses[static_cast<size_t>(character_)].size() != driven_.size()) {
    Stop(state);
    return;
  }
  if (mode_ == MogenMode::kSupervise) TakeOverTouched(state);
  const std::vector<float> input = state.poses[static_cast<size_t>(character_)];
  Advance(state, input, dt);
}

void MogenWorkspace::Advance(EditorState& state, const std::vector<float>& input, float dt) {
  if (mode_ == MogenMode::kIdle || input.size() != driven_.size()) return;
  pen_ = state.drive_point;
  if (last_out_.size() != input.size()) last_out_ = input;
  if (prev_out_.size() != input.size()) prev_out_ = last_out_;
  if (std::isfinite(dt) && dt > 0.0f) accumulator_ += dt;
  // 1e-9 s: float display steps (1/60 as a float) that sum to ΔT within
  // rounding still make the step.
  int steps = 0;
  while (accumulator_ + 1e-9 >= kStep && steps < kMaxStepsPerFrame) {
    StepOnce(input);
    accumulator_ = std::max(0.0, accumulator_ - kStep);
    ++steps;
  }
  // Time past the bound is dropped: the run slows down for a long frame
  // rather than bursting through it.
  if (accumulator_ >= kStep) accumulator_ = std::fmod(accumulator_, kStep);
  if (mode_ != MogenMode::kTrain) {
    TakePrediction();
    if (steps > 0 && !predict_job_.Running()) StartPrediction();
  }
  Show(state, input);
}

void MogenWorkspace::StepOnce(const std::vector<float>& input) {
  const size_t n = input.size();
  DimFrame(input, last_in_, dim_);
  std::vector<float> pose(n);
  if (mode_ == MogenMode::kTrain) {
    const std::vector<uint8_t> all(dim_.size(), 1);
    trained_->Observe(dim_, all);
    trained_->Step();
    if (training_frames_.size() < static_cast<size_t>(kMaxTrainingFrames)) {
      training_frames_.push_back(dim_);
    }
    pose = input;
  } else {
    run_driven_.assign(dim_.size(), 0);
    if (mode_ == MogenMode::kSupervise) {
      // The pen's channels are always the user's.
      run_driven_ = DimMask(driven_, true);
      run_->Observe(dim_, run_driven_);
    }
    const std::span<const float> out = run_->Step();
    for (size_t i = 0; i < n; ++i) {
      if (run_driven_[i] != 0) {
        pose[i] = input[i];  // the user's value, exactly
      } else if (layout_.velocity[i] != 0) {
        pose[i] = last_out_[i] + out[i];
      } else {
        pose[i] = out[i];
      }
    }
  }
  prev_out_ = last_out_;
  last_out_ = pose;
  last_in_ = input;
  ++run_steps_;
  if (recorded_.size() >= static_cast<size_t>(kMaxRecordSteps)) {
    recorded_.erase(recorded_.begin());
  }
  recorded_.push_back(std::move(pose));
}

void MogenWorkspace::Show(EditorState& state, const std::vector<float>& input) {
  if (character_ < 0 || character_ >= static_cast<int>(state.poses.size())) return;
  std::vector<float>& shown = state.poses[static_cast<size_t>(character_)];
  if (shown.size() != input.size()) return;
  const size_t c = static_cast<size_t>(character_);
  const bool stages = c < state.pose_stages.size() && state.pose_stages[c].size() == shown.size();
  const float u = static_cast<float>(std::clamp(accumulator_ / kStep, 0.0, 1.0));
  for (size_t d = 0; d < shown.size(); ++d) {
    const bool user =
        mode_ == MogenMode::kTrain || (mode_ == MogenMode::kSupervise && driven_[d] != 0);
    if (user) {
      shown[d] = input[d];
      if (stages) state.pose_stages[c][d] = PoseStage::kDriven;
    } else {
      // Inside the step, linear between the last two committed steps.
      shown[d] = prev_out_[d] + (last_out_[d] - prev_out_[d]) * u;
      if (stages) state.pose_stages[c][d] = PoseStage::kCompleted;
    }
  }
  if (mode_ == MogenMode::kTrain) return;
  // The draw-ahead ghosts: nearer is stronger; the future warm, the past
  // cool. Spread sideways (the root's x) so a motion in place does not pile
  // every ghost onto the character: the future to one side, the past to the other.
  const int root_x = RootX();
  auto push = [&](const std::vector<float>& pose, float offset, glm::vec4 color) {
    Ghost g{character_, pose, color};
    if (root_x >= 0 && static_cast<size_t>(root_x) < g.pose.size()) {
      g.pose[static_cast<size_t>(root_x)] += offset;
    }
    state.overlays.ghosts.push_back(std::move(g));
  };
  const int count = static_cast<int>(ahead_.size());
  for (int i = 0; i < count; ++i) {
    const float a =
        0.55f - 0.4f * static_cast<float>(i) / static_cast<float>(std::max(count, 2) - 1);
    push(ahead_[static_cast<size_t>(i)], ghost_spread_ * static_cast<float>(i + 1),
         glm::vec4(1.0f, 0.62f, 0.22f, a));
  }
  const int recorded = static_cast<int>(recorded_.size());
  for (size_t i = 0; i < std::size(kTrail); ++i) {
    const int back = kTrail[i];
    if (recorded - 1 - back < 0) break;
    const float a = 0.32f - 0.09f * static_cast<float>(i);
    push(recorded_[static_cast<size_t>(recorded - 1 - back)],
         -ghost_spread_ * static_cast<float>(i + 1), glm::vec4(0.45f, 0.7f, 1.0f, a));
  }
}

int MogenWorkspace::RootX() const {
  // The first velocity channel is the root's x (learn/mogen/pose_channels.h).
  for (size_t i = 0; i < layout_.velocity.size(); ++i) {
    if (layout_.velocity[i] != 0) return static_cast<int>(i);
  }
  return -1;
}

void MogenWorkspace::TakeOverTouched(EditorState& state) {
  if (character_ < 0) return;
  std::vector<int> touched;
  std::string names;
  // An unkeyed edit (gizmo, IK drag, slider) or a live drive (the pad's pen,
  // a gamepad) on a completed DOF: the user takes it.
  std::vector<std::pair<int, int>> keys;
  for (const auto& [key, value] : state.overrides) keys.push_back(key);
  for (const auto& [key, value] : state.live_drive) {
    if (!state.overrides.contains(key)) keys.push_back(key);
  }
  for (const auto& key : keys) {
    if (key.first != character_) continue;
    const int d = key.second;
    if (d < 0 || d >= static_cast<int>(driven_.size()) || driven_[static_cast<size_t>(d)] != 0) {
      continue;
    }
    // Pen only: the pad's IK values on its DOFs are not the user's hand on them.
    if (pen_only_ && PadDrivesCharacter(state) && !state.overrides.contains(key)) {
      const std::vector<int>& pad = state.pad_drive.dofs();
      if (std::find(pad.begin(), pad.end(), d) != pad.end()) continue;
    }
    touched.push_back(d);
    names += (names.empty() ? "" : ", ") + dof_names_[static_cast<size_t>(d)];
  }
  if (touched.empty()) return;
  SetDriven(state, touched, true, "Take over " + names);
}

// ---- the draw-ahead prediction ------------------------------------------------------

void MogenWorkspace::StartPrediction() {
  if (run_ == nullptr || last_out_.empty()) return;
  predict_start_ = last_out_;
  if (const auto* g = dynamic_cast<const lm::Generator*>(run_.get())) {
    // Predict(30) costs about 30 steps (docs/MOGEN.md): a copy predicts on
    // the job's thread while the UI thread goes on stepping the original.
    predict_copy_ = std::make_unique<lm::Generator>(*g);
    lm::Completer* copy = predict_copy_.get();
    predict_job_.Start([this, copy](const std::atomic<bool>& stop) {
      (void)stop;
      predict_frames_ = copy->Predict(kPredictSteps);
    });
    return;
  }
  // The baselines predict in microseconds: at once.
  predict_frames_ = run_->Predict(kPredictSteps);
  predict_copy_.reset();
  AheadFromPrediction();
}

void MogenWorkspace::AheadFromPrediction() {
  // DIM frames carry the environment after the DOFs: the ghosts take the DOFs.
  const std::vector<float> poses = lm::PosesFromDim(dim_layout_, predict_frames_, predict_start_);
  ahead_.clear();
  const size_t n = predict_start_.size();
  const size_t dim = static_cast<size_t>(dim_layout_.size());
  if (n > dim) return;
  for (int k = kAheadEvery - 1;
       k < kPredictSteps && (static_cast<size_t>(k) + 1) * dim <= poses.size(); k += kAheadEvery) {
    ahead_.emplace_back(poses.begin() + static_cast<ptrdiff_t>(k * dim),
                        poses.begin() + static_cast<ptrdiff_t>(k * dim + n));
  }
}

void MogenWorkspace::TakePrediction() {
  if (predict_copy_ == nullptr || !predict_job_.Finished()) return;
  predict_copy_.reset();
  AheadFromPrediction();
}

void MogenWorkspace::FinishPrediction() {
  predict_job_.Wait();
  TakePrediction();
}

// ---- record ---------------------------------------------------------------------------

int MogenWorkspace::Record(EditorState& state) {
  Sync(state);
  Stop(state);  // the take ends here: what is recorded is what the clip holds
  if (character_ < 0) {
    Fail(state, "MoGen: the scene has no character");
    return -1;
  }
  if (recorded_.size() < 2) {
    Fail(state, "MoGen: nothing to record: run Supervise or Autopilot first");
    return -1;
  }
  const core::Skeleton& skeleton =
      state.project.scene.characters[static_cast<size_t>(character_)].skeleton;
  std::vector<float> poses;
  poses.reserve(recorded_.size() * driven_.size());
  for (const std::vector<float>& p : recorded_) poses.insert(poses.end(), p.begin(), p.end());
  std::set<std::string> taken;
  for (const core::Clip& c : state.project.clips) taken.insert(c.name);
  const std::string name = core::UniqueName(character_name_ + "_mogen", taken);
  core::Clip clip = lm::ClipFromPoses(skeleton, poses, kStep, name, character_name_);
  const int index = static_cast<int>(state.project.clips.size());
  if (!state.Execute(core::AddClipCommand(std::move(clip)))) return -1;
  return index;
}

// ---- what the panel shows ----------------------------------------------------------------

int MogenWorkspace::pattern_count() const {
  if (trained_ == nullptr) return 0;
  int total = 0;
  for (int i = 0; i < trained_->channel_count(); ++i)
    total += trained_->memory(i).stored_segments();
  return total;
}

size_t MogenWorkspace::memory_bytes() const {
  return trained_ ? trained_->MemoryBytes() : 0;
}

const lm::Generator* MogenWorkspace::PlotGenerator() const {
  if (run_ != nullptr) return dynamic_cast<const lm::Generator*>(run_.get());
  return trained_.get();
}

std::vector<float> MogenWorkspace::St2History(int window) const {
  const lm::Generator* g = PlotGenerator();
  if (g == nullptr || window <= 0) return {};
  const int64_t now = g->step_count() - 1;
  std::vector<float> out(static_cast<size_t>(window));
  for (int k = 0; k < window; ++k) out[static_cast<size_t>(k)] = g->St2At(now - window + 1 + k);
  return out;
}

std::vector<std::pair<float, float>> MogenWorkspace::Attention(int dof, int window) const {
  const lm::Generator* g = PlotGenerator();
  if (g == nullptr || dof < 0 || dof >= g->channel_count()) return {};
  const double now = static_cast<double>(g->step_count() - 1);
  std::vector<std::pair<float, float>> out;
  for (const lm::AttentionKey& k : g->attention(dof)) {
    const double ago = now - k.time;
    if (ago >= 0.0 && ago <= window) out.emplace_back(static_cast<float>(ago), k.value);
  }
  return out;
}

double MogenWorkspace::SelectedStepsAgo(int dof) const {
  const lm::Generator* g = PlotGenerator();
  if (g == nullptr || dof < 0 || dof >= g->channel_count()) return -1.0;
  const double t = g->selected_time(dof);
  return t < 0.0 ? -1.0 : static_cast<double>(g->step_count() - 1) - t;
}

std::vector<MogenGroup> MogenWorkspace::Groups() const {
  const lm::Generator* g = PlotGenerator();
  if (g == nullptr) return {};
  std::vector<MogenGroup> out;
  const double now = static_cast<double>(g->step_count() - 1);
  for (const lm::AttentionGroup& group : g->groups()) {
    out.push_back({now - group.time, group.area, group.channels});
  }
  return out;
}

std::string MogenWorkspace::MemoryText() const {
  return trained_ ? lm::MemoryToJson(*trained_) : std::string();
}

}  // namespace kinevo::ui
