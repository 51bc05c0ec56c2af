#include "ui/panels/curve_editor.h"

// Section index: 1. colours and names; 2. the panel: channels, key
// strip, graph, input, popups. The headless geometry, drags and interpolation
// edits it draws with are in ui/edit/curve_geometry, curve_drag and
// interpolation_edits; the shape plots of its menus in ui/panels/shape_plot.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <optional>

#include "ui/backend/key_input.h"

#include "core/curve/curve_names.h"
#include "ui/edit/key_edits.h"
#include "ui/edit/modifier_edits.h"  // KeyIsModified
#include "ui/panels/panel.h"
#include "ui/panels/shape_plot.h"

namespace kinevo::ui {

// ---------------------------------------------------------------------------
// 1. Colours and names

namespace {

constexpr ImU32 kSelectedKey = IM_COL32(255, 170, 60, 255);
constexpr ImU32 kKeyColour = IM_COL32(230, 230, 236, 255);

// "quad.in_out" -> "Quad in-out".
std::string Title(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = c == '_' ? '-' : c == '.' ? ' ' : c;
  if (!out.empty()) out[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(out[0])));
  return out;
}

ImU32 DofColour(core::DofKind kind) {
  switch (kind) {
    case core::DofKind::kRotateX:
      return IM_COL32(236, 96, 96, 255);
    case core::DofKind::kRotateY:
      return IM_COL32(132, 206, 92, 255);
    case core::DofKind::kRotateZ:
      return IM_COL32(96, 150, 246, 255);
    case core::DofKind::kTranslateX:
      return IM_COL32(246, 160, 130, 255);
    case core::DofKind::kTranslateY:
      return IM_COL32(190, 232, 140, 255);
    case core::DofKind::kTranslateZ:
      return IM_COL32(140, 196, 250, 255);
  }
  return IM_COL32(200, 200, 200, 255);
}

ImU32 Dim(ImU32 c, int alpha) {
  return (c & 0x00FFFFFFu) | (static_cast<ImU32>(alpha) << 24);
}

// The curve's line across the view, from keys [first, last) (those in view
// and one beyond each side). Sparse curves are sampled every 2 px, which
// bezier and eased segments need. A dense one (more keys than half the
// pixel columns: a capture seen whole) is drawn as what a pixel can show:
// per pixel column the value where the column starts and the lowest and
// highest key inside it, in time order, so no spike between samples is
// lost and the cost is the keys in view plus the columns.
std::vector<ImVec2> CurvePolyline(const CurveView& v, const core::Curve& curve, float scale,
                                  int first, int last) {
  auto point = [&](float t, float value) {
    const glm::vec2 p = v.ToScreen(t, value * scale);
    return ImVec2(p.x, std::clamp(p.y, v.lo.y - 4000.0f, v.hi.y + 4000.0f));
  };
  std::vector<ImVec2> pts;
  const float width = v.hi.x - v.lo.x;
  if (static_cast<float>(last - first) <= 0.5f * width) {
    for (float x = v.lo.x; x <= v.hi.x + 2.0f; x += 2.0f) {
      const float t = v.FromScreen({x, 0}).x;
      pts.push_back(point(t, curve.Evaluate(t)));
    }
    return pts;
  }
  const int columns = static_cast<int>(width) + 2;
  pts.reserve(3 * static_cast<size_t>(columns));
  int k = first;
  for (int i = 0; i <= columns; ++i) {
    const float t_start = v.FromScreen({v.lo.x + static_cast<float>(i), 0}).x;
    const float t_end = v.FromScreen({v.lo.x + static_cast<float>(i + 1), 0}).x;
    pts.push_back(point(t_start, curve.Evaluate(t_start)));
    int lo_k = -1, hi_k = -1;
    for (; k < last && curve.key(k).time < t_end; ++k) {
      if (curve.key(k).time < t_start) continue;
      if (lo_k < 0 || curve.key(k).value < curve.key(lo_k).value) lo_k = k;
      if (hi_k < 0 || curve.key(k).value > curve.key(hi_k).value) hi_k = k;
    }
    if (lo_k < 0) continue;
    const int a = std::min(lo_k, hi_k), b = std::max(lo_k, hi_k);
    pts.push_back(point(curve.key(a).time, curve.key(a).value));
    if (b != a) pts.push_back(point(curve.key(b).time, curve.key(b).value));
  }
  return pts;
}

}  // namespace

// ---------------------------------------------------------------------------
// 2. The panel

