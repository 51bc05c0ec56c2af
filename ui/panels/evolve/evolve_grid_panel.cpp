// The Evolve grid (EvolvePanel, ui/panels/evolve/evolve_panel.h): one tile
// per candidate of the current page, each a scene view the renderer draws
// in the frame's one render pass, with its id, fitness, rank and the
// classifier's labels over it, and the ranking input: drag a tile onto
// another, number keys 1-9 on the hovered tile, thumbs up / down, pick as
// parent, Keep; a click enlarges a tile, Esc or a click goes back.
//
// Section index: helpers; DrawGrid (order, rectangles, camera, geometry);
// DrawTile (labels and buttons); HandleGridInput (hover, drag, keys).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "imgui.h"
#include "ui/backend/key_input.h"
#include "ui/camera_framing.h"
#include "ui/panels/evolve/evolve_panel.h"
#include "ui/panels/panel.h"

namespace kinevo::ui {
namespace {

constexpr float kTileGap = 6.0f;
constexpr float kDragPixels = 6.0f;  // a press that moves further is a drag, not a click
constexpr int kFramingSamples = 8;   // poses per candidate the shared camera fits

const ImU32 kTileBorder = IM_COL32(70, 74, 82, 255);
const ImU32 kTileHover = IM_COL32(140, 170, 220, 255);
const ImU32 kDropTarget = IM_COL32(255, 190, 80, 255);
const ImU32 kRankColor = IM_COL32(255, 200, 90, 255);
const ImU32 kUpColor = IM_COL32(110, 210, 120, 255);
const ImU32 kDownColor = IM_COL32(230, 100, 100, 255);

int CharacterIndex(const core::Project& project, const std::string& name) {
  const auto& chars = project.scene.characters;
  for (size_t c = 0; c < chars.size(); ++c) {
    if (chars[c].name == name) return static_cast<int>(c);
  }
  return -1;
}

// Text on a dark rounded backing, readable over the figure and the floor.
void Label(ImDrawList* dl, ImVec2 at, ImU32 color, const char* text) {
  const ImVec2 size = ImGui::CalcTextSize(text);
  dl->AddRectFilled(ImVec2(at.x - 3, at.y - 1), ImVec2(at.x + size.x + 3, at.y + size.y + 1),
                    IM_COL32(20, 21, 24, 200), 3.0f);
  dl->AddText(at, color, text);
}

std::string FitnessText(double f) {
  if (!std::isfinite(f)) return "fitness -";
  char buf[48];
  std::snprintf(buf, sizeof(buf), "fitness %.3g", f);
  return buf;
}

}  // namespace

// ---- DrawGrid ------------------------------------------------------------------------

void EvolvePanel::DrawGrid(EditorState& s, const GridRect& area) {
  rects_.clear();
  tiles_ = ws_->Grid();
  // Display order: the user's ranking first (best top-left), then the
  // unranked best first, so dragging and number keys visibly reorder.
  std::stable_sort(tiles_.begin(), tiles_.end(), [](const EvolveTile& a, const EvolveTile& b) {
    const int ra = a.rank < 0 ? std::numeric_limits<int>::max() : a.rank;
    const int rb = b.rank < 0 ? std::numeric_limits<int>::max() : b.rank;
    return ra != rb ? ra < rb : a.index < b.index;
  });
  int enlarged = -1;
  if (has_enlarged_) {
    for (size_t i = 0; i < tiles_.size(); ++i) {
      if (tiles_[i].id == enlarged_) enlarged = static_cast<int>(i);
    }
    if (enlarged < 0) has_enlarged_ = false;  // a new generation replaced it
  }
  const GridShape shape = GridShapeFor(static_cast<int>(tiles_.size()));
  const int count = static_cast<int>(tiles_.size());
  std::vector<GridRect> tile_rects(count);
  for (int i = 0; i < count; ++i) tile_rects[i] = TileRect(area, shape, i, kTileGap);
  if (!tiles_.empty()) {
    const GridRect& r = tile_rects[0];
    FrameCandidates(s, tiles_, r.width / std::max(r.height, 1.0f));
  }
  if (enlarged >= 0) {
    rects_.push_back({area.x + kTileGap, area.y + kTileGap, area.width - 2 * kTileGap,
                      area.height - 2 * kTileGap});
    BuildTileGeometry(s, {tiles_[enlarged]});
  } else {
    rects_ = tile_rects;
    BuildTileGeometry(s, tiles_);
  }

  BeginPanel("##evolve_grid", {area.x, area.y}, {area.width, area.height},
             ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar |
                 ImGuiWindowFlags_NoBackground | ImGuiWindowFlags_NoScrollWithMouse);
  PublishAnchor(s, "evolve.grid", ImVec2(area.x + area.width * 0.5f, area.y + area.height * 0.5f));
  if (tiles_.empty()) {
    const char* text = ws_->Busy() ? "Evaluating generation 0..."
                                   : "No candidates yet: set up the evolution and Start";
    const ImVec2 size = ImGui::CalcTextSize(text);
    ImGui::GetWindowDrawList()->AddText(
        ImVec2(area.x + 0.5f * (area.width - size.x), area.y + 0.5f * area.height),
        IM_COL32(170, 172, 180, 255), text);
  } else if (enlarged >= 0) {
    DrawTile(s, tiles_[enlarged], enlarged, rects_[0], true);
  } else {
    for (int i = 0; i < count; ++i) DrawTile(s, tiles_[i], i, tile_rects[i], false);
  }
  DrawPager(s, area);
  rects_for_input_ = tile_rects;
  HandleGridInput(s, area);
  ImGui::End();
}

void EvolvePanel::FrameCandidates(const EditorState& s, const std::vector<EvolveTile>& tiles,
                                  float aspect) {
  std::vector<uint64_t> ids;
  for (const EvolveTile& t : tiles) ids.push_back(t.id);
  if (ids == framed_ids_ && std::abs(aspect - framed_aspect_) < 1e-3f) return;
  framed_ids_ = ids;
  framed_aspect_ = aspect;
  // One camera for every tile, fitted over every candidate at a few times
  // through its loop and over the props, so tiles compare like for like.
  const core::Project& project = s.project;
  const int c = CharacterIndex(project, ws_->Character());
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  if (c >= 0) {
    const core::Character& ch = project.scene.characters[c];
    const std::vector<glm::mat4> world = project.scene.WorldMatrices();
    const glm::mat4 place = ch.node >= 0 ? world[ch.node] : glm::mat4(1.0f);
    std::vector<glm::mat4> global(ch.skeleton.JointCount());
    std::vector<float> q;
    const float duration = std::max(ws_->CandidateDuration(), 1e-3f);
    for (const EvolveTile& t : tiles) {
      for (int k = 0; k < kFramingSamples; ++k) {
        const float time = duration * static_cast<float>(k) / (kFramingSamples - 1);
        if (!ws_->CandidatePose(t.index, time, q)) continue;
        if (static_cast<int>(q.size()) != ch.skeleton.DofCount()) continue;
        ch.skeleton.Forward(q, global);
        for (const glm::mat4& g : global) {
          const glm::vec3 p(place * g[3]);
          lo = glm::min(lo, p - glm::vec3(0.06f));
          hi = glm::max(hi, p + glm::vec3(0.06f));
        }
      }
    }
    // The props the fitness names (the box to kick, the target to reach);
    // the scene's others are drawn but need not be in view.
    for (const core::Prop& prop : project.scene.props) {
      if (prop.node < 0 || !project.scene.nodes[prop.node].visible) continue;
      const auto& terms = ws_->setup.terms;
      if (std::none_of(terms.begin(), terms.end(),
                       [&](const EvolveTermSetup& t) { return t.prop == prop.name; })) {
        continue;
      }
      const glm::vec3 p(world[prop.node][3]);
      lo = glm::min(lo, p - 0.5f * prop.size);
      hi = glm::max(hi, p + 0.5f * prop.size);
    }
  }
  // Three-quarter view from the character's right front: a kick's swing
  // (rotations about x, in the sagittal plane) reads in profile, the body
  // still in depth.
  OrbitCamera base;
  base.yaw = 1.0f;
  base.pitch = 0.18f;
  camera_ = FrameBox(lo, hi, aspect, base, 0.5f);
}

void EvolvePanel::BuildTileGeometry(const EditorState& s, const std::vector<EvolveTile>& tiles) {
  const core::Project& project = s.project;
  const int c = CharacterIndex(project, ws_->Character());
  // Only the evolved character is posed; the scene's other characters get
  // no pose and are left out (BuildSceneGeometry skips them), its props stay.
  poses_.resize(project.scene.characters.size());
  for (auto& p : poses_) p.clear();
  geometry_.resize(tiles.size());
  const float duration = ws_->CandidateDuration();
  const float t = duration > 0.0f ? std::fmod(clock_, duration) : 0.0f;
  for (size_t i = 0; i < tiles.size(); ++i) {
    if (c >= 0 && !ws_->CandidatePose(tiles[i].index, t, poses_[c])) poses_[c].clear();
    BuildSceneGeometry(project, poses_, Selection{}, &geometry_[i]);
  }
  if (c >= 0) poses_[c].clear();
}

// A population larger than a page (100 candidates, 12 tiles): "< 2/9 >" at
// the grid's top right, over the last column's free corner.
void EvolvePanel::DrawPager(EditorState& s, const GridRect& area) {
  const int per_page = std::clamp(ws_->tiles_per_page, kMinGridTiles, kMaxGridTiles);
  const int pages = (ws_->CandidateCount() + per_page - 1) / per_page;
  if (pages <= 1 || has_enlarged_) return;
  ws_->page = std::clamp(ws_->page, 0, pages - 1);
  char text[32];
  std::snprintf(text, sizeof(text), "%d/%d", ws_->page + 1, pages);
  const float w = ImGui::CalcTextSize(text).x + 2.0f * ImGui::GetFrameHeight() + 16.0f;
  ImGui::SetCursorScreenPos(ImVec2(area.x + area.width - w - kTileGap - 4, area.y + kTileGap + 3));
  ImGui::BeginDisabled(ws_->page == 0);
  if (ImGui::SmallButton("<")) --ws_->page;
  PublishItemAnchor(s, "evolve:page_previous");
  ImGui::EndDisabled();
  ImGui::SameLine(0, 4);
  ImGui::TextUnformatted(text);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Page of the population shown in the grid");
  ImGui::SameLine(0, 4);
  ImGui::BeginDisabled(ws_->page + 1 >= pages);
  if (ImGui::SmallButton(">")) ++ws_->page;
  PublishItemAnchor(s, "evolve:page_next");
  ImGui::EndDisabled();
}

// ---- DrawTile --------------------------------------------------------------------------

void EvolvePanel::DrawTile(EditorState& s, const EvolveTile& tile, int position, const GridRect& r,
                           bool enlarged) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 lo(r.x, r.y), hi(r.x + r.width, r.y + r.height);
  const bool drop_target = dragging_ && hovered_ == position && pressed_ != position;
  const ImU32 border = drop_target                           ? kDropTarget
                       : (hovered_ == position && !enlarged) ? kTileHover
                                                             : kTileBorder;
  dl->AddRect(lo, hi, border, 0.0f, 0, drop_target ? 3.0f : 1.5f);
  const std::string key = enlarged ? std::string("enlarged") : std::to_string(position);
  PublishAnchor(s, "evolve.tile:" + key, ImVec2(r.x + r.width * 0.5f, r.y + r.height * 0.55f));

