#pragma once
// The live mode's in-scattering (`caustica live --inscatter`): each frame the ray grid is traced
// (cpu_tracer.h), its triangles become beams (beam_inscatter.h) and every beam is integrated along
// the camera's pixel rays through the medium (paper 002 eq. 4 or eq. 5). CPU (TBB over row bands)
// or Vulkan. Triangles that are no beam (their rays left on different paths) go down as photon
// segments (settings.non_beams, as the receiver splat; segment_splat.h), on the CPU in both.
#include <cstddef>
#include <vector>

#include <glm/vec3.hpp>

#include "caustica/baker/caster.h"
#include "caustica/beam_inscatter.h"
#include "caustica/live/live_frame.h"
#include "caustica/medium.h"
#include "caustica/pinhole_camera.h"

namespace caustica::live {

struct BeamPassStats {
  std::size_t beams = 0;               // beams integrated (all channels)
  std::size_t evaluations = 0;         // beam-pixel pairs
  glm::vec3 dropped_flux{0.0f};        // Phi/E0 of the triangles that are no beam
  glm::vec3 beam_flux{0.0f};           // Phi/E0 of the beams
  glm::vec3 photon_flux{0.0f};         // Phi/E0 of those triangles' rays that went down as photon segments
  std::size_t photon_points = 0;       // their points splatted
  double beam_pass_ms = 0.0;           // Vulkan: the beam pass alone on the device (all channels)
};

// How the Vulkan frame integrates its beams along the view rays.
enum class GpuBeamPass {
  Raster,   // drawn: each beam's screen box rasterised, a fragment a covered pixel (the cost of the
            // pixels the beams cover; VulkanLive::rasterInscatterBeams)
  Compute,  // computed: every pixel over every beam (pixels x beams; the reference, inscatterBeams)
};

// Every beam's in-scattering added into `image` (camera.res^2), on the calling thread's TBB arena:
// each beam's footprint, then bands of kInscatterBandRows rows, each band integrating every beam
// over its own rows (inscatterBeamsImage()): the same sums in the same order for any thread count.
// `depth` as inscatterBeamsImage()'s (may be null). Returns the beam-pixel pairs evaluated.
std::size_t inscatterBeamsBands(const std::vector<WaveBeam>& beams, const PinholeCamera& camera, const Medium& medium,
                                const BeamInscatterSettings& s, std::vector<glm::vec3>& image, const float* depth = nullptr);

// Everything in the caster's object space; `light_object` towards the light. Per channel when the
// material is dispersive. `reach` (object units from O) bounds the beams as the reference's reach does.
// `depth` (res x res, may be null): each pixel ray gathered only that far (inscatterBeamsImage()).
[[nodiscard]] std::vector<glm::vec3> renderBeamsCpu(const Caster& caster, const glm::vec3& light_object,
                                                    const PinholeCamera& camera, const Medium& medium,
                                                    const LiveSettings& settings, BeamIntegral integral, float reach,
                                                    BeamPassStats* stats = nullptr, int threads = 0,
                                                    const float* depth = nullptr);

class VulkanLive;

// The same on a Vulkan device (`gpu`, initialised with the caster; for a free-form patch with
// initCompute()): the ray grid traced and the beams integrated there (live/shaders/trace.comp,
// inscatter_beams.comp), the beams gathered from the grid on the CPU in between (O(M^2),
// rayGridBeams()), drawn or computed (`pass`: the same sums to float rounding). A free-form
// patch's grid is traced on the CPU (Embree): the GPU tracer takes spheres and meshes. Throws
// Error (Kind::Device).
[[nodiscard]] std::vector<glm::vec3> renderBeamsVulkan(VulkanLive& gpu, const Caster& caster, const glm::vec3& light_object,
                                                       const PinholeCamera& camera, const Medium& medium,
                                                       const LiveSettings& settings, BeamIntegral integral, float reach,
                                                       BeamPassStats* stats = nullptr, GpuBeamPass pass = GpuBeamPass::Raster);

}  // namespace caustica::live
