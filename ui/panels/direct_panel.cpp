#include "ui/panels/direct_panel.h"

// Section index: Poll (a finished solve); Draw (the solve button, the
// tools, the selection's fields, the characters, the decisions).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "imgui.h"
#include "ui/direct/direct_tool.h"
#include "ui/panels/panel.h"

namespace kinevo::ui {

namespace cd = core::direct;

namespace {

ImU32 U32(const glm::vec4& c) {
  return ImGui::ColorConvertFloat4ToU32(ImVec4(c.r, c.g, c.b, c.a));
}

double NowMs() {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

void DirectPanel::Poll(EditorState& s) {
  if (!snapshot_ || !job_.Finished()) return;
  auto result = std::move(result_);
  snapshot_.reset();
  solve_ms_ = NowMs() - solve_started_;
  if (!result->ok()) {
    report_ = result->message();
    s.LogError("Direct: " + report_);
    return;
  }
  if (s.undo.revision() != revision_) {
    s.Log("Direct: the project changed while solving; press Solve again");
    return;
  }
  auto scene = cd::ReadDirectScene(s.project.extensions.at(cd::kExtensionName), "direct");
  report_ = scene.ok() ? (*result)->report.Text(*scene) : std::string();
  // What the system decided, for the mode strip and the collision circles.
  auto solved = std::make_shared<DirectSolved>();
  solved->document = solving_document_;
  solved->plan = std::move((*result)->plan);
  solved->report = (*result)->report;
  for (const auto& frames : (*result)->bodies) {
    float top = 0.0f;
    if (!frames.empty())
      for (const glm::vec3& j : frames.front().joints) top = std::max(top, j.y);
    solved->heights.push_back(top > 0.5f ? top : 1.75f);
  }
  s.direct_tool().solved = std::move(solved);
  last_fitted_ = (*result)->fitted;
  last_reused_ = (*result)->reused;
  const size_t n = (*result)->clips.size();
  if (s.Execute(cd::SolveCommand(std::move((*result)->clips))))
    s.Log("Direct: solved " + std::to_string(n) + " characters (" + std::to_string(last_fitted_) +
          " fitted, " + std::to_string(last_reused_) + " unchanged)");
}

bool DirectPanel::Field(const char* label, const std::string& id, float value, float speed,
                        float lo, float hi, const char* format, float* out) {
  float v = editing_ == id ? editing_value_ : value;
  if (ImGui::DragFloat(label, &v, speed, lo, hi, format, ImGuiSliderFlags_AlwaysClamp)) {
    editing_ = id;
    editing_value_ = v;
  }
  if (ImGui::IsItemDeactivatedAfterEdit() && editing_ == id) {
    editing_.clear();
    *out = editing_value_;
    return true;
  }
  return false;
}

void DirectPanel::DrawTools(EditorState& s, const cd::DirectScene& scene) {
  DirectTool& tool = s.direct_tool();
  if (!tool.active) {
    if (ImGui::SmallButton("Use the Direct tool")) tool.activate_requested = true;
    ImGui::SameLine();
    ImGui::TextDisabled("(viewport toolbar: Direct)");
  }
  ImGui::TextUnformatted("A click on the ground:");
  ImGui::SameLine();
  auto mode_button = [&](const char* label, DirectEditMode m, const char* anchor) {
    if (ImGui::RadioButton(label, tool.mode == m)) tool.mode = m;
    PublishItemAnchor(s, anchor);
    ImGui::SameLine();
  };
  ImGui::NewLine();
  mode_button("adds a path point", DirectEditMode::kPath, "direct.mode:path");
  ImGui::NewLine();
  mode_button("places a", DirectEditMode::kProp, "direct.mode:prop");
  ImGui::SetNextItemWidth(90);
  const char* kinds[] = {"barrier", "door", "tunnel", "trap", "bridge"};
  int kind = static_cast<int>(tool.new_prop);
  if (ImGui::Combo("##prop_kind", &kind, kinds, 5)) {
    tool.new_prop = static_cast<cd::PropKind>(kind);
    tool.mode = DirectEditMode::kProp;
  }
  ImGui::NewLine();
  mode_button("places a handshake", DirectEditMode::kHandshake, "direct.mode:handshake");
  ImGui::NewLine();
  if (ImGui::Button("Plan path")) {
    tool.mode = DirectEditMode::kPlan;
    s.Log("Direct: click the goal on the ground; A* plans from the path's start around the props");
  }
  PublishItemAnchor(s, "direct.plan");
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip(
        "A* on an 8-connected grid of 0.20 m cells, barriers and traps blocked\n"
        "(grown by 0.30 m, the character's radius), smoothed to a few points.\n"
        "Doors, tunnels and bridges are openings the path goes through.");
  }
  ImGui::SameLine();
  if (tool.mode == DirectEditMode::kPlan) {
    ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1.0f), "click the goal in the viewport");
  } else if (tool.mode == DirectEditMode::kHandshake) {
    ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1.0f), "click where %s and %s meet",
                       tool.handshake_a.c_str(), tool.handshake_b.c_str());
  } else {
    const int c = s.selection.character;
    ImGui::TextDisabled("drawing: %s",
                        c >= 0 && c < static_cast<int>(s.project.scene.characters.size())
                            ? s.project.scene.characters[c].name.c_str()
                            : "(select a character)");
  }
  (void)scene;
}

