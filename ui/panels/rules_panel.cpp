// The Rules window (see rules_panel.h).
//
// Sections:
//   1. Document sync and the L-system rules' text form
//   2. Life tab
//   3. L-system tab
//   4. Drive tab
//   5. The window
#include "ui/panels/rules_panel.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "imgui.h"
#include "ui/edit/rules_edits.h"
#include "ui/panels/panel.h"

namespace kinevo::ui {

namespace rules = core::rules;

namespace {

// ---------------------------------------------------------------------------
// 1. Document sync and the rules' text form

std::string RulesText(const rules::LSystem& system) {
  std::string text;
  for (const rules::LSystemRule& r : system.rules) {
    text += std::string(1, r.symbol) + "=" + r.successor;
    if (r.weight != 1.0) {
      char w[32];
      std::snprintf(w, sizeof w, " %g", r.weight);
      text += w;
    }
    text += "\n";
  }
  return text;
}

// "X=F[+X]F" or "F=FF 0.5" a line; blank lines skipped.
core::Expected<std::vector<rules::LSystemRule>> ParseRulesText(const std::string& text) {
  std::vector<rules::LSystemRule> out;
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    std::istringstream words(line);
    std::string rule, weight;
    if (!(words >> rule)) continue;
    const size_t eq = rule.find('=');
    if (eq != 1) {
      return core::Status::Error("rules line " + std::to_string(number) +
                                 ": expected SYMBOL=SUCCESSOR, such as F=FF");
    }
    rules::LSystemRule r;
    r.symbol = rule[0];
    r.successor = rule.substr(2);
    if (words >> weight) {
      char* end = nullptr;
      r.weight = std::strtod(weight.c_str(), &end);
      if (end == weight.c_str() || *end != '\0' || !(r.weight > 0.0)) {
        return core::Status::Error("rules line " + std::to_string(number) +
                                   ": the weight must be a number > 0");
      }
    }
    out.push_back(r);
  }
  return out;
}

void Copy(char* out, size_t size, const std::string& text) {
  std::snprintf(out, size, "%s", text.c_str());
}

// Applies `doc` as one undo step; logs and keeps the message on refusal.
void Apply(EditorState& s, const rules::RulesDocument& doc, const std::string& label,
           std::string* message) {
  std::unique_ptr<core::Command> command = SetRulesCommand(s.project, doc, label);
  if (command && s.Execute(std::move(command))) message->clear();
}

void Bake(EditorState& s, const rules::RulesDocument& doc, RuleSystem which, std::string* message) {
  auto command = BakeRulesCommand(s.project, doc, which);
  if (!command.ok()) {
    *message = command.status().message();
    s.LogError("Rules: " + *message);
    return;
  }
  const std::string label = (*command)->Label();
  if (s.Execute(std::move(*command))) {
    message->clear();
    s.Log("Rules: " + label);
  }
}

}  // namespace

// ---------------------------------------------------------------------------
// 2. Life tab