  // Top left: rank badge, id, fitness.
  float y = r.y + 4;
  char head[64];
  std::snprintf(head, sizeof(head), "#%llu", static_cast<unsigned long long>(tile.id));
  float x = r.x + 5;
  if (tile.rank >= 0) {
    char rank[16];
    std::snprintf(rank, sizeof(rank), "%d", tile.rank + 1);
    Label(dl, ImVec2(x, y), kRankColor, rank);
    x += ImGui::CalcTextSize(rank).x + 10;
  }
  Label(dl, ImVec2(x, y), IM_COL32(230, 230, 235, 255), head);
  y += ImGui::GetTextLineHeight() + 3;
  Label(dl, ImVec2(r.x + 5, y), IM_COL32(190, 200, 215, 255), FitnessText(tile.fitness).c_str());
  if (tile.parent_pick) {
    Label(dl, ImVec2(r.x + 5, y + ImGui::GetTextLineHeight() + 3), kRankColor, "parent");
  }

  // Under it: the classifier's recognition, whole motion then per section.
  std::vector<std::string> lines;
  if (!tile.whole_label.empty()) {
    char whole[96];
    std::snprintf(whole, sizeof(whole), "whole: %s %.0f%%", tile.whole_label.c_str(),
                  100.0 * tile.whole_probability);
    lines.push_back(whole);
  }
  for (const std::string& l : tile.section_labels) lines.push_back(l);
  const float line_h = ImGui::GetTextLineHeight() + 3;
  y += line_h * (tile.parent_pick ? 2 : 1);
  const int room = std::max(0, static_cast<int>((r.y + r.height - 30 - y) / line_h));
  const int shown = std::min(static_cast<int>(lines.size()), room);
  for (int i = 0; i < shown; ++i) {
    Label(dl, ImVec2(r.x + 5, y + i * line_h), IM_COL32(170, 220, 255, 255), lines[i].c_str());
  }

