// MotionClassifier: recognises what a motion is (walk, run, kick, punch,
// jump, or any label the user adds), per section of the body and for the
// whole motion, and turns that into a constraint score for evolution
// (DESIGN §4; the paper §3.2).
//
// Pipeline, for a baked clip:
//   1. per section s: features f_s = the concatenated spectra of its DOFs
//      (learn/features/spectrum.h);
//   2. x_s = scaling_s(f_s): each feature mapped linearly so the training
//      set's [min, max] becomes [-1, 1], the input range Nguyen-Widrow
//      initialisation assumes;
//   3. y_s = net_s(x_s): one MLP per section, one tanh output per label,
//      trained towards +target_on for the section's label, target_off for
//      every other label;
//   4. whole motion: y = net_motion([y_1, ..., y_S]) — a small network over
//      the sections' outputs, so a punch is recognised from its arms even
//      though its legs look like standing still;
//   5. probabilities from tanh outputs (ProbabilityMode).
//
// Classify() is const and allocates its own FFT scratch, so one trained
// classifier may score many clips from several threads at once (evolution
// evaluates fitness in parallel).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include "core/base/status.h"
#include "core/clip/clip.h"
#include "learn/features/spectrum.h"
#include "learn/mlp/mlp.h"
#include "learn/mlp/training.h"

namespace kinevo::learn {

// The labels of the example motions; users may add their own strings.
inline constexpr std::array<std::string_view, 5> kStandardLabels = {"walk", "run", "kick", "punch",
                                                                    "jump"};

enum class ProbabilityMode {
  // q_c = clamp((y_c + 1) / 2, 0, 1), p_c = q_c / sum q (uniform if all 0).
  kNormalised,
  // p_c = exp(k y_c) / sum exp(k y), k = softmax_sharpness.
  kSoftmax,
};
const char* ProbabilityModeName(ProbabilityMode mode);  // "normalised", "softmax"

struct ClassifierConfig {
  SpectrumOptions spectrum;
  // At least one; names unique. DOF indices address BakedClip channels.
  std::vector<Section> sections;
  // The character whose skeleton the DOF indices refer to ("humanoid"), so
  // a tool can retarget a capture onto it before classifying; "" when
  // unknown. Informative: the classifier itself only reads indices.
  std::string character;
  // The classes, at least 2, unique and non-empty; output c of every network
  // stands for labels[c].
  std::vector<std::string> labels = {kStandardLabels.begin(), kStandardLabels.end()};
  int section_hidden_units = 8;  // H of each section network, >= 1
  int motion_hidden_units = 8;   // H of the whole-motion network, >= 1
  ProbabilityMode probability_mode = ProbabilityMode::kNormalised;
  double softmax_sharpness = 4.0;  // > 0, for kSoftmax
  // Training targets of tanh outputs: the label's output -> target_on, the
  // others -> target_off; -1 < target_off < target_on < 1.
  double target_on = 0.9;
  double target_off = -0.9;

  // Fails with a message naming the field.
  core::Status Validate() const;
  int LabelIndex(std::string_view label) const;  // -1 if absent
};

// One training example: a baked motion and what it is.
struct LabelledMotion {
  core::BakedClip clip;
  std::string label;  // the whole motion's label; also every section's by default
  // Per-section labels that differ from the whole motion's (section name ->
  // label), e.g. the arms of a "walk" that waves.
  std::map<std::string, std::string> section_labels;
  std::string name;  // for messages ("examples/12 (walk_03)"); may be empty
};

// Maps each feature x to (x - center) * scale; fitted so the training
// set's [min, max] becomes [-1, 1]. A feature that is constant on the
// training set gets scale 0 (it carries no information).
struct FeatureScaling {
  Eigen::VectorXd center;
  Eigen::VectorXd scale;

