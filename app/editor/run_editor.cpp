#include "app/editor/run_editor.h"

// Section index: options (the command line); frame stats; RunEditor (the
// window, the renderer, the ImGui context and the main loop).
//
// As Dear ImGui's examples do, this file wires one platform backend (GLFW,
// ui/backend/glfw_window.h) and one renderer (Vulkan, ui/renderer.h) to the
// editor (ui/editor.h) and owns the loop; the editor knows neither.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "core/base/subprocess.h"
#include "core/io/motion_file.h"
#include "core/project/project_io.h"
#include "imgui.h"
#include "ui/backend/glfw_window.h"
#include "ui/editor.h"
#include "ui/editor_state.h"
#include "ui/frame_pacing.h"
#include "ui/image_file.h"
#include "ui/renderer.h"
#include "ui/script/ui_script.h"

namespace kinevo::app {
namespace {

bool ParseOptions(int argc, char** argv, ui::EditorOptions* o, std::string* error) {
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

// Per-frame wall times for --frame-stats: the whole frame and its phases.
struct FrameStats {
  std::vector<float> frame_ms, build_ms, wait_ms, acquire_ms, record_ms, submit_ms, present_ms,
      raster_ms;
  void Add(float build, const ui::FrameTimings& t) {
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
  // FBX, Collada and Assimp's other formats are read in a kinevo-import
  // process: a file that aborts Assimp ends that process, not the editor.
  core::SetImportWorker(core::ExecutableBeside("kinevo-import"));
  ui::EditorOptions options;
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
  ui::UiScript script;
  if (!options.script.empty()) {
    core::Status loaded = script.Load(options.script);
    if (!loaded) {
      std::fprintf(stderr, "kinevo: %s\n", loaded.message().c_str());
      return 2;
    }
  }

  core::Expected<std::unique_ptr<ui::GlfwWindow>> opened =
      ui::GlfwWindow::Open(options.width, options.height, "Kinevo");
  if (!opened) {
    std::fprintf(stderr, "kinevo: %s\n", opened.message().c_str());
    return 1;
  }
  ui::GlfwWindow& window = **opened;
  int exit_code = 0;
  {
    auto renderer_owner = std::make_unique<ui::Renderer>();
    ui::Renderer& renderer = *renderer_owner;
    core::Status s = renderer.Init(window.handle());
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ui::Editor::ApplyTheme();
    window.InitImGui();
    if (s) s = renderer.InitImGui();
    if (!s) {
      std::fprintf(stderr, "kinevo: %s\n", s.message().c_str());
      exit_code = 1;
    } else {
      ui::Editor editor(&renderer);
      ui::EditorState& state = editor.state();
      core::Status started = editor.Start(std::move(project), options);
      // Tests check which presentation path a run took.
      if (options.automated()) std::printf("present %s\n", renderer.PresentModeName().c_str());
      if (!started) {
        std::fprintf(stderr, "kinevo: %s\n", started.message().c_str());
        exit_code = 2;
      }
      const bool screenshot = !options.screenshot.empty();
      const bool stats = !options.frame_stats.empty();
      const bool scripted = !options.script.empty();
      FrameStats frame_stats;
      int frame = 0;
      auto last = std::chrono::steady_clock::now();
      const bool automated_frames = screenshot || stats || scripted;
      ui::FramePacer pacer;
      while (exit_code == 0 && !state.quit_requested) {
        const double timeout = pacer.WaitSeconds(automated_frames || editor.Busy());
        if (timeout > 0.0) {
          const auto before = std::chrono::steady_clock::now();
          window.WaitEvents(timeout);
          pacer.AfterWait(
              timeout,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - before).count());
        } else {
          window.WaitEvents(0.0);
          pacer.AfterWait(0.0, 0.0);
        }
        if (window.TakeCloseRequest()) editor.RequestClose();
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
        ui::Rgba8Image image;
        glm::vec2 selected_pixel(-1.0f);
        window.NewFrame();
        if (!state.gamepad.scripted) {
          const ui::GlfwWindow::Gamepad g = window.ReadGamepad();
          state.gamepad.connected = g.connected;
          state.gamepad.left = {g.left_x, g.left_y};
          state.gamepad.right = {g.right_x, g.right_y};
        }
        // A monkey run advances by a fixed step so that its seed replays exactly.
        const float step = scripted && script.FixedFrameSeconds() > 0.0f
                               ? script.FixedFrameSeconds()
                               : std::min(dt, 0.1f);
        s = editor.Frame(step, scripted ? &script : nullptr, capture_now ? &image : nullptr,
                         &selected_pixel);
        if (!s) {
          std::fprintf(stderr, "kinevo: %s\n", s.message().c_str());
          exit_code = 1;
          break;
        }
        if (stats) frame_stats.Add(editor.build_ms(), renderer.last_timings());
        ++frame;
        if (capture_now) {
          const std::string& out = script_shot.empty() ? options.screenshot : script_shot;
          core::Status written = ui::WriteImage(image, out);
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
      editor.Shutdown();
      renderer.WaitIdle();
    }
    window.ShutdownImGui();
    // The renderer shuts the ImGui Vulkan backend down in its destructor,
    // before the context goes away.
    renderer_owner.reset();
    ImGui::DestroyContext();
  }
  return exit_code;
}

}  // namespace kinevo::app