  // Bottom right: the buttons, on the hovered tile and the enlarged one
  // only, so a 4 x 4 grid stays readable; their anchors are published for
  // every tile (a script's click hovers first, which shows them).
  const bool buttons = enlarged || hovered_ == position;
  const float bh = ImGui::GetFrameHeight();
  const float row_w = enlarged ? 290.0f : 118.0f;
  const ImVec2 at(r.x + r.width - row_w - 4, r.y + r.height - bh - 4);
  if (!buttons) {
    const float step = (row_w - 40.0f) / 3.0f;
    PublishAnchor(s, "evolve.keep:" + key, ImVec2(at.x + 18, at.y + bh * 0.5f));
    PublishAnchor(s, "evolve.up:" + key, ImVec2(at.x + 48 + 0.5f * step, at.y + bh * 0.5f));
    PublishAnchor(s, "evolve.down:" + key, ImVec2(at.x + 48 + 1.5f * step, at.y + bh * 0.5f));
    PublishAnchor(s, "evolve.parent:" + key, ImVec2(at.x + 48 + 2.5f * step, at.y + bh * 0.5f));
    return;
  }
  ImGui::PushID(static_cast<int>(tile.id & 0x7fffffff));
  ImGui::SetCursorScreenPos(at);
  const bool busy = ws_->Busy();
  ImGui::BeginDisabled(busy);
  if (ImGui::SmallButton(enlarged ? "Keep as clip" : "Keep")) {
    const std::string name = ws_->Keep(s, tile.id);
    if (!name.empty()) {
      // The kept clip opens in the Layout workspace's dope sheet.
      s.workspace = Workspace::kLayout;
      has_enlarged_ = false;
    }
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Keep this candidate as a clip of ordinary keys");
  PublishItemAnchor(s, "evolve.keep:" + key);
  ImGui::SameLine(0, 3);
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::ColorConvertU32ToFloat4(kUpColor));
  if (ImGui::SmallButton("+")) ws_->ThumbsUp(s, tile.id);
  ImGui::PopStyleColor();
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Thumbs up: to the top of the ranking");
  PublishItemAnchor(s, "evolve.up:" + key);
  ImGui::SameLine(0, 3);
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::ColorConvertU32ToFloat4(kDownColor));
  if (ImGui::SmallButton("-")) ws_->ThumbsDown(s, tile.id);
  ImGui::PopStyleColor();
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Thumbs down: to the bottom of the ranking");
  PublishItemAnchor(s, "evolve.down:" + key);
  ImGui::SameLine(0, 3);
  if (ImGui::SmallButton(tile.parent_pick ? "P*" : "P")) ws_->TogglePickParent(s, tile.id);
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip("Pick as parent: the next generation breeds only from the picked");
  }
  PublishItemAnchor(s, "evolve.parent:" + key);
  ImGui::EndDisabled();
  if (enlarged) {
    ImGui::SameLine(0, 8);
    if (ImGui::SmallButton("Back to grid")) has_enlarged_ = false;
    PublishItemAnchor(s, "evolve.back");
  }
  ImGui::PopID();
}

