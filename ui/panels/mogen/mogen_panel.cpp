#include "ui/panels/mogen/mogen_panel.h"

// Section index: Poll; the side panel (setup, modes, training, completer,
// record); the driven / completed tree; the plots strip.

#include <algorithm>
#include <cstdio>
#include <vector>

#include "imgui.h"
#include "ui/mogen/mogen_workspace.h"
#include "ui/panels/panel.h"

namespace kinevo::ui {
namespace {

// The pose pipeline's stage colours: what the user drives, what MoGen completes.
const ImVec4 kDrivenColor(0.55f, 0.85f, 0.45f, 1.0f);
const ImVec4 kCompletedColor(0.62f, 0.6f, 1.0f, 1.0f);
const ImVec4 kErrorColor(1.0f, 0.55f, 0.5f, 1.0f);
constexpr ImU32 kSt2Line = IM_COL32(120, 180, 255, 255);
constexpr ImU32 kAttentionLine = IM_COL32(255, 160, 70, 255);
constexpr ImU32 kGroupMark = IM_COL32(255, 200, 90, 150);
constexpr int kPlotWindow = 120;  // steps: the last 4 s

// Mixed: some of `dofs` driven, some not.
enum class Tri { kNone, kSome, kAll };
Tri DrivenState(const std::vector<uint8_t>& driven, const std::vector<int>& dofs) {
  int n = 0;
  for (int d : dofs) n += driven[static_cast<size_t>(d)] != 0 ? 1 : 0;
  if (n == 0) return Tri::kNone;
  return n == static_cast<int>(dofs.size()) ? Tri::kAll : Tri::kSome;
}

// A checkbox for a set of DOFs: checked = driven by the user. Returns true
// when clicked (the caller flips the set).
bool DrivenBox(EditorState& s, const char* id, Tri state, const std::string& anchor) {
  // CheckboxFlags draws the mixed mark when only some of the bits are set.
  unsigned bits = state == Tri::kAll ? 3u : (state == Tri::kSome ? 1u : 0u);
  const bool clicked = ImGui::CheckboxFlags(id, &bits, 3u);
  PublishItemAnchor(s, anchor);
  return clicked;
}

}  // namespace

void MogenPanel::Poll(EditorState& s, float dt) {
  MogenWorkspace& ws = s.mogen();
  if (s.workspace == Workspace::kMogen) {
    ws.Update(s, dt);
  } else if (ws.mode() != MogenMode::kIdle) {
    ws.Stop(s);
  }
}

void MogenPanel::Draw(EditorState& s) {
  MogenWorkspace& ws = s.mogen();
  ws.Sync(s);
  DrawSide(s, ws);
  DrawPlots(s, ws);
}

// ---- the side panel ----------------------------------------------------------------

void MogenPanel::DrawSide(EditorState& s, MogenWorkspace& ws) {
  const EditorLayout& l = s.layout;
  ImGuiIO& io = ImGui::GetIO();
  BeginPanel("MoGen", {io.DisplaySize.x - l.right_w, l.menu_h},
             {l.right_w, io.DisplaySize.y - l.menu_h - l.timeline_h - l.status_h});
  const auto& characters = s.project.scene.characters;
  if (ws.character() < 0) {
    ImGui::TextWrapped("The scene has no character: add one (File > Import) to use MoGen.");
    ImGui::End();
    return;
  }
  const core::Character& ch = characters[static_cast<size_t>(ws.character())];
  ImGui::PushItemWidth(-80.0f);

  std::vector<std::string> names;
  for (const core::Character& c : characters) names.push_back(c.name);
  std::string character = ch.name;
  if (NameCombo(s, "Character", "mogen.character", names, &character)) {
    for (size_t i = 0; i < characters.size(); ++i) {
      if (characters[i].name == character) ws.SetCharacter(s, static_cast<int>(i));
    }
  }

  // Modes: the active one highlighted; Stop ends any.
  const struct {
    MogenMode mode;
    const char* label;
    const char* anchor;
    const char* tip;
  } modes[] = {
      {MogenMode::kTrain, "Train", "mogen.mode:train",
       "Watch the character with every DOF driven: play a clip or pose it live"},
      {MogenMode::kSupervise, "Supervise", "mogen.mode:supervise",
       "You drive the checked DOFs (a playing clip, the gizmo, IK drags); MoGen completes the "
       "rest"},
      {MogenMode::kAutopilot, "Autopilot", "mogen.mode:autopilot",
       "No input: MoGen runs on its own from what it learned"},
  };
  for (const auto& m : modes) {
    const bool active = ws.mode() == m.mode;
    if (active) {
      ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(ImGuiCol_ButtonActive));
    }
    if (ImGui::Button(m.label)) {
      if (active) {
        ws.Stop(s);
      } else {
        ws.Start(s, m.mode);
      }
    }
    if (active) ImGui::PopStyleColor();
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", m.tip);
    PublishItemAnchor(s, m.anchor);
    ImGui::SameLine();
  }
  ImGui::BeginDisabled(ws.mode() == MogenMode::kIdle);
  if (ImGui::Button("Stop")) ws.Stop(s);
  ImGui::EndDisabled();
  PublishItemAnchor(s, "mogen.stop");
  bool playing = s.playing;
  if (ImGui::Checkbox("Play the clip", &playing)) s.playing = playing;
  PublishItemAnchor(s, "mogen.play");
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip("The current clip plays: it drives the checked DOFs (and Train watches it)");
  }
  const core::Clip* current = s.CurrentClip();
  ImGui::SameLine();
  ImGui::TextDisabled("%s", current != nullptr ? current->name.c_str() : "(no clip)");

  // Training on a clip at once, the learned amount, forgetting.
  ImGui::Separator();
  std::vector<std::string> clips;
  for (const core::Clip& c : s.project.clips) {
    if (c.character == ch.name) clips.push_back(c.name);
  }
  if (train_clip_.empty() || std::find(clips.begin(), clips.end(), train_clip_) == clips.end()) {
    train_clip_ = clips.empty() ? "" : clips.front();
  }
  if (ImGui::Button("Learn clip")) ws.TrainOnClip(s, s.project.FindClip(train_clip_), loops_);
  PublishItemAnchor(s, "mogen.learn_clip");
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip("Train on the clip at once, looped that many times; one undo step");
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(std::max(60.0f, ImGui::GetContentRegionAvail().x - 90.0f));
  NameCombo(s, "##train_clip", "mogen.train_clip", clips, &train_clip_);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(-1.0f);
  ImGui::InputInt("##loops", &loops_, 0);
  loops_ = std::clamp(loops_, 1, 50);
  PublishItemAnchor(s, "mogen.loops");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Loops (1 to 50)");
  ImGui::BeginDisabled(!ws.has_memory());
  if (ImGui::SmallButton("Forget")) ws.ClearMemory(s);
  ImGui::EndDisabled();
  PublishItemAnchor(s, "mogen.forget");
  ImGui::SameLine();
  if (ws.has_memory()) {
    ImGui::Text("%lld steps, %d patterns, %.0f KiB", static_cast<long long>(ws.trained_steps()),
                ws.pattern_count(), static_cast<double>(ws.memory_bytes()) / 1024.0);
  } else {
    ImGui::TextDisabled("nothing learned yet");
  }

  ImGui::Separator();
  std::string completer = ws.completer();
  if (NameCombo(s, "Completer", "mogen.completer", MogenWorkspace::CompleterNames(), &completer)) {
    ws.SetCompleter(s, completer);
  }
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip(
        "mogen: the generator (docs/MOGEN.md); mogen-paper: the paper's rules as written;\n"
        "hold, linear, nearest: the baselines");
  }
  float spread = ws.ghost_spread();
  if (ImGui::SliderFloat("Ghosts", &spread, 0.0f, 1.0f, "%.2f m apart")) {
    ws.set_ghost_spread(spread);
  }
  PublishItemAnchor(s, "mogen.ghost_spacing");
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip(
        "The draw-ahead ghosts side by side: the next second to one side, the past to the other");
  }
  ImGui::BeginDisabled(ws.recorded_steps() < 2);
  if (ImGui::Button("Record clip")) ws.Record(s);
  ImGui::EndDisabled();
  PublishItemAnchor(s, "mogen.record");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("The run as a new clip, one key per step");
  ImGui::SameLine();
  ImGui::Text("%s: %d steps (%.1f s)", MogenModeName(ws.mode()), ws.recorded_steps(),
              ws.recorded_steps() * MogenWorkspace::kStep);
  if (!ws.error().empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, kErrorColor);
    ImGui::TextWrapped("%s", ws.error().c_str());
    ImGui::PopStyleColor();
  }
  ImGui::PopItemWidth();

  ImGui::Separator();
  std::string preset;
  ImGui::SetNextItemWidth(120.0f);
  if (NameCombo(s, "##preset", "mogen.preset", MogenWorkspace::PresetNames(), &preset,
                "I drive...")) {
    ws.ApplyPreset(s, preset);
  }
  if (ws.env_channels() > 0) {
    ImGui::SameLine();
    bool pen_only = ws.pen_only();
    if (ImGui::Checkbox("Pen only", &pen_only)) ws.SetPenOnly(s, pen_only);
    PublishItemAnchor(s, "mogen.pen_only");
    if (ImGui::IsItemHovered()) {
      ImGui::SetTooltip(
          "You drive the pad's pen alone; MoGen completes what the pad drives (a hand's arm, the\n"
          "hips) from what it learned with the pen. Off: the pad moves them through IK");
    }
  }
  ImGui::SameLine();
  ImGui::TextColored(kDrivenColor, "[x] you drive");
  ImGui::SameLine();
  ImGui::TextColored(kCompletedColor, "[ ] MoGen");
  DrawTree(s, ws);
  ImGui::End();
}

