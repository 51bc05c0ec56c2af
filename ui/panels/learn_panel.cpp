#include "ui/panels/learn_panel.h"

// Section index: Draw (the window); the clips; training (buttons, progress,
// loss plot); the model (accuracy, confusion); classification.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "imgui.h"
#include "ui/panels/panel.h"

namespace kinevo::ui {

namespace {

const ImVec4 kDim(0.6f, 0.6f, 0.62f, 1.0f);
const ImVec4 kGood(0.55f, 0.85f, 0.55f, 1.0f);
const ImVec4 kWarn(1.0f, 0.7f, 0.4f, 1.0f);

// A network's name as short as a lane of the loss plot needs ("L leg").
std::string ShortName(std::string name) {
  for (auto [from, to] :
       {std::pair{"left_", "L "}, std::pair{"right_", "R "}, std::pair{"spine_head", "spine"}}) {
    if (name.rfind(from, 0) == 0) name = to + name.substr(std::string(from).size());
  }
  return name;
}

// The loss plot: log10 of every epoch's training MSE, one lane of equal
// width per network in training order (the limb sections, then the whole
// motion), each with its name; the saw teeth inside a lane are its attempts,
// each from a fresh start.
void DrawLossPlot(const session::TrainingProgress& p, ImVec2 size) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 lo = ImGui::GetCursorScreenPos();
  const ImVec2 hi(lo.x + size.x, lo.y + size.y);
  ImGui::InvisibleButton("##loss", size);
  const bool hovered = ImGui::IsItemHovered();
  dl->AddRectFilled(lo, hi, IM_COL32(30, 30, 34, 255), 3.0f);
  if (p.loss.empty()) {
    dl->AddText(ImVec2(lo.x + 8, lo.y + size.y * 0.5f - 7), IM_COL32(140, 140, 150, 255),
                "the training loss per epoch appears here");
    return;
  }
  float ymin = 1e30f, ymax = -1e30f;
  std::vector<float> y(p.loss.size());
  for (size_t i = 0; i < p.loss.size(); ++i) {
    y[i] = std::log10(std::max(p.loss[i], 1e-12f));
    ymin = std::min(ymin, y[i]);
    ymax = std::max(ymax, y[i]);
  }
  if (ymax - ymin < 1e-3f) ymax = ymin + 1.0f;
  const int lanes = std::max(p.network_count, static_cast<int>(p.network_starts.size()));
  const float lane_w = size.x / static_cast<float>(std::max(lanes, 1));
  const float top = lo.y + ImGui::GetTextLineHeight() + 2, bottom = hi.y - 4;
  for (int k = 0; k < lanes; ++k) {
    const float x0 = lo.x + k * lane_w;
    if (k > 0) dl->AddLine(ImVec2(x0, lo.y + 2), ImVec2(x0, hi.y - 2), IM_COL32(70, 70, 80, 255));
    if (k >= static_cast<int>(p.network_starts.size())) continue;
    const std::string name =
        k < static_cast<int>(p.networks.size()) ? ShortName(p.networks[k]) : "";
    dl->AddText(ImVec2(x0 + 3, lo.y + 1), IM_COL32(140, 140, 150, 255), name.c_str());
    const size_t begin = static_cast<size_t>(p.network_starts[k]);
    const size_t end = k + 1 < static_cast<int>(p.network_starts.size())
                           ? static_cast<size_t>(p.network_starts[k + 1])
                           : y.size();
    const size_t n = end - begin;
    auto point = [&](size_t i) {
      const float u = n > 1 ? static_cast<float>(i - begin) / static_cast<float>(n - 1) : 0.5f;
      const float t = (y[i] - ymin) / (ymax - ymin);
      return ImVec2(x0 + 4 + u * (lane_w - 8), bottom - t * (bottom - top));
    };
    for (size_t i = begin + 1; i < end; ++i) {
      dl->AddLine(point(i - 1), point(i), IM_COL32(120, 180, 255, 255), 1.5f);
    }
    if (n == 1) dl->AddCircleFilled(point(begin), 2.0f, IM_COL32(120, 180, 255, 255));
  }
  if (hovered) {
    ImGui::SetTooltip(
        "Training MSE per epoch (log scale, %.0e to %.0e) of each network in\n"
        "turn: the limb sections, then the whole-motion network. Each tooth\n"
        "is an attempt from a fresh start; the best one is kept.",
        std::pow(10.0, ymin), std::pow(10.0, ymax));
  }
}

}  // namespace

