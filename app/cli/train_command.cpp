#include "app/cli/train_command.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "app/cli/cli_args.h"
#include "core/io/retarget/retarget.h"
#include "core/project/project_io.h"
#include "learn/classifier/dataset.h"
#include "learn/classifier/motion_classifier.h"
#include "learn/classifier/motion_source.h"
#include "session/learning/classifier_setup.h"
#include "session/learning/project_training.h"

namespace kinevo::app {

namespace {

// "real", "imaginary", "magnitude", or a '+'-joined combination.
bool ParseFeatures(std::string_view text, learn::SpectrumOptions* spectrum) {
  spectrum->real = spectrum->imaginary = spectrum->magnitude = false;
  while (!text.empty()) {
    const size_t plus = text.find('+');
    const std::string_view part = text.substr(0, plus);
    if (part == "real") {
      spectrum->real = true;
    } else if (part == "imaginary") {
      spectrum->imaginary = true;
    } else if (part == "magnitude") {
      spectrum->magnitude = true;
    } else {
      return false;
    }
    text = plus == std::string_view::npos ? std::string_view() : text.substr(plus + 1);
  }
  return spectrum->real || spectrum->imaginary || spectrum->magnitude;
}

std::string Probabilities(const std::vector<std::string>& labels, const std::vector<double>& p) {
  std::string out;
  for (size_t c = 0; c < labels.size(); ++c) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%s%s %.3f", c == 0 ? "" : "  ", labels[c].c_str(), p[c]);
    out += buf;
  }
  return out;
}

// `train PROJECT.kinevo --character C`: the Learn panel's training, on this
// thread, printing what the panel plots.
int RunProjectTraining(const std::string& project_path, const std::string& character,
                       const session::ProjectTrainingOptions& options, bool incremental,
                       const std::string& out_path, const std::string& save_in_project,
                       bool quiet) {
  constexpr const char* kSelf = "train";
  if (character.empty()) return Fail(kSelf, "training from a project needs --character NAME");
  if (out_path.empty() && save_in_project.empty()) {
    return Fail(kSelf, "needs -o MODEL or --save-in-project OUT.kinevo");
  }
  auto project = core::LoadProject(project_path);
  if (!project.ok()) return Fail(kSelf, project.message());
  auto session =
      session::MakeTrainingSession(*project, project_path, character, options, incremental);
  if (!session.ok()) return Fail(kSelf, session.message());
  const session::ProjectTrainingSet& set = (*session)->set();
  std::printf(
      "%s on %zu motions (%d labelled clips of %s, %zu augmented); %zu sections, %zu "
      "labels\n",
      incremental ? "retraining" : "training", set.examples.size(), set.clip_count(),
      character.c_str(), set.examples.size() - static_cast<size_t>(set.clip_count()),
      set.config.sections.size(), set.config.labels.size());
  for (const auto& [label, count] : set.counts)
    std::printf("  %-12s %d clips\n", label.c_str(), count);
  if (core::Status s = (*session)->Run(); !s.ok()) return Fail(kSelf, s.message());
  const session::TrainingProgress progress = (*session)->Progress();
  if (!quiet) {
    std::printf("%-12s %7s %14s\n", "network", "epoch", "train_mse");
    for (size_t n = 0; n < progress.network_starts.size(); ++n) {
      const size_t begin = static_cast<size_t>(progress.network_starts[n]);
      const size_t end = n + 1 < progress.network_starts.size()
                             ? static_cast<size_t>(progress.network_starts[n + 1])
                             : progress.loss.size();
      const std::string& name = (*session)->report().networks[n].first;
      for (size_t e = begin; e < end; ++e) {
        std::printf("%-12s %7zu %14.6g\n", name.c_str(), e - begin + 1, progress.loss[e]);
      }
    }
  }
  for (const auto& [network, result] : (*session)->report().networks) {
    std::printf("%s: %d epochs, kept epoch %d, train MSE %.6g, validation MSE %.6g (%s)\n",
                network.c_str(), result.epochs, result.best_epoch, result.train_mse,
                result.validation_mse, learn::StopReasonName(result.reason));
  }
  const learn::ConfusionMatrix& confusion = (*session)->training_confusion();
  std::printf("training confusion matrix:\n%s", confusion.ToText().c_str());
  std::printf("training accuracy %d/%d = %.1f %%\n", confusion.correct(), confusion.total(),
              100.0 * confusion.accuracy());
  const learn::MotionClassifier& model = *(*session)->result();
  if (!out_path.empty()) {
    if (core::Status s = learn::SaveClassifier(model, out_path); !s.ok()) {
      return Fail(kSelf, s.message());
    }
    std::printf("wrote %s\n", out_path.c_str());
  }
  if (!save_in_project.empty()) {
    core::UndoStack undo;
    if (core::Status s = undo.Execute(*project, session::SaveModelCommand(model, incremental));
        !s.ok()) {
      return Fail(kSelf, s.message());
    }
    if (core::Status s = core::SaveProject(*project, save_in_project); !s.ok()) {
      return Fail(kSelf, s.message());
    }
    std::printf("wrote %s (the model as its \"classifier\" extension)\n", save_in_project.c_str());
  }
  return 0;
}

}  // namespace

