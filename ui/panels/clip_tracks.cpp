#include "ui/panels/clip_tracks.h"

// Section index: Draw (layout and order), the track header, the strips,
// input (scrub, select, drag), the strip context menu.

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ui/backend/key_input.h"
#include "ui/panels/panel.h"

namespace kinevo::ui {
namespace {

constexpr float kLabelWidth = 200.0f;
constexpr float kEdge = 6.0f;         // px of a strip's edge that trims
constexpr float kBlendHandle = 5.0f;  // half size of a blend handle

// A colour per character, so a character's strips read as one family.
ImU32 StripColour(const std::string& character, int alpha = 255) {
  static const ImU32 kPalette[][3] = {{70, 116, 178}, {176, 112, 58}, {92, 150, 96},
                                      {150, 96, 160}, {170, 80, 88},  {80, 150, 150}};
  size_t h = std::hash<std::string>{}(character);
  const ImU32* c = kPalette[h % 6];
  return IM_COL32(c[0], c[1], c[2], alpha);
}

ImU32 Scale(ImU32 c, float f) {
  auto ch = [&](int shift) {
    return static_cast<ImU32>(std::clamp(((c >> shift) & 0xFF) * f, 0.0f, 255.0f));
  };
  return IM_COL32(ch(IM_COL32_R_SHIFT), ch(IM_COL32_G_SHIFT), ch(IM_COL32_B_SHIFT),
                  (c >> IM_COL32_A_SHIFT) & 0xFF);
}

std::string Id(int track, int strip) {
  return std::to_string(track) + ":" + std::to_string(strip);
}

// The strip's index after an edit re-sorted its track: the first equal strip.
int FindStrip(const core::Track& track, const core::ClipStrip& strip) {
  for (size_t i = 0; i < track.strips.size(); ++i) {
    if (track.strips[i] == strip) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

// ---- Draw ------------------------------------------------------------------------

void ClipTracks::Draw(EditorState& s) {
  ImGuiIO& io = ImGui::GetIO();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const ImVec2 end(origin.x + avail.x, origin.y + std::max(avail.y, 40.0f));
  const float ruler_h = ImGui::GetFrameHeight() + 2.0f;
  track_h_ = std::round(ImGui::GetFrameHeight() + 12.0f);
  const core::Timeline& tl = s.project.timeline;
  if (tl.start != fitted_t0_ || tl.end != fitted_t1_) {
    view_t0_ = tl.start;
    view_t1_ = std::max(tl.end, tl.start + 1e-2f);
    fitted_t0_ = tl.start;
    fitted_t1_ = tl.end;
  }
  const ImVec2 lo(origin.x + kLabelWidth, origin.y + ruler_h);
  axis_ = TimeAxis{lo.x + 10.0f, end.x - 14.0f, view_t0_, view_t1_, tl.frame_rate};
  const int track_count = static_cast<int>(tl.tracks.size());
  const float content_h = (track_count + 1) * track_h_;
  const float area_h = end.y - lo.y;

  // One invisible button over the strips and ruler takes the mouse; the
  // header's widgets are drawn over the header column afterwards.
  ImGui::SetCursorScreenPos(ImVec2(lo.x, origin.y));
  ImGui::InvisibleButton("##tracks",
                         ImVec2(std::max(end.x - lo.x, 1.0f), std::max(end.y - origin.y, 1.0f)),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                             ImGuiButtonFlags_MouseButtonMiddle);
  const bool hovered = ImGui::IsItemHovered();
  const bool over_panel = ImGui::IsMouseHoveringRect(origin, end) &&
                          ImGui::IsWindowHovered(ImGuiHoveredFlags_AllowWhenBlockedByActiveItem);
  if (over_panel && !io.KeyCtrl && io.MouseWheel != 0.0f) scroll_ -= io.MouseWheel * track_h_;
  scroll_ = std::clamp(scroll_, 0.0f, std::max(content_h - area_h + 4.0f, 0.0f));
  rows_y0_ = lo.y - scroll_;
  if (ZoomPanView(&view_t0_, &view_t1_, axis_, tl.start, tl.end, hovered)) {
    axis_.t0 = view_t0_;
    axis_.t1 = view_t1_;
  }
  HandleInput(s, lo, hovered);
  DrawStripMenu(s);

  dl->AddRectFilled(origin, end, IM_COL32(36, 37, 40, 255));
  DrawStrips(s, lo, end);
  DrawRuler(dl, axis_, ImVec2(lo.x, origin.y), ImVec2(end.x, lo.y), tl.start, tl.end);
  const int frames = s.FrameCount();
  for (int f = 0; f <= frames; f += RulerStep(axis_)) {
    const float x = axis_.ToX(tl.start + f / tl.frame_rate);
    if (x >= lo.x && x <= end.x) {
      PublishAnchor(s, "tracks.ruler:" + std::to_string(f), ImVec2(x, origin.y + 0.5f * ruler_h));
    }
  }
  DrawPlayhead(dl, axis_, s.time, s.Frame(), origin.y, lo.y, end.y);
  DrawHeader(s, ImVec2(origin.x, lo.y), ImVec2(lo.x, end.y));
  dl->AddLine(ImVec2(lo.x - 0.5f, origin.y), ImVec2(lo.x - 0.5f, end.y), IM_COL32(20, 20, 23, 255));
  // The corner: what this view is, and snapping.
  ImGui::SetCursorScreenPos(ImVec2(origin.x + 2.0f, origin.y));
  ImGui::PushStyleVar(ImGuiStyleVar_FramePadding, ImVec2(4, 2));
  ImGui::Checkbox("Snap", &snap_);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Strip edges and blends land on frames");
  ImGui::SameLine();
  ImGui::TextDisabled("%d tracks", track_count);
  ImGui::PopStyleVar();

  // Delete / X removes the selected strip while the view is hovered.
  if (over_panel && !io.WantTextInput && !dragging_ &&
      (KeyPressed(Key::kDelete, false) || KeyPressed(Key::kX, false)) && selected_track_ >= 0 &&
      selected_track_ < track_count && selected_strip_ >= 0 &&
      selected_strip_ < static_cast<int>(tl.tracks[selected_track_].strips.size())) {
    s.Execute(core::RemoveStripCommand(selected_track_, selected_strip_));
    selected_strip_ = -1;
  }
  if (over_panel) s.keys_panel_hovered = true;  // Delete belongs to this view while hovered
}

// ---- the track header -----------------------------------------------------------------

void ClipTracks::DrawHeader(EditorState& s, ImVec2 lo, ImVec2 hi) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  core::Timeline& tl = s.project.timeline;
  const int track_count = static_cast<int>(tl.tracks.size());
  dl->PushClipRect(lo, hi, true);
  ImGui::PushStyleVar(ImGuiStyleVar_FramePadding, ImVec2(4, 2));
  for (int t = 0; t < track_count; ++t) {
    const float y = rows_y0_ + t * track_h_;
    const ImVec2 a(lo.x, y), b(hi.x, y + track_h_);
    const core::Track& track = tl.tracks[t];
    dl->AddRectFilled(a, b,
                      t == selected_track_ ? IM_COL32(52, 58, 72, 255) : IM_COL32(46, 47, 52, 255));
    dl->AddRectFilled(a, ImVec2(a.x + 4, b.y), StripColour(track.character));
    dl->AddLine(ImVec2(a.x, b.y - 0.5f), ImVec2(b.x, b.y - 0.5f), IM_COL32(28, 28, 31, 255));
    if (y < lo.y - 1 || y + track_h_ > hi.y + 1) continue;  // widgets only on whole rows
    const float line_y = y + 0.5f * (track_h_ - ImGui::GetFrameHeight());
    ImGui::PushID(t);
    ImGui::SetCursorScreenPos(ImVec2(a.x + 10, line_y));
    const ImU32 name_col = track.mute ? IM_COL32(120, 120, 128, 255) : IM_COL32(220, 222, 230, 255);
    ImGui::PushStyleColor(ImGuiCol_Text, name_col);
    ImGui::AlignTextToFramePadding();
    ImGui::TextUnformatted(track.name.c_str());
    ImGui::PopStyleColor();
    PublishItemAnchor(s, "track:" + std::to_string(t));
    if (ImGui::IsItemHovered()) {
      ImGui::SetTooltip("Track '%s' animates %s (%d strips). Right-click for more.",
                        track.name.c_str(), track.character.c_str(),
                        static_cast<int>(track.strips.size()));
    }
    if (ImGui::IsItemClicked(ImGuiMouseButton_Right)) ImGui::OpenPopup("##track_menu");
    ImGui::SetCursorScreenPos(ImVec2(b.x - 116, line_y));
    ImGui::PushStyleColor(ImGuiCol_Button, track.mute ? ImVec4(0.62f, 0.33f, 0.2f, 1.0f)
                                                      : ImVec4(0.27f, 0.28f, 0.30f, 1.0f));
    if (ImGui::Button("M", ImVec2(20, 0))) {
      s.Execute(core::SetTrackPropertiesCommand(t, track.name, track.weight, !track.mute));
    }
    ImGui::PopStyleColor();
    PublishItemAnchor(s, "track.mute:" + std::to_string(t));
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip(track.mute ? "Unmute the track" : "Mute the track");
    ImGui::SameLine(0, 3);
    float weight = track.weight;
    ImGui::SetNextItemWidth(58);
    if (ImGui::DragFloat("##w", &weight, 0.01f, 0.0f, 1.0f, "%.2f", ImGuiSliderFlags_AlwaysClamp)) {
      // A drag is one undo step: merge every change after the first.
      s.Execute(core::SetTrackPropertiesCommand(t, track.name, weight, track.mute),
                !ImGui::IsItemActivated());
    }
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("Track weight against other tracks on %s", track.character.c_str());
    ImGui::SameLine(0, 3);
    if (ImGui::Button("+", ImVec2(20, 0))) ImGui::OpenPopup("##add_strip");
    PublishItemAnchor(s, "track.add:" + std::to_string(t));
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Add a strip of a clip at the playhead");
    if (ImGui::BeginPopup("##add_strip")) {
      ImGui::TextDisabled("Add a clip of %s at frame %d", track.character.c_str(), s.Frame());
      int shown = 0;
      for (const core::Clip& clip : s.project.clips) {
        if (clip.character != track.character) continue;
        ++shown;
        if (ImGui::MenuItem(clip.name.c_str())) {
          if (s.Execute(core::AddStripCommand(
                  t, MakeStrip(clip.name, clip.duration, s.SnapTime(s.time))))) {
            selected_track_ = t;
            selected_strip_ =
                FindStrip(tl.tracks[t], MakeStrip(clip.name, clip.duration, s.SnapTime(s.time)));
          }
        }
      }
      if (shown == 0) ImGui::TextDisabled("(no clips of %s)", track.character.c_str());
      ImGui::EndPopup();
    }
    if (ImGui::BeginPopup("##track_menu")) {
      if (ImGui::MenuItem(track.mute ? "Unmute" : "Mute")) {
        s.Execute(core::SetTrackPropertiesCommand(t, track.name, track.weight, !track.mute));
      }
      if (ImGui::MenuItem("Remove track")) {
        s.Execute(core::RemoveTrackCommand(t));
        selected_track_ = selected_strip_ = -1;
      }
      ImGui::EndPopup();
    }
    ImGui::PopID();
  }
  // The last row: add a track for a character.
  const float y = rows_y0_ + track_count * track_h_;
  if (y >= lo.y - 1 && y + ImGui::GetFrameHeight() <= hi.y + 1) {
    ImGui::SetCursorScreenPos(ImVec2(lo.x + 10, y + 6));
    if (ImGui::Button("+ Track")) ImGui::OpenPopup("##add_track");
    PublishItemAnchor(s, "tracks.add");
    if (ImGui::BeginPopup("##add_track")) {
      for (const core::Character& c : s.project.scene.characters) {
        if (ImGui::MenuItem(c.name.c_str())) {
          core::Track track;
          track.name = c.name;
          track.character = c.name;
          s.Execute(core::AddTrackCommand(std::move(track)));
        }
      }
      ImGui::EndPopup();
    }
  }
  ImGui::PopStyleVar();
  dl->PopClipRect();
}

// ---- the strips -------------------------------------------------------------------------

void ClipTracks::StripRect(int track, const core::ClipStrip& strip, ImVec2* a, ImVec2* b) const {
  const float y = rows_y0_ + track * track_h_;
  *a = ImVec2(std::round(axis_.ToX(strip.start)), y + 4.0f);
  *b = ImVec2(std::round(axis_.ToX(strip.End())), y + track_h_ - 4.0f);
}

void ClipTracks::DrawStrips(EditorState& s, ImVec2 lo, ImVec2 hi) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const core::Timeline& tl = s.project.timeline;
  const int track_count = static_cast<int>(tl.tracks.size());
  dl->PushClipRect(lo, hi, true);
  for (int t = 0; t < track_count; ++t) {
    const float y = rows_y0_ + t * track_h_;
    dl->AddRectFilled(ImVec2(lo.x, y), ImVec2(hi.x, y + track_h_),
                      t % 2 ? IM_COL32(41, 42, 46, 255) : IM_COL32(44, 45, 49, 255));
    dl->AddLine(ImVec2(lo.x, y + track_h_ - 0.5f), ImVec2(hi.x, y + track_h_ - 0.5f),
                IM_COL32(30, 30, 33, 255));
  }
  DrawFrameGrid(dl, axis_, lo.y, std::min(rows_y0_ + track_count * track_h_, hi.y), tl.start,
                tl.end);
  const Hit hover = ImGui::IsWindowHovered() ? HitStrip(s, ImGui::GetIO().MousePos) : Hit{};
  for (int t = 0; t < track_count; ++t) {
    const core::Track& track = tl.tracks[t];
    // Every strip's dark body first, so where strips overlap (a cross-fade)
    // both weight envelopes stay visible.
    for (const core::ClipStrip& strip : track.strips) {
      ImVec2 a, b;
      StripRect(t, strip, &a, &b);
      const ImU32 base = track.mute ? IM_COL32(90, 90, 96, 255) : StripColour(track.character);
      dl->AddRectFilled(a, b, Scale(base, 0.42f), 3.0f);
    }
    for (int i = 0; i < static_cast<int>(track.strips.size()); ++i) {
      const core::ClipStrip& strip = track.strips[i];
      ImVec2 a, b;
      StripRect(t, strip, &a, &b);
      const bool selected = t == selected_track_ && i == selected_strip_;
      const int clip_index = s.project.FindClip(strip.clip);
      ImU32 base = StripColour(track.character);
      if (track.mute) base = IM_COL32(90, 90, 96, 255);
      if (clip_index < 0) base = IM_COL32(150, 60, 60, 255);
      // The weight envelope: full height where the strip plays at weight 1,
      // ramps over the blends.
      const float xi = axis_.ToX(strip.start + strip.blend_in);
      const float xo = axis_.ToX(strip.End() - strip.blend_out);
      const ImVec2 poly[4] = {ImVec2(a.x, b.y), ImVec2(xi, a.y), ImVec2(xo, a.y), ImVec2(b.x, b.y)};
      const ImU32 fill = Scale(base, selected ? 1.15f : 0.95f);
      dl->AddConvexPolyFilled(poly, 4, (fill & ~IM_COL32_A_MASK) | IM_COL32(0, 0, 0, 200));
      dl->AddPolyline(poly, 4, Scale(base, 1.5f), 0, 1.0f);
      // Where the clip loops inside the strip.
      if (clip_index >= 0 && strip.loop_clip) {
        const float d = s.project.clips[clip_index].duration;
        if (d > 0.0f) {
          const float first = std::ceil(strip.offset / d + 1e-4f) * d;
          for (float ct = first;
               ct < strip.offset + strip.length * strip.speed && ct - first < 200 * d; ct += d) {
            const float x = std::round(axis_.ToX(core::StripToTimeline(strip, ct))) + 0.5f;
            dl->AddLine(ImVec2(x, a.y + 3), ImVec2(x, b.y - 3), IM_COL32(0, 0, 0, 90));
          }
        }
      }
      dl->AddRect(a, b, selected ? IM_COL32(255, 190, 80, 255) : Scale(base, 1.35f), 3.0f, 0,
                  selected ? 2.0f : 1.0f);
      // The name, and the speed when it is not 1.
      char label[160];
      if (strip.speed != 1.0f) {
        std::snprintf(label, sizeof(label), "%s  x%.2g", strip.clip.c_str(), strip.speed);
      } else {
        std::snprintf(label, sizeof(label), "%s", strip.clip.c_str());
      }
      dl->PushClipRect(ImVec2(a.x + 2, a.y), ImVec2(b.x - 2, b.y), true);
      dl->AddText(
          ImVec2(std::max(a.x, lo.x) + 6, a.y + 0.5f * (b.y - a.y - ImGui::GetTextLineHeight())),
          IM_COL32(245, 245, 250, 255), label);
      dl->PopClipRect();
      // Hover feedback: the grabbed part lights up.
      const bool hot = hover.track == t && hover.strip == i;
      if (hot && (hover.part == StripPart::kTrimIn || hover.part == StripPart::kTrimOut)) {
        const float x = hover.part == StripPart::kTrimIn ? a.x : b.x;
        dl->AddRectFilled(ImVec2(x - 2, a.y), ImVec2(x + 2, b.y), IM_COL32(255, 255, 255, 170));
      }
      for (int h = 0; h < 2; ++h) {
        const ImVec2 c(h == 0 ? xi : xo, a.y);
        const bool lit = hot && hover.part == (h == 0 ? StripPart::kBlendIn : StripPart::kBlendOut);
        if (selected || lit || hot) {
          dl->AddRectFilled(ImVec2(c.x - kBlendHandle + 1, c.y - kBlendHandle + 3),
                            ImVec2(c.x + kBlendHandle - 1, c.y + kBlendHandle + 1),
                            lit ? IM_COL32(255, 220, 120, 255) : IM_COL32(230, 230, 236, 220),
                            1.0f);
        }
      }
      const std::string id = Id(t, i);
      PublishAnchor(s, "strip:" + id, ImVec2(0.5f * (a.x + b.x), 0.5f * (a.y + b.y) + 4));
      PublishAnchor(s, "strip.in:" + id, ImVec2(a.x + 2, 0.5f * (a.y + b.y) + 4));
      PublishAnchor(s, "strip.out:" + id, ImVec2(b.x - 2, 0.5f * (a.y + b.y) + 4));
      PublishAnchor(s, "strip.blend_in:" + id, ImVec2(xi, a.y + 2));
      PublishAnchor(s, "strip.blend_out:" + id, ImVec2(xo, a.y + 2));
    }
  }
  if (track_count == 0) {
    dl->AddText(ImVec2(lo.x + 16, lo.y + 8), IM_COL32(140, 140, 148, 255),
                "No tracks: add one with + Track, then add clips to it with +.");
  }
  dl->PopClipRect();
  if (hover.track >= 0 && !dragging_ && !ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId)) {
    const core::ClipStrip& st = tl.tracks[hover.track].strips[hover.strip];
    if (hover.part == StripPart::kTrimIn || hover.part == StripPart::kTrimOut) {
      ImGui::SetMouseCursor(ImGuiMouseCursor_ResizeEW);
    }
    ImGui::SetTooltip(
        "%s: frames %d - %d, speed %.2f, blend in %.2f s / out %.2f s%s\n"
        "Drag to move, drag the edges to trim, the top handles to blend;\n"
        "double-click to edit the clip, right-click for more.",
        st.clip.c_str(), static_cast<int>(std::lround((st.start - tl.start) * tl.frame_rate)),
        static_cast<int>(std::lround((st.End() - tl.start) * tl.frame_rate)), st.speed, st.blend_in,
        st.blend_out, s.project.FindClip(st.clip) < 0 ? "\n(the clip is missing)" : "");
  }
  if (dragging_) {
    const core::ClipStrip& v = drag_applied_;
    ImGui::SetTooltip("start %d  length %d  blend %d / %d frames",
                      static_cast<int>(std::lround((v.start - tl.start) * tl.frame_rate)),
                      static_cast<int>(std::lround(v.length * tl.frame_rate)),
                      static_cast<int>(std::lround(v.blend_in * tl.frame_rate)),
                      static_cast<int>(std::lround(v.blend_out * tl.frame_rate)));
  }
}

ClipTracks::Hit ClipTracks::HitStrip(const EditorState& s, ImVec2 p) const {
  const core::Timeline& tl = s.project.timeline;
  if (p.x < axis_.x0 - 10.0f) return {};
  const int t = static_cast<int>(std::floor((p.y - rows_y0_) / track_h_));
  if (t < 0 || t >= static_cast<int>(tl.tracks.size())) return {};
  const core::Track& track = tl.tracks[t];
  // Later strips draw on top, so they are hit first.
  for (int i = static_cast<int>(track.strips.size()) - 1; i >= 0; --i) {
    const core::ClipStrip& strip = track.strips[i];
    ImVec2 a, b;
    StripRect(t, strip, &a, &b);
    if (p.x < a.x - 3 || p.x > b.x + 3 || p.y < a.y - 4 || p.y > b.y) continue;
    const float xi = axis_.ToX(strip.start + strip.blend_in);
    const float xo = axis_.ToX(strip.End() - strip.blend_out);
    if (p.y < a.y + 2 * kBlendHandle) {
      if (std::abs(p.x - xo) <= kBlendHandle + 1) return {t, i, StripPart::kBlendOut};
      if (std::abs(p.x - xi) <= kBlendHandle + 1) return {t, i, StripPart::kBlendIn};
    }
    const float edge = std::min(kEdge, 0.3f * (b.x - a.x));
    if (p.x <= a.x + edge) return {t, i, StripPart::kTrimIn};
    if (p.x >= b.x - edge) return {t, i, StripPart::kTrimOut};
    return {t, i, StripPart::kBody};
  }
  return {};
}

// ---- input ------------------------------------------------------------------------------

void ClipTracks::HandleInput(EditorState& s, ImVec2 lo, bool hovered) {
  ImGuiIO& io = ImGui::GetIO();
  const ImVec2 m = io.MousePos;
  const core::Timeline& tl = s.project.timeline;
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    press_ = m;
    if (m.y < lo.y) {
      scrubbing_ = true;
    } else {
      Hit hit = HitStrip(s, m);
      selected_track_ = hit.track;
      selected_strip_ = hit.strip;
      if (hit.track >= 0) {
        const core::ClipStrip& strip = tl.tracks[hit.track].strips[hit.strip];
        if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
          const int clip = s.project.FindClip(strip.clip);
          if (clip >= 0) {
            // The playhead follows into the clip: the clip time the strip
            // plays now (the clip's start when the playhead is off the strip).
            const float t = s.time;
            const bool on_strip = t >= strip.start && t <= strip.End();
            const float clip_time =
                on_strip ? strip.ClipTime(t, s.project.clips[clip].duration) : 0;
            s.SwitchClip(clip);
            s.ChangeTime(s.SnapTime(clip_time));
            s.Log("Editing clip " + strip.clip + " (pick Timeline (all tracks) to come back)");
          } else {
            s.LogError("Strip plays '" + strip.clip + "', which is not a clip of the project");
          }
          return;
        }
        pending_ = true;
        drag_ = hit;
        drag_original_ = drag_applied_ = strip;
      } else {
        const int t = static_cast<int>(std::floor((m.y - rows_y0_) / track_h_));
        if (t >= 0 && t < static_cast<int>(tl.tracks.size())) selected_track_ = t;
      }
    }
  }
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Right) && m.y >= lo.y) {
    Hit hit = HitStrip(s, m);
    if (hit.track >= 0) {
      selected_track_ = menu_track_ = hit.track;
      selected_strip_ = menu_strip_ = hit.strip;
      ImGui::OpenPopup("##strip_menu");
    }
  }
  const bool down = ImGui::IsMouseDown(ImGuiMouseButton_Left);
  if (scrubbing_) {
    s.ChangeTime(s.SnapTime(std::clamp(axis_.ToTime(m.x), s.TimeStart(), s.TimeEnd())));
    if (!down) scrubbing_ = false;
  }
  if (pending_ && down && std::abs(m.x - press_.x) > 3.0f) {
    pending_ = false;
    dragging_ = true;
  }
  if (dragging_) {
    const float dt = (m.x - press_.x) / std::max(axis_.x1 - axis_.x0, 1.0f) * (axis_.t1 - axis_.t0);
    core::ClipStrip value = DragStrip(drag_original_, drag_.part, dt, snap_ ? tl.frame_rate : 0.0f);
    if (!(value == drag_applied_)) {
      live_.Update(s, nullptr);
      if (!(value == drag_original_)) {
        if (live_.Update(s, core::SetStripCommand(drag_.track, drag_.strip, value))) {
          drag_applied_ = value;
        } else {
          drag_applied_ = drag_original_;
        }
      } else {
        drag_applied_ = drag_original_;
      }
      const int now = FindStrip(s.project.timeline.tracks[drag_.track], drag_applied_);
      if (now >= 0) selected_strip_ = now;
    }
    if (KeyPressed(Key::kEscape, false)) {
      live_.Cancel(s);
      dragging_ = false;
      selected_strip_ = drag_.strip;
      s.Log("Strip drag cancelled");
    } else if (!down) {
      live_.Finish(s);
      dragging_ = false;
    }
  }
  if (!down) pending_ = false;
}

