#include "ui/panels/start_screen.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <system_error>

#include "imgui.h"
#include "ui/panels/menu_bar.h"
#include "ui/backend/key_input.h"
#include "ui/panels/panel.h"
#include "ui/preferences.h"

namespace kinevo::ui {
namespace fs = std::filesystem;

namespace {

constexpr float kWidth = 620.0f, kBannerHeight = 118.0f;
constexpr float kLeftColumn = 230.0f;

bool IsFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

// `text` shortened from the left with "..." to fit `width` pixels.
std::string ElideLeft(const std::string& text, float width) {
  if (ImGui::CalcTextSize(text.c_str()).x <= width) return text;
  for (size_t cut = 1; cut < text.size(); ++cut) {
    std::string shorter = "..." + text.substr(cut);
    if (ImGui::CalcTextSize(shorter.c_str()).x <= width) return shorter;
  }
  return "...";
}

// The banner: a dark gradient, the name, one line on what the tool does, and
// a stick figure in mid-stride in the selection colour (the editor's only
// "brand" colour).
void DrawBanner(ImDrawList* dl, ImVec2 lo, float width) {
  const ImVec2 hi(lo.x + width, lo.y + kBannerHeight);
  dl->AddRectFilledMultiColor(lo, hi, IM_COL32(38, 52, 84, 255), IM_COL32(64, 44, 78, 255),
                              IM_COL32(30, 28, 40, 255), IM_COL32(24, 30, 46, 255));
  ImFont* title_font =
      ImGui::GetIO().Fonts->Fonts.Size > 1 ? ImGui::GetIO().Fonts->Fonts[1] : ImGui::GetFont();
  const float title_size = title_font == ImGui::GetFont() ? 34.0f : title_font->FontSize;
  dl->AddText(title_font, title_size, ImVec2(lo.x + 26, lo.y + 26), IM_COL32(240, 240, 244, 255),
              "Kinevo");
  dl->AddText(ImVec2(lo.x + 28, lo.y + 72), IM_COL32(196, 198, 212, 255),
              "Keyframe, evolve and train the motion of characters");
  // The figure, right of the text: head, spine, arms and legs as in a walk.
  const ImU32 c = IM_COL32(255, 140, 26, 255);
  const float x = hi.x - 90, y = lo.y + 20, t = 4.0f;
  const ImVec2 neck(x, y + 22), hip(x - 4, y + 54);
  dl->AddCircleFilled(ImVec2(x + 3, y + 11), 8.0f, c, 20);
  dl->AddLine(neck, hip, c, t);
  dl->AddLine(neck, ImVec2(x - 16, y + 38), c, t);  // back arm
  dl->AddLine(ImVec2(x - 16, y + 38), ImVec2(x - 24, y + 52), c, t);
  dl->AddLine(neck, ImVec2(x + 16, y + 36), c, t);  // front arm
  dl->AddLine(ImVec2(x + 16, y + 36), ImVec2(x + 30, y + 30), c, t);
  dl->AddLine(hip, ImVec2(x + 12, y + 72), c, t);  // front leg
  dl->AddLine(ImVec2(x + 12, y + 72), ImVec2(x + 16, y + 92), c, t);
  dl->AddLine(hip, ImVec2(x - 18, y + 72), c, t);  // back leg
  dl->AddLine(ImVec2(x - 18, y + 72), ImVec2(x - 32, y + 86), c, t);
  // The ground line the figure walks on.
  dl->AddLine(ImVec2(x - 56, y + 94), ImVec2(x + 48, y + 94), IM_COL32(255, 255, 255, 60), 1.5f);
}

}  // namespace

std::string FindDemoProject(const fs::path& executable, const fs::path& cwd) {
  const fs::path demo = fs::path("assets") / "demo" / "demo.kinevo";
  const fs::path installed = fs::path("share") / "kinevo" / "demo" / "demo.kinevo";
  if (!executable.empty()) {
    for (fs::path dir = executable.parent_path(); !dir.empty(); dir = dir.parent_path()) {
      if (IsFile(dir / demo)) return (dir / demo).lexically_normal().string();
      if (IsFile(dir / installed)) return (dir / installed).lexically_normal().string();
      if (dir == dir.parent_path()) break;  // the root
    }
  }
  if (!cwd.empty() && IsFile(cwd / demo)) return (cwd / demo).lexically_normal().string();
  return "";
}

std::string FindDemoProject() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  std::error_code ec2;
  const fs::path cwd = fs::current_path(ec2);
  return FindDemoProject(ec ? fs::path() : exe, ec2 ? fs::path() : cwd);
}

