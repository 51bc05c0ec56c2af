#include "ui/panels/key_properties.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/curve/curve_names.h"
#include "ui/edit/key_edits.h"
#include "ui/panels/curve_editor.h"
#include "ui/panels/panel.h"

namespace kinevo::ui {
namespace {

constexpr float kLabelWidth = 92.0f;
constexpr core::HandleType kHandleTypes[] = {core::HandleType::kFree, core::HandleType::kAligned,
                                             core::HandleType::kVector, core::HandleType::kAuto,
                                             core::HandleType::kAutoClamped};

// "quad" -> "Quad", "in_out" -> "In-out".
std::string Title(std::string_view name) {
  std::string out(name);
  for (char& c : out) c = c == '_' ? '-' : c;
  if (!out.empty() && out[0] >= 'a' && out[0] <= 'z')
    out[0] = static_cast<char>(out[0] - 'a' + 'A');
  return out;
}

// A row of the section's two-column table: the label, right-aligned, with a
// tooltip; the field that follows fills the second column.
void Row(const char* label, const char* tooltip) {
  ImGui::TableNextRow();
  ImGui::TableNextColumn();
  ImGui::AlignTextToFramePadding();
  const float w = ImGui::CalcTextSize(label).x;
  ImGui::SetCursorPosX(ImGui::GetCursorPosX() + std::max(0.0f, kLabelWidth - 8.0f - w));
  ImGui::TextDisabled("%s", label);
  if (tooltip != nullptr && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", tooltip);
  ImGui::TableNextColumn();
  ImGui::SetNextItemWidth(-1.0f);
}

void Tooltip(const char* text) {
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("%s", text);
}

}  // namespace

void KeyProperties::Report(EditorState& s, const std::string& error, bool refused) {
  if (error.empty() || error == reported_) return;
  reported_ = error;
  if (refused) {
    s.LogError(error);
  } else {
    s.Log(error);
  }
}

template <typename Make>
void KeyProperties::Live(EditorState& s, const char* field, bool changed, Make make) {
  if (ImGui::IsItemActivated()) {
    if (live_.active()) live_.Finish(s);
    live_field_ = field;
    reported_.clear();
  }
  if (changed && live_field_ == field) {
    live_.Update(s, nullptr);  // back to the project as the field found it
    KeyEdit e = make();
    Report(s, e.error, e.command == nullptr);
    if (e.command) live_.Update(s, std::move(e.command));
  }
  if (ImGui::IsItemDeactivated() && live_field_ == field) {
    live_.Finish(s);
    live_field_.clear();
  }
}

void KeyProperties::CommitFrame(EditorState& s, core::KeyRef key, int frame) {
  const core::Clip* clip = s.CurrentClip();
  if (clip == nullptr) return;
  // A click elsewhere commits the typed frame, and that click may have
  // selected another key first: the typed frame still moves the key it was
  // typed for, and the new selection stays as the animator made it.
  const bool selected =
      std::find(s.selected_keys.begin(), s.selected_keys.end(), key) != s.selected_keys.end();
  KeyEdit e = SetKeyFrame(*clip, s.current_clip, s.selected_keys, key, frame);
  if (!e.command) {
    if (!e.error.empty()) s.LogError(e.error);
    return;
  }
  if (!s.Execute(std::move(e.command))) return;
  if (!selected) e.selection.pop_back();
  s.selected_keys = std::move(e.selection);
}

void KeyProperties::Draw(EditorState& s) {
  const core::Clip* clip = s.CurrentClip();
  if (clip == nullptr || s.selected_keys.empty()) return;
  const core::KeyRef active = s.selected_keys.back();
  if (active.channel < 0 || active.channel >= static_cast<int>(clip->channels.size()) ||
      active.key < 0 || active.key >= clip->channels[active.channel].curve.KeyCount()) {
    return;
  }
  const int n = static_cast<int>(s.selected_keys.size());
  const std::string header =
      n == 1 ? std::string("Key###key_props") : "Key  (" + std::to_string(n) + " keys)###key_props";
  if (!ImGui::CollapsingHeader(header.c_str(), ImGuiTreeNodeFlags_DefaultOpen)) return;
  PublishItemAnchor(s, "inspector.key.header");
  const std::string all = n == 1   ? ""
                          : n == 2 ? "\nApplies to both selected keys."
                                   : "\nApplies to all " + std::to_string(n) + " selected keys.";

  const core::Channel& channel = clip->channels[active.channel];
  const core::Key key = channel.curve.key(active.key);  // a copy: edits below replace the curve
  const float scale = ChannelDisplayScale(s.project, *clip, active.channel);
  const bool degrees = scale != 1.0f;
  // Environment channels (a box height, a sound level) carry their own unit.
  const bool metres = !degrees && channel.kind == core::ChannelKind::kDof;
  const char* unit_format = degrees ? "%.2f°" : metres ? "%.3f m" : "%.3f";
  const float rate = clip->frame_rate;

  ImGui::PushID("key_props");
  if (!ImGui::BeginTable("##key", 2, ImGuiTableFlags_SizingFixedFit)) {
    ImGui::PopID();
    return;
  }
  ImGui::TableSetupColumn("label", ImGuiTableColumnFlags_WidthFixed, kLabelWidth);
  ImGui::TableSetupColumn("field", ImGuiTableColumnFlags_WidthStretch);

  // Channel.
  Row("Channel", "The curve of the active key (the last one selected)");
  const ImVec4 orange(kSelectionColor.r, kSelectionColor.g, kSelectionColor.b, 1.0f);
  ImGui::TextColored(orange, "%s", channel.target.c_str());
  char which[32];
  std::snprintf(which, sizeof(which), "key %d of %d", active.key + 1, channel.curve.KeyCount());
  // A long channel name pushes the key's place onto its own line.
  const float room = ImGui::GetContentRegionAvail().x - ImGui::GetItemRectSize().x;
  if (ImGui::CalcTextSize(which).x + ImGui::GetStyle().ItemSpacing.x <= room) ImGui::SameLine();
  ImGui::TextDisabled("%s", which);

  // Frame: typed (Enter or a click elsewhere moves the key), or one frame at a time.
  Row("Frame", "The active key's frame; only the active key moves");
  // A key off the frame grid (an imported capture at another rate) shows its
  // fractional frame; a typed frame, or an arrow, puts it on a whole frame.
  const float exact = key.time * rate;
  const bool on_frame = std::abs(exact - std::round(exact)) < 1e-3f;
  const int prev_frame =
      on_frame ? static_cast<int>(std::lround(exact)) - 1 : static_cast<int>(std::floor(exact));
  const int next_frame =
      on_frame ? static_cast<int>(std::lround(exact)) + 1 : static_cast<int>(std::ceil(exact));
  const float arrow = ImGui::GetFrameHeight();
  const float spacing = ImGui::GetStyle().ItemInnerSpacing.x;
  if (ImGui::ArrowButton("##frame_prev", ImGuiDir_Left)) CommitFrame(s, active, prev_frame);
  PublishItemAnchor(s, "inspector.key.frame_prev");
  Tooltip("One frame earlier");
  ImGui::SameLine(0.0f, spacing);
  ImGui::SetNextItemWidth(std::max(40.0f, ImGui::GetContentRegionAvail().x - arrow - spacing));
  float frame = on_frame ? std::round(exact) : exact;
  const bool frame_changed =
      ImGui::InputFloat("##frame", &frame, 0.0f, 0.0f, on_frame ? "%.0f" : "%.2f");
  PublishItemAnchor(s, "inspector.key.frame");
  if (ImGui::IsItemActivated()) {
    pending_key_ = active;
    pending_from_ = pending_frame_ = frame;
  }
  if (frame_changed) pending_frame_ = frame;
  // Escape, or Enter on the text as it was, moves nothing.
  if (ImGui::IsItemDeactivatedAfterEdit() && std::abs(pending_frame_ - pending_from_) > 1e-4f) {
    CommitFrame(s, pending_key_, static_cast<int>(std::lround(pending_frame_)));
  }
  Tooltip(
      "Type a frame and press Enter to move the key there (keys sit on whole frames).\nA frame "
      "holding another key of this curve is refused.");
  ImGui::SameLine(0.0f, spacing);
  if (ImGui::ArrowButton("##frame_next", ImGuiDir_Right)) CommitFrame(s, active, next_frame);
  PublishItemAnchor(s, "inspector.key.frame_next");
  Tooltip("One frame later");

  // Value.
  Row("Value", degrees  ? "In degrees, as the DOF sliders show it"
               : metres ? "In metres"
                        : "In the channel's own unit");
  float value = key.value * scale;
  const bool value_changed =
      ImGui::DragFloat("##value", &value, degrees ? 0.1f : 0.001f, 0.0f, 0.0f, unit_format);
  PublishItemAnchor(s, "inspector.key.value");
  Live(s, "value", value_changed,
       [&] { return SetKeyValue(s.project, s.current_clip, s.selected_keys, active, value); });
  Tooltip(("Drag to change, double-click or Ctrl+click to type." + all).c_str());

  // Interpolation and easing: the segment leaving the key.
  Row("Interpolation", "How the curve runs from this key to the next");
  const std::string interp_title = Title(core::InterpolationName(key.interpolation));
  if (ImGui::BeginCombo("##interp", interp_title.c_str())) {
    for (const core::EnumName<core::Interpolation>& e : core::kInterpolationNames) {
      const std::string label = Title(e.name);
      if (ImGui::Selectable(label.c_str(), key.interpolation == e.value)) {
        core::Easing easing = key.easing;
        if (e.value == core::Interpolation::kEasing &&
            easing.family == core::EasingFamily::kLinear) {
          easing = {core::EasingFamily::kQuad, core::EasingMode::kInOut};
        }
        if (auto c = SetInterpolationCommand(*s.CurrentClip(), s.current_clip, s.selected_keys,
                                             e.value, easing)) {
          s.Execute(std::move(c));
        }
      }
      PublishItemAnchor(s, "inspector.key.interp:" + std::string(e.name));
    }
    ImGui::EndCombo();
  }
  PublishItemAnchor(s, "inspector.key.interp");
  Tooltip(("Constant, linear, bezier or a named easing (T over the curve editor)." + all).c_str());

  Row("Easing", "The easing function, when Interpolation is Easing (Ctrl+E shows them all)");
  const bool eased = key.interpolation == core::Interpolation::kEasing;
  ImGui::BeginDisabled(!eased);
  const float half = (ImGui::GetContentRegionAvail().x - spacing) * 0.5f;
  auto set_easing = [&](core::Easing easing) {
    if (auto c = SetInterpolationCommand(*s.CurrentClip(), s.current_clip, s.selected_keys,
                                         core::Interpolation::kEasing, easing)) {
      s.Execute(std::move(c));
    }
  };
  ImGui::SetNextItemWidth(half);
  const std::string family = eased ? Title(core::EasingFamilyName(key.easing.family)) : "-";
  if (ImGui::BeginCombo("##easing_family", family.c_str())) {
    for (int f = 0; f <= static_cast<int>(core::EasingFamily::kBounce); ++f) {
      const auto fam = static_cast<core::EasingFamily>(f);
      const std::string name(core::EasingFamilyName(fam));
      if (ImGui::Selectable(Title(name).c_str(), key.easing.family == fam)) {
        set_easing({fam, key.easing.mode});
      }
      PublishItemAnchor(s, "inspector.key.easing_family:" + name);
    }
    ImGui::EndCombo();
  }
  PublishItemAnchor(s, "inspector.key.easing_family");
  Tooltip(eased ? ("The easing family." + all).c_str()
                : "Set Interpolation to Easing first (or press Ctrl+E over the curve editor)");
  ImGui::SameLine(0.0f, spacing);
  ImGui::SetNextItemWidth(-1.0f);
  const std::string mode = eased ? Title(core::EasingModeName(key.easing.mode)) : "-";
  if (ImGui::BeginCombo("##easing_mode", mode.c_str())) {
    for (int m = 0; m < 3; ++m) {
      const auto md = static_cast<core::EasingMode>(m);
      const std::string name(core::EasingModeName(md));
      if (ImGui::Selectable(Title(name).c_str(), key.easing.mode == md)) {
        set_easing({key.easing.family, md});
      }
      PublishItemAnchor(s, "inspector.key.easing_mode:" + name);
    }
    ImGui::EndCombo();
  }
  PublishItemAnchor(s, "inspector.key.easing_mode");
  Tooltip(eased ? ("Ease in, out, or both." + all).c_str()
                : "Set Interpolation to Easing first (or press Ctrl+E over the curve editor)");
  ImGui::EndDisabled();

  // Handles: the type (all selected keys), then where the handle is.
  for (const bool left : {true, false}) {
    const char* side = left ? "left" : "right";
    const core::HandleType type = left ? key.left_type : key.right_type;
    ImGui::PushID(side);
    Row(left ? "Left handle" : "Right handle",
        left ? "The handle shaping the segment arriving at the key"
             : "The handle shaping the segment leaving the key");
    if (ImGui::BeginCombo("##type", HandleTypeLabel(type))) {
      for (core::HandleType t : kHandleTypes) {
        if (ImGui::Selectable(HandleTypeLabel(t), t == type)) {
          KeyEdit e = SetKeyHandleType(*s.CurrentClip(), s.current_clip, s.selected_keys,
                                       left ? HandleSide::kLeft : HandleSide::kRight, t);
          if (e.command) s.Execute(std::move(e.command));
        }
        PublishItemAnchor(s, "inspector.key." + std::string(side) +
                                 "_type:" + std::string(core::HandleTypeName(t)));
      }
      ImGui::EndCombo();
    }
    PublishItemAnchor(s, "inspector.key." + std::string(side) + "_type");
    Tooltip(("Free and Aligned handles are placed by you; Vector, Auto and Auto Clamped by the "
             "curve (V over the curve editor sets both sides)." +
             all)
                .c_str());

    Row("", nullptr);
    const bool computed = HandleTypeComputed(type);
    const glm::vec2 h = left ? key.left_handle : key.right_handle;
    float offset = (h.x - key.time) * rate;
    float hv = h.y * scale;
    ImGui::BeginDisabled(computed);
    ImGui::SetNextItemWidth(half);
    const bool offset_changed = ImGui::DragFloat("##offset", &offset, 0.05f, left ? -1e6f : 0.0f,
                                                 left ? 0.0f : 1e6f, "%+.2f fr");
    PublishItemAnchor(s, "inspector.key." + std::string(side) + "_frame");
    const std::string offset_field = std::string(side) + "_frame";
    Live(s, offset_field.c_str(), offset_changed,
         [&] { return SetKeyHandle(s.project, s.current_clip, active, left, offset, hv); });
    Tooltip(computed ? "Placed by the curve: choose Free or Aligned to move it"
                     : "Frames from the key (drag, or double-click to type)");
    ImGui::SameLine(0.0f, spacing);
    ImGui::SetNextItemWidth(-1.0f);
    const bool hv_changed =
        ImGui::DragFloat("##hvalue", &hv, degrees ? 0.1f : 0.001f, 0.0f, 0.0f, unit_format);
    PublishItemAnchor(s, "inspector.key." + std::string(side) + "_value");
    const std::string value_field = std::string(side) + "_value";
    Live(s, value_field.c_str(), hv_changed,
         [&] { return SetKeyHandle(s.project, s.current_clip, active, left, offset, hv); });
    Tooltip(computed
                ? "Placed by the curve: choose Free or Aligned to move it"
                : (degrees ? "The handle's value in degrees" : "The handle's value in metres"));
    ImGui::EndDisabled();
    ImGui::PopID();
  }
  ImGui::EndTable();
  ImGui::PopID();
}

}  // namespace kinevo::ui
