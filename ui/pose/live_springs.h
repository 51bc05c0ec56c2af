// Spring chains drawn live while the editor plays, before anything is baked:
// the step after the pose pipeline (ui/pose/pose_pipeline.h) that applies the
// chains of the "secondary" document (core/secondary) to the pose the
// pipeline showed.
//
// What you see is what Bake gives: the chains are simulated from the source
// pose (stage 1, the clip or the timeline) at the same fixed 1/240 s substep
// as core::secondary::BakeChain, from the same start (the pose at 0 s, after
// one cycle of pre-roll when the clip loops), and a time between two substeps
// shows the linear interpolation of their written DOFs, as BakeChain computes
// each frame's key. (Between two frames the baked clip interpolates the
// frames' keys, so there the live pose is the finer of the two.)
// The state advances with the playhead; a jump backwards (or a change of the
// project, the document or the clip shown) simulates again from 0 s. A
// looping clip wrapping around during playback continues the simulation
// across the wrap (the points jump with the root, as in the bake's pre-roll)
// instead of restarting it, so a playing loop does not snap.
//
// A chain is live only until it is baked: when the source already keys one
// of the chain's turning DOFs, the keys are shown as they are (simulating on
// top of its own bake would lag twice). Overridden, driven and completed DOFs
// (stages 2-4) keep the pipeline's values.
//
// Headless: includes core and ui/pose only.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core/project/project.h"
#include "core/secondary/spring_chain.h"
#include "ui/pose/pose_pipeline.h"

namespace kinevo::ui {

// What the simulation was started from; any change restarts it.
struct LiveSpringsKey {
  uint64_t revision = 0;        // UndoStack::revision()
  uint64_t project_serial = 0;  // EditorState::project_serial
  int clip = -1;                // EditorState::current_clip
  bool operator==(const LiveSpringsKey&) const = default;
};

class LiveSprings {
 public:
  // Overwrites, in `pose` (the pipeline's result for `character` at t, with
  // `stage` saying which stage set each DOF), the turning DOFs of that
  // character's live chains with the simulation at t. `source` is the
  // pipeline's stage-1 input (SourceFor). Returns how many chains it applied
  // (0 when the document has none for the character, none resolves, or every
  // one is baked already). A document that does not read or a chain that
  // does not resolve is skipped here; Bake reports it.
  int Apply(const core::Project& project, int character, const PoseSource& source,
            const LiveSpringsKey& key, float t, std::span<float> pose,
            std::span<const PoseStage> stage);

  // Forgets the chains and the simulation (the next Apply rebuilds them).
  void Reset();

  // The substep the simulation is at (-1 before the first Apply).
  int64_t substep() const { return substep_; }

 private:
  void Rebuild(const core::Project& project, int character, const PoseSource& source);
  void Sample(float t, std::vector<float>& q);
  // Simulates from 0 s (with the loop's pre-roll) and records substep 0.
  void Restart();
  // Advances one substep and records it.
  void StepOnce();
  // A looping clip's wrap: runs out the cycle, moves the points with the
  // root's jump back, and starts the next cycle at substep 0.
  void Wrap();
  void Record();

  bool built_ = false;
  LiveSpringsKey key_;
  int character_ = -1;
  // A copy the rigs point at (on the heap, so moving this object keeps it):
  // the project may change under it between two Applys.
  std::unique_ptr<core::Skeleton> skeleton_;
  PoseSource source_;  // this Apply's
  std::vector<int> dof_channel_;
  float duration_ = 0.0f;  // the clip's, or 0 for the timeline (no end)
  bool loop_ = false;
  std::vector<core::secondary::ChainRig> rigs_;
  std::vector<int> written_;               // every rig's turning DOFs, in rig order
  std::vector<float> previous_, current_;  // written_ at substep_ - 1 and substep_
  std::vector<float> q_;
  int64_t substep_ = -1;
  float last_t_ = 0.0f;
};

}  // namespace kinevo::ui