void DirectPanel::DrawSelected(EditorState& s, const cd::DirectScene& scene) {
  DirectTool& tool = s.direct_tool();
  const DirectPick sel = tool.selected;
  if (sel.kind == DirectPick::Kind::kPoint && sel.character >= 0 &&
      sel.character < static_cast<int>(scene.characters.size())) {
    const cd::DirectedCharacter& ch = scene.characters[static_cast<size_t>(sel.character)];
    if (sel.index < 0 || sel.index >= static_cast<int>(ch.path.size())) return;
    const cd::PathPoint& p = ch.path[static_cast<size_t>(sel.index)];
    ImGui::Text("%s, point %d at (%.2f, %.2f)", ch.character.c_str(), sel.index, p.xz.x, p.xz.y);
    ImGui::SetNextItemWidth(120);
    float v;
    if (Field("time (s, -1 = at its speed)", "time", p.time, 0.05f, -1.0f, 600.0f, "%.2f", &v))
      tool.SetPointTime(s, sel.character, sel.index, v < 0.0f ? -1.0f : v);
    ImGui::SetNextItemWidth(120);
    if (Field("speed (m/s)", "speed", ch.speed, 0.01f, 0.1f, 10.0f, "%.2f", &v))
      tool.SetSpeed(s, sel.character, v);
    ImGui::SameLine();
    if (ImGui::SmallButton("Delete point")) tool.DeleteSelected(s);
  } else if (sel.kind == DirectPick::Kind::kProp && sel.index >= 0 &&
             sel.index < static_cast<int>(scene.props.size())) {
    const cd::DirectProp& p = scene.props[static_cast<size_t>(sel.index)];
    ImGui::Text("%s %s at (%.2f, %.2f)", cd::PropKindName(p.kind), p.name.c_str(), p.xz.x, p.xz.y);
    float w = p.width, d = p.depth, h = p.height, yaw = p.yaw * 57.29578f, v;
    bool edit = false;
    ImGui::SetNextItemWidth(80);
    if (Field("width##prop", "w", p.width, 0.01f, 0.05f, 50.0f, "%.2f m", &v)) w = v, edit = true;
    ImGui::SameLine();
    ImGui::SetNextItemWidth(80);
    if (Field("depth##prop", "d", p.depth, 0.01f, 0.05f, 50.0f, "%.2f m", &v)) d = v, edit = true;
    ImGui::SameLine();
    ImGui::SetNextItemWidth(80);
    if (Field("height##prop", "h", p.height, 0.01f, 0.0f, 10.0f, "%.2f m", &v)) h = v, edit = true;
    ImGui::SameLine();
    ImGui::SetNextItemWidth(70);
    if (Field("yaw##prop", "yaw", yaw, 1.0f, -180.0f, 180.0f, "%.0f°", &v)) yaw = v, edit = true;
    if (edit) tool.SetPropSize(s, sel.index, w, d, h, yaw / 57.29578f);
    ImGui::SameLine();
    if (ImGui::SmallButton("Delete prop")) tool.DeleteSelected(s);
  } else if (sel.kind == DirectPick::Kind::kHandshake && sel.index >= 0 &&
             sel.index < static_cast<int>(scene.collaborations.size())) {
    cd::Collaboration h = scene.collaborations[static_cast<size_t>(sel.index)];
    ImGui::Text("%s and %s shake hands at (%.2f, %.2f)", h.a.c_str(), h.b.c_str(), h.xz.x, h.xz.y);
    float v;
    ImGui::SetNextItemWidth(80);
    if (Field("for (s)##hs", "hs_duration", h.duration, 0.05f, 0.1f, 60.0f, "%.2f", &v)) {
      h.duration = v;
      tool.SetHandshake(s, sel.index, h);
    }
    ImGui::SameLine();
    if (ImGui::SmallButton("Delete handshake")) tool.DeleteSelected(s);
  } else {
    ImGui::TextDisabled(
        "Click a point, a prop or a handshake in the viewport to edit it; Delete removes it.");
  }
}

