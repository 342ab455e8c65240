// The runtime's GPU lookup on VulkanLive's device (vulkan_live.h): the bindings, textures and
// buffers an engine would create to call caustica_lookup, for tests and `bench`.
#include <chrono>

#include "caustica/baker/error.h"
#include "vulkan_impl.h"

namespace caustica::live {
namespace {

const std::uint32_t kLookupGridSpv[] = {
#include "lookup_grid.spv.inc"
};
const std::uint32_t kLookupSparseSpv[] = {
#include "lookup_sparse.spv.inc"
};
const std::uint32_t kLookupShellsSpv[] = {
#include "lookup_shells.spv.inc"
};
const std::uint32_t kLookupShellsHlslSpv[] = {
#include "lookup_shells_hlsl.spv.inc"
};
const std::uint32_t kLookupWavefrontSpv[] = {
#include "lookup_wavefront.spv.inc"
};
const std::uint32_t kLookupWavefrontHlslSpv[] = {
#include "lookup_wavefront_hlsl.spv.inc"
};
const std::uint32_t kLookupGridHlslSpv[] = {
#include "lookup_grid_hlsl.spv.inc"
};
const std::uint32_t kLookupSparseHlslSpv[] = {
#include "lookup_sparse_hlsl.spv.inc"
};

// The bindings of live/shaders/lookup_common.glsl (and .hlsl).
enum Binding : std::uint32_t { kFrame = 0, kPoints = 1, kValues = 2, kRgb = 3, kDir = 4, kPayloads = 5, kSampler = 6, kTables = 7 };
constexpr std::uint32_t kSlots = 3;

VkFormat vulkanFormat(caustica_texel_format f) {
  switch (f) {
    case CAUSTICA_TEXEL_RGBA16F: return VK_FORMAT_R16G16B16A16_SFLOAT;
    case CAUSTICA_TEXEL_RGBA32F: return VK_FORMAT_R32G32B32A32_SFLOAT;
    case CAUSTICA_TEXEL_RGB9E5: return VK_FORMAT_E5B9G9R9_UFLOAT_PACK32;
  }
  return VK_FORMAT_UNDEFINED;
}

// Everything one lookup pass creates, released in reverse on every path out.
struct LookupPass {
  VulkanLive::Impl& I;
  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VkPipeline pipeline = VK_NULL_HANDLE;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  VkDescriptorSet set = VK_NULL_HANDLE;
  VkSampler sampler = VK_NULL_HANDLE;
  struct Image {
    VkImage image = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
  };
  std::vector<Image> images;
  Buffer frame, points, values, payloads, tables, staging;

  explicit LookupPass(VulkanLive::Impl& impl) : I(impl) {}
  ~LookupPass() {
    VkDevice d = I.device;
    vkDeviceWaitIdle(d);
    for (Image& im : images) {
      vkDestroyImageView(d, im.view, nullptr);
      vkDestroyImage(d, im.image, nullptr);
      vkFreeMemory(d, im.memory, nullptr);
    }
    for (Buffer* b : {&frame, &points, &values, &payloads, &tables, &staging}) I.release(*b);
    vkDestroySampler(d, sampler, nullptr);
    vkDestroyDescriptorPool(d, pool, nullptr);
    vkDestroyPipeline(d, pipeline, nullptr);
    vkDestroyPipelineLayout(d, layout, nullptr);
    vkDestroyDescriptorSetLayout(d, set_layout, nullptr);
  }

