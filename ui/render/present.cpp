// Presenting window frames: the swapchain, or X11 shared memory on a CPU
// device (ui/x11_shm_present.h); DrawFrame records scene + ImGui, submits and
// presents, reading the frame back for a capture.

#include <algorithm>
#include <chrono>
#include <cstring>
#include <string>
#include <vector>

#include "imgui.h"
#include "imgui_impl_vulkan.h"
#include "ui/render/vulkan_renderer.h"
#include "ui/x11_shm_present.h"
#define GLFW_INCLUDE_NONE
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

namespace kinevo::ui {

using namespace render;  // vulkan_util.h: the helpers and constants of every renderer file

core::Status Renderer::Impl::CreateSwapchain() {
  VkSurfaceCapabilitiesKHR caps;
  KINEVO_VK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(physical_, surface_, &caps),
            "vkGetPhysicalDeviceSurfaceCapabilitiesKHR");
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(window_, &fw, &fh);
  if (caps.currentExtent.width != 0xFFFFFFFFu) {
    extent_ = caps.currentExtent;
  } else {
    extent_.width =
        std::clamp(static_cast<uint32_t>(fw), caps.minImageExtent.width, caps.maxImageExtent.width);
    extent_.height = std::clamp(static_cast<uint32_t>(fh), caps.minImageExtent.height,
                                caps.maxImageExtent.height);
  }
  if (extent_.width == 0 || extent_.height == 0) return core::Status::Ok();  // minimised
  min_image_count_ = std::max(2u, caps.minImageCount);
  // One image more than the frames in flight, so acquiring rarely waits.
  uint32_t image_count = std::max<uint32_t>(caps.minImageCount + 1, kFramesInFlight + 1);
  if (caps.maxImageCount > 0) image_count = std::min(image_count, caps.maxImageCount);
  VkSwapchainCreateInfoKHR sci{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  sci.surface = surface_;
  sci.minImageCount = image_count;
  sci.imageFormat = color_format_;
  sci.imageColorSpace = VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
  sci.imageExtent = extent_;
  sci.imageArrayLayers = 1;
  // TRANSFER_SRC lets the screenshot read the presented image back.
  sci.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT |
                   (caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
  can_capture_ = (caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT) != 0;
  sci.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  sci.preTransform = caps.currentTransform;
  sci.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
  sci.presentMode = present_mode_;
  sci.clipped = VK_TRUE;
  KINEVO_VK(vkCreateSwapchainKHR(device_, &sci, nullptr, &swapchain_), "vkCreateSwapchainKHR");
  uint32_t n = 0;
  vkGetSwapchainImagesKHR(device_, swapchain_, &n, nullptr);
  images_.resize(n);
  vkGetSwapchainImagesKHR(device_, swapchain_, &n, images_.data());

  if (core::Status s = CreateDepth(); !s) return s;
  views_.resize(n);
  framebuffers_.resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = images_[i];
    vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vi.format = color_format_;
    vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    KINEVO_VK(vkCreateImageView(device_, &vi, nullptr, &views_[i]), "vkCreateImageView");
    if (core::Status s = CreateFramebuffer(views_[i], &framebuffers_[i]); !s) return s;
  }
  if (imgui_ready_) ImGui_ImplVulkan_SetMinImageCount(min_image_count_);
  return core::Status::Ok();
}

void Renderer::Impl::DestroySwapchain() {
  for (VkFramebuffer f : framebuffers_) vkDestroyFramebuffer(device_, f, nullptr);
  for (VkImageView v : views_) vkDestroyImageView(device_, v, nullptr);
  framebuffers_.clear();
  views_.clear();
  images_.clear();
  if (depth_view_) vkDestroyImageView(device_, depth_view_, nullptr);
  if (depth_image_) vkDestroyImage(device_, depth_image_, nullptr);
  if (depth_memory_) vkFreeMemory(device_, depth_memory_, nullptr);
  depth_view_ = VK_NULL_HANDLE;
  depth_image_ = VK_NULL_HANDLE;
  depth_memory_ = VK_NULL_HANDLE;
  if (offscreen_image_) vkDestroyImage(device_, offscreen_image_, nullptr);
  if (offscreen_memory_) vkFreeMemory(device_, offscreen_memory_, nullptr);
  offscreen_image_ = VK_NULL_HANDLE;
  offscreen_memory_ = VK_NULL_HANDLE;
  if (swapchain_) vkDestroySwapchainKHR(device_, swapchain_, nullptr);
  swapchain_ = VK_NULL_HANDLE;
}

core::Status Renderer::Impl::CreateShmTargets() {
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(window_, &fw, &fh);
  extent_ = {static_cast<uint32_t>(std::max(fw, 0)), static_cast<uint32_t>(std::max(fh, 0))};
  if (extent_.width == 0 || extent_.height == 0) return core::Status::Ok();  // minimised
  if (core::Status s = CreateDepth(); !s) return s;
  const size_t bytes = static_cast<size_t>(extent_.width) * extent_.height * 4;
  images_.assign(kFramesInFlight, VK_NULL_HANDLE);
  views_.assign(kFramesInFlight, VK_NULL_HANDLE);
  framebuffers_.assign(kFramesInFlight, VK_NULL_HANDLE);
  for (int k = 0; k < kFramesInFlight; ++k) {
    FrameSlot& slot = frames_[k];
    if (core::Status s =
            CreateImage(physical_, device_, color_format_, extent_,
                        VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                        VK_IMAGE_ASPECT_COLOR_BIT, &images_[k], &slot.color_memory, &views_[k]);
        !s) {
      return s;
    }
    if (core::Status s = CreateFramebuffer(views_[k], &framebuffers_[k]); !s) return s;
    if (core::Status s = CreateBuffer(physical_, device_, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                      true, &slot.frame_buffer, &slot.frame_memory);
        !s) {
      return s;
    }
    KINEVO_VK(vkMapMemory(device_, slot.frame_memory, 0, bytes, 0, &slot.frame_mapped),
              "vkMapMemory");
  }
  can_capture_ = true;
  return shm_->Resize(static_cast<int>(extent_.width), static_cast<int>(extent_.height),
                      kFramesInFlight);
}

void Renderer::Impl::DestroyShmTargets() {
  for (FrameSlot& slot : frames_) {
    if (slot.frame_buffer) vkDestroyBuffer(device_, slot.frame_buffer, nullptr);
    if (slot.frame_memory) vkFreeMemory(device_, slot.frame_memory, nullptr);
    slot.frame_buffer = VK_NULL_HANDLE;
    slot.frame_memory = VK_NULL_HANDLE;
    slot.frame_mapped = nullptr;
  }
  for (VkImage image : images_) {
    if (image) vkDestroyImage(device_, image, nullptr);
  }
  for (FrameSlot& slot : frames_) {
    if (slot.color_memory) vkFreeMemory(device_, slot.color_memory, nullptr);
    slot.color_memory = VK_NULL_HANDLE;
  }
  // Framebuffers, views and depth go the swapchain's way; images_ were ours.
  images_.clear();
  DestroySwapchain();
}

core::Status Renderer::Impl::PresentPending() {
  if (!pending_.valid) return core::Status::Ok();
  pending_.valid = false;
  {
    const auto t = std::chrono::steady_clock::now();
    KINEVO_VK(vkWaitForFences(device_, 1, &pending_.fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
    timings_.raster_ms =
        std::chrono::duration<float, std::milli>(std::chrono::steady_clock::now() - t).count();
  }
  if (shm_) {
    // The slot's pixels are in host memory; the X server copies them out of
    // the shared buffer while the next frame is built and rasterised.
    const int k = static_cast<int>(pending_.image);
    shm_->WaitForServer(k);
    if (std::string failure = shm_->TakeFailure(); !failure.empty()) {
      present_note_ = failure;
      present_changed_ = true;
    }
    std::memcpy(shm_->buffer(k), frames_[k].frame_mapped, shm_->buffer_bytes());
    shm_->Put(k);
    return core::Status::Ok();
  }
  VkPresentInfoKHR present{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  present.waitSemaphoreCount = 1;
  present.pWaitSemaphores = &pending_.render_finished;
  present.swapchainCount = 1;
  present.pSwapchains = &swapchain_;
  present.pImageIndices = &pending_.image;
  VkResult presented = vkQueuePresentKHR(queue_, &present);
  if (presented != VK_SUCCESS && presented != VK_SUBOPTIMAL_KHR &&
      presented != VK_ERROR_OUT_OF_DATE_KHR) {
    return VkError("vkQueuePresentKHR", presented);
  }
  return core::Status::Ok();
}

void Renderer::Impl::WaitIdle() {
  if (!device_) return;
  // The last frame was submitted but not yet shown; a failed present at
  // shutdown has nothing left to report to.
  (void)PresentPending();
  vkDeviceWaitIdle(device_);
}

core::Status Renderer::Impl::DrawFrame(std::span<const SceneView> views, ImDrawData* ui,
                                       Rgba8Image* capture) {
  if (offscreen_) return core::Status::Error("DrawFrame needs a window; use RenderOffscreen");
  FrameSlot& slot = frames_[frame_index_];
  using Clock = std::chrono::steady_clock;
  auto ms_since = [](Clock::time_point t) {
    return std::chrono::duration<float, std::milli>(Clock::now() - t).count();
  };
  timings_ = FrameTimings{};
  // Shared-memory presentation shows the previous frame only now, after the
  // CPU built this one: showing it waits for its rasterisation.
  Clock::time_point t = Clock::now();
  if (core::Status s = PresentPending(); !s) return s;
  timings_.present_ms = ms_since(t);
  t = Clock::now();
  KINEVO_VK(vkWaitForFences(device_, 1, &slot.fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  timings_.wait_ms = ms_since(t);
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(window_, &fw, &fh);
  if (fw == 0 || fh == 0) return core::Status::Ok();
  const bool resized =
      static_cast<uint32_t>(fw) != extent_.width || static_cast<uint32_t>(fh) != extent_.height;
  uint32_t index = 0;
  t = Clock::now();
  if (shm_) {
    if (resized || images_.empty()) {
      vkDeviceWaitIdle(device_);
      DestroyShmTargets();
      if (core::Status s = CreateShmTargets(); !s) return s;
      if (images_.empty()) return core::Status::Ok();
    }
    index = frame_index_;  // each slot renders into its own image
  } else {
    if (swapchain_ == VK_NULL_HANDLE || resized) {
      vkDeviceWaitIdle(device_);
      DestroySwapchain();
      if (core::Status s = CreateSwapchain(); !s) return s;
      if (swapchain_ == VK_NULL_HANDLE) return core::Status::Ok();
    }
    VkResult acquired = vkAcquireNextImageKHR(device_, swapchain_, UINT64_MAX, slot.image_available,
                                              VK_NULL_HANDLE, &index);
    if (acquired == VK_ERROR_OUT_OF_DATE_KHR) {
      vkDeviceWaitIdle(device_);
      DestroySwapchain();
      return CreateSwapchain();
    }
    if (acquired != VK_SUCCESS && acquired != VK_SUBOPTIMAL_KHR)
      return VkError("vkAcquireNextImageKHR", acquired);
  }
  timings_.acquire_ms = ms_since(t);
  t = Clock::now();
  if (capture != nullptr && !can_capture_) {
    return core::Status::Error(
        "Vulkan: this surface cannot be read back (no TRANSFER_SRC usage); screenshots are "
        "unavailable");
  }
  KINEVO_VK(vkResetFences(device_, 1, &slot.fence), "vkResetFences");

  const size_t capture_bytes = static_cast<size_t>(extent_.width) * extent_.height * 4;
  if (capture != nullptr && !shm_) {
    if (core::Status s = EnsureReadback(capture_bytes); !s) return s;
  }

  VkCommandBuffer cmd = slot.command_buffer;
  if (core::Status s = BeginOneTimeCommands(cmd); !s) return s;
  VkClearValue clears[2];
  clears[0].color = kPanelClear;
  if (imgui_ready_) {
    // A theme whose WindowBg is fully transparent gets its colour from this
    // clear instead: ImGui then emits no background quads, and lavapipe no
    // longer blends ~60% of the window every frame (see docs/PERFORMANCE.md).
    const ImVec4 bg = ImGui::GetStyle().Colors[ImGuiCol_WindowBg];
    if (bg.w == 0.0f) clears[0].color = {{bg.x, bg.y, bg.z, 1.0f}};
  }
  clears[1].depthStencil = {1.0f, 0};
  VkRenderPassBeginInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  rp.renderPass = render_pass_;
  rp.framebuffer = framebuffers_[index];
  rp.renderArea = {{0, 0}, extent_};
  rp.clearValueCount = 2;
  rp.pClearValues = clears;
  vkCmdBeginRenderPass(cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
  if (core::Status s = RecordScenes(slot, views); !s) return s;
  if (ui != nullptr && imgui_ready_) ImGui_ImplVulkan_RenderDrawData(ui, cmd);
  vkCmdEndRenderPass(cmd);
  if (shm_) {
    RecordCopyToReadback(cmd, images_[index], VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                         slot.frame_buffer);
  } else if (capture != nullptr) {
    RecordCopyToReadback(cmd, images_[index], VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, readback_buffer_);
  }
  KINEVO_VK(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");

  VkPipelineStageFlags wait_stage = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  if (!shm_) {
    submit.waitSemaphoreCount = 1;
    submit.pWaitSemaphores = &slot.image_available;
    submit.pWaitDstStageMask = &wait_stage;
    submit.signalSemaphoreCount = 1;
    submit.pSignalSemaphores = &slot.render_finished;
  }
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd;
  timings_.record_ms = ms_since(t);
  t = Clock::now();
  KINEVO_VK(vkQueueSubmit(queue_, 1, &submit, slot.fence), "vkQueueSubmit");
  timings_.submit_ms = ms_since(t);
  pending_ = PendingPresent{true, index, slot.render_finished, slot.fence};
  frame_index_ = (frame_index_ + 1) % kFramesInFlight;
  if (defer_present_ && capture == nullptr) return core::Status::Ok();
  t = Clock::now();
  if (core::Status s = PresentPending(); !s) return s;
  timings_.present_ms += ms_since(t);

  if (capture != nullptr) {
    KINEVO_VK(vkWaitForFences(device_, 1, &slot.fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
    ReadCapture(shm_ ? slot.frame_mapped : readback_mapped_, capture);
  }
  return core::Status::Ok();
}

void Renderer::Impl::ReadCapture(const void* pixels, Rgba8Image* capture) const {
  const size_t bytes = static_cast<size_t>(extent_.width) * extent_.height * 4;
  capture->width = static_cast<int>(extent_.width);
  capture->height = static_cast<int>(extent_.height);
  capture->pixels.resize(bytes);
  const uint8_t* src = static_cast<const uint8_t*>(pixels);
  const bool bgra =
      color_format_ == VK_FORMAT_B8G8R8A8_UNORM || color_format_ == VK_FORMAT_B8G8R8A8_SRGB;
  for (size_t i = 0; i < bytes; i += 4) {
    capture->pixels[i + 0] = src[i + (bgra ? 2 : 0)];
    capture->pixels[i + 1] = src[i + 1];
    capture->pixels[i + 2] = src[i + (bgra ? 0 : 2)];
    capture->pixels[i + 3] = 255;
  }
}

}  // namespace kinevo::ui
