#include "learn/classifier/motion_classifier.h"

#include <algorithm>
#include <cassert>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/base/atomic_file.h"
#include "core/base/thread_pool.h"
#include "learn/io/feature_json.h"
#include "learn/io/json_cursor.h"

namespace kinevo::learn {

const char* ProbabilityModeName(ProbabilityMode mode) {
  switch (mode) {
    case ProbabilityMode::kNormalised:
      return "normalised";
    case ProbabilityMode::kSoftmax:
      return "softmax";
  }
  return "unknown";
}

// --- ClassifierConfig ---

core::Status ClassifierConfig::Validate() const {
  auto fail = [](const std::string& what) { return core::Status::Error("classifier " + what); };
  if (core::Status s = spectrum.Validate(); !s.ok()) return fail(s.message());
  if (sections.empty()) return fail("sections: at least one section is needed");
  if (core::Status s = ValidateSections(sections, INT_MAX); !s.ok()) return fail(s.message());
  if (labels.size() < 2) return fail("labels: at least two labels are needed");
  std::set<std::string> seen;
  for (size_t c = 0; c < labels.size(); ++c) {
    if (labels[c].empty()) return fail("labels/" + std::to_string(c) + ": the label is empty");
    if (!seen.insert(labels[c]).second) {
      return fail("labels/" + std::to_string(c) + ": \"" + labels[c] + "\" is listed twice");
    }
  }
  if (section_hidden_units < 1) return fail("section_hidden_units: expected >= 1");
  if (motion_hidden_units < 1) return fail("motion_hidden_units: expected >= 1");
  if (!(softmax_sharpness > 0.0)) return fail("softmax_sharpness: expected > 0");
  if (!(target_off > -1.0 && target_off < target_on && target_on < 1.0)) {
    return fail("targets: expected -1 < target_off < target_on < 1");
  }
  return core::Status::Ok();
}

int ClassifierConfig::LabelIndex(std::string_view label) const {
  for (size_t c = 0; c < labels.size(); ++c) {
    if (labels[c] == label) return static_cast<int>(c);
  }
  return -1;
}

// --- FeatureScaling ---

FeatureScaling FeatureScaling::Fit(const Eigen::MatrixXd& features) {
  FeatureScaling s;
  const Eigen::Index d = features.rows();
  s.center = Eigen::VectorXd::Zero(d);
  s.scale = Eigen::VectorXd::Zero(d);
  if (features.cols() == 0) return s;
  for (Eigen::Index i = 0; i < d; ++i) {
    const double lo = features.row(i).minCoeff();
    const double hi = features.row(i).maxCoeff();
    s.center(i) = 0.5 * (lo + hi);
    // Relative threshold: a feature whose spread is float round-off of its
    // magnitude is constant.
    const double spread = hi - lo;
    s.scale(i) = spread > 1e-9 * std::max(1.0, std::abs(s.center(i))) ? 2.0 / spread : 0.0;
  }
  return s;
}

Eigen::VectorXd FeatureScaling::Apply(const Eigen::VectorXd& x) const {
  return ((x - center).array() * scale.array()).matrix();
}

Eigen::MatrixXd FeatureScaling::ApplyBatch(const Eigen::MatrixXd& x) const {
  return ((x.colwise() - center).array().colwise() * scale.array()).matrix();
}

// --- MotionClassifier ---

core::Expected<MotionClassifier> MotionClassifier::Create(ClassifierConfig config) {
  if (core::Status s = config.Validate(); !s.ok()) return s;
  MotionClassifier classifier;
  classifier.config_ = std::move(config);
  return classifier;
}

bool MotionClassifier::operator==(const MotionClassifier& other) const {
  const ClassifierConfig& a = config_;
  const ClassifierConfig& b = other.config_;
  return a.spectrum == b.spectrum && a.sections == b.sections && a.character == b.character &&
         a.labels == b.labels && a.section_hidden_units == b.section_hidden_units &&
         a.motion_hidden_units == b.motion_hidden_units &&
         a.probability_mode == b.probability_mode && a.softmax_sharpness == b.softmax_sharpness &&
         a.target_on == b.target_on && a.target_off == b.target_off && trained_ == other.trained_ &&
         scaling_ == other.scaling_ && section_networks_ == other.section_networks_ &&
         motion_network_ == other.motion_network_;
}

core::Status MotionClassifier::CheckClip(const core::BakedClip& clip,
                                         std::string_view where) const {
  const std::string prefix = where.empty() ? std::string() : std::string(where) + ": ";
  if (clip.frame_count() < 1) return core::Status::Error(prefix + "the clip has no frames");
  if (clip.channel_count() < 1 ||
      clip.values().size() != static_cast<size_t>(clip.frame_count()) * clip.channel_count()) {
    return core::Status::Error(
        prefix + "the clip holds " + std::to_string(clip.values().size()) +
        " values, expected frames x channels = " + std::to_string(clip.frame_count()) + " x " +
        std::to_string(clip.channel_count()));
  }
  for (const Section& section : config_.sections) {
    for (int dof : section.dofs) {
      if (dof >= clip.channel_count()) {
        return core::Status::Error(prefix + "section \"" + section.name + "\" uses DOF " +
                                   std::to_string(dof) + " but the clip has only " +
                                   std::to_string(clip.channel_count()) +
                                   " channels (is it the classifier's character?)");
      }
    }
  }
  return core::Status::Ok();
}

std::vector<double> MotionClassifier::Probabilities(const Eigen::VectorXd& outputs) const {
  const Eigen::Index c = outputs.size();
  std::vector<double> p(static_cast<size_t>(c));
  if (config_.probability_mode == ProbabilityMode::kSoftmax) {
    const double k = config_.softmax_sharpness;
    const double top = outputs.maxCoeff();
    double sum = 0.0;
    for (Eigen::Index i = 0; i < c; ++i) sum += p[i] = std::exp(k * (outputs(i) - top));
    for (double& v : p) v /= sum;
  } else {
    double sum = 0.0;
    for (Eigen::Index i = 0; i < c; ++i) {
      sum += p[i] = std::clamp(0.5 * (outputs(i) + 1.0), 0.0, 1.0);
    }
    for (double& v : p) v = sum > 0.0 ? v / sum : 1.0 / static_cast<double>(c);
  }
  return p;
}

namespace {

int ArgMax(const std::vector<double>& v) {
  return static_cast<int>(std::max_element(v.begin(), v.end()) - v.begin());
}

Eigen::VectorXd ToVector(const std::vector<float>& f) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(f.size()));
  for (size_t i = 0; i < f.size(); ++i) v(static_cast<Eigen::Index>(i)) = f[i];
  return v;
}

