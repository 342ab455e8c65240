#pragma once
// The GPU checks' harness (tests only): shaders that run one piece of a GPU path on given inputs
// so a test can compare it with the C++ it mirrors, on its own Vulkan device (live/src's
// VulkanDevice and BufferPass). Every method throws Error: Kind::Device when Vulkan is missing or
// the device fails.
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec3.hpp>

#include "caustica/baker/surface_event.h"
#include "caustica/format/asset_reader.h"
#include "caustica_runtime.h"

namespace caustica::testing {

// One hit for surfaceEvents(): the inputs of scatterAtSurface() (surface_event.h).
struct SurfaceEventCase {
  glm::vec3 origin{0.0f}, dir{0.0f, 0.0f, -1.0f};
  SurfaceHit hit;
  MaterialDesc material;
  float ior = 1.5f;
  FresnelMode mode = FresnelMode::Off;
  float offset = 1e-5f;
  float u = 0.5f;  // FresnelMode::Sample's uniform number
};

class GpuHarness {
 public:
  GpuHarness();
  ~GpuHarness();
  GpuHarness(const GpuHarness&) = delete;
  GpuHarness& operator=(const GpuHarness&) = delete;

  // Creates the device.
  void init();

  // The runtime's sparse (vdb) lookup (runtime/shaders/caustica_bricks.glsl through bricks.comp):
  // g and the luminance-weighted direction sum at points in fine-cell units, as sampleBricks() gives.
  void sampleBricks(const format::AssetView& asset, std::size_t sample, const std::vector<glm::vec3>& points,
                    std::vector<glm::vec3>& rgb, std::vector<glm::vec3>& dir);
  // The GLSL surface event (live/shaders/surface_event.glsl through events.comp) on each case.
  [[nodiscard]] std::vector<SurfaceEvent> surfaceEvents(const std::vector<SurfaceEventCase>& cases);
  // Every member of CausticaFrame as the runtime's shader include reads it from a uniform buffer
  // holding `gpu`, in declaration order, as raw 32-bit words (frame_layout.comp, or .hlsl).
  [[nodiscard]] std::vector<std::uint32_t> frameLayout(const caustica_gpu_frame& gpu, bool hlsl);
  // The device's subTexelPrecisionBits: the precision of its hardware filter's weights.
  [[nodiscard]] std::uint32_t subTexelPrecisionBits() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace caustica::testing