// ---- the driven / completed tree -----------------------------------------------------------

void MogenPanel::DrawTree(EditorState& s, MogenWorkspace& ws) {
  const core::Character& ch = s.project.scene.characters[static_cast<size_t>(ws.character())];
  const core::Skeleton& sk = ch.skeleton;
  const std::vector<uint8_t>& driven = ws.driven();
  if (driven.size() != static_cast<size_t>(sk.DofCount())) return;
  ImGui::BeginChild("##mogen_tree", ImVec2(0, 0), true);
  std::vector<int> all(static_cast<size_t>(sk.DofCount()));
  for (int d = 0; d < sk.DofCount(); ++d) all[static_cast<size_t>(d)] = d;
  const Tri whole = DrivenState(driven, all);
  if (DrivenBox(s, "##character", whole, "mogen.character_box")) {
    ws.SetDriven(s, all, whole != Tri::kAll,
                 (whole != Tri::kAll ? "Drive " : "Release ") + ch.name);
  }
  ImGui::SameLine();
  if (ImGui::TreeNodeEx(ch.name.c_str(), ImGuiTreeNodeFlags_DefaultOpen)) {
    for (const MogenWorkspace::Section& section : ws.sections()) {
      ImGui::PushID(section.name.c_str());
      const Tri st = DrivenState(driven, section.dofs);
      if (DrivenBox(s, "##section", st, "mogen.section:" + section.name)) {
        ws.SetDriven(s, section.dofs, st != Tri::kAll,
                     (st != Tri::kAll ? "Drive " : "Release ") + section.name);
      }
      ImGui::SameLine();
      ImGui::PushStyleColor(ImGuiCol_Text, st == Tri::kNone ? kCompletedColor : kDrivenColor);
      const bool open = ImGui::TreeNodeEx(section.name.c_str(), ImGuiTreeNodeFlags_DefaultOpen);
      ImGui::PopStyleColor();
      if (open) {
        // The section's joints in order, each with its DOFs.
        std::vector<int> joints;
        for (int d : section.dofs) {
          const int j = sk.dof(d).joint;
          if (std::find(joints.begin(), joints.end(), j) == joints.end()) joints.push_back(j);
        }
        for (int j : joints) {
          std::vector<int> dofs;
          for (int d : section.dofs) {
            if (sk.dof(d).joint == j) dofs.push_back(d);
          }
          const std::string& joint = sk.joint(j).name;
          ImGui::PushID(joint.c_str());
          const Tri js = DrivenState(driven, dofs);
          if (DrivenBox(s, "##joint", js, "mogen.joint:" + joint)) {
            ws.SetDriven(s, dofs, js != Tri::kAll,
                         (js != Tri::kAll ? "Drive " : "Release ") + joint);
          }
          ImGui::SameLine();
          ImGui::PushStyleColor(ImGuiCol_Text, js == Tri::kNone ? kCompletedColor : kDrivenColor);
          const bool jopen = ImGui::TreeNodeEx(joint.c_str(), 0);
          ImGui::PopStyleColor();
          if (jopen) {
            for (int d : dofs) {
              const std::string& name = sk.dof(d).name;
              ImGui::PushID(d);
              const bool is = driven[static_cast<size_t>(d)] != 0;
              if (DrivenBox(s, "##dof", is ? Tri::kAll : Tri::kNone, "mogen.dof:" + name)) {
                ws.SetDriven(s, {d}, !is, (is ? "Release " : "Drive ") + name);
              }
              ImGui::SameLine();
              ImGui::PushStyleColor(ImGuiCol_Text, is ? kDrivenColor : kCompletedColor);
              if (ImGui::Selectable(name.c_str(), plot_dof_ == d)) plot_dof_ = d;
              ImGui::PopStyleColor();
              PublishItemAnchor(s, "mogen.plot:" + name);
              if (ImGui::IsItemHovered()) ImGui::SetTooltip("Plot %s's attention", name.c_str());
              ImGui::PopID();
            }
            ImGui::TreePop();
          }
          ImGui::PopID();
        }
        ImGui::TreePop();
      }
      ImGui::PopID();
    }
    // The environment channels (the pad's pen): the user's, never completed.
    if (ws.env_channels() > 0 && ImGui::TreeNodeEx("environment", ImGuiTreeNodeFlags_DefaultOpen)) {
      for (int i = static_cast<int>(driven.size()); i < ws.channel_count(); ++i) {
        const std::string name = ws.ChannelName(i);
        ImGui::PushID(i);
        ImGui::TextColored(kDrivenColor, "[x]");
        ImGui::SameLine();
        ImGui::PushStyleColor(ImGuiCol_Text, kDrivenColor);
        if (ImGui::Selectable(name.c_str(), plot_dof_ == i)) plot_dof_ = i;
        ImGui::PopStyleColor();
        PublishItemAnchor(s, "mogen.plot:" + name);
        if (ImGui::IsItemHovered()) {
          ImGui::SetTooltip("The pad's pen (canvas units), always yours: plot its attention");
        }
        ImGui::PopID();
      }
      ImGui::TreePop();
    }
    ImGui::TreePop();
  }
  ImGui::EndChild();
}

