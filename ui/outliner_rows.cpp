#include "ui/outliner_rows.h"

#include <algorithm>
#include <cstdio>

#include "core/project/project_io.h"  // PropKindName

namespace kinevo::ui {
namespace {

bool ValidNode(const core::Scene& scene, int node) {
  return node >= 0 && node < static_cast<int>(scene.nodes.size());
}
bool ValidCharacter(const core::Scene& scene, int c) {
  return c >= 0 && c < static_cast<int>(scene.characters.size());
}

void AddJointRows(const core::Skeleton& sk, int character, int joint, int depth,
                  std::vector<OutlinerRow>* rows) {
  const size_t index = rows->size();
  OutlinerRow row;
  row.kind = OutlinerRowKind::kJoint;
  row.depth = depth;
  row.character = character;
  row.joint = joint;
  rows->push_back(row);
  for (int child : sk.Children(joint)) AddJointRows(sk, character, child, depth + 1, rows);
  (*rows)[index].end = static_cast<int>(rows->size());
}

void AddNodeRows(const core::Scene& scene, const std::vector<std::vector<int>>& children, int node,
                 int depth, std::vector<OutlinerRow>* rows) {
  const core::Node& n = scene.nodes[node];
  const size_t index = rows->size();
  OutlinerRow row;
  row.depth = depth;
  row.node = node;
  switch (n.kind) {
    case core::NodeKind::kGroup:
      row.kind = OutlinerRowKind::kGroup;
      break;
    case core::NodeKind::kCharacter:
      row.kind = OutlinerRowKind::kCharacter;
      if (ValidCharacter(scene, n.payload)) row.character = n.payload;
      break;
    case core::NodeKind::kProp:
      row.kind = OutlinerRowKind::kProp;
      row.payload = n.payload;
      break;
    case core::NodeKind::kCamera:
      row.kind = OutlinerRowKind::kCamera;
      row.payload = n.payload;
      break;
  }
  rows->push_back(row);
  for (int child : children[node]) AddNodeRows(scene, children, child, depth + 1, rows);
  if (row.character >= 0) {
    const core::Skeleton& sk = scene.characters[row.character].skeleton;
    for (int j = 0; j < sk.JointCount(); ++j) {
      if (sk.joint(j).parent < 0) AddJointRows(sk, row.character, j, depth + 1, rows);
    }
  }
  (*rows)[index].end = static_cast<int>(rows->size());
}

void Mix(uint64_t* h, uint64_t v) {
  // FNV-1a over the value's 8 bytes.
  for (int i = 0; i < 8; ++i) {
    *h ^= (v >> (8 * i)) & 0xffu;
    *h *= 1099511628211ull;
  }
}

}  // namespace

std::vector<OutlinerRow> BuildOutlinerRows(const core::Scene& scene) {
  const int n = static_cast<int>(scene.nodes.size());
  // Parents precede children in a valid scene; a parent index that does not
  // (or is out of range) would make a cycle, so that node goes to the top.
  std::vector<std::vector<int>> children(n);
  std::vector<int> top;
  for (int i = 0; i < n; ++i) {
    const int p = scene.nodes[i].parent;
    if (p >= 0 && p < i) {
      children[p].push_back(i);
    } else {
      top.push_back(i);
    }
  }
  std::vector<OutlinerRow> rows;
  for (int i : top) AddNodeRows(scene, children, i, 0, &rows);
  // A character without a node of its own would otherwise not be listed.
  for (int c = 0; c < static_cast<int>(scene.characters.size()); ++c) {
    const int node = scene.characters[c].node;
    if (ValidNode(scene, node) && scene.nodes[node].kind == core::NodeKind::kCharacter &&
        scene.nodes[node].payload == c) {
      continue;
    }
    const size_t index = rows.size();
    OutlinerRow row;
    row.kind = OutlinerRowKind::kCharacter;
    row.character = c;
    rows.push_back(row);
    const core::Skeleton& sk = scene.characters[c].skeleton;
    for (int j = 0; j < sk.JointCount(); ++j) {
      if (sk.joint(j).parent < 0) AddJointRows(sk, c, j, 1, &rows);
    }
    rows[index].end = static_cast<int>(rows.size());
  }
  return rows;
}

uint64_t OutlinerSignature(const core::Scene& scene) {
  uint64_t h = 14695981039346656037ull;
  Mix(&h, scene.nodes.size());
  for (const core::Node& n : scene.nodes) {
    Mix(&h, static_cast<uint64_t>(n.parent));
    Mix(&h, static_cast<uint64_t>(n.kind));
    Mix(&h, static_cast<uint64_t>(n.payload));
  }
  Mix(&h, scene.characters.size());
  for (const core::Character& c : scene.characters) {
    Mix(&h, static_cast<uint64_t>(c.node));
    Mix(&h, static_cast<uint64_t>(c.skeleton.JointCount()));
    for (const core::Joint& j : c.skeleton.Joints()) Mix(&h, static_cast<uint64_t>(j.parent));
  }
  return h;
}

std::string OutlinerLabel(const core::Scene& scene, const OutlinerRow& row) {
  if (row.kind == OutlinerRowKind::kJoint) {
    return scene.characters[row.character].skeleton.joint(row.joint).name;
  }
  if (ValidNode(scene, row.node)) return scene.nodes[row.node].name;
  if (ValidCharacter(scene, row.character)) return scene.characters[row.character].name;
  return "?";
}

std::string OutlinerTooltip(const core::Scene& scene, const OutlinerRow& row) {
  char buf[256];
  std::string text;
  switch (row.kind) {
    case OutlinerRowKind::kGroup: {
      int n = 0;
      for (const core::Node& node : scene.nodes) n += node.parent == row.node ? 1 : 0;
      std::snprintf(buf, sizeof(buf), "Group node: %d child node%s", n, n == 1 ? "" : "s");
      text = buf;
      break;
    }
    case OutlinerRowKind::kCharacter: {
      const core::Skeleton& sk = scene.characters[row.character].skeleton;
      std::snprintf(buf, sizeof(buf), "Character: %d joints, %d DOFs", sk.JointCount(),
                    sk.DofCount());
      text = buf;
      break;
    }
    case OutlinerRowKind::kJoint: {
      const core::Skeleton& sk = scene.characters[row.character].skeleton;
      const core::Joint& j = sk.joint(row.joint);
      std::string dofs;
      int count = 0;
      for (const std::array<int, 3>* axes : {&j.translation_dof, &j.rotation_dof}) {
        for (int d : *axes) {
          if (d < 0) continue;
          const std::string& name = sk.dof(d).name;
          const size_t dot = name.rfind('.');
          dofs += (count++ ? ", " : "") + (dot == std::string::npos ? name : name.substr(dot + 1));
        }
      }
      text =
          "Joint of " + scene.characters[row.character].name + ": " +
          (count == 0 ? std::string("no DOFs (fixed)")
                      : std::to_string(count) + (count == 1 ? " DOF (" : " DOFs (") + dofs + ")");
      break;
    }
    case OutlinerRowKind::kProp: {
      if (row.payload < 0 || row.payload >= static_cast<int>(scene.props.size())) {
        text = "Prop";
        break;
      }
      const core::Prop& p = scene.props[row.payload];
      if (p.kind == core::PropKind::kTarget) {
        std::snprintf(buf, sizeof(buf), "Prop: target, radius %.2f m", p.size.x);
      } else {
        std::snprintf(buf, sizeof(buf), "Prop: %s, %.2f x %.2f x %.2f m",
                      core::PropKindName(p.kind).data(), p.size.x, p.size.y, p.size.z);
      }
      text = buf;
      break;
    }
    case OutlinerRowKind::kCamera: {
      if (row.payload < 0 || row.payload >= static_cast<int>(scene.cameras.size())) {
        text = "Camera";
        break;
      }
      std::snprintf(buf, sizeof(buf), "Camera: vertical field of view %.0f deg",
                    scene.cameras[row.payload].fov_y * kRadToDeg);
      text = buf;
      break;
    }
  }
  if (ValidNode(scene, row.node) && !scene.nodes[row.node].visible) text += " (hidden)";
  return text;
}

std::string OutlinerAnchor(const core::Scene& scene, const OutlinerRow& row) {
  if (row.kind == OutlinerRowKind::kJoint) {
    return "outliner:" + scene.characters[row.character].name + "/" +
           scene.characters[row.character].skeleton.joint(row.joint).name;
  }
  return "outliner:" + OutlinerLabel(scene, row);
}

bool OutlinerRowSelected(const EditorState& s, const OutlinerRow& row) {
  if (row.kind == OutlinerRowKind::kJoint)
    return s.selection == Selection{row.character, row.joint};
  return s.selection.character < 0 && row.node >= 0 && s.selected_node == row.node;
}

void SelectOutlinerRow(EditorState& s, const OutlinerRow& row) {
  if (row.kind == OutlinerRowKind::kJoint) {
    s.selection = {row.character, row.joint};
    s.selected_node = -1;
  } else {
    s.selection = {};
    s.selected_node = row.node;
  }
}

int SelectedOutlinerRow(const EditorState& s, const std::vector<OutlinerRow>& rows) {
  for (size_t i = 0; i < rows.size(); ++i) {
    if (OutlinerRowSelected(s, rows[i])) return static_cast<int>(i);
  }
  return -1;
}

std::vector<int> OutlinerAncestors(const std::vector<OutlinerRow>& rows, int i) {
  std::vector<int> out;
  // In pre-order the rows before i whose subtree extends past i hold it.
  for (int k = 0; k < i && k < static_cast<int>(rows.size()); ++k) {
    if (rows[k].end > i) out.push_back(k);
  }
  return out;
}

}  // namespace kinevo::ui
