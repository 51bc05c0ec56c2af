#include "ui/panels/pad_panel.h"

// Section index: Draw (the window); the toolbar; the canvas (the pen, the
// strokes, the draw-ahead, the legend, the published values).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "imgui.h"
#include "ui/pad/live_drive.h"
#include "ui/panels/panel.h"

namespace kinevo::ui {

namespace {

constexpr float kPi = 3.14159265f;
// The three inks: the user's white (fading to grey), the draw-ahead's cyan,
// the autopilot's orange; far apart in hue so the three read at a glance.
constexpr int kUserInk[3] = {235, 235, 240};
constexpr int kAheadInk[3] = {70, 215, 255};
constexpr int kAutoInk[3] = {255, 150, 50};
const ImVec4 kDim(0.6f, 0.6f, 0.62f, 1.0f);

ImU32 Ink(const int (&rgb)[3], float brightness, float alpha) {
  auto c = [brightness](int v) { return static_cast<int>(std::lround(v * brightness)); };
  return IM_COL32(c(rgb[0]), c(rgb[1]), c(rgb[2]),
                  static_cast<int>(std::lround(255.0f * std::clamp(alpha, 0.0f, 1.0f))));
}

// A stroke point `age` seconds old of a pad fading over `fade` seconds:
// full ink for the first 40 %, then towards grey and transparent, so a line
// is gone when the pad drops it.
ImU32 StrokeInk(bool autopilot, double age, double fade) {
  const float u = static_cast<float>(std::clamp(age / fade, 0.0, 1.0));
  const float alpha = std::min(1.0f, 1.65f * (1.0f - u));
  if (autopilot) return Ink(kAutoInk, 1.0f - 0.45f * u, alpha);
  return Ink(kUserInk, 1.0f - 0.6f * u, alpha);
}

}  // namespace

void PadPanel::Draw(EditorState& s, float dt) {
  if (!s.pad_open) return;
  const EditorLayout& l = s.layout;
  // Over the viewport and the timeline, left-aligned: the canvas wants
  // height more than the timeline does while the user draws.
  const float w = std::min(660.0f, l.view_size.x - 16.0f);
  const float h = std::min(700.0f, l.view_size.y + l.timeline_h - 16.0f);
  ImGui::SetNextWindowPos(ImVec2(l.view_pos.x + 8, l.view_pos.y + 8), ImGuiCond_Appearing);
  ImGui::SetNextWindowSize(ImVec2(w, std::max(h, 240.0f)), ImGuiCond_Appearing);
  ImGui::SetNextWindowBgAlpha(0.98f);
  if (!ImGui::Begin("Draw-ahead pad", &s.pad_open,
                    ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoScrollbar)) {
    ImGui::End();
    return;
  }
  DrawToolbar(s);
  DrawDriveBar(s);
  DrawCanvas(s, dt);
  ImGui::End();
}

// ---- The toolbar --------------------------------------------------------------------

void PadPanel::DrawToolbar(EditorState& s) {
  DrawAheadPad& pad = s.pad();
  bool autopilot = pad.autopilot();
  if (ImGui::Checkbox("Autopilot", &autopilot)) pad.set_autopilot(autopilot);
  PublishItemAnchor(s, "pad.autopilot");
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip("With the pen up, the pad draws on its own, continuing what it learned");
  }
  ImGui::SameLine();
  if (ImGui::Button("Clear")) pad.Clear();
  PublishItemAnchor(s, "pad.clear");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Clears the canvas; what was learned stays");
  ImGui::SameLine();
  if (ImGui::Button("Train (forget)")) pad.Train();
  PublishItemAnchor(s, "pad.train");
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip("Forgets everything learned and clears the canvas: training starts over");
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(110);
  if (ImGui::BeginCombo("##completer", pad.completer_name().c_str())) {
    for (const char* name : DrawAheadPad::CompleterNames()) {
      if (ImGui::Selectable(name, pad.completer_name() == name)) pad.SetCompleter(name);
      PublishItemAnchor(s, std::string("pad.completer:") + name);
    }
    ImGui::EndCombo();
  }
  PublishItemAnchor(s, "pad.completer");
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip(
        "Who draws ahead: mogen (the generator), nearest (motion matching), linear, hold.\n"
        "Switching relearns the same drawing.");
  }
  ImGui::SameLine();
  const int patterns = pad.Patterns();
  if (patterns > 0) {
    ImGui::TextColored(kDim, "learned %.1f s, %d patterns  %.2f ms", pad.learned_seconds(),
                       patterns, tick_ms_);
  } else {
    ImGui::TextColored(kDim, "learned %.1f s  %.2f ms", pad.learned_seconds(), tick_ms_);
  }
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip(
        "Seconds of your drawing learned since the last Train; the generator's stored\n"
        "patterns; the cost of the last frame's steps and its prediction of the next second");
  }
}