std::vector<CurveEditor::Channel> CurveEditor::Channels(const EditorState& s) const {
  std::vector<Channel> out;
  const core::Clip* clip = s.CurrentClip();
  if (s.selection.character < 0) return out;
  const core::Skeleton& sk = s.project.scene.characters[s.selection.character].skeleton;
  for (int d : s.SelectedDofs()) {
    Channel c;
    c.dof = d;
    c.name = sk.dof(d).name;
    c.colour = DofColour(sk.dof(d).kind);
    c.visible = hidden_.count(c.name) == 0;
    c.shown.scale = core::IsRotation(sk.dof(d).kind) ? kRadToDeg : 1.0f;
    c.shown.channel = clip ? clip->FindChannel(c.name) : -1;
    if (c.shown.channel >= 0) c.shown.curve = &clip->channels[c.shown.channel].curve;
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<core::KeyRef> CurveEditor::Movable(const EditorState& s,
                                               const std::vector<Channel>& channels) const {
  std::vector<core::KeyRef> out;
  for (const core::KeyRef& r : s.selected_keys) {
    for (const Channel& c : channels) {
      if (c.visible && c.shown.curve != nullptr && c.shown.channel == r.channel) out.push_back(r);
    }
  }
  return out;
}

std::vector<ShownCurve> CurveEditor::Scales(const std::vector<Channel>& channels) {
  std::vector<ShownCurve> out;
  for (const Channel& c : channels) out.push_back(c.shown);
  return out;
}

void CurveEditor::Draw(EditorState& s) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const ImVec2 end(origin.x + avail.x, origin.y + avail.y);
  dl->AddRectFilled(origin, end, IM_COL32(30, 31, 34, 255));
  // Switching tabs needs a click outside this area, so the flag is false by
  // the time the editor stops being drawn.
  const ImVec2 m = ImGui::GetIO().MousePos;
  s.curve_editor_hovered = ImGui::IsWindowHovered(ImGuiHoveredFlags_ChildWindows |
                                                  ImGuiHoveredFlags_AllowWhenBlockedByActiveItem) &&
                           m.x >= origin.x && m.y >= origin.y && m.x < end.x && m.y < end.y;
  // Delete / X are this editor's (its selected keys) while it is hovered.
  if (s.curve_editor_hovered) s.keys_panel_hovered = true;
  if (s.CurrentClip() == nullptr || s.selection.character < 0) {
    dl->AddText(ImVec2(origin.x + 8, origin.y + 6), IM_COL32(140, 140, 148, 255),
                s.CurrentClip() == nullptr ? "Pick a clip in the list above to edit its curves."
                                           : "Select a joint to edit its curves.");
    drag_.Reset();
    return;
  }
  std::vector<Channel> channels = Channels(s);
  const float list_w = 150.0f, strip_w = 196.0f;
  DrawChannelList(s, channels, origin, ImVec2(list_w, avail.y));
  DrawGraph(s, channels, ImVec2(origin.x + list_w, origin.y),
            ImVec2(std::max(avail.x - list_w - strip_w, 40.0f), avail.y));
  DrawKeyStrip(s, channels, ImVec2(end.x - strip_w, origin.y), ImVec2(strip_w, avail.y));
  DrawPopups(s);
}

void CurveEditor::DrawChannelList(EditorState& s, std::vector<Channel>& channels, ImVec2 pos,
                                  ImVec2 size) {
  ImGui::SetCursorScreenPos(ImVec2(pos.x + 4, pos.y + 2));
  ImGui::BeginChild("##curve_channels", ImVec2(size.x - 6, size.y - 4), false);
  if (ImGui::SmallButton("Frame all")) {
    std::vector<ShownCurve> shown;
    for (const Channel& c : channels) {
      if (c.visible && c.shown.curve) shown.push_back(c.shown);
    }
    FrameAll(s, shown);
  }
  PublishItemAnchor(s, "curve.frame_all");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Fit every visible curve (Home)");
  for (Channel& c : channels) {
    ImGui::PushID(c.dof);
    // The visibility toggle is a swatch in the curve's colour, hollow when hidden.
    const ImVec2 p = ImGui::GetCursorScreenPos();
    const float h = ImGui::GetTextLineHeight();
    if (ImGui::InvisibleButton("##vis", ImVec2(h, h))) {
      if (c.visible) {
        hidden_.insert(c.name);
      } else {
        hidden_.erase(c.name);
      }
      c.visible = !c.visible;
    }
    PublishItemAnchor(s, "curve.visible:" + c.name);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip(c.visible ? "Hide this curve" : "Show this curve");
    ImDrawList* dl = ImGui::GetWindowDrawList();
    if (c.visible) {
      dl->AddRectFilled(ImVec2(p.x + 2, p.y + 2), ImVec2(p.x + h - 2, p.y + h - 2), c.colour, 2.0f);
    } else {
      dl->AddRect(ImVec2(p.x + 2, p.y + 2), ImVec2(p.x + h - 2, p.y + h - 2), c.colour, 2.0f);
    }
    ImGui::SameLine();
    std::string label = c.name + (c.shown.curve ? "" : "  (no keys)");
    if (ImGui::Selectable(label.c_str(), s.curve_dof == c.dof)) s.curve_dof = c.dof;
    PublishItemAnchor(s, "curve.channel:" + c.name);
    ImGui::PopID();
  }
  ImGui::EndChild();
}

void CurveEditor::FrameAll(EditorState& s, std::span<const ShownCurve> shown) {
  float value = 0.0f;
  if (s.curve_dof >= 0 && s.selection.character >= 0 &&
      s.curve_dof < static_cast<int>(s.poses[s.selection.character].size())) {
    value = s.poses[s.selection.character][s.curve_dof];
  }
  const CurveRange r = FitCurves(shown, s.TimeStart(), s.TimeEnd(), value);
  // Plus room for the key diamonds: 8 px at each edge.
  const float w = std::max(view_.hi.x - view_.lo.x - 16.0f, 8.0f);
  const float h = std::max(view_.hi.y - view_.lo.y - 16.0f, 8.0f);
  const float mt = 8.0f * (r.t1 - r.t0) / w, mv = 8.0f * (r.v1 - r.v0) / h;
  view_.t0 = r.t0 - mt;
  view_.t1 = r.t1 + mt;
  view_.v0 = r.v0 - mv;
  view_.v1 = r.v1 + mv;
  fitted_ = true;
  user_view_ = false;
}

void CurveEditor::DrawRulers(EditorState& s, ImDrawList* dl) const {
  const CurveView& v = view_;
  const ImU32 grid = IM_COL32(44, 45, 50, 255), text = IM_COL32(128, 128, 136, 255);
  // Frames: labels at least 44 px apart, never less than a frame.
  const float fps = s.FrameRate();
  const double fstep = std::max(1.0, NiceStep(44.0 * fps / v.PixelsPerSecond()));
  const double f0 = std::ceil((v.t0 - s.TimeStart()) * fps / fstep) * fstep;
  for (double f = f0; s.TimeStart() + f / fps <= v.t1; f += fstep) {
    const float x = v.ToScreen(s.TimeStart() + static_cast<float>(f / fps), 0).x;
    dl->AddLine(ImVec2(x, v.lo.y), ImVec2(x, v.hi.y), grid);
    char buf[16];
    std::snprintf(buf, sizeof(buf), "%.0f", std::abs(f) < 0.5 ? 0.0 : f);
    dl->AddText(ImVec2(x + 2, v.lo.y - 15), text, buf);
    // For scripts: `drag @curve.key:... @curve.frame:25` moves a key to frame 25.
    PublishAnchor(s, "curve.frame:" + std::string(buf), ImVec2(x, 0.5f * (v.lo.y + v.hi.y)));
  }
  // Values: lines at least 20 px apart.
  const double vstep = NiceStep(20.0 / v.PixelsPerValue());
  const int decimals = vstep >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(vstep) - 1e-9));
  for (double y = std::ceil(v.v0 / vstep) * vstep; y <= v.v1; y += vstep) {
    const float py = v.ToScreen(0, static_cast<float>(y)).y;
    const bool zero = std::abs(y) < vstep * 1e-3;
    dl->AddLine(ImVec2(v.lo.x, py), ImVec2(v.hi.x, py), zero ? IM_COL32(62, 63, 70, 255) : grid);
    char buf[24];
    std::snprintf(buf, sizeof(buf), "%.*f", decimals, zero ? 0.0 : y);
    const ImVec2 sz = ImGui::CalcTextSize(buf);
    dl->AddText(ImVec2(v.lo.x - sz.x - 5, py - sz.y * 0.5f), text, buf);
  }
}

