// The pose pipeline: what the editor shows for one character at time t, as a
// sequence of stages, each overriding the DOFs it sets (docs/POSE_PIPELINE.md):
//
//   1. source     the active clip (when it animates this character), else the
//                 timeline's tracks for the character; skeleton defaults where
//                 neither animates a DOF. Exactly EditorState::EvaluatePoses.
//   2. overrides  values the user is dragging (gizmo, slider), not yet keyed.
//   3. driven     values the user drives live from a channel (mouse, pad).
//   4. completed  DOFs the user drove and has released, filled by a
//                 PoseCompleter from the history (the hook for MoGen).
//
// Stages 1-3 are functions of the inputs at t and are evaluated at t exactly,
// so with nothing driven and nothing released the pipeline is today's
// evaluation bit for bit. Completion has memory: it runs at a fixed step ΔT
// (steps at t_k = k ΔT), every step's final pose goes into a bounded history
// ring, and a completed DOF at t between t_k and t_{k+1} is the linear
// interpolation of the two steps' values (step k+1 is previewed from the
// current inputs and committed once t reaches it). The same sequence of calls
// gives the same poses: nothing depends on the wall clock.
//
// Headless: includes core only.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/base/status.h"
#include "core/clip/clip.h"
#include "core/project/project.h"
#include "core/skeleton/skeleton.h"
#include "core/timeline/timeline.h"

namespace kinevo::ui {

// Which stage set a DOF (for a "who drives which DOF" view). Later stages win.
enum class PoseStage : uint8_t { kDefault, kSource, kOverride, kDriven, kCompleted };

// "default", "source", "override", "driven", "completed".
const char* PoseStageName(PoseStage stage);

// Stage 1's input: where the character's animation comes from.
struct PoseSource {
  // The active clip, when it animates this character; null plays `timeline`.
  const core::Clip* clip = nullptr;
  // Otherwise the timeline's unmuted tracks for `character`, whose strips name
  // clips of `clips` (the project's clip list). Null: defaults only.
  const core::Timeline* timeline = nullptr;
  std::span<const core::Clip> clips;
  std::string_view character;
};

// The source EditorState::EvaluatePoses uses for character `character`: the
// current clip if it is that character's, else the project's timeline.
PoseSource SourceFor(const core::Project& project, const core::Clip* current_clip, int character);

// Stage 1 alone at time t: the skeleton's defaults, then what `source` animates.
// Every pose the pipeline shows starts here, and so do the views that sample
// a clip at other times (onion skin ghosts, motion paths; ui/view/), so they
// show exactly what the playhead would show there. `pose` is resized to the
// DOF count.
void EvaluateSource(const core::Skeleton& skeleton, const PoseSource& source, float t,
                    std::vector<float>& pose);
// The same with the clip's channel map already resolved
// (core::ResolveDofChannels(*source.clip, skeleton); unused without a clip).
void EvaluateSource(const core::Skeleton& skeleton, const PoseSource& source, float t,
                    std::vector<float>& pose, std::span<const int> dof_channel);

// A DOF index and its value (radians, metres).
using DofValue = std::pair<int, float>;

// The overrides of `character` in EditorState's form ((character, dof) ->
// value), for PoseInputs::overrides.
std::vector<DofValue> OverridesFor(const std::map<std::pair<int, int>, float>& overrides,
                                   int character);

// Stages 2 and 3's inputs at this call. Indices outside the skeleton are
// ignored; a DOF listed twice takes its last value.
struct PoseInputs {
  std::vector<DofValue> overrides;
  std::vector<DofValue> driven;
};

// One committed step of the pipeline: its time and final pose, and which DOFs
// were driven then.
struct PoseStep {
  double time = 0.0;
  std::vector<float> pose;
  std::vector<uint8_t> driven;  // 1 where the DOF was driven at this step
};

// Stage 4: fills the released DOFs of a step. This is the interface the MoGen
// generator implements. Complete must be deterministic and keep no state of
// its own between calls (the history is the state), since a step is previewed
// before it is committed.
class PoseCompleter {
 public:
  virtual ~PoseCompleter() = default;
  // `history`: the previous steps, oldest first, each ΔT after the one before
  // (possibly empty, at most the pipeline's capacity). `driven[d]` is 1 where
  // the user drives DOF d at this step, `released[d]` 1 where the completer
  // must set pose[d]. On entry `pose` holds stages 1-3 for the step at `time`;
  // only released DOFs may be changed.
  virtual void Complete(std::span<const PoseStep> history, std::span<const uint8_t> driven,
                        std::span<const uint8_t> released, double time,
                        std::span<float> pose) const = 0;
};

// The baseline: a released DOF keeps its value from the previous step, so it
// holds the last value the user drove. Without history it keeps stage 1-3's.
class HoldCompleter final : public PoseCompleter {
 public:
  void Complete(std::span<const PoseStep> history, std::span<const uint8_t> driven,
                std::span<const uint8_t> released, double time,
                std::span<float> pose) const override;
};

struct PosePipelineSettings {
  double step = 1.0 / 30.0;  // ΔT in seconds, > 0 and finite
  int history = 64;          // steps kept for the completer, >= 1
};

// What the pipeline shows at t: pose[d] and the stage that set it.
struct PoseResult {
  std::vector<float> pose;
  std::vector<PoseStage> stage;
};

class PosePipeline {
 public:
  // ΔT = 1/30 s, 64 steps of history, the hold completer.
  PosePipeline() : PosePipeline(PosePipelineSettings{}) {}
  // Fails, naming the setting, when the step is not > 0 and finite or the
  // history is shorter than one step.
  static core::Expected<PosePipeline> Create(const PosePipelineSettings& settings);

