// The viewer's Vulkan renderer (viewer_renderer.h).
#include "viewer_renderer.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>

#include <glm/ext/matrix_clip_space.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/vec4.hpp>

namespace caustica::viewer {
namespace {

// SPIR-V compiled by glslc at build time (samples/viewer/CMakeLists.txt).
const std::uint32_t kSceneVert[] = {
#include "scene.vert.spv.inc"
};
const std::uint32_t kShadowVert[] = {
#include "shadow.vert.spv.inc"
};
const std::uint32_t kCasterFrag[] = {
#include "caster.frag.spv.inc"
};
const std::uint32_t kReceiverGrid[] = {
#include "receiver_grid.frag.spv.inc"
};
const std::uint32_t kReceiverSparse[] = {
#include "receiver_sparse.frag.spv.inc"
};
const std::uint32_t kReceiverShells[] = {
#include "receiver_shells.frag.spv.inc"
};
const std::uint32_t kReceiverWavefront[] = {
#include "receiver_wavefront.frag.spv.inc"
};
const std::uint32_t kReceiverLightMaps[] = {
#include "receiver_light_maps.frag.spv.inc"
};

// std140 mirror of `Scene` in shaders/scene.glsl.
struct SceneUniforms {
  glm::mat4 view_projection, light_view_projection;
  glm::vec4 eye, light, sphere, floor_info;
};

void check(VkResult r, const char* what) {
  if (r != VK_SUCCESS) throw std::runtime_error(std::string("vulkan: ") + what + " failed (VkResult " + std::to_string(int(r)) + ")");
}

struct Buffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  void* mapped = nullptr;
};
struct Image {
  VkImage image = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
};

}  // namespace

struct ViewerRenderer::Impl {
  GLFWwindow* window = nullptr;
  VkInstance instance = VK_NULL_HANDLE;
  VkSurfaceKHR surface = VK_NULL_HANDLE;
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  std::uint32_t family = 0;
  std::string name;
  float timestamp_ns = 1.0f;
  VkSwapchainKHR swapchain = VK_NULL_HANDLE;
  VkFormat format = VK_FORMAT_B8G8R8A8_SRGB;
  VkExtent2D extent{};
  std::vector<VkImage> swap_images;
  std::vector<VkImageView> swap_views;
  std::vector<VkFramebuffer> framebuffers;
  Image depth;
  VkRenderPass render_pass = VK_NULL_HANDLE;
  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VkPipeline receiver_pipeline = VK_NULL_HANDLE, caster_pipeline = VK_NULL_HANDLE, shadow_pipeline = VK_NULL_HANDLE;
  // The shadow map (mesh casters): the caster's depth seen from the light.
  static constexpr std::uint32_t kShadowSize = 2048;
  Image shadow;
  VkRenderPass shadow_pass = VK_NULL_HANDLE;
  VkFramebuffer shadow_framebuffer = VK_NULL_HANDLE;
  VkSampler shadow_sampler = VK_NULL_HANDLE;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  VkDescriptorSet set = VK_NULL_HANDLE;
  VkSampler sampler = VK_NULL_HANDLE;
  VkCommandPool command_pool = VK_NULL_HANDLE;
  VkCommandBuffer commands = VK_NULL_HANDLE;
  VkFence fence = VK_NULL_HANDLE;
  VkSemaphore acquired = VK_NULL_HANDLE, rendered = VK_NULL_HANDLE;
  VkQueryPool queries = VK_NULL_HANDLE;
  Buffer scene_ubo, frame_ubo, receivers, caster, payloads, tables, readback;
  std::uint32_t receiver_vertices = 0, caster_vertices = 0;
  std::vector<Image> textures;  // grid: rgb of every sample, then dir of every sample
  std::uint32_t light_samples = 0;
  bool grid = false;
  std::vector<std::uint32_t> base;
  std::size_t light_map_texels = 0;  // light maps: where the texels start in `payloads`, in floats
  ViewerScene scene;

  ~Impl() {
    if (device) {
      vkDeviceWaitIdle(device);
      for (Buffer* b : {&scene_ubo, &frame_ubo, &receivers, &caster, &payloads, &tables, &readback}) release(*b);
      for (Image& im : textures) release(im);
      release(depth);
      release(shadow);
      vkDestroyFramebuffer(device, shadow_framebuffer, nullptr);
      vkDestroyRenderPass(device, shadow_pass, nullptr);
      vkDestroySampler(device, shadow_sampler, nullptr);
      vkDestroyPipeline(device, shadow_pipeline, nullptr);
      for (VkFramebuffer f : framebuffers) vkDestroyFramebuffer(device, f, nullptr);
      for (VkImageView v : swap_views) vkDestroyImageView(device, v, nullptr);
      vkDestroySwapchainKHR(device, swapchain, nullptr);
      vkDestroyQueryPool(device, queries, nullptr);
      vkDestroySemaphore(device, acquired, nullptr);
      vkDestroySemaphore(device, rendered, nullptr);
      vkDestroyFence(device, fence, nullptr);
      vkDestroyCommandPool(device, command_pool, nullptr);
      vkDestroySampler(device, sampler, nullptr);
      vkDestroyDescriptorPool(device, pool, nullptr);
      vkDestroyPipeline(device, receiver_pipeline, nullptr);
      vkDestroyPipeline(device, caster_pipeline, nullptr);
      vkDestroyPipelineLayout(device, layout, nullptr);
      vkDestroyDescriptorSetLayout(device, set_layout, nullptr);
      vkDestroyRenderPass(device, render_pass, nullptr);
      vkDestroyDevice(device, nullptr);
    }
    if (surface) vkDestroySurfaceKHR(instance, surface, nullptr);
    if (instance) vkDestroyInstance(instance, nullptr);
    if (window) glfwDestroyWindow(window);
    glfwTerminate();
  }

