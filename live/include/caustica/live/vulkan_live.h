#pragma once
// The live mode in Vulkan compute (Vulkan 1.2 + VK_EXT_shader_atomic_float): Mesa's lavapipe on
// machines without a GPU, NVIDIA's driver where there is one. The GPU traverses a BVH built on
// the CPU (no ray-tracing extensions needed) and runs the same surface event and characteristic-
// equation splat as the CPU path (live/shaders/*.comp). Vulkan headers stay in src/ (vulkan_impl.h).
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "caustica/baker/caster.h"
#include "caustica/format/asset_reader.h"
#include "caustica/beam_inscatter.h"
#include "caustica/live/live_frame.h"
#include "caustica/runtime.h"
#include "caustica/wavefront_lookup.h"
#include "caustica_runtime.h"

namespace caustica::live {

// The std430 records the beam passes hand the shaders, in bytes: live/src/vulkan_impl.h
// static_asserts its host structs against these, and Live.GpuRecordsMatchTheShaders parses the
// shaders' `struct Beam` against them, so neither side can drift alone.
inline constexpr std::size_t kGpuSplatBeamBytes = 7 * 16;       // beam_splat.comp
inline constexpr std::size_t kGpuInscatterBeamBytes = 11 * 16;  // inscatter_beams.comp

// How the rasterised light map covers a pixel: Exact, each pixel the footprint overlaps takes the
// exact overlap (beam_cover.vert/.frag: the exact splat's map, drawn); Samples4, each of 4 samples
// a pixel takes the footprints over it (beam_raster.vert/.frag: caustic mapping as engines do it
// with multisampling, edge pixels in quarters).
enum class RasterCoverage { Exact, Samples4 };

// The sphere beyond which a wavefront frame's light map is zero, as its lookups are (and as
// WavefrontLightMap makes it): the asset's reach about the caster's centre, in world space
// (mapReach()). A radius of 0: the whole map.
struct MapReach {
  glm::vec3 centre{0.0f};
  float radius = 0.0f;
};
[[nodiscard]] inline MapReach mapReach(const CausticAsset& asset, const CausticFrame& frame) {
  return {frame.centre_world, asset.frameReach(frame)};
}

// How rasterBeams() draws a light map.
struct RasterSettings {
  RasterCoverage coverage = RasterCoverage::Exact;
  int supersample = 1;  // s > 1: a target s times finer a side, each texel the mean of its s^2 pixels
  MapReach reach;
};

// Every method throws Error: Kind::Device when Vulkan is missing or the device fails (the
// message says why), Kind::Input when called before the matching init.
class VulkanLive {
 public:
  VulkanLive();
  ~VulkanLive();
  VulkanLive(const VulkanLive&) = delete;
  VulkanLive& operator=(const VulkanLive&) = delete;

  // Creates the device and uploads the caster (which must outlive this object). No Vulkan loader,
  // no device, or no float atomics: Error (Kind::Device).
  void init(const Caster& caster);
  // For image-space curvature only: uploads a triangle mesh (which must outlive this object).
  void initMesh(const CasterGeometry& mesh);
  // For asset lookups and beam passes alone: the device, no caster.
  void initCompute();
  [[nodiscard]] std::string deviceName() const;

