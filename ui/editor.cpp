#include "ui/editor.h"

// Section index: Editor::Impl (one frame: layout, panels, shortcuts, status
// bar, render); Start (the command line's options); the theme.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "imgui.h"
#include "ui/backend/key_input.h"
#include "ui/direct/direct_tool.h"
#include "ui/editor_state.h"
#include "ui/mogen/mogen_workspace.h"
#include "ui/input/keymap.h"
#include "ui/panels/evolve/evolve_panel.h"
#include "ui/panels/inspector.h"
#include "ui/crowd/crowd_player.h"
#include "ui/panels/crowd_panel.h"
#include "ui/panels/blend_panel.h"
#include "ui/panels/direct_panel.h"
#include "ui/panels/secondary_panel.h"
#include "ui/panels/rules_panel.h"
#include "ui/panels/learn_panel.h"
#include "ui/panels/menu_bar.h"
#include "ui/panels/mogen/mogen_panel.h"
#include "ui/panels/outliner.h"
#include "ui/panels/pad_panel.h"
#include "ui/pad/live_drive.h"
#include "ui/panels/panel.h"
#include "ui/panels/start_screen.h"
#include "ui/panels/timeline_panel.h"
#include "ui/panels/view_options.h"
#include "ui/panels/viewport.h"
#include "ui/preferences.h"
#include "ui/scene_mesh.h"
#include "ui/script/ui_script.h"
#include "ui/view/view_overlays.h"

namespace kinevo::ui {

// The shared state and the panels. Frame() knows the order panels must run
// in (layout first, viewport input after the panels so ImGui knows what is
// hovered).
struct Editor::Impl {
  explicit Impl(Renderer* renderer) : renderer_(renderer) {
    state_.device_name = renderer->DeviceName();
    evolve_.SetTraining(&learn_.training());
  }

