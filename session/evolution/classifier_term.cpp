#include "session/evolution/classifier_term.h"

#include "core/base/json_reader.h"
#include "learn/classifier/motion_classifier.h"

namespace kinevo::session {

ClassifierTerm::ClassifierTerm(std::shared_ptr<const learn::MotionClassifier> classifier,
                               std::string model_file, std::string label, Mode mode,
                               std::string section, int label_index, int section_index)
    : ClassConstraintTerm(std::move(label), mode),
      classifier_(std::move(classifier)),
      model_file_(std::move(model_file)),
      section_(std::move(section)),
      label_index_(label_index),
      section_index_(section_index) {}

namespace {

// The checks of Load and FromText on a read model; `model_file` names it.
core::Expected<std::shared_ptr<const ClassifierTerm>> MakeTerm(
    learn::MotionClassifier model, const std::string& model_file, const std::string& label,
    ClassifierTerm::Mode mode, const std::string& section, const std::string& character,
    const core::Skeleton& skeleton);

}  // namespace

core::Expected<std::shared_ptr<const ClassifierTerm>> ClassifierTerm::Load(
    const std::string& model_file, const std::string& label, Mode mode, const std::string& section,
    const std::string& character, const core::Skeleton& skeleton) {
  auto loaded = learn::LoadClassifier(model_file);
  if (!loaded.ok()) return core::Status::Error(loaded.message());
  return MakeTerm(std::move(loaded.value()), model_file, label, mode, section, character, skeleton);
}

core::Expected<std::shared_ptr<const ClassifierTerm>> ClassifierTerm::FromText(
    const std::string& text, const std::string& source, const std::string& label, Mode mode,
    const std::string& section, const std::string& character, const core::Skeleton& skeleton) {
  auto json = core::ParseJson(text, source);
  if (!json.ok()) return json.status();
  auto read = learn::ClassifierFromJson(*json, source);
  if (!read.ok()) return read.status();
  return MakeTerm(std::move(read.value()), source, label, mode, section, character, skeleton);
}

namespace {

core::Expected<std::shared_ptr<const ClassifierTerm>> MakeTerm(
    learn::MotionClassifier model, const std::string& model_file, const std::string& label,
    ClassifierTerm::Mode mode, const std::string& section, const std::string& character,
    const core::Skeleton& skeleton) {
  auto classifier = std::make_shared<const learn::MotionClassifier>(std::move(model));
  if (!classifier->trained()) {
    return core::Status::Error(model_file + ": the classifier is not trained");
  }
  // A model that names its character must read that one: its DOF indices
  // mean nothing on another skeleton, even one with enough DOFs.
  const std::string& trained_for = classifier->config().character;
  if (!trained_for.empty() && trained_for != character) {
    return core::Status::Error(model_file + ": the classifier was trained for character \"" +
                               trained_for + "\", but the evolved character is \"" + character +
                               "\"");
  }
  const int label_index = classifier->config().LabelIndex(label);
  if (label_index < 0) {
    std::string known;
    for (const std::string& l : classifier->labels()) known += (known.empty() ? "" : ", ") + l;
    return core::Status::Error(model_file + " has no class \"" + label + "\" (it knows " + known +
                               ")");
  }
  int section_index = -1;
  if (!section.empty()) {
    const auto& sections = classifier->config().sections;
    for (size_t i = 0; i < sections.size(); ++i) {
      if (sections[i].name == section) section_index = static_cast<int>(i);
    }
    if (section_index < 0) {
      return core::Status::Error(model_file + " has no section \"" + section + "\"");
    }
  }
  auto term = std::make_shared<const ClassifierTerm>(std::move(classifier), model_file, label, mode,
                                                     section, label_index, section_index);
  if (core::Status st = term->Validate(skeleton); !st.ok()) return st;
  return term;
}

}  // namespace

core::Status ClassifierTerm::Validate(const core::Skeleton& skeleton) const {
  for (const learn::Section& s : classifier_->config().sections) {
    for (int d : s.dofs) {
      if (d < 0 || d >= skeleton.DofCount()) {
        const std::string& trained_for = classifier_->config().character;
        return core::Status::Error(
            model_file_ + ": the classifier's section \"" + s.name + "\" reads DOF " +
            std::to_string(d) + ", but the character has " + std::to_string(skeleton.DofCount()) +
            " DOFs (the model was trained for " +
            (trained_for.empty() ? std::string("an unnamed character")
                                 : "character \"" + trained_for + "\"") +
            ")");
      }
    }
  }
  return core::Status::Ok();
}

double ClassifierTerm::ClassProbability(const evolve::Candidate& candidate) const {
  auto c = classifier_->Classify(*candidate.motion);
  if (!c.ok()) return 0.0;
  const std::vector<double>& p =
      section_index_ < 0 ? c->probabilities
                         : c->sections[static_cast<size_t>(section_index_)].probabilities;
  return static_cast<size_t>(label_index_) < p.size() ? p[static_cast<size_t>(label_index_)] : 0.0;
}

}  // namespace kinevo::session