  static FeatureScaling Fit(const Eigen::MatrixXd& features);  // columns are samples
  Eigen::VectorXd Apply(const Eigen::VectorXd& x) const;
  Eigen::MatrixXd ApplyBatch(const Eigen::MatrixXd& x) const;
  bool operator==(const FeatureScaling& other) const {
    return center == other.center && scale == other.scale;
  }
};

struct SectionClassification {
  std::string section;
  std::vector<double> probabilities;  // one per label, sums to 1
  int best = -1;                      // argmax
};

struct Classification {
  std::vector<double> probabilities;  // whole motion, one per label, sums to 1
  int best = -1;                      // argmax
  std::string label;                  // labels[best]
  std::vector<SectionClassification> sections;
};

// The constraint a candidate of evolution must satisfy. Positive ("is a
// kick"): score = p(label). Negative ("is not a walk", for novel motion):
// score = 1 - p(label). Score in [0, 1]; section empty = the whole motion.
struct ClassConstraint {
  std::string label;
  bool negative = false;
  std::string section;
};

struct ClassifierTrainingOptions {
  // Used for every network; its on_epoch is ignored (use on_epoch below).
  TrainingOptions network;
  // Nguyen-Widrow seed of network k (sections in order, then the motion
  // network) in attempt r is seed + k + 1000 r.
  uint64_t seed = 1;
  // Attempts per network when reinitialising: each starts from its own
  // Nguyen-Widrow draw and the one with the lowest validation MSE (training
  // MSE without a split) is kept. A second attempt rescues the occasional
  // start that saturates into a poor local minimum. >= 1.
  int attempts = 3;
  // true: fit the feature scaling and initialise every network afresh.
  // false: incremental retraining — keep the scaling and continue from the
  // current weights (pass the old examples together with the new ones).
  bool reinitialise = true;
  // Threads that train networks at once (every attempt of every section
  // network is a job, then the motion network's attempts), the caller's
  // thread included; 0 = one per core. The trained classifier, the report
  // and the sequence of on_epoch calls are the same for every count.
  int thread_count = 1;
  // Called after every epoch of every network ("left_leg", ..., "motion";
  // epochs count from 1 again in each attempt), in that order whatever
  // thread_count is, from one of the training threads but never from two at
  // once; return false to cancel. A cancelled training leaves the
  // classifier as it was.
  std::function<bool(std::string_view network, const EpochReport&)> on_epoch;
};

struct ClassifierTrainingReport {
  // One entry per network, in training order (sections, then "motion"): the
  // result of the attempt that was kept.
  std::vector<std::pair<std::string, TrainingResult>> networks;
  bool cancelled = false;
};

class MotionClassifier {
 public:
  // An untrained classifier; fails if the config is invalid.
  static core::Expected<MotionClassifier> Create(ClassifierConfig config);

  const ClassifierConfig& config() const { return config_; }
  const std::vector<std::string>& labels() const { return config_.labels; }
  bool trained() const { return trained_; }

  // Trains every section network, then the whole-motion network. Fails
  // (leaving the classifier untouched) when an example's label is unknown,
  // a section DOF lies outside an example's channels, a clip has no frames,
  // or network training fails.
  core::Expected<ClassifierTrainingReport> Train(std::span<const LabelledMotion> examples,
                                                 const ClassifierTrainingOptions& options);

  // Requires trained(). Fails when a section DOF lies outside the clip.
  core::Expected<Classification> Classify(const core::BakedClip& clip) const;
  // Fails on an unknown label or section name (or as Classify).
  core::Expected<double> ConstraintScore(const core::BakedClip& clip,
                                         const ClassConstraint& constraint) const;
  // The score from an existing classification (no recomputation).
  core::Expected<double> ConstraintScore(const Classification& classification,
                                         const ClassConstraint& constraint) const;

  // The features of one section of a clip, before scaling (for plots).
  core::Expected<std::vector<float>> SectionFeatures(const core::BakedClip& clip,
                                                     int section) const;

  const Mlp& section_network(int s) const { return section_networks_[s]; }
  const Mlp& motion_network() const { return motion_network_; }
  const FeatureScaling& section_scaling(int s) const { return scaling_[s]; }

  bool operator==(const MotionClassifier& other) const;

 private:
  MotionClassifier() = default;
  friend core::Expected<MotionClassifier> ClassifierFromJson(const nlohmann::json&,
                                                             std::string_view);
  std::vector<double> Probabilities(const Eigen::VectorXd& outputs) const;
  core::Status CheckClip(const core::BakedClip& clip, std::string_view where) const;

  ClassifierConfig config_;
  std::vector<FeatureScaling> scaling_;  // one per section
  std::vector<Mlp> section_networks_;    // one per section
  Mlp motion_network_;                   // inputs: S * labels outputs
  bool trained_ = false;
};

// Held-out evaluation: counts[true][predicted] over the examples' whole-
// motion labels (section overrides are ignored here).
struct ConfusionMatrix {
  std::vector<std::string> labels;
  std::vector<std::vector<int>> counts;
  int total() const;
  int correct() const;
  double accuracy() const;  // correct / total; 0 when empty
  // A fixed-width text table ("true \ predicted"), for the CLI and docs.
  std::string ToText() const;
};
core::Expected<ConfusionMatrix> Evaluate(const MotionClassifier& classifier,
                                         std::span<const LabelledMotion> examples);

// --- save / load: versioned JSON ("kinevo-motion-classifier", version 1).
// The format is documented in docs/LEARNING.md. ---
inline constexpr int kClassifierFormatVersion = 1;
nlohmann::json ClassifierToJson(const MotionClassifier& classifier);
core::Expected<MotionClassifier> ClassifierFromJson(const nlohmann::json& value,
                                                    std::string_view source);
// The model as compact JSON text: exactly what SaveClassifier writes to a
// file and what a project keeps as its "classifier" extension
// (core::Project::extensions), so one reader, ClassifierFromText, serves
// both. `source` names the file (or "PROJECT /extensions/classifier") in
// errors.
std::string ClassifierText(const MotionClassifier& classifier);
core::Expected<MotionClassifier> ClassifierFromText(std::string_view text, std::string_view source);
core::Status SaveClassifier(const MotionClassifier& classifier, const std::string& file);
core::Expected<MotionClassifier> LoadClassifier(const std::string& file);

}  // namespace kinevo::learn
