#pragma once

// The editor's Vulkan renderer: the scene pipeline (triangles + lines) and
// Dear ImGui on top in the same render pass, drawn either to a window's
// swapchain or, with no window or display at all, to an offscreen colour +
// depth image that is read back (kinevo-cli render). Lavapipe runs this same
// code where there is no GPU.

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/base/status.h"
#include "ui/scene_mesh.h"

// Opaque here: callers pass the window and ImGui's draw data through; only
// the renderer's files (ui/render/) see Vulkan, GLFW and the ImGui backend.
struct GLFWwindow;
struct ImDrawData;

namespace kinevo::ui {

struct Rgba8Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;  // RGBA, rows top to bottom
};

// Offscreen read-back: RGBA floats, rows top to bottom. The values are the
// shader's output, which is display-referred (sRGB-encoded, as the window
// shows it); LinearFromDisplay converts for linear formats such as EXR.
struct RgbaFloatImage {
  int width = 0;
  int height = 0;
  std::vector<float> pixels;
};

float LinearFromDisplay(float encoded);  // the sRGB transfer function, inverted

// Where the last DrawFrame spent its wall time, in milliseconds (for
// --frame-stats and the frame-time bench): presenting (raster_ms of it spent
// waiting for the frame's rasterisation; with the swapchain on lavapipe the
// present also copies the image to the X server), waiting for the frame
// slot's fence, acquiring the image, recording and submitting.
struct FrameTimings {
  float wait_ms = 0, acquire_ms = 0, record_ms = 0, submit_ms = 0, present_ms = 0, raster_ms = 0;
};

struct ViewportRect {
  float x = 0, y = 0, width = 1, height = 1;  // framebuffer pixels
};

// One view of a frame: `geometry` drawn into `rect` from its own camera.
// Several views share the frame's one render pass (the Evolve grid's tiles).
struct SceneView {
  const SceneGeometry* geometry = nullptr;  // not owned; nullptr draws nothing
  glm::mat4 view_proj{1.0f};
  glm::vec3 eye{0.0f};
  ViewportRect rect;
};

class Renderer {
 public:
  Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  ~Renderer();

  // Window mode: a swapchain on the window's surface.
  core::Status Init(GLFWwindow* window);
  // Offscreen mode: no window, surface or display; renders width x height
  // frames with RenderOffscreen. Needs only a Vulkan device with a graphics
  // queue (lavapipe headless is enough).
  core::Status InitOffscreen(int width, int height);
  // Initialises the ImGui Vulkan backend against this renderer's render pass
  // (window mode).
  core::Status InitImGui();
  // Starts the ImGui Vulkan backend's frame; call once per frame before
  // ImGui::NewFrame (window mode).
  void NewImGuiFrame();
  std::string DeviceName() const;
  // How frames reach the window: "x11-shm" (a CPU device drawing into an X11
  // window, see ui/x11_shm_present.h; "x11-socket" once an X error made it
  // give up shared memory), else the swapchain's present mode
  // "mailbox", "immediate" or "fifo"; "offscreen" without a window.
  std::string PresentModeName() const;
  // Why the X11 shared-memory path is not used, when it was considered and
  // refused ("" otherwise); the editor logs it.
  const std::string& present_note() const;
  // A change of presentation mid-session (shared memory given up after an X
  // error, see ui/x11_shm_present.h), once; "" otherwise. The editor logs it.
  std::string TakePresentChange();

  // Renders the scene into `rect` and the ImGui draw data over everything,
  // then presents: through the swapchain at once, through X11 shared memory
  // at the start of the next call (WaitIdle shows the last frame). The window is cleared to the
  // panel colour, or to the ImGui style's WindowBg colour when its alpha is 0 (then panels cost no
  // fill). With `capture`, the presented image is also read back. Up to kFramesInFlight frames are
  // queued, so the CPU builds the next frame while the previous one rasterises.
  core::Status DrawFrame(const SceneGeometry& geometry, const glm::mat4& view_proj,
                         const glm::vec3& eye, const ViewportRect& rect, ImDrawData* ui,
                         Rgba8Image* capture);
  // The same with any number of views, each cleared to the viewport colour
  // and clipped to its rectangle (its own viewport and scissor), all in one
  // render pass and one vertex upload, then the ImGui draw data over them.
  // The views' geometry is copied before the call returns.
  core::Status DrawFrame(std::span<const SceneView> views, ImDrawData* ui, Rgba8Image* capture);
  // Offscreen mode: renders the scene over the whole image, waits for it and
  // reads it back into `out`.
  core::Status RenderOffscreen(const SceneGeometry& geometry, const glm::mat4& view_proj,
                               const glm::vec3& eye, RgbaFloatImage* out);
  void WaitIdle();
  const FrameTimings& last_timings() const;

  static constexpr int kFramesInFlight = 2;

 private:
  // Every Vulkan object and the steps that make them (ui/render/vulkan_renderer.h).
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kinevo::ui