void RulesPanel::DrawLife(EditorState& s) {
  auto current = ProjectRules(s.project);
  if (!current.ok()) {
    ImGui::TextWrapped("%s", current.status().message().c_str());
    return;
  }
  rules::RulesDocument doc = *current;
  rules::LifeSettings& life = doc.life;

  ImGui::SetNextItemWidth(110);
  if (ImGui::InputText("Rule", rule_, sizeof rule_, ImGuiInputTextFlags_EnterReturnsTrue) ||
      ImGui::IsItemDeactivatedAfterEdit()) {
    auto rule = rules::ParseLifeRule(rule_);
    if (!rule.ok()) {
      message_ = rule.status().message();
      s.LogError("Rules: " + message_);
    } else if (*rule != life.rule) {
      life.rule = *rule;
      Apply(s, doc, "Rules: Life rule " + rules::LifeRuleText(*rule), &message_);
    }
  }
  ImGui::SameLine();
  ImGui::TextDisabled("B3/S23 Life, B36/S23 HighLife");
  ImGui::SetNextItemWidth(90);
  ImGui::InputInt("Width", &width_);
  const bool width_done = ImGui::IsItemDeactivatedAfterEdit();
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90);
  ImGui::InputInt("Height", &height_);
  const bool height_done = ImGui::IsItemDeactivatedAfterEdit();
  if (width_done || height_done) {
    width_ = std::clamp(width_, 1, rules::kMaxLifeSide);
    height_ = std::clamp(height_, 1, rules::kMaxLifeSide);
    if (width_ != life.grid.width || height_ != life.grid.height) {
      rules::LifeGrid grid = rules::LifeGrid::Empty(width_, height_, life.grid.toroidal);
      for (int y = 0; y < std::min(height_, life.grid.height); ++y)
        for (int x = 0; x < std::min(width_, life.grid.width); ++x)
          grid.Set(x, y, life.grid.Alive(x, y));
      life.grid = std::move(grid);
      Apply(s, doc, "Rules: Life board " + std::to_string(width_) + " x " + std::to_string(height_),
            &message_);
    }
  }
  ImGui::SameLine();
  bool toroidal = life.grid.toroidal;
  if (ImGui::Checkbox("Wrap edges", &toroidal)) {
    life.grid.toroidal = toroidal;
    Apply(s, doc, toroidal ? "Rules: Life board wraps" : "Rules: Life board bounded", &message_);
  }

  // The board: click a cell to flip it.
  const float avail = std::min(ImGui::GetContentRegionAvail().x, 300.0f);
  const float cell = std::max(4.0f, avail / std::max(life.grid.width, life.grid.height));
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 size(cell * life.grid.width, cell * life.grid.height);
  ImGui::InvisibleButton("rules.board", size);
  ImDrawList* draw = ImGui::GetWindowDrawList();
  draw->AddRectFilled(origin, ImVec2(origin.x + size.x, origin.y + size.y),
                      IM_COL32(28, 30, 34, 255));
  for (int y = 0; y < life.grid.height; ++y) {
    for (int x = 0; x < life.grid.width; ++x) {
      const ImVec2 lo(origin.x + x * cell + 1, origin.y + y * cell + 1);
      const ImVec2 hi(lo.x + cell - 2, lo.y + cell - 2);
      draw->AddRectFilled(
          lo, hi, life.grid.Alive(x, y) ? IM_COL32(120, 210, 120, 255) : IM_COL32(48, 52, 58, 255));
      PublishAnchor(s, "rules.cell:" + std::to_string(x) + "," + std::to_string(y),
                    ImVec2(lo.x + cell * 0.5f - 1, lo.y + cell * 0.5f - 1));
    }
  }
  if (ImGui::IsItemClicked()) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    const int x = static_cast<int>((m.x - origin.x) / cell);
    const int y = static_cast<int>((m.y - origin.y) / cell);
    if (x >= 0 && y >= 0 && x < life.grid.width && y < life.grid.height) {
      life.grid.Set(x, y, !life.grid.Alive(x, y));
      life.generation = 0;
      Apply(s, doc, "Rules: draw cell " + std::to_string(x) + "," + std::to_string(y), &message_);
    }
  }
  ImGui::Text("Generation %d, %d alive of %d", life.generation, life.grid.Population(),
              life.grid.width * life.grid.height);

  if (ImGui::Button("Step")) {
    Apply(s, StepLifeBoard(doc), "Rules: step Life", &message_);
  }
  PublishItemAnchor(s, "rules.step");
  ImGui::SameLine();
  if (ImGui::Button("Seed")) {
    rules::SeedLife(&life.grid, static_cast<uint64_t>(seed_), density_);
    life.generation = 0;
    Apply(s, doc, "Rules: seed Life board " + std::to_string(seed_), &message_);
  }
  PublishItemAnchor(s, "rules.seed");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(80);
  ImGui::InputInt("##seed", &seed_);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(80);
  ImGui::SliderFloat("density", &density_, 0.0f, 1.0f, "%.2f");
  ImGui::SameLine();
  if (ImGui::Button("Clear")) {
    life.grid.cells.assign(life.grid.cells.size(), 0);
    life.generation = 0;
    Apply(s, doc, "Rules: clear Life board", &message_);
  }
  PublishItemAnchor(s, "rules.clear");

  ImGui::SetNextItemWidth(90);
  ImGui::InputInt("Generations to bake", &generations_);
  if (ImGui::IsItemDeactivatedAfterEdit()) {
    generations_ = std::clamp(generations_, 1, rules::kMaxLifeGenerations);
    life.generations = generations_;
    Apply(s, doc, "Rules: bake " + std::to_string(generations_) + " generations", &message_);
  }
  ImGui::SameLine();
  if (ImGui::Button("Bake Life board")) Bake(s, doc, RuleSystem::kLife, &message_);
  PublishItemAnchor(s, "rules.bake_life");
}