int RunTrainCommand(Args args) {
  constexpr const char* kSelf = "train";
  std::string dataset_path, out_path;
  // PROJECT.kinevo mode (session/learning/project_training.h).
  std::string character, save_in_project;
  std::vector<std::string> clip_names;
  bool incremental = false;
  learn::ClassifierConfig config;
  learn::ClassifierTrainingOptions options;
  options.network.max_epochs = 100;
  options.network.validation_fraction = 0.2;
  // The section networks' attempts train in parallel, one thread per core;
  // the model is the same for every thread count (motion_classifier.h).
  options.thread_count = 0;
  bool augment = true;
  bool quiet = false;
  // Spectrum options given on the command line override the dataset's.
  std::string_view features;
  int samples = -1, bins = -1, first_bin = -1;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    const bool has_value = i + 1 < args.size();
    auto value = [&]() { return args[++i]; };
    long long n = 0;
    double x = 0;
    if ((a == "-o" || a == "--output") && has_value) {
      out_path = std::string(value());
    } else if (a == "--algorithm" && has_value) {
      const std::string_view v = value();
      const std::string name = v == "lm"   ? "levenberg_marquardt"
                               : v == "gd" ? "gradient_descent_momentum"
                                           : std::string(v);
      auto algorithm = learn::ParseTrainingAlgorithm(name);
      if (!algorithm.ok()) return Fail(kSelf, "--algorithm: " + algorithm.message());
      options.network.algorithm = *algorithm;
    } else if ((a == "--hidden" || a == "--motion-hidden") && has_value) {
      if (!ParseInt(value(), 1, 4096, &n))
        return Fail(kSelf, std::string(a) + ": expected 1..4096");
      (a == "--hidden" ? config.section_hidden_units : config.motion_hidden_units) =
          static_cast<int>(n);
    } else if (a == "--seed" && has_value) {
      if (!ParseInt(value(), 0, INT64_MAX, &n))
        return Fail(kSelf, "--seed: expected an integer >= 0");
      options.seed = static_cast<uint64_t>(n);
      options.network.split_seed = static_cast<uint64_t>(n);
    } else if (a == "--epochs" && has_value) {
      if (!ParseInt(value(), 1, 1000000, &n)) return Fail(kSelf, "--epochs: expected 1..1000000");
      options.network.max_epochs = static_cast<int>(n);
    } else if (a == "--attempts" && has_value) {
      if (!ParseInt(value(), 1, 100, &n)) return Fail(kSelf, "--attempts: expected 1..100");
      options.attempts = static_cast<int>(n);
    } else if (a == "--threads" && has_value) {
      if (!ParseInt(value(), 0, 256, &n)) return Fail(kSelf, "--threads: expected 0..256");
      options.thread_count = static_cast<int>(n);
    } else if (a == "--validation" && has_value) {
      if (!ParseDouble(value(), &x) || x < 0 || x >= 1) {
        return Fail(kSelf, "--validation: expected a fraction in [0, 1)");
      }
      options.network.validation_fraction = x;
    } else if (a == "--learning-rate" && has_value) {
      if (!ParseDouble(value(), &x) || x <= 0) return Fail(kSelf, "--learning-rate: expected > 0");
      options.network.learning_rate = x;
    } else if (a == "--momentum" && has_value) {
      if (!ParseDouble(value(), &x) || x < 0 || x >= 1) {
        return Fail(kSelf, "--momentum: expected a number in [0, 1)");
      }
      options.network.momentum = x;
    } else if (a == "--features" && has_value) {
      features = value();
      if (learn::SpectrumOptions probe; !ParseFeatures(features, &probe)) {
        return Fail(kSelf, "--features: expected real, imaginary, magnitude or a '+' combination");
      }
    } else if ((a == "--samples" || a == "--bins") && has_value) {
      if (!ParseInt(value(), 1, 65536, &n))
        return Fail(kSelf, std::string(a) + ": expected 1..65536");
      (a == "--samples" ? samples : bins) = static_cast<int>(n);
    } else if (a == "--first-bin" && has_value) {
      if (!ParseInt(value(), 0, 65536, &n)) return Fail(kSelf, "--first-bin: expected 0..65536");
      first_bin = static_cast<int>(n);
    } else if (a == "--character" && has_value) {
      character = std::string(value());
    } else if (a == "--save-in-project" && has_value) {
      save_in_project = std::string(value());
    } else if (a == "--clip" && has_value) {
      clip_names.emplace_back(value());
    } else if (a == "--incremental") {
      incremental = true;
    } else if (a == "--no-augment") {
      augment = false;
    } else if (a == "--quiet") {
      quiet = true;
    } else if (!a.empty() && a[0] != '-' && dataset_path.empty()) {
      dataset_path = std::string(a);
    } else {
      return Fail(kSelf,
                  "unexpected argument '" + std::string(a) + "' (see 'kinevo-cli help train')");
    }
  }
  if (dataset_path.ends_with(".kinevo")) {
    session::ProjectTrainingOptions project_options = session::DefaultProjectTraining();
    const int default_first_bin = project_options.base.spectrum.first_bin;
    project_options.base = config;
    project_options.base.spectrum.first_bin = first_bin >= 0 ? first_bin : default_first_bin;
    if (!features.empty()) ParseFeatures(features, &project_options.base.spectrum);
    if (samples > 0) project_options.base.spectrum.sample_count = samples;
    if (bins > 0) project_options.base.spectrum.bin_count = bins;
    project_options.training = options;
    project_options.augment_enabled = augment;
    project_options.clips = clip_names;
    return RunProjectTraining(dataset_path, character, project_options, incremental, out_path,
                              save_in_project, quiet);
  }
  if (!character.empty() || !save_in_project.empty() || !clip_names.empty() || incremental) {
    return Fail(kSelf,
                "--character, --clip, --incremental and --save-in-project need a PROJECT.kinevo");
  }
  if (dataset_path.empty() || out_path.empty()) {
    return Fail(kSelf, "needs DATASET and -o MODEL (see 'kinevo-cli help train')");
  }

  auto dataset = learn::LoadDataset(dataset_path);
  if (!dataset.ok()) return Fail(kSelf, dataset.message());
  session::SpectrumOverride spectrum;
  if (!features.empty()) {
    spectrum.features.emplace();
    ParseFeatures(features, &*spectrum.features);
  }
  spectrum.sample_count = samples;
  spectrum.bin_count = bins;
  spectrum.first_bin = first_bin;
  auto setup = session::MakeTrainingSetup(*dataset, dataset_path, config, spectrum, augment);
  if (!setup.ok()) return Fail(kSelf, setup.message());
  config = std::move(setup->config);
  const std::vector<learn::LabelledMotion>* examples = &setup->examples;

  auto classifier = learn::MotionClassifier::Create(config);
  if (!classifier.ok()) return Fail(kSelf, classifier.message());
  std::printf(
      "training on %zu motions (%zu in the file, %zu augmented), %zu held out; %zu "
      "sections, %zu labels, %s\n",
      examples->size(), dataset->examples.size(), examples->size() - dataset->examples.size(),
      dataset->test_examples.size(), config.sections.size(), config.labels.size(),
      learn::TrainingAlgorithmName(options.network.algorithm));
  if (!quiet)
    std::printf("%-12s %7s %7s %14s %14s %10s\n", "network", "attempt", "epoch", "train_mse",
                "validation_mse", "mu");
  std::string last_network;
  int attempt = 0;
  options.on_epoch = [&](std::string_view network, const learn::EpochReport& r) {
    if (network != last_network) attempt = 0;
    if (r.epoch == 1) ++attempt;
    last_network = std::string(network);
    if (!quiet) {
      std::printf("%-12.*s %7d %7d %14.6g %14.6g %10.3g\n", static_cast<int>(network.size()),
                  network.data(), attempt, r.epoch, r.train_mse, r.validation_mse, r.mu);
      std::fflush(stdout);
    }
    return true;
  };
  auto report = classifier->Train(*examples, options);
  if (!report.ok()) return Fail(kSelf, report.message());
  for (const auto& [network, result] : report->networks) {
    std::printf("%s: %d epochs, kept epoch %d, train MSE %.6g, validation MSE %.6g (%s)\n",
                network.c_str(), result.epochs, result.best_epoch, result.train_mse,
                result.validation_mse, learn::StopReasonName(result.reason));
  }
  auto on_training = learn::Evaluate(*classifier, *examples);
  if (!on_training.ok()) return Fail(kSelf, on_training.message());
  std::printf("training accuracy %d/%d = %.1f %%\n", on_training->correct(), on_training->total(),
              100.0 * on_training->accuracy());
  if (!dataset->test_examples.empty()) {
    auto held_out = learn::Evaluate(*classifier, dataset->test_examples);
    if (!held_out.ok()) return Fail(kSelf, held_out.message());
    std::printf("held-out confusion matrix (%d motions):\n%s", held_out->total(),
                held_out->ToText().c_str());
    std::printf("held-out accuracy %d/%d = %.1f %%\n", held_out->correct(), held_out->total(),
                100.0 * held_out->accuracy());
    for (const learn::LabelledMotion& example : dataset->test_examples) {
      auto result = classifier->Classify(example.clip);
      if (result.ok() && result->label != example.label) {
        std::printf("  missed %s: %s recognised as %s (p = %.3f)\n", example.name.c_str(),
                    example.label.c_str(), result->label.c_str(),
                    result->probabilities[static_cast<size_t>(result->best)]);
      }
    }
  }
  if (core::Status s = learn::SaveClassifier(*classifier, out_path); !s.ok()) {
    return Fail(kSelf, s.message());
  }
  std::printf("wrote %s\n", out_path.c_str());
  return 0;
}