// ---- What the pen drives ---------------------------------------------------------

void PadPanel::DrawDriveBar(EditorState& s) {
  const auto& chars = s.project.scene.characters;
  const PadDrive& drive = s.pad_drive;
  int character = drive.character();
  if (character < 0 || character >= static_cast<int>(chars.size())) {
    character = chars.empty() ? -1 : 0;
  }
  const auto targets = PadTargets();
  int current = 0;
  for (size_t k = 0; k < targets.size(); ++k) {
    if (targets[k] == drive.target()) current = static_cast<int>(k);
  }
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted("Drives");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(110);
  if (ImGui::BeginCombo("##drive", PadTargetName(drive.target()))) {
    for (size_t k = 0; k < targets.size(); ++k) {
      const char* name = PadTargetName(targets[k]);
      if (ImGui::Selectable(name, static_cast<int>(k) == current)) {
        SetPadDrive(s, static_cast<int>(k), character);
      }
      std::string anchor = std::string("pad.drive:") + name;
      std::replace(anchor.begin(), anchor.end(), ' ', '_');  // scripts read one word
      PublishItemAnchor(s, anchor);
    }
    ImGui::EndCombo();
  }
  PublishItemAnchor(s, "pad.drive");
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip(
        "What the pen moves live: a hand's IK target (the canvas is a plane in front of the\n"
        "chest, seen from the front, two arm reaches wide) or the hips' path (the canvas is the "
        "ground from above,\n"
        "6 m square). MoGen's Train and Supervise take it as your input; Record keys it.");
  }
  if (chars.size() > 1) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(110);
    const char* shown = character >= 0 ? chars[static_cast<size_t>(character)].name.c_str() : "";
    if (ImGui::BeginCombo("##drive_character", shown)) {
      for (size_t c = 0; c < chars.size(); ++c) {
        if (ImGui::Selectable(chars[c].name.c_str(), static_cast<int>(c) == character)) {
          SetPadDrive(s, current, static_cast<int>(c));
        }
        PublishItemAnchor(s, "pad.drive.character:" + chars[c].name);
      }
      ImGui::EndCombo();
    }
    PublishItemAnchor(s, "pad.drive.character");
  }
  if (drive.target() == PadTarget::kNone) return;
  // Its own row: a narrow pad still shows where the point comes from.
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted("from");
  ImGui::SameLine();
  int source = s.drive_source == EditorState::DriveSource::kGamepad ? 1 : 0;
  if (ImGui::RadioButton("pen", &source, 0)) s.drive_source = EditorState::DriveSource::kPen;
  PublishItemAnchor(s, "pad.drive.pen");
  ImGui::SameLine();
  if (ImGui::RadioButton("gamepad", &source, 1)) {
    s.drive_source = EditorState::DriveSource::kGamepad;
  }
  PublishItemAnchor(s, "pad.drive.gamepad");
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip("The left stick moves the drive point (%.2f of the canvas per second)",
                      kStickSpeed);
  }
  // (SameLine only before an item: a dangling one would put the canvas on this row.)
  if (source == 1) {
    ImGui::SameLine();
    ImGui::TextColored(kDim, s.gamepad.connected ? "connected" : "no gamepad");
  } else if (drive.target() != PadTarget::kNone && !s.live_drive.empty()) {
    ImGui::SameLine();
    ImGui::TextColored(kDim, "%zu DOFs driven", s.live_drive.size());
  }
  if (drive.target() == PadTarget::kRightHand || drive.target() == PadTarget::kLeftHand) {
    if (!s.live_drive.empty() && drive.last_error() <= 0.01f) {
      PublishItemAnchor(s, "pad.drive.reached");  // the hand is on its target within 1 cm
    }
  }
}

// ---- The canvas ---------------------------------------------------------------------

