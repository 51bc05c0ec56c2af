#pragma once

// The Vulkan renderer behind ui/renderer.h: every Vulkan object it owns and
// the steps that make them. Only the renderer's own files include this
// (window side). Section index, by file:
//   device.cpp            instance, device, frame slots, render pass, depth,
//                         framebuffers, window Init, the ImGui backend
//   scene_pass.cpp        pipelines, vertex buffers, the scene's draws
//   present.cpp           swapchain, X11 shared-memory targets, DrawFrame
//   offscreen_target.cpp  offscreen Init and target, read-back, RenderOffscreen

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "ui/render/vulkan_util.h"
#include "ui/renderer.h"

namespace kinevo::ui {

class X11ShmPresenter;

struct Renderer::Impl {
  Impl();
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl();

  // The public Renderer's calls (ui/renderer.h says their contracts).
  core::Status Init(GLFWwindow* window);
  core::Status InitOffscreen(int width, int height);
  core::Status InitImGui();
  std::string PresentModeName() const;
  core::Status DrawFrame(std::span<const SceneView> views, ImDrawData* ui, Rgba8Image* capture);
  core::Status RenderOffscreen(const SceneGeometry& geometry, const glm::mat4& view_proj,
                               const glm::vec3& eye, RgbaFloatImage* out);
  void WaitIdle();

  static constexpr int kFramesInFlight = Renderer::kFramesInFlight;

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
  // Copies every view's geometry into the slot's buffer and records each
  // view's draws into its rectangle (render pass already begun).
  core::Status RecordScenes(FrameSlot& slot, std::span<const SceneView> views);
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
  // SceneGeometry::instanced: per-vertex mesh (binding 0) and per-instance
  // rows + colour (binding 1), scene_instanced.vert.
  VkPipeline instanced_pipeline_ = VK_NULL_HANDLE;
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
  bool present_changed_ = false;  // present_note_ changed mid-session (TakePresentChange)

  VkBuffer readback_buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory readback_memory_ = VK_NULL_HANDLE;
  void* readback_mapped_ = nullptr;
  size_t readback_capacity_ = 0;
};

}  // namespace kinevo::ui
