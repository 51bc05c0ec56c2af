#include "ui/panels/blend_panel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/base/unique_name.h"
#include "imgui.h"
#include "ui/panels/panel.h"

namespace kinevo::ui {

namespace blend = core::blend;

namespace {

// The samples' extent on each axis, grown by a tenth so the end points are
// not on the pad's border.
void SpaceBounds(const blend::BlendSpace& space, glm::vec2* lo, glm::vec2* hi) {
  *lo = glm::vec2(1e30f), *hi = glm::vec2(-1e30f);
  for (const blend::BlendSample& b : space.samples)
    *lo = glm::min(*lo, b.at), *hi = glm::max(*hi, b.at);
  for (int k = 0; k < 2; ++k) {
    float pad = 0.1f * ((*hi)[k] - (*lo)[k]);
    if (!(pad > 1e-4f)) pad = 0.5f;
    (*lo)[k] -= pad;
    (*hi)[k] += pad;
  }
}

}  // namespace

void BlendPanel::DrawNew(EditorState& s) {
  const int character = s.selection.character >= 0 ? s.selection.character : 0;
  const auto& chars = s.project.scene.characters;
  if (character >= static_cast<int>(chars.size())) {
    ImGui::TextDisabled("The project has no character.");
    return;
  }
  const std::string& name = chars[character].name;
  ImGui::TextDisabled("New speed space from %s's gaits:", name.c_str());
  std::vector<std::string> picked;
  for (const core::Clip& c : s.project.clips) {
    if (c.character != name || !c.loop) continue;
    bool on = checked_.count(c.name) > 0;
    if (ImGui::Checkbox(c.name.c_str(), &on)) {
      if (on)
        checked_.insert(c.name);
      else
        checked_.erase(c.name);
    }
    PublishItemAnchor(s, "blend.clip:" + c.name);
    ImGui::SameLine();
    if (on) picked.push_back(c.name);
  }
  ImGui::NewLine();
  ImGui::BeginDisabled(picked.empty());
  if (ImGui::Button("New from clips")) {
    std::set<std::string> taken;
    if (auto doc = blend::ProjectBlendDocument(s.project); doc.ok())
      for (const blend::BlendSpace& b : doc->spaces) taken.insert(b.name);
    const std::string space_name =
        core::UniqueName(name + "_locomotion", taken, core::NameNumbering::kUnderscore);
    auto space = blend::MakeSpeedSpace(s.project, space_name, picked);
    if (!space.ok()) {
      s.LogError(space.message());
    } else {
      value_ = space->samples[0].at;
      auto cmd = blend::PutBlendSpaceCommand(s.project, std::move(*space));
      if (!cmd.ok())
        s.LogError(cmd.message());
      else if (s.Execute(std::move(*cmd)))
        space_ = space_name;
    }
  }
  ImGui::EndDisabled();
  PublishItemAnchor(s, "blend.new");
}

void BlendPanel::DrawPad(EditorState& s, const blend::BlendSpace& space) {
  glm::vec2 lo, hi;
  SpaceBounds(space, &lo, &hi);
  const float width = std::max(160.0f, ImGui::GetContentRegionAvail().x);
  const ImVec2 size(width, std::min(220.0f, width * 0.6f));
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("blend.pad", size);
  PublishItemAnchor(s, "blend.pad");
  auto to_screen = [&](glm::vec2 p) {
    const glm::vec2 u = (p - lo) / (hi - lo);
    return ImVec2(origin.x + u.x * size.x, origin.y + (1.0f - u.y) * size.y);
  };
  if (ImGui::IsItemActive()) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    glm::vec2 u((m.x - origin.x) / size.x, 1.0f - (m.y - origin.y) / size.y);
    u = glm::clamp(u, glm::vec2(0.0f), glm::vec2(1.0f));
    value_ = lo + u * (hi - lo);
  }
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(origin, ImVec2(origin.x + size.x, origin.y + size.y),
                    IM_COL32(30, 32, 38, 255));
  dl->AddRect(origin, ImVec2(origin.x + size.x, origin.y + size.y), IM_COL32(90, 90, 100, 255));
  const std::vector<float>& w = mix_.weights;
  for (size_t i = 0; i < space.samples.size(); ++i) {
    const ImVec2 p = to_screen(space.samples[i].at);
    const float weight = i < w.size() ? w[i] : 0.0f;
    dl->AddCircleFilled(p, 4.0f + 6.0f * weight, IM_COL32(120, 170, 255, 255));
    dl->AddText(ImVec2(p.x + 8, p.y - 8), IM_COL32(220, 220, 230, 255),
                space.samples[i].clip.c_str());
  }
  const ImVec2 dot = to_screen(value_);
  for (size_t i = 0; i < space.samples.size() && i < w.size(); ++i)
    if (w[i] > 0.0f)
      dl->AddLine(dot, to_screen(space.samples[i].at), IM_COL32(255, 200, 80, int(60 + 195 * w[i])),
                  1.0f + 3.0f * w[i]);
  dl->AddCircleFilled(dot, 6.0f, IM_COL32(255, 200, 80, 255));
  dl->AddText(ImVec2(origin.x + 4, origin.y + size.y - 18), IM_COL32(160, 160, 170, 255),
              space.axis_x.c_str());
  dl->AddText(ImVec2(origin.x + 4, origin.y + 2), IM_COL32(160, 160, 170, 255),
              space.axis_y.c_str());
}