std::string ExampleName(size_t i, const LabelledMotion& example) {
  std::string s = "examples/" + std::to_string(i);
  if (!example.name.empty()) s += " (" + example.name + ")";
  return s;
}

}  // namespace

namespace {

// Hands the epoch reports of jobs that run in parallel to one callback in
// the order a sequential run would make them (job 0's epochs, then job
// 1's, ...), never two calls at once: job k's reports are forwarded as they
// come while every job before k has finished, and held until then
// otherwise. So a progress display and a printed log are the same for
// every thread count. Once the callback returns false every job is told to
// stop at its next epoch.
class OrderedEpochRelay {
 public:
  using Callback = std::function<bool(std::string_view network, const EpochReport&)>;
  OrderedEpochRelay(const Callback& callback, std::vector<std::string> names)
      : callback_(callback),
        names_(std::move(names)),
        pending_(names_.size()),
        done_(names_.size(), false) {}

  // Called by job `job` after each of its epochs; false = stop.
  bool OnEpoch(int job, const EpochReport& report) {
    std::lock_guard lock(mutex_);
    if (cancelled_) return false;
    if (job == next_) {
      Forward(job, report);
    } else {
      pending_[job].push_back(report);
    }
    return !cancelled_;
  }
  // Called once a job has finished (or was skipped).
  void Finish(int job) {
    std::lock_guard lock(mutex_);
    done_[job] = true;
    while (next_ < static_cast<int>(names_.size())) {
      for (const EpochReport& r : pending_[next_]) Forward(next_, r);
      pending_[next_].clear();
      if (!done_[next_]) break;
      ++next_;
    }
  }
  bool cancelled() const {
    std::lock_guard lock(mutex_);
    return cancelled_;
  }

