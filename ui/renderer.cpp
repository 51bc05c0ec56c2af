#include "ui/renderer.h"

// The public Renderer forwards to Renderer::Impl (ui/render/), which owns
// every Vulkan object; this file and its callers see no Vulkan type.

#include <algorithm>
#include <cmath>

#include "imgui_impl_vulkan.h"
#include "ui/render/vulkan_renderer.h"

namespace kinevo::ui {

float LinearFromDisplay(float v) {
  v = std::clamp(v, 0.0f, 1.0f);
  return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {}
Renderer::~Renderer() = default;

core::Status Renderer::Init(GLFWwindow* window) {
  return impl_->Init(window);
}

core::Status Renderer::InitOffscreen(int width, int height) {
  return impl_->InitOffscreen(width, height);
}

core::Status Renderer::InitImGui() {
  return impl_->InitImGui();
}

void Renderer::NewImGuiFrame() {
  ImGui_ImplVulkan_NewFrame();
}

std::string Renderer::DeviceName() const {
  return impl_->device_name_;
}

std::string Renderer::PresentModeName() const {
  return impl_->PresentModeName();
}

const std::string& Renderer::present_note() const {
  return impl_->present_note_;
}

std::string Renderer::TakePresentChange() {
  if (!impl_->present_changed_) return "";
  impl_->present_changed_ = false;
  return impl_->present_note_;
}

core::Status Renderer::DrawFrame(const SceneGeometry& geometry, const glm::mat4& view_proj,
                                 const glm::vec3& eye, const ViewportRect& rect, ImDrawData* ui,
                                 Rgba8Image* capture) {
  const SceneView view{&geometry, view_proj, eye, rect};
  return impl_->DrawFrame(std::span<const SceneView>(&view, 1), ui, capture);
}

core::Status Renderer::DrawFrame(std::span<const SceneView> views, ImDrawData* ui,
                                 Rgba8Image* capture) {
  return impl_->DrawFrame(views, ui, capture);
}

core::Status Renderer::RenderOffscreen(const SceneGeometry& geometry, const glm::mat4& view_proj,
                                       const glm::vec3& eye, RgbaFloatImage* out) {
  return impl_->RenderOffscreen(geometry, view_proj, eye, out);
}

void Renderer::WaitIdle() {
  impl_->WaitIdle();
}

const FrameTimings& Renderer::last_timings() const {
  return impl_->timings_;
}

}  // namespace kinevo::ui