  core::Status Frame(float dt, UiScript* script, Rgba8Image* capture, glm::vec2* selected_pixel) {
    const auto build_start = std::chrono::steady_clock::now();
    if (state_.playing) state_.Advance(dt);
    renderer_->NewImGuiFrame();
    if (script != nullptr) script->ApplyInput(ImGui::GetIO());
    ImGui::NewFrame();
    state_.anchors.clear();
    state_.overlays.Clear();
    ComputeLayout();
    state_.EvaluatePoses();
    AddViewOverlays(state_);  // onion skin and motion paths, at the poses' time
    HandleShortcuts();
    evolve_.Poll(state_);
    mogen_.Poll(state_, dt);  // after EvaluatePoses: the run replaces the character's pose
    menu_bar_.Draw(state_);
    menu_bar_.Tick(state_, ImGui::GetTime());
    outliner_.Draw(state_);
    const bool evolve = state_.workspace == Workspace::kEvolve;
    if (evolve) {
      evolve_.Draw(state_, dt);  // the setup, grid and history in place of the three below
    } else if (state_.workspace == Workspace::kMogen) {
      mogen_.Draw(state_);  // the setup and the plots in place of the inspector and timeline
    } else {
      // The Direct window stands in the inspector's place while it is open.
      if (!state_.direct_open) inspector_.Draw(state_);
      timeline_.Draw(state_);
    }
    learn_.Draw(state_);  // a window over the viewport (Learn > Classifier...)
    if (!evolve && view_options_.Draw(state_)) menu_bar_.ViewOptionsChanged(state_);
    pad_.Draw(state_, dt);        // a window over the viewport (Window > Draw-ahead pad...)
    direct_.Draw(state_);         // a window over the viewport (Window > Direct...)
    AddDirectOverlays(state_);    // paths and strips on the ground, depth-tested
    secondary_.Draw(state_);      // a window over the viewport (Window > Secondary Motion...)
    rules_.Draw(state_);          // a window over the viewport (Window > Rules...)
    crowd_.Draw(state_, dt);      // plays the crowd; a window over the viewport (Window > Crowd...)
    blend_.Draw(state_);          // a window over the viewport (Window > Blend spaces...)
    UpdateLiveDrive(state_, dt);  // the pen or the stick: next frame's driven DOFs
    DrawStatusBar();

    // Rebuilt into the same vectors every frame: no per-frame allocation.
    SceneGeometry& geometry = geometry_;
    if (!evolve) {
      BuildSceneGeometry(state_.project, state_.poses, state_.selection, &geometry);
      AppendOverlays(state_.project, state_.overlays, &geometry);
      state_.crowd().AppendTo(&geometry, state_.camera.Eye());  // instanced agents
    }
    const EditorLayout& l = state_.layout;
    const float aspect = l.view_size.x / std::max(l.view_size.y, 1.0f);
    const glm::mat4 view_proj = state_.camera.Projection(aspect) * state_.camera.View();
    if (!evolve) {
      viewport_.HandleInput(state_, geometry, view_proj);
      viewport_.DrawOverlay(state_, geometry, view_proj, selected_pixel);
    } else if (selected_pixel != nullptr) {
      *selected_pixel = glm::vec2(-1.0f);
    }
    start_screen_.Draw(state_, menu_bar_);  // before the modals: see StartScreen::Draw
    menu_bar_.DrawModals(state_);           // last: see MenuBar::DrawModals
    ImGui::Render();

    ImGuiIO& io = ImGui::GetIO();
    const ImVec2 fb = io.DisplayFramebufferScale;
    ViewportRect rect{l.view_pos.x * fb.x, l.view_pos.y * fb.y, l.view_size.x * fb.x,
                      l.view_size.y * fb.y};
    build_ms_ =
        std::chrono::duration<float, std::milli>(std::chrono::steady_clock::now() - build_start)
            .count();
    core::Status s =
        evolve ? renderer_->DrawFrame(evolve_.Views(fb.x, fb.y), ImGui::GetDrawData(), capture)
               : renderer_->DrawFrame(geometry, view_proj, state_.camera.Eye(), rect,
                                      ImGui::GetDrawData(), capture);
    if (std::string change = renderer_->TakePresentChange(); !change.empty()) {
      state_.LogError(change);
    }
    state_.frame_ms.push_back(dt * 1000.0f);
    if (state_.frame_ms.size() > 120) state_.frame_ms.pop_front();
    return s;
  }

  void ComputeLayout() {
    ImGuiIO& io = ImGui::GetIO();
    EditorLayout& l = state_.layout;
    const float w = io.DisplaySize.x, h = io.DisplaySize.y;
    l.menu_h = ImGui::GetFrameHeight();
    l.status_h = ImGui::GetFrameHeight() + 4.0f;
    l.left_w = std::round(std::clamp(w * 0.19f, 200.0f, 300.0f));
    l.right_w = std::round(std::clamp(w * 0.23f, 240.0f, 360.0f));
    l.timeline_h = std::round(std::clamp(h * 0.26f, 150.0f, 260.0f));
    if (l.timeline_user_h > 0) {
      l.timeline_h = std::round(std::clamp(l.timeline_user_h, 120.0f, h * 0.75f));
    }
    l.view_pos = {l.left_w, l.menu_h};
    l.view_size = {std::max(w - l.left_w - l.right_w, 1.0f),
                   std::max(h - l.menu_h - l.timeline_h - l.status_h, 1.0f)};
  }