void CurveEditor::DrawGraph(EditorState& s, const std::vector<Channel>& channels, ImVec2 pos,
                            ImVec2 size) {
  ImGuiIO& io = ImGui::GetIO();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const core::Clip& clip = *s.CurrentClip();
  view_.lo = {pos.x + 46.0f, pos.y + 18.0f};
  view_.hi = {pos.x + size.x - 6.0f, pos.y + size.y - 4.0f};
  if (view_.hi.y - view_.lo.y < 8.0f || view_.hi.x - view_.lo.x < 8.0f) return;

  // What is visible, with a drag in progress shown live.
  std::vector<ShownCurve> shown;
  size_t key_count = 0;
  for (const Channel& c : channels) {
    if (!c.visible || c.shown.curve == nullptr) continue;
    ShownCurve sc = c.shown;
    if (const core::Curve* p = drag_.Preview(c.shown.channel)) sc.curve = p;
    shown.push_back(sc);
    key_count += sc.curve->keys().size();
  }
  const std::string fit_for = std::to_string(s.current_clip) + ":" +
                              std::to_string(s.selection.character) + ":" +
                              std::to_string(s.selection.joint);
  if (drag_.kind == CurveDrag::Kind::kNone &&
      (!fitted_ || fit_for != fit_for_ || (!user_view_ && key_count != fit_keys_))) {
    FrameAll(s, shown);
    fit_for_ = fit_for;
    fit_keys_ = key_count;
  }

  DrawRulers(s, dl);
  dl->PushClipRect(ImVec2(view_.lo.x, view_.lo.y), ImVec2(view_.hi.x, view_.hi.y), true);
  // Outside the clip's range is shaded, as Blender shades outside the scene range.
  const float cs = view_.ToScreen(s.TimeStart(), 0).x, ce = view_.ToScreen(s.TimeEnd(), 0).x;
  const ImU32 shade = IM_COL32(0, 0, 0, 70);
  if (cs > view_.lo.x)
    dl->AddRectFilled(ImVec2(view_.lo.x, view_.lo.y), ImVec2(cs, view_.hi.y), shade);
  if (ce < view_.hi.x)
    dl->AddRectFilled(ImVec2(ce, view_.lo.y), ImVec2(view_.hi.x, view_.hi.y), shade);

  // The active curve: the DOF last touched in the inspector or picked here.
  int active_channel = -1;
  for (const Channel& c : channels) {
    if (c.dof == s.curve_dof && c.visible) active_channel = c.shown.channel;
  }
  const glm::vec2 mouse(io.MousePos.x, io.MousePos.y);
  const CurveHit hover = HitTest(view_, shown, s.selected_keys, mouse, 6.0f);
  const SelectedSet selection(s.selected_keys);
  const float view_t0 = view_.FromScreen({view_.lo.x, 0}).x;
  const float view_t1 = view_.FromScreen({view_.hi.x, 0}).x;
  for (int pass = 0; pass < 2; ++pass) {
    for (const Channel& c : channels) {
      if (!c.visible || c.shown.curve == nullptr) continue;
      const bool active = c.shown.channel == active_channel;
      if (active != (pass == 1)) continue;
      const core::Curve* curve = drag_.Preview(c.shown.channel);
      if (curve == nullptr) curve = c.shown.curve;
      const std::vector<core::Modifier>& stack = clip.channels[c.shown.channel].modifiers;
      const ImU32 colour = active || active_channel < 0 ? c.colour : Dim(c.colour, 150);
      // Keys in view (and one beyond each side, whose segments cross the edge).
      const auto [in_first, in_last] = KeysBetween(*curve, view_t0, view_t1);
      const int first = std::max(in_first - 1, 0);
      const int last = std::min(in_last + 1, curve->KeyCount());
      const std::vector<ImVec2> pts = CurvePolyline(view_, *curve, c.shown.scale, first, last);
      // With a modifier stack the keys' own curve is a faint guide and the
      // curve that plays is drawn over it in the channel's colour.
      dl->AddPolyline(pts.data(), static_cast<int>(pts.size()),
                      stack.empty() ? colour : Dim(colour, 80), 0,
                      stack.empty() ? (active ? 2.2f : 1.5f) : 1.0f);
      if (!stack.empty()) {
        std::vector<ImVec2> modified;
        for (float x = view_.lo.x; x <= view_.hi.x + 2.0f; x += 2.0f) {
          const float t = view_.FromScreen({x, 0}).x;
          const float v = core::EvaluateModified(*curve, stack, clip.frame_rate, t);
          const glm::vec2 q = view_.ToScreen(t, v * c.shown.scale);
          modified.push_back(
              ImVec2(q.x, std::clamp(q.y, view_.lo.y - 4000.0f, view_.hi.y + 4000.0f)));
        }
        dl->AddPolyline(modified.data(), static_cast<int>(modified.size()), colour, 0,
                        active ? 2.2f : 1.5f);
        PublishAnchor(s, "curve.modified:" + c.name, modified[modified.size() / 2]);
      }
      // Key marks thinned to one per pixel: a key landing on the pixel of the
      // mark drawn before it is not drawn (unless it is selected). On a dense
      // curve (a key per pixel or closer) a diamond per key would bury the
      // line, so unselected keys are a 2 px dot in the curve's colour.
      glm::vec2 drawn(-1e9f);
      const bool dense = static_cast<float>(in_last - in_first) > 0.25f * (view_.hi.x - view_.lo.x);
      for (int k = first; k < last; ++k) {
        const core::Key& key = curve->key(k);
        const core::KeyRef ref{c.shown.channel, k};
        const bool selected = selection.Contains(ref);
        const glm::vec2 p = view_.ToScreen(key.time, key.value * c.shown.scale);
        if (!selected && std::abs(p.x - drawn.x) < 1.0f && std::abs(p.y - drawn.y) < 1.0f) continue;
        drawn = p;
        const ImVec2 ip(p.x, p.y);
        if (selected) {
          for (bool left : {true, false}) {
            if (!HandleShown(*curve, k, left)) continue;
            const glm::vec2 h = left ? key.left_handle : key.right_handle;
            const glm::vec2 hp = view_.ToScreen(h.x, h.y * c.shown.scale);
            const bool hot = hover.ref == ref && hover.part == (left ? CurvePart::kLeftHandle
                                                                     : CurvePart::kRightHandle);
            dl->AddLine(ip, ImVec2(hp.x, hp.y), IM_COL32(200, 150, 90, 220), 1.2f);
            dl->AddCircleFilled(ImVec2(hp.x, hp.y), hot ? 4.5f : 3.5f,
                                hot ? IM_COL32(255, 220, 160, 255) : IM_COL32(235, 180, 110, 255));
            PublishAnchor(s,
                          std::string(left ? "curve.handle.left:" : "curve.handle.right:") +
                              c.name + ":" + std::to_string(k),
                          ImVec2(hp.x, hp.y));
          }
        }
        const bool hot = hover.part == CurvePart::kKey && hover.ref == ref;
        if (dense && !selected && !hot) {
          dl->AddRectFilled(ImVec2(ip.x - 1, ip.y - 1), ImVec2(ip.x + 1, ip.y + 1), c.colour);
          PublishAnchor(s, "curve.key:" + c.name + ":" + std::to_string(k), ip);
          continue;
        }
        const float r = hot ? 5.0f : 4.0f;
        // Keys are diamonds, as in Blender; selected ones orange.
        dl->AddQuadFilled(ImVec2(ip.x, ip.y - r - 1), ImVec2(ip.x + r + 1, ip.y),
                          ImVec2(ip.x, ip.y + r + 1), ImVec2(ip.x - r - 1, ip.y),
                          IM_COL32(20, 20, 22, 255));
        // A key whose value the stack changes is dimmed: it no longer shows what plays.
        const ImU32 fill = selected ? kSelectedKey : kKeyColour;
        dl->AddQuadFilled(ImVec2(ip.x, ip.y - r), ImVec2(ip.x + r, ip.y), ImVec2(ip.x, ip.y + r),
                          ImVec2(ip.x - r, ip.y),
                          KeyIsModified(clip, c.shown.channel, k) ? Dim(fill, 110) : fill);
        PublishAnchor(s, "curve.key:" + c.name + ":" + std::to_string(k), ip);
        if (k + 1 < curve->KeyCount()) {
          // A point on the curve halfway to the next key, for pixel checks.
          const float tm = 0.5f * (key.time + curve->key(k + 1).time);
          const glm::vec2 pm = view_.ToScreen(tm, curve->Evaluate(tm) * c.shown.scale);
          PublishAnchor(s, "curve.mid:" + c.name + ":" + std::to_string(k), ImVec2(pm.x, pm.y));
        }
      }
    }
  }
  // The playhead.
  const float px = view_.ToScreen(s.time, 0).x;
  dl->AddLine(ImVec2(px, view_.lo.y), ImVec2(px, view_.hi.y), IM_COL32(90, 150, 255, 170), 1.5f);
  if (drag_.kind == CurveDrag::Kind::kBox) {
    const ImVec2 a(drag_.press.x, drag_.press.y), b = io.MousePos;
    dl->AddRectFilled(ImVec2(std::min(a.x, b.x), std::min(a.y, b.y)),
                      ImVec2(std::max(a.x, b.x), std::max(a.y, b.y)), IM_COL32(120, 160, 230, 40));
    dl->AddRect(ImVec2(std::min(a.x, b.x), std::min(a.y, b.y)),
                ImVec2(std::max(a.x, b.x), std::max(a.y, b.y)), IM_COL32(150, 185, 245, 200));
  }
  if (key_count == 0) {
    dl->AddText(ImVec2(view_.lo.x + 8, view_.lo.y + 6), IM_COL32(150, 150, 158, 255),
                channels.empty() ? "This joint has no degrees of freedom: select another."
                                 : "No keys yet: press I to key this joint.");
  }
  dl->PopClipRect();
  // The frame ruler's strip is part of the graph too (wheel and pan there).
  ImGui::SetCursorScreenPos(ImVec2(view_.lo.x, pos.y));
  ImGui::InvisibleButton("##curve_graph", ImVec2(view_.hi.x - view_.lo.x, view_.hi.y - pos.y),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                             ImGuiButtonFlags_MouseButtonMiddle);
  PublishAnchor(s, "curve.graph",
                ImVec2(0.5f * (view_.lo.x + view_.hi.x), 0.5f * (view_.lo.y + view_.hi.y)));
  const bool graph_hovered = ImGui::IsItemHovered();
  HandleGraphInput(s, channels, shown, graph_hovered);
  DrawFeedback(s, channels, hover, graph_hovered);
}