void BlendPanel::Preview(EditorState& s) {
  s.blend_preview.clear();
  if (!preview_ || !evaluator_ || mix_.weights.empty()) return;
  const int c = s.project.scene.FindCharacter(evaluator_->space().character);
  if (c < 0 || mix_.period <= 0.0f) return;
  const float u = std::fmod(std::max(0.0f, s.time), mix_.period) / mix_.period;
  std::vector<float> q(evaluator_->skeleton().DofCount());
  evaluator_->PoseAt(mix_, u, q);
  // Only the DOFs the space's clips animate: the rest show what plays.
  const core::Skeleton& sk = s.project.scene.characters[c].skeleton;
  if (sk.DofCount() != static_cast<int>(q.size())) return;
  for (int d : evaluator_->animated_dofs()) s.blend_preview[{c, d}] = q[d];
}

void BlendPanel::Draw(EditorState& s) {
  if (!s.blend_open) {
    s.blend_preview.clear();
    return;
  }
  // Opaque, at the viewport's top right, narrow enough to leave the
  // character it previews (framed in the middle) in view.
  const EditorLayout& l = s.layout;
  ImGui::SetNextWindowPos(ImVec2(l.view_pos.x + l.view_size.x - 348, l.view_pos.y + 34),
                          ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(340, 280), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowBgAlpha(0.94f);
  if (!ImGui::Begin("Blend spaces", &s.blend_open)) {
    ImGui::End();
    s.blend_preview.clear();
    return;
  }
  auto doc = blend::ProjectBlendDocument(s.project, s.project.name);
  if (!doc.ok()) {
    ImGui::TextWrapped("%s", doc.message().c_str());
    s.blend_preview.clear();
    ImGui::End();
    return;
  }
  DrawNew(s);
  ImGui::Separator();
  if (doc->spaces.empty()) {
    ImGui::TextDisabled("No blend space yet: tick two gaits above and press New from clips.");
    s.blend_preview.clear();
    ImGui::End();
    return;
  }
  std::vector<std::string> names;
  for (const blend::BlendSpace& b : doc->spaces) names.push_back(b.name);
  if (doc->Find(space_) < 0) space_ = names[0];
  NameCombo(s, "space", "blend.space", names, &space_);
  const blend::BlendSpace& space = doc->spaces[doc->Find(space_)];
  if (!evaluator_ || built_revision_ != s.undo.revision() || built_space_ != space_ ||
      !(evaluator_->space() == space)) {
    auto e = blend::BlendEvaluator::Build(s.project, space);
    built_revision_ = s.undo.revision();
    built_space_ = space_;
    mixed_at_ = glm::vec2(1e30f);
    if (e.ok()) {
      evaluator_ = std::make_unique<blend::BlendEvaluator>(std::move(*e));
      error_.clear();
    } else {
      evaluator_.reset();
      error_ = e.message();
    }
  }
  if (!evaluator_) {
    ImGui::TextWrapped("%s", error_.c_str());
    s.blend_preview.clear();
    ImGui::End();
    return;
  }
  glm::vec2 lo, hi;
  SpaceBounds(space, &lo, &hi);
  if (space.dimensions == 1) {
    float x_lo = 1e30f, x_hi = -1e30f;
    for (const blend::BlendSample& b : space.samples)
      x_lo = std::min(x_lo, b.at.x), x_hi = std::max(x_hi, b.at.x);
    ImGui::SetNextItemWidth(-90);
    ImGui::SliderFloat("##blend.slider", &value_.x, x_lo, std::max(x_hi, x_lo + 1e-3f), "%.3f");
    PublishItemAnchor(s, "blend.slider");
  } else {
    DrawPad(s, space);
  }
  ImGui::SetNextItemWidth(90);
  ImGui::InputFloat(space.axis_x.c_str(), &value_.x, 0.0f, 0.0f, "%.3f");
  PublishItemAnchor(s, "blend.value");
  if (space.dimensions == 2) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(90);
    ImGui::InputFloat(space.axis_y.c_str(), &value_.y, 0.0f, 0.0f, "%.3f");
    PublishItemAnchor(s, "blend.value_y");
  }
  value_ = glm::clamp(value_, glm::vec2(-core::blend::kMaxParameter),
                      glm::vec2(core::blend::kMaxParameter));
  if (value_ != mixed_at_) {
    mix_ = evaluator_->MixAt(value_);
    mixed_at_ = value_;
  }
  ImGui::Text("mix: %.3f s cycle, %.3f m/s", mix_.period, mix_.speed);
  for (size_t i = 0; i < space.samples.size(); ++i) {
    const float w = i < mix_.weights.size() ? mix_.weights[i] : 0.0f;
    char label[64];
    std::snprintf(label, sizeof label, "%.2f", w);
    ImGui::ProgressBar(w, ImVec2(70, 0), label);
    ImGui::SameLine();
    const blend::SourceCycle& src = evaluator_->sources()[i];
    if (src.gait)
      ImGui::Text("%s: %.2f s cycle, %.2f m/s", space.samples[i].clip.c_str(), src.period,
                  src.speed);
    else
      ImGui::Text("%s at %.3f", space.samples[i].clip.c_str(), space.samples[i].at.x);
  }
  ImGui::Checkbox("Preview on the character", &preview_);
  PublishItemAnchor(s, "blend.preview");
  ImGui::SameLine();
  if (ImGui::Button("Bake")) {
    char name[96];
    std::snprintf(name, sizeof name, "%s_%.2f", space.name.c_str(), value_.x);
    auto cmd = blend::BakeBlendCommand(s.project, space.name, value_, name);
    if (!cmd.ok()) {
      s.LogError(cmd.message());
    } else if (s.Execute(std::move(*cmd))) {
      // The new clip (the last) becomes the current one, so it plays and
      // edits at once.
      const std::string baked = s.project.clips.back().name;
      s.SelectClipByName(baked);
      s.Log("Blend: baked '" + baked + "'");
    }
  }
  PublishItemAnchor(s, "blend.bake");
  Preview(s);
  ImGui::End();
}

}  // namespace kinevo::ui
