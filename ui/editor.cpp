#include "ui/editor.h"

// Section index: options; the Editor (one frame: layout, panels, shortcuts,
// render); theme; RunEditor (window, renderer and the main loop).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/project/project_io.h"
#include "imgui.h"
#include "imgui_impl_glfw.h"
#include "imgui_impl_vulkan.h"
#include "ui/editor_state.h"
#include "ui/frame_pacing.h"
#include "ui/image_file.h"
#include "ui/preferences.h"
#include "ui/panels/inspector.h"
#include "ui/panels/menu_bar.h"
#include "ui/panels/outliner.h"
#include "ui/panels/panel.h"
#include "ui/panels/start_screen.h"
#include "ui/panels/timeline_panel.h"
#include "ui/panels/viewport.h"
#include "ui/renderer.h"
#include "ui/scene_mesh.h"
#include "ui/script/ui_script.h"

namespace kinevo::ui {
namespace {

struct Options {
  std::string project;
  std::string screenshot;
  int frames = 3;
  float time = 0.0f;
  std::string select;
  std::string clip;
  int width = 1280;
  int height = 720;
  bool curves = false;
  std::string script;
  bool play = false;
  std::string frame_stats;
  std::string preferences;         // --preferences FILE ("" : the default place)
  float autosave_seconds = -1.0f;  // --autosave-seconds S (negative: the preference)
  bool start_screen = false;       // --start-screen: show it even in an automated run
};

bool ParseOptions(int argc, char** argv, Options* o, std::string* error) {
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        *error = std::string(name) + " needs a value";
        return nullptr;
      }
      return argv[++i];
    };
    if (a == "--screenshot") {
      const char* v = value("--screenshot");
      if (!v) return false;
      o->screenshot = v;
    } else if (a == "--frames") {
      const char* v = value("--frames");
      if (!v) return false;
      o->frames = std::max(1, std::atoi(v));
    } else if (a == "--time") {
      const char* v = value("--time");
      if (!v) return false;
      o->time = static_cast<float>(std::atof(v));
    } else if (a == "--select") {
      const char* v = value("--select");
      if (!v) return false;
      o->select = v;
    } else if (a == "--clip") {
      const char* v = value("--clip");
      if (!v) return false;
      o->clip = v;
    } else if (a == "--size") {
      const char* v = value("--size");
      if (!v) return false;
      if (std::sscanf(v, "%dx%d", &o->width, &o->height) != 2 || o->width < 320 ||
          o->height < 240) {
        *error = "--size expects WxH with W >= 320 and H >= 240, got '" + std::string(v) + "'";
        return false;
      }
    } else if (a == "--script") {
      const char* v = value("--script");
      if (!v) return false;
      o->script = v;
    } else if (a == "--frame-stats") {
      const char* v = value("--frame-stats");
      if (!v) return false;
      o->frame_stats = v;
    } else if (a == "--preferences") {
      const char* v = value("--preferences");
      if (!v) return false;
      o->preferences = v;
    } else if (a == "--autosave-seconds") {
      const char* v = value("--autosave-seconds");
      if (!v) return false;
      o->autosave_seconds = static_cast<float>(std::atof(v));
      if (!(o->autosave_seconds > 0.0f)) {
        *error = "--autosave-seconds expects a positive number, got '" + std::string(v) + "'";
        return false;
      }
    } else if (a == "--start-screen") {
      o->start_screen = true;
    } else if (a == "--play") {
      o->play = true;
    } else if (a == "--curves") {
      o->curves = true;
    } else if (a == "--help" || a == "-h") {
      *error = "";
      return false;
    } else if (!a.empty() && a[0] == '-') {
      *error = "unknown option '" + a + "'";
      return false;
    } else {
      o->project = a;
    }
  }
  return true;
}

// The editor window's content: the shared state and the panels. Frame()
// draws one frame; it knows the order panels must run in (layout first,
// viewport input after the panels so ImGui knows what is hovered).
class Editor {
 public:
  explicit Editor(Renderer* renderer) : renderer_(renderer) {
    state_.device_name = renderer->DeviceName();
  }
  EditorState& state() { return state_; }
  MenuBar& menu_bar() { return menu_bar_; }
  StartScreen& start_screen() { return start_screen_; }
  // Wall time of the last Frame() before it handed the frame to the renderer:
  // input, panels, scene geometry, ImGui::Render.
  float build_ms() const { return build_ms_; }