  // Replaces the completer (null restores the hold completer).
  void set_completer(std::shared_ptr<const PoseCompleter> completer);

  // The pose at time t. Commits every step up to t not committed yet (at most
  // the history's capacity: going back in time, or forward by more than it,
  // restarts the history at t's step, and forgets which DOFs were released:
  // a scrub is not a performance), then evaluates t. A DOF becomes released
  // when a step finds it no longer driven after it was; driving it again
  // takes it back. The skeleton may change between calls (the pose follows
  // its DOF count; a new count restarts the history).
  const PoseResult& Evaluate(const core::Skeleton& skeleton, const PoseSource& source,
                             const PoseInputs& inputs, float t);

  // Forgets the history and the released DOFs.
  void Reset();

  const PosePipelineSettings& settings() const { return settings_; }
  // The committed steps, oldest first; never more than settings().history.
  std::span<const PoseStep> history() const { return history_; }
  // 1 where a DOF is released (filled by the completer).
  std::span<const uint8_t> released() const { return released_; }

 private:
  explicit PosePipeline(const PosePipelineSettings& settings);

  // Stages 1-3 at time t into result_ (pose and stages); marks driven DOFs.
  void EvaluateStages(const core::Skeleton& skeleton, const PoseSource& source,
                      const PoseInputs& inputs, double t, std::vector<uint8_t>& driven);
  // Step k's final pose (stages 1-4), from the committed history.
  PoseStep ComputeStep(const core::Skeleton& skeleton, const PoseSource& source,
                       const PoseInputs& inputs, int64_t k, std::vector<uint8_t>& released);
  void Commit(PoseStep step);

  // Stage 1's channel map (core::ResolveDofChannels: a name search over the
  // skeleton's DOFs per channel) for the clip the pipeline last played,
  // reused while that clip's channel kinds and targets and the skeleton's DOF
  // names are the ones it was made from. Checked by value on every call, so
  // an edit, an undo or another clip at the same address is never served a
  // stale map; the check is one comparison per channel and DOF where the
  // search was one per channel and DOF pair.
  const std::vector<int>& ChannelMapFor(const core::Clip& clip, const core::Skeleton& skeleton);
  struct ChannelMap {
    std::vector<std::pair<core::ChannelKind, std::string>> channels;
    std::vector<std::string> dof_names;
    std::vector<int> dof_channel;
    bool valid = false;
  };
  ChannelMap channel_map_;

  PosePipelineSettings settings_;
  std::shared_ptr<const PoseCompleter> completer_;
  std::vector<PoseStep> history_;  // oldest first; a ring trimmed at the front
  int64_t last_step_ = 0;          // index k of history_.back()
  std::vector<uint8_t> released_;
  int dof_count_ = -1;
  PoseResult result_;
};

}  // namespace kinevo::ui
