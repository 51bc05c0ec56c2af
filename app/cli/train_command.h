// `kinevo-cli train DATASET -o MODEL` and `kinevo-cli classify MODEL CLIP...`:
// learn/'s motion classifier from the command line (docs/LEARNING.md §8).
// The training setup and the retarget-or-bake rule are the session layer's
// (session/learning/classifier_setup.h), which the editor uses too; this
// file parses arguments and prints.
#pragma once

#include <span>
#include <string_view>

namespace kinevo::app {

// Loads a labelled dataset, trains a classifier (progress and MSE per epoch
// of every network), prints the held-out confusion matrix when the dataset
// has "split": "test" examples, and saves the model. Exit code 0 / 1.
int RunTrainCommand(std::span<const std::string_view> args);

// Prints the whole-motion and per-section label and class probabilities of
// each CLIP: a BVH or glTF file (retargeted onto the model's character), a
// PROJECT.kinevo:CLIP, or a project (all its clips). Exit code 0 / 1.
int RunClassifyCommand(std::span<const std::string_view> args);

}  // namespace kinevo::app