std::vector<RecentEntry> ListRecentFiles(const std::vector<std::string>& recent, const char* home) {
  const std::string h = home != nullptr ? home : "";
  std::vector<RecentEntry> out;
  for (const std::string& path : recent) {
    RecentEntry e;
    e.path = path;
    const fs::path p(path);
    e.name = p.filename().string();
    e.folder = p.parent_path().string();
    if (!h.empty() && h != "/" && e.folder.rfind(h, 0) == 0 &&
        (e.folder.size() == h.size() || e.folder[h.size()] == '/')) {
      e.folder.replace(0, h.size(), "~");
    }
    e.exists = IsFile(p);
    out.push_back(std::move(e));
  }
  return out;
}

void StartScreen::Init(std::string preferences_path, bool read_only) {
  preferences_path_ = std::move(preferences_path);
  read_only_ = read_only;
}

void StartScreen::Open(EditorState& s) {
  open_ = true;
  frames_open_ = 0;
  demo_ = FindDemoProject();
  recent_ = ListRecentFiles(s.preferences.recent, std::getenv("HOME"));
  s.start_screen_open = true;
}

void StartScreen::Close(EditorState& s) {
  open_ = false;
  s.start_screen_open = false;
}

void StartScreen::SaveShowAtStart(EditorState& s) {
  if (preferences_path_.empty() || read_only_) return;
  if (core::Status st = SavePreferences(s.preferences, preferences_path_); !st) {
    s.LogError("Preferences: " + st.message());
  }
}