void DirectPanel::DrawDecisions(EditorState& s, const cd::DirectScene& scene) {
  const DirectTool& tool = s.direct_tool();
  if (!tool.solved) return;
  const DirectSolved& sv = *tool.solved;
  auto it = s.project.extensions.find(cd::kExtensionName);
  const bool current = it != s.project.extensions.end() && it->second == sv.document;
  ImGui::Separator();
  ImGui::TextDisabled("What the system decided%s",
                      current ? "" : " (paths changed since: Solve again)");
  // The legend.
  for (int m = 0; m < cd::kModeCount; ++m) {
    const cd::Mode mode = static_cast<cd::Mode>(m);
    ImGui::ColorButton(cd::ModeName(mode),
                       ImVec4(ModeColor(mode).r, ModeColor(mode).g, ModeColor(mode).b, 1.0f),
                       ImGuiColorEditFlags_NoTooltip, ImVec2(10, 10));
    ImGui::SameLine(0, 3);
    ImGui::TextUnformatted(cd::ModeName(mode));
    if (m + 1 < cd::kModeCount) ImGui::SameLine();
  }
  const float duration = std::max(sv.report.duration, 0.1f);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float label_w = 60.0f;
  for (const cd::CharacterReport& c : sv.report.characters) {
    ImGui::TextUnformatted(c.character.c_str());
    ImGui::SameLine(label_w);
    const ImVec2 at = ImGui::GetCursorScreenPos();
    const float w = std::max(ImGui::GetContentRegionAvail().x, 50.0f), h = 14.0f;
    ImGui::InvisibleButton(("strip_" + c.character).c_str(), ImVec2(w, h));
    const bool hovered = ImGui::IsItemHovered();
    const float mx = ImGui::GetIO().MousePos.x;
    dl->AddRectFilled(at, ImVec2(at.x + w, at.y + h), IM_COL32(40, 40, 44, 255));
    for (const cd::ModeSpan& m : c.modes) {
      const float x0 = at.x + w * m.t0 / duration,
                  x1 = at.x + w * std::max(m.t1, m.t0 + 0.03f) / duration;
      dl->AddRectFilled(ImVec2(x0, at.y), ImVec2(x1, at.y + h), U32(ModeColor(m.mode)));
      if (hovered && mx >= x0 && mx < x1) {
        ImGui::SetTooltip("%s %.1f-%.1f s (%.1f-%.1f m along the path)\ntriggered by: %s",
                          cd::ModeName(m.mode), m.t0, m.t1, m.s0, m.s1, cd::InputName(m.cause));
      }
    }
    // Each collision this character was in, as a red tick at its time.
    for (const cd::CollisionEvent& e : sv.report.collisions) {
      const bool mine = (e.a >= 0 && e.a < static_cast<int>(scene.characters.size()) &&
                         scene.characters[static_cast<size_t>(e.a)].character == c.character) ||
                        (e.b >= 0 && e.b < static_cast<int>(scene.characters.size()) &&
                         scene.characters[static_cast<size_t>(e.b)].character == c.character);
      if (!mine) continue;
      const float x = at.x + w * e.predicted / duration;
      dl->AddLine(ImVec2(x, at.y - 2), ImVec2(x, at.y + h + 2), IM_COL32(255, 70, 60, 255), 2.0f);
    }
  }
  // The modes that are not plain walking, with what triggered them.
  if (ImGui::TreeNode("direct.causes", "Why (%zu characters)", sv.report.characters.size())) {
    for (const cd::CharacterReport& c : sv.report.characters)
      for (const cd::ModeSpan& m : c.modes)
        if (m.mode != cd::Mode::kWalk)
          ImGui::BulletText("%s %s at %.1f-%.1f s: %s", c.character.c_str(), cd::ModeName(m.mode),
                            m.t0, m.t1, cd::InputName(m.cause));
    ImGui::TreePop();
  }
  ImGui::Text("Collisions predicted: %zu (red circles in the viewport)",
              sv.report.collisions.size());
  for (const cd::CollisionEvent& e : sv.report.collisions) {
    auto name = [&](int k) {
      return k >= 0 && k < static_cast<int>(scene.characters.size())
                 ? scene.characters[static_cast<size_t>(k)].character.c_str()
                 : "?";
    };
    const bool aside = e.strategy != e.requested;
    ImGui::BulletText("%s and %s at %.1f s near (%.1f, %.1f): %s yielded by %s%s", name(e.a),
                      name(e.b), e.predicted, e.where.x, e.where.y, name(e.yielder),
                      cd::AvoidanceName(e.strategy),
                      aside ? " (its own strategy could not clear it)" : "");
  }
}

