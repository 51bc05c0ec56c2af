// The renderer's device: instance, physical device, logical device and frame
// slots, render pass, depth and framebuffers, window-mode Init and the ImGui
// Vulkan backend.

#include <algorithm>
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

Renderer::Impl::Impl() = default;

Renderer::Impl::~Impl() {
  if (device_ == VK_NULL_HANDLE) {
    if (surface_ != VK_NULL_HANDLE) vkDestroySurfaceKHR(instance_, surface_, nullptr);
    if (instance_ != VK_NULL_HANDLE) vkDestroyInstance(instance_, nullptr);
    return;
  }
  vkDeviceWaitIdle(device_);
  if (imgui_ready_) ImGui_ImplVulkan_Shutdown();
  if (shm_) DestroyShmTargets();
  DestroySwapchain();
  for (FrameSlot& f : frames_) {
    if (f.vertex_buffer) {
      vkDestroyBuffer(device_, f.vertex_buffer, nullptr);
      vkFreeMemory(device_, f.vertex_memory, nullptr);
    }
    vkDestroySemaphore(device_, f.image_available, nullptr);
    vkDestroySemaphore(device_, f.render_finished, nullptr);
    vkDestroyFence(device_, f.fence, nullptr);
  }
  if (readback_buffer_) {
    vkDestroyBuffer(device_, readback_buffer_, nullptr);
    vkFreeMemory(device_, readback_memory_, nullptr);
  }
  vkDestroyPipeline(device_, triangle_pipeline_, nullptr);
  vkDestroyPipeline(device_, line_pipeline_, nullptr);
  vkDestroyPipeline(device_, instanced_pipeline_, nullptr);
  vkDestroyPipelineLayout(device_, layout_, nullptr);
  vkDestroyRenderPass(device_, render_pass_, nullptr);
  vkDestroyDescriptorPool(device_, imgui_pool_, nullptr);
  vkDestroyCommandPool(device_, command_pool_, nullptr);
  vkDestroyDevice(device_, nullptr);
  if (surface_ != VK_NULL_HANDLE) vkDestroySurfaceKHR(instance_, surface_, nullptr);
  vkDestroyInstance(instance_, nullptr);
}

std::string Renderer::Impl::PresentModeName() const {
  if (offscreen_) return "offscreen";
  if (shm_) return shm_->using_socket() ? "x11-socket" : "x11-shm";
  switch (present_mode_) {
    case VK_PRESENT_MODE_MAILBOX_KHR:
      return "mailbox";
    case VK_PRESENT_MODE_IMMEDIATE_KHR:
      return "immediate";
    default:
      return "fifo";
  }
}

core::Status Renderer::Impl::CreateInstance(bool for_window) {
  uint32_t ext_count = 0;
  const char** exts = nullptr;
  if (for_window) {
    exts = glfwGetRequiredInstanceExtensions(&ext_count);
    if (exts == nullptr)
      return core::Status::Error("GLFW: Vulkan is not available on this display");
  }
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "Kinevo";
  app.apiVersion = VK_API_VERSION_1_1;
  VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ici.pApplicationInfo = &app;
  ici.enabledExtensionCount = ext_count;
  ici.ppEnabledExtensionNames = exts;
  VkResult r = vkCreateInstance(&ici, nullptr, &instance_);
  if (r != VK_SUCCESS) {
    return core::Status::Error(
        "Vulkan: vkCreateInstance failed (VkResult " + std::to_string(r) +
        "); is a Vulkan driver installed (mesa-vulkan-drivers for lavapipe)?");
  }
  return core::Status::Ok();
}

core::Status Renderer::Impl::PickDevice() {
  uint32_t count = 0;
  vkEnumeratePhysicalDevices(instance_, &count, nullptr);
  std::vector<VkPhysicalDevice> devices(count);
  vkEnumeratePhysicalDevices(instance_, &count, devices.data());
  // Prefer a real GPU; lavapipe (a CPU device) is the fallback.
  int best_score = -1;
  for (VkPhysicalDevice d : devices) {
    uint32_t qcount = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(d, &qcount, nullptr);
    std::vector<VkQueueFamilyProperties> qprops(qcount);
    vkGetPhysicalDeviceQueueFamilyProperties(d, &qcount, qprops.data());
    for (uint32_t q = 0; q < qcount; ++q) {
      VkBool32 present = VK_TRUE;
      if (surface_ != VK_NULL_HANDLE)
        vkGetPhysicalDeviceSurfaceSupportKHR(d, q, surface_, &present);
      if (!(qprops[q].queueFlags & VK_QUEUE_GRAPHICS_BIT) || !present) continue;
      VkPhysicalDeviceProperties props;
      vkGetPhysicalDeviceProperties(d, &props);
      int score = props.deviceType == VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU     ? 3
                  : props.deviceType == VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU ? 2
                                                                               : 1;
      if (score > best_score) {
        best_score = score;
        physical_ = d;
        queue_family_ = q;
        device_name_ = props.deviceName;
      }
      break;
    }
  }
  if (physical_ == VK_NULL_HANDLE) {
    return core::Status::Error(
        surface_ != VK_NULL_HANDLE
            ? "Vulkan: no device can present to the window (install mesa-vulkan-drivers for "
              "lavapipe)"
            : "Vulkan: no device with a graphics queue (install mesa-vulkan-drivers for lavapipe)");
  }
  return core::Status::Ok();
}