void StartScreen::Draw(EditorState& s, MenuBar& menu) {
  if (s.start_screen_requested) {
    s.start_screen_requested = false;
    Open(s);
  }
  s.start_screen_open = open_;
  // A question or the file dialog (the recovery offer, say) comes first.
  if (!open_ || menu.ModalOpen()) return;
  ImGuiIO& io = ImGui::GetIO();
  ++frames_open_;

  // A window over the whole editor dims it and takes the mouse, so nothing
  // behind the start screen reacts (the viewport would pick a joint).
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(io.DisplaySize);
  ImGui::PushStyleColor(ImGuiCol_WindowBg, ImVec4(0.0f, 0.0f, 0.0f, 0.45f));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowBorderSize, 0.0f);
  ImGui::Begin("##start_screen", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoNav);
  ImGui::PopStyleVar(2);
  ImGui::PopStyleColor();

  // Tall enough for the longer column: 4 start rows or the recent files.
  const float row_h = ImGui::GetTextLineHeightWithSpacing();
  const float height =
      std::round(kBannerHeight + 64.0f + row_h * std::max<float>(5.0f, recent_.size()) + 52.0f);
  const ImVec2 lo(std::round(0.5f * (io.DisplaySize.x - kWidth)),
                  std::round(0.5f * (io.DisplaySize.y - height)));
  const ImVec2 hi(lo.x + kWidth, lo.y + height);
  const bool inside = io.MousePos.x >= lo.x && io.MousePos.y >= lo.y && io.MousePos.x < hi.x &&
                      io.MousePos.y < hi.y;
  ImGui::SetCursorScreenPos(lo);
  ImGui::PushStyleColor(ImGuiCol_ChildBg, ImVec4(0.13f, 0.135f, 0.145f, 1.0f));
  ImGui::PushStyleColor(ImGuiCol_Border, ImVec4(0.32f, 0.34f, 0.38f, 1.0f));
  ImGui::PushStyleVar(ImGuiStyleVar_ChildRounding, 6.0f);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  ImGui::BeginChild("##splash", ImVec2(kWidth, height), true,
                    ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
  ImGui::PopStyleVar(2);
  ImGui::PopStyleColor(2);
  DrawBanner(ImGui::GetWindowDrawList(), ImVec2(lo.x + 1, lo.y + 1), kWidth - 2);

  // What to do once the frame is drawn: the menu bar may replace the project.
  enum class Action { kNone, kNew, kOpen, kOpenFile } action = Action::kNone;
  std::string file;
  const float pad = 22.0f, top = kBannerHeight + 16.0f;
  ImGui::SetCursorPos(ImVec2(pad, top));
  ImGui::BeginGroup();
  ImGui::TextDisabled("Start");
  ImGui::Spacing();
  const ImVec2 item(kLeftColumn - pad - 10, 0);
  auto entry = [&](const char* label, const char* shortcut, const char* anchor, const char* tip) {
    const bool pressed = ImGui::Selectable(label, false, 0, item);
    PublishItemAnchor(s, anchor);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", tip);
    if (shortcut != nullptr) {
      ImGui::SameLine(item.x - ImGui::CalcTextSize(shortcut).x);
      ImGui::TextDisabled("%s", shortcut);
    }
    return pressed;
  };
  const std::string new_label = s.keymap.Label(ui::Action::kNew);
  const std::string open_label = s.keymap.Label(ui::Action::kOpen);
  if (entry("New project", new_label.c_str(), "start:new",
            "The bundled humanoid and an empty 2 s clip \"action\", ready to key")) {
    action = Action::kNew;
  }
  if (entry("Open...", open_label.c_str(), "start:open", "Open a .kinevo project"))
    action = Action::kOpen;
  if (!demo_.empty()) {
    ImGui::Spacing();
    if (entry("Open the demo project", nullptr, "start:demo",
              ("A humanoid and a walker with walk, run, kick, punch and jump clips\n" + demo_)
                  .c_str())) {
      action = Action::kOpenFile;
      file = demo_;
    }
  }
  ImGui::EndGroup();

  const float right = kLeftColumn + 8;
  const float right_w = kWidth - right - pad;
  ImGui::SetCursorPos(ImVec2(right, top));
  ImGui::BeginGroup();
  ImGui::TextDisabled("Recent files");
  ImGui::Spacing();
  if (recent_.empty()) {
    ImGui::TextDisabled("None yet: the projects you open or save appear here.");
  }
  for (size_t i = 0; i < recent_.size(); ++i) {
    const RecentEntry& e = recent_[i];
    ImGui::PushID(static_cast<int>(i));
    ImGui::BeginDisabled(!e.exists);
    const bool pressed = ImGui::Selectable(e.name.c_str(), false, 0, ImVec2(right_w, 0));
    ImGui::EndDisabled();
    PublishItemAnchor(s, "start:recent:" + std::to_string(i));
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) {
      if (e.exists) {
        ImGui::SetTooltip("%s", e.path.c_str());
      } else {
        ImGui::SetTooltip("Not found: %s\n(moved or deleted?)", e.path.c_str());
      }
    }
    const float name_w = ImGui::CalcTextSize(e.name.c_str()).x + 14.0f;
    if (name_w < right_w - 40.0f) {
      // A missing file says so before its folder, which gives way first.
      const char* prefix = e.exists ? "" : "not found: ";
      const std::string folder =
          prefix + ElideLeft(e.folder, right_w - name_w - ImGui::CalcTextSize(prefix).x);
      // SameLine's x counts from the group's left edge.
      ImGui::SameLine(right_w - ImGui::CalcTextSize(folder.c_str()).x);
      ImGui::TextDisabled("%s", folder.c_str());
    }
    if (pressed && e.exists) {
      action = Action::kOpenFile;
      file = e.path;
    }
    ImGui::PopID();
  }
  ImGui::EndGroup();

  // Bottom row: the preference and how to leave.
  ImGui::SetCursorPos(ImVec2(pad, height - ImGui::GetFrameHeight() - 14.0f));
  bool dont_show = !s.preferences.show_start_screen;
  if (ImGui::Checkbox("Don't show at start", &dont_show)) {
    s.preferences.show_start_screen = !dont_show;
    SaveShowAtStart(s);
    s.Log(dont_show ? "The start screen will not show at start (set it back here or in "
                      "preferences.json)"
                    : "The start screen shows at start");
  }
  PublishItemAnchor(s, "start:dont_show");
  const char* hint = "Esc or a click outside closes this";
  ImGui::SameLine(kWidth - pad - ImGui::CalcTextSize(hint).x);
  ImGui::TextDisabled("%s", hint);
  ImGui::EndChild();
  ImGui::End();

  // The shortcuts it shows work here too (the editor's are off while it is up).
  if (io.KeyCtrl && KeyPressed(Key::kN, false)) action = Action::kNew;
  if (io.KeyCtrl && KeyPressed(Key::kO, false)) action = Action::kOpen;
  const bool clicked_outside = frames_open_ > 1 && !inside &&
                               (ImGui::IsMouseClicked(ImGuiMouseButton_Left) ||
                                ImGui::IsMouseClicked(ImGuiMouseButton_Right));
  if (action != Action::kNone || clicked_outside || KeyPressed(Key::kEscape, false)) {
    Close(s);
  }
  switch (action) {
    case Action::kNew:
      menu.RequestNew(s);
      break;
    case Action::kOpen:
      menu.RequestOpen(s);
      break;
    case Action::kOpenFile:
      menu.RequestOpenFile(s, file);
      break;
    case Action::kNone:
      break;
  }
}

}  // namespace kinevo::ui
