#pragma once

// The Learn window (Learn > Classifier...): the motion classifier of one
// character trained from the project's labelled clips — the clips and their
// counts per label, Train / Retrain incrementally / Cancel, a progress bar
// and the live loss plot, the current model's training accuracy and
// confusion table, and "Classify current clip" with the label per section.
// What it shows and does is ui/learn/classifier_training.h (headless); this
// file only draws it. Anchors for UI scripts: learn.character,
// learn.character:NAME, learn.train, learn.retrain, learn.cancel,
// learn.progress, learn.trained (a model exists and nothing runs),
// learn.classify, learn.classified:LABEL.

#include "ui/editor_state.h"
#include "ui/learn/classifier_training.h"

namespace kinevo::ui {

class LearnPanel {
 public:
  // Draws the window while s.learn_panel_open (its close button clears it);
  // ticks the training every frame whether shown or not, so a run started
  // and hidden still lands in the project.
  void Draw(EditorState& s);

  ClassifierTraining& training() { return training_; }

 private:
  void DrawClips(EditorState& s);
  void DrawTraining(EditorState& s);
  void DrawSettings();
  void DrawModel(EditorState& s);
  void DrawClassification(EditorState& s);

  ClassifierTraining training_;
};

}  // namespace kinevo::ui