 private:
  void Forward(int job, const EpochReport& report) {
    if (cancelled_ || !callback_) return;
    if (!callback_(names_[job], report)) cancelled_ = true;
  }

  const Callback& callback_;
  std::vector<std::string> names_;
  mutable std::mutex mutex_;
  std::vector<std::vector<EpochReport>> pending_;
  std::vector<bool> done_;
  int next_ = 0;
  bool cancelled_ = false;
};

}  // namespace

core::Expected<std::vector<float>> MotionClassifier::SectionFeatures(const core::BakedClip& clip,
                                                                     int section) const {
  assert(section >= 0 && section < static_cast<int>(config_.sections.size()));
  if (core::Status s = CheckClip(clip, ""); !s.ok()) return s;
  auto transform = SpectrumTransform::Create(config_.spectrum);
  assert(transform.ok());
  return learn::SectionFeatures(clip, config_.sections[section], *transform);
}

core::Expected<ClassifierTrainingReport> MotionClassifier::Train(
    std::span<const LabelledMotion> examples, const ClassifierTrainingOptions& options) {
  if (!options.reinitialise && !trained_) {
    return core::Status::Error(
        "classifier training: incremental retraining needs a trained classifier "
        "(train once with reinitialise = true)");
  }
  if (examples.empty()) return core::Status::Error("classifier training: no examples");
  const int n = static_cast<int>(examples.size());
  const int c_count = static_cast<int>(config_.labels.size());
  const int s_count = static_cast<int>(config_.sections.size());

  // Targets per section (section overrides) and for the whole motion.
  std::vector<Eigen::MatrixXd> targets(s_count + 1,
                                       Eigen::MatrixXd::Constant(c_count, n, config_.target_off));
  for (int j = 0; j < n; ++j) {
    const LabelledMotion& example = examples[j];
    const std::string where = ExampleName(static_cast<size_t>(j), example);
    if (core::Status s = CheckClip(example.clip, where); !s.ok()) return s;
    const int label = config_.LabelIndex(example.label);
    if (label < 0) {
      return core::Status::Error(where + ": label \"" + example.label +
                                 "\" is not one of the classifier's labels");
    }
    for (const auto& [section_name, section_label] : example.section_labels) {
      bool found = false;
      for (const Section& section : config_.sections) found |= section.name == section_name;
      if (!found) {
        return core::Status::Error(where + ": section_labels names unknown section \"" +
                                   section_name + "\"");
      }
      if (config_.LabelIndex(section_label) < 0) {
        return core::Status::Error(where + ": section_labels/" + section_name + ": label \"" +
                                   section_label + "\" is not one of the classifier's labels");
      }
    }
    for (int s = 0; s < s_count; ++s) {
      auto it = example.section_labels.find(config_.sections[s].name);
      const int section_label =
          it == example.section_labels.end() ? label : config_.LabelIndex(it->second);
      targets[s](section_label, j) = config_.target_on;
    }
    targets[s_count](label, j) = config_.target_on;
  }

  // Raw features, one matrix per section (features x examples).
  auto transform = SpectrumTransform::Create(config_.spectrum);
  assert(transform.ok());
  std::vector<Eigen::MatrixXd> features(s_count);
  std::vector<float> buffer;
  for (int s = 0; s < s_count; ++s) {
    const Section& section = config_.sections[s];
    features[s].resize(static_cast<Eigen::Index>(section.dofs.size()) * transform->FeaturesPerDof(),
                       n);
    for (int j = 0; j < n; ++j) {
      buffer.clear();
      AppendSectionFeatures(examples[j].clip, section, *transform, &buffer);
      features[s].col(j) = ToVector(buffer);
    }
  }

  if (options.attempts < 1) {
    return core::Status::Error("classifier training options attempts: expected >= 1");
  }
  // Work on a copy so a failure or a cancellation leaves *this untouched.
  MotionClassifier next = *this;
  if (options.reinitialise) {
    next.scaling_.assign(s_count, {});
    next.section_networks_.assign(s_count, {});
    for (int s = 0; s < s_count; ++s) {
      next.scaling_[s] = FeatureScaling::Fit(features[s]);
      next.section_networks_[s] =
          Mlp(static_cast<int>(features[s].rows()), config_.section_hidden_units, c_count);
    }
    next.motion_network_ = Mlp(s_count * c_count, config_.motion_hidden_units, c_count);
  }

  ClassifierTrainingReport report;
  const int attempts = options.reinitialise ? options.attempts : 1;
  int thread_count = options.thread_count;
  if (thread_count <= 0) thread_count = static_cast<int>(std::thread::hardware_concurrency());
  thread_count = std::clamp(thread_count, 1, std::max(1, s_count * attempts));
  core::ThreadPool pool(thread_count);

  // Trains networks [first, first + count) of `nets` (network k's global
  // index is first_index + k, its name names[k]), every attempt of every
  // network as one job on the pool. A job's result depends on its network
  // and attempt only (its own Nguyen-Widrow seed, the same split seed), and
  // the attempts are compared in order afterwards, so the outcome is the
  // same for every thread count.
  auto train_group = [&](std::vector<Mlp*> nets, const std::vector<const TrainingSet*>& sets,
                         int first_index, const std::vector<std::string>& names) -> core::Status {
    const int net_count = static_cast<int>(nets.size());
    const int jobs = net_count * attempts;
    std::vector<std::string> job_names(jobs);
    for (int job = 0; job < jobs; ++job) job_names[job] = names[job / attempts];
    OrderedEpochRelay relay(options.on_epoch, job_names);
    std::vector<Mlp> candidates(jobs);
    std::vector<std::optional<core::Expected<TrainingResult>>> results(jobs);
    pool.ParallelFor(jobs, [&](int job, int /*worker*/) {
      const int k = job / attempts, attempt = job % attempts;
      if (relay.cancelled()) {
        relay.Finish(job);
        return;
      }
      TrainingOptions network_options = options.network;
      network_options.on_epoch = [&relay, job](const EpochReport& r) {
        return relay.OnEpoch(job, r);
      };
      Mlp candidate = *nets[k];
      if (options.reinitialise) {
        candidate.InitializeNguyenWidrow(options.seed + static_cast<uint64_t>(first_index + k) +
                                         1000u * static_cast<uint64_t>(attempt));
      }
      results[job] = learn::Train(&candidate, *sets[k], network_options);
      candidates[job] = std::move(candidate);
      relay.Finish(job);
    });
    for (int k = 0; k < net_count; ++k) {
      int best = -1;
      double best_score = 0.0;
      for (int attempt = 0; attempt < attempts; ++attempt) {
        const int job = k * attempts + attempt;
        if (!results[job].has_value()) {  // skipped after a cancellation
          report.cancelled = true;
          return core::Status::Ok();
        }
        const core::Expected<TrainingResult>& result = *results[job];
        if (!result.ok()) {
          return core::Status::Error("network " + names[k] + ": " + result.message());
        }
        if (result->reason == StopReason::kCancelled) {
          report.networks.emplace_back(names[k], *result);
          report.cancelled = true;
          return core::Status::Ok();
        }
        const double score =
            std::isnan(result->validation_mse) ? result->train_mse : result->validation_mse;
        if (best < 0 || score < best_score) {
          best = job;
          best_score = score;
        }
      }
      *nets[k] = std::move(candidates[best]);
      report.networks.emplace_back(names[k], **results[best]);
    }
    return core::Status::Ok();
  };

  std::vector<TrainingSet> section_sets(s_count);
  std::vector<Mlp*> section_nets(s_count);
  std::vector<const TrainingSet*> section_set_pointers(s_count);
  std::vector<std::string> section_names(s_count);
  for (int s = 0; s < s_count; ++s) {
    section_sets[s] = TrainingSet{next.scaling_[s].ApplyBatch(features[s]), targets[s]};
    section_nets[s] = &next.section_networks_[s];
    section_set_pointers[s] = &section_sets[s];
    section_names[s] = config_.sections[s].name;
  }
  if (core::Status st = train_group(section_nets, section_set_pointers, 0, section_names);
      !st.ok()) {
    return st;
  }
  if (report.cancelled) return report;
  Eigen::MatrixXd motion_inputs(static_cast<Eigen::Index>(s_count) * c_count, n);
  for (int s = 0; s < s_count; ++s) {
    motion_inputs.middleRows(static_cast<Eigen::Index>(s) * c_count, c_count) =
        next.section_networks_[s].ForwardBatch(section_sets[s].inputs);
  }
  TrainingSet motion_set{motion_inputs, targets[s_count]};
  if (core::Status st = train_group({&next.motion_network_}, {&motion_set}, s_count, {"motion"});
      !st.ok()) {
    return st;
  }
  if (report.cancelled) return report;

  next.trained_ = true;
  *this = std::move(next);
  return report;
}