// ---- HandleGridInput ------------------------------------------------------------------

void EvolvePanel::HandleGridInput(EditorState& s, const GridRect& area) {
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  // Still hovered while one of the tile's buttons is held: the buttons
  // must be drawn again on the frame the click is released.
  const bool over_window = ImGui::IsWindowHovered(ImGuiHoveredFlags_AllowWhenBlockedByActiveItem);
  const bool over_item = ImGui::IsAnyItemHovered() || ImGui::IsAnyItemActive();
  const int count = static_cast<int>(tiles_.size());
  const GridShape shape = GridShapeFor(count);
  hovered_ = -1;
  if (over_window && !has_enlarged_) {
    hovered_ = TileAt(area, shape, count, kTileGap, mouse.x, mouse.y);
  }
  if (has_enlarged_) {
    const bool clicked = over_window && !over_item && ImGui::IsMouseClicked(ImGuiMouseButton_Left);
    if (clicked || KeyPressed(Key::kEscape, false)) has_enlarged_ = false;
    pressed_ = -1;
    dragging_ = false;
    return;
  }
  if (over_window && !over_item && hovered_ >= 0 && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    pressed_ = hovered_;
    dragging_ = false;
  }
  if (pressed_ >= 0 && ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    const ImVec2 d = ImGui::GetMouseDragDelta(ImGuiMouseButton_Left, 0.0f);
    if (std::hypot(d.x, d.y) > kDragPixels) dragging_ = true;
    if (dragging_ && pressed_ < count) {
      // The dragged tile's id follows the cursor.
      char text[32];
      std::snprintf(text, sizeof(text), "#%llu",
                    static_cast<unsigned long long>(tiles_[pressed_].id));
      ImDrawList* dl = ImGui::GetForegroundDrawList();
      const ImVec2 size = ImGui::CalcTextSize(text);
      dl->AddRectFilled(ImVec2(mouse.x + 8, mouse.y + 8),
                        ImVec2(mouse.x + 16 + size.x, mouse.y + 12 + size.y),
                        IM_COL32(60, 64, 72, 230), 3.0f);
      dl->AddText(ImVec2(mouse.x + 12, mouse.y + 10), kDropTarget, text);
    }
  }
  if (pressed_ >= 0 && ImGui::IsMouseReleased(ImGuiMouseButton_Left)) {
    if (pressed_ < count) {
      if (dragging_) {
        // Dropped on another tile: the dragged candidate takes that place of
        // the ranking (the grid shows the ranking first, so place = rank).
        if (hovered_ >= 0 && hovered_ != pressed_) {
          ws_->MoveCandidate(s, tiles_[pressed_].id, hovered_);
        }
      } else if (hovered_ == pressed_) {
        has_enlarged_ = true;  // a click enlarges the tile
        enlarged_ = tiles_[pressed_].id;
      }
    }
    pressed_ = -1;
    dragging_ = false;
  }
  // Number keys 1-9 rank the hovered tile (Zakaria's grid: the user's order).
  if (hovered_ >= 0 && hovered_ < count && !ImGui::GetIO().WantTextInput) {
    for (int n = 1; n <= 9; ++n) {
      const Key key = static_cast<Key>(static_cast<int>(Key::k0) + n);
      if (KeyPressed(key, false) && HeldMods() == kModNone) {
        ws_->SetRank(s, tiles_[hovered_].id, n);
      }
    }
  }
}

}  // namespace kinevo::ui
