#pragma once
// A rasterised pass over beam records (private to live/src): a graphics pipeline whose vertex
// stage pulls its vertices from a storage buffer of beams (no vertex buffer) and whose fragments
// add into a float colour attachment by additive blending, read back to the host. Two use it:
//   - the rasterised light map of a wavefront frame (kLightMapRaster: beam_raster.vert / .frag):
//     each beam's footprint on the receiver into a 4x multisampled target, resolved to the map,
//     footprints under a quarter pixel as points carrying their flux: caustic mapping as engines
//     do it, against the exact compute splat (beam_splat.comp). Each sample takes the density of
//     the footprints over it, so a footprint's edge pixels get their share in quarters where the
//     exact splat gives it exactly: the map's error, measured in tests/test_gpu_lookup.cpp
//     (GpuLookup.RasterLightMapMatchesTheExactMap);
//   - the same map with exact coverage (kLightMapCoverRaster: beam_cover.vert / .frag): each
//     footprint drawn as the pixels it overlaps (the triangle grown by half a pixel), each pixel
//     adding the exact overlap times the flux density, one sample a pixel: the exact splat's map
//     to float rounding (GpuLookup.CoverRasterSharesAreTheExactOverlaps);
//   - the beams in a medium (kInscatterRaster: inscatter_raster.vert / .frag, paper 001's way):
//     each beam's screen box drawn, one fragment a pixel centre it covers, integrating that beam
//     along the pixel's ray as the compute pass does (inscatter_beam.glsl): the same sums in the
//     same order (blending keeps primitive order), at the cost of the pixels the beams cover
//     instead of pixels x beams (tests/test_inscatter.cpp, InscatterBeams.RasterMatchesTheComputePass).
#include <vulkan/vulkan.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "vulkan_device.h"

namespace caustica::live {

// What a pass draws with: its two stages, its samples a pixel (1, or 4 resolved to the map), its
// pipelines' topologies (at most two; a push constant of 4 bytes tells the vertex stage which is
// drawing), and the stages that read the beams (binding 2) and the parameters (binding 3).
struct RasterPassKind {
  const std::uint32_t* vert;
  std::size_t vert_bytes;
  const std::uint32_t* frag;
  std::size_t frag_bytes;
  VkSampleCountFlagBits samples;
  std::uint32_t pipelines;
  VkPrimitiveTopology topology[2];
  VkShaderStageFlags buffer_stages;
};
extern const RasterPassKind kLightMapRaster;       // triangles, then points; 4x multisampled
extern const RasterPassKind kLightMapCoverRaster;  // grown footprints, fans of 7 corners; exact overlaps
extern const RasterPassKind kInscatterRaster;  // triangles; one sample at each pixel centre

class RasterPass {
 public:
  RasterPass(VulkanDevice& device, const RasterPassKind& kind) : dev_(device), kind_(kind) {}
  RasterPass(const RasterPass&) = delete;
  RasterPass& operator=(const RasterPass&) = delete;
  ~RasterPass() {
    VkDevice d = dev_.device;
    if (d == VK_NULL_HANDLE) return;
    vkDeviceWaitIdle(d);
    releaseTarget();
    vkDestroyQueryPool(d, queries_, nullptr);
    dev_.release(beams_), dev_.release(params_), dev_.release(readback_), dev_.release(fans_);
    for (VkPipeline& p : pipelines_) vkDestroyPipeline(d, p, nullptr);
    vkDestroyPipelineLayout(d, layout_, nullptr);
    vkDestroyDescriptorPool(d, pool_, nullptr);
    vkDestroyDescriptorSetLayout(d, set_layout_, nullptr);
    vkDestroyRenderPass(d, pass_, nullptr);
  }