// ---- Draw -------------------------------------------------------------------------

void LearnPanel::Draw(EditorState& s) {
  training_.Tick(s);
  if (!s.learn_panel_open) return;
  const EditorLayout& l = s.layout;
  const float w = std::min(440.0f, l.view_size.x - 16.0f);
  ImGui::SetNextWindowPos(ImVec2(l.view_pos.x + l.view_size.x - w - 8, l.view_pos.y + 8),
                          ImGuiCond_Appearing);
  ImGui::SetNextWindowSize(ImVec2(w, std::max(l.view_size.y - 16.0f, 200.0f)), ImGuiCond_Appearing);
  ImGui::SetNextWindowBgAlpha(0.98f);  // over the viewport: the skeletons must not show through
  if (!ImGui::Begin("Learn: motion classifier", &s.learn_panel_open, ImGuiWindowFlags_NoCollapse)) {
    ImGui::End();
    return;
  }
  const core::Scene& scene = s.project.scene;
  ImGui::SetNextItemWidth(180);
  if (ImGui::BeginCombo("Character", training_.character().c_str())) {
    for (const core::Character& c : scene.characters) {
      if (ImGui::Selectable(c.name.c_str(), c.name == training_.character())) {
        training_.SetCharacter(c.name);
      }
      PublishItemAnchor(s, "learn.character:" + c.name);
    }
    ImGui::EndCombo();
  }
  PublishItemAnchor(s, "learn.character");
  DrawClips(s);
  ImGui::Separator();
  DrawTraining(s);
  ImGui::Separator();
  DrawModel(s);
  ImGui::End();
}

// ---- The clips ------------------------------------------------------------------------

void LearnPanel::DrawClips(EditorState& s) {
  const CharacterClips clips = ClipsOf(s.project, training_.character());
  ImGui::Text("%d of %zu clips labelled", clips.labelled, clips.clips.size());
  std::string counts;
  for (const auto& [label, count] : clips.counts) {
    counts += (counts.empty() ? "" : "  ") + label + " " + std::to_string(count);
  }
  ImGui::SameLine();
  if (counts.empty()) {
    ImGui::TextDisabled("(label clips in the inspector)");
  } else {
    ImGui::TextColored(kGood, "%s", counts.c_str());
  }
  // Two clips a row; a click shows the clip (its label is in the inspector).
  const size_t rows = (clips.clips.size() + 1) / 2;
  const float shown = static_cast<float>(std::min<size_t>(rows, 3));
  if (ImGui::BeginTable("##clips", 4, ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY,
                        ImVec2(0, ImGui::GetTextLineHeightWithSpacing() * (shown + 0.25f)))) {
    for (size_t i = 0; i < clips.clips.size(); ++i) {
      if (i % 2 == 0) ImGui::TableNextRow();
      const auto& [clip, label] = clips.clips[i];
      ImGui::TableNextColumn();
      const bool current = s.CurrentClip() != nullptr && s.CurrentClip()->name == clip;
      if (ImGui::Selectable(clip.c_str(), current)) s.SelectClipByName(clip);
      ImGui::TableNextColumn();
      if (label.empty()) {
        ImGui::TextColored(kDim, "-");
      } else {
        ImGui::TextUnformatted(label.c_str());
      }
    }
    ImGui::EndTable();
  }
}

// ---- Training -------------------------------------------------------------------------