void DirectPanel::DrawHandshakes(EditorState& s, const cd::DirectScene& scene) {
  DirectTool& tool = s.direct_tool();
  const int n = static_cast<int>(scene.characters.size());
  // The pair the next "places a handshake" click uses: the first two
  // directed characters until the animator picks others.
  if (n >= 2) {
    if (scene.FindCharacter(tool.handshake_a) < 0) tool.handshake_a = scene.characters[0].character;
    if (scene.FindCharacter(tool.handshake_b) < 0 || tool.handshake_b == tool.handshake_a)
      tool.handshake_b =
          scene.characters[tool.handshake_a == scene.characters[1].character ? 0 : 1].character;
  }
  if (!ImGui::TreeNodeEx("direct.handshakes", ImGuiTreeNodeFlags_DefaultOpen, "Handshakes (%zu)",
                         scene.collaborations.size()))
    return;
  auto pick = [&](const char* id, std::string* name) {
    ImGui::SetNextItemWidth(70);
    const bool open = ImGui::BeginCombo(id, name->c_str());
    PublishItemAnchor(s, std::string("direct.") + (id + 2));
    if (open) {
      for (const cd::DirectedCharacter& c : scene.characters) {
        if (ImGui::Selectable(c.character.c_str(), c.character == *name)) {
          *name = c.character;
          tool.mode = DirectEditMode::kHandshake;
        }
        PublishItemAnchor(s, "direct.hs_pick:" + c.character);
      }
      ImGui::EndCombo();
    }
  };
  if (n < 2) {
    ImGui::TextDisabled("a handshake needs two directed characters");
  } else {
    ImGui::TextUnformatted("new:");
    ImGui::SameLine();
    pick("##hs_a", &tool.handshake_a);  // anchors direct.hs_a, direct.hs_pick:NAME
    ImGui::SameLine();
    ImGui::TextUnformatted("+");
    ImGui::SameLine();
    pick("##hs_b", &tool.handshake_b);
    ImGui::SameLine();
    ImGui::TextDisabled("then click the ground");
  }
  for (size_t i = 0; i < scene.collaborations.size(); ++i) {
    const cd::Collaboration& h = scene.collaborations[i];
    char label[160];
    std::snprintf(label, sizeof(label), "%s + %s at (%.1f, %.1f), %.1f s##hs%zu", h.a.c_str(),
                  h.b.c_str(), h.xz.x, h.xz.y, h.duration, i);
    const bool sel = tool.selected.kind == DirectPick::Kind::kHandshake &&
                     tool.selected.index == static_cast<int>(i);
    if (ImGui::Selectable(label, sel))
      tool.selected = {DirectPick::Kind::kHandshake, -1, static_cast<int>(i)};
    PublishItemAnchor(s, "direct.handshake:" + std::to_string(i));
  }
  ImGui::TreePop();
}