void CurveEditor::DrawFeedback(EditorState& s, const std::vector<Channel>& channels,
                               const CurveHit& hover, bool hovered) {
  ImGuiIO& io = ImGui::GetIO();
  const Channel* ch = nullptr;
  for (const Channel& c : channels) {
    if (c.shown.curve != nullptr && c.shown.channel == hover.ref.channel) ch = &c;
  }
  if (drag_.kind == CurveDrag::Kind::kKeys) {
    // What the drag does, beside the cursor (Blender shows it in the header).
    const float fps = s.FrameRate();
    const float frames =
        std::round((io.MousePos.x - drag_.press.x) / view_.PixelsPerSecond() * fps);
    const float dv = -(io.MousePos.y - drag_.press.y) / view_.PixelsPerValue();
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%+.0f frames  %+.2f", frames, dv);
    ImGui::GetWindowDrawList()->AddText(ImVec2(io.MousePos.x + 14, io.MousePos.y - 18),
                                        IM_COL32(240, 240, 244, 255), buf);
    return;
  }
  // A tooltip for a key the pointer rests on (after 0.6 s, so it never hides a click).
  const bool on_key =
      hovered && drag_.kind == CurveDrag::Kind::kNone && hover.part == CurvePart::kKey && ch;
  if (!on_key || !(hover.ref == hover_ref_)) {
    hover_ref_ = on_key ? hover.ref : core::KeyRef{-1, -1};
    hover_since_ = ImGui::GetTime();
    return;
  }
  if (ImGui::GetTime() - hover_since_ < 0.6) return;
  const core::Key& k = ch->shown.curve->key(hover.ref.key);
  std::string interp = k.interpolation == core::Interpolation::kEasing
                           ? core::EasingName(k.easing)
                           : ui::InterpolationName(k.interpolation);
  ImGui::SetTooltip("%s  key %d\nframe %.0f   %.2f%s\n%s", ch->name.c_str(), hover.ref.key + 1,
                    (k.time - s.TimeStart()) * s.FrameRate(), k.value * ch->shown.scale,
                    ch->shown.scale > 1.0f ? "°" : " m", interp.c_str());
}