// ---- the plots strip ---------------------------------------------------------------------------

void MogenPanel::DrawPlots(EditorState& s, MogenWorkspace& ws) {
  const EditorLayout& l = s.layout;
  ImGuiIO& io = ImGui::GetIO();
  BeginPanel("MoGen plots", {l.left_w, io.DisplaySize.y - l.timeline_h - l.status_h},
             {io.DisplaySize.x - l.left_w, l.timeline_h});
  PublishAnchor(s, "mogen.plots", ImGui::GetWindowPos());
  const core::Skeleton* sk =
      ws.character() >= 0
          ? &s.project.scene.characters[static_cast<size_t>(ws.character())].skeleton
          : nullptr;
  if (sk != nullptr && (plot_dof_ < 0 || plot_dof_ >= ws.channel_count())) {
    // The first completed DOF, else the first.
    plot_dof_ = 0;
    for (int d = 0; d < sk->DofCount(); ++d) {
      if (ws.driven()[static_cast<size_t>(d)] == 0) {
        plot_dof_ = d;
        break;
      }
    }
  }
  const std::vector<float> st2 = ws.St2History(kPlotWindow);
  const std::vector<MogenGroup> groups = ws.Groups();
  if (st2.empty()) {
    ImGui::TextDisabled(
        ws.has_memory() || ws.completer().rfind("mogen", 0) != 0
            ? "Plots show the generator's ST2, attention and groups (completer mogen)"
            : "Train first: the plots show what the generator attends to");
    ImGui::End();
    return;
  }
  const float w = ImGui::GetContentRegionAvail().x;
  const float h = ImGui::GetContentRegionAvail().y;
  const float plot_w = std::max(120.0f, w * 0.36f);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  // One plot box over the last kPlotWindow steps, now at the right edge.
  auto box = [&](const char* title, ImVec2 lo, ImVec2 hi) {
    dl->AddRectFilled(lo, hi, IM_COL32(30, 32, 38, 255));
    dl->AddRect(lo, hi, IM_COL32(80, 84, 96, 255));
    dl->AddText(ImVec2(lo.x + 4, lo.y + 2), IM_COL32(200, 200, 210, 255), title);
    dl->AddText(ImVec2(lo.x + 4, hi.y - 16), IM_COL32(140, 140, 150, 255), "-4 s");
    dl->AddText(ImVec2(hi.x - 28, hi.y - 16), IM_COL32(140, 140, 150, 255), "now");
  };
  auto x_of = [&](ImVec2 lo, ImVec2 hi, double steps_ago) {
    return hi.x - static_cast<float>(steps_ago / (kPlotWindow - 1)) * (hi.x - lo.x);
  };
  const ImVec2 origin = ImGui::GetCursorScreenPos();

  // ST2 with the groups' times T_j marked.
  {
    const ImVec2 lo = origin, hi(origin.x + plot_w, origin.y + h - 4);
    box("ST2 (synchronised places)", lo, hi);
    float top = 1e-6f;
    for (float v : st2) top = std::max(top, v);
    std::vector<ImVec2> pts;
    for (size_t k = 0; k < st2.size(); ++k) {
      const double ago = static_cast<double>(st2.size() - 1 - k);
      pts.emplace_back(x_of(lo, hi, ago), hi.y - 18 - (hi.y - lo.y - 36) * st2[k] / top);
    }
    dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), kSt2Line, 0, 1.5f);
    for (const MogenGroup& g : groups) {
      if (g.steps_ago < 0 || g.steps_ago > kPlotWindow - 1) continue;
      const float x = x_of(lo, hi, g.steps_ago);
      dl->AddLine(ImVec2(x, lo.y + 16), ImVec2(x, hi.y - 16), kGroupMark, 1.0f);
    }
  }
  // The selected DOF's attention: its key points, and T_i.
  {
    const ImVec2 lo(origin.x + plot_w + 8, origin.y),
        hi(origin.x + 2 * plot_w + 8, origin.y + h - 4);
    // Past the DOFs: the environment (the pad's pen), always the user's.
    const bool dof = plot_dof_ >= 0 && plot_dof_ < static_cast<int>(ws.driven().size());
    const std::string title = "attention of " + ws.ChannelName(plot_dof_) +
                              (!dof                                               ? " (environment)"
                               : ws.driven()[static_cast<size_t>(plot_dof_)] != 0 ? " (driven)"
                                                                                  : " (completed)");
    box(title.c_str(), lo, hi);
    const auto keys = ws.Attention(plot_dof_, kPlotWindow - 1);
    float top = 1e-6f;
    for (const auto& [ago, v] : keys) top = std::max(top, v);
    for (const auto& [ago, v] : keys) {
      const float x = x_of(lo, hi, ago);
      const float y = hi.y - 18 - (hi.y - lo.y - 36) * v / top;
      dl->AddLine(ImVec2(x, hi.y - 18), ImVec2(x, y), kAttentionLine, 2.0f);
      dl->AddCircleFilled(ImVec2(x, y), 3.0f, kAttentionLine);
    }
    const double sel = ws.SelectedStepsAgo(plot_dof_);
    if (sel >= 0 && sel <= kPlotWindow - 1) {
      const float x = x_of(lo, hi, sel);
      dl->AddText(ImVec2(x - 4, lo.y + 16), kAttentionLine, "T");
    }
  }
  // The groups: which channels follow which T.
  ImGui::SetCursorScreenPos(ImVec2(origin.x + 2 * plot_w + 18, origin.y));
  ImGui::BeginChild("##groups", ImVec2(0, h - 4));
  ImGui::Text("ST3 groups (%zu)", groups.size());
  for (size_t i = 0; i < groups.size(); ++i) {
    const MogenGroup& g = groups[i];
    std::string members;
    for (int d : g.dofs) members += (members.empty() ? "" : ", ") + ws.ChannelName(d);
    ImGui::TextColored(ImVec4(1.0f, 0.78f, 0.35f, 1.0f), "T = now - %.1f s",
                       g.steps_ago * MogenWorkspace::kStep);
    ImGui::SameLine();
    ImGui::TextDisabled("area %.2f, %zu channels", g.area, g.dofs.size());
    ImGui::TextWrapped("%s", members.c_str());
  }
  ImGui::EndChild();
  ImGui::End();
}

}  // namespace kinevo::ui
