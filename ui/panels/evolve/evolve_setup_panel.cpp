// The Evolve setup (EvolvePanel, ui/panels/evolve/evolve_panel.h), where the
// inspector is in the Layout workspace: the character, the base clip and the
// example clips; the clip x DOF table of interesting curves (and "mark from
// the curve editor's selection"); the Cartesian product's size and what
// generation 0 will be; the GA's settings; the fitness terms with their
// joints and props picked from the open scene; the classifier constraints;
// the ranking's weight. Every problem ValidateEvolveSetup finds is shown in
// red under the field it names.
//
// Section index: helpers (combos with script anchors); DrawSetup;
// RefreshChecks / ShowProblems; DrawExamples; DrawGaSettings; DrawTerms.

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "imgui.h"
#include "ui/panels/evolve/evolve_panel.h"
#include "ui/panels/panel.h"

namespace kinevo::ui {
namespace {

const ImVec4 kProblemColor(1.0f, 0.55f, 0.5f, 1.0f);

const core::Character* FindCharacter(const core::Project& p, const std::string& name) {
  for (const core::Character& c : p.scene.characters) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

std::vector<std::string> ClipsOf(const core::Project& p, const std::string& character) {
  std::vector<std::string> out;
  for (const core::Clip& c : p.clips) {
    if (c.character == character) out.push_back(c.name);
  }
  return out;
}

// "walker_kick" of the walker reads "kick" in a narrow column header.
std::string ShortClipName(const std::string& clip, const std::string& character) {
  const std::string prefix = character + "_";
  if (clip.size() > prefix.size() && clip.compare(0, prefix.size(), prefix) == 0) {
    return clip.substr(prefix.size());
  }
  return clip;
}

struct TermKind {
  const char* id;
  const char* name;
  const char* help;
};
constexpr TermKind kTermKinds[] = {
    {"max_height", "End-effector height", "How high the joint gets (mean of its top frames)"},
    {"target_distance", "Distance to a target or prop", "Closer is better"},
    {"box_hits", "Hits on a box", "How many times the joints enter the prop's box"},
    {"box_avoidance", "No contact with a box", "Penalises bones entering the box"},
    {"kick_duration", "Duration (above a height)", "Time the joint spends above the height"},
    {"joint_limits", "Joint-limit penalty", "Penalises DOFs near their limits"},
    {"jerk", "Jerk penalty", "Penalises jerky curves"},
    {"classifier", "Classifier constraint", "Must be / must not be a motion class"},
};

const TermKind* FindTermKind(const std::string& id) {
  for (const TermKind& k : kTermKinds) {
    if (id == k.id) return &k;
  }
  return nullptr;
}

bool UsesJoint(const std::string& t) {
  return t == "max_height" || t == "target_distance" || t == "kick_duration" || t == "box_hits";
}
bool UsesProp(const std::string& t) {
  return t == "box_hits" || t == "box_avoidance" || t == "target_distance";
}

}  // namespace

// ---- DrawSetup -------------------------------------------------------------------------

void EvolvePanel::DrawSetup(EditorState& s) {
  const ImGuiIO& io = ImGui::GetIO();
  const EditorLayout& l = s.layout;
  const float w = io.DisplaySize.x;
  BeginPanel("Evolve setup", {w - setup_w_, l.menu_h},
             {setup_w_, io.DisplaySize.y - l.menu_h - l.status_h});
  RefreshChecks(s);
  EvolveWorkspaceSetup& st = ws_->setup;
  const core::Project& p = s.project;
  ImGui::BeginDisabled(ws_->Busy());
  ImGui::PushItemWidth(-110);
  if (ImGui::CollapsingHeader("Motion", ImGuiTreeNodeFlags_DefaultOpen)) {
    std::vector<std::string> characters;
    for (const core::Character& c : p.scene.characters) characters.push_back(c.name);
    if (NameCombo(s, "Character", "evolve.character", characters, &st.character)) {
      st.base_clip.clear();
      st.examples.clear();
      st.terms.clear();
    }
    ShowProblems("character");
    const std::vector<std::string> clips = ClipsOf(p, st.character);
    NameCombo(s, "Base clip", "evolve.base", clips, &st.base_clip);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("The DOFs that are not evolved come from it");
    ShowProblems("base_clip");
    DrawExamples(s);
  }
  const bool ga_open = ImGui::CollapsingHeader("Genetic algorithm");
  PublishItemAnchor(s, "evolve.population_header");
  if (ga_open) DrawGaSettings(s);
  if (ImGui::CollapsingHeader("Fitness", ImGuiTreeNodeFlags_DefaultOpen)) DrawTerms(s);
  ImGui::PopItemWidth();
  ImGui::EndDisabled();
  if (scroll_to_end_) {
    ImGui::SetScrollHereY(1.0f);
    scroll_to_end_ = false;
  }
  if (!problems_.empty()) {
    ImGui::Separator();
    ImGui::TextColored(kProblemColor, "%zu problem%s before Start", problems_.size(),
                       problems_.size() == 1 ? "" : "s");
  }
  ImGui::End();
}

// ---- checks -----------------------------------------------------------------------------

void EvolvePanel::RefreshChecks(const EditorState& s) {
  const EvolveWorkspaceSetup& st = ws_->setup;
  // Validation builds the Cartesian product and bakes the base motion
  // (milliseconds, more for a large population): only when the setup
  // changes, or the project did while no job runs (each generation a job
  // records is a new revision, and must not cost the UI a check).
  if (checked_once_ && st == checked_setup_ &&
      (s.undo.revision() == checked_revision_ || ws_->Busy())) {
    return;
  }
  checked_once_ = true;
  checked_setup_ = st;
  checked_revision_ = s.undo.revision();
  problems_ = ValidateEvolveSetup(s.project, st);
  cartesian_ = CartesianSize(s.project, st);
  preview_.clear();
  if (!problems_.empty()) return;
  core::Expected<std::vector<PreviewCandidate>> preview = FirstPopulationPreview(s.project, st);
  if (!preview) {
    preview_ = preview.status().message();
    return;
  }
  int mutants = 0;
  for (const PreviewCandidate& c : *preview) {
    for (const PreviewSlot& slot : c.slots) {
      if (slot.mutated) {
        ++mutants;
        break;
      }
    }
  }
  char buf[128];
  std::snprintf(buf, sizeof(buf), "Generation 0: %zu candidates, %zu combinations + %d mutants",
                preview->size(), preview->size() - mutants, mutants);
  preview_ = buf;
}

void EvolvePanel::ShowProblems(const std::string& field) {
  for (const std::string& m : problems_) {
    // "terms/1 (box_hits): ..." belongs to terms/1, not to terms/10.
    if (m.compare(0, field.size(), field) != 0) continue;
    const char next = m.size() > field.size() ? m[field.size()] : ':';
    if (next != ':' && next != ' ' && next != '/') continue;
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextColored(kProblemColor, "%s", m.c_str());
    ImGui::PopTextWrapPos();
  }
}

// ---- DrawExamples -----------------------------------------------------------------------

void EvolvePanel::DrawExamples(EditorState& s) {
  EvolveWorkspaceSetup& st = ws_->setup;
  const core::Project& p = s.project;
  const core::Character* ch = FindCharacter(p, st.character);
  if (ch == nullptr) return;
  const std::vector<std::string> clips = ClipsOf(p, st.character);
  ImGui::PushTextWrapPos(0.0f);
  ImGui::TextDisabled("Example clips (two or more), then tick the curves to evolve in each:");
  ImGui::PopTextWrapPos();
  // One check box per clip of the character: an example or not.
  for (size_t i = 0; i < clips.size(); ++i) {
    const std::string& clip = clips[i];
    auto it = std::find_if(st.examples.begin(), st.examples.end(),
                           [&](const EvolveWorkspaceSetup::Example& e) { return e.clip == clip; });
    bool used = it != st.examples.end();
    if (i % 3 != 0) ImGui::SameLine();
    if (ImGui::Checkbox(ShortClipName(clip, st.character).c_str(), &used)) {
      if (used) {
        st.examples.push_back({clip, {}});
      } else {
        st.examples.erase(it);
      }
    }
    PublishItemAnchor(s, "evolve.example:" + clip);
  }
  ShowProblems("examples");
  // The clip x DOF table: a row per DOF, a column per example.
  const core::Skeleton& sk = ch->skeleton;
  const int columns = static_cast<int>(st.examples.size());
  // Compact rows: the walker's 10 DOFs fit without scrolling the table.
  ImGui::PushStyleVar(ImGuiStyleVar_FramePadding, ImVec2(3.0f, 1.0f));
  ImGui::PushStyleVar(ImGuiStyleVar_ItemSpacing, ImVec2(4.0f, 1.0f));
  const float row_h = ImGui::GetFrameHeight() + 2.0f * ImGui::GetStyle().CellPadding.y;
  if (columns > 0 &&
      ImGui::BeginTable("##interesting", columns + 1,
                        ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY |
                            ImGuiTableFlags_SizingFixedFit,
                        ImVec2(0, std::min(320.0f, (sk.DofCount() + 1) * row_h + 8.0f)))) {
    ImGui::TableSetupScrollFreeze(1, 1);
    ImGui::TableSetupColumn("DOF", ImGuiTableColumnFlags_WidthStretch);
    for (const auto& e : st.examples) {
      ImGui::TableSetupColumn(ShortClipName(e.clip, st.character).c_str());
    }
    ImGui::TableHeadersRow();
    for (int d = 0; d < sk.DofCount(); ++d) {
      const std::string& dof = sk.dof(d).name;
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      ImGui::TextUnformatted(dof.c_str());
      for (int c = 0; c < columns; ++c) {
        ImGui::TableSetColumnIndex(c + 1);
        auto& dofs = st.examples[c].dofs;
        auto found = std::find(dofs.begin(), dofs.end(), dof);
        bool marked = found != dofs.end();
        ImGui::PushID(d * 64 + c);
        if (ImGui::Checkbox("##m", &marked)) {
          if (marked) {
            dofs.push_back(dof);
          } else {
            dofs.erase(found);
          }
        }
        PublishItemAnchor(s, "evolve.mark:" + st.examples[c].clip + ":" + dof);
        ImGui::PopID();
      }
    }
    ImGui::EndTable();
  }
  ImGui::PopStyleVar(2);
  // From the curve editor / dope sheet: the DOFs of the selected keys in the
  // current clip become interesting in that clip.
  const core::Clip* current = s.CurrentClip();
  std::vector<int> selected;
  if (current != nullptr && current->character == st.character) {
    for (const core::KeyRef& k : s.selected_keys) {
      if (k.channel < 0 || k.channel >= static_cast<int>(current->channels.size())) continue;
      const int d = sk.FindDof(current->channels[k.channel].target);
      if (d >= 0 && std::find(selected.begin(), selected.end(), d) == selected.end()) {
        selected.push_back(d);
      }
    }
  }
  ImGui::BeginDisabled(selected.empty());
  if (ImGui::Button("Mark from the curve editor's selection")) {
    if (core::Status m = MarkInteresting(p, st, current->name, selected); !m) {
      s.LogError(m.message());
    }
  }
  ImGui::EndDisabled();
  PublishItemAnchor(s, "evolve.mark_selection");
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) {
    ImGui::SetTooltip("Select keys in the current clip (%s) in the dope sheet or curve editor",
                      current != nullptr ? current->name.c_str() : "none");
  }
  char product[96];
  std::snprintf(product, sizeof(product), "Cartesian product: %llu combination%s",
                static_cast<unsigned long long>(cartesian_), cartesian_ == 1 ? "" : "s");
  ImGui::TextUnformatted(product);
  if (!preview_.empty()) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextDisabled("%s", preview_.c_str());
    ImGui::PopTextWrapPos();
  }
}