core::Expected<Classification> MotionClassifier::Classify(const core::BakedClip& clip) const {
  if (!trained_) return core::Status::Error("classifier: not trained yet");
  if (core::Status s = CheckClip(clip, ""); !s.ok()) return s;
  auto transform = SpectrumTransform::Create(config_.spectrum);
  assert(transform.ok());
  const int c_count = static_cast<int>(config_.labels.size());
  const int s_count = static_cast<int>(config_.sections.size());

  Classification result;
  Eigen::VectorXd motion_input(static_cast<Eigen::Index>(s_count) * c_count);
  std::vector<float> buffer;
  for (int s = 0; s < s_count; ++s) {
    buffer.clear();
    AppendSectionFeatures(clip, config_.sections[s], *transform, &buffer);
    const Eigen::VectorXd y = section_networks_[s].Forward(scaling_[s].Apply(ToVector(buffer)));
    motion_input.segment(static_cast<Eigen::Index>(s) * c_count, c_count) = y;
    SectionClassification section;
    section.section = config_.sections[s].name;
    section.probabilities = Probabilities(y);
    section.best = ArgMax(section.probabilities);
    result.sections.push_back(std::move(section));
  }
  result.probabilities = Probabilities(motion_network_.Forward(motion_input));
  result.best = ArgMax(result.probabilities);
  result.label = config_.labels[result.best];
  return result;
}

