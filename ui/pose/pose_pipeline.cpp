#include "ui/pose/pose_pipeline.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <string>

namespace kinevo::ui {

const char* PoseStageName(PoseStage stage) {
  switch (stage) {
    case PoseStage::kDefault:
      return "default";
    case PoseStage::kSource:
      return "source";
    case PoseStage::kOverride:
      return "override";
    case PoseStage::kDriven:
      return "driven";
    case PoseStage::kCompleted:
      return "completed";
  }
  return "?";
}

PoseSource SourceFor(const core::Project& project, const core::Clip* current_clip, int character) {
  PoseSource source;
  const auto& chars = project.scene.characters;
  if (character < 0 || character >= static_cast<int>(chars.size())) return source;
  source.character = chars[character].name;
  if (current_clip != nullptr && current_clip->character == chars[character].name) {
    source.clip = current_clip;
  } else {
    source.timeline = &project.timeline;
    source.clips = project.clips;
  }
  return source;
}

void EvaluateSource(const core::Skeleton& skeleton, const PoseSource& source, float t,
                    std::vector<float>& pose) {
  const std::vector<int> map = source.clip != nullptr
                                   ? core::ResolveDofChannels(*source.clip, skeleton)
                                   : std::vector<int>{};
  EvaluateSource(skeleton, source, t, pose, map);
}

void EvaluateSource(const core::Skeleton& skeleton, const PoseSource& source, float t,
                    std::vector<float>& pose, std::span<const int> dof_channel) {
  pose = skeleton.DefaultPose();
  if (source.clip != nullptr) {
    core::SamplePose(*source.clip, dof_channel, skeleton, t, pose);
  } else if (source.timeline != nullptr) {
    core::EvaluateTimeline(*source.timeline, source.clips, source.character, skeleton, t, pose);
  }
}

std::vector<DofValue> OverridesFor(const std::map<std::pair<int, int>, float>& overrides,
                                   int character) {
  std::vector<DofValue> out;
  for (const auto& [key, value] : overrides) {
    if (key.first == character) out.emplace_back(key.second, value);
  }
  return out;
}

void HoldCompleter::Complete(std::span<const PoseStep> history, std::span<const uint8_t> driven,
                             std::span<const uint8_t> released, double time,
                             std::span<float> pose) const {
  (void)driven;
  (void)time;
  if (history.empty()) return;
  const std::vector<float>& last = history.back().pose;
  for (size_t d = 0; d < released.size() && d < pose.size() && d < last.size(); ++d) {
    if (released[d]) pose[d] = last[d];
  }
}

PosePipeline::PosePipeline(const PosePipelineSettings& settings)
    : settings_(settings), completer_(std::make_shared<HoldCompleter>()) {
  assert(settings_.step > 0.0 && std::isfinite(settings_.step) && settings_.history >= 1);
}

core::Expected<PosePipeline> PosePipeline::Create(const PosePipelineSettings& settings) {
  if (!(settings.step > 0.0) || !std::isfinite(settings.step)) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%g", settings.step);
    return core::Status::Error("Pose pipeline: the step " + std::string(buf) +
                               " s must be a number > 0");
  }
  if (settings.history < 1) {
    return core::Status::Error("Pose pipeline: the history must keep at least 1 step (got " +
                               std::to_string(settings.history) + ")");
  }
  return PosePipeline(settings);
}

void PosePipeline::set_completer(std::shared_ptr<const PoseCompleter> completer) {
  completer_ = completer ? std::move(completer) : std::make_shared<HoldCompleter>();
}

void PosePipeline::Reset() {
  history_.clear();
  std::fill(released_.begin(), released_.end(), uint8_t{0});
}

const std::vector<int>& PosePipeline::ChannelMapFor(const core::Clip& clip,
                                                    const core::Skeleton& skeleton) {
  ChannelMap& m = channel_map_;
  bool same = m.valid && m.channels.size() == clip.channels.size() &&
              m.dof_names.size() == static_cast<size_t>(skeleton.DofCount());
  for (size_t c = 0; same && c < clip.channels.size(); ++c) {
    same = m.channels[c].first == clip.channels[c].kind &&
           m.channels[c].second == clip.channels[c].target;
  }
  for (int d = 0; same && d < skeleton.DofCount(); ++d) {
    same = m.dof_names[static_cast<size_t>(d)] == skeleton.dof(d).name;
  }
  if (same) return m.dof_channel;
  m.channels.clear();
  for (const core::Channel& channel : clip.channels) {
    m.channels.emplace_back(channel.kind, channel.target);
  }
  m.dof_names.clear();
  for (int d = 0; d < skeleton.DofCount(); ++d) m.dof_names.push_back(skeleton.dof(d).name);
  m.dof_channel = core::ResolveDofChannels(clip, skeleton);
  m.valid = true;
  return m.dof_channel;
}