void CurveEditor::HandleGraphInput(EditorState& s, const std::vector<Channel>& channels,
                                   std::span<const ShownCurve> shown, bool hovered) {
  ImGuiIO& io = ImGui::GetIO();
  const glm::vec2 mouse(io.MousePos.x, io.MousePos.y);
  const core::Clip& clip = *s.CurrentClip();
  auto dof_of_channel = [&](int channel) {
    for (const Channel& c : channels) {
      if (c.shown.channel == channel) return c.dof;
    }
    return -1;
  };
  using Kind = CurveDrag::Kind;

  if (hovered && drag_.kind == Kind::kNone) {
    const CurveHit hit = HitTest(view_, shown, s.selected_keys, mouse, 6.0f);
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
      drag_.press = mouse;
      drag_.extend = io.KeyShift;
      drag_.grabbed = hit;
      if (hit.part == CurvePart::kLeftHandle || hit.part == CurvePart::kRightHandle) {
        drag_.kind = Kind::kHandle;
        active_ = hit.ref;
      } else if (hit.part == CurvePart::kKey) {
        const bool was = ContainsKey(s.selected_keys, hit.ref);
        if (drag_.extend && was) {
          std::erase(s.selected_keys, hit.ref);
        } else if (drag_.extend) {
          s.selected_keys.push_back(hit.ref);
        } else if (!was) {
          s.selected_keys = {hit.ref};
        }
        active_ = hit.ref;
        if (int d = dof_of_channel(hit.ref.channel); d >= 0) s.curve_dof = d;
        drag_.kind = ContainsKey(s.selected_keys, hit.ref) ? Kind::kPendingKeys : Kind::kNone;
      } else {
        drag_.kind = Kind::kBox;
      }
    } else if (ImGui::IsMouseClicked(ImGuiMouseButton_Middle)) {
      drag_.kind = Kind::kPan;
      drag_.last = mouse;
    } else if (ImGui::IsMouseClicked(ImGuiMouseButton_Right)) {
      if (hit.part != CurvePart::kNone && !ContainsKey(s.selected_keys, hit.ref)) {
        s.selected_keys = {hit.ref};
        active_ = hit.ref;
      }
      open_context_ = true;
    }
    if (io.MouseWheel != 0.0f) {
      const float factor = std::pow(1.2f, io.MouseWheel);
      if (io.KeyCtrl) {
        view_.ZoomValue(factor, mouse.y);
      } else {
        view_.ZoomTime(factor, mouse.x);
      }
      user_view_ = true;
    }
  }

  switch (drag_.kind) {
    case Kind::kNone:
      break;
    case Kind::kPan:
      view_.Pan(mouse - drag_.last);
      drag_.last = mouse;
      user_view_ = true;
      if (!io.MouseDown[ImGuiMouseButton_Middle]) drag_.kind = Kind::kNone;
      break;
    case Kind::kPendingKeys:
      if (PastClickSlop(drag_.press, mouse)) drag_.kind = Kind::kKeys;
      [[fallthrough]];
    case Kind::kKeys:
    case Kind::kHandle:
      UpdateDragPreview(drag_, clip, Movable(s, channels), Scales(channels), view_, mouse,
                        s.FrameRate());
      if (!io.MouseDown[ImGuiMouseButton_Left]) FinishDrag(s, channels);
      break;
    case Kind::kBox:
      if (!io.MouseDown[ImGuiMouseButton_Left]) FinishDrag(s, channels);
      break;
  }
}