  // The runtime's GPU lookup, runtime/shaders/caustica_lookup.glsl or .hlsl (compiled by glslc
  // -x hlsl), of any asset at world points with unit world normals, for the frame `gpu`
  // (caustica_frame_gpu): a grid's light samples as the 3D textures of caustica_grid_texture_fill
  // under a linear, clamp-to-edge sampler (hardware trilinear), the others' payloads in one buffer
  // at the frame's base offsets (shells: and caustica_shell_tables). What an engine's shader
  // does (live/shaders/lookup_*.comp, .hlsl). `dispatch_ms`: the lookup pass alone, on the device.
  enum class ShaderLanguage { Glsl, Hlsl };
  [[nodiscard]] std::vector<glm::vec3> lookupAsset(const caustica_asset* asset, const caustica_gpu_frame& gpu,
                                                   const std::vector<glm::vec3>& points, const std::vector<glm::vec3>& normals,
                                                   ShaderLanguage language, double* dispatch_ms = nullptr);
  // A wavefront frame's beams (CausticAsset::frameBlendedBeams, world space) splatted exactly onto
  // the receiver (live/shaders/beam_splat.comp): E/E0 per pixel, row by row from the top, as
  // splatWaveBeams() gives on the CPU, zero beyond `reach` (with the frame's mapReach(), what
  // WavefrontLightMap gives). The GPU light map of a wavefront asset.
  [[nodiscard]] std::vector<glm::vec3> splatBeams(const std::vector<WaveBeam>& beams, const ReceiverPlane& plane, const MapReach& reach = {});
  // The same beams rasterised (caustic mapping), summed by additive blending into an RGBA32F
  // target. RasterCoverage::Exact (beam_cover.vert, .frag): each footprint drawn grown by half a
  // pixel, each pixel it overlaps adding the exact overlap times its flux density, footprints
  // inside one pixel all in it: splatBeams' map to float rounding
  // (GpuLookup.CoverRasterSharesAreTheExactOverlaps). RasterCoverage::Samples4 (beam_raster.vert,
  // .frag): each footprint a triangle carrying its flux density into a 4x multisampled target,
  // those under a quarter pixel a point carrying their flux; edge pixels get their share in
  // quarters (on the demo's bunny 10.8 % rel. L1 off splatBeams'). Supersampling (the sampled
  // edge error falls as 1/s) and the reach as RasterSettings say. `device_ms`: the draws on the device.
  [[nodiscard]] std::vector<glm::vec3> rasterBeams(const std::vector<WaveBeam>& beams, const ReceiverPlane& plane,
                                                   const RasterSettings& settings = {}, double* device_ms = nullptr);

  // Beams (a ray grid's, rayGridBeams(), or a wavefront frame's) integrated along the camera's
  // pixel-centre rays through the medium (live/shaders/inscatter_beams.comp): L/E0 per pixel, row
  // by row from the top, as inscatterBeamsImage() gives on the CPU (in float here). One
  // invocation a pixel loops over every beam: the cost is pixels x beams. The reference on the GPU.
  // `device_ms`: its dispatches, waited on.
  [[nodiscard]] std::vector<glm::vec3> inscatterBeams(const std::vector<WaveBeam>& beams, const PinholeCamera& camera,
                                                      const Medium& medium, const BeamInscatterSettings& settings,
                                                      double* device_ms = nullptr);
  // The same sums drawn (live/shaders/inscatter_raster.vert, .frag; paper 001's rasterised
  // volumes): each beam's screen box two triangles, each fragment integrating that beam along its
  // pixel's ray with the compute pass's code (inscatter_beam.glsl), summed by additive blending in
  // the beams' order into an RGBA32F target: the cost follows the pixels the beams cover.
  // `device_ms`: the draw on the device (timestamps).
  [[nodiscard]] std::vector<glm::vec3> rasterInscatterBeams(const std::vector<WaveBeam>& beams, const PinholeCamera& camera,
                                                            const Medium& medium, const BeamInscatterSettings& settings,
                                                            double* device_ms = nullptr);

  // Image-space mean and Gaussian curvature ([000] §6): per pixel (H, K, 1) from the normal
  // rays of the pixel and its right and lower neighbours, (0, 0, 0) off the mesh or at a patch
  // boundary; row by row from the top. Camera: eye, target, vertical field of view; y up.
  [[nodiscard]] std::vector<glm::vec3> curvatureImage(const glm::vec3& eye, const glm::vec3& target, float fov_deg,
                                                      int width, int height);

  // One frame onto the receiver (object space).
  [[nodiscard]] std::vector<glm::vec3> render(const glm::vec3& light_object, const ReceiverPlane& plane_object,
                                              const LiveSettings& settings);
  // Only the ray tracing, returning the exit rays (to compare with traceRayGridCpu).
  [[nodiscard]] RayGrid traceOnly(const glm::vec3& light_object, const LiveSettings& settings, int channel = 3);

  // The device and its passes, defined in live/src/vulkan_impl.h (opaque outside live/src).
  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace caustica::live