  // Room for `bytes` of beam records (the pass's vertex stage's `Beam`) in the host-visible buffer
  // the stages read; *out points at it.
  [[nodiscard]] std::string beams(std::size_t bytes, void*& out) {
    if (std::string e = dev_.ensure(beams_, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT); !e.empty()) return e;
    out = beams_.mapped;
    return {};
  }
  // One draw of pipeline `pipeline` (its push constant `pipeline` too): `count` vertices (the
  // vertex stage's gl_VertexIndex 0..), or with `fan` >= 3 `count` convex polygons of `fan`
  // corners each (gl_VertexIndex fan k + c for corner c of polygon k), drawn indexed as fans so
  // that each corner is shaded once, not once for each triangle it is in.
  struct Draw {
    std::uint32_t pipeline, count, fan = 0;
  };
  // The draws, in order, of the beams written through beams() into a cleared res x res target,
  // with the parameters `params` (`params_bytes` long, the stages' uniform block): 4 floats a
  // pixel (rgb and the alpha sum), rows from the top; an empty string, or why not. `device_ms`:
  // the draws on the device.
  [[nodiscard]] std::string draw(const std::vector<Draw>& draws, std::uint32_t res, const void* params, std::size_t params_bytes,
                                 std::vector<float>& rgba, double* device_ms) {
    if (beams_.buffer == VK_NULL_HANDLE) return "draw() before beams()";
    if (std::string e = create(); !e.empty()) return e;
    if (std::string e = target(res); !e.empty()) return e;
    if (std::string e = dev_.ensure(params_, params_bytes, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT); !e.empty()) return e;
    if (std::string e = dev_.ensure(readback_, std::size_t(res) * res * 16, VK_BUFFER_USAGE_TRANSFER_DST_BIT); !e.empty()) return e;
    std::memcpy(params_.mapped, params, params_bytes);
    if (set_beams_ != beams_.buffer || set_params_ != params_.buffer) writeSet();  // a buffer was made or grown
    for (const Draw& d : draws)
      if (d.fan >= 3)
        if (std::string e = fanIndices(d.fan, d.count); !e.empty()) return e;
    // 1. The draws into the cleared attachment.
    dev_.beginCommandsUnbound();
    vkCmdResetQueryPool(dev_.commands, queries_, 0, 2);
    vkCmdWriteTimestamp(dev_.commands, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, queries_, 0);
    VkClearValue clear{};
    VkRenderPassBeginInfo rb{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    rb.renderPass = pass_, rb.framebuffer = framebuffer_;
    rb.renderArea = {{0, 0}, {res, res}};
    rb.clearValueCount = 1, rb.pClearValues = &clear;
    vkCmdBeginRenderPass(dev_.commands, &rb, VK_SUBPASS_CONTENTS_INLINE);
    const VkViewport viewport{0.0f, 0.0f, float(res), float(res), 0.0f, 1.0f};
    const VkRect2D scissor{{0, 0}, {res, res}};
    vkCmdSetViewport(dev_.commands, 0, 1, &viewport);
    vkCmdSetScissor(dev_.commands, 0, 1, &scissor);
    vkCmdBindDescriptorSets(dev_.commands, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_, 0, 1, &set_, 0, nullptr);
    for (const Draw& d : draws) {
      if (d.pipeline >= kind_.pipelines) continue;
      vkCmdBindPipeline(dev_.commands, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines_[d.pipeline]);
      vkCmdPushConstants(dev_.commands, layout_, VK_SHADER_STAGE_VERTEX_BIT, 0, 4, &d.pipeline);
      if (d.fan < 3) {
        vkCmdDraw(dev_.commands, d.count, 1, 0, 0);
        continue;
      }
      vkCmdBindIndexBuffer(dev_.commands, fans_.buffer, 0, VK_INDEX_TYPE_UINT32);
      vkCmdDrawIndexed(dev_.commands, 3 * (d.fan - 2) * d.count, 1, 0, 0, 0);
    }
    vkCmdEndRenderPass(dev_.commands);
    vkCmdWriteTimestamp(dev_.commands, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries_, 1);
    // 2. The (resolved) attachment, left in TRANSFER_SRC by the pass, copied to the host.
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {res, res, 1};
    vkCmdCopyImageToBuffer(dev_.commands, images_[resolved()], VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback_.buffer, 1, &copy);
    dev_.barrier();
    if (std::string e = dev_.submitAndWait(); !e.empty()) return e;
    std::uint64_t t[2] = {0, 0};
    vkGetQueryPoolResults(dev_.device, queries_, 0, 2, sizeof t, t, 8, VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT);
    if (device_ms != nullptr) *device_ms = double(t[1] - t[0]) * timestamp_ns_ * 1e-6;
    rgba.resize(std::size_t(res) * res * 4);
    std::memcpy(rgba.data(), readback_.mapped, rgba.size() * 4);
    return {};
  }

 private:
  static constexpr VkFormat kFormat = VK_FORMAT_R32G32B32A32_SFLOAT;
  static constexpr std::uint32_t kBeams = 2, kParams = 3;  // the stages' bindings (the compute passes' own)
  [[nodiscard]] bool multisampled() const noexcept { return kind_.samples != VK_SAMPLE_COUNT_1_BIT; }
  [[nodiscard]] int resolved() const noexcept { return multisampled() ? 1 : 0; }  // the image read back

  // The render pass, set layout and pipelines (made once).
  std::string create() {
    if (pipelines_[0] != VK_NULL_HANDLE) return {};
    VkFormatProperties fp;
    vkGetPhysicalDeviceFormatProperties(dev_.physical, kFormat, &fp);
    if (!(fp.optimalTilingFeatures & VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BLEND_BIT))
      return "the device cannot blend into RGBA32F attachments";
    VkPhysicalDeviceProperties props;
    vkGetPhysicalDeviceProperties(dev_.physical, &props);
    timestamp_ns_ = props.limits.timestampPeriod;
    if (!(props.limits.framebufferColorSampleCounts & kind_.samples)) return "the device has no multisampled colour targets of that count";
    // The target; multisampled, its resolve too, the mean of the samples: an edge pixel gets a
    // quarter, a half or three quarters of a footprint's density.
    VkAttachmentDescription att[2]{};
    for (VkAttachmentDescription& a : att) {
      a.format = kFormat;
      a.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE, a.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
      a.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    }
    att[0].samples = kind_.samples, att[0].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    att[0].storeOp = multisampled() ? VK_ATTACHMENT_STORE_OP_DONT_CARE : VK_ATTACHMENT_STORE_OP_STORE;
    att[0].finalLayout = multisampled() ? VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL : VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    att[1].samples = VK_SAMPLE_COUNT_1_BIT, att[1].loadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE, att[1].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    att[1].finalLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    const VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL}, resolve{1, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription sub{};
    sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    sub.colorAttachmentCount = 1, sub.pColorAttachments = &ref, sub.pResolveAttachments = multisampled() ? &resolve : nullptr;
    VkSubpassDependency dep{};
    dep.srcSubpass = 0, dep.dstSubpass = VK_SUBPASS_EXTERNAL;
    dep.srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, dep.dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
    dep.srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT, dep.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
    VkRenderPassCreateInfo rpi{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    rpi.attachmentCount = multisampled() ? 2 : 1, rpi.pAttachments = att;
    rpi.subpassCount = 1, rpi.pSubpasses = &sub;
    rpi.dependencyCount = 1, rpi.pDependencies = &dep;
    if (VkResult r = vkCreateRenderPass(dev_.device, &rpi, nullptr, &pass_); r != VK_SUCCESS) return resultName(r);
    const VkDescriptorSetLayoutBinding b[2] = {{kBeams, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, kind_.buffer_stages, nullptr},
                                               {kParams, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, kind_.buffer_stages, nullptr}};
    VkDescriptorSetLayoutCreateInfo li{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    li.bindingCount = 2, li.pBindings = b;
    if (VkResult r = vkCreateDescriptorSetLayout(dev_.device, &li, nullptr, &set_layout_); r != VK_SUCCESS) return resultName(r);
    const VkPushConstantRange push{VK_SHADER_STAGE_VERTEX_BIT, 0, 4};
    VkPipelineLayoutCreateInfo pli{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    pli.setLayoutCount = 1, pli.pSetLayouts = &set_layout_;
    pli.pushConstantRangeCount = 1, pli.pPushConstantRanges = &push;
    if (VkResult r = vkCreatePipelineLayout(dev_.device, &pli, nullptr, &layout_); r != VK_SUCCESS) return resultName(r);
    const VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1}, {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1}};
    VkDescriptorPoolCreateInfo dpi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dpi.maxSets = 1, dpi.poolSizeCount = 2, dpi.pPoolSizes = sizes;
    if (VkResult r = vkCreateDescriptorPool(dev_.device, &dpi, nullptr, &pool_); r != VK_SUCCESS) return resultName(r);
    VkDescriptorSetAllocateInfo dai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    dai.descriptorPool = pool_, dai.descriptorSetCount = 1, dai.pSetLayouts = &set_layout_;
    if (VkResult r = vkAllocateDescriptorSets(dev_.device, &dai, &set_); r != VK_SUCCESS) return resultName(r);
    VkQueryPoolCreateInfo qpi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    qpi.queryType = VK_QUERY_TYPE_TIMESTAMP, qpi.queryCount = 2;
    if (VkResult r = vkCreateQueryPool(dev_.device, &qpi, nullptr, &queries_); r != VK_SUCCESS) return resultName(r);
    for (std::uint32_t k = 0; k < kind_.pipelines && k < 2; ++k)
      if (std::string e = pipeline(kind_.topology[k], pipelines_[k]); !e.empty()) return e;
    return {};
  }

  // One pipeline: no vertex input (the shader pulls the beams), no culling (footprints of either
  // winding), additive blending of the colour, dynamic viewport and scissor.
  std::string pipeline(VkPrimitiveTopology topology, VkPipeline& out);

  // The colour attachment(s) and framebuffer at `res` (remade when it changes).
  std::string target(std::uint32_t res);
  void releaseTarget() {
    VkDevice d = dev_.device;
    vkDestroyFramebuffer(d, framebuffer_, nullptr);
    for (int k = 0; k < 2; ++k) {
      vkDestroyImageView(d, views_[k], nullptr);
      vkDestroyImage(d, images_[k], nullptr);
      vkFreeMemory(d, memories_[k], nullptr);
      views_[k] = VK_NULL_HANDLE, images_[k] = VK_NULL_HANDLE, memories_[k] = VK_NULL_HANDLE;
    }
    framebuffer_ = VK_NULL_HANDLE, res_ = 0;
  }

  // The index buffer of `count` fans of `fan` corners (kept, remade when it must hold more or
  // another fan): polygon k's triangles (0, t + 1, t + 2), t = 0 .. fan - 3, offset by fan k.
  std::string fanIndices(std::uint32_t fan, std::uint32_t count) {
    if (fan == fan_ && count <= fan_count_) return {};
    const std::size_t per = 3 * std::size_t(fan - 2);
    if (std::string e = dev_.ensure(fans_, std::max<std::size_t>(count, 1) * per * 4, VK_BUFFER_USAGE_INDEX_BUFFER_BIT); !e.empty()) return e;
    auto* out = static_cast<std::uint32_t*>(fans_.mapped);
    for (std::uint32_t k = 0; k < count; ++k)
      for (std::uint32_t t = 0; t + 2 < fan; ++t) {
        *out++ = fan * k, *out++ = fan * k + t + 1, *out++ = fan * k + t + 2;
      }
    fan_ = fan, fan_count_ = count;
    return {};
  }

  void writeSet() {
    const VkDescriptorBufferInfo info[2] = {{beams_.buffer, 0, VK_WHOLE_SIZE}, {params_.buffer, 0, VK_WHOLE_SIZE}};
    VkWriteDescriptorSet w[2];
    for (std::uint32_t k = 0; k < 2; ++k) {
      w[k] = VkWriteDescriptorSet{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
      w[k].dstSet = set_, w[k].dstBinding = k == 0 ? kBeams : kParams, w[k].descriptorCount = 1;
      w[k].descriptorType = k == 0 ? VK_DESCRIPTOR_TYPE_STORAGE_BUFFER : VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
      w[k].pBufferInfo = &info[k];
    }
    vkUpdateDescriptorSets(dev_.device, 2, w, 0, nullptr);
    set_beams_ = beams_.buffer, set_params_ = params_.buffer;
  }

  VulkanDevice& dev_;
  const RasterPassKind& kind_;
  VkRenderPass pass_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
  VkPipeline pipelines_[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE};  // the kind's topologies
  VkQueryPool queries_ = VK_NULL_HANDLE;
  float timestamp_ns_ = 1.0f;
  std::uint32_t res_ = 0;
  VkImage images_[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE};  // the target, its resolve (multisampled)
  VkDeviceMemory memories_[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE};
  VkImageView views_[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE};
  VkFramebuffer framebuffer_ = VK_NULL_HANDLE;
  Buffer beams_, params_, readback_, fans_;
  std::uint32_t fan_ = 0, fan_count_ = 0;  // what fans_ holds
  VkBuffer set_beams_ = VK_NULL_HANDLE, set_params_ = VK_NULL_HANDLE;  // what the set points at
};

}  // namespace caustica::live
