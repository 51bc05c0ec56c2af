#pragma once

// The editor's Vulkan renderer: the scene pipeline (triangles + lines) and
// Dear ImGui on top in the same render pass, drawn either to a window's
// swapchain or, with no window or display at all, to an offscreen colour +
// depth image that is read back (kinevo-cli render). Lavapipe runs this same
// code where there is no GPU.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

// Vulkan first: a file that included <GLFW/glfw3.h> before this header
// (without GLFW_INCLUDE_VULKAN) still gets the Vulkan types.
#include <vulkan/vulkan.h>
#define GLFW_INCLUDE_NONE
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include "core/base/status.h"
#include "ui/scene_mesh.h"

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

class X11ShmPresenter;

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
  std::string DeviceName() const { return device_name_; }
  // How frames reach the window: "x11-shm" (a CPU device drawing into an X11
  // window, see ui/x11_shm_present.h), else the swapchain's present mode
  // "mailbox", "immediate" or "fifo"; "offscreen" without a window.
  std::string PresentModeName() const;
  // Why the X11 shared-memory path is not used, when it was considered and
  // refused ("" otherwise); the editor logs it.
  const std::string& present_note() const { return present_note_; }

  // Renders the scene into `rect` and the ImGui draw data over everything,
  // then presents: through the swapchain at once, through X11 shared memory
  // at the start of the next call (WaitIdle shows the last frame). The window is cleared to the
  // panel colour, or to the ImGui style's WindowBg colour when its alpha is 0 (then panels cost no
  // fill). With `capture`, the presented image is also read back. Up to kFramesInFlight frames are
  // queued, so the CPU builds the next frame while the previous one rasterises.
  core::Status DrawFrame(const SceneGeometry& geometry, const glm::mat4& view_proj,
                         const glm::vec3& eye, const ViewportRect& rect, ImDrawData* ui,
                         Rgba8Image* capture);
  // Offscreen mode: renders the scene over the whole image, waits for it and
  // reads it back into `out`.
  core::Status RenderOffscreen(const SceneGeometry& geometry, const glm::mat4& view_proj,
                               const glm::vec3& eye, RgbaFloatImage* out);
  void WaitIdle();
  const FrameTimings& last_timings() const { return timings_; }

  static constexpr int kFramesInFlight = 2;

 private:
  struct FrameSlot {
    VkCommandBuffer command_buffer = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    VkSemaphore image_available = VK_NULL_HANDLE;
    VkSemaphore render_finished = VK_NULL_HANDLE;
    // Persistently mapped, host-coherent; grows and never shrinks.
    VkBuffer vertex_buffer = VK_NULL_HANDLE;
    VkDeviceMemory vertex_memory = VK_NULL_HANDLE;
    void* vertex_mapped = nullptr;
    size_t vertex_capacity = 0;
    // X11 shared-memory presentation only: the slot's colour target
    // (images_/views_/framebuffers_[slot]) and the host buffer it is copied
    // into for the X server.
    VkDeviceMemory color_memory = VK_NULL_HANDLE;
    VkBuffer frame_buffer = VK_NULL_HANDLE;
    VkDeviceMemory frame_memory = VK_NULL_HANDLE;
    void* frame_mapped = nullptr;
  };

  core::Status PresentPending();
  core::Status CreateShmTargets();
  void DestroyShmTargets();
  // Reads the slot's finished frame (host memory) into `capture`.
  void ReadCapture(const void* pixels, Rgba8Image* capture) const;
  core::Status CreateInstance(bool for_window);
  core::Status PickDevice();
  core::Status CreateDeviceAndFrames(bool swapchain);
  core::Status CreateRenderPass(VkImageLayout color_final_layout);
  core::Status CreatePipelines();
  core::Status CreateDepth();
  // A framebuffer of `color` and the depth image at extent_.
  core::Status CreateFramebuffer(VkImageView color, VkFramebuffer* out);
  core::Status CreateSwapchain();
  void DestroySwapchain();
  core::Status CreateOffscreenTarget();
  core::Status EnsureVertexCapacity(FrameSlot& slot, size_t bytes);
  core::Status EnsureReadback(size_t bytes);
  // Copies the geometry into the slot's buffer and records the scene draws
  // into `rect` (render pass already begun).
  core::Status RecordScene(FrameSlot& slot, const SceneGeometry& geometry,
                           const glm::mat4& view_proj, const glm::vec3& eye,
                           const ViewportRect& rect);
  void RecordCopyToReadback(VkCommandBuffer cmd, VkImage image, VkImageLayout layout,
                            VkBuffer buffer);

  GLFWwindow* window_ = nullptr;
  bool offscreen_ = false;
  VkInstance instance_ = VK_NULL_HANDLE;
  VkSurfaceKHR surface_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  uint32_t queue_family_ = 0;
  VkQueue queue_ = VK_NULL_HANDLE;
  std::string device_name_;

  VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
  VkPresentModeKHR present_mode_ = VK_PRESENT_MODE_FIFO_KHR;
  VkFormat color_format_ = VK_FORMAT_B8G8R8A8_UNORM;
  VkExtent2D extent_{0, 0};
  std::vector<VkImage> images_;
  std::vector<VkImageView> views_;
  std::vector<VkFramebuffer> framebuffers_;
  VkImage depth_image_ = VK_NULL_HANDLE;
  VkDeviceMemory depth_memory_ = VK_NULL_HANDLE;
  VkImageView depth_view_ = VK_NULL_HANDLE;
  uint32_t min_image_count_ = 2;
  bool can_capture_ = false;

  // Offscreen mode's colour target (framebuffers_[0] renders into it).
  VkImage offscreen_image_ = VK_NULL_HANDLE;
  VkDeviceMemory offscreen_memory_ = VK_NULL_HANDLE;

  VkRenderPass render_pass_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline triangle_pipeline_ = VK_NULL_HANDLE;
  VkPipeline line_pipeline_ = VK_NULL_HANDLE;
  VkDescriptorPool imgui_pool_ = VK_NULL_HANDLE;
  bool imgui_ready_ = false;

  VkCommandPool command_pool_ = VK_NULL_HANDLE;
  std::array<FrameSlot, kFramesInFlight> frames_{};
  uint32_t frame_index_ = 0;
  FrameTimings timings_;
  // The frame submitted last. The swapchain presents it at once; X11 shared
  // memory at the start of the next DrawFrame (at once for a capture).
  struct PendingPresent {
    bool valid = false;
    uint32_t image = 0;
    VkSemaphore render_finished = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
  };
  PendingPresent pending_;
  bool defer_present_ = false;
  std::unique_ptr<X11ShmPresenter> shm_;  // set: frames go to the window through MIT-SHM
  std::string present_note_;

  VkBuffer readback_buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory readback_memory_ = VK_NULL_HANDLE;
  void* readback_mapped_ = nullptr;
  size_t readback_capacity_ = 0;
};

}  // namespace kinevo::ui
