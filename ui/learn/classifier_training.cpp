#include "ui/learn/classifier_training.h"

#include <algorithm>
#include <cstdio>

#include "session/learning/classifier_setup.h"

namespace kinevo::ui {

namespace {

std::string SourceName(const EditorState& s) {
  return s.path.empty() ? "project '" + s.project.name + "'" : s.path;
}

}  // namespace

std::vector<std::string> ProjectLabels(const core::Project& project) {
  std::vector<std::string> labels(learn::kStandardLabels.begin(), learn::kStandardLabels.end());
  for (const core::Clip& clip : project.clips) {
    if (!clip.label.empty() &&
        std::find(labels.begin(), labels.end(), clip.label) == labels.end()) {
      labels.push_back(clip.label);
    }
  }
  return labels;
}

CharacterClips ClipsOf(const core::Project& project, const std::string& character) {
  CharacterClips out;
  for (const core::Clip& clip : project.clips) {
    if (clip.character != character) continue;
    out.clips.emplace_back(clip.name, clip.label);
    if (!clip.label.empty()) {
      ++out.counts[clip.label];
      ++out.labelled;
    }
  }
  return out;
}

ClassifierTraining::ClassifierTraining() : options(session::DefaultProjectTraining()) {}

ClassifierTraining::~ClassifierTraining() {
  job_.Cancel();
  job_.Wait();
}

void ClassifierTraining::Tick(EditorState& s) {
  const core::Scene& scene = s.project.scene;
  if (scene.FindCharacter(character_) < 0) {
    const learn::MotionClassifier* model = Model(s);
    if (model != nullptr && scene.FindCharacter(model->config().character) >= 0) {
      character_ = model->config().character;
    } else {
      character_ = scene.characters.empty() ? "" : scene.characters.front().name;
    }
  }
  if (!pending_ || job_.Running()) return;
  pending_ = false;
  const session::TrainingProgress p = session_->Progress();
  if (run_project_ != s.project_serial) {
    s.Log("Training finished for a project that is no longer open; its model was dropped");
    return;
  }
  if (!run_status_.ok()) {
    s.LogError("Training failed: " + run_status_.message());
    return;
  }
  if (p.cancelled || session_->result() == nullptr) {
    s.Log("Training cancelled; the classifier is unchanged");
    return;
  }
  if (!s.Execute(session::SaveModelCommand(*session_->result(), incremental_))) return;
  const learn::ConfusionMatrix& c = session_->training_confusion();
  char buf[160];
  std::snprintf(buf, sizeof(buf), "%s classifier of %s: training accuracy %d/%d = %.0f %%",
                incremental_ ? "Retrained" : "Trained", character_.c_str(), c.correct(), c.total(),
                100.0 * c.accuracy());
  s.Log(buf);
}

bool ClassifierTraining::Start(EditorState& s, bool incremental) {
  if (job_.Running()) return false;
  auto session =
      session::MakeTrainingSession(s.project, SourceName(s), character_, options, incremental);
  if (!session.ok()) {
    s.LogError("Cannot train: " + session.message());
    return false;
  }
  session_ = std::move(session).value();
  incremental_ = incremental;
  run_project_ = s.project_serial;
  run_status_ = core::Status::Ok();
  session::TrainingSession* run = session_.get();
  core::Status* status = &run_status_;
  if (!job_.Start([run, status](const std::atomic<bool>& stop) { *status = run->Run(&stop); })) {
    return false;
  }
  pending_ = true;
  s.Log(std::string(incremental ? "Retraining" : "Training") + " the classifier of " + character_ +
        " on " + std::to_string(session_->set().clip_count()) + " labelled clips (" +
        std::to_string(session_->set().examples.size()) + " with variants)");
  return true;
}

bool ClassifierTraining::StartAfterTeach(EditorState& s, const std::string& label) {
  if (job_.Running()) {
    s.LogError("Teach: a training is running already; retrain when it is done");
    return false;
  }
  const learn::MotionClassifier* model = Model(s);
  std::string why;
  if (model == nullptr) {
    why = "no classifier yet";
  } else if (model->config().character != character_) {
    why = "the classifier reads another character";
  } else {
    const std::vector<std::string>& known = model->labels();
    if (std::find(known.begin(), known.end(), label) == known.end()) {
      why = "the classifier does not know '" + label + "' yet";
    }
  }
  // A warm start also needs every labelled clip's class known to the model;
  // when one is not, Start says which and the fresh training takes over.
  if (why.empty() && Start(s, true)) return true;
  s.Log("Teach: " + (why.empty() ? std::string("cannot retrain") : why) +
        ": training the classifier afresh");
  return Start(s, false);
}

void ClassifierTraining::Cancel() {
  job_.Cancel();
}

session::TrainingProgress ClassifierTraining::Progress() const {
  return session_ ? session_->Progress() : session::TrainingProgress{};
}

const learn::MotionClassifier* ClassifierTraining::Model(const EditorState& s) {
  const auto it = s.project.extensions.find(std::string(session::kClassifierExtension));
  if (it == s.project.extensions.end()) {
    model_text_.clear();
    model_.reset();
    model_error_.clear();
    return nullptr;
  }
  if (it->second != model_text_ || (!model_ && model_error_.empty())) {
    model_text_ = it->second;
    model_.reset();
    model_error_.clear();
    auto model = learn::ClassifierFromText(model_text_, SourceName(s) + " /extensions/classifier");
    if (model.ok()) {
      model_ = std::move(model).value();
    } else {
      model_error_ = model.message();
    }
  }
  return model_ ? &*model_ : nullptr;
}

const learn::ConfusionMatrix* ClassifierTraining::Confusion(const EditorState& s) {
  const learn::MotionClassifier* model = Model(s);
  if (model == nullptr) return nullptr;
  if (confusion_model_ == model_text_ && confusion_revision_ == s.undo.revision() &&
      confusion_project_ == s.project_serial) {
    return confusion_ ? &*confusion_ : nullptr;
  }
  confusion_model_ = model_text_;
  confusion_revision_ = s.undo.revision();
  confusion_project_ = s.project_serial;
  confusion_.reset();
  auto set = session::MakeProjectTrainingSet(s.project, SourceName(s), model->config().character,
                                             options, model->labels());
  if (!set.ok()) return nullptr;
  auto confusion = learn::Evaluate(*model, set->examples);
  if (confusion.ok()) confusion_ = std::move(confusion).value();
  return confusion_ ? &*confusion_ : nullptr;
}

bool ClassifierTraining::ClassifyCurrentClip(EditorState& s) {
  classification_.reset();
  classified_clip_.clear();
  const learn::MotionClassifier* model = Model(s);
  const core::Clip* clip = s.CurrentClip();
  if (model == nullptr || clip == nullptr) {
    s.LogError(model == nullptr ? "Classify: the project has no trained classifier yet"
                                : "Classify: pick a clip first");
    return false;
  }
  const core::Skeleton* skeleton = s.project.SkeletonFor(*clip);
  auto target = session::ProjectTarget(s.project, SourceName(s), model->config().character);
  if (skeleton == nullptr || !target.ok()) {
    s.LogError("Classify: " +
               (target.ok() ? "clip '" + clip->name + "' has no character" : target.message()));
    return false;
  }
  auto baked = session::MotionOnTarget(*clip, *skeleton, *target);
  if (!baked.ok()) {
    s.LogError("Classify: " + baked.message());
    return false;
  }
  auto result = model->Classify(*baked);
  if (!result.ok()) {
    s.LogError("Classify " + clip->name + ": " + result.message());
    return false;
  }
  classification_ = std::move(result).value();
  classified_clip_ = clip->name;
  s.Log("Classified " + clip->name + " as " + classification_->label);
  return true;
}

}  // namespace kinevo::ui