void LearnPanel::DrawTraining(EditorState& s) {
  const bool running = training_.Running();
  const bool has_model = training_.Model(s) != nullptr;
  ImGui::BeginDisabled(running);
  if (ImGui::Button("Train")) training_.Start(s, false);
  PublishItemAnchor(s, "learn.train");
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) {
    ImGui::SetTooltip("Train afresh on the labelled clips and their variants (seed %llu)",
                      static_cast<unsigned long long>(training_.options.training.seed));
  }
  ImGui::SameLine();
  ImGui::BeginDisabled(!has_model);
  if (ImGui::Button("Retrain incrementally")) training_.Start(s, true);
  PublishItemAnchor(s, "learn.retrain");
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) {
    ImGui::SetTooltip(
        "Continue from the project's model for %d epochs on the clips\n"
        "labelled now (old and new): the paper's incremental mode",
        training_.options.incremental_epochs);
  }
  ImGui::EndDisabled();
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!running);
  if (ImGui::Button("Cancel")) training_.Cancel();
  PublishItemAnchor(s, "learn.cancel");
  ImGui::EndDisabled();

  DrawSettings();
  const session::TrainingProgress p = training_.Progress();
  char overlay[128] = "";
  if (running) {
    std::snprintf(overlay, sizeof(overlay), "%s  %d/%d  attempt %d  epoch %d", p.network.c_str(),
                  p.network_index + 1, p.network_count, p.attempt, p.epoch);
  } else if (p.finished && !p.error.empty()) {
    std::snprintf(overlay, sizeof(overlay), "failed (see the log)");
  } else if (p.finished && p.cancelled) {
    std::snprintf(overlay, sizeof(overlay), "cancelled");
  } else if (p.finished) {
    std::snprintf(overlay, sizeof(overlay), "done: %zu epochs, last MSE %.2g", p.loss.size(),
                  p.loss.empty() ? 0.0 : p.loss.back());
  }
  ImGui::ProgressBar(static_cast<float>(p.fraction), ImVec2(-1, 0), overlay);
  PublishItemAnchor(s, "learn.progress");
  DrawLossPlot(p, ImVec2(ImGui::GetContentRegionAvail().x, 64));
  if (!p.error.empty()) ImGui::TextColored(kWarn, "%s", p.error.c_str());
}

// The few settings an animator may want to change, named as `kinevo-cli
// train`'s options so the same values there make the same model.
void LearnPanel::DrawSettings() {
  session::ProjectTrainingOptions& o = training_.options;
  ImGui::SameLine();
  if (!ImGui::TreeNode("Settings")) return;
  ImGui::BeginDisabled(training_.Running());
  int seed = static_cast<int>(o.training.seed);
  ImGui::SetNextItemWidth(90);
  if (ImGui::InputInt("Seed (--seed)", &seed) && seed >= 0) {
    o.training.seed = o.training.network.split_seed = static_cast<uint64_t>(seed);
  }
  ImGui::SetNextItemWidth(90);
  if (ImGui::InputInt("Epochs (--epochs)", &o.training.network.max_epochs)) {
    o.training.network.max_epochs = std::clamp(o.training.network.max_epochs, 1, 100000);
  }
  ImGui::SetNextItemWidth(90);
  if (ImGui::InputInt("Hidden units (--hidden)", &o.base.section_hidden_units)) {
    o.base.section_hidden_units = std::clamp(o.base.section_hidden_units, 1, 4096);
  }
  ImGui::SetNextItemWidth(90);
  if (ImGui::InputInt("Retrain epochs", &o.incremental_epochs)) {
    o.incremental_epochs = std::clamp(o.incremental_epochs, 1, 100000);
  }
  ImGui::Checkbox("Augment (variants, mirror)", &o.augment_enabled);
  ImGui::EndDisabled();
  ImGui::TreePop();
}

// ---- The model --------------------------------------------------------------------------