void CurveEditor::FinishDrag(EditorState& s, const std::vector<Channel>& channels) {
  ImGuiIO& io = ImGui::GetIO();
  const glm::vec2 mouse(io.MousePos.x, io.MousePos.y);
  const core::Clip& clip = *s.CurrentClip();
  const CurveDrag drag = std::move(drag_);
  drag_.Reset();
  using Kind = CurveDrag::Kind;
  if (drag.kind == Kind::kPendingKeys) {
    // A click on a selected key without moving selects just that key.
    if (!drag.extend) s.selected_keys = {drag.grabbed.ref};
  } else if (drag.kind == Kind::kKeys) {
    KeyDrop drop = DropKeys(clip, s.current_clip, Movable(s, channels), Scales(channels),
                            KeyDragOffset(view_, drag.press, mouse, s.FrameRate()));
    if (drop.command == nullptr || !s.Execute(std::move(drop.command))) return;
    // Keys may have re-sorted: follow them to their new indices.
    s.selected_keys = FollowDroppedKeys(*s.CurrentClip(), s.selected_keys, drop, active_);
  } else if (drag.kind == Kind::kHandle) {
    if (auto command = DropHandle(drag, clip, s.current_clip, Scales(channels), view_, mouse)) {
      s.Execute(std::move(command));
    }
  } else if (drag.kind == Kind::kBox) {
    std::vector<ShownCurve> shown;
    for (const Channel& c : channels) {
      if (c.visible && c.shown.curve) shown.push_back(c.shown);
    }
    std::vector<core::KeyRef> in = KeysInBox(view_, shown, drag.press, mouse);
    if (!drag.extend) s.selected_keys.clear();
    for (const core::KeyRef& r : in) {
      if (!ContainsKey(s.selected_keys, r)) s.selected_keys.push_back(r);
    }
    if (!in.empty()) active_ = in.back();
  }
}

void CurveEditor::DrawKeyStrip(EditorState& s, const std::vector<Channel>& channels, ImVec2 pos,
                               ImVec2 size) {
  if (!ContainsKey(s.selected_keys, active_)) {
    active_ = s.selected_keys.empty() ? core::KeyRef{-1, -1} : s.selected_keys.back();
  }
  ImGui::SetCursorScreenPos(ImVec2(pos.x + 6, pos.y + 2));
  ImGui::BeginChild("##curve_key", ImVec2(size.x - 8, size.y - 4), false);
  DrawKeyFields(s, channels);
  ImGui::EndChild();
}

void CurveEditor::DrawKeyFields(EditorState& s, const std::vector<Channel>& channels) {
  const core::Clip& clip = *s.CurrentClip();
  const Channel* ch = nullptr;
  for (const Channel& c : channels) {
    if (active_.channel >= 0 && c.shown.channel == active_.channel) ch = &c;
  }
  if (ch == nullptr || active_.key >= ch->shown.curve->KeyCount()) {
    ImGui::TextDisabled("No key selected");
    ImGui::TextDisabled("Click a key; Shift-click or");
    ImGui::TextDisabled("drag a box for more.");
    return;
  }
  const core::Key& key = clip.channels[active_.channel].curve.key(active_.key);
  const int n = static_cast<int>(s.selected_keys.size());
  ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(ch->colour), "%s", ch->name.c_str());
  ImGui::SameLine();
  ImGui::TextDisabled(n > 1 ? "key %d  (+%d)" : "key %d", active_.key + 1, n - 1);
  ImGui::Text("frame %.0f   %.2f%s", (key.time - s.TimeStart()) * s.FrameRate(),
              key.value * ch->shown.scale, ch->shown.scale > 1.0f ? "°" : " m");
  ImGui::SetNextItemWidth(110);
  const char* names[] = {"Constant", "Linear", "Bezier", "Easing"};
  if (ImGui::BeginCombo("##interp", names[static_cast<int>(key.interpolation)])) {
    for (int i = 0; i < 4; ++i) {
      const auto interp = static_cast<core::Interpolation>(i);
      std::vector<float> shape = interp == core::Interpolation::kEasing
                                     ? EasingSamples(key.easing, 32)
                                     : InterpolationSamples(interp, 32);
      if (ShapeItem(s, names[i], std::string("strip.interp:") + ui::InterpolationName(interp),
                    shape, key.interpolation == interp)) {
        core::Easing e = key.easing;
        if (interp == core::Interpolation::kEasing && e.family == core::EasingFamily::kLinear) {
          e = {core::EasingFamily::kQuad, core::EasingMode::kInOut};
        }
        ApplyInterpolation(s, interp, e);
      }
    }
    ImGui::EndCombo();
  }
  PublishItemAnchor(s, "strip.interp");
  ImGui::SameLine();
  ImGui::TextDisabled("T");
  // The easing: a button with its plot; opens the grid of all 33 (Ctrl+E).
  const bool eased = key.interpolation == core::Interpolation::kEasing;
  std::string label = eased ? Title(core::EasingName(key.easing)) : std::string("Easing...");
  if (ImGui::Button((label + "##easing").c_str(), ImVec2(110, 0))) open_easing_ = true;
  PublishItemAnchor(s, "strip.easing");
  if (eased) {
    const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
    ImGui::SameLine();
    const ImVec2 p = ImGui::GetCursorScreenPos();
    ImGui::Dummy(ImVec2(40, hi.y - lo.y));
    DrawShape(ImGui::GetWindowDrawList(), p, ImVec2(p.x + 40, p.y + hi.y - lo.y),
              EasingSamples(key.easing, 32), kPlotLine, 1.2f);
  } else {
    ImGui::SameLine();
    ImGui::TextDisabled("Ctrl+E");
  }
}