// ---------------------------------------------------------------------------
// 3. L-system tab

void RulesPanel::DrawPlant(EditorState& s) {
  auto current = ProjectRules(s.project);
  if (!current.ok()) {
    ImGui::TextWrapped("%s", current.status().message().c_str());
    return;
  }
  rules::RulesDocument doc = *current;
  ImGui::SetNextItemWidth(200);
  ImGui::InputText("Axiom", axiom_, sizeof axiom_);
  ImGui::InputTextMultiline("Rules", rules_, sizeof rules_, ImVec2(300, 52));
  ImGui::SetNextItemWidth(70);
  ImGui::DragFloat("Angle", &angle_, 0.5f, -360.0f, 360.0f, "%.1f");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(70);
  ImGui::DragInt("Iterations", &iterations_, 0.1f, 0, rules::kMaxLSystemIterations);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(70);
  ImGui::DragInt("Seed##plant", &plant_seed_, 0.2f, 0, 1 << 30);
  if (ImGui::Button("Apply")) {
    auto parsed = ParseRulesText(rules_);
    rules::RulesDocument next = doc;
    rules::LSystem& system = next.plant.system;
    system.axiom = axiom_;
    system.angle_degrees = angle_;
    system.iterations = std::clamp(iterations_, 0, rules::kMaxLSystemIterations);
    system.seed = static_cast<uint64_t>(std::max(0, plant_seed_));
    if (!parsed.ok()) {
      message_ = parsed.status().message();
    } else {
      system.rules = *parsed;
      message_ = rules::LSystemProblem(system);
    }
    if (!message_.empty()) {
      s.LogError("Rules: " + message_);
    } else {
      Apply(s, next, "Rules: L-system", &message_);
    }
  }
  PublishItemAnchor(s, "rules.apply_lsystem");
  ImGui::SameLine();
  if (ImGui::Button("Bake plant")) Bake(s, doc, RuleSystem::kPlant, &message_);
  PublishItemAnchor(s, "rules.bake_plant");

  // A preview of the plant as the document holds it.
  auto symbols = rules::Expand(doc.plant.system);
  if (!symbols.ok()) {
    ImGui::TextWrapped("%s", symbols.status().message().c_str());
    return;
  }
  auto segments = rules::DrawPlant(*symbols, doc.plant.system.angle_degrees, 1.0f);
  if (!segments.ok()) {
    ImGui::TextWrapped("%s", segments.status().message().c_str());
    return;
  }
  ImGui::Text("%zu symbols, %zu segments", symbols->size(), segments->size());
  if (segments->empty()) return;
  glm::vec2 lo(0.0f), hi(0.0f);
  for (const rules::PlantSegment& seg : *segments) {
    // The front view (XY): a 3D plant's depth is not drawn.
    lo = glm::min(lo, glm::min(glm::vec2(seg.from), glm::vec2(seg.to)));
    hi = glm::max(hi, glm::max(glm::vec2(seg.from), glm::vec2(seg.to)));
  }
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float box = std::min(ImGui::GetContentRegionAvail().x, 220.0f);
  ImGui::Dummy(ImVec2(box, box));
  const float scale = box / std::max(1e-3f, std::max(hi.x - lo.x, hi.y - lo.y));
  ImDrawList* draw = ImGui::GetWindowDrawList();
  draw->AddRectFilled(origin, ImVec2(origin.x + box, origin.y + box), IM_COL32(28, 30, 34, 255));
  auto at = [&](glm::vec2 p) {
    return ImVec2(origin.x + (p.x - lo.x) * scale, origin.y + box - (p.y - lo.y) * scale);
  };
  for (const rules::PlantSegment& seg : *segments)
    draw->AddLine(at(glm::vec2(seg.from)), at(glm::vec2(seg.to)), IM_COL32(140, 200, 110, 255),
                  1.0f);
}

