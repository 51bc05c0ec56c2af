// The scene pass: the triangle and line pipelines over the SPIR-V compiled
// from ui/shaders, the per-slot vertex buffers and the scene's draw commands.

#include <algorithm>
#include <cstring>
#include <span>
#include <string>

#include "ui/render/vulkan_renderer.h"

namespace kinevo::ui {
namespace {

const uint32_t kSceneVert[] = {
#include "scene.vert.inc"
};
const uint32_t kSceneInstancedVert[] = {
#include "scene_instanced.vert.inc"
};
const uint32_t kSceneFrag[] = {
#include "scene.frag.inc"
};

}  // namespace

using namespace render;  // vulkan_util.h: the helpers and constants of every renderer file

core::Status Renderer::Impl::CreatePipelines() {
  auto make_module = [&](const uint32_t* code, size_t bytes, VkShaderModule* m) {
    VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    info.codeSize = bytes;
    info.pCode = code;
    return vkCreateShaderModule(device_, &info, nullptr, m);
  };
  VkShaderModule vert = VK_NULL_HANDLE, frag = VK_NULL_HANDLE, instanced_vert = VK_NULL_HANDLE;
  KINEVO_VK(make_module(kSceneVert, sizeof(kSceneVert), &vert), "vkCreateShaderModule");
  KINEVO_VK(make_module(kSceneInstancedVert, sizeof(kSceneInstancedVert), &instanced_vert),
            "vkCreateShaderModule");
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
  if (r == VK_SUCCESS) {
    // The instanced triangles: the triangle pipeline's state with a second,
    // per-instance binding.
    ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    ds.depthWriteEnable = VK_TRUE;
    rs.cullMode = VK_CULL_MODE_BACK_BIT;
    stages[0].module = instanced_vert;
    VkVertexInputBindingDescription bindings[2] = {
        {0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX},
        {1, sizeof(MeshInstance), VK_VERTEX_INPUT_RATE_INSTANCE}};
    VkVertexInputAttributeDescription iattrs[7] = {
        attrs[0],
        attrs[1],
        attrs[2],
        {3, 1, VK_FORMAT_R32G32B32A32_SFLOAT, static_cast<uint32_t>(offsetof(MeshInstance, rows))},
        {4, 1, VK_FORMAT_R32G32B32A32_SFLOAT,
         static_cast<uint32_t>(offsetof(MeshInstance, rows) + sizeof(glm::vec4))},
        {5, 1, VK_FORMAT_R32G32B32A32_SFLOAT,
         static_cast<uint32_t>(offsetof(MeshInstance, rows) + 2 * sizeof(glm::vec4))},
        {6, 1, VK_FORMAT_R32G32B32A32_SFLOAT,
         static_cast<uint32_t>(offsetof(MeshInstance, color))}};
    vin.vertexBindingDescriptionCount = 2;
    vin.pVertexBindingDescriptions = bindings;
    vin.vertexAttributeDescriptionCount = 7;
    vin.pVertexAttributeDescriptions = iattrs;
    r = vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &gpi, nullptr, &instanced_pipeline_);
  }
  vkDestroyShaderModule(device_, instanced_vert, nullptr);
  vkDestroyShaderModule(device_, vert, nullptr);
  vkDestroyShaderModule(device_, frag, nullptr);
  if (r != VK_SUCCESS) return VkError("vkCreateGraphicsPipelines", r);
  return core::Status::Ok();
}