  core::Status Frame(float dt, UiScript* script, Rgba8Image* capture, glm::vec2* selected_pixel) {
    const auto build_start = std::chrono::steady_clock::now();
    if (state_.playing) state_.Advance(dt);
    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    if (script != nullptr) script->ApplyInput(ImGui::GetIO());
    ImGui::NewFrame();
    state_.anchors.clear();
    ComputeLayout();
    state_.EvaluatePoses();
    HandleShortcuts();
    menu_bar_.Draw(state_);
    menu_bar_.Tick(state_, ImGui::GetTime());
    outliner_.Draw(state_);
    inspector_.Draw(state_);
    timeline_.Draw(state_);
    DrawStatusBar();

    // Rebuilt into the same vectors every frame: no per-frame allocation.
    SceneGeometry& geometry = geometry_;
    BuildSceneGeometry(state_.project, state_.poses, state_.selection, &geometry);
    const EditorLayout& l = state_.layout;
    const float aspect = l.view_size.x / std::max(l.view_size.y, 1.0f);
    const glm::mat4 view_proj = state_.camera.Projection(aspect) * state_.camera.View();
    viewport_.HandleInput(state_, geometry, view_proj);
    viewport_.DrawOverlay(state_, geometry, view_proj, selected_pixel);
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
    core::Status s = renderer_->DrawFrame(geometry, view_proj, state_.camera.Eye(), rect,
                                          ImGui::GetDrawData(), capture);
    state_.frame_ms.push_back(dt * 1000.0f);
    if (state_.frame_ms.size() > 120) state_.frame_ms.pop_front();
    return s;
  }

 private:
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

  // Blender's keys where they apply.
  void HandleShortcuts() {
    ImGuiIO& io = ImGui::GetIO();
    if (io.WantTextInput || menu_bar_.ModalOpen() || start_screen_.IsOpen()) return;
    EditorState& s = state_;
    const bool ctrl = io.KeyCtrl, shift = io.KeyShift;
    if (ImGui::IsKeyPressed(GLFW_KEY_SPACE, false)) s.playing = !s.playing;
    if (ImGui::IsKeyPressed(GLFW_KEY_I, false) && !ctrl) s.KeySelectedJoint();
    if ((ImGui::IsKeyPressed(GLFW_KEY_DELETE, false) || ImGui::IsKeyPressed(GLFW_KEY_X, false)) &&
        !s.keys_panel_hovered) {
      s.DeleteKeysAtFrame();
    }
    if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_Z, false)) shift ? s.Redo() : s.Undo();
    if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_S, false)) {
      shift ? menu_bar_.RequestSaveAs(s) : menu_bar_.RequestSave(s);
    }
    if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_N, false)) menu_bar_.RequestNew(s);
    if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_O, false)) menu_bar_.RequestOpen(s);
    if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_I, false)) menu_bar_.RequestImport(s);
    if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_E, false) && !s.curve_editor_hovered) {
      menu_bar_.RequestExport(s);  // over the curve editor Ctrl+E is its easing menu
    }
    if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_Q, false)) menu_bar_.RequestQuit(s);
    if (ImGui::IsKeyPressed(GLFW_KEY_F12, false)) {  // Render (ui/panels/render_dialog.h)
      ctrl ? menu_bar_.render().OpenDialog(s) : menu_bar_.render().RenderImage(s);
    }
    if (ImGui::IsKeyPressed(GLFW_KEY_LEFT)) s.ChangeTime(s.time - 1.0f / s.FrameRate());
    if (ImGui::IsKeyPressed(GLFW_KEY_RIGHT)) s.ChangeTime(s.time + 1.0f / s.FrameRate());
    if (ImGui::IsKeyPressed(GLFW_KEY_HOME, false) && !s.curve_editor_hovered) {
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
  Viewport viewport_;
};