// ---- the strip context menu ----------------------------------------------------------------

void ClipTracks::DrawStripMenu(EditorState& s) {
  if (!ImGui::BeginPopup("##strip_menu")) {
    menu_edit_active_ = false;
    return;
  }
  core::Timeline& tl = s.project.timeline;
  if (menu_track_ < 0 || menu_track_ >= static_cast<int>(tl.tracks.size()) || menu_strip_ < 0 ||
      menu_strip_ >= static_cast<int>(tl.tracks[menu_track_].strips.size())) {
    ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
    return;
  }
  core::ClipStrip strip = tl.tracks[menu_track_].strips[menu_strip_];
  ImGui::TextDisabled("Strip %s on %s", strip.clip.c_str(), tl.tracks[menu_track_].name.c_str());
  if (ImGui::MenuItem("Edit clip", "double-click")) {
    const int clip = s.project.FindClip(strip.clip);
    if (clip >= 0) s.SwitchClip(clip);
  }
  bool changed = false;
  ImGui::SetNextItemWidth(120);
  changed |= ImGui::DragFloat("Speed", &strip.speed, 0.01f, 0.05f, 10.0f, "%.2f",
                              ImGuiSliderFlags_AlwaysClamp);
  ImGui::SetNextItemWidth(120);
  changed |= ImGui::DragFloat("Blend in (s)", &strip.blend_in, 0.01f, 0.0f, strip.length, "%.2f",
                              ImGuiSliderFlags_AlwaysClamp);
  ImGui::SetNextItemWidth(120);
  changed |= ImGui::DragFloat("Blend out (s)", &strip.blend_out, 0.01f, 0.0f, strip.length, "%.2f",
                              ImGuiSliderFlags_AlwaysClamp);
  changed |= ImGui::Checkbox("Loop the clip", &strip.loop_clip);
  if (changed) {
    if (s.Execute(core::SetStripCommand(menu_track_, menu_strip_, strip), menu_edit_active_)) {
      menu_strip_ = FindStrip(tl.tracks[menu_track_], strip);
      selected_strip_ = menu_strip_;
    }
    menu_edit_active_ = ImGui::IsAnyItemActive();
  } else if (!ImGui::IsAnyItemActive()) {
    menu_edit_active_ = false;
  }
  ImGui::Separator();
  if (ImGui::MenuItem("Remove strip", "X")) {
    s.Execute(core::RemoveStripCommand(menu_track_, menu_strip_));
    selected_strip_ = -1;
  }
  ImGui::EndPopup();
}

}  // namespace kinevo::ui
