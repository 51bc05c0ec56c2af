#include "ui/panels/evolve/evolve_panel.h"

// Section index: Poll; Draw (the workspace's rectangles, then setup, grid,
// history); the toolbar (Start, Next, Run N, Cancel, Teach, progress);
// the Teach popup; Views.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "imgui.h"
#include "ui/learn/classifier_training.h"
#include "ui/panels/panel.h"

namespace kinevo::ui {
namespace {

constexpr float kToolbarHeight = 34.0f;

}  // namespace

void EvolvePanel::Poll(EditorState& s) {
  ws_ = &s.evolve();
  const auto start = std::chrono::steady_clock::now();
  ws_->Poll(s);
  // What recording the job's generations (undoable commands) costs the UI
  // thread, for the log line when the job ends.
  const float ms =
      std::chrono::duration<float, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (job_was_running_) job_longest_poll_ms_ = std::max(job_longest_poll_ms_, ms);
}

void EvolvePanel::Draw(EditorState& s, float dt) {
  ws_ = &s.evolve();
  const EditorLayout& l = s.layout;
  const float w = ImGui::GetIO().DisplaySize.x;
  // The grid takes the viewport's place, the history the timeline's; the
  // setup panel is a little wider than the inspector and runs the whole
  // height (its clip x DOF table and fitness terms need the room).
  setup_w_ = std::max(l.right_w, std::min(380.0f, w * 0.3f));
  const GridRect bar{l.view_pos.x, l.view_pos.y, std::max(w - l.left_w - setup_w_, 1.0f),
                     kToolbarHeight};
  const GridRect grid{bar.x, bar.y + bar.height, bar.width,
                      std::max(l.view_size.y - bar.height, 1.0f)};
  if (grid_playing_) clock_ += dt;
  const bool running = ws_->Busy();
  if (running) {
    if (!job_was_running_) job_longest_ms_ = job_longest_poll_ms_ = 0.0f;
    job_longest_ms_ = std::max(job_longest_ms_, dt * 1000.0f);
  } else if (job_was_running_) {
    char text[160];
    std::snprintf(text, sizeof(text),
                  "Evolve: generation %d; longest UI frame while it ran %.1f ms (recording "
                  "generations: %.1f ms at most)",
                  ws_->Generation(), job_longest_ms_, job_longest_poll_ms_);
    s.Log(text);
  }
  job_was_running_ = running;
  DrawSetup(s);
  DrawToolbar(s, bar);
  DrawGrid(s, grid);
  DrawHistory(s);
}

void EvolvePanel::DrawToolbar(EditorState& s, const GridRect& bar) {
  BeginPanel("##evolve_toolbar", {bar.x, bar.y}, {bar.width, bar.height},
             ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar);
  const bool busy = ws_->Busy();
  const bool has = ws_->HasSession();
  ImGui::BeginDisabled(busy);
  if (ImGui::Button(has ? "Restart" : "Start")) ws_->Start(s);
  PublishItemAnchor(s, "evolve:start");
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip("A new session from the setup: generation 0 is the Cartesian product");
  }
  ImGui::SameLine();
  ImGui::BeginDisabled(!has);
  if (ImGui::Button("Next generation")) ws_->NextGeneration(s);
  PublishItemAnchor(s, "evolve:next");
  ImGui::SameLine();
  char run[32];
  int& run_n = ws_->setup.run_generations;
  std::snprintf(run, sizeof(run), "Run %d", run_n);
  if (ImGui::Button(run)) ws_->RunGenerations(s, run_n);
  PublishItemAnchor(s, "evolve:run");
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::SetNextItemWidth(40);
  ImGui::InputInt("##run_n", &run_n, 0, 0);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Generations that Run steps");
  PublishItemAnchor(s, "evolve:run_n");
  run_n = std::clamp(run_n, 1, 1000);
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!busy);
  if (ImGui::Button("Cancel")) ws_->Cancel();
  PublishItemAnchor(s, "evolve:cancel");
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(busy || !has || training_ == nullptr);
  if (ImGui::Button("Teach classifier...")) {
    // Proposed afresh on each opening: the setup's must_be class.
    std::snprintf(teach_label_, sizeof(teach_label_), "%s", ws_->DefaultTeachLabel().c_str());
    ImGui::OpenPopup("##teach");
  }
  PublishItemAnchor(s, "evolve:teach");
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) {
    ImGui::SetTooltip(
        "Your top-ranked candidates become clips labelled with a class, and the\n"
        "classifier retrains on them (Zakaria's incremental mode)");
  }
  DrawTeachPopup(s);
  ImGui::SameLine();
  // Pause and scrub: every tile shows the same instant, to compare poses.
  if (ImGui::Button(grid_playing_ ? "Pause" : "Play")) grid_playing_ = !grid_playing_;
  PublishItemAnchor(s, "evolve:play");
  ImGui::SameLine();
  const float duration = ws_->CandidateDuration();
  float t = duration > 0.0f ? std::fmod(clock_, duration) : 0.0f;
  ImGui::SetNextItemWidth(58);  // narrow: the toolbar fits a 1280 px window
  if (ImGui::SliderFloat("##grid_time", &t, 0.0f, std::max(duration, 1e-3f), "%.2f s")) {
    clock_ = t;
    grid_playing_ = false;
  }
  PublishItemAnchor(s, "evolve:time");
  ImGui::SameLine(0.0f, 6.0f);
  const EvolveProgress p = ws_->Progress();
  if (p.running) {
    const float f = p.total > 0 ? static_cast<float>(p.done) / static_cast<float>(p.total) : 0.0f;
    ImGui::ProgressBar(f, ImVec2(std::max(ImGui::GetContentRegionAvail().x - 4.0f, 40.0f), 0),
                       p.what.c_str());
    PublishItemAnchor(s, "evolve:progress");
  } else if (has) {
    char status[64];
    std::snprintf(status, sizeof(status), "Gen %d  ranked %zu/%d", ws_->Generation(),
                  ws_->Ranking().size(), ws_->CandidateCount());
    // A narrow grid (1280 px windows, the Teach button) gets the short form
    // rather than a clipped one; the tooltip has it in full.
    if (ImGui::CalcTextSize(status).x > ImGui::GetContentRegionAvail().x) {
      std::snprintf(status, sizeof(status), "G%d %zu/%d", ws_->Generation(), ws_->Ranking().size(),
                    ws_->CandidateCount());
    }
    ImGui::TextUnformatted(status);
    if (ImGui::IsItemHovered()) {
      ImGui::SetTooltip("Generation %d: %d candidates, %zu ranked by you", ws_->Generation(),
                        ws_->CandidateCount(), ws_->Ranking().size());
    }
    // Scripts wait for a finished job on this anchor (wait_anchor).
    PublishItemAnchor(s, "evolve:ready:" + std::to_string(ws_->Generation()));
    PublishItemAnchor(s, "evolve:ready");
  } else if (!ws_->error().empty()) {
    ImGui::TextColored(ImVec4(1.0f, 0.55f, 0.5f, 1.0f), "%s", ws_->error().c_str());
  } else {
    ImGui::TextDisabled("Set up on the right, then Start");
  }
  ImGui::End();
}

