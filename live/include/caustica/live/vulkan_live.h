#pragma once
// The live mode in Vulkan compute (Vulkan 1.2 + VK_EXT_shader_atomic_float): Mesa's lavapipe on
// machines without a GPU, NVIDIA's driver where there is one. The GPU traverses a BVH built on
// the CPU (no ray-tracing extensions needed) and runs the same characteristic-equation splat as
// the CPU path (live/shaders/*.comp). Vulkan headers stay in src/vulkan_live.cpp.
#include <memory>
#include <string>
#include <vector>

#include "caustica/baker/baker.h"
#include "caustica/live/live_frame.h"

namespace caustica::live {

class VulkanLive {
 public:
  VulkanLive();
  ~VulkanLive();
  VulkanLive(const VulkanLive&) = delete;
  VulkanLive& operator=(const VulkanLive&) = delete;

  // Creates the device and uploads the caster; returns an empty string on success, else why
  // not (no Vulkan loader, no device, no float atomics). The baker must outlive this object.
  [[nodiscard]] std::string init(const Baker& baker);
  // For image-space curvature only: uploads a triangle mesh (which must outlive this object).
  [[nodiscard]] std::string initMesh(const CasterGeometry& mesh);
  // For asset lookups alone: the device, no caster.
  [[nodiscard]] std::string initCompute();
  [[nodiscard]] std::string deviceName() const;

  // The runtime's sparse (vdb) lookup on the GPU (runtime/shaders/caustica_bricks.glsl): g and
  // the luminance-weighted direction sum at points in fine-cell units, as sampleBricks() gives.
  [[nodiscard]] std::string sampleBricks(const format::AssetView& asset, std::size_t sample,
                                         const std::vector<glm::vec3>& points, std::vector<glm::vec3>& rgb,
                                         std::vector<glm::vec3>& dir);

  // Image-space mean and Gaussian curvature (paper 000 §6): per pixel (H, K, 1) from the normal
  // rays of the pixel and its right and lower neighbours, (0, 0, 0) off the mesh or at a patch
  // boundary; row by row from the top. Camera: eye, target, vertical field of view; y up.
  [[nodiscard]] std::vector<glm::vec3> curvatureImage(const glm::vec3& eye, const glm::vec3& target, float fov_deg,
                                                      int width, int height, std::string& error);

  // One frame onto the receiver (object space); on failure `error` says why and the map is empty.
  [[nodiscard]] std::vector<glm::vec3> render(const glm::vec3& light_object, const ReceiverPlane& plane_object,
                                              const LiveSettings& settings, std::string& error);
  // Only the ray tracing, returning the exit rays (to compare with traceRayGridCpu).
  [[nodiscard]] RayGrid traceOnly(const glm::vec3& light_object, const LiveSettings& settings, std::string& error,
                                  int channel = 3);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace caustica::live