core::Expected<double> MotionClassifier::ConstraintScore(const Classification& classification,
                                                         const ClassConstraint& constraint) const {
  const int label = config_.LabelIndex(constraint.label);
  if (label < 0) {
    return core::Status::Error("classifier constraint: unknown label \"" + constraint.label + "\"");
  }
  const std::vector<double>* p = &classification.probabilities;
  if (!constraint.section.empty()) {
    p = nullptr;
    for (const SectionClassification& s : classification.sections) {
      if (s.section == constraint.section) p = &s.probabilities;
    }
    if (p == nullptr) {
      return core::Status::Error("classifier constraint: unknown section \"" + constraint.section +
                                 "\"");
    }
  }
  assert(static_cast<size_t>(label) < p->size());
  return constraint.negative ? 1.0 - (*p)[label] : (*p)[label];
}

core::Expected<double> MotionClassifier::ConstraintScore(const core::BakedClip& clip,
                                                         const ClassConstraint& constraint) const {
  auto classification = Classify(clip);
  if (!classification.ok()) return classification.status();
  return ConstraintScore(*classification, constraint);
}

// --- evaluation ---

int ConfusionMatrix::total() const {
  int t = 0;
  for (const auto& row : counts) {
    for (int v : row) t += v;
  }
  return t;
}