core::Status Renderer::Impl::EnsureVertexCapacity(FrameSlot& slot, size_t bytes) {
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

core::Status Renderer::Impl::RecordScenes(FrameSlot& slot, std::span<const SceneView> views) {
  // One persistently mapped buffer per frame slot holds every view's
  // geometry, view after view: its lines, then its triangle vertices, then
  // its triangle indices. One upload, one render pass, one draw pair per
  // view with its own viewport and scissor (the Evolve grid's 12 tiles are
  // 12 views, not 12 passes).
  size_t total = 0;
  for (const SceneView& v : views) {
    if (v.geometry == nullptr) continue;
    total += v.geometry->lines.size() * sizeof(Vertex) +
             v.geometry->triangles.size() * sizeof(Vertex) +
             v.geometry->indices.size() * sizeof(uint32_t);
    for (const InstancedMesh& m : v.geometry->instanced) {
      if (m.instances.empty()) continue;
      total += m.vertices.size() * sizeof(Vertex) + m.indices.size() * sizeof(uint32_t) +
               m.instances.size() * sizeof(MeshInstance);
    }
  }
  if (core::Status s = EnsureVertexCapacity(slot, total); !s) return s;
  char* mapped = static_cast<char*>(slot.vertex_mapped);
  VkCommandBuffer cmd = slot.command_buffer;
  size_t offset = 0;
  for (const SceneView& v : views) {
    if (v.geometry == nullptr) continue;
    const SceneGeometry& geometry = *v.geometry;
    const size_t line_bytes = geometry.lines.size() * sizeof(Vertex);
    const size_t tri_bytes = geometry.triangles.size() * sizeof(Vertex);
    const size_t index_bytes = geometry.indices.size() * sizeof(uint32_t);
    const size_t line_offset = offset;
    const size_t tri_offset = line_offset + line_bytes;
    const size_t index_offset = tri_offset + tri_bytes;
    offset = index_offset + index_bytes;
    if (line_bytes > 0) std::memcpy(mapped + line_offset, geometry.lines.data(), line_bytes);
    if (tri_bytes > 0) std::memcpy(mapped + tri_offset, geometry.triangles.data(), tri_bytes);
    if (index_bytes > 0) {
      std::memcpy(mapped + index_offset, geometry.indices.data(), index_bytes);
    }
    const ViewportRect& rect = v.rect;
    float x0 = std::clamp(rect.x, 0.0f, static_cast<float>(extent_.width));
    float y0 = std::clamp(rect.y, 0.0f, static_cast<float>(extent_.height));
    float x1 = std::clamp(rect.x + rect.width, x0, static_cast<float>(extent_.width));
    float y1 = std::clamp(rect.y + rect.height, y0, static_cast<float>(extent_.height));
    if (x1 - x0 < 1.0f || y1 - y0 < 1.0f) continue;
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
    PushConstants pc{v.view_proj, glm::vec4(v.eye, 1.0f)};
    // Triangles first so the depth test rejects the grid fragments they hide
    // before those are shaded; the grid never writes depth.
    if (!geometry.indices.empty()) {
      VkDeviceSize vertex_offset = tri_offset;
      vkCmdBindVertexBuffers(cmd, 0, 1, &slot.vertex_buffer, &vertex_offset);
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, triangle_pipeline_);
      vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                         sizeof(pc), &pc);
      vkCmdBindIndexBuffer(cmd, slot.vertex_buffer, index_offset, VK_INDEX_TYPE_UINT32);
      vkCmdDrawIndexed(cmd, static_cast<uint32_t>(geometry.indices.size()), 1, 0, 0, 0);
    }
    // Each instanced mesh: its vertices, indices and instances after the
    // view's other data, one draw for all its instances.
    for (const InstancedMesh& m : geometry.instanced) {
      if (m.instances.empty() || m.indices.empty()) continue;
      const size_t vb = m.vertices.size() * sizeof(Vertex);
      const size_t ib = m.indices.size() * sizeof(uint32_t);
      const size_t nb = m.instances.size() * sizeof(MeshInstance);
      const size_t v_off = offset, i_off = v_off + vb, n_off = i_off + ib;
      offset = n_off + nb;
      std::memcpy(mapped + v_off, m.vertices.data(), vb);
      std::memcpy(mapped + i_off, m.indices.data(), ib);
      std::memcpy(mapped + n_off, m.instances.data(), nb);
      const VkBuffer buffers[2] = {slot.vertex_buffer, slot.vertex_buffer};
      const VkDeviceSize offsets[2] = {v_off, n_off};
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, instanced_pipeline_);
      vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                         sizeof(pc), &pc);
      vkCmdBindVertexBuffers(cmd, 0, 2, buffers, offsets);
      vkCmdBindIndexBuffer(cmd, slot.vertex_buffer, i_off, VK_INDEX_TYPE_UINT32);
      vkCmdDrawIndexed(cmd, static_cast<uint32_t>(m.indices.size()),
                       static_cast<uint32_t>(m.instances.size()), 0, 0, 0);
    }
    if (!geometry.lines.empty()) {
      VkDeviceSize vertex_offset = line_offset;
      vkCmdBindVertexBuffers(cmd, 0, 1, &slot.vertex_buffer, &vertex_offset);
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, line_pipeline_);
      vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                         sizeof(pc), &pc);
      vkCmdDraw(cmd, static_cast<uint32_t>(geometry.lines.size()), 1, 0, 0);
    }
  }
  return core::Status::Ok();
}

}  // namespace kinevo::ui
