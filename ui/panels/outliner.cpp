#include "ui/panels/outliner.h"

#include "ui/panels/panel.h"

namespace kinevo::ui {

void Outliner::JointTree(EditorState& s, int c, int j) {
  const core::Skeleton& sk = s.project.scene.characters[c].skeleton;
  std::vector<int> children = sk.Children(j);
  ImGuiTreeNodeFlags flags = ImGuiTreeNodeFlags_OpenOnArrow | ImGuiTreeNodeFlags_SpanAvailWidth |
                             ImGuiTreeNodeFlags_DefaultOpen;
  if (children.empty()) flags |= ImGuiTreeNodeFlags_Leaf | ImGuiTreeNodeFlags_NoTreePushOnOpen;
  if (s.selection == Selection{c, j}) flags |= ImGuiTreeNodeFlags_Selected;
  ImGui::PushID(j);
  bool open = ImGui::TreeNodeEx("joint", flags, "%s", sk.joint(j).name.c_str());
  if (ImGui::IsItemClicked() && !ImGui::IsItemToggledOpen()) s.selection = {c, j};
  PublishItemAnchor(s, "outliner:" + s.project.scene.characters[c].name + "/" + sk.joint(j).name);
  if (s.selection == Selection{c, j} && s.scroll_to_selection) {
    ImGui::SetScrollHereY();
    s.scroll_to_selection = false;
  }
  if (open && !children.empty()) {
    for (int child : children) JointTree(s, c, child);
    ImGui::TreePop();
  }
  ImGui::PopID();
}

void Outliner::Draw(EditorState& s) {
  const EditorLayout& l = s.layout;
  ImGuiIO& io = ImGui::GetIO();
  BeginPanel("Outliner", {0, l.menu_h}, {l.left_w, io.DisplaySize.y - l.menu_h - l.status_h});
  const core::Scene& scene = s.project.scene;
  for (size_t c = 0; c < scene.characters.size(); ++c) {
    const core::Character& ch = scene.characters[c];
    ImGui::PushID(static_cast<int>(c));
    ImGui::SetNextItemOpen(true, ImGuiCond_Once);
    if (ImGui::TreeNodeEx("character", ImGuiTreeNodeFlags_SpanAvailWidth, "%s  (%d DOF)",
                          ch.name.c_str(), ch.skeleton.DofCount())) {
      for (int j = 0; j < ch.skeleton.JointCount(); ++j) {
        if (ch.skeleton.joint(j).parent < 0) JointTree(s, static_cast<int>(c), j);
      }
      ImGui::TreePop();
    }
    ImGui::PopID();
  }
  if (!scene.props.empty() && ImGui::TreeNodeEx("Props", ImGuiTreeNodeFlags_DefaultOpen)) {
    for (const core::Prop& p : scene.props) ImGui::BulletText("%s", p.name.c_str());
    ImGui::TreePop();
  }
  if (!scene.cameras.empty() && ImGui::TreeNodeEx("Cameras", ImGuiTreeNodeFlags_DefaultOpen)) {
    for (const core::Camera& cam : scene.cameras) ImGui::BulletText("%s", cam.name.c_str());
    ImGui::TreePop();
  }
  ImGui::End();
}

}  // namespace kinevo::ui