void PosePipeline::EvaluateStages(const core::Skeleton& skeleton, const PoseSource& source,
                                  const PoseInputs& inputs, double t,
                                  std::vector<uint8_t>& driven) {
  const int n = skeleton.DofCount();
  const float ft = static_cast<float>(t);
  // 1. Source, as EditorState::EvaluatePoses computes it.
  const std::vector<int>& dof_channel =
      source.clip != nullptr ? ChannelMapFor(*source.clip, skeleton) : channel_map_.dof_channel;
  EvaluateSource(skeleton, source, ft, result_.pose, dof_channel);
  result_.stage.assign(n, PoseStage::kDefault);
  auto mark = [&](std::span<const int> map) {
    for (int dof : map) {
      if (dof >= 0 && dof < n) result_.stage[dof] = PoseStage::kSource;
    }
  };
  if (source.clip != nullptr) {
    mark(dof_channel);
  } else if (source.timeline != nullptr) {
    // A DOF is the timeline's where a strip playing a clip that animates it
    // has weight at t.
    for (const core::Track& track : source.timeline->tracks) {
      if (track.mute || track.character != source.character || !(track.weight > 0.0f)) continue;
      for (const core::ClipStrip& strip : track.strips) {
        if (!(strip.Weight(ft) > 0.0f)) continue;
        for (const core::Clip& clip : source.clips) {
          if (clip.name == strip.clip) mark(core::ResolveDofChannels(clip, skeleton));
        }
      }
    }
  }
  // 2. Overrides, 3. driven DOFs: later ones win.
  for (const auto& [dof, value] : inputs.overrides) {
    if (dof < 0 || dof >= n) continue;
    result_.pose[dof] = value;
    result_.stage[dof] = PoseStage::kOverride;
  }
  driven.assign(n, 0);
  for (const auto& [dof, value] : inputs.driven) {
    if (dof < 0 || dof >= n) continue;
    result_.pose[dof] = value;
    result_.stage[dof] = PoseStage::kDriven;
    driven[dof] = 1;
  }
}

PoseStep PosePipeline::ComputeStep(const core::Skeleton& skeleton, const PoseSource& source,
                                   const PoseInputs& inputs, int64_t k,
                                   std::vector<uint8_t>& released) {
  PoseStep step;
  step.time = static_cast<double>(k) * settings_.step;
  EvaluateStages(skeleton, source, inputs, step.time, step.driven);
  step.pose = result_.pose;
  // Released: driven at the previous step (or released since) and not now.
  const PoseStep* previous = history_.empty() ? nullptr : &history_.back();
  bool any = false;
  for (size_t d = 0; d < released.size(); ++d) {
    if (step.driven[d]) {
      released[d] = 0;
    } else if (previous != nullptr && previous->driven[d]) {
      released[d] = 1;
    }
    any = any || released[d];
  }
  if (any) completer_->Complete(history_, step.driven, released, step.time, step.pose);
  return step;
}

void PosePipeline::Commit(PoseStep step) {
  history_.push_back(std::move(step));
  if (static_cast<int>(history_.size()) > settings_.history) history_.erase(history_.begin());
}

const PoseResult& PosePipeline::Evaluate(const core::Skeleton& skeleton, const PoseSource& source,
                                         const PoseInputs& inputs, float t) {
  const int n = skeleton.DofCount();
  if (n != dof_count_) {
    dof_count_ = n;
    history_.clear();
    released_.assign(n, 0);
  }
  assert(std::isfinite(t));
  if (!std::isfinite(t)) t = 0.0f;
  // The step at or before t; the epsilon keeps a t computed as k ΔT on step k.
  const int64_t now =
      static_cast<int64_t>(std::floor(static_cast<double>(t) / settings_.step + 1e-9));
  if (!history_.empty() && (now < last_step_ || now - last_step_ > settings_.history)) Reset();
  const int64_t first = history_.empty() ? now : last_step_ + 1;
  for (int64_t k = first; k <= now; ++k) {
    Commit(ComputeStep(skeleton, source, inputs, k, released_));
    last_step_ = k;
  }
  // Step now + 1, previewed from the current inputs (committed once t reaches
  // it); only needed when a DOF is released or may be at that step.
  const PoseStep& last = history_.back();
  auto any = [](const std::vector<uint8_t>& v) {
    return std::find(v.begin(), v.end(), uint8_t{1}) != v.end();
  };
  std::vector<uint8_t> released = released_;
  std::vector<uint8_t> driven;
  if (!any(released_) && !any(last.driven)) {
    EvaluateStages(skeleton, source, inputs, t, driven);
    return result_;
  }
  const PoseStep next = ComputeStep(skeleton, source, inputs, now + 1, released);
  // Stages 1-3 at t exactly; the completed DOFs interpolated between the steps.
  EvaluateStages(skeleton, source, inputs, t, driven);
  const double a = std::clamp((static_cast<double>(t) - last.time) / settings_.step, 0.0, 1.0);
  for (int d = 0; d < n; ++d) {
    if (!released[d]) continue;
    result_.pose[d] = static_cast<float>(last.pose[d] + a * (next.pose[d] - last.pose[d]));
    result_.stage[d] = PoseStage::kCompleted;
  }
  return result_;
}

}  // namespace kinevo::ui