  // The global shortcuts of the keymap (ui/input/keymap.h); panels handle
  // their own keys while hovered.
  void HandleShortcuts() {
    ImGuiIO& io = ImGui::GetIO();
    if (io.WantTextInput || menu_bar_.ModalOpen() || start_screen_.IsOpen()) return;
    EditorState& s = state_;
    auto pressed = [&s](Action a) { return ActionPressed(s.keymap, a); };
    if (pressed(Action::kSwitchWorkspace)) {
      // The next workspace: Layout, Evolve, MoGen, Layout, ...
      s.workspace = static_cast<Workspace>((static_cast<int>(s.workspace) + 1) % kWorkspaceCount);
    }
    // Keying, frame stepping and framing act on the Layout workspace's
    // viewport and timeline, which the Evolve workspace hides.
    const bool layout = s.workspace == Workspace::kLayout;
    if (pressed(Action::kPlayPause)) s.playing = !s.playing;
    if (pressed(Action::kInsertKey) && layout) s.KeySelectedJoint();
    // The Direct tool's Delete removes its selected point or prop instead.
    const bool direct_delete =
        s.direct_tool().active && s.direct_tool().selected.kind != DirectPick::Kind::kNone;
    if (pressed(Action::kDeleteKeys) && !s.keys_panel_hovered && layout && !direct_delete) {
      s.DeleteKeysAtFrame();
    }
    if (pressed(Action::kUndo)) s.Undo();
    if (pressed(Action::kRedo)) s.Redo();
    if (pressed(Action::kSave)) menu_bar_.RequestSave(s);
    if (pressed(Action::kSaveAs)) menu_bar_.RequestSaveAs(s);
    if (pressed(Action::kNew)) menu_bar_.RequestNew(s);
    if (pressed(Action::kOpen)) menu_bar_.RequestOpen(s);
    if (pressed(Action::kImport)) menu_bar_.RequestImport(s);
    if (pressed(Action::kExport) && !s.curve_editor_hovered) {
      menu_bar_.RequestExport(s);  // over the curve editor Ctrl+E is its easing menu
    }
    if (pressed(Action::kQuit)) menu_bar_.RequestQuit(s);
    // Render (ui/panels/render_dialog.h)
    if (pressed(Action::kRenderImage)) menu_bar_.render().RenderImage(s);
    if (pressed(Action::kRenderAnimation)) menu_bar_.render().OpenDialog(s);
    if (!layout) return;
    if (pressed(Action::kPreviousFrame)) s.ChangeTime(s.time - 1.0f / s.FrameRate());
    if (pressed(Action::kNextFrame)) s.ChangeTime(s.time + 1.0f / s.FrameRate());
    if (pressed(Action::kToggleOnionSkin)) {
      s.preferences.view.onion.enabled = !s.preferences.view.onion.enabled;
      menu_bar_.ViewOptionsChanged(s);
    }
    if (pressed(Action::kToggleMotionPaths)) {
      s.preferences.view.paths.enabled = !s.preferences.view.paths.enabled;
      menu_bar_.ViewOptionsChanged(s);
    }
    if (pressed(Action::kFrameAll) && !s.curve_editor_hovered) {
      s.frame_all_requested = true;  // over the curve editor Home frames its curves
    }
  }

  void DrawStatusBar() {
    ImGuiIO& io = ImGui::GetIO();
    const EditorLayout& l = state_.layout;
    BeginPanel("##status", {0, io.DisplaySize.y - l.status_h}, {io.DisplaySize.x, l.status_h},
               ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar);
    float avg = 0.0f;
    for (float ms : state_.frame_ms) avg += ms;
    avg = state_.frame_ms.empty() ? 0.0f : avg / state_.frame_ms.size();
    ImGui::Text("%.1f ms  (%.0f fps)", avg, avg > 0 ? 1000.0f / avg : 0.0f);
    ImGui::SameLine(150);
    ImGui::TextDisabled("%s", state_.device_name.c_str());
    ImGui::SameLine(400);
    const bool error = !state_.log.empty() && state_.log.back().error;
    if (error) {
      ImGui::TextColored(ImVec4(1.0f, 0.55f, 0.5f, 1.0f), "%s", state_.status.c_str());
    } else {
      ImGui::TextUnformatted(state_.status.c_str());
    }
    ImGui::End();
  }