int ConfusionMatrix::correct() const {
  int t = 0;
  for (size_t i = 0; i < counts.size(); ++i) t += counts[i][i];
  return t;
}

double ConfusionMatrix::accuracy() const {
  const int t = total();
  return t == 0 ? 0.0 : static_cast<double>(correct()) / t;
}

std::string ConfusionMatrix::ToText() const {
  size_t width = 6;
  for (const std::string& l : labels) width = std::max(width, l.size() + 1);
  auto pad = [&](const std::string& s) {
    return s + std::string(width > s.size() ? width - s.size() : 1, ' ');
  };
  std::string out = pad("true\\pred");
  for (const std::string& l : labels) out += pad(l);
  out += "\n";
  for (size_t i = 0; i < labels.size(); ++i) {
    out += pad(labels[i]);
    for (size_t j = 0; j < labels.size(); ++j) out += pad(std::to_string(counts[i][j]));
    out += "\n";
  }
  char line[96];
  std::snprintf(line, sizeof line, "accuracy %d/%d = %.1f %%\n", correct(), total(),
                100.0 * accuracy());
  return out + line;
}

core::Expected<ConfusionMatrix> Evaluate(const MotionClassifier& classifier,
                                         std::span<const LabelledMotion> examples) {
  ConfusionMatrix m;
  m.labels = classifier.labels();
  m.counts.assign(m.labels.size(), std::vector<int>(m.labels.size(), 0));
  for (size_t j = 0; j < examples.size(); ++j) {
    const int truth = classifier.config().LabelIndex(examples[j].label);
    if (truth < 0) {
      return core::Status::Error(ExampleName(j, examples[j]) + ": label \"" + examples[j].label +
                                 "\" is not one of the classifier's labels");
    }
    auto c = classifier.Classify(examples[j].clip);
    if (!c.ok()) return core::Status::Error(ExampleName(j, examples[j]) + ": " + c.message());
    ++m.counts[truth][c->best];
  }
  return m;
}

// --- JSON ---

namespace {

// The network at `key` must have the given shape.
core::Expected<Mlp> ReadNetwork(const core::JsonCursor& parent, std::string_view key, int inputs,
                                int hidden, int outputs, const std::string& what_inputs) {
  auto member = parent.Member(key);
  if (!member.ok()) return member.status();
  auto net = MlpFromJson(member->value(), member->source(), member->path());
  if (!net.ok()) return net.status();
  auto shape_error = [&](const char* field, int want, int got, const std::string& why) {
    return member->Member(field)->Error("expected " + std::to_string(want) + why + ", got " +
                                        std::to_string(got));
  };
  if (net->input_count() != inputs) {
    return shape_error("inputs", inputs, net->input_count(), " (" + what_inputs + ")");
  }
  if (net->hidden_count() != hidden) {
    return shape_error("hidden", hidden, net->hidden_count(), " (the classifier's hidden units)");
  }
  if (net->output_count() != outputs) {
    return shape_error("outputs", outputs, net->output_count(), " (one per label)");
  }
  return net;
}

}  // namespace