void EvolvePanel::DrawTeachPopup(EditorState& s) {
  if (!ImGui::BeginPopup("##teach")) return;
  ImGui::TextUnformatted("Teach the classifier from your ranking");
  ImGui::TextDisabled("%zu candidates ranked", ws_->Ranking().size());
  ImGui::SetNextItemWidth(140);
  ImGui::InputTextWithHint("##teach_label", "class label", teach_label_, sizeof(teach_label_));
  PublishItemAnchor(s, "evolve.teach.label");
  ImGui::SameLine(0, 2);
  if (ImGui::ArrowButton("##teach_labels", ImGuiDir_Down)) ImGui::OpenPopup("##teach_label_menu");
  PublishItemAnchor(s, "evolve.teach.label_menu");
  ImGui::SameLine();
  ImGui::TextUnformatted("Label");
  if (ImGui::BeginPopup("##teach_label_menu")) {
    for (const std::string& label : ProjectLabels(s.project)) {
      if (ImGui::Selectable(label.c_str(), label == teach_label_)) {
        std::snprintf(teach_label_, sizeof(teach_label_), "%s", label.c_str());
      }
      PublishItemAnchor(s, "evolve.teach.label:" + label);
    }
    ImGui::EndPopup();
  }
  ImGui::SetNextItemWidth(140);
  ImGui::SliderInt("Top k", &teach_k_, 1, 12);
  PublishItemAnchor(s, "evolve.teach.k");
  teach_k_ = std::clamp(teach_k_, 1, 12);
  const bool ready = teach_label_[0] != '\0' && !ws_->Ranking().empty();
  ImGui::BeginDisabled(!ready || training_->Running());
  if (ImGui::Button("Teach and retrain")) {
    const std::string label = teach_label_;
    if (!ws_->Teach(s, teach_k_, label).empty()) {
      training_->SetCharacter(ws_->Character());
      training_->StartAfterTeach(s, label);
      s.learn_panel_open = true;  // the progress and the loss plot show there
    }
    ImGui::CloseCurrentPopup();
  }
  PublishItemAnchor(s, "evolve.teach.confirm");
  ImGui::EndDisabled();
  if (ws_->Ranking().empty()) ImGui::TextDisabled("Rank some candidates first (number keys)");
  ImGui::EndPopup();
}

std::span<const SceneView> EvolvePanel::Views(float fb_scale_x, float fb_scale_y) {
  views_.resize(rects_.size());
  for (size_t i = 0; i < rects_.size(); ++i) {
    const GridRect& r = rects_[i];
    SceneView& v = views_[i];
    v.geometry = &geometry_[i];
    v.rect = {r.x * fb_scale_x, r.y * fb_scale_y, r.width * fb_scale_x, r.height * fb_scale_y};
    const float aspect = r.width / std::max(r.height, 1.0f);
    v.view_proj = camera_.Projection(aspect) * camera_.View();
    v.eye = camera_.Eye();
  }
  return views_;
}

}  // namespace kinevo::ui