// ---------------------------------------------------------------------------
// 4. Drive tab

void RulesPanel::DrawDrive(EditorState& s) {
  auto current = ProjectRules(s.project);
  if (!current.ok()) {
    ImGui::TextWrapped("%s", current.status().message().c_str());
    return;
  }
  const rules::RulesDocument& doc = *current;
  ImGui::TextWrapped(
      "Drive a joint of an existing character from a rule system: one key per generation on "
      "the chosen DOF of the clip (offset + scale x signal).");
  int remove = -1;
  for (size_t i = 0; i < doc.bindings.size(); ++i) {
    const rules::RuleBinding& b = doc.bindings[i];
    ImGui::PushID(static_cast<int>(i));
    ImGui::Separator();
    if (b.signal == rules::RuleSignal::kLifeCell) {
      ImGui::Text("%s %d,%d -> %s / %s", rules::RuleSignalName(b.signal), b.cell_x, b.cell_y,
                  b.clip.c_str(), b.dof.c_str());
    } else {
      ImGui::Text("%s -> %s / %s", rules::RuleSignalName(b.signal), b.clip.c_str(), b.dof.c_str());
    }
    ImGui::TextDisabled("  %+.3f + %.3f x signal", b.offset, b.scale);
    ImGui::SameLine();
    if (ImGui::SmallButton("Bake")) {
      auto bake = BakeBindingCommand(s.project, doc, static_cast<int>(i));
      if (!bake.ok()) {
        message_ = bake.status().message();
        s.LogError("Rules: " + message_);
      } else if (s.Execute(std::move(*bake))) {
        message_.clear();
      }
    }
    PublishItemAnchor(s, "rules.drive_bake:" + std::to_string(i));
    ImGui::SameLine();
    if (ImGui::SmallButton("Remove")) remove = static_cast<int>(i);
    PublishItemAnchor(s, "rules.drive_remove:" + std::to_string(i));
    ImGui::PopID();
  }
  if (remove >= 0) {
    rules::RulesDocument next = doc;
    next.bindings.erase(next.bindings.begin() + remove);
    Apply(s, next, "Rules: remove drive " + std::to_string(remove), &message_);
    return;
  }

  ImGui::Separator();
  ImGui::TextDisabled("New binding");
  const std::vector<std::string> signals = {"life_population", "life_cell", "turtle_angle"};
  ImGui::SetNextItemWidth(180);
  NameCombo(s, "signal", "rules.drive_signal", signals, &drive_signal_);
  if (drive_signal_ == "life_cell") {
    ImGui::SetNextItemWidth(120);
    ImGui::InputInt2("cell x, y", drive_cell_);
    drive_cell_[0] = std::clamp(drive_cell_[0], 0, doc.life.grid.width - 1);
    drive_cell_[1] = std::clamp(drive_cell_[1], 0, doc.life.grid.height - 1);
  }
  std::vector<std::string> clips;
  for (const core::Clip& c : s.project.clips)
    if (s.project.SkeletonFor(c) != nullptr) clips.push_back(c.name);
  if (drive_clip_.empty() && s.CurrentClip() != nullptr) drive_clip_ = s.CurrentClip()->name;
  ImGui::SetNextItemWidth(180);
  NameCombo(s, "clip", "rules.drive_clip", clips, &drive_clip_);
  std::vector<std::string> dofs;
  const int clip = s.project.FindClip(drive_clip_);
  if (clip >= 0) {
    if (const core::Skeleton* sk = s.project.SkeletonFor(s.project.clips[clip]))
      for (int d = 0; d < sk->DofCount(); ++d) dofs.push_back(sk->dof(d).name);
  }
  ImGui::SetNextItemWidth(180);
  NameCombo(s, "DOF", "rules.drive_dof", dofs, &drive_dof_);
  ImGui::SetNextItemWidth(120);
  ImGui::DragFloat("scale", &drive_scale_, 0.005f, -10.0f, 10.0f, "%.3f");
  ImGui::SetNextItemWidth(120);
  ImGui::DragFloat("offset", &drive_offset_, 0.01f, -10.0f, 10.0f, "%.3f");
  const bool ready = !drive_clip_.empty() && !drive_dof_.empty() &&
                     doc.bindings.size() < static_cast<size_t>(rules::kMaxRuleBindings);
  ImGui::BeginDisabled(!ready);
  if (ImGui::Button("Add binding")) {
    rules::RuleBinding b;
    for (rules::RuleSignal sig : {rules::RuleSignal::kLifePopulation, rules::RuleSignal::kLifeCell,
                                  rules::RuleSignal::kTurtleAngle})
      if (drive_signal_ == rules::RuleSignalName(sig)) b.signal = sig;
    b.cell_x = drive_cell_[0];
    b.cell_y = drive_cell_[1];
    b.clip = drive_clip_;
    b.dof = drive_dof_;
    b.scale = drive_scale_;
    b.offset = drive_offset_;
    rules::RulesDocument next = doc;
    next.bindings.push_back(b);
    Apply(s, next, "Rules: drive " + b.dof + " by " + drive_signal_, &message_);
  }
  PublishItemAnchor(s, "rules.drive_add");
  ImGui::EndDisabled();
}

