// The rasterised passes' pipelines and colour targets (raster_pass.h).
#include "raster_pass.h"

namespace caustica::live {
namespace {

const std::uint32_t kBeamRasterVert[] = {
#include "beam_raster.vert.spv.inc"
};
const std::uint32_t kBeamRasterFrag[] = {
#include "beam_raster.frag.spv.inc"
};
const std::uint32_t kBeamCoverVert[] = {
#include "beam_cover.vert.spv.inc"
};
const std::uint32_t kBeamCoverFrag[] = {
#include "beam_cover.frag.spv.inc"
};
const std::uint32_t kInscatterRasterVert[] = {
#include "inscatter_raster.vert.spv.inc"
};
const std::uint32_t kInscatterRasterFrag[] = {
#include "inscatter_raster.frag.spv.inc"
};

}  // namespace

const RasterPassKind kLightMapRaster{kBeamRasterVert,    sizeof kBeamRasterVert,
                                     kBeamRasterFrag,    sizeof kBeamRasterFrag,
                                     VK_SAMPLE_COUNT_4_BIT, 2,
                                     {VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, VK_PRIMITIVE_TOPOLOGY_POINT_LIST},
                                     VK_SHADER_STAGE_VERTEX_BIT};
const RasterPassKind kLightMapCoverRaster{kBeamCoverVert,        sizeof kBeamCoverVert,
                                          kBeamCoverFrag,        sizeof kBeamCoverFrag,
                                          VK_SAMPLE_COUNT_1_BIT, 1,
                                          {VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST},
                                          VK_SHADER_STAGE_VERTEX_BIT};
const RasterPassKind kInscatterRaster{kInscatterRasterVert, sizeof kInscatterRasterVert,
                                      kInscatterRasterFrag, sizeof kInscatterRasterFrag,
                                      VK_SAMPLE_COUNT_1_BIT, 1,
                                      {VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST},
                                      VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT};

std::string RasterPass::pipeline(VkPrimitiveTopology topology, VkPipeline& out) {
  VkShaderModule modules[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE};
  const std::pair<const std::uint32_t*, std::size_t> code[2] = {{kind_.vert, kind_.vert_bytes}, {kind_.frag, kind_.frag_bytes}};
  for (int k = 0; k < 2; ++k) {
    VkShaderModuleCreateInfo mi{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    mi.codeSize = code[k].second, mi.pCode = code[k].first;
    if (VkResult r = vkCreateShaderModule(dev_.device, &mi, nullptr, &modules[k]); r != VK_SUCCESS) {
      if (k == 1) vkDestroyShaderModule(dev_.device, modules[0], nullptr);
      return resultName(r);
    }
  }
  VkPipelineShaderStageCreateInfo stages[2] = {{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO},
                                               {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
  stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT, stages[0].module = modules[0], stages[0].pName = "main";
  stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT, stages[1].module = modules[1], stages[1].pName = "main";
  VkPipelineVertexInputStateCreateInfo vertex{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  VkPipelineInputAssemblyStateCreateInfo assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  assembly.topology = topology;
  VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  viewport.viewportCount = 1, viewport.scissorCount = 1;
  VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  raster.polygonMode = VK_POLYGON_MODE_FILL, raster.cullMode = VK_CULL_MODE_NONE, raster.lineWidth = 1.0f;
  VkPipelineMultisampleStateCreateInfo multisample{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  multisample.rasterizationSamples = kind_.samples;
  // Additive: each fragment's density summed into the texel.
  VkPipelineColorBlendAttachmentState add{};
  add.blendEnable = VK_TRUE;
  add.srcColorBlendFactor = add.dstColorBlendFactor = VK_BLEND_FACTOR_ONE, add.colorBlendOp = VK_BLEND_OP_ADD;
  add.srcAlphaBlendFactor = add.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE, add.alphaBlendOp = VK_BLEND_OP_ADD;
  add.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
  VkPipelineColorBlendStateCreateInfo blend{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  blend.attachmentCount = 1, blend.pAttachments = &add;
  const VkDynamicState dynamic_states[2] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dynamic.dynamicStateCount = 2, dynamic.pDynamicStates = dynamic_states;
  VkGraphicsPipelineCreateInfo pi{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  pi.stageCount = 2, pi.pStages = stages;
  pi.pVertexInputState = &vertex, pi.pInputAssemblyState = &assembly, pi.pViewportState = &viewport;
  pi.pRasterizationState = &raster, pi.pMultisampleState = &multisample, pi.pColorBlendState = &blend;
  pi.pDynamicState = &dynamic;
  pi.layout = layout_, pi.renderPass = pass_, pi.subpass = 0;
  const VkResult r = vkCreateGraphicsPipelines(dev_.device, VK_NULL_HANDLE, 1, &pi, nullptr, &out);
  for (VkShaderModule m : modules) vkDestroyShaderModule(dev_.device, m, nullptr);
  return r == VK_SUCCESS ? std::string() : resultName(r);
}

std::string RasterPass::target(std::uint32_t res) {
  if (res == res_ && framebuffer_ != VK_NULL_HANDLE) return {};
  releaseTarget();
  VkPhysicalDeviceMemoryProperties mem;
  vkGetPhysicalDeviceMemoryProperties(dev_.physical, &mem);
  const int images = multisampled() ? 2 : 1;
  for (int k = 0; k < images; ++k) {  // the target, then (multisampled) its resolve: the last is read back
    VkImageCreateInfo ii{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ii.imageType = VK_IMAGE_TYPE_2D, ii.format = kFormat, ii.extent = {res, res, 1};
    ii.mipLevels = 1, ii.arrayLayers = 1, ii.tiling = VK_IMAGE_TILING_OPTIMAL;
    ii.samples = k == 0 ? kind_.samples : VK_SAMPLE_COUNT_1_BIT;
    ii.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | (k == resolved() ? std::uint32_t(VK_IMAGE_USAGE_TRANSFER_SRC_BIT) : 0u);
    ii.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    if (VkResult r = vkCreateImage(dev_.device, &ii, nullptr, &images_[k]); r != VK_SUCCESS) return resultName(r);
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(dev_.device, images_[k], &req);
    std::uint32_t type = UINT32_MAX;
    for (std::uint32_t t = 0; t < mem.memoryTypeCount && type == UINT32_MAX; ++t)
      if ((req.memoryTypeBits & (1u << t)) && (mem.memoryTypes[t].propertyFlags & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT)) type = t;
    if (type == UINT32_MAX) return "no device-local memory for the colour target";
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.allocationSize = req.size, ai.memoryTypeIndex = type;
    if (VkResult r = vkAllocateMemory(dev_.device, &ai, nullptr, &memories_[k]); r != VK_SUCCESS) return resultName(r);
    vkBindImageMemory(dev_.device, images_[k], memories_[k], 0);
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = images_[k], vi.viewType = VK_IMAGE_VIEW_TYPE_2D, vi.format = kFormat;
    vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    if (VkResult r = vkCreateImageView(dev_.device, &vi, nullptr, &views_[k]); r != VK_SUCCESS) return resultName(r);
  }
  VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
  fi.renderPass = pass_, fi.attachmentCount = std::uint32_t(images), fi.pAttachments = views_;
  fi.width = res, fi.height = res, fi.layers = 1;
  if (VkResult r = vkCreateFramebuffer(dev_.device, &fi, nullptr, &framebuffer_); r != VK_SUCCESS) return resultName(r);
  res_ = res;
  return {};
}

}  // namespace caustica::live
