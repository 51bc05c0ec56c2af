#include "ui/pose/live_springs.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/secondary/secondary_commands.h"

namespace kinevo::ui {

namespace {

using core::secondary::kSubstep;

// Playback wraps a loop when the playhead comes back to the start from within
// this many seconds of the end; a larger jump back is a scrub.
constexpr float kWrapWindow = 0.25f;

// Whether `clip` keys (or modifies) one of `dofs`: the chain is baked there.
bool Animates(const core::Clip& clip, const core::Skeleton& skeleton, const std::set<int>& dofs) {
  const std::vector<int> map = core::ResolveDofChannels(clip, skeleton);
  for (size_t i = 0; i < clip.channels.size() && i < map.size(); ++i) {
    const core::Channel& c = clip.channels[i];
    if (map[i] >= 0 && dofs.count(map[i]) && (!c.curve.empty() || !c.modifiers.empty()))
      return true;
  }
  return false;
}

}  // namespace

void LiveSprings::Reset() {
  built_ = false;
  rigs_.clear();
  written_.clear();
  substep_ = -1;
}

void LiveSprings::Rebuild(const core::Project& project, int character, const PoseSource& source) {
  Reset();
  built_ = true;
  character_ = character;
  const auto& chars = project.scene.characters;
  if (character < 0 || character >= static_cast<int>(chars.size())) return;
  auto doc = core::secondary::ProjectSecondary(project, project.name);
  if (!doc.ok()) return;
  skeleton_ = std::make_unique<core::Skeleton>(chars[character].skeleton);
  const core::Skeleton& skeleton = *skeleton_;
  for (const core::secondary::SpringChain& chain : doc->chains) {
    if (chain.character != chars[character].name) continue;
    auto resolved = core::secondary::ResolveChain(chain, skeleton);
    if (!resolved.ok()) continue;
    std::set<int> turning;
    for (size_t i = 0; i + 1 < resolved->joints.size(); ++i)
      for (int d : skeleton.joint(resolved->joints[i]).rotation_dof)
        if (d >= 0) turning.insert(d);
    bool baked = false;
    if (source.clip != nullptr) {
      baked = Animates(*source.clip, skeleton, turning);
    } else {
      for (const core::Clip& clip : source.clips)
        baked = baked || (clip.character == chain.character && Animates(clip, skeleton, turning));
    }
    if (baked) continue;
    for (size_t i = 0; i + 1 < resolved->joints.size(); ++i)
      for (int d : skeleton.joint(resolved->joints[i]).rotation_dof)
        if (d >= 0) written_.push_back(d);
    rigs_.emplace_back(skeleton, chain, std::move(resolved).value());
  }
  if (source.clip != nullptr) {
    dof_channel_ = core::ResolveDofChannels(*source.clip, skeleton);
    duration_ = source.clip->duration;
    loop_ = source.clip->loop;
  } else {
    dof_channel_.clear();
    duration_ = 0.0f;
    loop_ = false;
  }
  previous_.assign(written_.size(), 0.0f);
  current_.assign(written_.size(), 0.0f);
}

void LiveSprings::Sample(float t, std::vector<float>& q) {
  if (source_.clip != nullptr) {
    // As BakeChain samples: clamped to the clip's end.
    q.resize(skeleton_->DofCount());
    core::SamplePose(*source_.clip, dof_channel_, *skeleton_, std::min(t, duration_), q);
  } else {
    EvaluateSource(*skeleton_, source_, t, q);
  }
}

void LiveSprings::Record() {
  for (size_t k = 0; k < written_.size(); ++k) current_[k] = q_[written_[k]];
}

void LiveSprings::StepOnce() {
  ++substep_;
  Sample(static_cast<int>(substep_) * kSubstep, q_);
  // Each chain steps toward the pose the chains before it wrote (a chain
  // hanging from another one follows its swing, as baking them in order does).
  for (core::secondary::ChainRig& rig : rigs_) {
    rig.Step(q_);
    rig.WritePose(q_);
  }
  previous_ = current_;
  Record();
}

void LiveSprings::Wrap() {
  // BakeChain's pre-roll, continued from where the last cycle left the
  // points: run the cycle out, move the points with the root's jump back,
  // then step into frame 0.
  const int64_t substeps = std::max(1, static_cast<int>(std::ceil(duration_ / kSubstep - 1e-4f)));
  while (substep_ < substeps) StepOnce();
  Sample(0.0f, q_);
  for (core::secondary::ChainRig& rig : rigs_) {
    core::secondary::ChainRig probe = rig;
    probe.Reset(q_, q_);
    rig.Translate(probe.drive().anchor - rig.drive().anchor);
    rig.Step(q_);
    rig.WritePose(q_);
  }
  substep_ = 0;
  Record();
  previous_ = current_;
}

void LiveSprings::Restart() {
  substep_ = 0;
  std::vector<float> next;
  Sample(0.0f, q_);
  Sample(kSubstep, next);
  for (core::secondary::ChainRig& rig : rigs_) rig.Reset(q_, next);
  if (loop_) {
    // The bake's cycle of pre-roll, so a loop starts from the settled motion.
    Wrap();
    return;
  }
  for (core::secondary::ChainRig& rig : rigs_) rig.WritePose(q_);
  Record();
  previous_ = current_;
}

int LiveSprings::Apply(const core::Project& project, int character, const PoseSource& source,
                       const LiveSpringsKey& key, float t, std::span<float> pose,
                       std::span<const PoseStage> stage) {
  source_ = source;
  if (!built_ || !(key == key_) || character != character_) {
    Rebuild(project, character, source);
    key_ = key;
  }
  if (rigs_.empty() || !std::isfinite(t)) return 0;
  t = std::max(t, 0.0f);
  int64_t substeps = INT64_MAX;
  if (duration_ > 0.0f) {
    t = std::min(t, duration_);
    substeps = std::max(1, static_cast<int>(std::ceil(duration_ / kSubstep - 1e-4f)));
  }
  // The substeps around t, exactly as BakeChain turns a frame time into keys.
  float u = t / kSubstep;
  const float nearest = std::round(u);
  if (std::abs(u - nearest) < 1e-3f) u = nearest;
  const int64_t s0 = std::min<int64_t>(substeps, static_cast<int64_t>(std::floor(u)));
  const int64_t s1 = std::min<int64_t>(substeps, s0 + 1);
  const float a = std::clamp(u - static_cast<float>(s0), 0.0f, 1.0f);

  if (substep_ < 0) {
    Restart();
  } else if (s1 < substep_) {
    const bool wrapped = loop_ && t < last_t_ && (duration_ - last_t_) + t < kWrapWindow;
    if (wrapped) {
      Wrap();
    } else {
      Restart();
    }
  }
  while (substep_ < s1) StepOnce();
  last_t_ = t;

  const std::vector<float>& at_s0 = s0 == substep_ ? current_ : previous_;
  const std::vector<float>& at_s1 = current_;
  for (size_t k = 0; k < written_.size(); ++k) {
    const int d = written_[k];
    if (d >= static_cast<int>(pose.size())) continue;
    const PoseStage st = d < static_cast<int>(stage.size()) ? stage[d] : PoseStage::kDefault;
    if (st != PoseStage::kDefault && st != PoseStage::kSource) continue;
    pose[d] = at_s0[k] * (1.0f - a) + at_s1[k] * a;
  }
  return static_cast<int>(rigs_.size());
}

}  // namespace kinevo::ui