void DirectPanel::DrawTable(EditorState& s, const cd::DirectScene& scene) {
  if (!table_open_) return;
  DirectTool& tool = s.direct_tool();
  const EditorLayout& l = s.layout;
  // Over the timeline, at the bottom, so the viewport's paths and mode
  // strips stay in view while the animator edits the table.
  const float h = 272.0f;
  ImGui::SetNextWindowPos(
      ImVec2(l.view_pos.x + 4.0f, std::max(l.view_pos.y, ImGui::GetIO().DisplaySize.y - h - 22.0f)),
      ImGuiCond_Appearing);
  ImGui::SetNextWindowSize(ImVec2(std::min(l.view_size.x - 8.0f, 740.0f), h), ImGuiCond_Appearing);
  ImGui::SetNextWindowBgAlpha(1.0f);  // the timeline under it would show through
  if (!ImGui::Begin("Direct: mode table", &table_open_)) {
    ImGui::End();
    return;
  }
  ImGui::TextWrapped(
      "Row: the mode a character is in; column: what it perceives, in precedence from the left "
      "(busy = resource_busy, p.away = partner_away, low = low_opening). Each cell is the mode "
      "it changes to; highlighted cells differ from the paper's figure 2.");
  const ImU32 kOverride = IM_COL32(190, 110, 20, 255);
  const int columns = 2 + cd::kInputCount;
  ImGui::PushStyleVar(ImGuiStyleVar_FramePadding, ImVec2(4.0f, 1.0f));
  ImGui::PushStyleVar(ImGuiStyleVar_CellPadding, ImVec2(3.0f, 1.0f));
  if (ImGui::BeginTable(
          "direct.table", columns,
          ImGuiTableFlags_Borders | ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_RowBg)) {
    // Short headers so the grid fits a 1280-pixel window; the legend below
    // and each cell's tooltip give the full names.
    const char* kShort[cd::kInputCount] = {"busy", "partner", "p.away", "barrier", "trap",
                                           "low",  "meet",    "fast",   "clear"};
    ImGui::TableSetupColumn("mode \\ input");
    for (int i = 0; i < cd::kInputCount; ++i) ImGui::TableSetupColumn(kShort[i]);
    ImGui::TableSetupColumn("hold (s)");
    ImGui::TableHeadersRow();
    const cd::ModeTable def = cd::ModeTable::Default();
    for (int q = 0; q < cd::kModeCount; ++q) {
      const cd::Mode from = static_cast<cd::Mode>(q);
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      const glm::vec4 c = ModeColor(from);
      ImGui::TextColored(ImVec4(c.r, c.g, c.b, 1.0f), "%s", cd::ModeName(from));
      for (int i = 0; i < cd::kInputCount; ++i) {
        const cd::Input input = static_cast<cd::Input>(i);
        ImGui::TableNextColumn();
        const cd::Mode to = scene.table.Next(from, input);
        if (scene.table.Overridden(from, input))
          ImGui::TableSetBgColor(ImGuiTableBgTarget_CellBg, kOverride);
        ImGui::PushID(q * 16 + i);
        ImGui::SetNextItemWidth(56);
        const std::string anchor =
            std::string("direct.cell:") + cd::ModeName(from) + ":" + cd::InputName(input);
        const bool open =
            ImGui::BeginCombo("##cell", cd::ModeName(to), ImGuiComboFlags_NoArrowButton);
        PublishItemAnchor(s, anchor);
        if (ImGui::IsItemHovered() && !open) {
          ImGui::SetTooltip("%s, seeing %s -> %s%s (paper: %s)", cd::ModeName(from),
                            cd::InputName(input), cd::ModeName(to),
                            scene.table.hold[static_cast<int>(to)] > 0.0f ? ", held" : "",
                            cd::ModeName(def.Next(from, input)));
        }
        if (open) {
          for (int m = 0; m < cd::kModeCount; ++m) {
            const cd::Mode option = static_cast<cd::Mode>(m);
            const char* why = cd::ModeTable::Refusal(from, input, option);
            if (ImGui::Selectable(cd::ModeName(option), option == to,
                                  why != nullptr ? ImGuiSelectableFlags_Disabled : 0)) {
              table_message_.clear();
              tool.SetTableEntry(s, from, input, option);
            }
            PublishItemAnchor(s, std::string("direct.option:") + cd::ModeName(option));
            if (why != nullptr && ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) {
              ImGui::SetTooltip("refused: %s", why);
              table_message_ = std::string(cd::ModeName(option)) + " refused: " + why;
            }
          }
          ImGui::EndCombo();
        }
        ImGui::PopID();
      }
      ImGui::TableNextColumn();
      if (scene.table.hold[q] != def.hold[q])
        ImGui::TableSetBgColor(ImGuiTableBgTarget_CellBg, kOverride);
      ImGui::SetNextItemWidth(44);
      float v;
      if (Field(("##hold" + std::to_string(q)).c_str(), "hold" + std::to_string(q),
                scene.table.hold[q], 0.02f, 0.0f, cd::ModeTable::kMaxHold, "%.2f", &v))
        tool.SetHold(s, from, v);
    }
    ImGui::EndTable();
  }
  ImGui::PopStyleVar(2);
  int overridden = 0;
  for (int q = 0; q < cd::kModeCount; ++q)
    for (int i = 0; i < cd::kInputCount; ++i)
      overridden += scene.table.Overridden(static_cast<cd::Mode>(q), static_cast<cd::Input>(i));
  if (ImGui::Button("Reset to the paper's figure 2")) tool.ResetTable(s);
  PublishItemAnchor(s, "direct.table_reset");
  ImGui::SameLine();
  ImGui::TextDisabled(
      "%d entries overridden. A hold keeps a mode that long against inputs of "
      "equal or lower precedence.",
      overridden);
  if (!table_message_.empty())
    ImGui::TextColored(ImVec4(1.0f, 0.6f, 0.4f, 1.0f), "%s", table_message_.c_str());
  ImGui::End();
}