void CurveEditor::ApplyInterpolation(EditorState& s, core::Interpolation interpolation,
                                     core::Easing easing) {
  const core::Clip* clip = s.CurrentClip();
  if (clip == nullptr) return;
  if (s.selected_keys.empty()) {
    s.LogError("Select keys in the curve editor first");
    return;
  }
  std::unique_ptr<core::Command> c =
      SetInterpolationCommand(*clip, s.current_clip, s.selected_keys, interpolation, easing);
  if (c) s.Execute(std::move(c));
}

void CurveEditor::ApplyHandleType(EditorState& s, core::HandleType type) {
  const core::Clip* clip = s.CurrentClip();
  if (clip == nullptr) return;
  if (s.selected_keys.empty()) {
    s.LogError("Select keys in the curve editor first");
    return;
  }
  KeyEdit e = SetKeyHandleType(*clip, s.current_clip, s.selected_keys, HandleSide::kBoth, type);
  if (e.command) {
    s.Execute(std::move(e.command));
  } else if (!e.error.empty()) {
    s.LogError(e.error);
  }
}

void CurveEditor::DeleteSelected(EditorState& s) {
  if (s.selected_keys.empty()) return;
  // Highest index first, so the earlier removals do not shift the later.
  std::vector<core::KeyRef> refs = s.selected_keys;
  std::sort(refs.begin(), refs.end(), [](const core::KeyRef& a, const core::KeyRef& b) {
    return a.channel != b.channel ? a.channel < b.channel : a.key > b.key;
  });
  std::vector<std::unique_ptr<core::Command>> commands;
  for (const core::KeyRef& r : refs) {
    commands.push_back(core::RemoveKeyCommand(s.current_clip, r.channel, r.key));
  }
  s.selected_keys.clear();
  s.Execute(core::MacroCommand("Delete keys", std::move(commands)));
}