nlohmann::json ClassifierToJson(const MotionClassifier& classifier) {
  const ClassifierConfig& config = classifier.config();
  nlohmann::json j;
  j["format"] = "kinevo-motion-classifier";
  j["version"] = kClassifierFormatVersion;
  j["labels"] = config.labels;
  if (!config.character.empty()) j["character"] = config.character;
  j["spectrum"] = SpectrumOptionsToJson(config.spectrum);
  j["section_hidden_units"] = config.section_hidden_units;
  j["motion_hidden_units"] = config.motion_hidden_units;
  j["probability_mode"] = ProbabilityModeName(config.probability_mode);
  j["softmax_sharpness"] = config.softmax_sharpness;
  j["target_on"] = config.target_on;
  j["target_off"] = config.target_off;
  j["trained"] = classifier.trained();
  nlohmann::json sections = SectionsToJson(config.sections);
  if (classifier.trained()) {
    for (size_t s = 0; s < config.sections.size(); ++s) {
      const FeatureScaling& scaling = classifier.section_scaling(static_cast<int>(s));
      sections[s]["scaling"] = {{"center", VectorToJson(scaling.center)},
                                {"scale", VectorToJson(scaling.scale)}};
      sections[s]["network"] = MlpToJson(classifier.section_network(static_cast<int>(s)));
    }
    j["motion_network"] = MlpToJson(classifier.motion_network());
  }
  j["sections"] = std::move(sections);
  return j;
}