  // 1. The descriptor layout every lookup shader shares, its pipeline and one set.
  std::string create(const std::uint32_t* code, std::size_t bytes) {
    const VkDescriptorSetLayoutBinding b[8] = {
        {kFrame, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
        {kPoints, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
        {kValues, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
        {kRgb, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, kSlots, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
        {kDir, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, kSlots, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
        {kPayloads, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
        {kSampler, VK_DESCRIPTOR_TYPE_SAMPLER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
        {kTables, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr}};
    VkDescriptorSetLayoutCreateInfo li{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    li.bindingCount = 8;
    li.pBindings = b;
    if (VkResult r = vkCreateDescriptorSetLayout(I.device, &li, nullptr, &set_layout); r != VK_SUCCESS) return resultName(r);
    const VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, 4};
    VkPipelineLayoutCreateInfo pli{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    pli.setLayoutCount = 1;
    pli.pSetLayouts = &set_layout;
    pli.pushConstantRangeCount = 1;
    pli.pPushConstantRanges = &push;
    if (VkResult r = vkCreatePipelineLayout(I.device, &pli, nullptr, &layout); r != VK_SUCCESS) return resultName(r);
    if (std::string e = I.pipeline(code, bytes, pipeline, layout); !e.empty()) return e;
    const VkDescriptorPoolSize sizes[4] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1},
                                           {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 4},
                                           {VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, 2 * kSlots},
                                           {VK_DESCRIPTOR_TYPE_SAMPLER, 1}};
    VkDescriptorPoolCreateInfo dpi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dpi.maxSets = 1;
    dpi.poolSizeCount = 4;
    dpi.pPoolSizes = sizes;
    if (VkResult r = vkCreateDescriptorPool(I.device, &dpi, nullptr, &pool); r != VK_SUCCESS) return resultName(r);
    VkDescriptorSetAllocateInfo dai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    dai.descriptorPool = pool;
    dai.descriptorSetCount = 1;
    dai.pSetLayouts = &set_layout;
    if (VkResult r = vkAllocateDescriptorSets(I.device, &dai, &set); r != VK_SUCCESS) return resultName(r);
    // Hardware trilinear: linear filter, clamp to edge (the CPU clamps its corner indices).
    VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    si.magFilter = si.minFilter = VK_FILTER_LINEAR;
    si.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    si.maxLod = 0.0f;
    if (VkResult r = vkCreateSampler(I.device, &si, nullptr, &sampler); r != VK_SUCCESS) return resultName(r);
    return {};
  }

  // 2. A 3D texture of n^3 texels of `format` from `texels`, through a staging buffer.
  std::string texture(VkFormat format, std::uint32_t n, const void* texels, VkDeviceSize bytes) {
    VkFormatProperties fp;
    vkGetPhysicalDeviceFormatProperties(I.physical, format, &fp);
    if (!(fp.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT)) return "a texel format cannot be filtered linearly";
    Image im;
    VkImageCreateInfo ii{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ii.imageType = VK_IMAGE_TYPE_3D;
    ii.format = format;
    ii.extent = {n, n, n};
    ii.mipLevels = ii.arrayLayers = 1;
    ii.samples = VK_SAMPLE_COUNT_1_BIT;
    ii.tiling = VK_IMAGE_TILING_OPTIMAL;
    ii.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    ii.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    if (VkResult r = vkCreateImage(I.device, &ii, nullptr, &im.image); r != VK_SUCCESS) return resultName(r);
    images.push_back(im);
    Image& img = images.back();
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(I.device, img.image, &req);
    VkPhysicalDeviceMemoryProperties mem;
    vkGetPhysicalDeviceMemoryProperties(I.physical, &mem);
    std::uint32_t type = UINT32_MAX;
    for (int pass = 0; pass < 2 && type == UINT32_MAX; ++pass)  // device-local first, then anything
      for (std::uint32_t t = 0; t < mem.memoryTypeCount && type == UINT32_MAX; ++t)
        if ((req.memoryTypeBits & (1u << t)) && (pass == 1 || (mem.memoryTypes[t].propertyFlags & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT)))
          type = t;
    if (type == UINT32_MAX) return "no memory type for a 3D texture";
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = type;
    if (VkResult r = vkAllocateMemory(I.device, &ai, nullptr, &img.memory); r != VK_SUCCESS) return resultName(r);
    vkBindImageMemory(I.device, img.image, img.memory, 0);
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = img.image;
    vi.viewType = VK_IMAGE_VIEW_TYPE_3D;
    vi.format = format;
    vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    if (VkResult r = vkCreateImageView(I.device, &vi, nullptr, &img.view); r != VK_SUCCESS) return resultName(r);
    // Upload: undefined -> transfer destination, copy, -> shader read.
    if (std::string e = I.ensure(staging, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT); !e.empty()) return e;
    std::memcpy(staging.mapped, texels, bytes);
    I.beginCommandsUnbound();
    VkImageMemoryBarrier ib{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    ib.srcQueueFamilyIndex = ib.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    ib.image = img.image;
    ib.subresourceRange = vi.subresourceRange;
    ib.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    ib.newLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    ib.dstAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    vkCmdPipelineBarrier(I.commands, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0, nullptr, 1, &ib);
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {n, n, n};
    vkCmdCopyBufferToImage(I.commands, staging.buffer, img.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
    ib.oldLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    ib.newLayout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
    ib.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    ib.dstAccessMask = VK_ACCESS_SHADER_READ_BIT;
    vkCmdPipelineBarrier(I.commands, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 0, nullptr, 0, nullptr, 1, &ib);
    return I.submitAndWait();
  }

  // 3. Every binding written. images[0, used) are the slots' rgb textures and images[used, 2 used)
  // their dir textures; slots past `used` (and a pass without textures' dir) repeat the last.
  void bind(std::size_t used) {
    VkDescriptorBufferInfo buf[5] = {{frame.buffer, 0, VK_WHOLE_SIZE}, {points.buffer, 0, VK_WHOLE_SIZE},
                                     {values.buffer, 0, VK_WHOLE_SIZE}, {payloads.buffer, 0, VK_WHOLE_SIZE},
                                     {tables.buffer, 0, VK_WHOLE_SIZE}};
    VkDescriptorImageInfo tex[2 * kSlots];
    for (std::uint32_t k = 0; k < kSlots; ++k) {
      const std::size_t slot = std::min<std::size_t>(k, used - 1);
      tex[k] = {VK_NULL_HANDLE, images[slot].view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
      tex[kSlots + k] = {VK_NULL_HANDLE, images[std::min(used + slot, images.size() - 1)].view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    }
    const VkDescriptorImageInfo smp{sampler, VK_NULL_HANDLE, VK_IMAGE_LAYOUT_UNDEFINED};
    VkWriteDescriptorSet w[8];
    auto write = [&](int i, std::uint32_t binding, VkDescriptorType type, std::uint32_t count) {
      w[i] = VkWriteDescriptorSet{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
      w[i].dstSet = set;
      w[i].dstBinding = binding;
      w[i].descriptorCount = count;
      w[i].descriptorType = type;
    };
    write(0, kFrame, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1), w[0].pBufferInfo = &buf[0];
    write(1, kPoints, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1), w[1].pBufferInfo = &buf[1];
    write(2, kValues, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1), w[2].pBufferInfo = &buf[2];
    write(3, kPayloads, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1), w[3].pBufferInfo = &buf[3];
    write(4, kRgb, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, kSlots), w[4].pImageInfo = &tex[0];
    write(5, kDir, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, kSlots), w[5].pImageInfo = &tex[kSlots];
    write(6, kSampler, VK_DESCRIPTOR_TYPE_SAMPLER, 1), w[6].pImageInfo = &smp;
    write(7, kTables, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1), w[7].pBufferInfo = &buf[4];
    vkUpdateDescriptorSets(I.device, 8, w, 0, nullptr);
  }

  // 4. One dispatch of `groups` x 64 invocations; its time on the device (ms) when measured.
  std::string dispatch(std::uint32_t count, std::uint32_t groups, double* ms) {
    I.beginCommandsUnbound();
    vkCmdBindDescriptorSets(I.commands, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 0, 1, &set, 0, nullptr);
    vkCmdBindPipeline(I.commands, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
    vkCmdPushConstants(I.commands, layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, 4, &count);
    vkCmdDispatch(I.commands, groups, 1, 1);
    I.barrier();
    const auto t0 = std::chrono::steady_clock::now();
    std::string e = I.submitAndWait();
    if (ms != nullptr) *ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return e;
  }
};

std::string lookupOnDevice(VulkanLive::Impl& I, const caustica_asset* asset, const caustica_gpu_frame& gpu,
                           const std::vector<glm::vec3>& p, const std::vector<glm::vec3>& n, VulkanLive::ShaderLanguage language,
                           std::vector<glm::vec3>& out, double* ms) {
  caustica_asset_info info;
  if (caustica_asset_get_info(asset, &info, sizeof info) != CAUSTICA_OK) return "no asset";
  const bool hlsl = language == VulkanLive::ShaderLanguage::Hlsl;
  // The lookup shader compiled once per volume type (CAUSTICA_VOLUME_*) and language, as an
  // engine builds its shader variants; what it binds is what the runtime offers the asset.
  struct Variant {
    const std::uint32_t* glsl;
    std::size_t glsl_bytes;
    const std::uint32_t* hlsl_code;
    std::size_t hlsl_bytes;
  };
  const Variant variants[] = {{nullptr, 0, nullptr, 0},
                              {kLookupGridSpv, sizeof kLookupGridSpv, kLookupGridHlslSpv, sizeof kLookupGridHlslSpv},
                              {kLookupShellsSpv, sizeof kLookupShellsSpv, kLookupShellsHlslSpv, sizeof kLookupShellsHlslSpv},
                              {kLookupSparseSpv, sizeof kLookupSparseSpv, kLookupSparseHlslSpv, sizeof kLookupSparseHlslSpv},
                              {kLookupWavefrontSpv, sizeof kLookupWavefrontSpv, kLookupWavefrontHlslSpv, sizeof kLookupWavefrontHlslSpv}};
  if (std::size_t(info.volume_type) >= std::size(variants) || variants[info.volume_type].glsl == nullptr)
    return "no lookup shader for volume type " + std::to_string(int(info.volume_type));
  const Variant& variant = variants[info.volume_type];
  const std::uint32_t* code = hlsl ? variant.hlsl_code : variant.glsl;
  const std::size_t bytes = hlsl ? variant.hlsl_bytes : variant.glsl_bytes;
  caustica_grid_textures layout;
  const bool grid = caustica_grid_texture_layout(asset, &layout) == CAUSTICA_OK;  // 3D textures where it has them
  std::uint64_t table_bytes = 16;
  const bool shells = caustica_shell_tables(asset, nullptr, &table_bytes) == CAUSTICA_OK;  // and shell tables
  LookupPass pass(I);
  if (std::string e = pass.create(code, bytes); !e.empty()) return e;
  const VkBufferUsageFlags storage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  const std::size_t count = p.size();
  if (std::string e = I.ensure(pass.frame, sizeof gpu, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT); !e.empty()) return e;
  if (std::string e = I.ensure(pass.points, 32 * count, storage); !e.empty()) return e;
  if (std::string e = I.ensure(pass.values, 16 * count, storage); !e.empty()) return e;
  std::memcpy(pass.frame.mapped, &gpu, sizeof gpu);
  auto* pn = static_cast<glm::vec4*>(pass.points.mapped);
  for (std::size_t k = 0; k < count; ++k) pn[2 * k] = glm::vec4(p[k], 1.0f), pn[2 * k + 1] = glm::vec4(n[k], 0.0f);
  if (grid) {
    // The frame's slots' light samples as textures, slot k in texture k of each array.
    std::vector<std::uint8_t> rgb(layout.rgb_bytes), dir(layout.dir_bytes);
    const std::uint32_t used = std::max(gpu.info[0], 1u);
    for (int which = 0; which < 2; ++which)  // images: the slots' rgb textures, then their dir textures
      for (std::uint32_t k = 0; k < used; ++k) {
        const std::uint32_t s = gpu.info[0] > 0 ? gpu.samples[k] : 0u;
        std::vector<std::uint8_t>& texels = which == 0 ? rgb : dir;
        if (caustica_grid_texture_fill(asset, s, which == 0 ? rgb.data() : nullptr, which == 1 ? dir.data() : nullptr) != CAUSTICA_OK)
          return "a light sample fails its checksum";
        const caustica_texel_format f = which == 0 ? layout.rgb_format : layout.dir_format;
        if (std::string e = pass.texture(vulkanFormat(f), layout.resolution, texels.data(), texels.size()); !e.empty()) return e;
      }
    for (Buffer* b : {&pass.payloads, &pass.tables})
      if (std::string e = I.ensure(*b, 16, storage); !e.empty()) return e;
    pass.bind(used);
  } else {
    // Shells: the geodesic tables of caustica_shell_tables.
    if (std::string e = I.ensure(pass.tables, table_bytes, storage); !e.empty()) return e;
    if (shells && caustica_shell_tables(asset, pass.tables.mapped, &table_bytes) != CAUSTICA_OK) return "no shell tables";
    // Every light sample's payload in one buffer, each at a word offset the frame names.
    std::uint64_t words = 0;
    std::vector<std::uint32_t> base(info.light_samples);
    if (caustica_asset_pack_payloads(asset, nullptr, &words, base.data()) != CAUSTICA_OK) return "a light sample fails its checksum";
    if (std::string e = I.ensure(pass.payloads, 4 * words, storage); !e.empty()) return e;
    if (caustica_asset_pack_payloads(asset, static_cast<std::uint32_t*>(pass.payloads.mapped), &words, nullptr) != CAUSTICA_OK)
      return "cannot pack the payloads";
    caustica_gpu_frame with_base = gpu;
    for (std::uint32_t k = 0; k < gpu.info[0]; ++k) with_base.base[k] = base[gpu.samples[k]];
    std::memcpy(pass.frame.mapped, &with_base, sizeof with_base);
    const std::uint16_t zero[4] = {0, 0, 0, 0};
    if (std::string e = pass.texture(VK_FORMAT_R16G16B16A16_SFLOAT, 1, zero, sizeof zero); !e.empty()) return e;
    pass.bind(1);
  }
  if (std::string e = pass.dispatch(std::uint32_t(count), std::uint32_t((count + 63) / 64), ms); !e.empty()) return e;
  const auto* v = static_cast<const glm::vec4*>(pass.values.mapped);
  out.resize(count);
  for (std::size_t k = 0; k < count; ++k) out[k] = glm::vec3(v[k]);
  return {};
}

}  // namespace

std::vector<glm::vec3> VulkanLive::lookupAsset(const caustica_asset* asset, const caustica_gpu_frame& gpu,
                                               const std::vector<glm::vec3>& points, const std::vector<glm::vec3>& normals,
                                               ShaderLanguage language, double* dispatch_ms) {
  if (!impl_) throw Error("vulkan: not initialised");
  if (asset == nullptr || points.size() != normals.size() || points.empty()) throw Error("vulkan: lookupAsset needs an asset and points");
  std::vector<glm::vec3> out;
  if (std::string e = lookupOnDevice(*impl_, asset, gpu, points, normals, language, out, dispatch_ms); !e.empty())
    throw Error("vulkan: " + e, Error::Kind::Device);
  return out;
}

}  // namespace caustica::live
