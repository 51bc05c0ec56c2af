#pragma once

// The Kinevo editor's window content: the shared EditorState and the panels,
// one ImGui frame at a time. It owns no window and no loop: a main loop
// (app/editor/) opens the platform window (a backend in ui/backend/) and the
// Renderer, creates the ImGui context, and then, every frame, lets the
// backend start its ImGui frame and calls Editor::Frame.

#include <memory>
#include <string>

#include <glm/vec2.hpp>

#include "core/base/status.h"
#include "core/project/project.h"
#include "ui/renderer.h"

namespace kinevo::ui {

struct EditorState;
class UiScript;

// What the command line asks of the editor (app/editor/ parses it).
struct EditorOptions {
  std::string project;     // PROJECT.kinevo ("" : an empty project)
  std::string screenshot;  // --screenshot OUT.png
  int frames = 3;          // --frames N (>= 1): frames before the screenshot / stats end
  float time = 0.0f;       // --time T, seconds
  std::string select;      // --select JOINT
  std::string clip;        // --clip NAME
  int width = 1280;        // --size WxH, screen coordinates
  int height = 720;
  bool curves = false;             // --curves: the curve editor instead of the dope sheet
  std::string script;              // --script FILE (tests/ui/*.script)
  bool play = false;               // --play
  std::string frame_stats;         // --frame-stats OUT.json
  std::string preferences;         // --preferences FILE ("" : the default place)
  float autosave_seconds = -1.0f;  // --autosave-seconds S (negative: the preference)
  bool start_screen = false;       // --start-screen: show it even in an automated run

  // Scripted, screenshot and frame-stats runs: they leave the user's
  // preferences and recovery files alone unless told otherwise.
  bool automated() const { return !script.empty() || !screenshot.empty() || !frame_stats.empty(); }
};

class Editor {
 public:
  // `renderer` is initialised (window mode, ImGui backend too) and outlives
  // the editor.
  explicit Editor(Renderer* renderer);
  Editor(const Editor&) = delete;
  Editor& operator=(const Editor&) = delete;
  ~Editor();

  // The editor's look: ImGui style, colours and font. Call once after
  // ImGui::CreateContext, before the backends build their font texture.
  static void ApplyTheme();

  // Takes the project (loaded from options.project, or empty) and applies
  // the options: preferences, autosave, recovery offer, start screen, the
  // clip, joint, time and play state asked for. An error names the option
  // that cannot be honoured ("the project has no clip 'kick'"); the editor is
  // still usable and Shutdown must still be called.
  core::Status Start(core::Project project, const EditorOptions& options);

  // One frame: panels, shortcuts, the scene, then Renderer::DrawFrame. The
  // platform backend's ImGui NewFrame must have run just before; `script`
  // (optional) overrides this frame's input. With `capture`, the presented
  // image is read back; `selected_pixel` receives where the selected joint
  // projects (-1, -1 when none). `dt` is seconds since the last frame.
  core::Status Frame(float dt, UiScript* script, Rgba8Image* capture, glm::vec2* selected_pixel);

  // The window's close button: asks about unsaved changes like File > Quit.
  void RequestClose();
  // True while the editor needs frames at the display rate (playing, or a
  // mouse button held); else the main loop may sleep until input arrives.
  bool Busy() const;
  // Saves preferences and stops background jobs; call before the renderer
  // goes away.
  void Shutdown();

  EditorState& state();
  // Wall time of the last Frame() before it handed the frame to the renderer:
  // input, panels, scene geometry, ImGui::Render.
  float build_ms() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kinevo::ui