namespace {

// The skeleton captures are retargeted onto: --character PROJECT:NAME, else
// the model's bundled character.
core::Expected<session::ClassifierTarget> TargetFor(const learn::MotionClassifier& classifier,
                                                    const std::string& character_option) {
  if (!character_option.empty()) {
    const size_t colon = character_option.rfind(':');
    if (colon == std::string::npos) {
      return core::Status::Error("--character: expected PROJECT:NAME, got \"" + character_option +
                                 "\"");
    }
    const std::string path = character_option.substr(0, colon);
    const std::string name = character_option.substr(colon + 1);
    auto project = core::LoadProject(path);
    if (!project.ok()) return project.status();
    return session::ProjectTarget(*project, path, name);
  }
  auto bundled = session::BundledTarget(classifier);
  if (!bundled.ok())
    return core::Status::Error(bundled.message() + ": pass --character PROJECT:NAME");
  return bundled;
}

}  // namespace

int RunClassifyCommand(Args args) {
  constexpr const char* kSelf = "classify";
  std::string model_path, character, map_path;
  std::vector<std::string> clips;
  double start = 0.0, end = -1.0;
  bool windowed = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    const bool has_value = i + 1 < args.size();
    if (a == "--character" && has_value) {
      character = std::string(args[++i]);
    } else if (a == "--map" && has_value) {
      map_path = std::string(args[++i]);
    } else if ((a == "--start" || a == "--end") && has_value) {
      double x = 0;
      if (!ParseDouble(args[++i], &x) || x < 0) {
        return Fail(kSelf, std::string(a) + ": expected seconds >= 0");
      }
      (a == "--start" ? start : end) = x;
      windowed = true;
    } else if (!a.empty() && a[0] != '-') {
      (model_path.empty() ? model_path : clips.emplace_back()) = std::string(a);
    } else {
      return Fail(kSelf,
                  "unexpected argument '" + std::string(a) + "' (see 'kinevo-cli help classify')");
    }
  }
  if (model_path.empty() || clips.empty()) {
    return Fail(kSelf, "needs MODEL and at least one CLIP (see 'kinevo-cli help classify')");
  }
  auto classifier = learn::LoadClassifier(model_path);
  if (!classifier.ok()) return Fail(kSelf, classifier.message());
  if (!classifier->trained()) return Fail(kSelf, model_path + ": the model is not trained");
  auto target = TargetFor(*classifier, character);
  if (!target.ok()) return Fail(kSelf, target.message());
  core::JointMap map;
  if (!map_path.empty()) {
    auto loaded = core::LoadJointMap(map_path);
    if (!loaded.ok()) return Fail(kSelf, loaded.message());
    map = std::move(loaded).value();
  }
  const std::vector<std::string>& labels = classifier->labels();
  for (const std::string& argument : clips) {
    auto motions = session::LoadMotions(argument, *target, map);
    if (!motions.ok()) return Fail(kSelf, motions.message());
    for (learn::NamedMotion& motion : *motions) {
      std::string name =
          motion.name == std::filesystem::path(argument).stem().string() ? argument : motion.name;
      if (windowed) {
        auto window = learn::CutWindow(motion.clip, start, end);
        if (!window.ok()) return Fail(kSelf, name + ": " + window.message());
        motion.clip = std::move(window).value();
        char buf[64];
        std::snprintf(buf, sizeof(buf), " [%.3f s to ", start);
        name += buf;
        if (end < 0) {
          name += "the end]";
        } else {
          std::snprintf(buf, sizeof(buf), "%.3f s]", end);
          name += buf;
        }
      }
      auto result = classifier->Classify(motion.clip);
      if (!result.ok()) return Fail(kSelf, name + ": " + result.message());
      std::printf("%s: %s  (%s)\n", name.c_str(), result->label.c_str(),
                  Probabilities(labels, result->probabilities).c_str());
      for (const learn::SectionClassification& s : result->sections) {
        std::printf("  %-12s %-8s (%s)\n", s.section.c_str(),
                    labels[static_cast<size_t>(s.best)].c_str(),
                    Probabilities(labels, s.probabilities).c_str());
      }
    }
  }
  return 0;
}

}  // namespace kinevo::app
