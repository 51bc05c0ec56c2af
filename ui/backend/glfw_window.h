#pragma once

// The editor's platform backend: one GLFW window for Vulkan, its events, and
// the ImGui GLFW backend (input into ImGui's IO). A main loop opens it, hands
// handle() to Renderer::Init, and each frame waits for or polls events and
// calls NewFrame() before Editor::Frame. Nothing else in ui/ names GLFW,
// except key_input_glfw.cpp (key codes) and the renderer (surface, size).

#include <memory>

#include "core/base/status.h"

struct GLFWwindow;

namespace kinevo::ui {

class GlfwWindow {
 public:
  // Initialises GLFW and opens a width x height window (screen coordinates)
  // without a client API. Errors say what is missing ("cannot open a window
  // (no display? run under xvfb-run)", "no Vulkan loader/ICD found ...").
  static core::Expected<std::unique_ptr<GlfwWindow>> Open(int width, int height, const char* title);
  GlfwWindow(const GlfwWindow&) = delete;
  GlfwWindow& operator=(const GlfwWindow&) = delete;
  // Destroys the window and terminates GLFW; call ShutdownImGui first if
  // InitImGui ran.
  ~GlfwWindow();

  GLFWwindow* handle() const { return window_; }

  // The ImGui GLFW backend, installing its input callbacks. Call after
  // ImGui::CreateContext; ShutdownImGui before ImGui::DestroyContext.
  void InitImGui();
  void ShutdownImGui();
  // Feeds this frame's display size, time and input to ImGui; call before
  // Editor::Frame.
  void NewFrame();

  // The first joystick that GLFW knows as a gamepad (its SDL mapping):
  // the sticks in [-1, 1], y down. Not connected: all zero.
  struct Gamepad {
    bool connected = false;
    float left_x = 0.0f, left_y = 0.0f, right_x = 0.0f, right_y = 0.0f;
  };
  Gamepad ReadGamepad() const;

  // Sleeps until an event arrives or `timeout_seconds` pass; 0 or less polls.
  void WaitEvents(double timeout_seconds);
  // True once after the user pressed the window's close button; the close
  // flag is cleared so that the editor decides (unsaved changes).
  bool TakeCloseRequest();

 private:
  explicit GlfwWindow(GLFWwindow* window) : window_(window) {}

  GLFWwindow* window_;
  bool imgui_ = false;
};

}  // namespace kinevo::ui