void CurveEditor::DrawPopups(EditorState& s) {
  ImGuiIO& io = ImGui::GetIO();
  const core::Clip* clip = s.CurrentClip();
  // Keys over the curve editor, as Blender's Graph Editor (its own area).
  const bool over = s.curve_editor_hovered && !io.WantTextInput &&
                    !ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId);
  if (over) {
    if (KeyPressed(Key::kT, false) && !io.KeyCtrl) open_interp_ = true;
    if (KeyPressed(Key::kE, false) && io.KeyCtrl) open_easing_ = true;
    if (KeyPressed(Key::kV, false) && !io.KeyCtrl) open_handles_ = true;
    if (KeyPressed(Key::kHome, false)) fitted_ = false;  // refit this frame
    if (KeyPressed(Key::kDelete, false) || KeyPressed(Key::kX, false)) {
      DeleteSelected(s);
    }
    if (KeyPressed(Key::kA, false) && clip != nullptr) {
      s.selected_keys.clear();
      if (!io.KeyAlt) {
        for (const Channel& c : Channels(s)) {
          if (!c.visible || c.shown.curve == nullptr) continue;
          for (int k = 0; k < c.shown.curve->KeyCount(); ++k) {
            s.selected_keys.push_back({c.shown.channel, k});
          }
        }
      }
    }
  }
  if (open_interp_) ImGui::OpenPopup("##curve_interp");
  if (open_easing_) ImGui::OpenPopup("##curve_easing");
  if (open_handles_) ImGui::OpenPopup("##curve_handles");
  if (open_context_) ImGui::OpenPopup("##curve_context");
  open_interp_ = open_easing_ = open_handles_ = open_context_ = false;
  if (clip == nullptr) return;

  // Curve::key returns a copy (a sampled capture has no Key to point at).
  std::optional<core::Key> active_key;
  if (active_.channel >= 0 && active_.channel < static_cast<int>(clip->channels.size()) &&
      active_.key < clip->channels[active_.channel].curve.KeyCount()) {
    active_key = clip->channels[active_.channel].curve.key(active_.key);
  }
  const core::Key* key = active_key ? &*active_key : nullptr;
  const core::EasingMode mode = key && key->interpolation == core::Interpolation::kEasing
                                    ? key->easing.mode
                                    : core::EasingMode::kInOut;
  // Blender's T menu: the interpolation modes, then the easing families.
  auto interpolation_menu = [&]() {
    ImGui::TextDisabled("Interpolation");
    for (core::Interpolation i : {core::Interpolation::kConstant, core::Interpolation::kLinear,
                                  core::Interpolation::kBezier}) {
      std::string label = Title(ui::InterpolationName(i));
      if (ShapeItem(s, label.c_str(), std::string("menu.interp:") + ui::InterpolationName(i),
                    InterpolationSamples(i, 32), key && key->interpolation == i)) {
        ApplyInterpolation(s, i, {});
        ImGui::CloseCurrentPopup();
      }
    }
    ImGui::Separator();
    ImGui::TextDisabled("Easing (%s)", Title(core::EasingModeName(mode)).c_str());
    for (int f = 1; f <= static_cast<int>(core::EasingFamily::kBounce); ++f) {
      const core::Easing e{static_cast<core::EasingFamily>(f), mode};
      std::string family(core::EasingFamilyName(e.family));
      std::string label = Title(family);
      if (ShapeItem(
              s, label.c_str(), "menu.interp:" + family, EasingSamples(e, 32),
              key && key->interpolation == core::Interpolation::kEasing && key->easing == e)) {
        ApplyInterpolation(s, core::Interpolation::kEasing, e);
        ImGui::CloseCurrentPopup();
      }
    }
  };
  // All 33 easings: a row per family, a column per mode, each cell a plot.
  auto easing_grid = [&]() {
    ImGui::TextDisabled("Easing  (hover for a larger plot)");
    if (!ImGui::BeginTable("##easings", 4, ImGuiTableFlags_SizingFixedFit)) return;
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    for (const char* m : {"In", "Out", "In-out"}) {
      ImGui::TableNextColumn();
      ImGui::TextDisabled("%s", m);
    }
    for (int f = 0; f <= static_cast<int>(core::EasingFamily::kBounce); ++f) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(
          Title(core::EasingFamilyName(static_cast<core::EasingFamily>(f))).c_str());
      for (int m = 0; m < 3; ++m) {
        ImGui::TableNextColumn();
        const core::Easing e{static_cast<core::EasingFamily>(f), static_cast<core::EasingMode>(m)};
        const std::string name = core::EasingName(e);
        const bool current =
            key && key->interpolation == core::Interpolation::kEasing && key->easing == e;
        ImGui::PushID(name.c_str());
        const bool clicked = ImGui::Selectable("##e", current, 0, ImVec2(50, 22));
        PublishItemAnchor(s, "menu.easing:" + name);
        const bool hovered = ImGui::IsItemHovered();
        const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
        DrawShape(ImGui::GetWindowDrawList(), ImVec2(lo.x + 2, lo.y + 1),
                  ImVec2(hi.x - 2, hi.y - 1), EasingSamples(e, 28),
                  current ? kSelectedKey : kPlotLine, 1.3f);
        if (hovered) {
          char note[48];
          std::snprintf(note, sizeof(note), "deviation from linear %.3f", core::EasingDeviation(e));
          ShapeTooltip(name, EasingSamples(e, 64), note);
        }
        if (clicked) {
          ApplyInterpolation(s, core::Interpolation::kEasing, e);
          ImGui::CloseCurrentPopup();
        }
        ImGui::PopID();
      }
    }
    ImGui::EndTable();
  };
  // Blender's V menu: both handles of every selected key; vector and auto
  // types are resolved by the curve (core::Curve::RecalculateHandles).
  auto handle_menu = [&]() {
    ImGui::TextDisabled("Handle type");
    for (core::HandleType t :
         {core::HandleType::kFree, core::HandleType::kAligned, core::HandleType::kVector,
          core::HandleType::kAuto, core::HandleType::kAutoClamped}) {
      const bool current = key && key->left_type == t && key->right_type == t;
      if (ImGui::MenuItem(HandleTypeLabel(t), nullptr, current, !s.selected_keys.empty())) {
        ApplyHandleType(s, t);
        ImGui::CloseCurrentPopup();
      }
      PublishItemAnchor(s, "menu.handle:" + std::string(core::HandleTypeName(t)));
      if (ImGui::IsItemHovered()) {
        static constexpr const char* kWhat[] = {
            "Handles move independently", "Handles stay in line through the key",
            "Each handle points a third of the way to its neighbour key",
            "Smooth, from the neighbours", "Smooth, flat at peaks: never overshoots the keys"};
        ImGui::SetTooltip("%s", kWhat[static_cast<int>(t)]);
      }
    }
  };
  if (ImGui::BeginPopup("##curve_handles")) {
    if (KeyPressed(Key::kEscape, false)) ImGui::CloseCurrentPopup();
    handle_menu();
    ImGui::EndPopup();
  }
  if (ImGui::BeginPopup("##curve_interp")) {
    if (KeyPressed(Key::kEscape, false)) ImGui::CloseCurrentPopup();
    interpolation_menu();
    ImGui::EndPopup();
  }
  if (ImGui::BeginPopup("##curve_easing")) {
    if (KeyPressed(Key::kEscape, false)) ImGui::CloseCurrentPopup();
    easing_grid();
    ImGui::EndPopup();
  }
  if (ImGui::BeginPopup("##curve_context")) {
    if (KeyPressed(Key::kEscape, false)) ImGui::CloseCurrentPopup();
    const int n = static_cast<int>(s.selected_keys.size());
    ImGui::TextDisabled(n == 1 ? "1 key" : "%d keys", n);
    if (ImGui::BeginMenu("Interpolation          T")) {
      interpolation_menu();
      ImGui::EndMenu();
    }
    PublishItemAnchor(s, "menu.context:interpolation");
    if (ImGui::BeginMenu("Easing            Ctrl+E")) {
      easing_grid();
      ImGui::EndMenu();
    }
    PublishItemAnchor(s, "menu.context:easing");
    if (ImGui::BeginMenu("Handle type            V")) {
      handle_menu();
      ImGui::EndMenu();
    }
    PublishItemAnchor(s, "menu.context:handles");
    ImGui::Separator();
    if (ImGui::MenuItem("Frame all", "Home")) fitted_ = false;
    if (ImGui::MenuItem("Delete keys", "X", false, n > 0)) DeleteSelected(s);
    ImGui::EndPopup();
  }
}

}  // namespace kinevo::ui