void PadPanel::DrawCanvas(EditorState& s, float dt) {
  DrawAheadPad& pad = s.pad();
  const float legend_h = ImGui::GetTextLineHeightWithSpacing() + 4.0f;
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float side = std::max(64.0f, std::min(avail.x, avail.y - legend_h));
  const ImVec2 lo = ImGui::GetCursorScreenPos();
  const ImVec2 hi(lo.x + side, lo.y + side);
  ImGui::InvisibleButton("##pad.canvas", ImVec2(side, side));
  PublishItemAnchor(s, "pad.canvas");
  const bool active = ImGui::IsItemActive(), hovered = ImGui::IsItemHovered();

  // The pen: pressed on the canvas (an active InvisibleButton keeps the
  // drag even when the pointer leaves it; the pad clamps to the edge).
  const ImVec2 m = ImGui::GetIO().MousePos;
  PenSample pen;
  pen.over = (hovered || active) && ImGui::IsMousePosValid(&m);
  pen.down = active && ImGui::IsMouseDown(ImGuiMouseButton_Left);
  pen.pos = glm::vec2((m.x - lo.x) / side, (m.y - lo.y) / side);
  const int64_t steps_before = pad.step_count();
  const auto start = std::chrono::steady_clock::now();
  pad.Tick(dt, pen);
  if (pad.step_count() != steps_before) {
    const float ms =
        std::chrono::duration<float, std::milli>(std::chrono::steady_clock::now() - start).count();
    tick_ms_ = tick_ms_ == 0.0f ? ms : 0.8f * tick_ms_ + 0.2f * ms;
  }

  auto at = [&](glm::vec2 p) { return ImVec2(lo.x + p.x * side, lo.y + p.y * side); };
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->PushClipRect(lo, hi, true);
  dl->AddRectFilled(lo, hi, IM_COL32(24, 25, 29, 255), 4.0f);
  for (int k = 1; k < 8; ++k) {  // a faint grid, as paper for the eye
    const float f = static_cast<float>(k) / 8.0f;
    dl->AddLine(at({f, 0.0f}), at({f, 1.0f}), IM_COL32(44, 46, 52, 255));
    dl->AddLine(at({0.0f, f}), at({1.0f, f}), IM_COL32(44, 46, 52, 255));
  }
  for (int k = 0; k < 16; ++k) {
    const float a = 2.0f * kPi * static_cast<float>(k) / 16.0f;
    PublishAnchor(s, "pad.ring:" + std::to_string(k),
                  at({0.5f + 0.3f * std::cos(a), 0.5f + 0.3f * std::sin(a)}));
  }

  const double now = pad.clock(), fade = pad.settings().fade_seconds;
  for (const PadStroke& stroke : pad.strokes()) {
    const std::vector<PadPoint>& p = stroke.points;
    if (p.size() == 1) {
      dl->AddCircleFilled(at(p[0].pos), 1.5f, StrokeInk(stroke.autopilot, now - p[0].time, fade));
    }
    for (size_t i = 1; i < p.size(); ++i) {
      dl->AddLine(at(p[i - 1].pos), at(p[i].pos),
                  StrokeInk(stroke.autopilot, now - p[i].time, fade), 2.5f);
    }
  }

  // The draw-ahead: from the pen (the user's or the autopilot's) through the
  // predicted steps with the pen down, fading over the predicted second.
  const std::vector<PadPrediction>& ahead = pad.prediction();
  const float span = static_cast<float>(std::max(pad.settings().predict_seconds, 1e-3));
  const PadStepKind kind = pad.last_step();
  bool from_pen =
      (kind == PadStepKind::kUser || kind == PadStepKind::kAutopilot) && !pad.strokes().empty();
  glm::vec2 previous = from_pen ? pad.strokes().back().points.back().pos : glm::vec2(0.0f);
  int ahead_down = 0;
  glm::vec2 ahead_end(0.0f);
  // Where the pad expects the pen to move lifted, the line is thin and faint:
  // the user sees where the next stroke will start.
  bool have_previous = from_pen || kind == PadStepKind::kLift;
  if (kind == PadStepKind::kLift) previous = pen.pos;
  for (const PadPrediction& p : ahead) {
    const float fade_ahead = 1.0f - 0.8f * p.ahead / span;
    if (have_previous) {
      if (p.down && from_pen) {
        dl->AddLine(at(previous), at(p.pos), Ink(kAheadInk, 1.0f, fade_ahead),
                    3.0f - 1.5f * p.ahead / span);
      } else {
        dl->AddLine(at(previous), at(p.pos), Ink(kAheadInk, 0.8f, 0.35f * fade_ahead), 1.0f);
      }
    }
    if (p.down) {
      ++ahead_down;
      ahead_end = p.pos;
    }
    from_pen = p.down;
    have_previous = true;
    previous = p.pos;
  }
  if (kind == PadStepKind::kAutopilot) {
    const ImVec2 c = at(pad.autopilot_pen());
    if (pad.autopilot_pen_down()) {
      dl->AddCircleFilled(c, 5.0f, Ink(kAutoInk, 1.0f, 1.0f));
    } else {
      dl->AddCircle(c, 5.0f, Ink(kAutoInk, 1.0f, 1.0f), 0, 1.5f);
    }
  }
  if (pen.over && !pen.down) dl->AddCircle(at(pen.pos), 4.0f, IM_COL32(200, 200, 210, 160));
  if (s.pad_drive.target() != PadTarget::kNone && s.drive_started) {
    // The drive point: where the hand's target or the hips are now.
    const ImVec2 c = at(s.drive_point);
    const ImU32 ink = IM_COL32(140, 230, 120, 230);
    dl->AddLine(ImVec2(c.x - 7, c.y), ImVec2(c.x + 7, c.y), ink, 1.5f);
    dl->AddLine(ImVec2(c.x, c.y - 7), ImVec2(c.x, c.y + 7), ink, 1.5f);
    dl->AddCircle(c, 9.0f, ink, 0, 1.5f);
  }
  if (s.pad_drive.target() == PadTarget::kHips) {
    dl->AddText(ImVec2(lo.x + 6, hi.y - ImGui::GetTextLineHeight() - 4),
                IM_COL32(120, 160, 120, 255), "the ground from above, 6 m");
  } else if (s.pad_drive.target() != PadTarget::kNone) {
    dl->AddText(ImVec2(lo.x + 6, hi.y - ImGui::GetTextLineHeight() - 4),
                IM_COL32(120, 160, 120, 255), "in front of the chest, seen from the front");
  }
  if (pad.strokes().empty() && ahead.empty()) {
    const char* hint =
        pad.learned_seconds() > 0.0
            ? "draw again, or tick Autopilot and let the pad draw"
            : "draw here (repeat a shape): the pad learns it and draws ahead of your pen";
    const ImVec2 size = ImGui::CalcTextSize(hint);
    dl->AddText(ImVec2(lo.x + 0.5f * (side - size.x), lo.y + 0.5f * side - size.y),
                IM_COL32(130, 130, 140, 255), hint);
  }
  dl->PopClipRect();
  dl->AddRect(lo, hi, IM_COL32(70, 72, 80, 255), 4.0f);

  // The legend.
  ImGui::Dummy(ImVec2(0.0f, 2.0f));
  auto legend = [dl](const int(&rgb)[3], const char* text) {
    const ImVec2 p = ImGui::GetCursorScreenPos();
    const float y = p.y + 0.5f * ImGui::GetTextLineHeight();
    dl->AddLine(ImVec2(p.x, y), ImVec2(p.x + 18.0f, y), Ink(rgb, 1.0f, 1.0f), 3.0f);
    ImGui::Dummy(ImVec2(22.0f, ImGui::GetTextLineHeight()));
    ImGui::SameLine(0.0f, 4.0f);
    ImGui::TextUnformatted(text);
    ImGui::SameLine(0.0f, 18.0f);
  };
  legend(kUserInk, "you (fades)");
  legend(kAheadInk, "draw-ahead: the next second");
  legend(kAutoInk, "autopilot");
  ImGui::NewLine();

  // The published values, for UI scripts (the header lists them).
  static constexpr int kNear[] = {2, 5, 10, 20};
  if (ahead_down >= 5) {
    PublishAnchor(s, "pad.prediction", at(ahead_end));
    const float d = pad.PredictionDistance();
    for (int n : kNear) {
      if (d <= n / 100.0f)
        PublishAnchor(s, "pad.prediction.near:" + std::to_string(n), at(ahead_end));
    }
  }
  if (kind == PadStepKind::kAutopilot) {
    const ImVec2 c = at(pad.autopilot_pen());
    PublishAnchor(s, "pad.autopilot.pen", c);
    const int seconds = std::min(10, static_cast<int>(pad.autopilot_seconds() + 1e-6));
    for (int k = 1; k <= seconds; ++k)
      PublishAnchor(s, "pad.autopilot.seconds:" + std::to_string(k), c);
    for (int k : {10, 30, 60}) {
      if (pad.autopilot_points() >= k)
        PublishAnchor(s, "pad.autopilot.drawn:" + std::to_string(k), c);
    }
    const float d = pad.autopilot_distance();
    for (int n : kNear) {
      if (d <= n / 100.0f) PublishAnchor(s, "pad.autopilot.near:" + std::to_string(n), c);
    }
  }
}

}  // namespace kinevo::ui
