#include "ui/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include <glm/gtc/packing.hpp>

#include "imgui.h"
#include "imgui_impl_vulkan.h"
#include "ui/x11_shm_present.h"

namespace kinevo::ui {
namespace {

const uint32_t kSceneVert[] = {
#include "scene.vert.inc"
};
const uint32_t kSceneFrag[] = {
#include "scene.frag.inc"
};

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

core::Status VkError(const char* what, VkResult r) {
  return core::Status::Error(std::string("Vulkan: ") + what + " failed (VkResult " +
                             std::to_string(static_cast<int>(r)) + ")");
}

#define KINEVO_VK(call, what)                       \
  do {                                              \
    VkResult r_ = (call);                           \
    if (r_ != VK_SUCCESS) return VkError(what, r_); \
  } while (0)

void CheckImGuiVk(VkResult) {}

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

// A host-visible, coherent buffer (cached too when `cached` and available,
// for read-back).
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

// Present mode by preference: MAILBOX (never blocks, never tears), then
// IMMEDIATE, then FIFO (always available). KINEVO_PRESENT_MODE=fifo|mailbox|
// immediate forces one where the surface offers it.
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

}  // namespace

float LinearFromDisplay(float v) {
  v = std::clamp(v, 0.0f, 1.0f);
  return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

Renderer::Renderer() = default;

Renderer::~Renderer() {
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
  vkDestroyPipelineLayout(device_, layout_, nullptr);
  vkDestroyRenderPass(device_, render_pass_, nullptr);
  vkDestroyDescriptorPool(device_, imgui_pool_, nullptr);
  vkDestroyCommandPool(device_, command_pool_, nullptr);
  vkDestroyDevice(device_, nullptr);
  if (surface_ != VK_NULL_HANDLE) vkDestroySurfaceKHR(instance_, surface_, nullptr);
  vkDestroyInstance(instance_, nullptr);
}

std::string Renderer::PresentModeName() const {
  if (offscreen_) return "offscreen";
  if (shm_) return "x11-shm";
  switch (present_mode_) {
    case VK_PRESENT_MODE_MAILBOX_KHR:
      return "mailbox";
    case VK_PRESENT_MODE_IMMEDIATE_KHR:
      return "immediate";
    default:
      return "fifo";
  }
}

core::Status Renderer::CreateInstance(bool for_window) {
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

core::Status Renderer::PickDevice() {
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

core::Status Renderer::CreateDeviceAndFrames(bool swapchain) {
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

core::Status Renderer::CreateRenderPass(VkImageLayout color_final_layout) {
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

core::Status Renderer::Init(GLFWwindow* window) {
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

core::Status Renderer::InitOffscreen(int width, int height) {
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

core::Status Renderer::CreatePipelines() {
  auto make_module = [&](const uint32_t* code, size_t bytes, VkShaderModule* m) {
    VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    info.codeSize = bytes;
    info.pCode = code;
    return vkCreateShaderModule(device_, &info, nullptr, m);
  };
  VkShaderModule vert = VK_NULL_HANDLE, frag = VK_NULL_HANDLE;
  KINEVO_VK(make_module(kSceneVert, sizeof(kSceneVert), &vert), "vkCreateShaderModule");
  KINEVO_VK(make_module(kSceneFrag, sizeof(kSceneFrag), &frag), "vkCreateShaderModule");

  VkPushConstantRange push{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                           sizeof(PushConstants)};
  VkPipelineLayoutCreateInfo lci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  lci.pushConstantRangeCount = 1;
  lci.pPushConstantRanges = &push;
  KINEVO_VK(vkCreatePipelineLayout(device_, &lci, nullptr, &layout_), "vkCreatePipelineLayout");

  VkPipelineShaderStageCreateInfo stages[2]{};
  stages[0].sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  stages[0].module = vert;
  stages[0].pName = "main";
  stages[1].sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  stages[1].module = frag;
  stages[1].pName = "main";
  VkVertexInputBindingDescription binding{0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX};
  VkVertexInputAttributeDescription attrs[3] = {
      {0, 0, VK_FORMAT_R32G32B32_SFLOAT, static_cast<uint32_t>(offsetof(Vertex, position))},
      {1, 0, VK_FORMAT_R32G32B32_SFLOAT, static_cast<uint32_t>(offsetof(Vertex, normal))},
      {2, 0, VK_FORMAT_R32G32B32A32_SFLOAT, static_cast<uint32_t>(offsetof(Vertex, color))}};
  VkPipelineVertexInputStateCreateInfo vin{
      VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  vin.vertexBindingDescriptionCount = 1;
  vin.pVertexBindingDescriptions = &binding;
  vin.vertexAttributeDescriptionCount = 3;
  vin.pVertexAttributeDescriptions = attrs;
  VkPipelineInputAssemblyStateCreateInfo ia{
      VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  vp.viewportCount = 1;
  vp.scissorCount = 1;
  VkPipelineRasterizationStateCreateInfo rs{
      VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  rs.polygonMode = VK_POLYGON_MODE_FILL;
  // Closed meshes, counter-clockwise from outside (SceneGeometry): back faces
  // are culled at setup, half the triangles lavapipe would rasterise. The
  // projection's y flip and Vulkan's y-down framebuffer cancel, so the
  // winding is still counter-clockwise there.
  rs.cullMode = VK_CULL_MODE_BACK_BIT;
  rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  rs.lineWidth = 1.0f;
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineDepthStencilStateCreateInfo ds{
      VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  ds.depthTestEnable = VK_TRUE;
  ds.depthWriteEnable = VK_TRUE;
  ds.depthCompareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
  VkPipelineColorBlendAttachmentState blend{};
  blend.blendEnable = VK_TRUE;
  blend.srcColorBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA;
  blend.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
  blend.colorBlendOp = VK_BLEND_OP_ADD;
  blend.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
  blend.dstAlphaBlendFactor = VK_BLEND_FACTOR_ZERO;
  blend.alphaBlendOp = VK_BLEND_OP_ADD;
  blend.colorWriteMask = 0xF;
  VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  cb.attachmentCount = 1;
  cb.pAttachments = &blend;
  VkDynamicState dyn_states[2] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipelineDynamicStateCreateInfo dyn{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dyn.dynamicStateCount = 2;
  dyn.pDynamicStates = dyn_states;
  VkGraphicsPipelineCreateInfo gpi{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  gpi.stageCount = 2;
  gpi.pStages = stages;
  gpi.pVertexInputState = &vin;
  gpi.pInputAssemblyState = &ia;
  gpi.pViewportState = &vp;
  gpi.pRasterizationState = &rs;
  gpi.pMultisampleState = &ms;
  gpi.pDepthStencilState = &ds;
  gpi.pColorBlendState = &cb;
  gpi.pDynamicState = &dyn;
  gpi.layout = layout_;
  gpi.renderPass = render_pass_;
  ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkResult r =
      vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &gpi, nullptr, &triangle_pipeline_);
  if (r == VK_SUCCESS) {
    ia.topology = VK_PRIMITIVE_TOPOLOGY_LINE_LIST;
    ds.depthWriteEnable = VK_FALSE;  // the grid never hides what is drawn after it
    rs.cullMode = VK_CULL_MODE_NONE;
    r = vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &gpi, nullptr, &line_pipeline_);
  }
  vkDestroyShaderModule(device_, vert, nullptr);
  vkDestroyShaderModule(device_, frag, nullptr);
  if (r != VK_SUCCESS) return VkError("vkCreateGraphicsPipelines", r);
  return core::Status::Ok();
}

core::Status Renderer::CreateDepth() {
  return CreateImage(physical_, device_, kDepthFormat, extent_,
                     VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, VK_IMAGE_ASPECT_DEPTH_BIT,
                     &depth_image_, &depth_memory_, &depth_view_);
}

core::Status Renderer::CreateFramebuffer(VkImageView color, VkFramebuffer* out) {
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

core::Status Renderer::CreateOffscreenTarget() {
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

core::Status Renderer::CreateSwapchain() {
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

void Renderer::DestroySwapchain() {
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

core::Status Renderer::CreateShmTargets() {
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

void Renderer::DestroyShmTargets() {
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

core::Status Renderer::InitImGui() {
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
  KINEVO_VK(vkResetCommandBuffer(cmd, 0), "vkResetCommandBuffer");
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  KINEVO_VK(vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer");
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

core::Status Renderer::EnsureVertexCapacity(FrameSlot& slot, size_t bytes) {
  if (bytes <= slot.vertex_capacity) return core::Status::Ok();
  if (slot.vertex_buffer) {
    vkDestroyBuffer(device_, slot.vertex_buffer, nullptr);
    vkFreeMemory(device_, slot.vertex_memory, nullptr);
    slot.vertex_buffer = VK_NULL_HANDLE;
    slot.vertex_capacity = 0;
  }
  size_t capacity = std::max<size_t>(bytes * 2, 1 << 20);
  if (core::Status s =
          CreateBuffer(physical_, device_, capacity,
                       VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_INDEX_BUFFER_BIT, false,
                       &slot.vertex_buffer, &slot.vertex_memory);
      !s) {
    return s;
  }
  KINEVO_VK(vkMapMemory(device_, slot.vertex_memory, 0, capacity, 0, &slot.vertex_mapped),
            "vkMapMemory");
  slot.vertex_capacity = capacity;
  return core::Status::Ok();
}

core::Status Renderer::EnsureReadback(size_t bytes) {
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

core::Status Renderer::PresentPending() {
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

void Renderer::WaitIdle() {
  if (!device_) return;
  // The last frame was submitted but not yet shown; a failed present at
  // shutdown has nothing left to report to.
  (void)PresentPending();
  vkDeviceWaitIdle(device_);
}

core::Status Renderer::RecordScene(FrameSlot& slot, const SceneGeometry& geometry,
                                   const glm::mat4& view_proj, const glm::vec3& eye,
                                   const ViewportRect& rect) {
  // One persistently mapped buffer per frame slot: lines, then triangle
  // vertices, then triangle indices.
  const size_t line_bytes = geometry.lines.size() * sizeof(Vertex);
  const size_t tri_bytes = geometry.triangles.size() * sizeof(Vertex);
  const size_t index_offset = line_bytes + tri_bytes;
  const size_t index_bytes = geometry.indices.size() * sizeof(uint32_t);
  if (core::Status s = EnsureVertexCapacity(slot, index_offset + index_bytes); !s) return s;
  char* mapped = static_cast<char*>(slot.vertex_mapped);
  if (line_bytes > 0) std::memcpy(mapped, geometry.lines.data(), line_bytes);
  if (tri_bytes > 0) std::memcpy(mapped + line_bytes, geometry.triangles.data(), tri_bytes);
  if (index_bytes > 0) std::memcpy(mapped + index_offset, geometry.indices.data(), index_bytes);
  VkCommandBuffer cmd = slot.command_buffer;
  float x0 = std::clamp(rect.x, 0.0f, static_cast<float>(extent_.width));
  float y0 = std::clamp(rect.y, 0.0f, static_cast<float>(extent_.height));
  float x1 = std::clamp(rect.x + rect.width, x0, static_cast<float>(extent_.width));
  float y1 = std::clamp(rect.y + rect.height, y0, static_cast<float>(extent_.height));
  if (x1 - x0 < 1.0f || y1 - y0 < 1.0f) return core::Status::Ok();
  VkRect2D area = {{static_cast<int32_t>(x0), static_cast<int32_t>(y0)},
                   {static_cast<uint32_t>(x1 - x0), static_cast<uint32_t>(y1 - y0)}};
  if (!offscreen_) {
    // A slightly lighter backdrop distinguishes the viewport from panel gaps
    // (offscreen, the whole image is cleared to it).
    VkClearAttachment clear_view{};
    clear_view.aspectMask = VK_IMAGE_ASPECT_COLOR_BIT;
    clear_view.colorAttachment = 0;
    clear_view.clearValue.color = kViewportClear;
    VkClearRect clear_rect{};
    clear_rect.rect = area;
    clear_rect.layerCount = 1;
    vkCmdClearAttachments(cmd, 1, &clear_view, 1, &clear_rect);
  }
  VkViewport viewport{x0, y0, x1 - x0, y1 - y0, 0.0f, 1.0f};
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &area);
  PushConstants pc{view_proj, glm::vec4(eye, 1.0f)};
  VkDeviceSize offset = 0;
  vkCmdBindVertexBuffers(cmd, 0, 1, &slot.vertex_buffer, &offset);
  // Triangles first so the depth test rejects the grid fragments they hide
  // before those are shaded; the grid never writes depth.
  if (!geometry.indices.empty()) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, triangle_pipeline_);
    vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                       sizeof(pc), &pc);
    vkCmdBindIndexBuffer(cmd, slot.vertex_buffer, index_offset, VK_INDEX_TYPE_UINT32);
    vkCmdDrawIndexed(cmd, static_cast<uint32_t>(geometry.indices.size()), 1, 0,
                     static_cast<int32_t>(geometry.lines.size()), 0);
  }
  if (!geometry.lines.empty()) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, line_pipeline_);
    vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                       sizeof(pc), &pc);
    vkCmdDraw(cmd, static_cast<uint32_t>(geometry.lines.size()), 1, 0, 0);
  }
  return core::Status::Ok();
}

void Renderer::RecordCopyToReadback(VkCommandBuffer cmd, VkImage image, VkImageLayout layout,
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

core::Status Renderer::DrawFrame(const SceneGeometry& geometry, const glm::mat4& view_proj,
                                 const glm::vec3& eye, const ViewportRect& rect, ImDrawData* ui,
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
  KINEVO_VK(vkResetCommandBuffer(cmd, 0), "vkResetCommandBuffer");
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  KINEVO_VK(vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer");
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
  if (core::Status s = RecordScene(slot, geometry, view_proj, eye, rect); !s) return s;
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

void Renderer::ReadCapture(const void* pixels, Rgba8Image* capture) const {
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

core::Status Renderer::RenderOffscreen(const SceneGeometry& geometry, const glm::mat4& view_proj,
                                       const glm::vec3& eye, RgbaFloatImage* out) {
  if (!offscreen_) return core::Status::Error("RenderOffscreen needs InitOffscreen");
  FrameSlot& slot = frames_[0];
  KINEVO_VK(vkWaitForFences(device_, 1, &slot.fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  KINEVO_VK(vkResetFences(device_, 1, &slot.fence), "vkResetFences");
  const bool half = color_format_ == kOffscreenFormat;
  const size_t texel = half ? 8 : 4;
  const size_t count = static_cast<size_t>(extent_.width) * extent_.height;
  if (core::Status s = EnsureReadback(count * texel); !s) return s;

  VkCommandBuffer cmd = slot.command_buffer;
  KINEVO_VK(vkResetCommandBuffer(cmd, 0), "vkResetCommandBuffer");
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  KINEVO_VK(vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer");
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
  if (core::Status s = RecordScene(slot, geometry, view_proj, eye, whole); !s) return s;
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