// ---- DrawGaSettings ---------------------------------------------------------------------

void EvolvePanel::DrawGaSettings(EditorState& s) {
  EvolveWorkspaceSetup& st = ws_->setup;
  ImGui::InputInt("Population", &st.population, 0, 0);
  PublishItemAnchor(s, "evolve.population");
  ShowProblems("population");
  ImGui::SliderInt("Grid tiles", &ws_->tiles_per_page, 9, 16);
  ImGui::InputInt("Points per curve", &st.max_points);
  ShowProblems("max_points");
  float sigma = static_cast<float>(st.mutation_sigma);
  if (ImGui::DragFloat("Mutation size", &sigma, 0.005f, 0.0f, 2.0f, "%.3f")) {
    st.mutation_sigma = sigma;
  }
  ShowProblems("mutation");
  float prob = static_cast<float>(st.mutation_probability);
  if (ImGui::SliderFloat("Mutation rate", &prob, 0.0f, 1.0f, "%.2f")) {
    st.mutation_probability = prob;
  }
  static const std::vector<std::string> kCrossovers{"single_point", "within_curve"};
  NameCombo(s, "Crossover", "evolve.crossover", kCrossovers, &st.crossover);
  ShowProblems("crossover");
  static const std::vector<std::string> kVariants{"simple", "steady_state"};
  NameCombo(s, "GA variant", "evolve.variant", kVariants, &st.variant);
  ShowProblems("variant");
  static const std::vector<std::string> kSelections{"tournament", "roulette", "rank"};
  NameCombo(s, "Selection", "evolve.selection", kSelections, &st.selection);
  if (st.selection == "tournament") ImGui::InputInt("Tournament", &st.tournament_size);
  ShowProblems("selection");
  ImGui::InputInt("Elitism", &st.elitism);
  ShowProblems("elitism");
  ImGui::InputScalar("Seed", ImGuiDataType_U64, &st.seed);
  PublishItemAnchor(s, "evolve.seed");
  ShowProblems("seed");
}