void LearnPanel::DrawModel(EditorState& s) {
  const learn::MotionClassifier* model = training_.Model(s);
  if (model == nullptr) {
    if (!training_.model_error().empty()) {
      ImGui::TextColored(kWarn, "%s", training_.model_error().c_str());
    } else {
      ImGui::TextDisabled("No classifier in this project yet: label clips, then Train.");
    }
    return;
  }
  const learn::ClassifierConfig& config = model->config();
  ImGui::Text("Model: %s, %zu sections, %zu labels", config.character.c_str(),
              config.sections.size(), config.labels.size());
  if (!training_.Running()) PublishItemAnchor(s, "learn.trained");
  if (const learn::ConfusionMatrix* c = training_.Confusion(s)) {
    ImGui::SameLine();
    ImGui::TextColored(c->accuracy() >= 0.9 ? kGood : kWarn, "accuracy %.0f %%",
                       100.0 * c->accuracy());
    if (ImGui::IsItemHovered()) {
      ImGui::SetTooltip(
          "Training accuracy: %d of %d labelled clips and their variants\n"
          "recognised as their label",
          c->correct(), c->total());
    }
    const int n = static_cast<int>(c->labels.size());
    if (ImGui::BeginTable("##confusion", n + 1,
                          ImGuiTableFlags_Borders | ImGuiTableFlags_SizingFixedFit)) {
      ImGui::TableSetupColumn("true \\ predicted");
      for (const std::string& label : c->labels) ImGui::TableSetupColumn(label.c_str());
      ImGui::TableHeadersRow();
      for (int t = 0; t < n; ++t) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(c->labels[static_cast<size_t>(t)].c_str());
        for (int q = 0; q < n; ++q) {
          ImGui::TableNextColumn();
          const int count = c->counts[static_cast<size_t>(t)][static_cast<size_t>(q)];
          if (count > 0) {
            ImGui::TableSetBgColor(ImGuiTableBgTarget_CellBg,
                                   t == q ? IM_COL32(50, 95, 55, 255) : IM_COL32(110, 60, 40, 255));
            ImGui::Text("%d", count);
          } else {
            ImGui::TextDisabled(".");
          }
        }
      }
      ImGui::EndTable();
    }
  }
  ImGui::Spacing();
  DrawClassification(s);
}

// ---- Classification -------------------------------------------------------------------------

void LearnPanel::DrawClassification(EditorState& s) {
  ImGui::BeginDisabled(s.CurrentClip() == nullptr);
  if (ImGui::Button("Classify current clip")) training_.ClassifyCurrentClip(s);
  PublishItemAnchor(s, "learn.classify");
  ImGui::EndDisabled();
  const auto& result = training_.classification();
  const learn::MotionClassifier* model = training_.Model(s);
  if (!result || model == nullptr) return;
  const std::vector<std::string>& labels = model->labels();
  if (result->best < 0 || static_cast<size_t>(result->best) >= labels.size()) return;
  ImGui::SameLine();
  ImGui::Text("%s:", training_.classified_clip().c_str());
  ImGui::SameLine();
  ImGui::TextColored(kGood, "%s (p %.2f)", result->label.c_str(),
                     result->probabilities[static_cast<size_t>(result->best)]);
  PublishItemAnchor(s, "learn.classified:" + result->label);
  // Two sections a row: the section, its label, the label's probability.
  if (ImGui::BeginTable("##sections", 6, ImGuiTableFlags_SizingFixedFit)) {
    int column = 0;
    for (const learn::SectionClassification& section : result->sections) {
      if (section.best < 0 || static_cast<size_t>(section.best) >= labels.size()) continue;
      const double p = section.probabilities[static_cast<size_t>(section.best)];
      if (column++ % 2 == 0) ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextDisabled("%s", ShortName(section.section).c_str());
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(labels[static_cast<size_t>(section.best)].c_str());
      ImGui::TableNextColumn();
      char text[32];
      std::snprintf(text, sizeof(text), "%.2f", p);
      ImGui::ProgressBar(static_cast<float>(p), ImVec2(64, ImGui::GetTextLineHeight()), text);
    }
    ImGui::EndTable();
  }
}

}  // namespace kinevo::ui