void DirectPanel::Draw(EditorState& s) {
  Poll(s);
  if (!s.direct_open) return;
  // In the inspector's place (the editor skips the inspector while this is
  // open), so the ground the animator draws on stays in view.
  const EditorLayout& l = s.layout;
  ImGui::SetNextWindowPos(ImVec2(l.view_pos.x + l.view_size.x, l.view_pos.y), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(l.right_w, l.view_size.y), ImGuiCond_Always);
  if (!ImGui::Begin("Direct", &s.direct_open)) {
    ImGui::End();
    return;
  }
  std::string error;
  auto scene = s.direct_tool().Shown(s, &error);
  if (!scene) {
    ImGui::TextWrapped("%s", error.c_str());
    ImGui::End();
    return;
  }
  DrawTools(s, *scene);
  ImGui::Separator();
  DrawSelected(s, *scene);
  ImGui::Separator();
  if (scene->characters.empty()) {
    ImGui::TextWrapped(
        "Nothing is directed yet: select a character, turn on the Direct tool and click the "
        "ground twice to give it a path (docs/DIRECTING.md; assets/direct/figure6.kinevo has "
        "four).");
    ImGui::End();
    return;
  }
  if (snapshot_) {
    ImGui::TextDisabled("Solving...");
  } else {
    if (ImGui::Button("Solve")) {
      snapshot_ = std::make_unique<core::Project>(s.project);
      solving_document_ = s.project.extensions.at(cd::kExtensionName);
      revision_ = s.undo.revision();
      solve_started_ = NowMs();
      result_.reset();
      core::Project* snapshot = snapshot_.get();
      auto* out = &result_;
      cd::SolveCache* cache = cache_.get();
      job_.Start([snapshot, out, cache](const std::atomic<bool>&) {
        *out = std::make_unique<core::Expected<cd::SolveResult>>(
            cd::SolveProject(*snapshot, {}, "project", cache));
      });
    }
    PublishItemAnchor(s, "direct.solve");
    if (solve_ms_ >= 0.0) {
      ImGui::SameLine();
      if (last_fitted_ >= 0)
        ImGui::TextDisabled("last solve %.0f ms: %d fitted, %d unchanged", solve_ms_, last_fitted_,
                            last_reused_);
      else
        ImGui::TextDisabled("last solve %.0f ms", solve_ms_);
    }
  }
  ImGui::Separator();
  if (ImGui::BeginTable("direct.characters", 3,
                        ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV)) {
    ImGui::TableSetupColumn("who", ImGuiTableColumnFlags_WidthFixed, 44.0f);
    ImGui::TableSetupColumn("path", ImGuiTableColumnFlags_WidthFixed, 88.0f);
    ImGui::TableSetupColumn("avoids by, prio", ImGuiTableColumnFlags_WidthStretch);
    ImGui::TableHeadersRow();
    for (const cd::DirectedCharacter& c : scene->characters) {
      const cd::GroundPath path(c.path);
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      const int sc = [&] {
        for (size_t k = 0; k < s.project.scene.characters.size(); ++k)
          if (s.project.scene.characters[k].name == c.character) return static_cast<int>(k);
        return -1;
      }();
      if (ImGui::Selectable(c.character.c_str(), sc >= 0 && s.selection.character == sc,
                            ImGuiSelectableFlags_SpanAllColumns) &&
          sc >= 0) {
        s.selection = {sc, 0};
      }
      PublishItemAnchor(s, "direct.character:" + c.character);
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("walks %s", c.clip.c_str());
      ImGui::TableNextColumn();
      ImGui::Text("%zu pts %.1f m", c.path.size(), path.Length());
      ImGui::TableNextColumn();
      // The strategy (the paper's three) and the priority, one undo step each.
      const int index = static_cast<int>(&c - scene->characters.data());
      ImGui::PushID(index);
      const char* strategies[] = {"turn", "speed", "both"};
      int a = static_cast<int>(c.avoidance);
      ImGui::SetNextItemWidth(70);
      if (ImGui::Combo("##avoid", &a, strategies, 3))
        s.direct_tool().SetAvoidance(s, index, static_cast<cd::Avoidance>(a));
      ImGui::SameLine(0, 2);
      float prio;
      ImGui::SetNextItemWidth(30);
      if (Field("##prio", "prio" + std::to_string(index), static_cast<float>(c.priority), 0.1f,
                -100.0f, 100.0f, "%.0f", &prio)) {
        s.direct_tool().SetPriority(s, index, static_cast<int>(std::lround(prio)));
      }
      ImGui::PopID();
    }
    ImGui::EndTable();
  }
  if (!scene->props.empty()) {
    if (ImGui::TreeNode("direct.props", "Props (%zu)", scene->props.size())) {
      for (const cd::DirectProp& p : scene->props)
        ImGui::BulletText("%s %s at (%.1f, %.1f): %.2f x %.2f m, %.2f m high",
                          cd::PropKindName(p.kind), p.name.c_str(), p.xz.x, p.xz.y, p.width,
                          p.depth, p.height);
      ImGui::TreePop();
    }
  }
  DrawHandshakes(s, *scene);
  if (ImGui::Button(table_open_ ? "Close the mode table" : "Mode table..."))
    table_open_ = !table_open_;
  PublishItemAnchor(s, "direct.table");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("What a character does when it perceives each input (paper 002, figure 2)");
  DrawTable(s, *scene);
  DrawDecisions(s, *scene);
  if (!report_.empty() && ImGui::TreeNode("direct.report", "Last solve's report")) {
    ImGui::TextWrapped("%s", report_.c_str());
    ImGui::TreePop();
  }
  ImGui::End();
}

}  // namespace kinevo::ui