  void release(Buffer& b) {
    if (b.memory) vkUnmapMemory(device, b.memory);
    vkDestroyBuffer(device, b.buffer, nullptr);
    vkFreeMemory(device, b.memory, nullptr);
    b = Buffer{};
  }
  void release(Image& im) {
    vkDestroyImageView(device, im.view, nullptr);
    vkDestroyImage(device, im.image, nullptr);
    vkFreeMemory(device, im.memory, nullptr);
    im = Image{};
  }

  std::uint32_t memoryType(std::uint32_t bits, VkMemoryPropertyFlags want) const {
    VkPhysicalDeviceMemoryProperties mem;
    vkGetPhysicalDeviceMemoryProperties(physical, &mem);
    for (std::uint32_t t = 0; t < mem.memoryTypeCount; ++t)
      if ((bits & (1u << t)) && (mem.memoryTypes[t].propertyFlags & want) == want) return t;
    throw std::runtime_error("vulkan: no suitable memory type");
  }

  // Host-visible, coherent, mapped: simple, and what lavapipe wants anyway.
  Buffer buffer(VkDeviceSize size, VkBufferUsageFlags usage) {
    Buffer b;
    VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bi.size = std::max<VkDeviceSize>(size, 16);
    bi.usage = usage;
    check(vkCreateBuffer(device, &bi, nullptr, &b.buffer), "vkCreateBuffer");
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(device, b.buffer, &req);
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = memoryType(req.memoryTypeBits, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
    check(vkAllocateMemory(device, &ai, nullptr, &b.memory), "vkAllocateMemory");
    vkBindBufferMemory(device, b.buffer, b.memory, 0);
    check(vkMapMemory(device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped), "vkMapMemory");
    return b;
  }

  Image image(VkImageType type, VkFormat f, VkExtent3D size, VkImageUsageFlags usage, VkImageAspectFlags aspect) {
    Image im;
    VkImageCreateInfo ii{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ii.imageType = type;
    ii.format = f;
    ii.extent = size;
    ii.mipLevels = ii.arrayLayers = 1;
    ii.samples = VK_SAMPLE_COUNT_1_BIT;
    ii.tiling = VK_IMAGE_TILING_OPTIMAL;
    ii.usage = usage;
    check(vkCreateImage(device, &ii, nullptr, &im.image), "vkCreateImage");
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(device, im.image, &req);
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = memoryType(req.memoryTypeBits, 0);
    check(vkAllocateMemory(device, &ai, nullptr, &im.memory), "vkAllocateMemory");
    vkBindImageMemory(device, im.image, im.memory, 0);
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = im.image;
    vi.viewType = type == VK_IMAGE_TYPE_3D ? VK_IMAGE_VIEW_TYPE_3D : VK_IMAGE_VIEW_TYPE_2D;
    vi.format = f;
    vi.subresourceRange = {aspect, 0, 1, 0, 1};
    check(vkCreateImageView(device, &vi, nullptr, &im.view), "vkCreateImageView");
    return im;
  }

  void beginOneTime() {
    vkResetCommandBuffer(commands, 0);
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    vkBeginCommandBuffer(commands, &begin);
  }
  void submitAndWait() {
    vkEndCommandBuffer(commands);
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &commands;
    vkResetFences(device, 1, &fence);
    check(vkQueueSubmit(queue, 1, &si, fence), "vkQueueSubmit");
    check(vkWaitForFences(device, 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  }
  void transition(VkImage im, VkImageLayout from, VkImageLayout to, VkAccessFlags src, VkAccessFlags dst, VkPipelineStageFlags s0,
                  VkPipelineStageFlags s1) {
    VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = im;
    b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    b.oldLayout = from, b.newLayout = to, b.srcAccessMask = src, b.dstAccessMask = dst;
    vkCmdPipelineBarrier(commands, s0, s1, 0, 0, nullptr, 0, nullptr, 1, &b);
  }

  // A 3D texture from host texels, through a staging buffer.
  Image texture3D(VkFormat f, std::uint32_t n, const void* texels, VkDeviceSize bytes) {
    Image im = image(VK_IMAGE_TYPE_3D, f, {n, n, n}, VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, VK_IMAGE_ASPECT_COLOR_BIT);
    Buffer staging = buffer(bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
    std::memcpy(staging.mapped, texels, bytes);
    beginOneTime();
    transition(im.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0, VK_ACCESS_TRANSFER_WRITE_BIT,
               VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {n, n, n};
    vkCmdCopyBufferToImage(commands, staging.buffer, im.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
    transition(im.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_ACCESS_TRANSFER_WRITE_BIT,
               VK_ACCESS_SHADER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT);
    submitAndWait();
    release(staging);
    return im;
  }

  // 1. Window, instance, surface, device (graphics + present), queue.
  void createDevice(int width, int height) {
    if (!glfwInit()) throw std::runtime_error("cannot initialise GLFW (no display? run under xvfb-run)");
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
    window = glfwCreateWindow(width, height, "caustica-viewer", nullptr, nullptr);
    if (!window) throw std::runtime_error("cannot create a window (no display? run under xvfb-run)");
    std::uint32_t n_ext = 0;
    const char** ext = glfwGetRequiredInstanceExtensions(&n_ext);
    if (!ext) throw std::runtime_error("GLFW finds no Vulkan loader with window-system support");
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "caustica-viewer";
    app.apiVersion = VK_API_VERSION_1_2;
    VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ici.pApplicationInfo = &app;
    ici.enabledExtensionCount = n_ext;
    ici.ppEnabledExtensionNames = ext;
    check(vkCreateInstance(&ici, nullptr, &instance), "vkCreateInstance");
    check(glfwCreateWindowSurface(instance, window, nullptr, &surface), "glfwCreateWindowSurface");
    std::uint32_t count = 0;
    vkEnumeratePhysicalDevices(instance, &count, nullptr);
    std::vector<VkPhysicalDevice> devices(count);
    vkEnumeratePhysicalDevices(instance, &count, devices.data());
    int best = -1;
    for (VkPhysicalDevice d : devices) {
      VkPhysicalDeviceProperties props;
      vkGetPhysicalDeviceProperties(d, &props);
      std::uint32_t qn = 0;
      vkGetPhysicalDeviceQueueFamilyProperties(d, &qn, nullptr);
      std::vector<VkQueueFamilyProperties> qs(qn);
      vkGetPhysicalDeviceQueueFamilyProperties(d, &qn, qs.data());
      for (std::uint32_t q = 0; q < qn; ++q) {
        VkBool32 present = VK_FALSE;
        vkGetPhysicalDeviceSurfaceSupportKHR(d, q, surface, &present);
        if (!(qs[q].queueFlags & VK_QUEUE_GRAPHICS_BIT) || !present) continue;
        const int rank = props.deviceType == VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU ? 3 : props.deviceType == VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU ? 2 : 1;
        if (rank > best) best = rank, physical = d, family = q, name = props.deviceName, timestamp_ns = props.limits.timestampPeriod;
        break;
      }
    }
    if (!physical) throw std::runtime_error("no Vulkan device can present to this window (install mesa-vulkan-drivers)");
    const float priority = 1.0f;
    VkDeviceQueueCreateInfo qi{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qi.queueFamilyIndex = family;
    qi.queueCount = 1;
    qi.pQueuePriorities = &priority;
    const char* swap_ext = VK_KHR_SWAPCHAIN_EXTENSION_NAME;
    VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    dci.queueCreateInfoCount = 1;
    dci.pQueueCreateInfos = &qi;
    dci.enabledExtensionCount = 1;
    dci.ppEnabledExtensionNames = &swap_ext;
    check(vkCreateDevice(physical, &dci, nullptr, &device), "vkCreateDevice");
    vkGetDeviceQueue(device, family, 0, &queue);
    VkCommandPoolCreateInfo cpi{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    cpi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    cpi.queueFamilyIndex = family;
    check(vkCreateCommandPool(device, &cpi, nullptr, &command_pool), "vkCreateCommandPool");
    VkCommandBufferAllocateInfo cai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    cai.commandPool = command_pool;
    cai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    cai.commandBufferCount = 1;
    check(vkAllocateCommandBuffers(device, &cai, &commands), "vkAllocateCommandBuffers");
    VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    check(vkCreateFence(device, &fi, nullptr, &fence), "vkCreateFence");
    VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    check(vkCreateSemaphore(device, &si, nullptr, &acquired), "vkCreateSemaphore");
    check(vkCreateSemaphore(device, &si, nullptr, &rendered), "vkCreateSemaphore");
    VkQueryPoolCreateInfo qpi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    qpi.queryType = VK_QUERY_TYPE_TIMESTAMP;
    qpi.queryCount = 4;  // start, main pass, after the receivers, end
    check(vkCreateQueryPool(device, &qpi, nullptr, &queries), "vkCreateQueryPool");
  }

  // 2. Swapchain (sRGB, as `caustica view` encodes its PNGs), depth, render pass, framebuffers.
  void createSwapchain() {
    VkSurfaceCapabilitiesKHR caps;
    vkGetPhysicalDeviceSurfaceCapabilitiesKHR(physical, surface, &caps);
    std::uint32_t nf = 0;
    vkGetPhysicalDeviceSurfaceFormatsKHR(physical, surface, &nf, nullptr);
    std::vector<VkSurfaceFormatKHR> formats(nf);
    vkGetPhysicalDeviceSurfaceFormatsKHR(physical, surface, &nf, formats.data());
    bool srgb = false;
    for (const VkSurfaceFormatKHR& f : formats) srgb |= f.format == VK_FORMAT_B8G8R8A8_SRGB;
    if (!srgb) throw std::runtime_error("the window offers no B8G8R8A8_SRGB swapchain");
    if (!(caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT)) throw std::runtime_error("swapchain images cannot be read back");
    extent = caps.currentExtent;
    VkSwapchainCreateInfoKHR sci{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
    sci.surface = surface;
    sci.minImageCount = std::max(2u, caps.minImageCount);
    sci.imageFormat = format;
    sci.imageColorSpace = VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
    sci.imageExtent = extent;
    sci.imageArrayLayers = 1;
    sci.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    sci.preTransform = caps.currentTransform;
    sci.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
    sci.presentMode = VK_PRESENT_MODE_FIFO_KHR;
    sci.clipped = VK_TRUE;
    check(vkCreateSwapchainKHR(device, &sci, nullptr, &swapchain), "vkCreateSwapchainKHR");
    std::uint32_t ni = 0;
    vkGetSwapchainImagesKHR(device, swapchain, &ni, nullptr);
    swap_images.resize(ni);
    vkGetSwapchainImagesKHR(device, swapchain, &ni, swap_images.data());
    depth = image(VK_IMAGE_TYPE_2D, VK_FORMAT_D32_SFLOAT, {extent.width, extent.height, 1}, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                  VK_IMAGE_ASPECT_DEPTH_BIT);
    VkAttachmentDescription att[2]{};
    att[0].format = format;
    att[0].samples = VK_SAMPLE_COUNT_1_BIT;
    att[0].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    att[0].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    att[0].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    att[0].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    att[0].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    att[0].finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
    att[1] = att[0];
    att[1].format = VK_FORMAT_D32_SFLOAT;
    att[1].storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    att[1].finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
    const VkAttachmentReference colour_ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL}, depth_ref{1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
    VkSubpassDescription sub{};
    sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    sub.colorAttachmentCount = 1;
    sub.pColorAttachments = &colour_ref;
    sub.pDepthStencilAttachment = &depth_ref;
    VkSubpassDependency dep{};
    dep.srcSubpass = VK_SUBPASS_EXTERNAL;
    dep.srcStageMask = dep.dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT;
    dep.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
    VkRenderPassCreateInfo rpi{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    rpi.attachmentCount = 2;
    rpi.pAttachments = att;
    rpi.subpassCount = 1;
    rpi.pSubpasses = &sub;
    rpi.dependencyCount = 1;
    rpi.pDependencies = &dep;
    check(vkCreateRenderPass(device, &rpi, nullptr, &render_pass), "vkCreateRenderPass");
    for (VkImage im : swap_images) {
      VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
      vi.image = im;
      vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
      vi.format = format;
      vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
      VkImageView v;
      check(vkCreateImageView(device, &vi, nullptr, &v), "vkCreateImageView");
      swap_views.push_back(v);
      const VkImageView views[2] = {v, depth.view};
      VkFramebufferCreateInfo fbi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
      fbi.renderPass = render_pass;
      fbi.attachmentCount = 2;
      fbi.pAttachments = views;
      fbi.width = extent.width;
      fbi.height = extent.height;
      fbi.layers = 1;
      VkFramebuffer fb;
      check(vkCreateFramebuffer(device, &fbi, nullptr, &fb), "vkCreateFramebuffer");
      framebuffers.push_back(fb);
    }
  }

  // 3. The asset on the device, as the runtime offers it: 3D textures of every light sample where
  // it has them (grids), else the payloads back to back in one buffer (base[s]: where sample s
  // starts, in words) and, where it has them, the shell tables.
  void uploadAsset(const caustica_asset* asset, const caustica_asset_info& info) {
    const VkBufferUsageFlags storage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    if (scene.light_map_res > 0) {
      // Light maps: a header (res, planes), each plane's square, then the texels, in one buffer
      // the receivers' shader reads (receiver.frag, CAUSTICA_LIGHT_MAPS).
      const std::size_t planes = scene.light_maps.size(), res = std::size_t(scene.light_map_res);
      light_map_texels = 4 + 12 * planes;
      payloads = buffer(4 * (light_map_texels + 3 * res * res * planes), storage);
      float* head = static_cast<float*>(payloads.mapped);
      std::memset(head, 0, 4 * (light_map_texels + 3 * res * res * planes));
      head[0] = float(res), head[1] = float(planes);
      for (std::size_t k = 0; k < planes; ++k) {
        const LightMapPlane& m = scene.light_maps[k];
        float* h = head + 4 + 12 * k;
        for (int c = 0; c < 3; ++c) h[c] = m.centre[c], h[4 + c] = m.right[c], h[8 + c] = m.up[c];
        h[3] = m.extent;
      }
      tables = buffer(16, storage);
      return;
    }
    caustica_grid_textures layout;
    if (caustica_grid_texture_layout(asset, &layout) == CAUSTICA_OK) {
      grid = true;
      std::vector<std::uint8_t> rgb(layout.rgb_bytes), dir(layout.dir_bytes);
      const auto vk = [](caustica_texel_format f) {
        return f == CAUSTICA_TEXEL_RGB9E5 ? VK_FORMAT_E5B9G9R9_UFLOAT_PACK32
               : f == CAUSTICA_TEXEL_RGBA32F ? VK_FORMAT_R32G32B32A32_SFLOAT : VK_FORMAT_R16G16B16A16_SFLOAT;
      };
      std::vector<Image> dirs;
      for (std::uint32_t s = 0; s < info.light_samples; ++s) {
        if (caustica_grid_texture_fill(asset, s, rgb.data(), dir.data()) != CAUSTICA_OK) throw std::runtime_error("a light sample fails its checksum");
        textures.push_back(texture3D(vk(layout.rgb_format), layout.resolution, rgb.data(), rgb.size()));
        dirs.push_back(texture3D(vk(layout.dir_format), layout.resolution, dir.data(), dir.size()));
      }
      textures.insert(textures.end(), dirs.begin(), dirs.end());
      payloads = buffer(16, storage);
      tables = buffer(16, storage);
      return;
    }
    std::uint64_t words = 0;
    base.resize(info.light_samples);
    if (caustica_asset_pack_payloads(asset, nullptr, &words, base.data()) != CAUSTICA_OK)
      throw std::runtime_error("a light sample fails its checksum");
    payloads = buffer(4 * words, storage);
    if (caustica_asset_pack_payloads(asset, static_cast<std::uint32_t*>(payloads.mapped), &words, nullptr) != CAUSTICA_OK)
      throw std::runtime_error("cannot pack the payloads");
    std::uint64_t table_bytes = 16;
    const bool shells = caustica_shell_tables(asset, nullptr, &table_bytes) == CAUSTICA_OK;
    tables = buffer(table_bytes, storage);
    if (shells && caustica_shell_tables(asset, tables.mapped, &table_bytes) != CAUSTICA_OK) throw std::runtime_error("no shell tables");
  }

  VkShaderModule module(const std::uint32_t* code, std::size_t bytes) {
    VkShaderModuleCreateInfo mi{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    mi.codeSize = bytes;
    mi.pCode = code;
    VkShaderModule m;
    check(vkCreateShaderModule(device, &mi, nullptr, &m), "vkCreateShaderModule");
    return m;
  }

  // The shadow map's depth image, its depth-only pass (left readable by the fragment shader) and
  // a nearest sampler.
  void createShadowMap() {
    shadow = image(VK_IMAGE_TYPE_2D, VK_FORMAT_D32_SFLOAT, {kShadowSize, kShadowSize, 1},
                   VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT, VK_IMAGE_ASPECT_DEPTH_BIT);
    VkAttachmentDescription att{};
    att.format = VK_FORMAT_D32_SFLOAT;
    att.samples = VK_SAMPLE_COUNT_1_BIT;
    att.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    att.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    att.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    att.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    att.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    att.finalLayout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
    const VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
    VkSubpassDescription sub{};
    sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    sub.pDepthStencilAttachment = &ref;
    VkSubpassDependency dep[2]{};
    dep[0].srcSubpass = VK_SUBPASS_EXTERNAL, dep[0].dstSubpass = 0;
    dep[0].srcStageMask = VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT, dep[0].dstStageMask = VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT;
    dep[0].srcAccessMask = VK_ACCESS_SHADER_READ_BIT, dep[0].dstAccessMask = VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
    dep[1].srcSubpass = 0, dep[1].dstSubpass = VK_SUBPASS_EXTERNAL;
    dep[1].srcStageMask = VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT, dep[1].dstStageMask = VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT;
    dep[1].srcAccessMask = VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, dep[1].dstAccessMask = VK_ACCESS_SHADER_READ_BIT;
    VkRenderPassCreateInfo rpi{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    rpi.attachmentCount = 1, rpi.pAttachments = &att, rpi.subpassCount = 1, rpi.pSubpasses = &sub;
    rpi.dependencyCount = 2, rpi.pDependencies = dep;
    check(vkCreateRenderPass(device, &rpi, nullptr, &shadow_pass), "vkCreateRenderPass");
    VkFramebufferCreateInfo fbi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    fbi.renderPass = shadow_pass, fbi.attachmentCount = 1, fbi.pAttachments = &shadow.view;
    fbi.width = fbi.height = kShadowSize, fbi.layers = 1;
    check(vkCreateFramebuffer(device, &fbi, nullptr, &shadow_framebuffer), "vkCreateFramebuffer");
    VkSamplerCreateInfo smp{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    smp.magFilter = smp.minFilter = VK_FILTER_NEAREST;
    smp.addressModeU = smp.addressModeV = smp.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    check(vkCreateSampler(device, &smp, nullptr, &shadow_sampler), "vkCreateSampler");
    // Readable before the first frame draws into it (the analytic ball never does).
    beginOneTime();
    VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = shadow.image;
    b.subresourceRange = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1, 0, 1};
    b.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED, b.newLayout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
    b.dstAccessMask = VK_ACCESS_SHADER_READ_BIT;
    vkCmdPipelineBarrier(commands, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT, 0, 0, nullptr, 0, nullptr, 1, &b);
    submitAndWait();
  }

  // A pipeline over the Vertex layout, no culling, depth tested: opaque (depth written) or glass
  // (alpha-blended over what is drawn, depth not written); no fragment stage for a depth pass.
  enum class Blend { Opaque, Glass };
  VkPipeline graphicsPipeline(VkShaderModule vert, VkShaderModule frag, VkRenderPass pass, VkExtent2D size, Blend mode) {
    VkPipelineShaderStageCreateInfo st[2]{};
    st[0].sType = st[1].sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
    st[0].stage = VK_SHADER_STAGE_VERTEX_BIT, st[0].module = vert, st[0].pName = "main";
    st[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT, st[1].module = frag, st[1].pName = "main";
    const VkVertexInputBindingDescription vb{0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX};
    const VkVertexInputAttributeDescription va[2] = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)},
                                                     {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, normal)}};
    VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    vi.vertexBindingDescriptionCount = 1, vi.pVertexBindingDescriptions = &vb;
    vi.vertexAttributeDescriptionCount = 2, vi.pVertexAttributeDescriptions = va;
    VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    const VkViewport viewport{0, 0, float(size.width), float(size.height), 0, 1};
    const VkRect2D scissor{{0, 0}, size};
    VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    vp.viewportCount = 1, vp.pViewports = &viewport, vp.scissorCount = 1, vp.pScissors = &scissor;
    VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    rs.polygonMode = VK_POLYGON_MODE_FILL, rs.cullMode = VK_CULL_MODE_NONE, rs.lineWidth = 1.0f;
    VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    ds.depthTestEnable = VK_TRUE;
    ds.depthWriteEnable = mode == Blend::Opaque ? VK_TRUE : VK_FALSE;  // the glass is drawn over the receivers
    ds.depthCompareOp = VK_COMPARE_OP_LESS;
    VkPipelineColorBlendAttachmentState blend{};
    blend.colorWriteMask = 0xF;
    if (mode == Blend::Glass) {
      blend.blendEnable = VK_TRUE;
      blend.srcColorBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA, blend.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
      blend.colorBlendOp = VK_BLEND_OP_ADD;
      blend.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE, blend.dstAlphaBlendFactor = VK_BLEND_FACTOR_ZERO, blend.alphaBlendOp = VK_BLEND_OP_ADD;
    }
    VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    cb.attachmentCount = frag != VK_NULL_HANDLE ? 1u : 0u, cb.pAttachments = &blend;
    VkGraphicsPipelineCreateInfo gpi{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    gpi.stageCount = frag != VK_NULL_HANDLE ? 2u : 1u, gpi.pStages = st;
    gpi.pVertexInputState = &vi, gpi.pInputAssemblyState = &ia, gpi.pViewportState = &vp, gpi.pRasterizationState = &rs;
    gpi.pMultisampleState = &ms, gpi.pDepthStencilState = &ds, gpi.pColorBlendState = &cb;
    gpi.layout = layout, gpi.renderPass = pass;
    VkPipeline pipeline;
    check(vkCreateGraphicsPipelines(device, VK_NULL_HANDLE, 1, &gpi, nullptr, &pipeline), "vkCreateGraphicsPipelines");
    return pipeline;
  }

  // 4. Descriptors (scene, frame, the asset's textures or buffers, the shadow map) and the pipelines.
  void createPipelines(const caustica_asset_info& info) {
    const std::uint32_t samples = 3;  // texture slots: the frame's three light samples
    light_samples = info.light_samples;
    const VkShaderStageFlags both = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
    const VkDescriptorSetLayoutBinding b[8] = {{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, both, nullptr},
                                               {1, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
                                               {2, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, samples, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
                                               {3, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, samples, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
                                               {4, VK_DESCRIPTOR_TYPE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
                                               {5, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
                                               {6, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
                                               {7, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}};
    VkDescriptorSetLayoutCreateInfo li{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    li.bindingCount = 8;
    li.pBindings = b;
    check(vkCreateDescriptorSetLayout(device, &li, nullptr, &set_layout), "vkCreateDescriptorSetLayout");
    VkPipelineLayoutCreateInfo pli{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    pli.setLayoutCount = 1;
    pli.pSetLayouts = &set_layout;
    check(vkCreatePipelineLayout(device, &pli, nullptr, &layout), "vkCreatePipelineLayout");
    const VkDescriptorPoolSize sizes[5] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 2}, {VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, 2 * samples},
                                           {VK_DESCRIPTOR_TYPE_SAMPLER, 1}, {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2},
                                           {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1}};
    VkDescriptorPoolCreateInfo dpi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dpi.maxSets = 1;
    dpi.poolSizeCount = 5;
    dpi.pPoolSizes = sizes;
    check(vkCreateDescriptorPool(device, &dpi, nullptr, &pool), "vkCreateDescriptorPool");
    VkDescriptorSetAllocateInfo dai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    dai.descriptorPool = pool;
    dai.descriptorSetCount = 1;
    dai.pSetLayouts = &set_layout;
    check(vkAllocateDescriptorSets(device, &dai, &set), "vkAllocateDescriptorSets");
    VkSamplerCreateInfo smp{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    smp.magFilter = smp.minFilter = VK_FILTER_LINEAR;  // hardware trilinear over the 3D textures
    smp.addressModeU = smp.addressModeV = smp.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    check(vkCreateSampler(device, &smp, nullptr, &sampler), "vkCreateSampler");
    // Assets without textures (every kind but grids) bind a 1^3 placeholder to the texture slots.
    if (!grid) {
      const std::uint16_t zero[4] = {0, 0, 0, 0};
      textures.push_back(texture3D(VK_FORMAT_R16G16B16A16_SFLOAT, 1, zero, sizeof zero));
    }
    std::vector<VkDescriptorImageInfo> tex(2 * samples);
    for (std::uint32_t k = 0; k < 2 * samples; ++k)
      tex[k] = {VK_NULL_HANDLE, textures[grid ? (k < samples ? 0 : light_samples) : 0].view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    const VkDescriptorBufferInfo bufs[4] = {{scene_ubo.buffer, 0, VK_WHOLE_SIZE}, {frame_ubo.buffer, 0, VK_WHOLE_SIZE},
                                            {payloads.buffer, 0, VK_WHOLE_SIZE}, {tables.buffer, 0, VK_WHOLE_SIZE}};
    const VkDescriptorImageInfo sampler_info{sampler, VK_NULL_HANDLE, VK_IMAGE_LAYOUT_UNDEFINED};
    const VkDescriptorImageInfo shadow_info{shadow_sampler, shadow.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    VkWriteDescriptorSet w[8];
    for (int i = 0; i < 8; ++i) {
      w[i] = VkWriteDescriptorSet{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
      w[i].dstSet = set;
      w[i].dstBinding = std::uint32_t(i);
      w[i].descriptorCount = b[i].descriptorCount;
      w[i].descriptorType = b[i].descriptorType;
    }
    w[0].pBufferInfo = &bufs[0], w[1].pBufferInfo = &bufs[1], w[5].pBufferInfo = &bufs[2], w[6].pBufferInfo = &bufs[3];
    w[2].pImageInfo = &tex[0], w[3].pImageInfo = &tex[samples], w[4].pImageInfo = &sampler_info, w[7].pImageInfo = &shadow_info;
    vkUpdateDescriptorSets(device, 8, w, 0, nullptr);

    // The receiver's fragment shader: the runtime's lookup include compiled once per volume type
    // (CAUSTICA_VOLUME_*), as an engine builds its shader variants.
    const std::pair<const std::uint32_t*, std::size_t> receivers[] = {
        {nullptr, 0}, {kReceiverGrid, sizeof kReceiverGrid}, {kReceiverShells, sizeof kReceiverShells},
        {kReceiverSparse, sizeof kReceiverSparse}, {kReceiverWavefront, sizeof kReceiverWavefront}};
    if (std::size_t(info.volume_type) >= std::size(receivers) || receivers[info.volume_type].first == nullptr)
      throw std::runtime_error("a volume type this viewer has no shader for");
    auto [receiver, receiver_bytes] = receivers[info.volume_type];
    if (scene.light_map_res > 0) receiver = kReceiverLightMaps, receiver_bytes = sizeof kReceiverLightMaps;
    VkShaderModule vert = module(kSceneVert, sizeof kSceneVert), rfrag = module(receiver, receiver_bytes),
                   cfrag = module(kCasterFrag, sizeof kCasterFrag);
    receiver_pipeline = graphicsPipeline(vert, rfrag, render_pass, extent, Blend::Opaque);
    caster_pipeline = graphicsPipeline(vert, cfrag, render_pass, extent, Blend::Glass);
    // The shadow pass: the caster's depth only (no fragment stage), the shadow map's viewport.
    VkShaderModule svert = module(kShadowVert, sizeof kShadowVert);
    shadow_pipeline = graphicsPipeline(svert, VK_NULL_HANDLE, shadow_pass, {kShadowSize, kShadowSize}, Blend::Opaque);
    for (VkShaderModule m : {vert, rfrag, cfrag, svert}) vkDestroyShaderModule(device, m, nullptr);
  }

  // The presented image, read back (B8G8R8A8, already sRGB-encoded) and written as PNG.
  void screenshot(std::uint32_t index, const std::string& path) {
    const VkDeviceSize bytes = VkDeviceSize(extent.width) * extent.height * 4;
    if (!readback.buffer) readback = buffer(bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
    beginOneTime();
    transition(swap_images[index], VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_ACCESS_MEMORY_READ_BIT,
               VK_ACCESS_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {extent.width, extent.height, 1};
    vkCmdCopyImageToBuffer(commands, swap_images[index], VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.buffer, 1, &copy);
    transition(swap_images[index], VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_ACCESS_TRANSFER_READ_BIT,
               VK_ACCESS_MEMORY_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT);
    submitAndWait();
    const auto* bgra = static_cast<const std::uint8_t*>(readback.mapped);
    std::vector<std::uint8_t> rgb(std::size_t(extent.width) * extent.height * 3);
    for (std::size_t p = 0; p < std::size_t(extent.width) * extent.height; ++p)
      rgb[3 * p] = bgra[4 * p + 2], rgb[3 * p + 1] = bgra[4 * p + 1], rgb[3 * p + 2] = bgra[4 * p];
    // Written to a temporary file and renamed into place: never a partial picture.
    const std::string tmp = path + ".tmp.png";
    auto out = OIIO::ImageOutput::create(tmp);
    const OIIO::ImageSpec spec(int(extent.width), int(extent.height), 3, OIIO::TypeDesc::UINT8);
    if (!out || !out->open(tmp, spec) || !out->write_image(OIIO::TypeDesc::UINT8, rgb.data()) || !out->close())
      throw std::runtime_error("cannot write " + path);
    if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot write " + path);
  }

  // Grids: the three slots' textures are the frame's light samples' (the device is idle here).
  void bindSlots(const caustica_gpu_frame& g) {
    if (!grid) return;
    VkDescriptorImageInfo tex[6];
    for (std::uint32_t k = 0; k < 3; ++k) {
      const std::uint32_t s = g.info[0] > 0 ? g.samples[std::min(k, g.info[0] - 1)] : 0u;
      tex[k] = {VK_NULL_HANDLE, textures[s].view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
      tex[3 + k] = {VK_NULL_HANDLE, textures[light_samples + s].view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    }
    VkWriteDescriptorSet w[2];
    for (int i = 0; i < 2; ++i) {
      w[i] = VkWriteDescriptorSet{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
      w[i].dstSet = set;
      w[i].dstBinding = std::uint32_t(2 + i);
      w[i].descriptorCount = 3;
      w[i].descriptorType = VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE;
      w[i].pImageInfo = &tex[3 * i];
    }
    vkUpdateDescriptorSets(device, 2, w, 0, nullptr);
  }

  FrameTimes draw(const ViewerFrame& f, const std::string& shot) {
    bindSlots(f.caustic);
    // The light's orthographic view of the caster's bounding sphere (Vulkan depth 0..1; the
    // shader maps NDC to texels as the rasteriser does, so no flip).
    const glm::vec3 O = scene.bound_centre, L = glm::normalize(f.light);
    const float r = scene.bound_radius;
    const glm::vec3 up = std::fabs(L.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    const glm::mat4 light_vp = glm::orthoRH_ZO(-r, r, -r, r, r, 5.0f * r) * glm::lookAt(O + 3.0f * r * L, O, up);
    SceneUniforms u{f.view_projection, light_vp, glm::vec4(f.eye, 1.0f), glm::vec4(f.light, 0.0f),
                    glm::vec4(scene.sphere_centre, scene.sphere_radius), glm::vec4(scene.checker, scene.floor_y, 0.0f, 0.0f)};
    std::memcpy(scene_ubo.mapped, &u, sizeof u);
    std::memcpy(frame_ubo.mapped, &f.caustic, sizeof f.caustic);
    std::uint32_t index = 0;
    check(vkAcquireNextImageKHR(device, swapchain, UINT64_MAX, acquired, VK_NULL_HANDLE, &index), "vkAcquireNextImageKHR");
    beginOneTime();
    vkCmdResetQueryPool(commands, queries, 0, 4);
    vkCmdWriteTimestamp(commands, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, queries, 0);
    const VkDeviceSize zero = 0;
    if (scene.sphere_radius <= 0.0f) {  // a mesh: its shadow map first
      VkClearValue depth_clear;
      depth_clear.depthStencil = {1.0f, 0};
      VkRenderPassBeginInfo sb{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
      sb.renderPass = shadow_pass, sb.framebuffer = shadow_framebuffer;
      sb.renderArea = {{0, 0}, {kShadowSize, kShadowSize}};
      sb.clearValueCount = 1, sb.pClearValues = &depth_clear;
      vkCmdBeginRenderPass(commands, &sb, VK_SUBPASS_CONTENTS_INLINE);
      vkCmdBindDescriptorSets(commands, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 1, &set, 0, nullptr);
      vkCmdBindPipeline(commands, VK_PIPELINE_BIND_POINT_GRAPHICS, shadow_pipeline);
      vkCmdBindVertexBuffers(commands, 0, 1, &caster.buffer, &zero);
      vkCmdDraw(commands, caster_vertices, 1, 0, 0);
      vkCmdEndRenderPass(commands);
    }
    vkCmdWriteTimestamp(commands, VK_PIPELINE_STAGE_ALL_GRAPHICS_BIT, queries, 1);
    VkClearValue clear[2];
    clear[0].color = {{0.55f, 0.7f, 0.9f, 1.0f}};
    clear[1].depthStencil = {1.0f, 0};
    VkRenderPassBeginInfo rb{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    rb.renderPass = render_pass;
    rb.framebuffer = framebuffers[index];
    rb.renderArea = {{0, 0}, extent};
    rb.clearValueCount = 2;
    rb.pClearValues = clear;
    vkCmdBeginRenderPass(commands, &rb, VK_SUBPASS_CONTENTS_INLINE);
    vkCmdBindDescriptorSets(commands, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 1, &set, 0, nullptr);
    vkCmdBindPipeline(commands, VK_PIPELINE_BIND_POINT_GRAPHICS, receiver_pipeline);
    vkCmdBindVertexBuffers(commands, 0, 1, &receivers.buffer, &zero);
    vkCmdDraw(commands, receiver_vertices, 1, 0, 0);
    vkCmdWriteTimestamp(commands, VK_PIPELINE_STAGE_ALL_GRAPHICS_BIT, queries, 2);
    vkCmdBindPipeline(commands, VK_PIPELINE_BIND_POINT_GRAPHICS, caster_pipeline);
    vkCmdBindVertexBuffers(commands, 0, 1, &caster.buffer, &zero);
    vkCmdDraw(commands, caster_vertices, 1, 0, 0);
    vkCmdEndRenderPass(commands);
    vkCmdWriteTimestamp(commands, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries, 3);
    vkEndCommandBuffer(commands);
    const VkPipelineStageFlags wait = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.waitSemaphoreCount = 1, si.pWaitSemaphores = &acquired, si.pWaitDstStageMask = &wait;
    si.commandBufferCount = 1, si.pCommandBuffers = &commands;
    si.signalSemaphoreCount = 1, si.pSignalSemaphores = &rendered;
    vkResetFences(device, 1, &fence);
    check(vkQueueSubmit(queue, 1, &si, fence), "vkQueueSubmit");
    check(vkWaitForFences(device, 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
    std::uint64_t t[4] = {0, 0, 0, 0};
    vkGetQueryPoolResults(device, queries, 0, 4, sizeof t, t, 8, VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT);
    if (!shot.empty()) screenshot(index, shot);
    VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    pi.waitSemaphoreCount = 1, pi.pWaitSemaphores = &rendered;
    pi.swapchainCount = 1, pi.pSwapchains = &swapchain, pi.pImageIndices = &index;
    const VkResult pr = vkQueuePresentKHR(queue, &pi);
    if (pr != VK_SUCCESS && pr != VK_SUBOPTIMAL_KHR) check(pr, "vkQueuePresentKHR");
    vkQueueWaitIdle(queue);
    FrameTimes times;
    times.frame_ms = double(t[3] - t[0]) * timestamp_ns * 1e-6;
    times.lookup_ms = double(t[2] - t[1]) * timestamp_ns * 1e-6;
    return times;
  }
};

ViewerRenderer::ViewerRenderer(int width, int height, const caustica_asset* asset, const ViewerScene& scene)
    : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  caustica_asset_info info;
  if (caustica_asset_get_info(asset, &info, sizeof info) != CAUSTICA_OK) throw std::runtime_error("no asset");
  I.scene = scene;
  I.createDevice(width, height);
  I.createSwapchain();
  I.scene_ubo = I.buffer(sizeof(SceneUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
  I.frame_ubo = I.buffer(sizeof(caustica_gpu_frame), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
  I.uploadAsset(asset, info);
  I.createShadowMap();
  I.createPipelines(info);
  for (auto [buf, vertices, count] : {std::tuple{&I.receivers, &scene.receivers, &I.receiver_vertices},
                                      std::tuple{&I.caster, &scene.caster, &I.caster_vertices}}) {
    *buf = I.buffer(vertices->size() * sizeof(Vertex), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    std::memcpy(buf->mapped, vertices->data(), vertices->size() * sizeof(Vertex));
    *count = std::uint32_t(vertices->size());
  }
}

ViewerRenderer::~ViewerRenderer() = default;

GLFWwindow* ViewerRenderer::window() const noexcept { return impl_->window; }
std::string ViewerRenderer::deviceName() const { return impl_->name; }
const std::vector<std::uint32_t>& ViewerRenderer::payloadBase() const noexcept { return impl_->base; }
float* ViewerRenderer::lightMapTexels(std::size_t k) noexcept {
  const std::size_t res = std::size_t(impl_->scene.light_map_res);
  if (res == 0 || k >= impl_->scene.light_maps.size()) return nullptr;
  return static_cast<float*>(impl_->payloads.mapped) + impl_->light_map_texels + 3 * res * res * k;
}
FrameTimes ViewerRenderer::draw(const ViewerFrame& frame, const std::string& screenshot) { return impl_->draw(frame, screenshot); }

}  // namespace caustica::viewer
