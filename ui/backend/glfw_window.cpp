#include "ui/backend/glfw_window.h"

#include <cstdio>
#include <string>

#include "imgui.h"
#include "imgui_impl_glfw.h"
#define GLFW_INCLUDE_NONE
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

namespace kinevo::ui {
namespace {

void GlfwError(int code, const char* message) {
  std::fprintf(stderr, "GLFW error %d: %s\n", code, message);
}

}  // namespace

core::Expected<std::unique_ptr<GlfwWindow>> GlfwWindow::Open(int width, int height,
                                                             const char* title) {
  glfwSetErrorCallback(GlfwError);
  if (!glfwInit()) {
    return core::Status::Error("cannot open a window (no display? run under xvfb-run)");
  }
  if (!glfwVulkanSupported()) {
    glfwTerminate();
    return core::Status::Error("no Vulkan loader/ICD found (install mesa-vulkan-drivers)");
  }
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  GLFWwindow* window = glfwCreateWindow(width, height, title, nullptr, nullptr);
  if (window == nullptr) {
    glfwTerminate();
    return core::Status::Error("cannot create a " + std::to_string(width) + "x" +
                               std::to_string(height) + " window");
  }
  return std::unique_ptr<GlfwWindow>(new GlfwWindow(window));
}

GlfwWindow::~GlfwWindow() {
  if (imgui_) ShutdownImGui();
  glfwDestroyWindow(window_);
  glfwTerminate();
}

void GlfwWindow::InitImGui() {
  ImGui_ImplGlfw_InitForVulkan(window_, true);
  imgui_ = true;
}

void GlfwWindow::ShutdownImGui() {
  if (!imgui_) return;
  ImGui_ImplGlfw_Shutdown();
  imgui_ = false;
}

void GlfwWindow::NewFrame() {
  ImGui_ImplGlfw_NewFrame();
}

void GlfwWindow::WaitEvents(double timeout_seconds) {
  if (timeout_seconds > 0.0) {
    glfwWaitEventsTimeout(timeout_seconds);
  } else {
    glfwPollEvents();
  }
}

GlfwWindow::Gamepad GlfwWindow::ReadGamepad() const {
  Gamepad g;
  for (int jid = GLFW_JOYSTICK_1; jid <= GLFW_JOYSTICK_LAST; ++jid) {
    GLFWgamepadstate state;
    if (!glfwJoystickIsGamepad(jid) || !glfwGetGamepadState(jid, &state)) continue;
    g.connected = true;
    g.left_x = state.axes[GLFW_GAMEPAD_AXIS_LEFT_X];
    g.left_y = state.axes[GLFW_GAMEPAD_AXIS_LEFT_Y];
    g.right_x = state.axes[GLFW_GAMEPAD_AXIS_RIGHT_X];
    g.right_y = state.axes[GLFW_GAMEPAD_AXIS_RIGHT_Y];
    break;
  }
  return g;
}

bool GlfwWindow::TakeCloseRequest() {
  if (!glfwWindowShouldClose(window_)) return false;
  glfwSetWindowShouldClose(window_, GLFW_FALSE);
  return true;
}

}  // namespace kinevo::ui
