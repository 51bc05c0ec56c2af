#pragma once

// The editor's Vulkan renderer: one window surface, a swapchain with a depth
// buffer, the scene pipeline (triangles + lines) and Dear ImGui on top in the
// same render pass. Lavapipe runs this same code where there is no GPU.

#include <cstdint>
#include <string>
#include <vector>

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

struct ViewportRect {
  float x = 0, y = 0, width = 1, height = 1;  // framebuffer pixels
};

class Renderer {
 public:
  Renderer() = default;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  ~Renderer();

  core::Status Init(GLFWwindow* window);
  // Initialises the ImGui Vulkan backend against this renderer's render pass.
  core::Status InitImGui();
  std::string DeviceName() const { return device_name_; }

  // Renders the scene into `rect` and the ImGui draw data over everything,
  // then presents. With `capture`, the presented image is also read back.
  core::Status DrawFrame(const SceneGeometry& geometry, const glm::mat4& view_proj,
                         const glm::vec3& eye, const ViewportRect& rect, ImDrawData* ui,
                         Rgba8Image* capture);
  void WaitIdle();

 private:
  core::Status CreateSwapchain();
  void DestroySwapchain();
  core::Status CreatePipelines();
  core::Status EnsureVertexCapacity(size_t bytes);

  GLFWwindow* window_ = nullptr;
  VkInstance instance_ = VK_NULL_HANDLE;
  VkSurfaceKHR surface_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  uint32_t queue_family_ = 0;
  VkQueue queue_ = VK_NULL_HANDLE;
  std::string device_name_;

  VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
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

  VkRenderPass render_pass_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline triangle_pipeline_ = VK_NULL_HANDLE;
  VkPipeline line_pipeline_ = VK_NULL_HANDLE;
  VkDescriptorPool imgui_pool_ = VK_NULL_HANDLE;
  bool imgui_ready_ = false;

  VkCommandPool command_pool_ = VK_NULL_HANDLE;
  VkCommandBuffer command_buffer_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  VkSemaphore image_available_ = VK_NULL_HANDLE;
  VkSemaphore render_finished_ = VK_NULL_HANDLE;

  VkBuffer vertex_buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory vertex_memory_ = VK_NULL_HANDLE;
  void* vertex_mapped_ = nullptr;
  size_t vertex_capacity_ = 0;

  VkBuffer readback_buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory readback_memory_ = VK_NULL_HANDLE;
  size_t readback_capacity_ = 0;
};

}  // namespace kinevo::ui
