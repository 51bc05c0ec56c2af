#pragma once

// Vulkan helpers shared by the renderer's files (ui/render/*.cpp): error
// messages, memory types, buffers and images, the present-mode choice and the
// formats and clear colours of every pass. Window-side only.

#include <cstddef>
#include <cstdint>

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>
#include <vulkan/vulkan.h>

#include "core/base/status.h"

namespace kinevo::ui::render {

constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
// Half floats keep the offscreen image's precision for EXR; 8-bit is the
// fallback where the device cannot blend into them.
constexpr VkFormat kOffscreenFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
constexpr VkClearColorValue kPanelClear = {{0.114f, 0.118f, 0.129f, 1.0f}};
constexpr VkClearColorValue kViewportClear = {{0.2f, 0.205f, 0.22f, 1.0f}};

struct PushConstants {
  glm::mat4 view_proj;
  glm::vec4 eye;
};

// "Vulkan: WHAT failed (VkResult N)".
core::Status VkError(const char* what, VkResult r);

// Returns VkError(what, r) from the calling function when `call` fails.
#define KINEVO_VK(call, what)                       \
  do {                                              \
    VkResult r_ = (call);                           \
    if (r_ != VK_SUCCESS) return VkError(what, r_); \
  } while (0)

// The ImGui Vulkan backend's result callback: its errors surface through
// the renderer's own checks, so it ignores them.
void CheckImGuiVk(VkResult);

// Resets `cmd` and begins recording it for a single submission.
core::Status BeginOneTimeCommands(VkCommandBuffer cmd);

// The first memory type in `bits` with all of `flags`.
bool FindMemoryType(VkPhysicalDevice physical, uint32_t bits, VkMemoryPropertyFlags flags,
                    uint32_t* index);

// A host-visible, coherent buffer (cached too when `cached` and available,
// for read-back).
core::Status CreateBuffer(VkPhysicalDevice physical, VkDevice device, size_t size,
                          VkBufferUsageFlags usage, bool cached, VkBuffer* buffer,
                          VkDeviceMemory* memory);

// A 2D device-local image with its memory and a view of `aspect`.
core::Status CreateImage(VkPhysicalDevice physical, VkDevice device, VkFormat format,
                         VkExtent2D extent, VkImageUsageFlags usage, VkImageAspectFlags aspect,
                         VkImage* image, VkDeviceMemory* memory, VkImageView* view);

// Present mode by preference: MAILBOX (never blocks, never tears), then
// IMMEDIATE, then FIFO (always available). KINEVO_PRESENT_MODE=fifo|mailbox|
// immediate forces one where the surface offers it.
VkPresentModeKHR ChoosePresentMode(VkPhysicalDevice physical, VkSurfaceKHR surface);

}  // namespace kinevo::ui::render