// ---------------------------------------------------------------------------
// 5. The window

void RulesPanel::Draw(EditorState& s) {
  if (!s.rules_open) return;
  const auto it = s.project.extensions.find(rules::kRulesExtension);
  const std::string text = it == s.project.extensions.end() ? std::string() : it->second;
  if (!synced_valid_ || text != synced_) {
    // Refill the buffers from what the project holds (first frame, undo).
    auto doc = ProjectRules(s.project);
    if (doc.ok()) {
      Copy(rule_, sizeof rule_, rules::LifeRuleText(doc->life.rule));
      width_ = doc->life.grid.width;
      height_ = doc->life.grid.height;
      generations_ = doc->life.generations;
      Copy(axiom_, sizeof axiom_, doc->plant.system.axiom);
      Copy(rules_, sizeof rules_, RulesText(doc->plant.system));
      angle_ = doc->plant.system.angle_degrees;
      iterations_ = doc->plant.system.iterations;
      plant_seed_ = static_cast<int>(doc->plant.system.seed);
    }
    synced_ = text;
    synced_valid_ = true;
  }
  // Over the inspector, leaving the viewport's middle (where bakes appear)
  // in view; opaque, as the theme's WindowBg is transparent.
  ImGui::SetNextWindowPos(ImVec2(850, 40), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(420, 470), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowBgAlpha(0.98f);
  if (!ImGui::Begin("Rules", &s.rules_open)) {
    ImGui::End();
    return;
  }
  if (ImGui::BeginTabBar("rules.tabs")) {
    const bool life = ImGui::BeginTabItem("Life");
    PublishItemAnchor(s, "rules.tab_life");
    if (life) {
      DrawLife(s);
      ImGui::EndTabItem();
    }
    const bool plant = ImGui::BeginTabItem("L-system");
    PublishItemAnchor(s, "rules.tab_lsystem");
    if (plant) {
      DrawPlant(s);
      ImGui::EndTabItem();
    }
    const bool drive = ImGui::BeginTabItem("Drive");
    PublishItemAnchor(s, "rules.tab_drive");
    if (drive) {
      DrawDrive(s);
      ImGui::EndTabItem();
    }
    ImGui::EndTabBar();
  }
  if (!message_.empty()) {
    ImGui::Separator();
    ImGui::TextColored(ImVec4(1.0f, 0.5f, 0.4f, 1.0f), "%s", message_.c_str());
  }
  ImGui::End();
}

}  // namespace kinevo::ui