core::Expected<MotionClassifier> ClassifierFromJson(const nlohmann::json& value,
                                                    std::string_view source) {
  const core::JsonCursor root(value, std::string(source));
  if (core::Status s = root.ExpectObject(); !s.ok()) return s;
  auto format = root.StringAt("format");
  if (!format.ok()) return format.status();
  if (*format != "kinevo-motion-classifier") {
    return root.Member("format")->Error("expected \"kinevo-motion-classifier\", got \"" + *format +
                                        "\"");
  }
  auto version = root.IntegerAt("version", 1, INT32_MAX);
  if (!version.ok()) return version.status();
  if (*version > kClassifierFormatVersion) {
    return root.Member("version")->Error(
        "the model was written by a newer Kinevo (format version " + std::to_string(*version) +
        "; this build reads up to " + std::to_string(kClassifierFormatVersion) + ")");
  }

  ClassifierConfig config;
  auto labels = root.Member("labels");
  if (!labels.ok()) return labels.status();
  if (core::Status s = labels->ExpectArray(); !s.ok()) return s;
  config.labels.clear();
  for (size_t c = 0; c < labels->size(); ++c) {
    auto label = labels->Element(c).String();
    if (!label.ok()) return label.status();
    config.labels.push_back(*label);
  }
  if (root.Has("character")) {
    auto character = root.StringAt("character");
    if (!character.ok()) return character.status();
    config.character = *character;
  }
  auto spectrum_cursor = root.Member("spectrum");
  if (!spectrum_cursor.ok()) return spectrum_cursor.status();
  auto spectrum = SpectrumOptionsFromJson(*spectrum_cursor);
  if (!spectrum.ok()) return spectrum.status();
  config.spectrum = *spectrum;
  for (auto [key, field] : {std::pair{"section_hidden_units", &config.section_hidden_units},
                            std::pair{"motion_hidden_units", &config.motion_hidden_units}}) {
    auto v = root.IntegerAt(key, 1, 1 << 20);
    if (!v.ok()) return v.status();
    *field = static_cast<int>(*v);
  }
  auto mode = root.StringAt("probability_mode");
  if (!mode.ok()) return mode.status();
  if (*mode == "normalised") {
    config.probability_mode = ProbabilityMode::kNormalised;
  } else if (*mode == "softmax") {
    config.probability_mode = ProbabilityMode::kSoftmax;
  } else {
    return root.Member("probability_mode")
        ->Error("expected \"normalised\" or \"softmax\", got \"" + *mode + "\"");
  }
  for (auto [key, field] :
       {std::pair{"softmax_sharpness", &config.softmax_sharpness},
        std::pair{"target_on", &config.target_on}, std::pair{"target_off", &config.target_off}}) {
    auto v = root.NumberAt(key);
    if (!v.ok()) return v.status();
    *field = *v;
  }
  auto sections_cursor = root.Member("sections");
  if (!sections_cursor.ok()) return sections_cursor.status();
  auto sections = SectionsFromJson(*sections_cursor);
  if (!sections.ok()) return sections.status();
  config.sections = *sections;
  if (core::Status s = config.Validate(); !s.ok()) return root.Error(s.message());

  auto made = MotionClassifier::Create(config);
  assert(made.ok());
  MotionClassifier classifier = std::move(made).value();
  auto trained_member = root.Member("trained");
  if (!trained_member.ok()) return trained_member.status();
  auto trained = trained_member->Bool();
  if (!trained.ok()) return trained.status();
  if (!*trained) return classifier;

  // A network has at most kMaxNetworkInputs inputs (what MlpFromJson
  // accepts), checked in 64 bits before anything is sized from them: DOFs x
  // features (up to 3 x 32769 per DOF) or sections x labels of a damaged file
  // overflow int.
  constexpr int64_t kMaxNetworkInputs = int64_t{1} << 20;
  const int c_count = static_cast<int>(config.labels.size());
  const int per_dof = config.spectrum.FeaturesPerDof();
  for (size_t s = 0; s < config.sections.size(); ++s) {
    const core::JsonCursor section = sections_cursor->Element(s);
    const int64_t wide_inputs = static_cast<int64_t>(config.sections[s].dofs.size()) * per_dof;
    if (wide_inputs > kMaxNetworkInputs) {
      return section.Error(std::to_string(config.sections[s].dofs.size()) + " DOFs x " +
                           std::to_string(per_dof) + " features exceed the limit of " +
                           std::to_string(kMaxNetworkInputs) + " network inputs");
    }
    const int inputs = static_cast<int>(wide_inputs);
    auto scaling_cursor = section.Member("scaling");
    if (!scaling_cursor.ok()) return scaling_cursor.status();
    FeatureScaling scaling;
    if (core::Status st = ReadVector(*scaling_cursor, "center", inputs, &scaling.center);
        !st.ok()) {
      return st;
    }
    if (core::Status st = ReadVector(*scaling_cursor, "scale", inputs, &scaling.scale); !st.ok()) {
      return st;
    }
    auto net = ReadNetwork(section, "network", inputs, config.section_hidden_units, c_count,
                           std::to_string(config.sections[s].dofs.size()) + " DOFs x " +
                               std::to_string(per_dof) + " features");
    if (!net.ok()) return net.status();
    classifier.scaling_.push_back(std::move(scaling));
    classifier.section_networks_.push_back(std::move(net).value());
  }
  const int64_t motion_inputs = static_cast<int64_t>(config.sections.size()) * c_count;
  if (motion_inputs > kMaxNetworkInputs) {
    return root.Error(std::to_string(config.sections.size()) + " sections x " +
                      std::to_string(c_count) + " labels exceed the limit of " +
                      std::to_string(kMaxNetworkInputs) + " network inputs");
  }
  auto motion = ReadNetwork(root, "motion_network", static_cast<int>(motion_inputs),
                            config.motion_hidden_units, c_count,
                            std::to_string(config.sections.size()) + " sections x " +
                                std::to_string(c_count) + " labels");
  if (!motion.ok()) return motion.status();
  classifier.motion_network_ = std::move(motion).value();
  classifier.trained_ = true;
  return classifier;
}

std::string ClassifierText(const MotionClassifier& classifier) {
  return ClassifierToJson(classifier).dump();
}

core::Expected<MotionClassifier> ClassifierFromText(std::string_view text,
                                                    std::string_view source) {
  auto json = core::ParseJson(text, source);
  if (!json.ok()) return json.status();
  return ClassifierFromJson(*json, source);
}

core::Status SaveClassifier(const MotionClassifier& classifier, const std::string& file) {
  return core::WriteFileAtomic(file, ClassifierText(classifier), /*keep_backup=*/true);
}

core::Expected<MotionClassifier> LoadClassifier(const std::string& file) {
  auto text = core::ReadFile(file);
  if (!text.ok()) return text.status();
  return ClassifierFromText(*text, file);
}

}  // namespace kinevo::learn