  Renderer* renderer_;
  SceneGeometry geometry_;
  float build_ms_ = 0.0f;
  EditorState state_;
  MenuBar menu_bar_;
  Outliner outliner_;
  StartScreen start_screen_;
  Inspector inspector_;
  TimelinePanel timeline_;
  LearnPanel learn_;
  DirectPanel direct_;
  SecondaryPanel secondary_;
  RulesPanel rules_;
  CrowdPanel crowd_;
  BlendPanel blend_;
  ViewOptionsPanel view_options_;
  PadPanel pad_;
  Viewport viewport_;
  EvolvePanel evolve_;
  MogenPanel mogen_;
};

Editor::Editor(Renderer* renderer) : impl_(std::make_unique<Impl>(renderer)) {}
Editor::~Editor() = default;

core::Status Editor::Frame(float dt, UiScript* script, Rgba8Image* capture,
                           glm::vec2* selected_pixel) {
  return impl_->Frame(dt, script, capture, selected_pixel);
}

void Editor::RequestClose() {
  impl_->menu_bar_.RequestQuit(impl_->state_);
}

bool Editor::Busy() const {
  // The Evolve grid's candidates play all the time; a MoGen run steps on
  // its own clock.
  // A playing crowd steps on its own clock too.
  return impl_->state_.playing || ImGui::IsAnyMouseDown() || impl_->state_.crowd().playing() ||
         impl_->state_.workspace == Workspace::kEvolve ||
         impl_->state_.mogen().mode() != MogenMode::kIdle ||
         // A stick makes no window events: poll while it drives.
         (impl_->state_.pad_drive.target() != PadTarget::kNone &&
          impl_->state_.drive_source == EditorState::DriveSource::kGamepad &&
          impl_->state_.gamepad.connected);
}

void Editor::Shutdown() {
  impl_->menu_bar_.Shutdown(impl_->state_);
}

EditorState& Editor::state() {
  return impl_->state_;
}

float Editor::build_ms() const {
  return impl_->build_ms_;
}

core::Status Editor::Start(core::Project project, const EditorOptions& options) {
  EditorState& state = impl_->state_;
  MenuBar& menu_bar = impl_->menu_bar_;
  Renderer& renderer = *impl_->renderer_;
  state.SetProject(std::move(project), options.project);
  // Files: preferences, Open Recent, and the recovery offer after a crash.
  // Automated runs (script, screenshot, frame stats) leave the user's
  // preferences file alone unless they name one.
  const bool automated = options.automated();
  menu_bar.Init(state, options.preferences, automated && options.preferences.empty());
  // Automated runs do not autosave unless asked to (--autosave-seconds):
  // a long scripted session on a real project must not leave a recovery
  // file beside it for the next interactive start to offer.
  menu_bar.SetAutosaveOverride(
      automated && options.autosave_seconds < 0.0f ? 0.0f : options.autosave_seconds);
  menu_bar.ProjectOpened(state);
  state.Log("Vulkan on " + renderer.DeviceName() + ", presenting with " +
            renderer.PresentModeName());
  if (!renderer.present_note().empty()) state.Log(renderer.present_note());
  // The start screen: without a project on the command line, unless a
  // recovery is offered or the run is automated (--start-screen asks).
  impl_->start_screen_.Init(
      options.preferences.empty() ? DefaultPreferencesPath() : options.preferences,
      automated && options.preferences.empty());
  if (options.project.empty() && state.recovery_offer.empty() &&
      (options.start_screen || (!automated && state.preferences.show_start_screen))) {
    impl_->start_screen_.Open(state);
  }
  core::Status status = core::Status::Ok();
  if (!options.clip.empty() && !state.SelectClipByName(options.clip)) {
    status = core::Status::Error("the project has no clip '" + options.clip + "'");
  }
  if (!options.select.empty() && !state.SelectJointByName(options.select) && status) {
    status =
        core::Status::Error("no character in the project has a joint '" + options.select + "'");
  }
  state.ChangeTime(options.time);
  state.playing = options.play;
  if (options.curves) state.show_curves = true;
  return status;
}

void Editor::ApplyTheme() {
  ImGui::StyleColorsDark();
  ImGuiStyle& s = ImGui::GetStyle();
  s.WindowRounding = 0.0f;
  s.FrameRounding = 3.0f;
  s.GrabRounding = 3.0f;
  s.WindowBorderSize = 1.0f;
  s.FramePadding = ImVec2(6, 3);
  s.ItemSpacing = ImVec2(6, 4);
  s.WindowPadding = ImVec2(8, 6);
  s.IndentSpacing = 13.0f;
  ImVec4* c = s.Colors;
  // Alpha 0: ImGui emits no panel background quads (about 60% of the window,
  // blended by lavapipe every frame); Renderer::DrawFrame clears the window to
  // this colour instead. Windows that float over the viewport set their own
  // alpha (SetNextWindowBgAlpha).
  c[ImGuiCol_WindowBg] = ImVec4(0.155f, 0.16f, 0.172f, 0.0f);
  c[ImGuiCol_PopupBg] = ImVec4(0.13f, 0.135f, 0.145f, 0.98f);
  c[ImGuiCol_MenuBarBg] = ImVec4(0.12f, 0.125f, 0.135f, 1.0f);
  c[ImGuiCol_TitleBg] = ImVec4(0.12f, 0.125f, 0.135f, 1.0f);
  c[ImGuiCol_TitleBgActive] = ImVec4(0.14f, 0.145f, 0.16f, 1.0f);
  c[ImGuiCol_Border] = ImVec4(0.07f, 0.07f, 0.08f, 1.0f);
  c[ImGuiCol_FrameBg] = ImVec4(0.24f, 0.245f, 0.265f, 1.0f);
  c[ImGuiCol_FrameBgHovered] = ImVec4(0.3f, 0.31f, 0.34f, 1.0f);
  c[ImGuiCol_FrameBgActive] = ImVec4(0.34f, 0.36f, 0.4f, 1.0f);
  c[ImGuiCol_Button] = ImVec4(0.27f, 0.28f, 0.30f, 1.0f);
  c[ImGuiCol_ButtonHovered] = ImVec4(0.33f, 0.35f, 0.39f, 1.0f);
  c[ImGuiCol_ButtonActive] = ImVec4(0.28f, 0.44f, 0.7f, 1.0f);
  c[ImGuiCol_Header] = ImVec4(0.26f, 0.40f, 0.62f, 0.75f);
  c[ImGuiCol_HeaderHovered] = ImVec4(0.30f, 0.45f, 0.68f, 0.8f);
  c[ImGuiCol_HeaderActive] = ImVec4(0.32f, 0.48f, 0.72f, 1.0f);
  c[ImGuiCol_SliderGrab] = ImVec4(0.40f, 0.58f, 0.86f, 1.0f);
  c[ImGuiCol_SliderGrabActive] = ImVec4(0.50f, 0.66f, 0.92f, 1.0f);
  c[ImGuiCol_CheckMark] = ImVec4(0.55f, 0.72f, 0.98f, 1.0f);
  c[ImGuiCol_Text] = ImVec4(0.88f, 0.88f, 0.9f, 1.0f);
  c[ImGuiCol_TextDisabled] = ImVec4(0.52f, 0.52f, 0.56f, 1.0f);

  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // the layout is fixed; nothing to remember between runs
  const char* fonts[] = {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"};
  for (const char* f : fonts) {
    if (std::filesystem::exists(f)) {
      static const ImWchar kRanges[] = {0x0020, 0x00FF, 0x2014, 0x2014, 0};
      if (io.Fonts->AddFontFromFileTTF(f, 15.0f, nullptr, kRanges) != nullptr) return;
    }
  }
  io.Fonts->AddFontDefault();
}

}  // namespace kinevo::ui