void ApplyTheme() {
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

void GlfwError(int code, const char* message) {
  std::fprintf(stderr, "GLFW error %d: %s\n", code, message);
}

// Writes the per-frame wall times of a --frame-stats run as JSON.
// Per-frame wall times for --frame-stats: the whole frame and its phases.
struct FrameStats {
  std::vector<float> frame_ms, build_ms, wait_ms, acquire_ms, record_ms, submit_ms, present_ms,
      raster_ms;
  void Add(float build, const FrameTimings& t) {
    build_ms.push_back(build);
    wait_ms.push_back(t.wait_ms);
    acquire_ms.push_back(t.acquire_ms);
    record_ms.push_back(t.record_ms);
    submit_ms.push_back(t.submit_ms);
    present_ms.push_back(t.present_ms);
    raster_ms.push_back(t.raster_ms);
  }
};

bool WriteFrameStats(const std::string& path, const FrameStats& stats) {
  std::ofstream out(path);
  auto array = [&out](const char* name, const std::vector<float>& v, bool last) {
    out << "\"" << name << "\": [";
    for (size_t i = 0; i < v.size(); ++i) out << (i ? ", " : "") << v[i];
    out << (last ? "]" : "],\n ");
  };
  out << "{";
  array("frame_ms", stats.frame_ms, false);
  array("build_ms", stats.build_ms, false);
  array("wait_ms", stats.wait_ms, false);
  array("acquire_ms", stats.acquire_ms, false);
  array("record_ms", stats.record_ms, false);
  array("submit_ms", stats.submit_ms, false);
  array("present_ms", stats.present_ms, false);
  array("raster_ms", stats.raster_ms, true);
  out << "}\n";
  return static_cast<bool>(out);
}

}  // namespace