core::Status Renderer::Impl::CreateDeviceAndFrames(bool swapchain) {
  float priority = 1.0f;
  VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  qci.queueFamilyIndex = queue_family_;
  qci.queueCount = 1;
  qci.pQueuePriorities = &priority;
  const char* device_exts[] = {VK_KHR_SWAPCHAIN_EXTENSION_NAME};
  VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  dci.queueCreateInfoCount = 1;
  dci.pQueueCreateInfos = &qci;
  dci.enabledExtensionCount = swapchain ? 1 : 0;
  dci.ppEnabledExtensionNames = device_exts;
  KINEVO_VK(vkCreateDevice(physical_, &dci, nullptr, &device_), "vkCreateDevice");
  vkGetDeviceQueue(device_, queue_family_, 0, &queue_);

  VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pci.queueFamilyIndex = queue_family_;
  KINEVO_VK(vkCreateCommandPool(device_, &pci, nullptr, &command_pool_), "vkCreateCommandPool");
  for (FrameSlot& f : frames_) {
    VkCommandBufferAllocateInfo cai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    cai.commandPool = command_pool_;
    cai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    cai.commandBufferCount = 1;
    KINEVO_VK(vkAllocateCommandBuffers(device_, &cai, &f.command_buffer),
              "vkAllocateCommandBuffers");
    VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    fci.flags = VK_FENCE_CREATE_SIGNALED_BIT;
    KINEVO_VK(vkCreateFence(device_, &fci, nullptr, &f.fence), "vkCreateFence");
    VkSemaphoreCreateInfo sci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    KINEVO_VK(vkCreateSemaphore(device_, &sci, nullptr, &f.image_available), "vkCreateSemaphore");
    KINEVO_VK(vkCreateSemaphore(device_, &sci, nullptr, &f.render_finished), "vkCreateSemaphore");
  }
  return core::Status::Ok();
}

