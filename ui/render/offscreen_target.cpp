// Offscreen mode (kinevo-cli render, the Render menu): a colour + depth
// target with no window or display, and the read-back buffer it and captures
// are copied into.

#include <algorithm>
#include <cstring>
#include <string>

#include <glm/gtc/packing.hpp>

#include "ui/render/vulkan_renderer.h"

namespace kinevo::ui {

using namespace render;  // vulkan_util.h: the helpers and constants of every renderer file

core::Status Renderer::Impl::InitOffscreen(int width, int height) {
  if (width < 1 || height < 1 || width > 16384 || height > 16384) {
    return core::Status::Error("offscreen size " + std::to_string(width) + "x" +
                               std::to_string(height) + " is out of range (1 to 16384)");
  }
  offscreen_ = true;
  extent_ = {static_cast<uint32_t>(width), static_cast<uint32_t>(height)};
  if (core::Status s = CreateInstance(false); !s) return s;
  if (core::Status s = PickDevice(); !s) return s;
  if (core::Status s = CreateDeviceAndFrames(false); !s) return s;
  VkFormatProperties fp;
  vkGetPhysicalDeviceFormatProperties(physical_, kOffscreenFormat, &fp);
  const VkFormatFeatureFlags need =
      VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BLEND_BIT | VK_FORMAT_FEATURE_TRANSFER_SRC_BIT;
  color_format_ =
      (fp.optimalTilingFeatures & need) == need ? kOffscreenFormat : VK_FORMAT_R8G8B8A8_UNORM;
  if (core::Status s = CreateRenderPass(VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL); !s) return s;
  if (core::Status s = CreatePipelines(); !s) return s;
  return CreateOffscreenTarget();
}

core::Status Renderer::Impl::CreateOffscreenTarget() {
  if (core::Status s = CreateDepth(); !s) return s;
  views_.resize(1);
  if (core::Status s =
          CreateImage(physical_, device_, color_format_, extent_,
                      VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                      VK_IMAGE_ASPECT_COLOR_BIT, &offscreen_image_, &offscreen_memory_, &views_[0]);
      !s) {
    return s;
  }
  images_ = {offscreen_image_};
  framebuffers_.resize(1);
  if (core::Status s = CreateFramebuffer(views_[0], &framebuffers_[0]); !s) return s;
  return core::Status::Ok();
}

core::Status Renderer::Impl::EnsureReadback(size_t bytes) {
  if (bytes <= readback_capacity_) return core::Status::Ok();
  if (readback_buffer_) {
    vkDestroyBuffer(device_, readback_buffer_, nullptr);
    vkFreeMemory(device_, readback_memory_, nullptr);
    readback_buffer_ = VK_NULL_HANDLE;
    readback_capacity_ = 0;
  }
  if (core::Status s = CreateBuffer(physical_, device_, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                    true, &readback_buffer_, &readback_memory_);
      !s) {
    return s;
  }
  KINEVO_VK(vkMapMemory(device_, readback_memory_, 0, bytes, 0, &readback_mapped_), "vkMapMemory");
  readback_capacity_ = bytes;
  return core::Status::Ok();
}

void Renderer::Impl::RecordCopyToReadback(VkCommandBuffer cmd, VkImage image, VkImageLayout layout,
                                          VkBuffer buffer) {
  VkImageMemoryBarrier to_src{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  to_src.srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  to_src.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
  to_src.oldLayout = layout;
  to_src.newLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
  to_src.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  to_src.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  to_src.image = image;
  to_src.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                       VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0, nullptr, 1, &to_src);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {extent_.width, extent_.height, 1};
  vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, buffer, 1, &region);
  VkBufferMemoryBarrier to_host{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER};
  to_host.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  to_host.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  to_host.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  to_host.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  to_host.buffer = buffer;
  to_host.size = VK_WHOLE_SIZE;
  VkImageMemoryBarrier back = to_src;
  back.srcAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
  back.dstAccessMask = 0;
  back.oldLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
  back.newLayout = layout;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT,
                       VK_PIPELINE_STAGE_HOST_BIT | VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, 0, 0,
                       nullptr, 1, &to_host, layout == VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL ? 0 : 1,
                       &back);
}

core::Status Renderer::Impl::RenderOffscreen(const SceneGeometry& geometry,
                                             const glm::mat4& view_proj, const glm::vec3& eye,
                                             RgbaFloatImage* out) {
  if (!offscreen_) return core::Status::Error("RenderOffscreen needs InitOffscreen");
  FrameSlot& slot = frames_[0];
  KINEVO_VK(vkWaitForFences(device_, 1, &slot.fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  KINEVO_VK(vkResetFences(device_, 1, &slot.fence), "vkResetFences");
  const bool half = color_format_ == kOffscreenFormat;
  const size_t texel = half ? 8 : 4;
  const size_t count = static_cast<size_t>(extent_.width) * extent_.height;
  if (core::Status s = EnsureReadback(count * texel); !s) return s;

  VkCommandBuffer cmd = slot.command_buffer;
  if (core::Status s = BeginOneTimeCommands(cmd); !s) return s;
  VkClearValue clears[2];
  clears[0].color = kViewportClear;
  clears[1].depthStencil = {1.0f, 0};
  VkRenderPassBeginInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  rp.renderPass = render_pass_;
  rp.framebuffer = framebuffers_[0];
  rp.renderArea = {{0, 0}, extent_};
  rp.clearValueCount = 2;
  rp.pClearValues = clears;
  vkCmdBeginRenderPass(cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
  const ViewportRect whole{0.0f, 0.0f, static_cast<float>(extent_.width),
                           static_cast<float>(extent_.height)};
  const SceneView view{&geometry, view_proj, eye, whole};
  if (core::Status s = RecordScenes(slot, std::span<const SceneView>(&view, 1)); !s) return s;
  vkCmdEndRenderPass(cmd);
  RecordCopyToReadback(cmd, offscreen_image_, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                       readback_buffer_);
  KINEVO_VK(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd;
  KINEVO_VK(vkQueueSubmit(queue_, 1, &submit, slot.fence), "vkQueueSubmit");
  KINEVO_VK(vkWaitForFences(device_, 1, &slot.fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");

  out->width = static_cast<int>(extent_.width);
  out->height = static_cast<int>(extent_.height);
  out->pixels.resize(count * 4);
  if (half) {
    const uint16_t* src = static_cast<const uint16_t*>(readback_mapped_);
    for (size_t i = 0; i < count * 4; ++i) out->pixels[i] = glm::unpackHalf1x16(src[i]);
  } else {
    const uint8_t* src = static_cast<const uint8_t*>(readback_mapped_);
    for (size_t i = 0; i < count * 4; ++i) out->pixels[i] = src[i] / 255.0f;
  }
  return core::Status::Ok();
}

}  // namespace kinevo::ui
