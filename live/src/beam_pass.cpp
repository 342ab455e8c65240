#include "caustica/live/beam_pass.h"

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>

#include "caustica/live/cpu_tracer.h"
#include "caustica/live/vulkan_live.h"

namespace caustica::live {

std::vector<glm::vec3> renderBeamsCpu(const Caster& caster, const glm::vec3& light_object, const PinholeCamera& camera,
                                      const Medium& medium, const LiveSettings& settings, BeamIntegral integral, float reach,
                                      BeamPassStats* stats, int threads, const float* depth) {
  const CasterGeometry& g = caster.geometry();
  BeamInscatterSettings s;
  s.integral = integral;
  s.centre = g.bound_centre;
  s.reach = reach;
  const std::size_t n_pix = std::size_t(camera.res) * std::size_t(camera.res);
  std::vector<glm::vec3> image(n_pix, glm::vec3(0.0f));
  BeamPassStats total;
  const bool dispersive = caster.material().dispersive();
  tbb::task_arena arena(threads > 0 ? threads : tbb::info::default_concurrency());
  for (int c = 0; c < (dispersive ? 3 : 1); ++c) {
    // 1. This frame's exit rays and their beams.
    const RayGrid grid = traceRayGridCpu(caster, light_object, settings, dispersive ? c : 3, threads);
    std::vector<WaveBeam> beams;
    glm::vec3 dropped(0.0f);
    rayGridBeams(grid, beams, &dropped);
    if (dispersive)
      for (WaveBeam& b : beams) b.flux = glm::vec3(c == 0 ? b.flux.x : 0.0f, c == 1 ? b.flux.y : 0.0f, c == 2 ? b.flux.z : 0.0f);
    total.beams += beams.size();
    for (const WaveBeam& b : beams) total.beam_flux += b.flux;
    total.dropped_flux += dispersive ? glm::vec3(c == 0 ? dropped.x : 0.0f, c == 1 ? dropped.y : 0.0f, c == 2 ? dropped.z : 0.0f)
                                     : dropped;
    // 2. Bands of 4 rows, each thread integrating every beam over its own rows: the same sums in
    //    the same order for any thread count.
    std::vector<BeamFootprint> footprints;
    beamFootprints(beams.data(), beams.size(), camera, s, footprints);
    std::atomic<std::size_t> evaluations{0};
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<int>(0, (camera.res + 3) / 4), [&](const tbb::blocked_range<int>& bands) {
        for (int band = bands.begin(); band != bands.end(); ++band)
          evaluations += inscatterBeamsImage(beams.data(), beams.size(), camera, medium, s, image.data(), 4 * band, 4 * band + 4,
                                             footprints.data(), depth);
      });
    });
    total.evaluations += evaluations;
  }
  if (stats != nullptr) *stats = total;
  return image;
}

std::vector<glm::vec3> renderBeamsVulkan(VulkanLive& gpu, const Caster& caster, const glm::vec3& light_object,
                                         const PinholeCamera& camera, const Medium& medium, const LiveSettings& settings,
                                         BeamIntegral integral, float reach, BeamPassStats* stats) {
  BeamInscatterSettings s;
  s.integral = integral;
  s.centre = caster.geometry().bound_centre;
  s.reach = reach;
  std::vector<glm::vec3> image(std::size_t(camera.res) * std::size_t(camera.res), glm::vec3(0.0f));
  BeamPassStats total;
  const bool dispersive = caster.material().dispersive();
  for (int c = 0; c < (dispersive ? 3 : 1); ++c) {
    const RayGrid grid = gpu.traceOnly(light_object, settings, dispersive ? c : 3);
    std::vector<WaveBeam> beams;
    glm::vec3 dropped(0.0f);
    rayGridBeams(grid, beams, &dropped);
    total.beams += beams.size();
    for (const WaveBeam& b : beams) total.beam_flux += b.flux;
    total.dropped_flux += dropped;
    const std::vector<glm::vec3> one = gpu.inscatterBeams(beams, camera, medium, s);
    for (std::size_t p = 0; p < image.size(); ++p) {
      if (dispersive) image[p][c] = one[p][c];
      else image[p] = one[p];
    }
  }
  if (stats != nullptr) *stats = total;
  return image;
}

}  // namespace caustica::live
