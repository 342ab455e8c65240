#pragma once
// One compute pass with buffers of its own (private to live/ and its tests): a shader, the
// bindings it reads and writes (uniform or storage buffers), one descriptor set, and a buffer per
// binding kept between runs (grown when a run needs more). The passes of a live frame that hand
// data on (trace -> intensity -> splat) share one set instead (vulkan_impl.h); every other pass
// is one of these, its records typed and static_asserted beside it.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "vulkan_device.h"

namespace caustica::live {

class BufferPass {
 public:
  struct Binding {
    std::uint32_t index;
    bool uniform;  // a uniform buffer (std140), else a storage buffer (std430)
  };

  explicit BufferPass(VulkanDevice& device) : dev_(device) {}
  BufferPass(const BufferPass&) = delete;
  BufferPass& operator=(const BufferPass&) = delete;
  ~BufferPass() {
    VkDevice d = dev_.device;
    if (d == VK_NULL_HANDLE) return;
    vkDeviceWaitIdle(d);
    for (Slot& s : slots_) dev_.release(s.buffer);
    vkDestroyDescriptorPool(d, pool_, nullptr);
    vkDestroyPipeline(d, pipeline_, nullptr);
    vkDestroyPipelineLayout(d, layout_, nullptr);
    vkDestroyDescriptorSetLayout(d, set_layout_, nullptr);
  }

  [[nodiscard]] bool created() const noexcept { return pipeline_ != VK_NULL_HANDLE; }

  // The pipeline of `code` over `bindings`, and its set: an empty string, or why not.
  [[nodiscard]] std::string create(const std::uint32_t* code, std::size_t bytes, std::initializer_list<Binding> bindings) {
    std::vector<VkDescriptorSetLayoutBinding> b;
    std::uint32_t uniforms = 0, storage = 0;
    for (const Binding& x : bindings) {
      b.push_back({x.index, type(x), 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
      slots_.push_back(Slot{x, Buffer{}});
      (x.uniform ? uniforms : storage) += 1;
    }
    VkDescriptorSetLayoutCreateInfo li{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    li.bindingCount = std::uint32_t(b.size());
    li.pBindings = b.data();
    if (VkResult r = vkCreateDescriptorSetLayout(dev_.device, &li, nullptr, &set_layout_); r != VK_SUCCESS) return resultName(r);
    VkPipelineLayoutCreateInfo pli{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    pli.setLayoutCount = 1;
    pli.pSetLayouts = &set_layout_;
    if (VkResult r = vkCreatePipelineLayout(dev_.device, &pli, nullptr, &layout_); r != VK_SUCCESS) return resultName(r);
    if (std::string e = dev_.computePipeline(code, bytes, layout_, pipeline_); !e.empty()) return e;
    std::vector<VkDescriptorPoolSize> sizes;
    if (uniforms > 0) sizes.push_back({VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, uniforms});
    if (storage > 0) sizes.push_back({VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, storage});
    VkDescriptorPoolCreateInfo dpi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dpi.maxSets = 1;
    dpi.poolSizeCount = std::uint32_t(sizes.size());
    dpi.pPoolSizes = sizes.data();
    if (VkResult r = vkCreateDescriptorPool(dev_.device, &dpi, nullptr, &pool_); r != VK_SUCCESS) return resultName(r);
    VkDescriptorSetAllocateInfo dai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    dai.descriptorPool = pool_;
    dai.descriptorSetCount = 1;
    dai.pSetLayouts = &set_layout_;
    if (VkResult r = vkAllocateDescriptorSets(dev_.device, &dai, &set_); r != VK_SUCCESS) return resultName(r);
    return {};
  }

  // The host-mapped buffer of binding `index`, at least `bytes` long: an empty string, or why not.
  [[nodiscard]] std::string reserve(std::uint32_t index, std::size_t bytes) {
    Slot* s = slot(index);
    if (s == nullptr) return "no binding " + std::to_string(index) + " in this pass";
    const VkBuffer before = s->buffer.buffer;
    const VkBufferUsageFlags usage = s->binding.uniform ? VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT : VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    if (std::string e = dev_.ensure(s->buffer, bytes, usage); !e.empty()) return e;  // (at least 16 bytes)
    if (s->buffer.buffer != before) stale_ = true;
    return {};
  }
  // Binding `index`'s memory as T (after reserve()).
  template <class T>
  [[nodiscard]] T* mapped(std::uint32_t index) noexcept {
    Slot* s = slot(index);
    return s != nullptr ? static_cast<T*>(s->buffer.mapped) : nullptr;
  }

  // Runs the shader over gx x gy x gz work groups and waits: an empty string, or why not.
  [[nodiscard]] std::string dispatch(std::uint32_t gx, std::uint32_t gy = 1, std::uint32_t gz = 1) {
    if (stale_) write();
    dev_.beginCommandsUnbound();
    vkCmdBindPipeline(dev_.commands, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
    vkCmdBindDescriptorSets(dev_.commands, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &set_, 0, nullptr);
    vkCmdDispatch(dev_.commands, gx, gy, gz);
    dev_.barrier();
    return dev_.submitAndWait();
  }

 private:
  struct Slot {
    Binding binding;
    Buffer buffer;
  };
  static VkDescriptorType type(const Binding& b) {
    return b.uniform ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  }
  Slot* slot(std::uint32_t index) noexcept {
    for (Slot& s : slots_)
      if (s.binding.index == index) return &s;
    return nullptr;
  }
  // The set points at the current buffers (after one was created or grown).
  void write() {
    std::vector<VkDescriptorBufferInfo> info(slots_.size());
    std::vector<VkWriteDescriptorSet> writes(slots_.size());
    for (std::size_t k = 0; k < slots_.size(); ++k) {
      info[k] = VkDescriptorBufferInfo{slots_[k].buffer.buffer, 0, VK_WHOLE_SIZE};
      writes[k] = VkWriteDescriptorSet{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
      writes[k].dstSet = set_;
      writes[k].dstBinding = slots_[k].binding.index;
      writes[k].descriptorCount = 1;
      writes[k].descriptorType = type(slots_[k].binding);
      writes[k].pBufferInfo = &info[k];
    }
    vkUpdateDescriptorSets(dev_.device, std::uint32_t(writes.size()), writes.data(), 0, nullptr);
    stale_ = false;
  }

  VulkanDevice& dev_;
  std::vector<Slot> slots_;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
  bool stale_ = true;
};

}  // namespace caustica::live
