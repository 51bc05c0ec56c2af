#include "ui/render/vulkan_util.h"

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

namespace kinevo::ui::render {

core::Status VkError(const char* what, VkResult r) {
  return core::Status::Error(std::string("Vulkan: ") + what + " failed (VkResult " +
                             std::to_string(static_cast<int>(r)) + ")");
}

void CheckImGuiVk(VkResult) {}

core::Status BeginOneTimeCommands(VkCommandBuffer cmd) {
  KINEVO_VK(vkResetCommandBuffer(cmd, 0), "vkResetCommandBuffer");
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  KINEVO_VK(vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer");
  return core::Status::Ok();
}

bool FindMemoryType(VkPhysicalDevice physical, uint32_t bits, VkMemoryPropertyFlags flags,
                    uint32_t* index) {
  VkPhysicalDeviceMemoryProperties props;
  vkGetPhysicalDeviceMemoryProperties(physical, &props);
  for (uint32_t i = 0; i < props.memoryTypeCount; ++i) {
    if ((bits & (1u << i)) && (props.memoryTypes[i].propertyFlags & flags) == flags) {
      *index = i;
      return true;
    }
  }
  return false;
}

core::Status CreateBuffer(VkPhysicalDevice physical, VkDevice device, size_t size,
                          VkBufferUsageFlags usage, bool cached, VkBuffer* buffer,
                          VkDeviceMemory* memory) {
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = size;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  KINEVO_VK(vkCreateBuffer(device, &info, nullptr, buffer), "vkCreateBuffer");
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(device, *buffer, &req);
  VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  alloc.allocationSize = req.size;
  const VkMemoryPropertyFlags host =
      VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  if (!(cached &&
        FindMemoryType(physical, req.memoryTypeBits, host | VK_MEMORY_PROPERTY_HOST_CACHED_BIT,
                       &alloc.memoryTypeIndex)) &&
      !FindMemoryType(physical, req.memoryTypeBits, host, &alloc.memoryTypeIndex)) {
    return core::Status::Error("Vulkan: no host-visible coherent memory type");
  }
  KINEVO_VK(vkAllocateMemory(device, &alloc, nullptr, memory), "vkAllocateMemory");
  KINEVO_VK(vkBindBufferMemory(device, *buffer, *memory, 0), "vkBindBufferMemory");
  return core::Status::Ok();
}

core::Status CreateImage(VkPhysicalDevice physical, VkDevice device, VkFormat format,
                         VkExtent2D extent, VkImageUsageFlags usage, VkImageAspectFlags aspect,
                         VkImage* image, VkDeviceMemory* memory, VkImageView* view) {
  VkImageCreateInfo ii{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  ii.imageType = VK_IMAGE_TYPE_2D;
  ii.format = format;
  ii.extent = {extent.width, extent.height, 1};
  ii.mipLevels = 1;
  ii.arrayLayers = 1;
  ii.samples = VK_SAMPLE_COUNT_1_BIT;
  ii.tiling = VK_IMAGE_TILING_OPTIMAL;
  ii.usage = usage;
  KINEVO_VK(vkCreateImage(device, &ii, nullptr, image), "vkCreateImage");
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(device, *image, &req);
  VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  alloc.allocationSize = req.size;
  if (!FindMemoryType(physical, req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT,
                      &alloc.memoryTypeIndex) &&
      !FindMemoryType(physical, req.memoryTypeBits, 0, &alloc.memoryTypeIndex)) {
    return core::Status::Error("Vulkan: no memory type for a render target");
  }
  KINEVO_VK(vkAllocateMemory(device, &alloc, nullptr, memory), "vkAllocateMemory");
  KINEVO_VK(vkBindImageMemory(device, *image, *memory, 0), "vkBindImageMemory");
  VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  vi.image = *image;
  vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
  vi.format = format;
  vi.subresourceRange = {aspect, 0, 1, 0, 1};
  KINEVO_VK(vkCreateImageView(device, &vi, nullptr, view), "vkCreateImageView");
  return core::Status::Ok();
}

VkPresentModeKHR ChoosePresentMode(VkPhysicalDevice physical, VkSurfaceKHR surface) {
  uint32_t n = 0;
  vkGetPhysicalDeviceSurfacePresentModesKHR(physical, surface, &n, nullptr);
  std::vector<VkPresentModeKHR> modes(n);
  vkGetPhysicalDeviceSurfacePresentModesKHR(physical, surface, &n, modes.data());
  auto offered = [&](VkPresentModeKHR m) {
    return std::find(modes.begin(), modes.end(), m) != modes.end();
  };
  if (const char* forced = std::getenv("KINEVO_PRESENT_MODE")) {
    const std::string f = forced;
    VkPresentModeKHR m = f == "mailbox"     ? VK_PRESENT_MODE_MAILBOX_KHR
                         : f == "immediate" ? VK_PRESENT_MODE_IMMEDIATE_KHR
                                            : VK_PRESENT_MODE_FIFO_KHR;
    if (offered(m)) return m;
  }
  for (VkPresentModeKHR m : {VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_IMMEDIATE_KHR}) {
    if (offered(m)) return m;
  }
  return VK_PRESENT_MODE_FIFO_KHR;
}

}  // namespace kinevo::ui::render