int RunEditor(int argc, char** argv) {
  Options options;
  std::string error;
  if (!ParseOptions(argc, argv, &options, &error)) {
    if (!error.empty()) std::fprintf(stderr, "kinevo: %s\n", error.c_str());
    std::fprintf(stderr,
                 "usage: kinevo [PROJECT.kinevo] [--screenshot OUT.png] [--frames N] [--time T]\n"
                 "              [--select JOINT] [--clip NAME] [--size WxH] [--curves]\n"
                 "              [--script FILE] [--play] [--frame-stats OUT.json]\n"
                 "              [--preferences FILE] [--autosave-seconds S] [--start-screen]\n");
    return error.empty() ? 0 : 2;
  }
  core::Project project;
  if (!options.project.empty()) {
    core::Expected<core::Project> loaded = core::LoadProject(options.project);
    if (!loaded) {
      std::fprintf(stderr, "kinevo: %s\n", loaded.message().c_str());
      return 1;
    }
    project = std::move(loaded).value();
  }
  UiScript script;
  if (!options.script.empty()) {
    core::Status loaded = script.Load(options.script);
    if (!loaded) {
      std::fprintf(stderr, "kinevo: %s\n", loaded.message().c_str());
      return 2;
    }
  }

  glfwSetErrorCallback(GlfwError);
  if (!glfwInit()) {
    std::fprintf(stderr, "kinevo: cannot open a window (no display? run under xvfb-run)\n");
    return 1;
  }
  if (!glfwVulkanSupported()) {
    std::fprintf(stderr, "kinevo: no Vulkan loader/ICD found (install mesa-vulkan-drivers)\n");
    glfwTerminate();
    return 1;
  }
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  GLFWwindow* window = glfwCreateWindow(options.width, options.height, "Kinevo", nullptr, nullptr);
  if (window == nullptr) {
    glfwTerminate();
    return 1;
  }
  int exit_code = 0;
  {
    auto renderer_owner = std::make_unique<Renderer>();
    Renderer& renderer = *renderer_owner;
    core::Status s = renderer.Init(window);
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ApplyTheme();
    ImGui_ImplGlfw_InitForVulkan(window, true);
    if (s) s = renderer.InitImGui();
    if (!s) {
      std::fprintf(stderr, "kinevo: %s\n", s.message().c_str());
      exit_code = 1;
    } else {
      Editor editor(&renderer);
      EditorState& state = editor.state();
      state.SetProject(std::move(project), options.project);
      // Files: preferences, Open Recent, and the recovery offer after a crash.
      // Automated runs (script, screenshot, frame stats) leave the user's
      // preferences file alone unless they name one.
      const bool automated =
          !options.script.empty() || !options.screenshot.empty() || !options.frame_stats.empty();
      editor.menu_bar().Init(state, options.preferences, automated && options.preferences.empty());
      // Automated runs do not autosave unless asked to (--autosave-seconds):
      // a long scripted session on a real project must not leave a recovery
      // file beside it for the next interactive start to offer.
      editor.menu_bar().SetAutosaveOverride(
          automated && options.autosave_seconds < 0.0f ? 0.0f : options.autosave_seconds);
      editor.menu_bar().ProjectOpened(state);
      state.Log("Vulkan on " + renderer.DeviceName() + ", presenting with " +
                renderer.PresentModeName());
      if (!renderer.present_note().empty()) state.Log(renderer.present_note());
      // Tests check which presentation path a run took.
      if (automated) std::printf("present %s\n", renderer.PresentModeName().c_str());
      // The start screen: without a project on the command line, unless a
      // recovery is offered or the run is automated (--start-screen asks).
      editor.start_screen().Init(
          options.preferences.empty() ? DefaultPreferencesPath() : options.preferences,
          automated && options.preferences.empty());
      if (options.project.empty() && state.recovery_offer.empty() &&
          (options.start_screen || (!automated && state.preferences.show_start_screen))) {
        editor.start_screen().Open(state);
      }
      if (!options.clip.empty() && !state.SelectClipByName(options.clip)) {
        std::fprintf(stderr, "kinevo: the project has no clip '%s'\n", options.clip.c_str());
        exit_code = 2;
      }
      if (!options.select.empty() && !state.SelectJointByName(options.select)) {
        std::fprintf(stderr, "kinevo: no character in the project has a joint '%s'\n",
                     options.select.c_str());
        exit_code = 2;
      }
      state.ChangeTime(options.time);
      state.playing = options.play;
      if (options.curves) state.show_curves = true;
      const bool screenshot = !options.screenshot.empty();
      const bool stats = !options.frame_stats.empty();
      const bool scripted = !options.script.empty();
      FrameStats frame_stats;
      int frame = 0;
      auto last = std::chrono::steady_clock::now();
      const bool automated_frames = screenshot || stats || scripted;
      FramePacer pacer;
      while (exit_code == 0 && !state.quit_requested) {
        const bool busy = automated_frames || state.playing || ImGui::IsAnyMouseDown();
        const double timeout = pacer.WaitSeconds(busy);
        if (timeout > 0.0) {
          const auto before = std::chrono::steady_clock::now();
          glfwWaitEventsTimeout(timeout);
          pacer.AfterWait(
              timeout,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - before).count());
        } else {
          glfwPollEvents();
          pacer.AfterWait(0.0, 0.0);
        }
        if (glfwWindowShouldClose(window)) {
          // The window's close button asks about unsaved changes like Quit.
          glfwSetWindowShouldClose(window, GLFW_FALSE);
          editor.menu_bar().RequestQuit(state);
        }
        auto now = std::chrono::steady_clock::now();
        float dt = std::chrono::duration<float>(now - last).count();
        last = now;
        if (frame > 0) frame_stats.frame_ms.push_back(dt * 1000.0f);
        if (stats && frame >= options.frames) break;
        std::string script_shot;
        if (scripted) {
          // One script line per frame, so the window shows every step.
          if (script.Done()) break;
          core::Status line = script.Step(state, &script_shot);
          if (!line) {
            std::fprintf(stderr, "kinevo: %s:%zu: %s\n", script.file().c_str(), script.LineNumber(),
                         line.message().c_str());
            exit_code = 1;
            break;
          }
        }
        const bool capture_now =
            (screenshot && frame + 1 >= options.frames) || !script_shot.empty();
        Rgba8Image image;
        glm::vec2 selected_pixel(-1.0f);
        s = editor.Frame(std::min(dt, 0.1f), scripted ? &script : nullptr,
                         capture_now ? &image : nullptr, &selected_pixel);
        if (!s) {
          std::fprintf(stderr, "kinevo: %s\n", s.message().c_str());
          exit_code = 1;
          break;
        }
        if (stats) frame_stats.Add(editor.build_ms(), renderer.last_timings());
        ++frame;
        if (capture_now) {
          const std::string& out = script_shot.empty() ? options.screenshot : script_shot;
          core::Status written = WriteImage(image, out);
          if (!written) {
            std::fprintf(stderr, "kinevo: %s\n", written.message().c_str());
            exit_code = 1;
          } else {
            // A machine-readable line for tests: where the selected joint projects.
            std::printf("screenshot %s %dx%d selected_pixel %.1f %.1f\n", out.c_str(), image.width,
                        image.height, selected_pixel.x, selected_pixel.y);
          }
          if (script_shot.empty() || exit_code != 0) break;
        }
      }
      if (stats && exit_code == 0 && !WriteFrameStats(options.frame_stats, frame_stats)) {
        std::fprintf(stderr, "kinevo: cannot write '%s'\n", options.frame_stats.c_str());
        exit_code = 1;
      }
      editor.menu_bar().Shutdown(state);
      renderer.WaitIdle();
    }
    ImGui_ImplGlfw_Shutdown();
    // The renderer shuts the ImGui Vulkan backend down in its destructor,
    // before the context goes away.
    renderer_owner.reset();
    ImGui::DestroyContext();
  }
  glfwDestroyWindow(window);
  glfwTerminate();
  return exit_code;
}

}  // namespace kinevo::ui