// ---- DrawTerms --------------------------------------------------------------------------

void EvolvePanel::DrawTerms(EditorState& s) {
  EvolveWorkspaceSetup& st = ws_->setup;
  const core::Project& p = s.project;
  const core::Character* ch = FindCharacter(p, st.character);
  std::vector<std::string> joints, props{""};
  if (ch != nullptr) {
    for (int j = 0; j < ch->skeleton.JointCount(); ++j)
      joints.push_back(ch->skeleton.joint(j).name);
  }
  for (const core::Prop& prop : p.scene.props) props.push_back(prop.name);
  int remove = -1;
  for (size_t i = 0; i < st.terms.size(); ++i) {
    EvolveTermSetup& t = st.terms[i];
    const std::string key = "evolve.term:" + std::to_string(i);
    ImGui::PushID(static_cast<int>(i));
    const TermKind* kind = FindTermKind(t.term);
    ImGui::AlignTextToFramePadding();
    ImGui::TextUnformatted(kind != nullptr ? kind->name : t.term.c_str());
    if (kind != nullptr && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", kind->help);
    ImGui::SameLine(ImGui::GetContentRegionAvail().x - 10);
    if (ImGui::SmallButton("x")) remove = static_cast<int>(i);
    PublishItemAnchor(s, key + ".remove");
    float weight = static_cast<float>(t.weight);
    if (ImGui::DragFloat("Weight", &weight, 0.05f, -100.0f, 100.0f, "%.2f")) t.weight = weight;
    if (UsesJoint(t.term)) NameCombo(s, "Joint", key + ".joint", joints, &t.joint);
    if (UsesProp(t.term)) {
      NameCombo(s, "Prop", key + ".prop", props, &t.prop, "(a box in the setup)");
    }
    if (t.term == "kick_duration")
      ImGui::DragFloat("Height", &t.height, 0.01f, 0.0f, 3.0f, "%.2f m");
    if (t.term == "classifier") {
      char label[64];
      std::snprintf(label, sizeof(label), "%s", t.label.c_str());
      if (ImGui::InputText("Class", label, sizeof(label))) t.label = label;
      int mode = t.must_not_be ? 1 : 0;
      ImGui::RadioButton("must be", &mode, 0);
      ImGui::SameLine();
      ImGui::RadioButton("must not be", &mode, 1);
      t.must_not_be = mode == 1;
      static const std::vector<std::string> kSections{"",         "left_leg",  "right_leg",
                                                      "left_arm", "right_arm", "spine_head"};
      NameCombo(s, "Section", key + ".section", kSections, &t.section, "whole motion");
    }
    ShowProblems("terms/" + std::to_string(i));
    ImGui::Separator();
    ImGui::PopID();
  }
  if (remove >= 0) st.terms.erase(st.terms.begin() + remove);
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x - 80);
  add_term_ = std::clamp(add_term_, 0, static_cast<int>(std::size(kTermKinds)) - 1);
  if (ImGui::BeginCombo("##add_kind", kTermKinds[add_term_].name)) {
    for (int k = 0; k < static_cast<int>(std::size(kTermKinds)); ++k) {
      if (ImGui::Selectable(kTermKinds[k].name, k == add_term_)) add_term_ = k;
      PublishItemAnchor(s, std::string("evolve.add_kind:") + kTermKinds[k].id);
    }
    ImGui::EndCombo();
  }
  PublishItemAnchor(s, "evolve.add_kind");
  ImGui::SameLine();
  if (ImGui::Button("Add term")) {
    EvolveTermSetup t;
    t.term = kTermKinds[add_term_].id;
    // A start an animator would pick: the kicking foot, the first box.
    if (ch != nullptr && UsesJoint(t.term)) {
      for (const std::string& j : joints) {
        if (j.find("toe") != std::string::npos && j.rfind("r_", 0) == 0) t.joint = j;
      }
    }
    if (t.term == "classifier") t.label = "kick";
    st.terms.push_back(t);
    scroll_to_end_ = true;  // the new term's fields may be below the panel's fold
  }
  PublishItemAnchor(s, "evolve.add_term");
  ShowProblems("terms");
  float ranking = static_cast<float>(st.ranking_weight);
  if (ImGui::DragFloat("Ranking weight", &ranking, 0.05f, 0.0f, 100.0f, "%.2f")) {
    st.ranking_weight = ranking;
  }
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip(
        "How much your ranking of the grid counts; with no other term, ranking "
        "alone drives evolution");
  }
  PublishItemAnchor(s, "evolve.ranking_weight");
  ShowProblems("ranking");
}

}  // namespace kinevo::ui