core::Status Renderer::Impl::CreateRenderPass(VkImageLayout color_final_layout) {
  std::array<VkAttachmentDescription, 2> att{};
  att[0].format = color_format_;
  att[0].samples = VK_SAMPLE_COUNT_1_BIT;
  att[0].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  att[0].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  att[0].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  att[0].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  att[0].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  att[0].finalLayout = color_final_layout;
  att[1].format = kDepthFormat;
  att[1].samples = VK_SAMPLE_COUNT_1_BIT;
  att[1].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  att[1].storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  att[1].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  att[1].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  att[1].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  att[1].finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
  VkAttachmentReference color_ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkAttachmentReference depth_ref{1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
  VkSubpassDescription sub{};
  sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  sub.colorAttachmentCount = 1;
  sub.pColorAttachments = &color_ref;
  sub.pDepthStencilAttachment = &depth_ref;
  VkSubpassDependency dep{};
  dep.srcSubpass = VK_SUBPASS_EXTERNAL;
  dep.dstSubpass = 0;
  dep.srcStageMask =
      VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT;
  dep.dstStageMask =
      VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT;
  dep.dstAccessMask =
      VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  VkRenderPassCreateInfo rpi{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  rpi.attachmentCount = static_cast<uint32_t>(att.size());
  rpi.pAttachments = att.data();
  rpi.subpassCount = 1;
  rpi.pSubpasses = &sub;
  rpi.dependencyCount = 1;
  rpi.pDependencies = &dep;
  KINEVO_VK(vkCreateRenderPass(device_, &rpi, nullptr, &render_pass_), "vkCreateRenderPass");
  return core::Status::Ok();
}

core::Status Renderer::Impl::Init(GLFWwindow* window) {
  window_ = window;
  if (core::Status s = CreateInstance(true); !s) return s;
  KINEVO_VK(glfwCreateWindowSurface(instance_, window_, nullptr, &surface_),
            "glfwCreateWindowSurface");
  if (core::Status s = PickDevice(); !s) return s;
  if (core::Status s = CreateDeviceAndFrames(true); !s) return s;

  // Surface format: BGRA or RGBA UNORM (the UI colours are authored in sRGB
  // already, as ImGui expects).
  uint32_t fcount = 0;
  vkGetPhysicalDeviceSurfaceFormatsKHR(physical_, surface_, &fcount, nullptr);
  std::vector<VkSurfaceFormatKHR> formats(fcount);
  vkGetPhysicalDeviceSurfaceFormatsKHR(physical_, surface_, &fcount, formats.data());
  if (formats.empty()) return core::Status::Error("Vulkan: the surface has no formats");
  color_format_ = formats[0].format;
  for (const VkSurfaceFormatKHR& f : formats) {
    if (f.format == VK_FORMAT_B8G8R8A8_UNORM || f.format == VK_FORMAT_R8G8B8A8_UNORM) {
      color_format_ = f.format;
      break;
    }
  }
  present_mode_ = ChoosePresentMode(physical_, surface_);

  // A CPU device draws into host memory anyway: hand finished frames to the
  // X server through shared memory rather than the swapchain's socket copy
  // (ui/x11_shm_present.h). KINEVO_PRESENT=swapchain keeps the swapchain,
  // KINEVO_PRESENT=shm asks for shared memory with any device.
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(physical_, &props);
  const char* forced = std::getenv("KINEVO_PRESENT");
  const std::string present = forced != nullptr ? forced : "";
  if (present == "shm" ||
      (present != "swapchain" && props.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU)) {
    std::string why_not;
    shm_ = X11ShmPresenter::Create(window_, &why_not);
    if (!shm_) present_note_ = "X11 shared-memory presentation unavailable: " + why_not;
  }
  if (shm_) {
    color_format_ = shm_->pixel_order() == X11ShmPresenter::PixelOrder::kBgra
                        ? VK_FORMAT_B8G8R8A8_UNORM
                        : VK_FORMAT_R8G8B8A8_UNORM;
    if (core::Status s = CreateRenderPass(VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL); !s) return s;
    if (core::Status s = CreatePipelines(); !s) return s;
    min_image_count_ = kFramesInFlight;
    // Presenting here waits for the rasterisation; deferred to the next
    // frame's start, the CPU builds that frame meanwhile.
    defer_present_ = true;
    return CreateShmTargets();
  }
  if (core::Status s = CreateRenderPass(VK_IMAGE_LAYOUT_PRESENT_SRC_KHR); !s) return s;
  if (core::Status s = CreatePipelines(); !s) return s;
  return CreateSwapchain();
}

core::Status Renderer::Impl::CreateDepth() {
  return CreateImage(physical_, device_, kDepthFormat, extent_,
                     VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, VK_IMAGE_ASPECT_DEPTH_BIT,
                     &depth_image_, &depth_memory_, &depth_view_);
}

core::Status Renderer::Impl::CreateFramebuffer(VkImageView color, VkFramebuffer* out) {
  VkImageView attachments[2] = {color, depth_view_};
  VkFramebufferCreateInfo fbi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
  fbi.renderPass = render_pass_;
  fbi.attachmentCount = 2;
  fbi.pAttachments = attachments;
  fbi.width = extent_.width;
  fbi.height = extent_.height;
  fbi.layers = 1;
  KINEVO_VK(vkCreateFramebuffer(device_, &fbi, nullptr, out), "vkCreateFramebuffer");
  return core::Status::Ok();
}

core::Status Renderer::Impl::InitImGui() {
  if (offscreen_) return core::Status::Error("ImGui needs a window; this renderer is offscreen");
  VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 16}};
  VkDescriptorPoolCreateInfo dpi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  dpi.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
  dpi.maxSets = 16;
  dpi.poolSizeCount = 1;
  dpi.pPoolSizes = sizes;
  KINEVO_VK(vkCreateDescriptorPool(device_, &dpi, nullptr, &imgui_pool_), "vkCreateDescriptorPool");
  ImGui_ImplVulkan_InitInfo info{};
  info.Instance = instance_;
  info.PhysicalDevice = physical_;
  info.Device = device_;
  info.QueueFamily = queue_family_;
  info.Queue = queue_;
  info.DescriptorPool = imgui_pool_;
  info.Subpass = 0;
  info.MinImageCount = min_image_count_;
  // The backend rotates its vertex buffers over ImageCount frames; that must
  // cover every frame in flight.
  info.ImageCount = std::max<uint32_t>({min_image_count_, static_cast<uint32_t>(images_.size()),
                                        static_cast<uint32_t>(kFramesInFlight)});
  info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
  info.CheckVkResultFn = CheckImGuiVk;
  if (!ImGui_ImplVulkan_Init(&info, render_pass_))
    return core::Status::Error("ImGui: Vulkan backend init failed");
  imgui_ready_ = true;

  VkCommandBuffer cmd = frames_[0].command_buffer;
  vkDeviceWaitIdle(device_);
  if (core::Status s = BeginOneTimeCommands(cmd); !s) return s;
  ImGui_ImplVulkan_CreateFontsTexture(cmd);
  KINEVO_VK(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd;
  KINEVO_VK(vkQueueSubmit(queue_, 1, &submit, VK_NULL_HANDLE), "vkQueueSubmit");
  vkDeviceWaitIdle(device_);
  ImGui_ImplVulkan_DestroyFontUploadObjects();
  return core::Status::Ok();
}

}  // namespace kinevo::ui
