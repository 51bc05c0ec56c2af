// The accuracy evaluation of DESIGN §6 / issue 12, shared by `kinevo-cli
// mogen eval` and its tests: on each real capture, a completer learns from
// the first 70 % with every DOF driven, then only the chosen joints are
// driven for the last 30 % and it completes the rest. Errors are over the
// DOFs it completes:
//   angle  mean |completed - true| over the completed rotational DOFs, degrees
//   position  mean distance of every joint from where the true pose puts it,
//          millimetres, with the root's DOFs taken from the truth (so it
//          measures the body's pose, not where the character stands)
// "now": the step just completed; "ahead": the frame Predict() imagines
// `ahead_steps` later, with no input, against the truth there.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/clip/clip.h"
#include "core/skeleton/skeleton.h"
#include "learn/mogen/completer.h"
#include "learn/mogen/pose_channels.h"

namespace kinevo::learn::mogen {

// The completers the evaluation (and the CLI's --completer) knows:
//   mogen-paper-copy, mogen-paper-velocity  the paper's rules as written
//   mogen-copy, mogen-velocity, mogen-blend  with our changes (docs/MOGEN.md)
//   hold, linear, nearest                    the baselines
std::vector<std::string> CompleterNames();
// nullptr for an unknown name. A generator's settings may follow a colon
// ("mogen-copy:maxlen=12,sigma=2"; maxlen, sigma, maxima, group_ratio,
// relation_weight, persistence, driven_weight, blend_decay, attention_decay)
// for experiments; nullptr when one is unknown or out of range.
std::unique_ptr<Completer> MakeCompleter(const std::string& name, const PoseChannels& layout);

struct EvalCase {
  std::string name;                 // "hips", "hips + right arm"
  std::vector<std::string> joints;  // the driven joints
};

struct EvalMotion {
  std::string name;
  core::BakedClip clip;  // on the evaluation's skeleton
};

struct EvalSettings {
  double step = 1.0 / 30.0;  // ΔT, seconds
  double train_fraction = 0.7;
  int ahead_steps = 15;  // 0.5 s at 30 Hz
};

struct EvalRow {
  std::string completer, case_name, motion;  // motion "all": the frame-weighted mean
  double angle_now = 0.0, position_now = 0.0;
  double angle_ahead = 0.0, position_ahead = 0.0;
  int steps = 0, ahead_samples = 0;
};

// Runs every completer on every case and motion; `progress(done, total)`
// after each (completer, case, motion). Fails when a case names a joint the
// skeleton lacks or a motion is too short (fewer than 20 steps to test).
core::Expected<std::vector<EvalRow>> Evaluate(const core::Skeleton& skeleton,
                                              const std::vector<EvalMotion>& motions,
                                              const std::vector<EvalCase>& cases,
                                              const std::vector<std::string>& completers,
                                              const EvalSettings& settings,
                                              const std::function<void(int, int)>& progress = {});

// The rows as a Markdown table (per-motion rows, then the means).
std::string EvalTable(const std::vector<EvalRow>& rows);

}  // namespace kinevo::learn::mogen
