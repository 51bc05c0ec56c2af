#pragma once

// The Learn panel without the drawing (kinevo_editor, no ImGui): which
// character's classifier, its labelled clips and counts, the training run on
// a core::BackgroundJob (session::TrainingSession) whose result goes into
// the project as one undo step, the project's current model with its
// training accuracy and confusion, and "classify the current clip". The
// panel (ui/panels/learn_panel.h) draws what this holds and calls it; the UI
// thread never waits for a training.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/base/background_job.h"
#include "learn/classifier/motion_classifier.h"
#include "session/learning/project_training.h"
#include "ui/editor_state.h"

namespace kinevo::ui {

// The labels the inspector offers for a clip: the standard ones, then every
// other label the project's clips use, in order of first use.
std::vector<std::string> ProjectLabels(const core::Project& project);

// The clips of one character and their labels, for the panel's list.
struct CharacterClips {
  std::vector<std::pair<std::string, std::string>> clips;  // (clip, label or "")
  std::map<std::string, int> counts;                       // labelled clips per label
  int labelled = 0;
};
CharacterClips ClipsOf(const core::Project& project, const std::string& character);

class ClassifierTraining {
 public:
  ClassifierTraining();
  // Cancels a running training and waits for it.
  ~ClassifierTraining();

  // Once per frame: keeps the character valid, and when a run has finished,
  // puts its model into the project (session::SaveModelCommand, "Train
  // classifier") or logs why not. A run whose project was replaced (Open,
  // New) meanwhile is dropped with a log line.
  void Tick(EditorState& s);

  // The character whose clips train the classifier ("" when the project has
  // none); defaults to the project model's, else the first character.
  const std::string& character() const { return character_; }
  void SetCharacter(std::string name) { character_ = std::move(name); }

  // Starts a training of the character's labelled clips (warm from the
  // project's model when `incremental`). Returns false, logging the reason
  // (naming the clip, the character or the missing labels), when it cannot.
  bool Start(EditorState& s, bool incremental);
  // After the Evolve panel's "Teach classifier" added clips labelled
  // `label`: retrains incrementally when the project's model reads this
  // character and knows `label` (the paper's incremental mode), else trains
  // afresh (a first model, or a new class), saying so in the log.
  bool StartAfterTeach(EditorState& s, const std::string& label);
  void Cancel();
  bool Running() const { return job_.Running(); }
  // The run in progress or the last one (empty before any).
  session::TrainingProgress Progress() const;
  bool last_run_incremental() const { return incremental_; }

  // The project's model, parsed once per text; nullptr without one (or when
  // it is unreadable: model_error() says why).
  const learn::MotionClassifier* Model(const EditorState& s);
  const std::string& model_error() const { return model_error_; }
  // The model's confusion over the character's labelled clips and their
  // augmented variants as they are now (recomputed when the project changes).
  const learn::ConfusionMatrix* Confusion(const EditorState& s);

  // Classifies the current clip (retargeted onto the model's character when
  // it is another's); the result is kept for the panel.
  bool ClassifyCurrentClip(EditorState& s);
  const std::optional<learn::Classification>& classification() const { return classification_; }
  const std::string& classified_clip() const { return classified_clip_; }

  // What Train uses (session::DefaultProjectTraining(): what `kinevo-cli
  // train PROJECT` uses, so both make the same model).
  session::ProjectTrainingOptions options;

 private:
  std::string character_;
  core::BackgroundJob job_;
  std::unique_ptr<session::TrainingSession> session_;
  core::Status run_status_ = core::Status::Ok();  // written by the job, read once it finished
  bool pending_ = false;  // a run finished whose result Tick has not handled yet
  bool incremental_ = false;
  uint64_t run_project_ = 0;  // EditorState::project_serial when the run started

  // Model cache, keyed by the extension's text.
  std::string model_text_;
  std::optional<learn::MotionClassifier> model_;
  std::string model_error_;
  // Confusion cache, keyed by the model text and the undo revision.
  std::string confusion_model_;
  uint64_t confusion_revision_ = ~uint64_t{0};
  uint64_t confusion_project_ = ~uint64_t{0};
  std::optional<learn::ConfusionMatrix> confusion_;

  std::optional<learn::Classification> classification_;
  std::string classified_clip_;
};

}  // namespace kinevo::ui
